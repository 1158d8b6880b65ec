// Separable Gaussian blur, 1-4 channels, sigma in pixels, radius ceil(3 sigma), clamp-to-edge borders
// (weights in filter_kernels.hpp).
#pragma once

#include "celkit/core/image.hpp"
#include "celkit/gpu/gpu_image.hpp"
#include "celkit/ops/backend.hpp"

namespace celkit::ops {

struct GaussianParams {
    float sigma = 1.0f;
};

// CPU: fused, vectorised passes (ops/separable_fast.hpp).
ImageF gaussian_blur_cpu(const ImageF& image, const GaussianParams& params);
// CPU reference of the conformance tests: plain clamped 1D convolutions (separable_cpu.hpp).
ImageF gaussian_blur_reference(const ImageF& image, const GaussianParams& params);
// GPU path on resident images (dst has src's shape; may not alias src); records two passes.
void gaussian_blur_gpu(gpu::Recorder& recorder, const gpu::GpuImage& src, const gpu::GpuImage& dst,
                       const GaussianParams& params);
// Either backend, host image in and out (one upload, one submit, one readback on the GPU).
ImageF gaussian_blur(const ImageF& image, const GaussianParams& params, const Exec& exec);

}  // namespace celkit::ops
