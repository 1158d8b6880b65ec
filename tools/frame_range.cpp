// Frame ranges and output patterns (frame_range.hpp).
#include "frame_range.hpp"

#include <cctype>
#include <cstdio>

#include "celkit/core/error.hpp"

namespace celkit::cli {

std::pair<int, int> parse_range(const std::string& option, const std::string& text, int n)
{
    int a = 0, b = 0;
    if (text.empty() || text.find_first_not_of("0123456789-") != std::string::npos)
        throw InvalidArgument(option + " '" + text + "': expected A-B or K (frame numbers from 1, no spaces)");
    char dash = 0, extra = 0;
    const int got = std::sscanf(text.c_str(), "%d%c%d%c", &a, &dash, &b, &extra);
    if (got == 1) b = a;
    else if (got != 3 || dash != '-') throw InvalidArgument(option + " " + text + ": expected A-B or K (frame numbers from 1)");
    if (a < 1 || b < a || b > n) throw InvalidArgument(option + " " + text + ": the scene has frames 1-" + std::to_string(n));
    return {a, b};
}

std::string frame_name(const std::string& pattern, int frame)
{
    if (pattern.find('%') == std::string::npos) return pattern;
    char buf[4096];
    std::snprintf(buf, sizeof buf, pattern.c_str(), frame);
    return buf;
}

std::size_t check_pattern(const std::string& pattern)
{
    // One integer conversion (%d, %03d, ...) and nothing else that printf would read.
    std::size_t conversions = 0;
    for (std::size_t i = 0; i < pattern.size(); ++i) {
        if (pattern[i] != '%') continue;
        if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
            ++i;
            continue;
        }
        std::size_t j = i + 1;
        while (j < pattern.size() && (std::isdigit(static_cast<unsigned char>(pattern[j])) || pattern[j] == '0')) ++j;
        if (j >= pattern.size() || pattern[j] != 'd') throw InvalidArgument(pattern + ": only %d-style frame numbers (e.g. %03d) are allowed");
        ++conversions;
    }
    if (conversions > 1) throw InvalidArgument(pattern + ": one frame number (%03d) at most");
    return conversions;
}


std::string frame_list(const std::vector<int>& frames)
{
    std::string text;
    for (std::size_t i = 0; i < frames.size();) {
        std::size_t j = i;
        while (j + 1 < frames.size() && frames[j + 1] == frames[j] + 1) ++j;
        if (!text.empty()) text += ", ";
        text += std::to_string(frames[i]);
        if (j > i) {
            text += '-';
            text += std::to_string(frames[j]);
        }
        i = j + 1;
    }
    return text;
}

}  // namespace celkit::cli
