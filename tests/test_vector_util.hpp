// Helpers of the vectorization tests: segmentations built directly from analytic shapes (label per
// dense pixel centre, so the tests of the vectorizer do not depend on outline detection), the same
// shapes drawn anti-aliased at input size, a small XML well-formedness check and a reader of the
// path data celkit writes.
#pragma once

#include <array>
#include <cctype>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "celkit/segment/regions.hpp"
#include "celkit/segment/segment.hpp"
#include "celkit/vector/raster.hpp"

namespace celkit::test {

// Label of a point in input pixels: 0 outline, k >= 1 shape k.
using ShapeFn = std::function<int(double x, double y)>;

struct Drawn {
    segment::Segmentation seg;
    ImageF image;  // RGB, anti-aliased (8x8 samples per pixel)
};

// colours[k]: colour of label k (colours[0]: the outline). Regions of label 1 are background, the
// others foreground.
inline Drawn draw_shapes(int w, int h, const ShapeFn& f, const std::vector<std::array<float, 3>>& colours, int ss = 4)
{
    segment::DenseRegions dense{ImageI32(w * ss, h * ss, 1), 0};
    ImageI32 original(w * ss, h * ss, 1);
    for (int y = 0; y < h * ss; ++y)
        for (int x = 0; x < w * ss; ++x) original.at(x, y) = f((x + 0.5) / ss, (y + 0.5) / ss);
    // 4-connected components of equal nonzero labels become regions (the segmentation's definition).
    std::vector<int> queue;
    for (int start = 0; start < w * h * ss * ss; ++start) {
        const int l = original.data()[start];
        if (l == 0 || dense.labels.data()[start]) continue;
        const int id = ++dense.count;
        dense.labels.data()[start] = id;
        queue.assign(1, start);
        const int dw = w * ss, dh = h * ss;
        for (std::size_t i = 0; i < queue.size(); ++i) {
            const int p = queue[i], x = p % dw, y = p / dw;
            for (int q : {x > 0 ? p - 1 : -1, x + 1 < dw ? p + 1 : -1, y > 0 ? p - dw : -1, y + 1 < dh ? p + dw : -1})
                if (q >= 0 && original.data()[q] == l && !dense.labels.data()[q]) {
                    dense.labels.data()[q] = id;
                    queue.push_back(q);
                }
        }
    }
    segment::Regions r = segment::downsample_regions(std::move(dense), ss);
    Drawn out;
    segment::Segmentation& s = out.seg;
    s.supersample = ss;
    s.sigma = 1.0f;
    s.regions.resize(static_cast<std::size_t>(r.count));
    for (std::size_t p = 0; p < r.dense.plane_size(); ++p) {
        const int id = r.dense.data()[p];
        if (id <= 0) continue;
        segment::Region& reg = s.regions[static_cast<std::size_t>(id - 1)];
        const int l = original.data()[p];
        reg.colour = colours[static_cast<std::size_t>(l)];
        reg.region_class = l == 1 ? segment::RegionClass::background : segment::RegionClass::foreground;
        ++reg.area;
    }
    for (auto& reg : s.regions) reg.area /= ss * ss;
    s.labels = std::move(r.labels);
    s.dense_labels = std::move(r.dense);
    s.dense_outline = ImageU8(s.dense_labels.width(), s.dense_labels.height(), 1);
    for (std::size_t p = 0; p < s.dense_outline.plane_size(); ++p)
        s.dense_outline.data()[p] = s.dense_labels.data()[p] == 0;

    out.image = ImageF(w, h, 3);
    constexpr int k = 8;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int j = 0; j < k; ++j)
                for (int i = 0; i < k; ++i) {
                    const auto& c = colours[static_cast<std::size_t>(f(x + (i + 0.5) / k, y + (j + 0.5) / k))];
                    for (int ch = 0; ch < 3; ++ch) out.image.at(x, y, ch) += c[static_cast<std::size_t>(ch)] / (k * k);
                }
    return out;
}

// Well-formed XML in the subset an SVG writer uses: a prolog, elements with quoted attributes,
// properly nested and closed, text without markup characters, one root.
inline std::string xml_error(const std::string& s)
{
    std::vector<std::string> open;
    std::size_t i = 0;
    int roots = 0;
    auto name_char = [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == ':' || c == '.';
    };
    if (s.rfind("<?xml", 0) == 0) {
        i = s.find("?>");
        if (i == std::string::npos) return "unterminated prolog";
        i += 2;
    }
    while (i < s.size()) {
        if (s[i] != '<') {
            if (s[i] == '>' ||
                (s[i] == '&' && s.compare(i, 5, "&amp;") && s.compare(i, 4, "&lt;") && s.compare(i, 4, "&gt;")))
                return "markup character in text at " + std::to_string(i);
            if (open.empty() && !std::isspace(static_cast<unsigned char>(s[i]))) return "text outside the root";
            ++i;
            continue;
        }
        const bool closing = i + 1 < s.size() && s[i + 1] == '/';
        std::size_t j = i + (closing ? 2 : 1);
        const std::size_t name_start = j;
        while (j < s.size() && name_char(s[j])) ++j;
        const std::string name = s.substr(name_start, j - name_start);
        if (name.empty()) return "element without a name at " + std::to_string(i);
        if (closing) {
            if (open.empty() || open.back() != name) return "mismatched </" + name + ">";
            open.pop_back();
            if (j >= s.size() || s[j] != '>') return "bad closing tag " + name;
            i = j + 1;
            continue;
        }
        std::map<std::string, bool> seen;
        for (;;) {
            while (j < s.size() && std::isspace(static_cast<unsigned char>(s[j]))) ++j;
            if (j >= s.size()) return "unterminated <" + name;
            if (s[j] == '>' || s.compare(j, 2, "/>") == 0) break;
            const std::size_t a = j;
            while (j < s.size() && name_char(s[j])) ++j;
            const std::string attr = s.substr(a, j - a);
            if (attr.empty() || j + 1 >= s.size() || s[j] != '=' || s[j + 1] != '"') return "bad attribute in <" + name;
            if (seen[attr]) return "duplicate attribute " + attr;
            seen[attr] = true;
            const std::size_t end = s.find('"', j + 2);
            if (end == std::string::npos) return "unterminated attribute " + attr;
            if (s.substr(j + 2, end - j - 2).find_first_of("<>") != std::string::npos) return "markup in " + attr;
            j = end + 1;
        }
        if (open.empty() && ++roots > 1) return "more than one root";
        if (s[j] == '>') {
            open.push_back(name);
            i = j + 1;
        } else {
            i = j + 2;
        }
    }
    return open.empty() && roots == 1 ? "" : "unclosed elements or no root";
}

// The <path> elements of an SVG written by vector::to_svg (absolute M, L, C, Z) as rasterizer paths.
inline std::vector<vector::FilledPath> read_svg_paths(const std::string& svg)
{
    std::vector<vector::FilledPath> out;
    for (std::size_t at = svg.find("<path"); at != std::string::npos; at = svg.find("<path", at + 1)) {
        const std::size_t end = svg.find("/>", at);
        const std::string tag = svg.substr(at, end - at);
        auto attr = [&](const std::string& n) {
            const std::size_t a = tag.find(" " + n + "=\"") + n.size() + 3;
            return tag.substr(a, tag.find('"', a) - a);
        };
        vector::FilledPath p;
        const std::string fill = attr("fill");
        for (int c = 0; c < 3; ++c) p.colour[c] = std::stoi(fill.substr(1 + 2 * c, 2), nullptr, 16) / 255.0f;
        p.rule = attr("fill-rule") == "evenodd" ? vector::FillRule::evenodd : vector::FillRule::nonzero;
        const std::string d = attr("d");
        std::size_t i = 0;
        auto num = [&] {
            std::size_t used = 0;
            const double v = std::stod(d.substr(i), &used);
            i += used;
            return v;
        };
        vector::Point cur;
        while (i < d.size()) {
            const char c = d[i++];
            if (c == ' ') continue;
            if (c == 'M') {
                cur = {num(), num()};
                p.subpaths.emplace_back();
            } else if (c == 'L') {
                const vector::Point q{num(), num()};
                p.subpaths.back().push_back(vector::line_piece(cur, q));
                cur = q;
            } else if (c == 'C') {
                const vector::Point a{num(), num()}, b{num(), num()}, q{num(), num()};
                p.subpaths.back().push_back({cur, a, b, q, false});
                cur = q;
            }
        }
        out.push_back(std::move(p));
    }
    return out;
}

}  // namespace celkit::test
