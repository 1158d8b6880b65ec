// Flat painting of labelled frames (paint/flat.hpp).
#include "celkit/paint/flat.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace celkit::paint {

namespace {

// Bilinear, repeating.
float sample(const ImageF& t, float u, float v, int c)
{
    const int ch = std::min(c, t.channels() - 1);
    const float x = u - 0.5f, y = v - 0.5f;
    const float fx = std::floor(x), fy = std::floor(y);
    const float ax = x - fx, ay = y - fy;
    auto at = [&](float px, float py) {
        const int w = t.width(), h = t.height();
        const int ix = ((static_cast<int>(px) % w) + w) % w, iy = ((static_cast<int>(py) % h) + h) % h;
        return t.at(ix, iy, ch);
    };
    return (1 - ay) * ((1 - ax) * at(fx, fy) + ax * at(fx + 1, fy)) + ay * ((1 - ax) * at(fx, fy + 1) + ax * at(fx + 1, fy + 1));
}

}  // namespace

ImageF render_flat(const ImageF& lineart, const ImageI32& labels, const std::vector<Label>& scene_labels,
                   const std::vector<ImageF>& textures)
{
    if (lineart.width() != labels.width() || lineart.height() != labels.height())
        throw InvalidArgument("render_flat: the label image must match the frame's size");
    if (textures.size() != scene_labels.size()) throw InvalidArgument("render_flat: one texture slot per label");
    const int w = lineart.width(), h = lineart.height();
    ImageF out(w, h, 3);
    const bool grey = lineart.channels() < 3;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const int l = labels.at(x, y);
            if (l < 0 || l >= static_cast<int>(scene_labels.size()))
                throw InvalidArgument("render_flat: label " + std::to_string(l) + " at (" + std::to_string(x) + ", " +
                                      std::to_string(y) + ") is not in the scene");
            const Label& label = scene_labels[static_cast<std::size_t>(l)];
            for (int c = 0; c < 3; ++c) {
                const float ink = lineart.at(x, y, grey ? 0 : c);
                float base = 1.0f;
                if (label.kind == LabelKind::color) {
                    base = label.color[static_cast<std::size_t>(c)];
                } else if (label.kind == LabelKind::texture) {
                    const ImageF& t = textures[static_cast<std::size_t>(l)];
                    if (t.empty()) throw InvalidArgument("render_flat: label '" + label.name + "' has no texture loaded");
                    // Image point -> texture pixel: undo the offset, rotation and scale.
                    const float a = -label.rotation * std::numbers::pi_v<float> / 180.0f;
                    const float px = (static_cast<float>(x) + 0.5f - label.offset[0]) / label.scale;
                    const float py = (static_cast<float>(y) + 0.5f - label.offset[1]) / label.scale;
                    base = sample(t, std::cos(a) * px - std::sin(a) * py, std::sin(a) * px + std::cos(a) * py, c);
                }
                out.at(x, y, c) = base * ink;
            }
        }
    return out;
}

}  // namespace celkit::paint
