// CPU reference Gaussian blur: rows then columns with the shared weights.
#include "celkit/ops/filter_kernels.hpp"
#include "celkit/ops/gaussian_blur.hpp"
#include "separable_cpu.hpp"

namespace celkit::ops {

ImageF gaussian_blur_cpu(const ImageF& image, const GaussianParams& params)
{
    const std::vector<float> g = gaussian_weights(params.sigma);
    return detail::convolve_cols(detail::convolve_rows(image, g), g);
}

}  // namespace celkit::ops
