// The vectorization pipeline (vector/vectorize.hpp): faces, boundary chains, one fit per chain, and
// the shapes' closed paths assembled from their chains.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "celkit/vector/faces.hpp"
#include "celkit/vector/vectorize.hpp"

namespace celkit::vector {

namespace {

class Stopwatch {
public:
    explicit Stopwatch(std::vector<segment::StageTime>& times) : times_(times) {}
    void lap(const char* name)
    {
        const auto now = std::chrono::steady_clock::now();
        times_.push_back({name, std::chrono::duration<double, std::milli>(now - last_).count()});
        last_ = now;
    }

private:
    std::vector<segment::StageTime>& times_;
    std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

std::int64_t node_key(LatticePoint p)
{
    return (static_cast<std::int64_t>(p.y) << 32) | static_cast<std::uint32_t>(p.x);
}

struct Ends {
    LatticePoint start, end;
    bool closed;
};

// Closed loops of one face from its oriented chain uses: each use runs from its start node to its
// end node with the face on its left, and around every node the face's boundary enters as often as
// it leaves, so following end -> start always closes. Which use continues at a node where several
// leave (faces touching at a corner) does not change the filled area under either fill rule.
std::vector<Loop> link_loops(const std::vector<ChainUse>& uses, const std::vector<Ends>& ends)
{
    auto from = [&](const ChainUse& u) { return u.reversed ? ends[u.chain].end : ends[u.chain].start; };
    auto to = [&](const ChainUse& u) { return u.reversed ? ends[u.chain].start : ends[u.chain].end; };
    std::unordered_map<std::int64_t, std::vector<int>> leaving;
    for (std::size_t i = 0; i < uses.size(); ++i)
        if (!ends[uses[i].chain].closed) leaving[node_key(from(uses[i]))].push_back(static_cast<int>(i));
    std::vector<bool> used(uses.size(), false);
    std::vector<Loop> loops;
    for (std::size_t i = 0; i < uses.size(); ++i) {
        if (used[i]) continue;
        used[i] = true;
        Loop loop{uses[i]};
        if (!ends[uses[i].chain].closed) {
            const std::int64_t home = node_key(from(uses[i]));
            std::int64_t at = node_key(to(uses[i]));
            while (at != home) {
                std::vector<int>& out = leaving[at];
                while (!out.empty() && used[static_cast<std::size_t>(out.back())]) out.pop_back();
                if (out.empty()) throw Error("vectorize: an open boundary (internal error)");
                const int next = out.back();
                used[static_cast<std::size_t>(next)] = true;
                loop.push_back(uses[static_cast<std::size_t>(next)]);
                at = node_key(to(uses[static_cast<std::size_t>(next)]));
            }
        }
        loops.push_back(std::move(loop));
    }
    return loops;
}

}  // namespace

const char* layer_name(Layer l)
{
    switch (l) {
        case Layer::background:
            return "background";
        case Layer::foreground:
            return "foreground";
        default:
            return "outlines";
    }
}

VectorImage vectorize(const segment::Segmentation& s, const VectorParams& params)
{
    const int count = static_cast<int>(s.regions.size());
    if (s.dense_labels.empty() || s.supersample < 1) throw InvalidArgument("vectorize: empty segmentation");
    if (!(params.fit.tolerance > 0.0)) throw InvalidArgument("vectorize: tolerance must be positive");
    std::vector<bool> keep;
    if (!params.regions.empty()) {
        keep.assign(static_cast<std::size_t>(count) + 1, false);
        for (int id : params.regions) {
            if (id < 1 || id > count)
                throw InvalidArgument("vectorize: region " + std::to_string(id) + " does not exist (ids 1.." +
                                      std::to_string(count) + ")");
            keep[static_cast<std::size_t>(id)] = true;
        }
    }
    VectorImage out;
    out.width = s.labels.width();
    out.height = s.labels.height();
    Stopwatch clock(out.times);

    const double k2 = static_cast<double>(s.supersample) * s.supersample;
    FaceMap faces = label_faces(s.dense_labels, count, keep, params.fragment_mask,
                                static_cast<long>(std::floor(params.max_speck_area * k2)));
    clock.lap("faces");
    std::vector<CrackChain> cracks = trace_boundaries(faces.faces);
    faces.faces = ImageI32();  // the largest buffer; chains hold all that is needed from here on
    clock.lap("boundary tracing");

    std::vector<Ends> ends(cracks.size());
    out.chains.resize(cracks.size());
    for (std::size_t i = 0; i < cracks.size(); ++i) {
        CrackChain& c = cracks[i];
        int corners = 0;
        out.chains[i] = {c.left, c.right, fit_chain(c, s.supersample, params.fit, &corners)};
        out.corners += corners;
        ends[i] = {c.vertices.front(), c.vertices.back(), c.closed};
        c.vertices = {};
    }
    clock.lap("curve fitting");

    std::vector<std::vector<ChainUse>> uses(faces.region.size());
    for (std::size_t i = 0; i < out.chains.size(); ++i) {
        const Chain& c = out.chains[i];
        if (c.left >= 0) uses[static_cast<std::size_t>(c.left)].push_back({static_cast<int>(i), false});
        if (c.right >= 0) uses[static_cast<std::size_t>(c.right)].push_back({static_cast<int>(i), true});
    }
    for (std::size_t f = 0; f < uses.size(); ++f) {
        if (uses[f].empty()) continue;
        Shape shape;
        shape.region = faces.region[f];
        if (shape.region > 0) {
            const segment::Region& r = s.regions[static_cast<std::size_t>(shape.region - 1)];
            shape.layer = r.region_class == segment::RegionClass::background ? Layer::background : Layer::foreground;
            shape.colour = r.colour;
        } else {
            shape.layer = Layer::outline;
            shape.colour = params.outline_colour;
        }
        shape.loops = link_loops(uses[f], ends);
        out.shapes.push_back(std::move(shape));
    }
    std::stable_sort(out.shapes.begin(), out.shapes.end(),
                     [](const Shape& a, const Shape& b) { return a.layer < b.layer; });
    clock.lap("path assembly");
    return out;
}

std::array<float, 3> outline_colour(const segment::Segmentation& s, const ImageF& image)
{
    if (image.width() != s.labels.width() || image.height() != s.labels.height())
        throw InvalidArgument("outline_colour: image and segmentation differ in size");
    std::array<std::vector<float>, 3> samples;
    const int ch = image.channels();
    for (std::size_t p = 0; p < image.plane_size(); ++p) {
        if (s.labels.data()[p] != 0) continue;
        const float a = ch == 2 || ch == 4 ? image.plane(ch - 1)[p] : 1.0f;
        for (int c = 0; c < 3; ++c) {
            const float v = image.plane(ch >= 3 ? c : 0)[p];
            samples[static_cast<std::size_t>(c)].push_back(v * a + (1.0f - a));
        }
    }
    std::array<float, 3> out{0.0f, 0.0f, 0.0f};
    for (std::size_t c = 0; c < 3; ++c) {
        auto& v = samples[c];
        if (v.empty()) continue;
        std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
        out[c] = v[v.size() / 2];
    }
    return out;
}

VectorCounts count(const VectorImage& v)
{
    VectorCounts c;
    c.paths = static_cast<long>(v.shapes.size());
    for (const Chain& ch : v.chains) c.fitted += static_cast<long>(ch.pieces.size());
    for (const Shape& s : v.shapes)
        for (const Loop& l : s.loops)
            for (const ChainUse& u : l)
                c.segments += static_cast<long>(v.chains[static_cast<std::size_t>(u.chain)].pieces.size());
    c.nodes = c.segments;
    return c;
}

std::vector<std::vector<Bezier>> subpaths(const VectorImage& v, const Shape& shape)
{
    std::vector<std::vector<Bezier>> out;
    for (const Loop& loop : shape.loops) {
        std::vector<Bezier> path;
        for (const ChainUse& u : loop) {
            const std::vector<Bezier>& p = v.chains[static_cast<std::size_t>(u.chain)].pieces;
            if (u.reversed)
                for (auto it = p.rbegin(); it != p.rend(); ++it) path.push_back(it->reversed());
            else
                path.insert(path.end(), p.begin(), p.end());
        }
        out.push_back(std::move(path));
    }
    return out;
}

}  // namespace celkit::vector
