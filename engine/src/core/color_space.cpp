// Colour encoding (core/color_space.hpp).
#include "celkit/core/color_space.hpp"

#include <algorithm>
#include <cmath>

namespace celkit {

float srgb_to_linear(float v)
{
    return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}

float linear_to_srgb(float v)
{
    return !(v > 0.0031308f) ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;  // NaN stays NaN
}

std::array<float, 3> srgb_to_linear(const std::array<float, 3>& c)
{
    return {srgb_to_linear(c[0]), srgb_to_linear(c[1]), srgb_to_linear(c[2])};
}

namespace {

template <float (*F)(float)>
ImageF map_colour(ImageF image)
{
    const int colour = image.channels() == 2 || image.channels() == 4 ? image.channels() - 1 : image.channels();
    for (int c = 0; c < colour; ++c) {
        const auto p = image.plane(c);
        std::transform(p.begin(), p.end(), p.begin(), F);
    }
    return image;
}

}  // namespace

ImageF srgb_to_linear(ImageF encoded)
{
    return map_colour<static_cast<float (*)(float)>(srgb_to_linear)>(std::move(encoded));
}

ImageF linear_to_srgb(ImageF linear)
{
    return map_colour<static_cast<float (*)(float)>(linear_to_srgb)>(std::move(linear));
}

}  // namespace celkit
