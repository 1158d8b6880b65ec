// Adaptive flood fill (outline detection) and outline authentication (segment/outline.hpp). Explicit
// queues throughout, never recursion: one outline can span millions of dense pixels.
#include <algorithm>

#include "celkit/segment/outline.hpp"

namespace celkit::segment {

namespace {

float median_of(std::vector<float>& v)
{
    const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    return *mid;
}

// Calls f(n) for each 4-neighbour n of dense pixel p.
template <typename F>
void for_neighbours(int p, int w, int h, F&& f)
{
    const int x = p % w, y = p / w;
    if (x > 0) f(p - 1);
    if (x + 1 < w) f(p + 1);
    if (y > 0) f(p - w);
    if (y + 1 < h) f(p + w);
}

// A mask pixel with a brighter 4-neighbour outside the mask (by more than `step`): the LoG zero
// crossing on the light side of an outline passes between them. Zero crossings with a darker or equal
// neighbour outside lie inside the ink (the middle of a stroke wider than the LoG lobe, the interior
// of a dark fill) and say nothing about the outline's contrast.
bool at_outer_zero_crossing(const std::uint8_t* m, const float* intensity, int p, int w, int h, float step)
{
    bool zc = false;
    for_neighbours(p, w, h, [&](int n) { zc |= m[n] == 0 && intensity[n] > intensity[p] + step; });
    return zc;
}

void check_inputs(const OutlineInputs& in)
{
    const int w = in.intensity.width(), h = in.intensity.height();
    if (in.sharpened.width() != w || in.sharpened.height() != h || in.negative.width() != w ||
        in.negative.height() != h)
        throw InvalidArgument("outline fill: intensity, sharpened and mask shapes differ");
}

}  // namespace

Outlines detect_outlines(const OutlineInputs& in, const OutlineParams& params)
{
    check_inputs(in);
    const int w = in.intensity.width(), h = in.intensity.height();
    const std::size_t n = in.intensity.plane_size();
    const std::uint8_t* m = in.negative.data().data();
    const float* intensity = in.intensity.data().data();
    const float* sharpened = in.sharpened.data().data();
    Outlines out{ImageU8(w, h, 1), {}, {}, 0.0f};
    std::uint8_t* outline = out.mask.data().data();
    std::vector<std::uint8_t> visited(n, 0);
    std::vector<int> members, queue;
    std::vector<float> zc_intensity, zc_priority, all_priority;
    for (std::size_t start = 0; start < n; ++start) {
        if (!m[start] || visited[start]) continue;
        // The component: every mask pixel 4-connected to `start`.
        members.assign(1, static_cast<int>(start));
        visited[start] = 1;
        for (std::size_t i = 0; i < members.size(); ++i)
            for_neighbours(members[i], w, h, [&](int q) {
                if (m[q] && !visited[q]) {
                    visited[q] = 1;
                    members.push_back(q);
                }
            });
        if (static_cast<int>(members.size()) < params.min_area) continue;
        int seed = members.front();
        zc_intensity.clear();
        zc_priority.clear();
        for (int q : members) {
            if (intensity[q] < intensity[seed]) seed = q;
            if (at_outer_zero_crossing(m, intensity, q, w, h, params.zero_crossing_step)) {
                zc_intensity.push_back(intensity[q]);
                zc_priority.push_back(1.0f - sharpened[q]);
            }
        }
        if (zc_intensity.empty()) continue;  // no light side (the whole image, the inside of a dark fill)
        const float threshold = median_of(zc_intensity);
        // Contrast from the upper quartile: a line between a dark fill and a light one has only part
        // of its zero crossings on the light side.
        const auto upper = zc_intensity.begin() + static_cast<std::ptrdiff_t>(zc_intensity.size() * 3 / 4);
        std::nth_element(zc_intensity.begin(), upper, zc_intensity.end());
        const float contrast = *upper - intensity[seed];
        const bool dark_edge = contrast >= params.min_dark_contrast && contrast >= 0.5f * *upper;
        if (contrast < params.min_contrast && !dark_edge) continue;
        // Grow from the darkest pixel through the component while the intensity stays below threshold
        // (the mask is the component's closure, so staying in the mask stays in it).
        outline[seed] = 1;
        queue.assign(1, seed);
        int sharpest = seed;  // authentication starts where 1 - S is highest
        for (std::size_t i = 0; i < queue.size(); ++i) {
            const int p = queue[i];
            if (sharpened[p] < sharpened[sharpest]) sharpest = p;
            for_neighbours(p, w, h, [&](int q) {
                if (m[q] && !outline[q] && intensity[q] <= threshold) {
                    outline[q] = 1;
                    queue.push_back(q);
                }
            });
        }
        out.seeds.push_back(sharpest);
        out.stops.push_back(median_of(zc_priority));
        all_priority.push_back(out.stops.back());
    }
    out.stop_priority = all_priority.empty() ? 0.0f : median_of(all_priority);
    return out;
}

void authenticate_outlines(const OutlineInputs& in, Outlines& detected)
{
    check_inputs(in);
    const int w = in.intensity.width(), h = in.intensity.height();
    const std::uint8_t* m = in.negative.data().data();
    const float* sharpened = in.sharpened.data().data();
    ImageU8 mask(w, h, 1);
    std::uint8_t* queued = mask.data().data();
    if (detected.stops.size() != detected.seeds.size())
        throw InvalidArgument("authenticate_outlines: one stop priority per seed");
    std::vector<int> queue;
    // One fill per seed: each stays in its own mask component, so the fills never meet.
    for (std::size_t s = 0; s < detected.seeds.size(); ++s) {
        const int seed = detected.seeds[s];
        const float stop = detected.stops[s];
        if (queued[seed]) continue;
        queued[seed] = 1;
        queue.assign(1, seed);
        for (std::size_t i = 0; i < queue.size(); ++i) {
            const int p = queue[i];
            if (1.0f - sharpened[p] < stop) continue;  // queued (outline), not expanded
            for_neighbours(p, w, h, [&](int q) {
                if (m[q] && !queued[q]) {
                    queued[q] = 1;
                    queue.push_back(q);
                }
            });
        }
    }
    detected.mask = std::move(mask);
}

}  // namespace celkit::segment
