// The pixel budget (core/pixel_budget.hpp).
#include "celkit/core/pixel_budget.hpp"

#include <atomic>
#include <cctype>
#include <cstdio>
#include <cstdlib>

#include "celkit/core/error.hpp"

namespace celkit {

namespace {

std::int64_t initial_budget()
{
    const char* env = std::getenv("CELKIT_MAX_PIXELS");
    if (!env || !*env) return kDefaultMaxPixels;
    return parse_pixel_count(env, "CELKIT_MAX_PIXELS");
}

std::atomic<std::int64_t>& budget()
{
    static std::atomic<std::int64_t> value{initial_budget()};
    return value;
}

}  // namespace

std::int64_t max_pixels()
{
    return budget().load();
}

void set_max_pixels(std::int64_t pixels)
{
    if (pixels < 1) throw InvalidArgument("the pixel budget must be at least 1 pixel");
    budget().store(pixels);
}

std::int64_t parse_pixel_count(const std::string& text, const std::string& what)
{
    std::size_t i = 0;
    std::int64_t value = 0;
    while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i])) && value < (std::int64_t{1} << 50))
        value = value * 10 + (text[i++] - '0');
    int shift = 0;
    if (i < text.size() && (text[i] == 'K' || text[i] == 'k')) shift = 10, ++i;
    else if (i < text.size() && (text[i] == 'M' || text[i] == 'm')) shift = 20, ++i;
    else if (i < text.size() && (text[i] == 'G' || text[i] == 'g')) shift = 30, ++i;
    if (i == 0 || i != text.size() || value < 1 || value > (std::int64_t{1} << (50 - shift)))
        throw InvalidArgument(what + ": expected a pixel count like 67108864, 64M or 1G (got '" + text.substr(0, 32) +
                              "')");
    return value << shift;
}

std::string pixel_count_text(double pixels)
{
    char text[32];
    if (pixels >= 1e9) std::snprintf(text, sizeof text, "%.3g Gpx", pixels / 1e9);
    else if (pixels >= 1e6) std::snprintf(text, sizeof text, "%.3g Mpx", pixels / 1e6);
    else std::snprintf(text, sizeof text, "%.0f px", pixels);
    return text;
}

void check_pixel_budget(const std::string& what, std::int64_t width, std::int64_t height, int scale, const std::string& hint)
{
    // In double: a corrupt header's sizes may overflow 64 bits once scaled.
    const double pixels = static_cast<double>(width) * static_cast<double>(height) * scale * scale;
    const std::int64_t limit = max_pixels();
    if (pixels <= static_cast<double>(limit)) return;
    std::string message = what + ": " + std::to_string(width) + "x" + std::to_string(height);
    if (scale != 1) message += " at " + std::to_string(scale) + "x";
    message += " is " + pixel_count_text(pixels) + " (limit " + pixel_count_text(static_cast<double>(limit)) + ")";
    message += hint.empty() ? "; raise it with --max-pixels or CELKIT_MAX_PIXELS" : "; " + hint;
    throw InvalidArgument(message);
}

}  // namespace celkit
