// CPU LoG (fast fused passes, and the reference), 4x upsampling and the LoG-negative mask (definitions
// in log_filter.hpp).
#include <cmath>

#include "celkit/ops/filter_kernels.hpp"
#include "celkit/ops/log_filter.hpp"
#include "separable_cpu.hpp"
#include "separable_fast.hpp"

namespace celkit::ops {

namespace {

void check_supersample(int s)
{
    if (s != 1 && s != 4) throw InvalidArgument("LoG supersample must be 1 or 4 (got " + std::to_string(s) + ")");
}

ImageF log_response(const ImageF& image, float sigma)
{
    const LogWeights w = log_weights(sigma);
    const ImageF smooth_rows = detail::convolve_rows(image, w.smooth);
    const ImageF second_rows = detail::convolve_rows(image, w.second);
    ImageF out = detail::convolve_cols(second_rows, w.smooth);
    const ImageF cross = detail::convolve_cols(smooth_rows, w.second);
    for (std::size_t i = 0; i < out.data().size(); ++i) out.data()[i] += cross.data()[i];
    return out;
}

}  // namespace

ImageF upsample4x_cpu(const ImageF& image)
{
    const int w = image.width(), h = image.height();
    ImageF out(4 * w, 4 * h, image.channels());
    for (int c = 0; c < image.channels(); ++c)
        for (int y = 0; y < 4 * h; ++y) {
            const float v = (static_cast<float>(y) + 0.5f) / 4.0f - 0.5f;
            const int y0 = static_cast<int>(std::floor(v));
            const float fy = v - static_cast<float>(y0);
            for (int x = 0; x < 4 * w; ++x) {
                const float u = (static_cast<float>(x) + 0.5f) / 4.0f - 0.5f;
                const int x0 = static_cast<int>(std::floor(u));
                const float fx = u - static_cast<float>(x0);
                const float top = image.clamped(x0, y0, c) * (1 - fx) + image.clamped(x0 + 1, y0, c) * fx;
                const float bottom = image.clamped(x0, y0 + 1, c) * (1 - fx) + image.clamped(x0 + 1, y0 + 1, c) * fx;
                out.at(x, y, c) = top * (1 - fy) + bottom * fy;
            }
        }
    return out;
}

ImageF log_filter_cpu(const ImageF& image, const LogParams& params)
{
    check_sigma(params.sigma);
    check_supersample(params.supersample);
    const int s = params.supersample, w = image.width(), h = image.height();
    const LogWeights lw = log_weights(params.sigma * static_cast<float>(s));
    ImageF out(s * w, s * h, image.channels());
    for (int c = 0; c < image.channels(); ++c) {
        const float* src = image.plane(c).data();
        float* dst = out.plane(c).data();
        if (s == 1)
            detail::log_plane(src, dst, w, h, lw.smooth, lw.second);
        else
            detail::log4x_plane(src, dst, w, h, lw.smooth, lw.second);
    }
    return out;
}

ImageF log_filter_reference(const ImageF& image, const LogParams& params)
{
    check_sigma(params.sigma);
    check_supersample(params.supersample);
    if (params.supersample == 1) return log_response(image, params.sigma);
    return log_response(upsample4x_cpu(image), params.sigma * 4.0f);
}

void check_log_mask_params(const LogMaskParams& params)
{
    if (!(params.threshold >= 0.0f && std::isfinite(params.threshold)))
        throw InvalidArgument("LoG mask: the threshold must be finite and >= 0 (got " + std::to_string(params.threshold) + ")");
}

ImageU8 log_negative_mask_cpu(const ImageF& response, const LogMaskParams& params)
{
    check_log_mask_params(params);
    ImageU8 mask(response.width(), response.height(), 1);
    const auto r = response.plane(0);
    auto m = mask.plane(0);
    for (std::size_t i = 0; i < r.size(); ++i) m[i] = r[i] < -params.threshold ? 1 : 0;
    return mask;
}

}  // namespace celkit::ops
