// Frame ranges and per-frame output names of the sequence commands (render, chain, farm).
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace celkit::cli {

// "A-B" or "K" within 1..n; InvalidArgument naming `option` otherwise.
std::pair<int, int> parse_range(const std::string& option, const std::string& text, int n);
// out/frame_%03d.png -> out/frame_007.png; a name without a pattern is used as it is.
std::string frame_name(const std::string& pattern, int frame);
// The number of frame-number conversions in a pattern (0 or 1; %% is a literal %); InvalidArgument for
// any other conversion or more than one.
std::size_t check_pattern(const std::string& pattern);
// Ascending frames as ranges: {3, 4, 5, 9} -> "3-5, 9".
std::string frame_list(const std::vector<int>& frames);

}  // namespace celkit::cli
