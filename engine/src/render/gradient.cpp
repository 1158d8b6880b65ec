// Colour gradients (render/gradient.hpp).
#include "celkit/render/gradient.hpp"

#include <array>
#include <cmath>
#include <string>

#include "celkit/core/color_space.hpp"

namespace celkit::render {

namespace {

std::string stop_path(std::size_t label, std::size_t stop)
{
    return "labels[" + std::to_string(label) + "].gradient[" + std::to_string(stop) + "].point";
}

}  // namespace

ops::LaplaceProblem gradient_problem(const DepthLayers& layers, const std::vector<Label>& scene_labels)
{
    const int w = layers.region.width(), h = layers.region.height();
    std::vector<unsigned char> in_domain(layers.label.size(), 0);
    bool any = false;
    for (const Label& l : scene_labels) any = any || !l.gradient.empty();
    if (!any) return {};
    ops::LaplaceProblem p = ops::make_laplace_problem(w, h, 3);
    p.weights = ImageF(w, h, 2, 0.0f);
    for (std::size_t li = 0; li < scene_labels.size(); ++li)
        for (std::size_t k = 0; k < scene_labels[li].gradient.size(); ++k) {
            const GradientStop& g = scene_labels[li].gradient[k];
            const int x = static_cast<int>(std::floor(g.point.x)), y = static_cast<int>(std::floor(g.point.y));
            if (x < 0 || y < 0 || x >= w || y >= h) throw InvalidArgument(stop_path(li, k) + ": outside the frame");
            const int region = layers.region.at(x, y);
            const int under = layers.label[static_cast<std::size_t>(region)];
            if (under != static_cast<int>(li))
                throw InvalidArgument(stop_path(li, k) + ": lies on label \"" + scene_labels[static_cast<std::size_t>(under)].name +
                                      "\", not on \"" + scene_labels[li].name + "\"");
            in_domain[static_cast<std::size_t>(region)] = 1;
            p.kind.at(x, y) = static_cast<std::uint8_t>(ops::PixelKind::dirichlet);
            const std::array<float, 3> linear = srgb_to_linear(g.color);  // interpolated in linear light
            for (int c = 0; c < 3; ++c) p.values.at(x, y, c) = linear[static_cast<std::size_t>(c)];
        }
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const int r = layers.region.at(x, y);
            if (!in_domain[static_cast<std::size_t>(r)]) {
                p.kind.at(x, y) = static_cast<std::uint8_t>(ops::PixelKind::outside);
                continue;
            }
            if (x + 1 < w && layers.region.at(x + 1, y) == r) p.weights.at(x, y, 0) = 1.0f;
            if (y + 1 < h && layers.region.at(x, y + 1) == r) p.weights.at(x, y, 1) = 1.0f;
        }
    return p;
}

ImageF gradient_base(const DepthLayers& layers, const std::vector<Label>& scene_labels, const ops::LaplaceProblem& problem,
                     const ImageF& solution)
{
    const int w = layers.region.width(), h = layers.region.height();
    ImageF base(w, h, 4, 0.0f);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const Label& l = scene_labels[static_cast<std::size_t>(layers.label[static_cast<std::size_t>(layers.region.at(x, y))])];
            if (l.gradient.empty()) continue;
            const bool solved = problem.width() == w && problem.kind.at(x, y) != static_cast<std::uint8_t>(ops::PixelKind::outside);
            const std::array<float, 3> own = srgb_to_linear(l.color);
            for (int c = 0; c < 3; ++c) base.at(x, y, c) = solved ? solution.at(x, y, c) : own[static_cast<std::size_t>(c)];
            base.at(x, y, 3) = 1.0f;
        }
    return base;
}

}  // namespace celkit::render
