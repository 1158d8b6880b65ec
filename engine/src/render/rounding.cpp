// Texture rounding (render/rounding.hpp): the height field, its edge weights and the Laplace problem.
#include "celkit/render/rounding.hpp"

#include <algorithm>
#include <cmath>

#include "celkit/ops/distance.hpp"
#include "celkit/ops/texture_sample.hpp"

namespace celkit::render {

std::vector<float> region_inradius(const DepthLayers& layers)
{
    const int w = layers.region.width(), h = layers.region.height();
    ImageU8 boundary(w, h, 1, 0);
    bool any = false;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const int r = layers.region.at(x, y);
            const bool b = (x > 0 && layers.region.at(x - 1, y) != r) || (x + 1 < w && layers.region.at(x + 1, y) != r) ||
                           (y > 0 && layers.region.at(x, y - 1) != r) || (y + 1 < h && layers.region.at(x, y + 1) != r);
            boundary.at(x, y) = b ? 1 : 0;
            any = any || b;
        }
    std::vector<float> radius(layers.label.size(), 1.0f);
    if (!any) return std::vector<float>(layers.label.size(), 0.5f * static_cast<float>(std::min(w, h)));
    ops::DistanceParams dp;
    dp.nearest = false;
    const ImageF d = ops::distance_transform_cpu(boundary, dp).distance;
    for (std::size_t i = 0; i < d.data().size(); ++i) {
        float& r = radius[static_cast<std::size_t>(layers.region.data()[i])];
        r = std::max(r, d.data()[i]);
    }
    return radius;
}

RoundingDomain rounding_domain(const DepthLayers& layers, const std::vector<Label>& scene_labels, float strength)
{
    const int w = layers.region.width(), h = layers.region.height();
    auto textured = [&](int region) {
        const int label = layers.label[static_cast<std::size_t>(region)];
        return scene_labels[static_cast<std::size_t>(label)].kind == LabelKind::texture;
    };
    bool any = false;
    for (std::size_t r = 0; r < layers.label.size() && !any; ++r) any = textured(static_cast<int>(r));
    if (strength <= 0.0f || !any) return {};
    const std::vector<float> inradius = region_inradius(layers);
    RoundingDomain d;
    d.scale = ImageF(w, h, 1, 0.0f);
    ops::LaplaceProblem& p = d.problem;
    p = ops::make_laplace_problem(w, h, 2);
    p.weights = ImageF(w, h, 2, 0.0f);
    p.values = ops::identity_coords(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const int r = layers.region.at(x, y);
            if (!textured(r)) {
                p.kind.at(x, y) = static_cast<std::uint8_t>(ops::PixelKind::outside);
                continue;
            }
            d.scale.at(x, y) = strength * inradius[static_cast<std::size_t>(r)];
            if (x + 1 < w && layers.region.at(x + 1, y) == r) p.weights.at(x, y, 0) = 1.0f;
            if (y + 1 < h && layers.region.at(x, y + 1) == r) p.weights.at(x, y, 1) = 1.0f;
            const bool boundary = (x > 0 && layers.region.at(x - 1, y) != r) || (x + 1 < w && layers.region.at(x + 1, y) != r) ||
                                  (y > 0 && layers.region.at(x, y - 1) != r) || (y + 1 < h && layers.region.at(x, y + 1) != r);
            if (boundary) p.kind.at(x, y) = static_cast<std::uint8_t>(ops::PixelKind::dirichlet);
        }
    return d;
}

ImageF rounding_weights(const RoundingDomain& domain, const ImageF& normals)
{
    const ImageF& pattern = domain.problem.weights;
    const int w = pattern.width(), h = pattern.height();
    if (normals.width() != w || normals.height() != h || normals.channels() != 3)
        throw InvalidArgument("rounding_weights: need 3-channel normals of the domain's size");
    ImageF out(w, h, 2, 0.0f);
    auto height = [&](int x, int y) { return domain.scale.at(x, y) * normals.at(x, y, 2); };
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float hi = height(x, y);
            if (pattern.at(x, y, 0) > 0.0f) {
                const float dh = hi - height(x + 1, y);
                out.at(x, y, 0) = 1.0f / std::sqrt(1.0f + dh * dh);
            }
            if (pattern.at(x, y, 1) > 0.0f) {
                const float dh = hi - height(x, y + 1);
                out.at(x, y, 1) = 1.0f / std::sqrt(1.0f + dh * dh);
            }
        }
    return out;
}

ops::LaplaceProblem rounding_problem(const DepthLayers& layers, const std::vector<Label>& scene_labels,
                                     const ImageF& normals, float strength)
{
    RoundingDomain d = rounding_domain(layers, scene_labels, strength);
    if (d.problem.width() != 0) d.problem.weights = rounding_weights(d, normals);
    return std::move(d.problem);
}

ImageF compose_coords(const ImageF& rounded, const ImageF& coords, const ImageI32& labels, const std::vector<Label>& scene_labels)
{
    const int w = labels.width(), h = labels.height();
    ImageF out = rounded;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const int l = labels.at(x, y);
            if (scene_labels[static_cast<std::size_t>(l)].kind != LabelKind::texture) {
                out.at(x, y, 0) = coords.at(x, y, 0), out.at(x, y, 1) = coords.at(x, y, 1);
                continue;
            }
            const float fx = rounded.at(x, y, 0) - 0.5f, fy = rounded.at(x, y, 1) - 0.5f;
            const int x0 = static_cast<int>(std::floor(fx)), y0 = static_cast<int>(std::floor(fy));
            const float ax = fx - static_cast<float>(x0), ay = fy - static_cast<float>(y0);
            float sum = 0.0f, u = 0.0f, v = 0.0f;
            for (int dy = 0; dy < 2; ++dy)
                for (int dx = 0; dx < 2; ++dx) {
                    const int qx = std::clamp(x0 + dx, 0, w - 1), qy = std::clamp(y0 + dy, 0, h - 1);
                    if (labels.at(qx, qy) != l) continue;
                    const float wt = (dx ? ax : 1.0f - ax) * (dy ? ay : 1.0f - ay);
                    sum += wt, u += wt * coords.at(qx, qy, 0), v += wt * coords.at(qx, qy, 1);
                }
            if (sum > 1e-6f) {
                out.at(x, y, 0) = u / sum, out.at(x, y, 1) = v / sum;
            } else {
                out.at(x, y, 0) = coords.at(x, y, 0), out.at(x, y, 1) = coords.at(x, y, 1);
            }
        }
    return out;
}

}  // namespace celkit::render
