// CPU reference of the dense outline inputs (segment/outline.hpp): I, S = I + R, R < -threshold.
#include "celkit/ops/log_filter.hpp"
#include "celkit/segment/outline.hpp"

namespace celkit::segment {

OutlineInputs outline_inputs_cpu(const ImageF& luminance, const OutlineInputParams& params)
{
    if (luminance.channels() != 1) throw InvalidArgument("outline inputs: luminance must have one channel");
    OutlineInputs out;
    out.intensity = params.supersample == 4 ? ops::upsample4x_cpu(luminance) : luminance;
    const ImageF response = ops::log_filter_cpu(luminance, {params.sigma, params.supersample});
    out.sharpened = ImageF(response.width(), response.height(), 1);
    out.negative = ImageU8(response.width(), response.height(), 1);
    const auto i = out.intensity.data();
    const auto r = response.data();
    for (std::size_t p = 0; p < r.size(); ++p) {
        out.sharpened.data()[p] = i[p] + r[p];
        out.negative.data()[p] = r[p] < -params.threshold ? 1 : 0;
    }
    return out;
}

}  // namespace celkit::segment
