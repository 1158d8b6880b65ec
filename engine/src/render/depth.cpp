// Depth layering (render/depth.hpp): regions and constraint groups as connected components
// (ops/components.hpp),
// and levels as longest paths in the constraint graph, found by an iterative DFS that also finds cycles.
#include "celkit/render/depth.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <deque>
#include <limits>
#include <map>
#include <optional>
#include <string>

#include "celkit/ops/components.hpp"

namespace celkit::render {

namespace {

// Shortest text that reads back as the same float, as the scene file writes it ("130", "0.5").
std::string float_text(float v)
{
    char buffer[64];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
    return std::string(buffer, result.ptr);
}

// Appends rather than `"(" + text`: GCC 12 warns falsely (-Wrestrict) on that when inlined.
std::string point_text(const ScenePoint& p)
{
    std::string s = "(";
    s += float_text(p.x);
    s += ", ";
    s += float_text(p.y);
    s += ")";
    return s;
}

std::string depth_path(std::size_t k)
{
    return "depth[" + std::to_string(k) + "]";
}

// Regions: 4-connected components of equal label (union with the left and upper neighbours, then one
// pass in scan order that numbers each root when it is met; roots are first pixels, so they come first).
void label_regions(const ImageI32& labels, std::size_t label_count, DepthLayers& out)
{
    const int w = labels.width(), h = labels.height();
    const std::span<const std::int32_t> value = labels.plane(0);
    for (std::size_t i = 0; i < value.size(); ++i)
        if (value[i] < 0 || static_cast<std::size_t>(value[i]) >= label_count)
            throw InvalidArgument("resolve_depth: label " + std::to_string(value[i]) + " at (" +
                                  std::to_string(i % static_cast<std::size_t>(w)) + ", " +
                                  std::to_string(i / static_cast<std::size_t>(w)) + ") is not one of the scene's " +
                                  std::to_string(label_count) + " labels");
    const ops::Components c = ops::components4(
        w, h, [](std::size_t) { return true; }, [&](std::size_t a, std::size_t b) { return value[a] == value[b]; });
    out.region = ImageI32(w, h, 1);
    std::copy(c.id.begin(), c.id.end(), out.region.plane(0).begin());
    for (const std::size_t f : c.first) out.label.push_back(value[f]);
}

struct Edge {
    int to;          // node behind
    int constraint;  // index of the front_back constraint
};

// One step of a chain of "equal" constraints: constraint `constraint` joins region `from` to `to`.
struct EqualStep {
    int constraint;
    int from;
    int to;
};

class Resolver {
public:
    Resolver(const ImageI32& labels, const std::vector<Label>& scene_labels,
             const std::vector<DepthConstraint>& constraints)
        : scene_labels_(scene_labels), constraints_(constraints)
    {
        if (labels.empty() || labels.channels() != 1)
            throw InvalidArgument("resolve_depth: the label image must have 1 channel");
        label_regions(labels, scene_labels.size(), out_);
    }

    // The layers, or nullopt with problem() saying which constraint is inconsistent and why.
    std::optional<DepthLayers> run()
    {
        if (!resolve_points()) return std::nullopt;
        make_groups();
        if (!check_self_constraints()) return std::nullopt;
        make_graph();
        if (!level_nodes()) return std::nullopt;
        assign_levels();
        return std::move(out_);
    }
    const std::string& problem() const { return problem_; }

private:
    int region_count() const { return static_cast<int>(out_.label.size()); }
    bool transparent(int r) const
    {
        return scene_labels_[static_cast<std::size_t>(out_.label[static_cast<std::size_t>(r)])].kind ==
               LabelKind::transparent;
    }
    const std::string& label_name(int r) const
    {
        return scene_labels_[static_cast<std::size_t>(out_.label[static_cast<std::size_t>(r)])].name;
    }
    int group_of(int r) const { return out_.group[static_cast<std::size_t>(r)]; }

    bool fail(std::string problem)
    {
        problem_ = std::move(problem);
        return false;
    }

    // The region under p, or -1 (problem_ set) outside the frame.
    int region_at(const ScenePoint& p, const std::string& path)
    {
        const int w = out_.region.width(), h = out_.region.height();
        if (!(p.x >= 0.0f && p.x < static_cast<float>(w) && p.y >= 0.0f && p.y < static_cast<float>(h))) {
            fail(path + ": " + point_text(p) + " is outside the frame (" + std::to_string(w) + "x" + std::to_string(h) +
                 ")");
            return -1;
        }
        return out_.region.at(static_cast<int>(std::floor(p.x)), static_cast<int>(std::floor(p.y)));
    }

    // As region_at, and -1 on a transparent region.
    int checked_opaque(const ScenePoint& p, const std::string& path)
    {
        const int r = region_at(p, path);
        if (r >= 0 && transparent(r)) {
            fail(path + ": " + point_text(p) + " lies on transparent label \"" + label_name(r) +
                 "\", which is always farthest");
            return -1;
        }
        return r;
    }

    // Regions under every point; front and equal points must be opaque (a transparent back is redundant).
    bool resolve_points()
    {
        const std::size_t m = constraints_.size();
        front_.assign(m, -1);
        back_.assign(m, -1);
        equal_.assign(m, {});
        constrained_.assign(static_cast<std::size_t>(region_count()), 0);
        for (std::size_t k = 0; k < m; ++k) {
            const DepthConstraint& c = constraints_[k];
            const std::string path = depth_path(k);
            if (c.kind == DepthKind::front_back) {
                front_[k] = checked_opaque(c.front, path + ".front");
                if (front_[k] < 0) return false;
                back_[k] = region_at(c.back, path + ".back");
                if (back_[k] < 0) return false;
                constrained_[static_cast<std::size_t>(front_[k])] = 1;
                if (!transparent(back_[k])) constrained_[static_cast<std::size_t>(back_[k])] = 1;
            } else {
                if (c.equal.size() < 2) return fail(path + ".equal: needs at least two points");
                for (std::size_t i = 0; i < c.equal.size(); ++i) {
                    const int r = checked_opaque(c.equal[i], path + ".equal[" + std::to_string(i) + "]");
                    if (r < 0) return false;
                    constrained_[static_cast<std::size_t>(r)] = 1;
                    if (std::find(equal_[k].begin(), equal_[k].end(), r) == equal_[k].end()) equal_[k].push_back(r);
                }
            }
        }
        return true;
    }

    // Groups: regions joined by equal constraints, numbered in order of their first (smallest) region.
    void make_groups()
    {
        const auto regions = static_cast<std::size_t>(region_count());
        ops::DisjointSets sets(regions);
        for (const std::vector<int>& e : equal_)
            for (int r : e) sets.unite(e.front(), r);
        std::vector<std::size_t> first;
        const std::vector<std::int32_t> id = sets.number([](std::size_t) { return true; }, first);
        out_.group.assign(id.begin(), id.end());
    }

    // Shortest chain of equal constraints from region `from` to region `to` (same group, from != to);
    // breadth first over constraints in index order, so the chain is deterministic.
    std::vector<EqualStep> equal_chain(int from, int to) const
    {
        std::map<int, std::vector<int>> by_region;  // region -> equal constraints on it, ascending
        for (std::size_t k = 0; k < equal_.size(); ++k)
            for (int r : equal_[k]) by_region[r].push_back(static_cast<int>(k));
        std::map<int, EqualStep> reached{{from, {-1, from, from}}};
        std::deque<int> queue{from};
        while (!queue.empty() && !reached.count(to)) {
            const int a = queue.front();
            queue.pop_front();
            for (int k : by_region[a])
                for (int r : equal_[static_cast<std::size_t>(k)])
                    if (reached.emplace(r, EqualStep{k, a, r}).second) queue.push_back(r);
        }
        std::vector<EqualStep> chain;
        for (int r = to; r != from; r = reached.at(r).from) chain.push_back(reached.at(r));
        std::reverse(chain.begin(), chain.end());
        return chain;
    }

    // The first point of equal constraint k that lies in region r.
    const ScenePoint& equal_point(const EqualStep& s, int r) const
    {
        const DepthConstraint& c = constraints_[static_cast<std::size_t>(s.constraint)];
        for (const ScenePoint& p : c.equal)
            if (out_.region.at(static_cast<int>(std::floor(p.x)), static_cast<int>(std::floor(p.y))) == r) return p;
        return c.equal.front();  // unreachable: the step came from this constraint's regions
    }

    std::string describe_front_back(std::size_t k) const
    {
        const DepthConstraint& c = constraints_[k];
        return depth_path(k) + " (front " + point_text(c.front) + " \"" + label_name(front_[k]) + "\" over back " +
               point_text(c.back) + " \"" + label_name(back_[k]) + "\")";
    }

    std::string describe_equal(const EqualStep& s) const
    {
        return depth_path(static_cast<std::size_t>(s.constraint)) + " (equal " + point_text(equal_point(s, s.from)) +
               " \"" + label_name(s.from) + "\" and " + point_text(equal_point(s, s.to)) + " \"" + label_name(s.to) +
               "\")";
    }

    // A front_back inside one region or one equal group contradicts itself (a cycle of one edge).
    bool check_self_constraints()
    {
        for (std::size_t k = 0; k < constraints_.size(); ++k) {
            if (constraints_[k].kind != DepthKind::front_back) continue;
            const int f = front_[k], b = back_[k];
            if (f == b)
                return fail(depth_path(k) + ": front and back lie in the same region (label \"" + label_name(f) + "\")");
            if (group_of(f) == group_of(b)) {
                std::string by;
                for (const EqualStep& s : equal_chain(f, b))
                    by += (by.empty() ? "" : ", ") + depth_path(static_cast<std::size_t>(s.constraint));
                return fail(depth_path(k) + ": front " + point_text(constraints_[k].front) + " \"" + label_name(f) +
                            "\" and back " + point_text(constraints_[k].back) + " \"" + label_name(b) +
                            "\" lie in regions made equal by " + by);
            }
        }
        return true;
    }

    // Nodes: the groups of constrained opaque regions, in group order. Edges: front_back constraints
    // whose back is opaque. Unconstrained regions stay out of the graph: they would only be sinks at
    // level 1, so a node touching one just starts at level 2.
    void make_graph()
    {
        const auto regions = static_cast<std::size_t>(region_count());
        std::vector<int> node_groups;
        for (std::size_t r = 0; r < regions; ++r)
            if (constrained_[r]) node_groups.push_back(out_.group[r]);
        std::sort(node_groups.begin(), node_groups.end());
        node_groups.erase(std::unique(node_groups.begin(), node_groups.end()), node_groups.end());
        node_of_group_.assign(regions, -1);
        for (std::size_t i = 0; i < node_groups.size(); ++i)
            node_of_group_[static_cast<std::size_t>(node_groups[i])] = static_cast<int>(i);
        edges_.assign(node_groups.size(), {});
        for (std::size_t k = 0; k < constraints_.size(); ++k)
            if (constraints_[k].kind == DepthKind::front_back && !transparent(back_[k]))
                edges_[node(front_[k])].push_back({static_cast<int>(node(back_[k])), static_cast<int>(k)});

        // Implicit "in front of" edges to unconstrained opaque neighbours: labels differ across every
        // region boundary, so only pixel pairs of different labels need looking at.
        base_level_.assign(node_groups.size(), 1);
        const int w = out_.region.width(), h = out_.region.height();
        const std::span<const std::int32_t> region = out_.region.plane(0);
        auto touch = [&](std::int32_t a, std::int32_t b) {
            const auto sa = static_cast<std::size_t>(a), sb = static_cast<std::size_t>(b);
            if (constrained_[sa] && !constrained_[sb] && !transparent(b))
                base_level_[node(a)] = 2;
            else if (constrained_[sb] && !constrained_[sa] && !transparent(a))
                base_level_[node(b)] = 2;
        };
        for (int y = 0; y < h; ++y) {
            const std::size_t row = static_cast<std::size_t>(y) * static_cast<std::size_t>(w);
            for (int x = 0; x < w; ++x) {
                const std::size_t i = row + static_cast<std::size_t>(x);
                if (x + 1 < w && region[i + 1] != region[i]) touch(region[i], region[i + 1]);
                if (y + 1 < h && region[i + static_cast<std::size_t>(w)] != region[i])
                    touch(region[i], region[i + static_cast<std::size_t>(w)]);
            }
        }
    }

    std::size_t node(int region) const
    {
        return static_cast<std::size_t>(node_of_group_[static_cast<std::size_t>(group_of(region))]);
    }

    // Iterative DFS with colours; a node's level is set when it finishes (its successors are finished
    // then, or one of them is on the stack and closes a cycle).
    bool level_nodes()
    {
        const std::size_t nodes = edges_.size();
        enum : unsigned char { white, grey, black };
        std::vector<unsigned char> colour(nodes, white);
        node_level_.assign(nodes, 0);
        struct Frame {
            std::size_t node;
            std::size_t next;  // next edge to follow
            int via;           // constraint of the edge that led here (-1 at a root)
        };
        std::vector<Frame> stack;
        for (std::size_t root = 0; root < nodes; ++root) {
            if (colour[root] != white) continue;
            colour[root] = grey;
            stack.push_back({root, 0, -1});
            while (!stack.empty()) {
                Frame& top = stack.back();
                if (top.next < edges_[top.node].size()) {
                    const Edge e = edges_[top.node][top.next++];
                    const auto to = static_cast<std::size_t>(e.to);
                    if (colour[to] == white) {
                        colour[to] = grey;
                        stack.push_back({to, 0, e.constraint});  // invalidates top
                    } else if (colour[to] == grey) {
                        std::vector<int> cycle{e.constraint};
                        for (std::size_t i = stack.size() - 1; stack[i].node != to; --i) cycle.push_back(stack[i].via);
                        std::reverse(cycle.begin(), cycle.end());  // the order of the edges along the cycle
                        return fail(cycle_text(cycle));
                    }
                    continue;
                }
                int level = base_level_[top.node];
                for (const Edge& e : edges_[top.node])
                    level = std::max(level, 1 + node_level_[static_cast<std::size_t>(e.to)]);
                node_level_[top.node] = level;
                colour[top.node] = black;
                stack.pop_back();
            }
        }
        return true;
    }

    // cycle: front_back constraints, each one's back group is the next one's front group. Named from the
    // smallest index, with the equal constraints that join a back region to the next front region.
    std::string cycle_text(std::vector<int> cycle) const
    {
        std::rotate(cycle.begin(), std::min_element(cycle.begin(), cycle.end()), cycle.end());
        std::string text;
        for (std::size_t i = 0; i < cycle.size(); ++i) {
            const auto k = static_cast<std::size_t>(cycle[i]);
            const auto next = static_cast<std::size_t>(cycle[(i + 1) % cycle.size()]);
            text += (text.empty() ? "" : ", ") + describe_front_back(k);
            if (back_[k] != front_[next])
                for (const EqualStep& s : equal_chain(back_[k], front_[next])) text += ", " + describe_equal(s);
        }
        return "depth constraints contradict each other: " + text + " form a cycle";
    }

    void assign_levels()
    {
        const auto regions = static_cast<std::size_t>(region_count());
        out_.level.assign(regions, 0);
        out_.max_level = 0;
        for (std::size_t r = 0; r < regions; ++r) {
            const int ri = static_cast<int>(r);
            int level = 0;
            if (transparent(ri))
                level = 0;
            else if (constrained_[r])
                level = node_level_[node(ri)];
            else
                level = 1;
            out_.level[r] = level;
            out_.max_level = std::max(out_.max_level, level);
        }
    }

    const std::vector<Label>& scene_labels_;
    const std::vector<DepthConstraint>& constraints_;
    DepthLayers out_;
    std::string problem_;                       // why run() found the constraints inconsistent
    std::vector<int> front_, back_;             // per constraint: regions under front / back (front_back)
    std::vector<std::vector<int>> equal_;       // per constraint: distinct regions under the points (equal)
    std::vector<unsigned char> constrained_;    // per region: an opaque region under some constraint point
    std::vector<int> node_of_group_;            // per group: graph node or -1
    std::vector<std::vector<Edge>> edges_;      // per node: the nodes it is in front of
    std::vector<int> base_level_, node_level_;  // per node
};

}  // namespace

DepthLayers resolve_depth(const ImageI32& labels, const std::vector<Label>& scene_labels,
                          const std::vector<DepthConstraint>& constraints)
{
    Resolver resolver(labels, scene_labels, constraints);
    std::optional<DepthLayers> layers = resolver.run();
    if (!layers) throw InvalidArgument(resolver.problem());
    return std::move(*layers);
}

std::string depth_conflict(const ImageI32& labels, const std::vector<Label>& scene_labels,
                           const std::vector<DepthConstraint>& constraints)
{
    Resolver resolver(labels, scene_labels, constraints);
    return resolver.run() ? std::string() : resolver.problem();
}

ImageF depth_map(const DepthLayers& layers)
{
    if (layers.region.empty()) throw InvalidArgument("depth_map: no regions");
    ImageF d(layers.region.width(), layers.region.height(), 1);
    const std::span<const std::int32_t> region = layers.region.plane(0);
    const std::span<float> out = d.plane(0);
    for (std::size_t i = 0; i < out.size(); ++i)
        out[i] = static_cast<float>(layers.level[static_cast<std::size_t>(region[i])]);
    return d;
}

}  // namespace celkit::render
