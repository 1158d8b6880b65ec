// Automatic LoG sigma for outline detection: scale selection over candidate sigmas (criterion in
// segment/outline.hpp). The candidate LoGs run on the chosen backend (ops/log_filter.hpp).
#include <algorithm>
#include <limits>

#include "celkit/ops/log_filter.hpp"
#include "celkit/segment/outline.hpp"

namespace celkit::segment {

float fit_sigma(const ImageF& luminance, const SigmaFitParams& params, const ops::Exec& exec)
{
    if (params.candidates.empty()) throw InvalidArgument("sigma fit: no candidate sigmas");
    const int w = luminance.width(), h = luminance.height();
    ImageF best(w, h, 1, std::numeric_limits<float>::max());
    Image<std::uint8_t> best_k(w, h, 1);
    for (std::size_t k = 0; k < params.candidates.size(); ++k) {
        const ImageF r = ops::log_filter(luminance, {params.candidates[k], 1}, exec);
        for (std::size_t p = 0; p < r.data().size(); ++p)
            if (r.data()[p] < best.data()[p]) {
                best.data()[p] = r.data()[p];
                best_k.data()[p] = static_cast<std::uint8_t>(k);
            }
    }
    std::vector<int> votes(params.candidates.size(), 0);
    long long total = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float v = best.at(x, y);
            if (v >= -params.min_response) continue;
            // A minimum across the line (rows or columns), strict on one side so that the constant
            // values along a line do not count: the centre of an outline, not its flanks.
            auto minimum = [v](float a, float b) { return (v < a && v <= b) || (v <= a && v < b); };
            const bool across_x = x > 0 && x + 1 < w && minimum(best.at(x - 1, y), best.at(x + 1, y));
            const bool across_y = y > 0 && y + 1 < h && minimum(best.at(x, y - 1), best.at(x, y + 1));
            if (!across_x && !across_y) continue;
            ++votes[best_k.at(x, y)];
            ++total;
        }
    if (total == 0) return params.fallback;
    long long seen = 0;
    for (std::size_t k = 0; k < votes.size(); ++k) {
        seen += votes[k];
        if (2 * seen >= total) return params.candidates[k];
    }
    return params.candidates.back();
}

}  // namespace celkit::segment
