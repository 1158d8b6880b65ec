// CPU Gaussian blur: the fast fused passes, and the reference (rows then columns with the shared weights).
#include "celkit/ops/filter_kernels.hpp"
#include "celkit/ops/gaussian_blur.hpp"
#include "separable_cpu.hpp"
#include "separable_fast.hpp"

namespace celkit::ops {

ImageF gaussian_blur_cpu(const ImageF& image, const GaussianParams& params)
{
    const std::vector<float> g = gaussian_weights(params.sigma);
    ImageF out(image.width(), image.height(), image.channels());
    for (int c = 0; c < image.channels(); ++c)
        detail::symmetric_filter_plane(image.plane(c).data(), out.plane(c).data(), image.width(), image.height(), g);
    return out;
}

ImageF gaussian_blur_reference(const ImageF& image, const GaussianParams& params)
{
    const std::vector<float> g = gaussian_weights(params.sigma);
    return detail::convolve_cols(detail::convolve_rows(image, g), g);
}

}  // namespace celkit::ops
