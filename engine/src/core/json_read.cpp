// Validated JSON reading (core/json_read.hpp).
#include "core/json_read.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <set>
#include <system_error>

#include "celkit/core/error.hpp"

namespace celkit::json_read {

[[noreturn]] void fail(const std::string& path, const std::string& problem)
{
    throw InvalidArgument(path + ": " + problem);
}

std::string key_path(const std::string& path, std::string_view key)
{
    return path.empty() ? std::string(key) : path + "." + std::string(key);
}

std::string index_path(const std::string& path, std::size_t i)
{
    return path + "[" + std::to_string(i) + "]";
}

// Shortest text that reads back as the same float ("0.4", not "0.4000000059604645").
std::string float_text(float v)
{
    char buffer[64];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
    return std::string(buffer, result.ptr);
}

std::string number_text(double v)
{
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    char buffer[64];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
    return std::string(buffer, result.ptr);
}

std::string quote_text(std::string_view s)
{
    // Names in messages come from valid JSON strings; dump() escapes quotes and control characters (so
    // the message stays one line) and replaces bytes cut from a UTF-8 sequence. Long ones are shortened.
    constexpr std::size_t shown = 64;
    if (s.size() <= shown) return json(std::string(s)).dump(-1, ' ', false, json::error_handler_t::replace);
    return json(std::string(s.substr(0, shown))).dump(-1, ' ', false, json::error_handler_t::replace) + "... (" +
           std::to_string(s.size()) + " bytes)";
}

namespace {

// A key as a message shows it: plain names as they are, anything else quoted (and shortened).
std::string shown_key(std::string_view key)
{
    const bool plain = !key.empty() && key.size() <= 40 && std::all_of(key.begin(), key.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
    });
    return plain ? std::string(key) : quote_text(key);
}

}  // namespace

// Object with only the listed keys.
const json& object_at(const json& j, const std::string& path, std::initializer_list<std::string_view> known)
{
    if (!j.is_object())
        fail(path.empty() ? "top level" : path, std::string("expected an object, got ") + j.type_name());
    for (const auto& item : j.items()) {
        bool found = false;
        for (const auto k : known) found = found || item.key() == k;
        if (!found) {
            std::string list;
            for (const auto k : known) list += (list.empty() ? "" : ", ") + std::string(k);
            fail(key_path(path, shown_key(item.key())), "unknown key (known: " + list + ")");
        }
    }
    return j;
}

const json& array_at(const json& j, const std::string& path, bool allow_empty)
{
    if (!j.is_array()) fail(path, std::string("expected an array, got ") + j.type_name());
    if (!allow_empty && j.empty()) fail(path, "must not be empty");
    return j;
}

float number_at(const json& j, const std::string& path)
{
    if (!j.is_number()) fail(path, std::string("expected a number, got ") + j.type_name());
    const double d = j.get<double>();
    const auto f = static_cast<float>(d);
    if (!std::isfinite(d) || !std::isfinite(f)) fail(path, "must be a finite number (got " + number_text(d) + ")");
    return f;
}

int integer_at(const json& j, const std::string& path)
{
    if (!j.is_number()) fail(path, std::string("expected an integer, got ") + j.type_name());
    const double d = j.get<double>();
    // Integers written as 3.0 are accepted; the range keeps the conversion exact.
    if (!(std::abs(d) < 1e9) || d != std::floor(d)) fail(path, "expected an integer, got " + number_text(d));
    return static_cast<int>(d);
}

bool bool_at(const json& j, const std::string& path)
{
    if (!j.is_boolean()) fail(path, std::string("expected true or false, got ") + j.type_name());
    return j.get<bool>();
}

const std::string& string_at(const json& j, const std::string& path)
{
    if (!j.is_string()) fail(path, std::string("expected a string, got ") + j.type_name());
    return j.get_ref<const std::string&>();
}

const std::string& file_at(const json& j, const std::string& path)
{
    if (!j.is_string()) fail(path, std::string("expected a file path (string), got ") + j.type_name());
    const auto& s = j.get_ref<const std::string&>();
    if (s.empty()) fail(path, "expected a file path, got an empty string");
    return s;
}

std::array<float, 2> pair_at(const json& j, const std::string& path)
{
    if (!j.is_array() || j.size() != 2)
        fail(path, std::string("expected [x, y], got ") +
                       (j.is_array() ? "an array of " + std::to_string(j.size()) : std::string(j.type_name())));
    return {number_at(j[0], index_path(path, 0)), number_at(j[1], index_path(path, 1))};
}

namespace {

int hex_digit(char c)
{
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

}  // namespace

std::array<float, 3> color_at(const json& j, const std::string& path)
{
    const std::string expected = "expected a string like \"#rrggbb\", got ";
    if (!j.is_string()) fail(path, expected + j.type_name());
    const auto& s = j.get_ref<const std::string&>();
    bool ok = s.size() == 7 && s[0] == '#';
    for (std::size_t i = 1; ok && i < 7; ++i) ok = hex_digit(s[i]) >= 0;
    if (!ok) fail(path, expected + quote_text(s));
    std::array<float, 3> rgb{};
    for (std::size_t c = 0; c < 3; ++c)
        rgb[c] = static_cast<float>(hex_digit(s[1 + 2 * c]) * 16 + hex_digit(s[2 + 2 * c])) / 255.0f;
    return rgb;
}

float range_at(const json& j, const std::string& path, float lo, float hi)
{
    const float v = number_at(j, path);
    if (v < lo || v > hi)
        fail(path, "must be in [" + float_text(lo) + ", " + float_text(hi) + "] (got " + float_text(v) + ")");
    return v;
}

float positive_at(const json& j, const std::string& path)
{
    const float v = number_at(j, path);
    if (!(v > 0.0f)) fail(path, "must be > 0 (got " + float_text(v) + ")");
    return v;
}

std::vector<std::array<float, 2>> pairs_at(const json& j, const std::string& path, std::size_t min_count)
{
    array_at(j, path, true);
    if (j.size() < min_count)
        fail(path, "needs at least " + std::to_string(min_count) + (min_count == 1 ? " point" : " points") + ", got " +
                       std::to_string(j.size()));
    std::vector<std::array<float, 2>> points;
    for (std::size_t i = 0; i < j.size(); ++i) points.push_back(pair_at(j[i], index_path(path, i)));
    return points;
}

namespace {

// Tracks the JSON path during parsing so that a duplicate key (which nlohmann would silently resolve to
// the last value) is reported with its path. Iterative: one entry per open array/object.
class DuplicateKeyCheck {
public:
    bool operator()(int /*depth*/, json::parse_event_t event, json& parsed)
    {
        switch (event) {
            case json::parse_event_t::object_start:
                open_.push_back({false, 0, {}, {}});
                break;
            case json::parse_event_t::array_start:
                open_.push_back({true, 0, {}, {}});
                break;
            case json::parse_event_t::key: {
                Open& o = open_.back();
                o.key = parsed.get<std::string>();
                if (!o.keys.insert(o.key).second) fail(path(), "duplicate key");
                break;
            }
            case json::parse_event_t::object_end:
            case json::parse_event_t::array_end:
                open_.pop_back();
                element_done();
                break;
            case json::parse_event_t::value:
                element_done();
                break;
        }
        return true;
    }

    // The path of the value being parsed.
    std::string path() const
    {
        std::string p;
        for (const Open& o : open_) p = o.array ? index_path(p, o.index) : key_path(p, o.key);
        return p;
    }

private:
    struct Open {
        bool array;
        std::size_t index;
        std::string key;
        std::set<std::string> keys;
    };

    void element_done()
    {
        if (!open_.empty() && open_.back().array) ++open_.back().index;
    }

    std::vector<Open> open_;
};

}  // namespace

json parse_text(std::string_view text)
{
    json root;
    DuplicateKeyCheck check;
    try {
        root = json::parse(text.begin(), text.end(),
                           [&check](int depth, json::parse_event_t event, json& parsed) { return check(depth, event, parsed); });
    } catch (const json::out_of_range& e) {
        // A number beyond double range, e.g. 1e999; the checker knows where the parser stopped.
        std::string what = e.what();
        const auto bracket = what.find("] ");
        if (bracket != std::string::npos) what.erase(0, bracket + 2);
        fail(check.path().empty() ? "top level" : check.path(), "must be a finite number (" + what + ")");
    } catch (const json::parse_error& e) {
        // e.what() is "[json.exception.parse_error.101] parse error at line 1, column 5: ..."
        std::string what = e.what();
        const auto bracket = what.find("] ");
        if (bracket != std::string::npos) what.erase(0, bracket + 2);
        throw InvalidArgument("invalid JSON (byte " + std::to_string(e.byte) + "): " + what);
    } catch (const json::exception& e) {
        throw InvalidArgument(std::string("invalid JSON: ") + e.what());
    }
    return root;
}

std::string read_text_file(const std::filesystem::path& file, const char* what)
{
    const std::string name = file.string();
    std::error_code ec;
    if (!std::filesystem::exists(file, ec)) throw IoError(name + ": no such file");
    if (std::filesystem::is_directory(file, ec)) throw IoError(name + ": is a directory, not a " + what);
    std::ifstream in(file, std::ios::binary);
    if (!in) throw IoError(name + ": cannot open");
    std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    if (in.bad()) throw IoError(name + ": read failed");
    return text;
}

}  // namespace celkit::json_read
