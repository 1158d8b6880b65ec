// Display packing (ops/pack_rgba8.hpp): the GPU pass (shaders/pack_rgba8.comp).
#include "celkit/core/error.hpp"
#include "celkit/gpu/kernel.hpp"
#include "celkit/shaders/pack_rgba8.spv.h"
#include "celkit/shaders/pack_labels.spv.h"
#include "celkit/ops/pack_rgba8.hpp"

namespace celkit::ops {

// The kernels of this pass, declared beside it (shaders/pack_rgba8*.comp).
namespace {
constexpr gpu::BindingKind B = gpu::BindingKind::storage_buffer;
namespace k {

// Display packing (ops/pack_rgba8.hpp, shaders/pack_rgba8.comp).
struct PackPush {
    std::int32_t width, height, channels, srgb;
    float scale, offset, pad1, pad2;
};
static_assert(sizeof(PackPush) == 32);
struct PackLabelsPush {
    std::int32_t width, height, pad0, pad1;
};
static_assert(sizeof(PackLabelsPush) == 16);

// planar float -> rgba8 storage image
const gpu::TypedKernel<PackPush> pack_rgba8{"pack_rgba8", celkit_spirv_pack_rgba8, {B, gpu::BindingKind::storage_image}, {8, 8, 1}};
// int32 labels -> rgba8 storage image
const gpu::TypedKernel<PackLabelsPush> pack_labels{"pack_labels", celkit_spirv_pack_labels, {B, gpu::BindingKind::storage_image}, {8, 8, 1}};

}  // namespace k
}  // namespace

void pack_rgba8_gpu(gpu::Recorder& rec, const gpu::GpuImage& src, gpu::Image2D& dst, const PackParams& params)
{
    if (src.channels() < 1 || src.channels() > 4) throw InvalidArgument("pack_rgba8: need 1-4 channels");
    if (dst.format() != VK_FORMAT_R8G8B8A8_UNORM || static_cast<int>(dst.width()) != src.width() ||
        static_cast<int>(dst.height()) != src.height())
        throw InvalidArgument("pack_rgba8: the target must be an R8G8B8A8_UNORM image of the source's size");
    rec.dispatch(k::pack_rgba8, {gpu::Binding::buffer(src.buffer(), gpu::Access::read), gpu::Binding::storage_image(dst, gpu::Access::write)},
                 k::PackPush{src.width(), src.height(), src.channels(), params.srgb ? 1 : 0, params.scale, params.offset, 0.0f, 0.0f},
                 gpu::groups_for(k::pack_rgba8, static_cast<std::uint32_t>(src.width()), static_cast<std::uint32_t>(src.height())),
                 "pack_rgba8");
}

void pack_labels_rgba8_gpu(gpu::Recorder& rec, const gpu::Buffer& labels, int width, int height, gpu::Image2D& dst)
{
    if (dst.format() != VK_FORMAT_R8G8B8A8_UNORM || static_cast<int>(dst.width()) != width || static_cast<int>(dst.height()) != height)
        throw InvalidArgument("pack_labels: the target must be an R8G8B8A8_UNORM image of the labels' size");
    rec.dispatch(k::pack_labels, {gpu::Binding::buffer(labels, gpu::Access::read), gpu::Binding::storage_image(dst, gpu::Access::write)},
                 k::PackLabelsPush{width, height, 0, 0},
                 gpu::groups_for(k::pack_labels, static_cast<std::uint32_t>(width), static_cast<std::uint32_t>(height)),
                 "pack_labels");
}

}  // namespace celkit::ops
