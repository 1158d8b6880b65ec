// Where placement coordinates may lie (composition.cpp parses them, composer.cpp checks the ones only
// the sources can judge).
#pragma once

#include <string>

#include "celkit/compose/scribbles.hpp"
#include "core/json_read.hpp"

namespace celkit::compose {

// Placement coordinates must lie within kNear sizes of the image they refer to (the canvas for targets,
// the source for source scribbles, the canvas for a rigid fragment's new centre): farther off they are a
// typo or a fuzzed value, and floats that far out lose the precision the warp needs.
constexpr double kNear = 4.0;

inline bool near_image(double x, double y, int w, int h)
{
    return x >= -kNear * w && x <= (kNear + 1.0) * w && y >= -kNear * h && y <= (kNear + 1.0) * h;
}

inline void check_near(const Strip& pts, const std::string& path, int w, int h, const char* image)
{
    for (std::size_t i = 0; i < pts.size(); ++i)
        if (!near_image(pts[i][0], pts[i][1], w, h)) {
            // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "(" + std::string&&.
            std::string problem = "(";
            problem += json_read::float_text(pts[i][0]);
            problem += ", ";
            problem += json_read::float_text(pts[i][1]);
            problem += ") lies more than " + std::to_string(int(kNear)) + " image sizes outside the " + image + " (" +
                       std::to_string(w) + "x" + std::to_string(h) + ")";
            json_read::fail(json_read::index_path(path, i), problem);
        }
}

}  // namespace celkit::compose
