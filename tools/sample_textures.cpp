// The sample's textures (tools/sample_textures.hpp).
#include "sample_textures.hpp"

#include <array>
#include <cmath>

#include "sample_geometry.hpp"

namespace celkit::sample {

namespace {

// ---- textures (tileable: every pattern's period divides the tile) -------------------------------------

using Rgb = std::array<double, 3>;

Rgb mix(const Rgb& a, const Rgb& b, double t)
{
    return {sample::mix(a[0], b[0], t), sample::mix(a[1], b[1], t), sample::mix(a[2], b[2], t)};
}

void put(ImageF& image, int x, int y, const Rgb& c, double brightness = 1.0)
{
    for (int ch = 0; ch < 3; ++ch)
        image.at(x, y, ch) = static_cast<float>(clamp01(c[static_cast<std::size_t>(ch)] * brightness));
}

}  // namespace

// 2/2 twill: 16 warp and 16 weft threads of 4 px; each thread is rounded across and shaded where it dives.
ImageF cloth_texture()
{
    constexpr int size = 64, pitch = 4, threads = size / pitch;
    const Rgb warp{0.24, 0.55, 0.52}, weft{0.62, 0.83, 0.76};
    ImageF image(size, size, 3);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            const int i = x / pitch, j = y / pitch;
            const double u = (x % pitch + 0.5) / pitch, v = (y % pitch + 0.5) / pitch;
            const int phase = (i + j) % 4;
            const bool warp_up = phase < 2;
            const double across = warp_up ? u : v;  // across the visible thread
            const double along = warp_up ? (phase + v) / 2.0 : ((phase - 2) + u) / 2.0;
            const double shade = (0.74 + 0.26 * std::sin(std::numbers::pi * across)) *
                                 (0.86 + 0.14 * std::sin(std::numbers::pi * along));
            const double thread = 1.0 + 0.05 * hash_unit(warp_up ? i : j + threads, 0, 31);
            const double fibre = 1.0 + 0.025 * hash_unit(x, y, 32);
            put(image, x, y, warp_up ? warp : weft, shade * thread * fibre);
        }
    return image;
}

// fBm of periodic value noise (periods 4..32 lattice cells across the tile), mapped to denim blues.
ImageF noise_texture()
{
    constexpr int size = 128;
    const Rgb dark{0.16, 0.25, 0.43}, light{0.44, 0.58, 0.78};
    ImageF image(size, size, 3);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            double v = 0.0, amplitude = 0.5;
            for (int octave = 0, period = 4; octave < 4; ++octave, period *= 2, amplitude *= 0.5) {
                const double scale = static_cast<double>(period) / size;
                v += amplitude * value_noise(x * scale, y * scale, 40u + static_cast<std::uint32_t>(octave), period);
            }
            put(image, x, y, mix(dark, light, clamp01(0.5 + 0.9 * v)));
        }
    return image;
}

// Diagonal red and cream stripes (period 16 along x - y, against the twill of the cloth) with a thin navy line in the
// cream; 4x4 samples.
ImageF stripes_texture()
{
    constexpr int size = 64;
    const Rgb red{0.84, 0.31, 0.27}, cream{0.97, 0.91, 0.78}, navy{0.18, 0.22, 0.38};
    ImageF image(size, size, 3);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            Rgb sum{0, 0, 0};
            for (int sy = 0; sy < 4; ++sy)
                for (int sx = 0; sx < 4; ++sx) {
                    const double s = std::fmod(x + (sx + 0.5) / 4.0 - y - (sy + 0.5) / 4.0 + 64.0, 16.0);
                    const Rgb& c = s < 8.0 ? red : (std::abs(s - 12.0) < 1.4 ? navy : cream);
                    for (std::size_t ch = 0; ch < 3; ++ch) sum[ch] += c[ch] / 16.0;
                }
            put(image, x, y, sum);
        }
    return image;
}

// Red dots (radius 5) on yellow, rows 16 px apart, every other row shifted by 8 px.
ImageF dots_texture()
{
    constexpr int size = 64;
    const Rgb yellow{0.98, 0.80, 0.30}, red{0.88, 0.30, 0.22};
    ImageF image(size, size, 3);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            const Vec2 p{x + 0.5, y + 0.5};
            double d = 1e30;
            for (int row = -1; row <= 4; ++row)
                for (int col = -1; col <= 4; ++col) {
                    const Vec2 c{col * 16.0 + 8.0 + (row % 2 != 0 ? 8.0 : 0.0), row * 16.0 + 8.0};
                    d = std::min(d, length(p - c));
                }
            put(image, x, y, mix(yellow, red, clamp01(5.0 - d + 0.5)));
        }
    return image;
}

}  // namespace celkit::sample
