// The render's per-pixel passes between its solves on the GPU, so a frame's normals, rounding weights
// and coordinates never leave the device: each mirrors a CPU reference (render/normals.hpp,
// render/rounding.hpp) and is recorded into the frame's recording.
#pragma once

#include <vector>

#include "celkit/core/scene.hpp"
#include "celkit/gpu/gpu_image.hpp"
#include "celkit/gpu/recorder.hpp"

namespace celkit::render {

// Per label (shaded, textured) as the kernels read it: shaded = not transparent, textured = a texture label.
std::vector<float> surface_flags(const std::vector<Label>& scene_labels);

// complete_normals(): nxy (2 channels) -> normals (3 channels), labels one int32 per pixel.
void complete_normals_gpu(gpu::Recorder& rec, const gpu::Buffer& labels, const gpu::Buffer& flags,
                          const gpu::GpuImage& nxy, const gpu::GpuImage& normals);

// rounding_weights(): scale (1 channel, RoundingDomain::scale) and normals -> weights (2 channels).
void rounding_weights_gpu(gpu::Recorder& rec, const gpu::Buffer& labels, const gpu::Buffer& flags,
                          const gpu::GpuImage& scale, const gpu::GpuImage& normals, const gpu::GpuImage& weights);

// compose_coords() -> uv (2 channels). Without `rounded` the pixel centres stand for it (nothing was
// rounded); without `coords` the identity (frame 1).
void compose_coords_gpu(gpu::Recorder& rec, const gpu::Buffer& labels, const gpu::Buffer& flags,
                        const gpu::GpuImage* rounded, const gpu::GpuImage* coords, const gpu::GpuImage& uv);

}  // namespace celkit::render
