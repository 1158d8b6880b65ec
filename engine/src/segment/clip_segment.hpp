// Clipping of a segment to the box [0, w) x [0, h) (Liang-Barsky), for the rasterizers of selections
// and cuts: far-off coordinates cost no steps and reach no int conversion.
#pragma once

#include <algorithm>
#include <cmath>

namespace celkit::segment {

// The segment (x0, y0)-(x1, y1); on return [t0, t1] is the parameter range inside the box. False when
// no part of it is inside (or it is not finite).
inline bool clip_segment(double x0, double y0, double x1, double y1, double w, double h, double& t0, double& t1)
{
    const double dx = x1 - x0, dy = y1 - y0;
    if (!std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(dx) || !std::isfinite(dy)) return false;
    t0 = 0.0, t1 = 1.0;
    bool inside = true;
    auto clip = [&](double p, double q) {
        if (p == 0.0) {
            inside = inside && q >= 0.0;
            return;
        }
        const double r = q / p;
        if (p < 0.0)
            t0 = std::max(t0, r);
        else
            t1 = std::min(t1, r);
    };
    clip(-dx, x0), clip(dx, w - x0), clip(-dy, y0), clip(dy, h - y0);
    return inside && t0 <= t1;
}

}  // namespace celkit::segment
