// The bundled character sample's rasteriser (sample_raster.hpp).
#include "sample_raster.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

namespace celkit::sample {

namespace {

// Ink coverage of a stroke of `width` at distance `d` from its centre line: a smooth 1-px edge.
double stroke_coverage(double d, double width)
{
    return smooth(clamp01(width * 0.5 - d + 0.5));
}

// Distance to a polyline and the normalised arc length of the nearest point.
std::pair<double, double> polyline_distance(Vec2 p, const std::vector<Vec2>& pts)
{
    double total = 0.0;
    for (std::size_t i = 1; i < pts.size(); ++i) total += length(pts[i] - pts[i - 1]);
    double best = 1e30, best_s = 0.0, run = 0.0;
    for (std::size_t i = 1; i < pts.size(); ++i) {
        const Vec2 e = pts[i] - pts[i - 1];
        const double seg = length(e);
        const double h = seg > 0.0 ? clamp01(dot(p - pts[i - 1], e) / (seg * seg)) : 0.0;
        const double d = length(p - pts[i - 1] - e * h);
        if (d < best) {
            best = d;
            best_s = total > 0.0 ? (run + h * seg) / total : 0.5;
        }
        run += seg;
    }
    return {best, best_s};
}

}  // namespace

Frame::Frame(std::vector<Part> parts_in) : parts(std::move(parts_in))
{
    for (std::size_t i = 0; i < parts.size(); ++i) all_parts.push_back(i);
    // Cut-off at the tile centre: 12 px plus the half diagonal (11.3 px) twice over, as the wobbled,
    // bent distances change by up to ~1.3 px per px (the shape distances are 1-Lipschitz or close).
    const double reach = 12.0 + 2.0 * tile * std::numbers::sqrt2 / 2.0;
    for (int ty = 0; ty < tiles_y; ++ty)
        for (int tx = 0; tx < tiles_x; ++tx) {
            const Vec2 centre{(tx + 0.5) * tile, (ty + 0.5) * tile};
            auto& list = tile_parts.emplace_back();
            for (std::size_t i = 0; i < parts.size(); ++i)
                if (parts[i].distance(parts[i].rest_point(centre)) <= reach) list.push_back(i);
        }
}

Rendered render(const Frame& frame)
{
    Rendered out{ImageF(frame_width, frame_height, 1, 1.0f), ImageF(frame_width, frame_height, 1, 0.0f),
                 std::vector<int>(static_cast<std::size_t>(frame_width) * frame_height, -1)};
    std::vector<double> d(frame.parts.size());
    std::vector<Vec2> local(frame.parts.size());
    for (int y = 0; y < frame_height; ++y)
        for (int x = 0; x < frame_width; ++x) {
            const Vec2 p{x + 0.5, y + 0.5};
            const auto& candidates = frame.candidates(p);
            double all = 1e30;
            for (const std::size_t i : candidates) {
                local[i] = frame.parts[i].rest_point(p);
                d[i] = frame.parts[i].distance(local[i]);
                all = std::min(all, d[i]);
            }
            if (all > 12.0) continue;  // far from the character: paper
            double ink = 0.0;
            int top = -1;
            for (const std::size_t i : candidates) {
                const Part& part = frame.parts[i];
                if (d[i] > 8.0) continue;
                const Vec2 q = local[i];
                ink *= 1.0 - clamp01(0.5 - d[i]);  // the part's paper hides what lies behind it
                if (d[i] < 0.0) top = static_cast<int>(i);
                // Outer contour (no other part around) 4-5 px, inner contours 2-3 px, +-14% noise.
                const double outer = clamp01(1.0 + (all - d[i]) / 6.0);
                const double noise = value_noise(q.x / 23.0, q.y / 23.0, part.seed + 100);
                const double width = std::clamp(mix(2.4, 4.5, outer) * (1.0 + 0.14 * noise), 2.0, 5.0);
                double cover = stroke_coverage(std::abs(d[i]), width);
                for (const auto& [g, tangent] : part.gap_frames) {
                    const Vec2 r = q - g;
                    if (std::abs(dot(r, Vec2{-tangent.y, tangent.x})) < 8.0)
                        cover *= smooth(clamp01(std::abs(dot(r, tangent)) - 1.25 + 0.5));
                }
                ink = std::max(ink, cover);
                for (std::size_t k = 0; k < part.strokes.size(); ++k) {
                    const auto& box = part.stroke_boxes[k];
                    if (q.x < box[0] || q.y < box[1] || q.x > box[2] || q.y > box[3]) continue;
                    const Stroke& s = part.strokes[k];
                    const auto [dist, along] = polyline_distance(q, s.points);
                    const double taper = 0.35 + 0.65 * std::sin(std::numbers::pi * along);
                    ink = std::max(ink, stroke_coverage(dist, s.width * taper + 0.3));
                }
                for (const Shape& b : part.blobs) ink = std::max(ink, smooth(clamp01(0.5 - b(q))));
            }
            out.art.at(x, y) = static_cast<float>(1.0 - ink);
            out.truth.at(x, y) = static_cast<float>(top < 0 ? paper : frame.parts[static_cast<std::size_t>(top)].label);
            out.owner[static_cast<std::size_t>(y) * frame_width + x] = top;
        }
    return out;
}

}  // namespace celkit::sample
