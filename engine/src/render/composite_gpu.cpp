// Compositing (render/composite.hpp), GPU path: the depth blur (Gaussian operator) and one dispatch of
// shaders/composite.comp.
#include <cmath>

#include "celkit/gpu/planar4.hpp"
#include "celkit/gpu/recorder.hpp"
#include "celkit/ops/gaussian_blur.hpp"
#include "celkit/render/composite.hpp"
#include "celkit/shaders/composite.spv.h"

namespace celkit::render {

// The kernels of this pass, declared beside it (shaders/composite*.comp).
namespace {
constexpr gpu::BindingKind B = gpu::BindingKind::storage_buffer;
namespace k {

// Compositing of a rendered frame (render/composite.hpp, shaders/composite.comp).
struct CompositePush {
    std::int32_t width, height, use_envmap, flags;  // flags: 1 no shading, 2 no lines
    float light[3];                                 // normalised (a vec3 at offset 16, std430-aligned)
    float ambient;
    float ao_strength;
    float pad[3];
};
static_assert(sizeof(CompositePush) == 48);

// Compositing: four pixels per lane (gpu/planar4.hpp).
// envmap (sampled), labels, table, depth, blurred, normals, ink, base -> color, shade, ao, base out
const gpu::Planar4Kernel<CompositePush> composite{
    "composite", celkit_spirv_composite, {gpu::BindingKind::sampled_image, B, B, B, B, B, B, B, B, B, B, B}};

}  // namespace k
}  // namespace

std::vector<float> label_table(const std::vector<LabelStyle>& styles)
{
    std::vector<float> t;
    for (const LabelStyle& s : styles)
        t.insert(t.end(), {s.color[0], s.color[1], s.color[2], static_cast<float>(s.mode)});
    return t;
}

void composite_gpu(gpu::Recorder& rec, const gpu::GpuImage& ink, const gpu::Buffer& labels, const gpu::Buffer& table,
                   const gpu::GpuImage& base, const gpu::GpuImage& depth, const gpu::GpuImage& normals,
                   ops::GpuTexture& envmap, bool use_envmap, const CompositeParams& params,
                   const GpuCompositeTargets& out, const gpu::GpuImage& blurred, bool blur_depth)
{
    using gpu::Access;
    using gpu::Binding;
    if (ink.channels() != 3) throw InvalidArgument("composite_gpu: the line art must have 3 channels");
    gpu::require_planar4(labels, depth.plane_elements(), "composite_gpu: the label buffer");
    const float len = std::sqrt(params.light[0] * params.light[0] + params.light[1] * params.light[1] +
                                params.light[2] * params.light[2]);
    if (!(len > 0.0f)) throw InvalidArgument("composite: the light direction must not be zero");
    if (blur_depth) ops::gaussian_blur_gpu(rec, depth, blurred, {0.5f * params.occlusion_radius});
    k::CompositePush push{depth.width(),
                          depth.height(),
                          use_envmap ? 1 : 0,
                          (params.shading ? 0 : 1) | (params.lines ? 0 : 2),
                          {params.light[0] / len, params.light[1] / len, params.light[2] / len},
                          params.ambient,
                          params.occlusion_strength,
                          {0.0f, 0.0f, 0.0f}};
    rec.dispatch(
        k::composite.variant(depth.width()),
        {Binding::sampled_image(envmap.image(), envmap.sampler()), Binding::buffer(labels, Access::read),
         Binding::buffer(table, Access::read), Binding::buffer(depth.buffer(), Access::read),
         Binding::buffer(blurred.buffer(), Access::read), Binding::buffer(normals.buffer(), Access::read),
         Binding::buffer(ink.buffer(), Access::read), Binding::buffer(base.buffer(), Access::read),
         Binding::buffer(out.color.buffer(), Access::write), Binding::buffer(out.shading.buffer(), Access::write),
         Binding::buffer(out.ao.buffer(), Access::write), Binding::buffer(out.base.buffer(), Access::write)},
        push, k::composite.groups(depth.plane_elements()), "composite");
}

}  // namespace celkit::render
