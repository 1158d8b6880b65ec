// The fast CPU path of the separable filters (Gaussian, LoG, 4x LoG), one plane at a time, clamp-to-edge
// borders, float accumulation. Rows are filtered into a ring of 2r+1 rows that the column stage reads
// in place (the intermediate image never leaves the caches); both stages sweep whole rows along x so
// the inner loops auto-vectorise, and symmetric kernels fold their taps (w_k (a[x-k] + a[x+k])).
// Same sums as separable_cpu.hpp up to rounding (other order, FMA where the target has it); the 4x LoG
// folds the bilinear upsampling into polyphase kernels (filter_kernels.hpp, Polyphase4).
#pragma once

#include <span>

namespace celkit::ops::detail {

// dst = k_y * (k_x * src) with the same symmetric kernel of 2r+1 taps on both axes.
void symmetric_filter_plane(const float* src, float* dst, int width, int height, std::span<const float> kernel);

// dst = smooth_y * (second_x * src) + second_y * (smooth_x * src): the LoG of log_filter.hpp.
void log_plane(const float* src, float* dst, int width, int height, std::span<const float> smooth,
               std::span<const float> second);

// The same LoG on the 4x dense grid of upsample4x (dst is 4W x 4H), with the dense-grid kernels.
void log4x_plane(const float* src, float* dst, int width, int height, std::span<const float> smooth,
                 std::span<const float> second);

}  // namespace celkit::ops::detail
