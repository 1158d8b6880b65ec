// Texture rounding (render/rounding.hpp): the height field, its edge weights and the Laplace problem.
#include "celkit/render/rounding.hpp"

#include <algorithm>
#include <cmath>

#include "celkit/ops/distance.hpp"

namespace celkit::render {

ImageF identity_coords(int width, int height)
{
    ImageF c(width, height, 2);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            c.at(x, y, 0) = static_cast<float>(x) + 0.5f;
            c.at(x, y, 1) = static_cast<float>(y) + 0.5f;
        }
    return c;
}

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

ops::LaplaceProblem rounding_problem(const DepthLayers& layers, const std::vector<Label>& scene_labels,
                                     const ImageF& normals, float strength)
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
    ImageF height(w, h, 1, 0.0f);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const int r = layers.region.at(x, y);
            if (textured(r)) height.at(x, y) = strength * inradius[static_cast<std::size_t>(r)] * normals.at(x, y, 2);
        }
    ops::LaplaceProblem p = ops::make_laplace_problem(w, h, 2);
    p.weights = ImageF(w, h, 2, 0.0f);
    p.values = identity_coords(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const int r = layers.region.at(x, y);
            if (!textured(r)) {
                p.kind.at(x, y) = static_cast<std::uint8_t>(ops::PixelKind::outside);
                continue;
            }
            auto weight = [&](int qx, int qy) {
                const float dh = height.at(x, y) - height.at(qx, qy);
                return 1.0f / std::sqrt(1.0f + dh * dh);
            };
            if (x + 1 < w && layers.region.at(x + 1, y) == r) p.weights.at(x, y, 0) = weight(x + 1, y);
            if (y + 1 < h && layers.region.at(x, y + 1) == r) p.weights.at(x, y, 1) = weight(x, y + 1);
            const bool boundary = (x > 0 && layers.region.at(x - 1, y) != r) || (x + 1 < w && layers.region.at(x + 1, y) != r) ||
                                  (y > 0 && layers.region.at(x, y - 1) != r) || (y + 1 < h && layers.region.at(x, y + 1) != r);
            if (boundary) p.kind.at(x, y) = static_cast<std::uint8_t>(ops::PixelKind::dirichlet);
        }
    return p;
}

}  // namespace celkit::render
