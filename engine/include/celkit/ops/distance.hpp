// Distance transforms of a feature set (a binary mask): exact Euclidean distance in pixels between
// pixel centres (Felzenszwalb & Huttenlocher 2012, "Distance transforms of sampled functions": a
// column pass of 1D distances, then per row the lower envelope of parabolas), the coordinates of the
// nearest feature pixel, optionally signed; jump flooding on the GPU (Rong & Tan 2006, with a final
// step-1 pass: JFA+1) as the fast approximation; Borgefors 5-7-11 chamfer distance on the CPU (the
// cartoon-segmentation paper's), approximate: within about 2% of Euclidean.
//
// Conventions: distance(p) = min over feature pixels f of |p - f| (0 on features). Signed: features
// get -(distance to the nearest non-feature pixel), so the boundary is between -1 and +1. nearest(p) =
// (x, y) of a nearest feature pixel as floats (ties: any one of them; for a signed transform, inside
// the features, the nearest non-feature pixel). No feature pixel at all: InvalidArgument, or with
// `allow_empty` distances of +inf and nearest (-1, -1); likewise for the complement when signed.
#pragma once

#include <string>
#include <vector>

#include "celkit/core/image.hpp"
#include "celkit/ops/backend.hpp"

namespace celkit::gpu {
class Buffer;
class GpuImage;
class Recorder;
}  // namespace celkit::gpu

namespace celkit::ops {

enum class DistanceMethod { exact, jfa, chamfer };
DistanceMethod parse_distance_method(const std::string& name);  // "exact" | "jfa" | "chamfer"
const char* distance_method_name(DistanceMethod method);

struct DistanceParams {
    DistanceMethod method = DistanceMethod::exact;  // jfa: GPU only; chamfer: CPU only
    bool signed_distance = false;
    bool nearest = true;       // also compute the nearest-feature image
    bool allow_empty = false;  // no feature: +inf instead of an error
};

struct DistanceResult {
    ImageF distance;  // 1 channel, pixels
    ImageF nearest;   // 2 channels (x, y) when params.nearest, else empty
};

// Feature sets: grey luminance (io::to_luminance) below `threshold` (in [0, 1]); or any channel != 0.
ImageU8 features_below(const ImageF& image, float threshold);
ImageU8 features_nonzero(const ImageF& mask);

// `features`: 1 channel, non-zero = feature.
DistanceResult distance_transform(const ImageU8& features, const DistanceParams& params, const Exec& exec);
DistanceResult distance_transform_cpu(const ImageU8& features, const DistanceParams& params);
DistanceResult distance_transform_gpu(const ImageU8& features, const DistanceParams& params, gpu::Context& context,
                                      std::vector<gpu::PassTime>* pass_times = nullptr);

// The exact unsigned transform on device-resident data, recorded into `rec` (for pipelines that keep a
// frame on the GPU): `features` holds one byte per pixel of `distance` (non-zero = feature, 4 per
// 32-bit word); `distance` (1 channel) receives the distances, +inf everywhere without a feature.
// Nothing is read back.
void distance_transform_gpu(gpu::Recorder& rec, const gpu::Buffer& features, const gpu::GpuImage& distance);

}  // namespace celkit::ops
