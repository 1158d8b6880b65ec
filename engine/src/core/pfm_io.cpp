// Portable float map (PFM): "PF" (RGB) or "Pf" (grey), width, height, and a scale whose sign gives the
// byte order (negative: little-endian), then 32-bit float rows from the BOTTOM of the image up.
// Reference: Paul Debevec's HDRShop notes, http://www.pauldebevec.com/Research/HDR/PFM/
#include <bit>
#include <charconv>
#include <cmath>

#include "codecs.hpp"

namespace celkit::io::detail {
namespace {

bool is_space(unsigned char c)
{
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

class HeaderParser {
public:
    HeaderParser(const std::string& name, std::span<const unsigned char> bytes) : name_(name), bytes_(bytes) {}

    IoError corrupt(const std::string& what) const
    {
        return IoError(name_ + ": corrupt or truncated PFM file (" + what + ")");
    }

    void skip_space(const char* after)
    {
        if (pos_ >= bytes_.size() || !is_space(bytes_[pos_]))
            throw corrupt(std::string("expected whitespace after the ") + after);
        while (pos_ < bytes_.size() && is_space(bytes_[pos_])) ++pos_;
    }

    // Accumulation stops past max_dimension, so a 40-digit width cannot overflow.
    std::int64_t read_size(const char* what)
    {
        const std::size_t start = pos_;
        std::int64_t value = 0;
        while (pos_ < bytes_.size() && bytes_[pos_] >= '0' && bytes_[pos_] <= '9') {
            if (value <= max_dimension) value = value * 10 + (bytes_[pos_] - '0');
            ++pos_;
        }
        if (pos_ == start) throw corrupt(std::string(what) + " is not a non-negative integer");
        return value;
    }

    float read_scale()
    {
        const std::size_t start = pos_;
        while (pos_ < bytes_.size() && !is_space(bytes_[pos_]) && pos_ - start < 64) ++pos_;
        const char* first = reinterpret_cast<const char*>(bytes_.data() + start);
        const char* last = reinterpret_cast<const char*>(bytes_.data() + pos_);
        float scale = 0.0f;
        const auto [end, ec] = std::from_chars(first, last, scale);
        if (ec != std::errc() || end != last || scale == 0.0f || !std::isfinite(scale))
            throw corrupt("scale is not a non-zero number");
        return scale;
    }

    std::size_t& pos() { return pos_; }

private:
    const std::string& name_;
    std::span<const unsigned char> bytes_;
    std::size_t pos_ = 0;
};

}  // namespace

LoadedImage decode_pfm(const std::string& name, std::span<const unsigned char> bytes)
{
    if (bytes.size() < 2 || bytes[0] != 'P' || (bytes[1] != 'F' && bytes[1] != 'f'))
        throw IoError(name + ": corrupt or truncated PFM file (does not start with PF or Pf)");
    const int channels = bytes[1] == 'F' ? 3 : 1;

    HeaderParser parser(name, bytes);
    std::size_t& pos = parser.pos();
    pos = 2;
    parser.skip_space("magic number");
    const std::int64_t width = parser.read_size("width");
    parser.skip_space("width");
    const std::int64_t height = parser.read_size("height");
    parser.skip_space("height");
    const bool little_endian = parser.read_scale() < 0.0f;
    if (pos >= bytes.size() || !is_space(bytes[pos])) throw parser.corrupt("header does not end after the scale");
    ++pos;
    check_dimensions(name, width, height);

    // Sizes are capped above, so this product cannot overflow.
    const std::size_t expected = static_cast<std::size_t>(width * height * channels) * 4;
    // Tolerate a CRLF header end, written by some Windows tools.
    if (bytes.size() - pos == expected + 1 && bytes[pos - 1] == '\r' && bytes[pos] == '\n') ++pos;
    if (bytes.size() - pos != expected)
        throw parser.corrupt("header says " + std::to_string(width) + "x" + std::to_string(height) + "x" +
                             std::to_string(channels) + " (" + std::to_string(expected) +
                             " bytes of pixels) but the file holds " + std::to_string(bytes.size() - pos));

    LoadedImage result{ImageF(static_cast<int>(width), static_cast<int>(height), channels), 32, FileFormat::pfm};
    ImageF& image = result.pixels;
    const unsigned char* p = bytes.data() + pos;
    for (int y = image.height() - 1; y >= 0; --y) {
        for (int x = 0; x < image.width(); ++x) {
            for (int c = 0; c < channels; ++c, p += 4) {
                const std::uint32_t bits = little_endian ? std::uint32_t{p[0]} | std::uint32_t{p[1]} << 8 |
                                                               std::uint32_t{p[2]} << 16 | std::uint32_t{p[3]} << 24
                                                         : std::uint32_t{p[3]} | std::uint32_t{p[2]} << 8 |
                                                               std::uint32_t{p[1]} << 16 | std::uint32_t{p[0]} << 24;
                image.at(x, y, c) = std::bit_cast<float>(bits);
            }
        }
    }
    return result;
}

std::vector<unsigned char> encode_pfm(const ImageF& image)
{
    const std::string header = std::string(image.channels() == 3 ? "PF" : "Pf") + "\n" + std::to_string(image.width()) +
                               " " + std::to_string(image.height()) + "\n-1.0\n";
    std::vector<unsigned char> out(header.begin(), header.end());
    out.reserve(header.size() + image.data().size() * 4);
    for (int y = image.height() - 1; y >= 0; --y) {
        for (int x = 0; x < image.width(); ++x) {
            for (int c = 0; c < image.channels(); ++c) {
                const auto bits = std::bit_cast<std::uint32_t>(image.at(x, y, c));
                for (int shift = 0; shift < 32; shift += 8) out.push_back(static_cast<unsigned char>(bits >> shift));
            }
        }
    }
    return out;
}

}  // namespace celkit::io::detail
