// Composition scribbles (compose/scribbles.hpp): arc-length parameterisation and adaptive chord pairs.
#include "celkit/compose/scribbles.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "celkit/core/error.hpp"

namespace celkit::compose {

namespace {

float distance(ops::Point2 a, ops::Point2 b)
{
    return std::hypot(b[0] - a[0], b[1] - a[1]);
}

// Distance from p to the line through a and b (to a when they coincide).
float off_chord(ops::Point2 p, ops::Point2 a, ops::Point2 b)
{
    const float dx = b[0] - a[0], dy = b[1] - a[1], len = std::hypot(dx, dy);
    if (len < 1e-6f) return distance(p, a);
    return std::abs((p[0] - a[0]) * dy - (p[1] - a[1]) * dx) / len;
}

// Arc-length fractions of a strip's vertices.
std::vector<float> vertex_params(const Strip& s)
{
    std::vector<float> t(s.size(), 0.0f);
    float total = 0.0f;
    for (std::size_t i = 1; i < s.size(); ++i) t[i] = total += distance(s[i - 1], s[i]);
    for (float& v : t) v /= total;
    return t;
}

}  // namespace

void check_strip(const Strip& strip, const char* what)
{
    if (strip.size() < 2) throw InvalidArgument(std::string(what) + ": needs at least 2 points");
    for (const auto& p : strip)
        if (!std::isfinite(p[0]) || !std::isfinite(p[1])) throw InvalidArgument(std::string(what) + ": not finite");
    if (!(strip_length(strip) > 1e-3f)) throw InvalidArgument(std::string(what) + ": has zero length");
}

float strip_length(const Strip& strip)
{
    float total = 0.0f;
    for (std::size_t i = 1; i < strip.size(); ++i) total += distance(strip[i - 1], strip[i]);
    return total;
}

ops::Point2 point_at(const Strip& strip, float t)
{
    const float target = std::clamp(t, 0.0f, 1.0f) * strip_length(strip);
    float walked = 0.0f;
    for (std::size_t i = 1; i < strip.size(); ++i) {
        const float len = distance(strip[i - 1], strip[i]);
        if (walked + len >= target && len > 0.0f) {
            const float f = std::clamp((target - walked) / len, 0.0f, 1.0f);
            return {strip[i - 1][0] + f * (strip[i][0] - strip[i - 1][0]),
                    strip[i - 1][1] + f * (strip[i][1] - strip[i - 1][1])};
        }
        walked += len;
    }
    return strip.back();
}

std::vector<ops::FeatureLinePair> correspond(const Strip& source, const Strip& target, const CorrespondParams& params)
{
    check_strip(source, "source scribble");
    check_strip(target, "target scribble");
    if (!(params.tolerance > 0.0f) || params.max_pairs < 1)
        throw InvalidArgument("correspond: tolerance must be > 0 and max_pairs >= 1");
    // Candidate split parameters: both strips' vertices and a fine uniform sampling.
    std::vector<float> candidates = vertex_params(source);
    const std::vector<float> tv = vertex_params(target);
    candidates.insert(candidates.end(), tv.begin(), tv.end());
    for (int k = 1; k < 256; ++k) candidates.push_back(static_cast<float>(k) / 256.0f);
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());

    std::vector<ops::Point2> at_source, at_target;  // the strips at the candidates
    for (const float t : candidates) {
        at_source.push_back(point_at(source, t));
        at_target.push_back(point_at(target, t));
    }
    std::vector<float> cuts{0.0f, 1.0f};
    struct Worst {
        float deviation = 0.0f, at = 0.0f;
    };
    auto worst_in = [&](float t0, float t1) {
        Worst w;
        const ops::Point2 s0 = point_at(source, t0), s1 = point_at(source, t1);
        const ops::Point2 g0 = point_at(target, t0), g1 = point_at(target, t1);
        for (std::size_t k = 0; k < candidates.size(); ++k) {
            if (candidates[k] <= t0 || candidates[k] >= t1) continue;
            const float d = std::max(off_chord(at_source[k], s0, s1), off_chord(at_target[k], g0, g1));
            if (d > w.deviation) w = {d, candidates[k]};
        }
        return w;
    };
    std::vector<Worst> worst_of{worst_in(0.0f, 1.0f)};  // per interval [cuts[i], cuts[i + 1]]
    while (static_cast<int>(cuts.size()) - 1 < params.max_pairs) {
        const auto it = std::max_element(worst_of.begin(), worst_of.end(),
                                         [](const Worst& a, const Worst& b) { return a.deviation < b.deviation; });
        if (it->deviation <= params.tolerance) break;
        const std::size_t i = static_cast<std::size_t>(it - worst_of.begin());
        const float at = it->at;
        cuts.insert(cuts.begin() + static_cast<std::ptrdiff_t>(i) + 1, at);
        worst_of[i] = worst_in(cuts[i], at);
        worst_of.insert(worst_of.begin() + static_cast<std::ptrdiff_t>(i) + 1, worst_in(at, cuts[i + 2]));
    }
    std::vector<ops::FeatureLinePair> pairs;
    for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
        const ops::FeatureLinePair pair{point_at(source, cuts[i]), point_at(source, cuts[i + 1]), point_at(target, cuts[i]),
                                        point_at(target, cuts[i + 1])};
        // A chord of (near) zero length on either side carries no direction: drop it.
        if (distance(pair.source_p, pair.source_q) > 1e-3f && distance(pair.target_p, pair.target_q) > 1e-3f)
            pairs.push_back(pair);
    }
    if (pairs.empty()) throw InvalidArgument("correspond: the scribbles give no usable feature line");
    return pairs;
}

}  // namespace celkit::compose
