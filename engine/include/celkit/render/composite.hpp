// The last pass of a rendered frame (TexToons sections 3.3 and 4): per pixel the region's base colour
// (its flat colour, or its texture already sampled into `base`) times the shading (Lambert from the
// scene's light plus ambient, or an environment/matcap image indexed by the normal as in Lumo) times
// the simulated ambient occlusion, with the line art multiplied on top; transparent labels stay paper.
//
// Ambient occlusion: unsharp masking of the depth pass d (larger = nearer), ao = 1 - strength *
// clamp(G_sigma * d - d, 0, 1) with sigma = radius / 2, so a pixel just behind a nearer region's edge
// (one level in front) gets about 1 - strength / 2 and the darkening fades to 2% at `radius` pixels;
// 1 far from edges and on transparent labels.
// Lambert: shade = ambient + (1 - ambient) max(0, n . l), l the normalised scene light (x right, y down,
// z towards the viewer). Matcap: shade = envmap(s, t) (RGB) at s = (1 + nx) / 2, t = (1 + ny) / 2 in
// normalised image coordinates (t down, like y), clamped half a texel inside, bilinear at level 0.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "celkit/core/image.hpp"
#include "celkit/core/scene.hpp"
#include "celkit/gpu/gpu_image.hpp"
#include "celkit/ops/texture_sample.hpp"

namespace celkit::render {

struct CompositeParams {
    std::array<float, 3> light{0.4f, 0.5f, 0.77f};  // any non-zero length
    float ambient = 0.25f;
    float occlusion_radius = 10.0f;
    float occlusion_strength = 0.5f;
    const ops::MipChain* envmap = nullptr;  // optional matcap (only its level 0 is read)
    bool shading = true;  // false: shade 1 (the layer toggled off)
    bool lines = true;    // false: the line art is not multiplied on
};

// How a label is drawn: mode 0 transparent (paper), 1 its flat colour, 2 the base image (texture or
// colour gradient).
struct LabelStyle {
    int mode = 0;
    std::array<float, 3> color{1.0f, 1.0f, 1.0f};
};
std::vector<LabelStyle> label_styles(const std::vector<Label>& scene_labels);

struct CompositeResult {
    ImageF color;    // 3 channels: the frame
    ImageF base;     // 4 channels: the flat colours / textures (color.png), paper white
    ImageF shading;  // 3 channels: shade factor per channel (1 on paper)
    ImageF ao;       // 1 channel, in [0, 1]
};

// CPU reference. ink: the line art, 1 or 3 channels in [0, 1]; base: 4 channels, read at pixels of
// mode-2 labels; depth 1 channel; normals 3 channels.
CompositeResult composite_cpu(const ImageF& ink, const ImageI32& labels, const std::vector<LabelStyle>& styles,
                              const ImageF& base, const ImageF& depth, const ImageF& normals,
                              const CompositeParams& params);

// GPU form on resident images: blurs depth into `blurred` (Gaussian operator; skipped when blur_depth
// is false and `blurred` already holds it) and records the composite dispatch.
// labels: int32 per pixel; table: rec.constants() of label_table(); base (the sampled textures and
// gradients) is only read; outputs as CompositeResult, resident.
struct GpuCompositeTargets {
    const gpu::GpuImage& color;    // 3 channels
    const gpu::GpuImage& shading;  // 3 channels
    const gpu::GpuImage& ao;       // 1 channel
    const gpu::GpuImage& base;     // 4 channels
};
std::vector<float> label_table(const std::vector<LabelStyle>& styles);
void composite_gpu(gpu::Recorder& rec, const gpu::GpuImage& ink, const gpu::Buffer& labels, const gpu::Buffer& table,
                   const gpu::GpuImage& base, const gpu::GpuImage& depth, const gpu::GpuImage& normals,
                   ops::GpuTexture& envmap, bool use_envmap, const CompositeParams& params,
                   const GpuCompositeTargets& out, const gpu::GpuImage& blurred, bool blur_depth);

// 1x1 white chain: the envmap bound when there is none.
ops::MipChain white_texture();

}  // namespace celkit::render
