// Laplacian of Gaussian, scale-normalised and with the sign convention of the cartoon papers (Sykora et
// al.): response = -sigma^2 * laplacian(G_sigma * I), so a dark outline on light paper responds
// negatively at its centre, and adding the response to the image sharpens it. Computed separably as
// -sigma^2 (g_y * (g''_x * I) + g''_y * (g_x * I)) with the weights of filter_kernels.hpp, clamp-to-edge.
//
// supersample = 4 evaluates the response on a grid four times denser than the input (Huertas-Medioni
// sub-pixel edges): the input is bilinearly interpolated at dense pixel centres, u = (X + 0.5)/4 - 0.5,
// and filtered there with sigma * 4 dense pixels, so sigma keeps its meaning in input pixels and the
// scale normalisation keeps response magnitudes comparable with supersample = 1.
#pragma once

#include <cstdint>

#include "celkit/core/image.hpp"
#include "celkit/gpu/gpu_image.hpp"
#include "celkit/ops/backend.hpp"

namespace celkit::ops {

struct LogParams {
    float sigma = 1.0f;   // in input pixels
    int supersample = 1;  // 1 or 4
    // GPU, supersample 4: input rows per band (0 = as many as one storage-buffer binding holds). Dense
    // grids larger than maxStorageBufferRange (128 MiB on lavapipe: 2048x2048 at 4x is 256 MiB) are
    // written in bands through windows of the output binding; same result.
    int gpu_band_rows = 0;
};

// Output size: input size times supersample; each channel filtered independently.
// CPU: fused, vectorised passes; supersample 4 folds the upsampling into polyphase kernels
// (filter_kernels.hpp, Polyphase4), so the unfiltered dense grid is never built.
ImageF log_filter_cpu(const ImageF& image, const LogParams& params);
// CPU reference of the conformance tests: upsample4x_cpu, then plain clamped 1D convolutions.
ImageF log_filter_reference(const ImageF& image, const LogParams& params);
void log_filter_gpu(gpu::Recorder& recorder, const gpu::GpuImage& src, const gpu::GpuImage& dst,
                    const LogParams& params);
ImageF log_filter(const ImageF& image, const LogParams& params, const Exec& exec);

// The 4x LoG (sigma in input pixels) of input rows [row0, row0 + dst.height() / 4) into dst (4W wide):
// equal to the same rows of the whole-image result (the taps clamp at the true image edges). Two
// passes, log4x_rows and log4x_cols, per band of band_rows input rows (0: as many as a binding holds).
void log4x_band_gpu(gpu::Recorder& recorder, const gpu::GpuImage& src, const gpu::GpuImage& dst, int row0, float sigma,
                    int band_rows = 0);

// Bilinear 4x super-resolution, the first step of supersample = 4 in the reference (exposed for tests
// and the segmentation, which keeps the dense intensity).
ImageF upsample4x_cpu(const ImageF& image);
void upsample4x_gpu(gpu::Recorder& recorder, const gpu::GpuImage& src, const gpu::GpuImage& dst);
// Input rows [row0, row0 + dst.height() / 4) only (dst is that band of the dense grid).
void upsample4x_band_gpu(gpu::Recorder& recorder, const gpu::GpuImage& src, const gpu::GpuImage& dst, int row0);

// The LoG-negative mask of outline detection: 1 where response < -threshold, else 0 (first channel).
// The threshold keeps float noise in flat areas (|response| ~ 1e-7) out of the mask.
struct LogMaskParams {
    float threshold = 1e-3f;  // finite, >= 0 (InvalidArgument otherwise)
};
void check_log_mask_params(const LogMaskParams& params);
ImageU8 log_negative_mask_cpu(const ImageF& response, const LogMaskParams& params);
// GPU: dst holds ceil(W*H/4) uints, four mask bytes each, in pixel order.
void log_negative_mask_gpu(gpu::Recorder& recorder, const gpu::GpuImage& response, const gpu::Buffer& dst,
                           const LogMaskParams& params);
ImageU8 log_negative_mask(const ImageF& response, const LogMaskParams& params, const Exec& exec);

}  // namespace celkit::ops
