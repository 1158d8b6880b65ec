// Validated reading of JSON documents (nlohmann-json) for celkit's file formats (scene, selection,
// composition): every error is an InvalidArgument naming the JSON path and the problem, e.g.
// `scribbles[3].points[0][1]: expected a number, got string`. Duplicate keys and numbers beyond double
// range are errors of the parse (nlohmann would keep the last duplicate silently).
#pragma once

#include <array>
#include <cstddef>
#include <filesystem>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace celkit::json_read {

using nlohmann::json;

[[noreturn]] void fail(const std::string& path, const std::string& problem);
std::string key_path(const std::string& path, std::string_view key);  // "a" + "b" -> "a.b"
std::string index_path(const std::string& path, std::size_t i);       // "a", 2 -> "a[2]"
std::string float_text(float v);    // shortest text that reads back as v
std::string number_text(double v);  // also nan / inf
std::string quote_text(std::string_view s);

// Object with only the listed keys (top level when path is empty).
const json& object_at(const json& j, const std::string& path, std::initializer_list<std::string_view> known);
const json& array_at(const json& j, const std::string& path, bool allow_empty);
float number_at(const json& j, const std::string& path);  // finite, and finite as a float
int integer_at(const json& j, const std::string& path);
bool bool_at(const json& j, const std::string& path);
const std::string& string_at(const json& j, const std::string& path);
const std::string& file_at(const json& j, const std::string& path);  // non-empty string
std::array<float, 2> pair_at(const json& j, const std::string& path);  // [x, y]
// An array of at least min_count [x, y] pairs.
std::vector<std::array<float, 2>> pairs_at(const json& j, const std::string& path, std::size_t min_count);
std::array<float, 3> color_at(const json& j, const std::string& path);  // "#rrggbb" -> RGB in [0,1]
float range_at(const json& j, const std::string& path, float lo, float hi);
float positive_at(const json& j, const std::string& path);

// Parses a whole document.
json parse_text(std::string_view text);
// The bytes of a file; IoError naming it when missing, a directory or unreadable. `what` names the
// expected kind in the message ("scene file").
std::string read_text_file(const std::filesystem::path& file, const char* what);

}  // namespace celkit::json_read
