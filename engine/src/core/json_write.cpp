// The canonical JSON writer (core/json_write.hpp).
#include "core/json_write.hpp"

#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "core/json_read.hpp"

namespace celkit::json_write {

namespace {

// The value on one line, with ", " and ": " between items (what a person would type).
std::string one_line(const ordered& j)
{
    if (!j.is_structured() || j.empty()) return j.dump();
    std::string out = j.is_array() ? "[" : "{";
    bool first = true;
    for (const auto& item : j.items()) {
        out += first ? "" : ", ";
        first = false;
        if (j.is_object()) out += ordered(item.key()).dump() + ": ";
        out += one_line(item.value());
    }
    return out + (j.is_array() ? "]" : "}");
}

// Pretty printing: a value goes on one line when it fits within kLineWidth columns there (a label, a
// short scribble, a point list) or is an array of numbers, else one item per line. Recursive over the
// writer's own tree, which is at most five levels deep.
constexpr std::size_t kLineWidth = 120;

void write_pretty(const ordered& j, int indent, std::size_t column, std::string& out)
{
    const std::string line = one_line(j);
    bool numbers = j.is_array();
    for (const auto& element : j) numbers = numbers && element.is_primitive();
    if (!j.is_structured() || j.empty() || numbers || column + line.size() <= kLineWidth) {
        out += line;
        return;
    }
    const std::string pad(static_cast<std::size_t>(indent + 4), ' ');
    out += j.is_array() ? "[\n" : "{\n";
    bool first = true;
    for (const auto& item : j.items()) {
        out += first ? "" : ",\n";
        first = false;
        out += pad;
        std::string key;
        if (j.is_object()) key = ordered(item.key()).dump() + ": ";
        out += key;
        write_pretty(item.value(), indent + 4, pad.size() + key.size() + 1, out);  // + 1: the comma after it
    }
    // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "\n" + std::string&&.
    out += '\n';
    out.append(static_cast<std::size_t>(indent), ' ');
    out += j.is_array() ? ']' : '}';
}

}  // namespace

ordered tidy(float v)
{
    if (std::isfinite(v) && v == std::trunc(v) && std::fabs(v) < 1e15f) return static_cast<std::int64_t>(v);
    return std::strtod(json_read::float_text(v).c_str(), nullptr);
}

std::string pretty(const ordered& j)
{
    std::string out;
    write_pretty(j, 0, 0, out);
    return out;
}

std::string color_text(const std::array<float, 3>& rgb)
{
    static constexpr char digits[] = "0123456789abcdef";
    std::string s = "#";
    for (const float v : rgb) {
        const float clamped = std::isfinite(v) ? std::fmin(std::fmax(v, 0.0f), 1.0f) : 0.0f;
        const int n = static_cast<int>(std::lround(clamped * 255.0f));
        s += digits[n / 16];
        s += digits[n % 16];
    }
    return s;
}

}  // namespace celkit::json_write
