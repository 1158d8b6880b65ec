// A planar float image resident on the GPU: one storage buffer, channel c at element offset c*W*H,
// matching celkit::ImageF so uploads and readbacks are single copies.
#pragma once

#include <cstdint>

#include "celkit/core/image.hpp"
#include "celkit/gpu/memory.hpp"

namespace celkit::gpu {

class Context;
class Recorder;

class GpuImage {
public:
    GpuImage(Context& context, int width, int height, int channels);

    int width() const { return width_; }
    int height() const { return height_; }
    int channels() const { return channels_; }
    std::uint32_t plane_elements() const { return static_cast<std::uint32_t>(width_) * static_cast<std::uint32_t>(height_); }
    const Buffer& buffer() const { return buffer_; }

private:
    int width_, height_, channels_;
    Buffer buffer_;
};

// Bytes of a buffer of `elements` 32-bit values, rounded up to whole vec4s: what a buffer read or
// written four pixels per lane (shaders/planar4.glsl) must hold, e.g. a label pass; GpuImage's are.
constexpr VkDeviceSize planar4_bytes(std::uint64_t elements) { return (elements * 4 + 15) / 16 * 16; }

// Recorded copies; `download` fills `dst` (resized to the GPU image's shape) when the recorder submits.
void upload(Recorder& recorder, const GpuImage& dst, const ImageF& src);
void download(Recorder& recorder, const GpuImage& src, ImageF& dst);

}  // namespace celkit::gpu
