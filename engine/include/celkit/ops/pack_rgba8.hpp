// A planar float image as 8-bit RGBA for display (the viewer): v * scale + offset per channel (then
// sRGB-encoded for a colour pass), clamped
// to [0, 1] and rounded to 1/255 like the PNG writer; 1 channel as grey, 2 as (r, g, 0), 3 or 4 as rgb
// (a 4th channel ignored); alpha 255.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "celkit/core/image.hpp"
#include "celkit/gpu/gpu_image.hpp"
#include "celkit/gpu/memory.hpp"
#include "celkit/gpu/recorder.hpp"

namespace celkit::ops {

struct PackParams {
    float scale = 1.0f, offset = 0.0f;
    bool srgb = false;  // a linear colour pass: sRGB-encoded after scale and offset (core/color_space.hpp)
};

// CPU reference: per pixel (row-major) the bytes r, g, b, a.
std::vector<std::uint8_t> pack_rgba8_cpu(const ImageF& image, const PackParams& params = {});
// GPU: into `dst`, an R8G8B8A8_UNORM image of src's size.
void pack_rgba8_gpu(gpu::Recorder& rec, const gpu::GpuImage& src, gpu::Image2D& dst, const PackParams& params = {});

// A label pass shown as colours: label 0 black, others a fixed palette (label_color()).
std::array<std::uint8_t, 3> label_color(int label);
std::vector<std::uint8_t> pack_labels_rgba8_cpu(const ImageI32& labels);
// GPU: labels (int32 per pixel, width x height) into `dst` (R8G8B8A8_UNORM of that size).
void pack_labels_rgba8_gpu(gpu::Recorder& rec, const gpu::Buffer& labels, int width, int height, gpu::Image2D& dst);

}  // namespace celkit::ops
