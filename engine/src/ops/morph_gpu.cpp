// Beier-Neely metamorphosis and affine maps over a canvas (ops/morph.hpp): the GPU pass
// (shaders/morph_over.comp).
#include <vector>

#include "celkit/gpu/kernel.hpp"
#include "celkit/shaders/morph_over.spv.h"
#include "celkit/ops/morph.hpp"

namespace celkit::ops {

// The kernels of this pass, declared beside it (shaders/morph_over*.comp).
namespace {
constexpr gpu::BindingKind B = gpu::BindingKind::storage_buffer;
namespace k {

// Composition (ops/morph.hpp, shaders/morph_over.comp): source, feature lines -> canvas (read-write).
struct MorphPush {
    std::int32_t width, height, src_width, src_height;
    std::int32_t mode, pairs, supersample, pad0;
    float source_scale, a, b, p;
    float perpendicular_scale, pad1, pad2, pad3;
    float m[6];
    float pad4, pad5;
};
static_assert(sizeof(MorphPush) == 96);

const gpu::TypedKernel<MorphPush> morph_over{"morph_over", celkit_spirv_morph_over, {B, B, B}, {8, 8, 1}};

}  // namespace k
}  // namespace

void morph_over_gpu(gpu::Recorder& rec, const gpu::GpuImage& source, float source_scale, const InverseWarp& warp,
                    const MorphParams& params, const gpu::GpuImage& canvas)
{
    check_morph(source.channels(), canvas.channels(), source_scale, warp, params);
    std::vector<float> lines;
    for (const FeatureLinePair& l : warp.pairs)
        lines.insert(lines.end(), {l.source_p[0], l.source_p[1], l.source_q[0], l.source_q[1], l.target_p[0],
                                   l.target_p[1], l.target_q[0], l.target_q[1]});
    if (lines.empty()) lines.assign(8, 0.0f);  // the binding needs a buffer; mode 0 never reads it
    k::MorphPush push{};
    push.width = canvas.width(), push.height = canvas.height();
    push.src_width = source.width(), push.src_height = source.height();
    push.mode = warp.lines ? 1 : 0;
    push.pairs = static_cast<std::int32_t>(warp.pairs.size());
    push.supersample = params.supersample;
    push.source_scale = source_scale, push.a = params.a, push.b = params.b, push.p = params.p;
    push.perpendicular_scale = warp.perpendicular_scale;
    for (int i = 0; i < 6; ++i) push.m[i] = warp.affine[static_cast<std::size_t>(i)];
    rec.dispatch(k::morph_over,
                 {gpu::Binding::buffer(source.buffer(), gpu::Access::read),
                  gpu::Binding::buffer(rec.constants(lines), gpu::Access::read),
                  gpu::Binding::buffer(canvas.buffer(), gpu::Access::read_write)},
                 push,
                 gpu::groups_for(k::morph_over, static_cast<std::uint32_t>(canvas.width()),
                                 static_cast<std::uint32_t>(canvas.height())),
                 "morph_over");
}

}  // namespace celkit::ops
