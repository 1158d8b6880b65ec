// The canonical JSON writer of celkit's documents (scene files, composition files): keys in the order
// they are set, pretty printed as a person would write it (json_write.cpp).
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <string>

namespace celkit::json_write {

using ordered = nlohmann::ordered_json;  // the writer keeps the documented key order

// The value written for a float: an integer when it is one ("3", not "3.0"), else the double nearest its
// shortest decimal text, so that the file shows "0.4".
ordered tidy(float v);
// 4-space indent; a value on one line where it fits in 120 columns there, arrays of numbers always.
std::string pretty(const ordered& j);
// "#rrggbb" of a linear-in-file RGB triple in [0, 1] (clamped; non-finite as 0).
std::string color_text(const std::array<float, 3>& rgb);

}  // namespace celkit::json_write
