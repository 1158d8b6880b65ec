// The render's surface passes on the GPU (render/surface_gpu.hpp): shaders/normals_complete.comp,
// rounding_weights.comp and compose_coords.comp.
#include "celkit/render/surface_gpu.hpp"

#include "celkit/gpu/planar4.hpp"
#include "celkit/shaders/compose_coords.spv.h"
#include "celkit/shaders/normals_complete.spv.h"
#include "celkit/shaders/rounding_weights.spv.h"

namespace celkit::render {

// The kernels of this pass, declared beside it (shaders/normals_complete*.comp).
namespace {
constexpr gpu::BindingKind B = gpu::BindingKind::storage_buffer;
namespace k {

// The surface passes between the render's solves (render/normals.hpp, render/rounding.hpp), four
// pixels per lane (gpu/planar4.hpp); `flags` holds per label (shaded, textured) as a vec2.
struct SurfacePush {
    std::int32_t width, height, mode, pad;
};
static_assert(sizeof(SurfacePush) == 16);

// labels, flags, nxy -> normals
const gpu::Planar4Kernel<SurfacePush> normals_complete{"normals_complete", celkit_spirv_normals_complete, {B, B, B, B}};
// labels, flags, scale, normals -> weights
const gpu::Planar4Kernel<SurfacePush> rounding_weights{
    "rounding_weights", celkit_spirv_rounding_weights, {B, B, B, B, B}};
// labels, flags, rounded, coords -> uv (mode: 1 rounded, 2 coords)
const gpu::Planar4Kernel<SurfacePush> compose_coords{"compose_coords", celkit_spirv_compose_coords, {B, B, B, B, B}};

}  // namespace k

using gpu::Access;
using gpu::Binding;

void check(const gpu::GpuImage& image, const gpu::GpuImage& like, int channels, const char* what)
{
    if (image.width() != like.width() || image.height() != like.height() || image.channels() != channels)
        throw InvalidArgument(std::string("render: the ") + what + " image must have " + std::to_string(channels) +
                              " channels and the frame's size");
}

}  // namespace

std::vector<float> surface_flags(const std::vector<Label>& scene_labels)
{
    std::vector<float> f;
    for (const Label& l : scene_labels)
        f.insert(f.end(), {l.kind == LabelKind::transparent ? 0.0f : 1.0f, l.kind == LabelKind::texture ? 1.0f : 0.0f});
    return f;
}

void complete_normals_gpu(gpu::Recorder& rec, const gpu::Buffer& labels, const gpu::Buffer& flags,
                          const gpu::GpuImage& nxy, const gpu::GpuImage& normals)
{
    check(nxy, normals, 2, "nxy");
    check(normals, normals, 3, "normals");
    gpu::require_planar4(labels, normals.plane_elements(), "render: the label buffer");
    rec.dispatch(k::normals_complete.variant(normals.width()),
                 {Binding::buffer(labels, Access::read), Binding::buffer(flags, Access::read),
                  Binding::buffer(nxy.buffer(), Access::read), Binding::buffer(normals.buffer(), Access::write)},
                 k::SurfacePush{normals.width(), normals.height(), 0, 0},
                 k::normals_complete.groups(normals.plane_elements()), "normals_complete");
}

void rounding_weights_gpu(gpu::Recorder& rec, const gpu::Buffer& labels, const gpu::Buffer& flags,
                          const gpu::GpuImage& scale, const gpu::GpuImage& normals, const gpu::GpuImage& weights)
{
    check(scale, weights, 1, "rounding scale");
    check(normals, weights, 3, "normals");
    check(weights, weights, 2, "rounding weights");
    gpu::require_planar4(labels, weights.plane_elements(), "render: the label buffer");
    rec.dispatch(k::rounding_weights.variant(weights.width()),
                 {Binding::buffer(labels, Access::read), Binding::buffer(flags, Access::read),
                  Binding::buffer(scale.buffer(), Access::read), Binding::buffer(normals.buffer(), Access::read),
                  Binding::buffer(weights.buffer(), Access::write)},
                 k::SurfacePush{weights.width(), weights.height(), 0, 0},
                 k::rounding_weights.groups(weights.plane_elements()), "rounding_weights");
}

void compose_coords_gpu(gpu::Recorder& rec, const gpu::Buffer& labels, const gpu::Buffer& flags,
                        const gpu::GpuImage* rounded, const gpu::GpuImage* coords, const gpu::GpuImage& uv)
{
    check(uv, uv, 2, "uv");
    gpu::require_planar4(labels, uv.plane_elements(), "render: the label buffer");
    if (rounded) check(*rounded, uv, 2, "rounded coordinate");
    if (coords) check(*coords, uv, 2, "carried coordinate");
    // An absent input binds the flags buffer in its place; the kernel does not read it then.
    const gpu::Buffer& r = rounded ? rounded->buffer() : flags;
    const gpu::Buffer& c = coords ? coords->buffer() : flags;
    rec.dispatch(
        k::compose_coords.variant(uv.width()),
        {Binding::buffer(labels, Access::read), Binding::buffer(flags, Access::read), Binding::buffer(r, Access::read),
         Binding::buffer(c, Access::read), Binding::buffer(uv.buffer(), Access::write)},
        k::SurfacePush{uv.width(), uv.height(), (rounded ? 1 : 0) | (coords ? 2 : 0), 0},
        k::compose_coords.groups(uv.plane_elements()), "compose_coords");
}

}  // namespace celkit::render
