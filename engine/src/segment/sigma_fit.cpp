// Automatic LoG sigma for outline detection: scale selection over candidate sigmas (criterion in
// segment/outline.hpp). The candidate LoGs run on the chosen backend (ops/log_filter.hpp).
#include <algorithm>
#include <cmath>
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
    // Flank distance per candidate: past the edge of a line of width 2 sigma, with a pixel of margin.
    std::vector<int> flank(params.candidates.size());
    for (std::size_t k = 0; k < flank.size(); ++k)
        flank[k] = static_cast<int>(std::ceil(1.5f * params.candidates[k])) + 1;
    const ImageF& lum = luminance;
    auto at = [&](int x, int y) { return lum.at(std::clamp(x, 0, w - 1), std::clamp(y, 0, h - 1)); };
    std::vector<int> votes(params.candidates.size(), 0);
    long long total = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float v = best.at(x, y);
            if (v >= -params.min_response) continue;
            // A minimum across the line (rows or columns), strict on one side so that the constant
            // values along a line do not count: the centre of an outline, not its flanks.
            auto minimum = [v](float a, float b) { return (v < a && v <= b) || (v <= a && v < b); };
            // A line, not the dark side of a step edge: paper on both sides. (The best response of a
            // step edge is the same at every scale, sigma away from the edge, so its votes would
            // only measure the range of the candidates.) Contrast of a line ~ 2 |response|.
            const int r = flank[best_k.at(x, y)];
            const float centre = lum.at(x, y), rise = -params.line_contrast * v;
            auto line = [&](float a, float b) { return a - centre >= rise && b - centre >= rise; };
            const bool across_x =
                x > 0 && x + 1 < w && minimum(best.at(x - 1, y), best.at(x + 1, y)) && line(at(x - r, y), at(x + r, y));
            const bool across_y =
                y > 0 && y + 1 < h && minimum(best.at(x, y - 1), best.at(x, y + 1)) && line(at(x, y - r), at(x, y + r));
            if (!across_x && !across_y) continue;
            ++votes[best_k.at(x, y)];
            ++total;
        }
    if (total == 0) return params.fallback;
    // Votes at the largest candidate only bound the width from below (the response still grows
    // there); they decide only when the measured widths are too few.
    const std::size_t top = votes.size() - 1;
    const long long finite = total - votes[top];
    if (top == 0 || static_cast<double>(finite) < params.min_measured * static_cast<double>(total))
        return params.candidates[top];
    long long seen = 0;
    for (std::size_t k = 0; k < top; ++k) {
        seen += votes[k];
        if (static_cast<double>(seen) >= params.quantile * static_cast<double>(finite)) return params.candidates[k];
    }
    return params.candidates[top - 1];
}

}  // namespace celkit::segment
