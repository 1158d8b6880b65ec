// Sampled 1D kernels shared by the CPU and GPU filters, so both paths convolve with the same weights.
//
// Gaussian: g[k] = exp(-k^2 / (2 sigma^2)) for |k| <= r = ceil(3 sigma), normalised to sum 1.
// LoG: both kernels over |k| <= ceil(4 sigma): the second derivative's fourth moment needs the longer
// tail (at 3 sigma the truncation inflates a by 3-11%, at 4 sigma by under 0.6%, for sigma 1-4).
// Second derivative: d[k] = -sigma^2 * a * (k^2 - b) * g[k] with b = sum k^2 g and a chosen so that
// sum d = 0 (a constant image gives exactly 0) and sum k^2 d / 2 = -sigma^2 (the response to x^2 is
// exactly -2 sigma^2, as for the continuous operator); for large sigma a -> 1/sigma^4 and d tends to the
// sampled continuous -sigma^2 g''.
#pragma once

#include <vector>

namespace celkit::ops {

// The GPU passes' windows (ops/filter_gpu.hpp), public for the benches' traffic model: the streaming
// column passes take radii up to kStreamColumnRadius, the 4x LoG's up to kLog4xStreamTaps taps per phase.
inline constexpr int kStreamColumnRadius = 8;
inline constexpr int kLog4xStreamTaps = 16;

inline constexpr float kMinSigma = 0.1f;    // below this every kernel is the identity to float precision
inline constexpr float kMaxSigma = 100.0f;  // radius 300 px; larger is almost surely a mistake

// InvalidArgument unless kMinSigma <= sigma <= kMaxSigma (NaN and infinities rejected).
void check_sigma(float sigma);
// ceil(3 sigma); sigma may exceed kMaxSigma here (dense-grid sigmas of the 4x LoG).
int filter_radius(float sigma);

std::vector<float> gaussian_weights(float sigma);

int log_radius(float sigma);

struct LogWeights {
    std::vector<float> smooth;  // g
    std::vector<float> second;  // d, already scaled by -sigma^2
};
LogWeights log_weights(float sigma);

// A dense-grid kernel c (2R+1 taps) applied after the bilinear 4x upsampling of log_filter.hpp, folded
// into one kernel per output phase: along one axis, dense sample 4i+s of c * upsample4x(I) equals
//   sum_{m=lo..hi} taps[s * count() + m - lo] * I[clamp(i + m)].
// Exact up to rounding (dense clamp-to-edge equals the upsampling's own clamping extended past the
// border), so the 4x LoG never materialises the unfiltered dense grid and filters with ~R/2 taps per
// phase instead of 2R+1 (CPU fast path and GPU kernels). Phases mirror: taps_s[m] = taps_{3-s}[-m].
struct Polyphase4 {
    int lo = 0, hi = 0;
    std::vector<float> taps;  // 4 phases x count(), phase-major
    int count() const { return hi - lo + 1; }
};
Polyphase4 polyphase4(const std::vector<float>& dense_kernel);

// The instruction set the CPU filters' inner loops run with here: "avx2+fma" or "baseline".
const char* cpu_filter_isa();

}  // namespace celkit::ops
