// Display packing (ops/pack_rgba8.hpp): the CPU reference.
#include "celkit/ops/pack_rgba8.hpp"

#include <cmath>

#include "celkit/core/error.hpp"

namespace celkit::ops {

namespace {

std::uint8_t quantise(float v)
{
    if (!(v > 0.0f)) return 0;
    if (v >= 1.0f) return 255;
    return static_cast<std::uint8_t>(std::lround(v * 255.0f));
}

void check_channels(int channels)
{
    if (channels < 1 || channels > 4) throw InvalidArgument("pack_rgba8: need 1-4 channels");
}

}  // namespace

std::vector<std::uint8_t> pack_rgba8_cpu(const ImageF& image, const PackParams& params)
{
    check_channels(image.channels());
    const std::size_t n = image.plane_size();
    std::vector<std::uint8_t> out(n * 4);
    for (std::size_t i = 0; i < n; ++i) {
        float v[3];
        for (int c = 0; c < 3; ++c) {
            const int src = image.channels() == 1 ? 0 : c;
            v[c] = image.channels() == 2 && c == 2 ? 0.0f : image.plane(src)[i] * params.scale + params.offset;
        }
        for (int c = 0; c < 3; ++c) out[i * 4 + static_cast<std::size_t>(c)] = quantise(v[c]);
        out[i * 4 + 3] = 255;
    }
    return out;
}

}  // namespace celkit::ops
