// Compositing (render/composite.hpp), CPU reference; label styles shared with the GPU path.
#include <algorithm>
#include <cmath>

#include "celkit/core/color_space.hpp"
#include "celkit/core/scene.hpp"
#include "celkit/ops/filter_kernels.hpp"
#include "celkit/ops/gaussian_blur.hpp"
#include "celkit/render/composite.hpp"

namespace celkit::render {

std::vector<LabelStyle> label_styles(const std::vector<Label>& scene_labels)
{
    std::vector<LabelStyle> styles;
    for (const Label& l : scene_labels) {
        LabelStyle s;
        s.mode = l.kind == LabelKind::transparent ? 0 : l.kind == LabelKind::color && l.gradient.empty() ? 1 : 2;
        if (l.kind == LabelKind::color) s.color = srgb_to_linear(l.color);
        styles.push_back(s);
    }
    return styles;
}

ops::MipChain white_texture()
{
    ops::MipChain chain;
    chain.levels.push_back(ImageF(1, 1, 4, 1.0f));
    return chain;
}

static_assert(kMinOcclusionRadius == 2.0f * ops::kMinSigma && kMaxOcclusionRadius == 2.0f * ops::kMaxSigma,
              "the scene's occlusion radius range is the blur's sigma range, doubled");

namespace {

std::array<float, 3> normalised(std::array<float, 3> v)
{
    const float len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (!(len > 0.0f)) throw InvalidArgument("composite: the light direction must not be zero");
    return {v[0] / len, v[1] / len, v[2] / len};
}

}  // namespace

CompositeResult composite_cpu(const ImageF& ink, const ImageI32& labels, const std::vector<LabelStyle>& styles,
                              const ImageF& base, const ImageF& depth, const ImageF& normals,
                              const CompositeParams& params)
{
    const int w = labels.width(), h = labels.height();
    if (ink.width() != w || ink.height() != h || depth.width() != w || normals.width() != w || base.width() != w)
        throw InvalidArgument("composite: the passes must have the label image's size");
    const std::array<float, 3> l = normalised(params.light);
    const ImageF blurred = ops::gaussian_blur_cpu(depth, {0.5f * params.occlusion_radius});
    CompositeResult r{ImageF(w, h, 3), ImageF(w, h, 4), ImageF(w, h, 3, 1.0f), ImageF(w, h, 1, 1.0f)};
    const ImageF* env = params.envmap ? &params.envmap->levels.front() : nullptr;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const LabelStyle& s = styles.at(static_cast<std::size_t>(labels.at(x, y)));
            float rgb[3] = {1.0f, 1.0f, 1.0f}, shade[3] = {1.0f, 1.0f, 1.0f}, ao = 1.0f;
            if (s.mode != 0) {
                for (int c = 0; c < 3; ++c) rgb[c] = s.mode == 1 ? s.color[static_cast<std::size_t>(c)] : base.at(x, y, c);
                const float nx = normals.at(x, y, 0), ny = normals.at(x, y, 1), nz = normals.at(x, y, 2);
                if (!params.shading) {
                    // shade stays 1
                } else if (env) {
                    const float ew = static_cast<float>(env->width()), eh = static_cast<float>(env->height());
                    const float tx = std::clamp(0.5f * (1.0f + nx), 0.5f / ew, 1.0f - 0.5f / ew) * ew;
                    const float ty = std::clamp(0.5f * (1.0f + ny), 0.5f / eh, 1.0f - 0.5f / eh) * eh;
                    const std::array<float, 4> e = ops::sample_trilinear(*params.envmap, tx, ty, 0.0f);
                    for (int c = 0; c < 3; ++c) shade[c] = e[static_cast<std::size_t>(c)];
                } else {
                    const float lambert = std::max(0.0f, nx * l[0] + ny * l[1] + nz * l[2]);
                    shade[0] = shade[1] = shade[2] = params.ambient + (1.0f - params.ambient) * lambert;
                }
                ao = 1.0f - params.occlusion_strength * std::clamp(blurred.at(x, y) - depth.at(x, y), 0.0f, 1.0f);
            }
            for (int c = 0; c < 3; ++c) {
                r.base.at(x, y, c) = rgb[c];
                r.shading.at(x, y, c) = shade[c];
                const float line = params.lines ? ink.at(x, y, ink.channels() >= 3 ? c : 0) : 1.0f;
                r.color.at(x, y, c) = rgb[c] * shade[c] * ao * line;
            }
            r.base.at(x, y, 3) = 1.0f;
            r.ao.at(x, y) = ao;
        }
    return r;
}

}  // namespace celkit::render
