// Display packing (ops/pack_rgba8.hpp): the CPU reference.
#include "celkit/ops/pack_rgba8.hpp"

#include <cmath>

#include "celkit/core/color_space.hpp"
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
            if (params.srgb) v[c] = linear_to_srgb(v[c]);
        }
        for (int c = 0; c < 3; ++c) out[i * 4 + static_cast<std::size_t>(c)] = quantise(v[c]);
        out[i * 4 + 3] = 255;
    }
    return out;
}

// Golden-angle hues at two brightnesses: neighbouring indices far apart in colour. The GPU kernel
// (shaders/pack_labels.comp) computes the same integers.
std::array<std::uint8_t, 3> label_color(int label)
{
    if (label <= 0) return {0, 0, 0};
    const std::uint32_t hue = (static_cast<std::uint32_t>(label) * 137u) % 360u;  // degrees
    const std::uint32_t v = label % 2 ? 255u : 170u;
    // HSV with saturation 0.7 in integer steps of the 60-degree sectors.
    const std::uint32_t sector = hue / 60u, f = (hue % 60u) * 255u / 60u;
    const std::uint32_t p = v * 77u / 255u, q = v * (255u - 178u * f / 255u) / 255u, t = v * (255u - 178u * (255u - f) / 255u) / 255u;
    std::uint32_t r = v, g = t, b = p;
    switch (sector) {
        case 0: r = v, g = t, b = p; break;
        case 1: r = q, g = v, b = p; break;
        case 2: r = p, g = v, b = t; break;
        case 3: r = p, g = q, b = v; break;
        case 4: r = t, g = p, b = v; break;
        default: r = v, g = p, b = q; break;
    }
    return {static_cast<std::uint8_t>(r), static_cast<std::uint8_t>(g), static_cast<std::uint8_t>(b)};
}

std::vector<std::uint8_t> pack_labels_rgba8_cpu(const ImageI32& labels)
{
    std::vector<std::uint8_t> out(labels.plane_size() * 4);
    for (std::size_t i = 0; i < labels.plane_size(); ++i) {
        const std::array<std::uint8_t, 3> c = label_color(labels.data()[i]);
        out[i * 4] = c[0], out[i * 4 + 1] = c[1], out[i * 4 + 2] = c[2], out[i * 4 + 3] = 255;
    }
    return out;
}

}  // namespace celkit::ops
