// Clamp-to-edge 1D convolutions (see separable_cpu.hpp).
#include "separable_cpu.hpp"

#include <algorithm>

namespace celkit::ops::detail {

ImageF convolve_rows(const ImageF& image, std::span<const float> weights)
{
    const int w = image.width(), h = image.height();
    const int r = static_cast<int>(weights.size() / 2);
    ImageF out(w, h, image.channels());
    for (int c = 0; c < image.channels(); ++c)
        for (int y = 0; y < h; ++y) {
            const float* src = image.plane(c).data() + static_cast<std::size_t>(y) * w;
            float* dst = out.plane(c).data() + static_cast<std::size_t>(y) * w;
            for (int x = 0; x < w; ++x) {
                float acc = 0.0f;
                for (int k = 0; k <= 2 * r; ++k) acc += weights[k] * src[std::clamp(x - r + k, 0, w - 1)];
                dst[x] = acc;
            }
        }
    return out;
}

ImageF convolve_cols(const ImageF& image, std::span<const float> weights)
{
    const int w = image.width(), h = image.height();
    const int r = static_cast<int>(weights.size() / 2);
    ImageF out(w, h, image.channels(), 0.0f);
    for (int c = 0; c < image.channels(); ++c) {
        const float* src = image.plane(c).data();
        float* dst = out.plane(c).data();
        for (int y = 0; y < h; ++y) {
            float* row = dst + static_cast<std::size_t>(y) * w;
            for (int k = 0; k <= 2 * r; ++k) {  // row-wise accumulation keeps the inner loop contiguous
                const float* s = src + static_cast<std::size_t>(std::clamp(y - r + k, 0, h - 1)) * w;
                const float wk = weights[k];
                for (int x = 0; x < w; ++x) row[x] += wk * s[x];
            }
        }
    }
    return out;
}

}  // namespace celkit::ops::detail
