// GPU-resident planar images and their recorded transfers (see gpu_image.hpp).
#include "celkit/gpu/gpu_image.hpp"

#include <limits>

#include "celkit/gpu/context.hpp"
#include "celkit/gpu/recorder.hpp"

namespace celkit::gpu {

namespace {

VkDeviceSize bytes_for(Context& context, int w, int h, int c)
{
    if (w <= 0 || h <= 0 || c < 1 || c > 4) throw InvalidArgument("GPU image size must be positive with 1-4 channels");
    // May exceed maxStorageBufferRange: such images are filled by copies (banded operators), and a
    // dispatch that binds too much is refused by the recorder with the numbers.
    // Whole vec4s: kernels that read four pixels per lane (shaders/planar4.glsl) index the last
    // partial vec4 too.
    (void)context;
    return planar4_bytes(VkDeviceSize(w) * VkDeviceSize(h) * VkDeviceSize(c));
}

}  // namespace

GpuImage::GpuImage(Context& context, int width, int height, int channels)
    : width_(width), height_(height), channels_(channels),
      buffer_(context, bytes_for(context, width, height, channels),
              VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
              MemoryUsage::device_local)
{
}

void upload(Recorder& recorder, const GpuImage& dst, const ImageF& src)
{
    if (src.width() != dst.width() || src.height() != dst.height() || src.channels() != dst.channels())
        throw InvalidArgument("upload: image shape differs from the GPU image");
    recorder.upload(dst.buffer(), std::as_bytes(src.data()));
}

void download(Recorder& recorder, const GpuImage& src, ImageF& dst)
{
    if (dst.width() != src.width() || dst.height() != src.height() || dst.channels() != src.channels())
        dst = ImageF(src.width(), src.height(), src.channels());
    recorder.download(src.buffer(), std::as_writable_bytes(dst.data()));
}

}  // namespace celkit::gpu
