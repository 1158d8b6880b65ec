// Lumo normals (render/normals.hpp): silhouettes, their outward normals and the Laplace problem.
#include "celkit/render/normals.hpp"

#include <algorithm>
#include <cmath>

namespace celkit::render {

ImageU8 shaded_mask(const DepthLayers& layers, const std::vector<Label>& scene_labels)
{
    ImageU8 mask(layers.region.width(), layers.region.height(), 1, 0);
    for (std::size_t i = 0; i < mask.data().size(); ++i) {
        const int label = layers.label[static_cast<std::size_t>(layers.region.data()[i])];
        mask.data()[i] = scene_labels[static_cast<std::size_t>(label)].kind == LabelKind::transparent ? 0 : 1;
    }
    return mask;
}

ops::LaplaceProblem normal_problem(const DepthLayers& layers, const std::vector<Label>& scene_labels)
{
    const int w = layers.region.width(), h = layers.region.height();
    const ImageU8 shaded = shaded_mask(layers, scene_labels);
    ops::LaplaceProblem p = ops::make_laplace_problem(w, h, 2);
    p.weights = ImageF(w, h, 2, 0.0f);
    const int* region = layers.region.data().data();
    auto at = [&](int x, int y) { return static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x); };
    auto level = [&](int r) { return layers.level[static_cast<std::size_t>(r)]; };
    auto group = [&](int r) { return layers.group[static_cast<std::size_t>(r)]; };
    // q is "inside" as seen from region r: r itself, its equal group, or anything nearer.
    auto inside = [&](int r, int q) { return q == r || group(q) == group(r) || level(q) > level(r); };
    // Gaussian window for the smoothed indicator's gradient.
    constexpr int kRadius = 6;
    constexpr float kSigma = 2.0f;
    float gauss[2 * kRadius + 1];
    for (int d = -kRadius; d <= kRadius; ++d) gauss[d + kRadius] = std::exp(-0.5f * static_cast<float>(d * d) / (kSigma * kSigma));

    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::size_t i = at(x, y);
            if (!shaded.data()[i]) {
                p.kind.data()[i] = static_cast<std::uint8_t>(ops::PixelKind::outside);
                continue;
            }
            const int r = region[i];
            if (x + 1 < w && region[i + 1] == r) p.weights.at(x, y, 0) = 1.0f;
            if (y + 1 < h && region[i + static_cast<std::size_t>(w)] == r) p.weights.at(x, y, 1) = 1.0f;
            bool silhouette = false;
            const int nb[4][2] = {{x - 1, y}, {x + 1, y}, {x, y - 1}, {x, y + 1}};
            for (const auto& n : nb) {
                if (n[0] < 0 || n[1] < 0 || n[0] >= w || n[1] >= h) continue;
                const int q = region[at(n[0], n[1])];
                if (q != r && (level(q) < level(r) || (level(q) == level(r) && group(q) != group(r)))) silhouette = true;
            }
            if (!silhouette) continue;
            p.kind.data()[i] = static_cast<std::uint8_t>(ops::PixelKind::dirichlet);
            // -grad (G * indicator): sum of w(q - p) (q - p) over outside pixels q (the indicator's
            // complement has the opposite gradient; pixels off the image count as inside).
            float gx = 0.0f, gy = 0.0f;
            for (int dy = -kRadius; dy <= kRadius; ++dy)
                for (int dx = -kRadius; dx <= kRadius; ++dx) {
                    const int qx = x + dx, qy = y + dy;
                    if (qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
                    if (inside(r, region[at(qx, qy)])) continue;
                    const float wgt = gauss[dx + kRadius] * gauss[dy + kRadius];
                    gx += wgt * static_cast<float>(dx);
                    gy += wgt * static_cast<float>(dy);
                }
            const float len = std::sqrt(gx * gx + gy * gy);  // as normal_rim.comp (no overflow: |g| < 1000)
            p.values.at(x, y, 0) = len > 1e-6f ? gx / len : 0.0f;
            p.values.at(x, y, 1) = len > 1e-6f ? gy / len : 0.0f;
        }
    return p;
}

ImageF complete_normals(const ImageF& nxy, const ImageU8& shaded)
{
    if (nxy.channels() != 2 || nxy.width() != shaded.width() || nxy.height() != shaded.height())
        throw InvalidArgument("complete_normals: need a 2-channel (nx, ny) image of the mask's size");
    const int w = nxy.width(), h = nxy.height();
    ImageF n(w, h, 3, 0.0f);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            if (!shaded.at(x, y)) continue;
            float nx = nxy.at(x, y, 0), ny = nxy.at(x, y, 1);
            const float len2 = nx * nx + ny * ny;
            float nz = 0.0f;
            if (len2 >= kRimLength2) {  // the rim (or solver rounding just past it): in the image plane
                const float s = 1.0f / std::sqrt(len2);
                nx *= s, ny *= s;
            } else {
                nz = std::sqrt(1.0f - len2);
            }
            n.at(x, y, 0) = nx;
            n.at(x, y, 1) = ny;
            n.at(x, y, 2) = nz;
        }
    return n;
}

}  // namespace celkit::render
