// GPU texture sampling: the resident mip chain (one staging copy of every level) and the one dispatch
// of shaders/texture_sample.comp.
#include <algorithm>
#include <cmath>
#include <string>

#include "celkit/gpu/context.hpp"
#include "celkit/gpu/kernel.hpp"
#include "celkit/shaders/texture_sample.spv.h"
#include "celkit/ops/texture_sample.hpp"
#include "gpu_run.hpp"

namespace celkit::ops {

// The kernels of this pass, declared beside it (shaders/texture_sample*.comp).
namespace {
constexpr gpu::BindingKind B = gpu::BindingKind::storage_buffer;
namespace k {

// Texture sampling (ops/texture_sample.hpp, shaders/texture_sample.comp).
struct TextureSamplePush {
    std::int32_t width, height, label, pad0;
    std::int32_t x0, y0, x1, y1;  // pixels written: [x0, x1) x [y0, y1), inside the image
    float m[6];                   // coordinate map -> level-0 texel coordinates (Affine2)
    float inv_size[2];            // 1 / level-0 texture size
    float max_lod;                // levels - 1
    float pad1;
};
static_assert(sizeof(TextureSamplePush) == 72);
// Consecutive pixels of a row per invocation (BLOCK in texture_sample.comp).
inline constexpr std::uint32_t kTextureSampleBlock = 4;

// Texture sampling: 8 x 8 lanes of kTextureSampleBlock pixels each, a 32 x 8 tile (on lavapipe within
// noise of 16 x 4 and of 4-row column blocks; blocks of 8 pixels were slower).
// texture (sampled), coords, labels -> rgba (label's pixels)
const gpu::TypedKernel<TextureSamplePush> texture_sample{"texture_sample", celkit_spirv_texture_sample, {gpu::BindingKind::sampled_image, B, B, B}, {8, 8, 1}};

}  // namespace k

std::uint32_t checked_levels(const MipChain& chain)
{
    if (chain.levels.empty()) throw InvalidArgument("GpuTexture: empty mip chain");
    for (std::size_t k = 0; k < chain.levels.size(); ++k) {
        const ImageF& level = chain.levels[k];
        if (level.channels() != 4 || level.width() != std::max(1, chain.width() >> k) ||
            level.height() != std::max(1, chain.height() >> k))
            throw InvalidArgument("GpuTexture: level " + std::to_string(k) + " is not an RGBA level of the chain");
    }
    return static_cast<std::uint32_t>(chain.levels.size());
}

}  // namespace

GpuTexture::GpuTexture(gpu::Recorder& recorder, const MipChain& chain)
    : image_(recorder.context(), static_cast<std::uint32_t>(chain.width()), static_cast<std::uint32_t>(chain.height()),
             VK_FORMAT_R8G8B8A8_UNORM, checked_levels(chain)),
      sampler_(recorder.context(), gpu::SamplerDesc::repeat_trilinear(image_.mip_levels()))
{
    std::vector<VkDeviceSize> offsets;
    VkDeviceSize bytes = 0;
    for (const ImageF& level : chain.levels) {
        offsets.push_back(bytes);
        bytes += level.plane_size() * 4;
    }
    // Written straight into a host-visible staging buffer (one copy to the image, not two).
    const gpu::Buffer& staging = recorder.transient<gpu::Buffer>(
        recorder.context(), bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, gpu::MemoryUsage::upload);
    std::byte* out = staging.mapped();
    for (std::size_t k = 0; k < chain.levels.size(); ++k) {
        const ImageF& level = chain.levels[k];
        std::byte* p = out + offsets[k];
        for (std::size_t i = 0; i < level.plane_size(); ++i)
            for (int c = 0; c < 4; ++c)  // values are k / 255 already (build_mip_chain); clamp anyway
                *p++ = static_cast<std::byte>(std::lround(std::clamp(level.plane(c)[i], 0.0f, 1.0f) * 255.0f));
    }
    staging.flush();
    recorder.copy_buffer_to_image(staging, image_, offsets);
}

void sample_texture_gpu(gpu::Recorder& rec, GpuTexture& texture, const gpu::GpuImage& coords, const gpu::Buffer& labels,
                        int label, const Affine2& map, const gpu::GpuImage& rgba_out, std::optional<PixelRect> region)
{
    using gpu::Access;
    using gpu::Binding;
    if (coords.channels() != 2) throw InvalidArgument("sample_texture_gpu: the coordinate map needs 2 channels");
    if (rgba_out.channels() != 4 || rgba_out.width() != coords.width() || rgba_out.height() != coords.height())
        throw InvalidArgument("sample_texture_gpu: the output must be 4 channels of the coordinate map's size");
    if (labels.size() < VkDeviceSize{coords.plane_elements()} * sizeof(std::int32_t))
        throw InvalidArgument("sample_texture_gpu: the label buffer is smaller than one int32 per pixel");
    const int w = coords.width(), h = coords.height();
    const PixelRect r = region.value_or(PixelRect{0, 0, w, h}).clipped(w, h);
    if (r.empty()) return;
    k::TextureSamplePush push{w, h, label, 0, r.x, r.y, r.x + r.width, r.y + r.height, {}, {}, 0.0f, 0.0f};
    std::copy(map.m.begin(), map.m.end(), push.m);
    push.inv_size[0] = 1.0f / static_cast<float>(texture.width());  // the CPU reference's factors
    push.inv_size[1] = 1.0f / static_cast<float>(texture.height());
    push.max_lod = static_cast<float>(texture.level_count() - 1);
    const auto groups = gpu::groups_for(k::texture_sample, static_cast<std::uint32_t>(r.width),
                                        static_cast<std::uint32_t>(r.height), 1, {k::kTextureSampleBlock, 1, 1});
    rec.dispatch(
        k::texture_sample,
        {Binding::sampled_image(texture.image(), texture.sampler()), Binding::buffer(coords.buffer(), Access::read),
         Binding::buffer(labels, Access::read), Binding::buffer(rgba_out.buffer(), Access::write)},
        push, groups, "texture_sample");
}

ImageF sample_texture(const MipChain& texture, const ImageF& coords, const ImageI32& labels, int label,
                      const Affine2& map, const ImageF& rgba_in, const Exec& exec)
{
    const PixelRect bounds = label_bounds(labels, label);
    if (exec.backend == Backend::cpu) {
        ImageF out = rgba_in;
        sample_texture_cpu(texture, coords, labels, label, map, out, bounds);
        return out;
    }
    if (coords.channels() != 2) throw InvalidArgument("texture sampling: the coordinate map needs 2 channels");
    if (labels.channels() != 1 || labels.width() != coords.width() || labels.height() != coords.height())
        throw InvalidArgument("texture sampling: the label image must be 1 channel of the coordinate map's size");
    if (rgba_in.channels() != 4 || rgba_in.width() != coords.width() || rgba_in.height() != coords.height())
        throw InvalidArgument("texture sampling: the output must be 4 channels of the coordinate map's size");
    gpu::Context& context = detail::require_context(exec);
    gpu::Recorder rec(context);
    GpuTexture gpu_texture(rec, texture);
    gpu::GpuImage gpu_coords(context, coords.width(), coords.height(), 2);
    gpu::GpuImage rgba(context, coords.width(), coords.height(), 4);
    const gpu::Buffer label_buffer = gpu::storage_buffer(context, labels.plane_size() * sizeof(std::int32_t));
    gpu::upload(rec, gpu_coords, coords);
    gpu::upload(rec, rgba, rgba_in);
    rec.upload(label_buffer, std::as_bytes(labels.data()));
    sample_texture_gpu(rec, gpu_texture, gpu_coords, label_buffer, label, map, rgba, bounds);
    ImageF out;
    gpu::download(rec, rgba, out);
    detail::report_times(exec, rec.submit());
    return out;
}

}  // namespace celkit::ops
