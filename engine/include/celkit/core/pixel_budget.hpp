// The pixel budget: the most pixels any one image a command allocates may have (a decoded input, the
// 4x grid of segmentation, a composition canvas), checked before the allocation, so that a huge input
// is refused in one line instead of taking gigabytes and minutes. One process-wide value: the
// CELKIT_MAX_PIXELS environment variable when set, else kDefaultMaxPixels; the CLI's --max-pixels
// overrides both.
#pragma once

#include <cstdint>
#include <string>

namespace celkit {

inline constexpr std::int64_t kDefaultMaxPixels = std::int64_t{64} << 20;  // 67.1 Mpx: 2048x2048 at 4x

std::int64_t max_pixels();
// InvalidArgument unless pixels >= 1.
void set_max_pixels(std::int64_t pixels);
// Parses a budget ("67108864", "64M", "1G"; binary multiples); InvalidArgument naming `what` if bad.
std::int64_t parse_pixel_count(const std::string& text, const std::string& what);

// InvalidArgument "WHAT: WxH at Kx is N (limit M)[; HINT]" when (width*scale) x (height*scale) exceeds
// the budget; scale 1 omits "at 1x".
void check_pixel_budget(const std::string& what, std::int64_t width, std::int64_t height, int scale = 1,
                        const std::string& hint = "");

// "1000 px", "67.1 Mpx", "1.07 Gpx".
std::string pixel_count_text(double pixels);

}  // namespace celkit
