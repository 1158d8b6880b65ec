// Region colours of segmentation (Sykora et al. 2005, section 2.3): CIELab conversion and global
// mean-shift clustering (Comaniciu-Meer), so regions painted with one colour come out with exactly one
// colour despite noise and anti-aliasing. Mean shift runs on the CPU over one sample per region (its
// median colour, weighted by area): a few thousand points, where a GPU pass would cost more to set up.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "celkit/core/image.hpp"

namespace celkit::segment {

using Lab = std::array<float, 3>;  // L* in [0,100], a*, b*

// sRGB in [0,1] (the stored values of 8/16-bit files), D65 white.
Lab srgb_to_lab(const std::array<float, 3>& rgb);
std::array<float, 3> lab_to_srgb(const Lab& lab);  // clamped to [0,1]
// Per pixel: 1 channel grey, 2 grey + alpha, 3 RGB, 4 RGBA; alpha composites over white paper first
// (as io::to_luminance). Three planes L*, a*, b*.
ImageF to_lab(const ImageF& image);

// Flat kernel of radius `bandwidth` (Lab units, i.e. delta E 1976): each point moves to the weighted
// mean of the points within the bandwidth until it moves less than 1e-3 bandwidth; converged points
// within bandwidth / 2 of a mode share it. Default 8: noise of a few delta E and anti-aliasing stay
// inside one mode, distinct cartoon colours (usually > 10 apart) stay apart.
struct MeanShiftParams {
    float bandwidth = 8.0f;
    int max_iterations = 100;
};
struct Clusters {
    std::vector<int> of_point;  // cluster index per input point
    std::vector<Lab> modes;     // cluster colours, heaviest cluster first
};
Clusters mean_shift(std::span<const Lab> points, std::span<const float> weights, const MeanShiftParams& params);

}  // namespace celkit::segment
