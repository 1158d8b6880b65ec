// SVG 1.1 writer of vectorization (vector/svg.hpp).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "celkit/vector/svg.hpp"

namespace celkit::vector {

namespace {

void number(std::string& out, double v)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3f", v);
    std::string s(buf);
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
    if (s == "-0") s = "0";
    out += s;
}

void point(std::string& out, Point p)
{
    out += ' ';
    number(out, p.x);
    out += ' ';
    number(out, p.y);
}

std::string hex(const std::array<float, 3>& c)
{
    char buf[8];
    auto byte = [](float v) { return static_cast<int>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); };
    std::snprintf(buf, sizeof buf, "#%02x%02x%02x", byte(c[0]), byte(c[1]), byte(c[2]));
    return buf;
}

std::string svg_header(int width, int height)
{
    std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    out += "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" version=\"1.1\" width=\"" + std::to_string(width) +
           "\" height=\"" + std::to_string(height) + "\" viewBox=\"0 0 " + std::to_string(width) + " " +
           std::to_string(height) + "\">\n";
    return out;
}

std::string shape_id(const Shape& shape, const std::string& prefix, int outline_index)
{
    return prefix + (shape.region > 0 ? "region-" + std::to_string(shape.region) : "outline-" + std::to_string(outline_index));
}

// The layers of one image; ids are prefixed (a composition holds several images). Under them, an
// underlay draws every shape again with a 3 px stroke of its colour, in the same order: each pixel on a seam between two
// anti-aliased edges is then covered whole by a shape beneath, so the drawing has no partly
// transparent seam (renderers composite abutting edges, which leaves up to 30% of the background
// showing through); the shapes above keep the exact edges.
void append_layers(std::string& out, const VectorImage& v, const std::string& prefix)
{
    // 3 px: with 2 px librsvg left a pixel at 253-254/255 where three shapes meet (2 on the Beethoven
    // cartoon, 1 on the frog); 3 px covers those too, at the same raster error.
    out += "<g id=\"" + prefix + "underlay\" stroke-width=\"3\" stroke-linejoin=\"round\">\n";
    int underlay_index = 0;
    for (Layer layer : {Layer::background, Layer::foreground, Layer::outline})
        for (const Shape& shape : v.shapes)
            if (shape.layer == layer)
                out += "<use xlink:href=\"#" + shape_id(shape, prefix, shape.region > 0 ? 0 : ++underlay_index) +
                       "\" stroke=\"" + hex(shape.colour) + "\"/>\n";
    out += "</g>\n";
    for (Layer layer : {Layer::background, Layer::foreground, Layer::outline}) {
        out += "<g id=\"" + prefix + layer_name(layer) + "\">\n";
        int outline_index = 0;
        for (const Shape& shape : v.shapes) {
            if (shape.layer != layer) continue;
            out += "<path id=\"" + shape_id(shape, prefix, shape.region > 0 ? 0 : ++outline_index);
            out += "\" fill=\"" + hex(shape.colour) + "\" fill-rule=\"evenodd\" d=\"";
            bool first_subpath = true;
            for (const std::vector<Bezier>& sub : subpaths(v, shape)) {
                if (sub.empty()) continue;
                if (!first_subpath) out += ' ';
                first_subpath = false;
                out += 'M';
                point(out, sub.front().p0);
                for (const Bezier& b : sub) {
                    if (b.line) {
                        out += " L";
                    } else {
                        out += " C";
                        point(out, b.p1);
                        point(out, b.p2);
                    }
                    point(out, b.p3);
                }
                out += " Z";
            }
            out += "\"/>\n";
        }
        out += "</g>\n";
    }
}

}  // namespace

std::string to_svg(const VectorImage& v)
{
    std::string out = svg_header(v.width, v.height);
    append_layers(out, v, "");
    out += "</svg>\n";
    return out;
}

std::string to_svg(const std::vector<VectorImage>& fragments, int width, int height,
                   const std::array<float, 3>& background)
{
    std::string out = svg_header(width, height);
    out += "<rect id=\"canvas\" width=\"" + std::to_string(width) + "\" height=\"" + std::to_string(height) +
           "\" fill=\"" + hex(background) + "\"/>\n";
    for (std::size_t i = 0; i < fragments.size(); ++i) {
        const std::string prefix = "fragment-" + std::to_string(i + 1);
        out += "<g id=\"" + prefix + "\">\n";
        append_layers(out, fragments[i], prefix + "-");
        out += "</g>\n";
    }
    out += "</svg>\n";
    return out;
}

}  // namespace celkit::vector
