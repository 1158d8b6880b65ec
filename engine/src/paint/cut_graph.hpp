// Two-terminal min-cut on a sparse graph: Boost.Graph's boykov_kolmogorov_max_flow over a compressed
// (CSR) graph type that models Boost's graph concepts directly, for LazyBrush (Sykora et al. 2009),
// which paints by a sequence of such cuts. LazyBrush builds one per cut from the pixel grid, with
// paper far from any line contracted to one node per connected area (lazybrush.cpp); no Boost
// adjacency_list is built.
//
// Vertices: nodes 0..N-1, then the source N and the sink N+1. Every undirected edge becomes two arcs
// that are each other's reverse; a terminal link is an arc from the source (or to the sink) with a
// zero-capacity reverse. Parallel edges are allowed.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace celkit::paint::detail {

class CutGraph {
public:
    explicit CutGraph(std::size_t nodes);

    std::size_t nodes() const { return nodes_; }
    // An undirected edge of the given capacity between two different nodes.
    void add_edge(std::size_t a, std::size_t b, float capacity);
    // Adds to the terminal links of a node: the cost of putting it on the sink side (source link) and
    // on the source side (sink link).
    void add_terminals(std::size_t node, float source, float sink);

    // Builds the arcs and runs the max-flow (once); returns the flow (= the cut's capacity).
    double solve();
    // After solve(): whether the node ended on the source side.
    bool source_side(std::size_t node) const;

    // ---- the graph, for Boost (public for the traits and free functions in cut_graph.cpp) ----
    struct Edge {
        std::size_t index;
        bool operator==(const Edge& o) const { return index == o.index; }
        bool operator!=(const Edge& o) const { return index != o.index; }
    };
    std::size_t vertex_count() const { return nodes_ + 2; }
    std::size_t arc_count() const { return head_.size(); }
    std::size_t source() const { return nodes_; }
    std::size_t sink() const { return nodes_ + 1; }
    std::size_t arc_begin(std::size_t v) const { return first_[v]; }
    std::size_t arc_end(std::size_t v) const { return first_[v + 1]; }
    std::size_t tail(std::size_t arc) const { return tail_[arc]; }
    std::size_t head(std::size_t arc) const { return head_[arc]; }
    std::size_t reverse(std::size_t arc) const { return reverse_[arc]; }

private:
    void build();

    struct Pending {
        std::uint32_t a, b;
        float capacity;
    };
    std::size_t nodes_;
    std::vector<Pending> edges_;
    std::vector<float> source_cap_, sink_cap_;
    // CSR arcs, grouped by tail vertex.
    std::vector<std::size_t> first_;
    std::vector<std::uint32_t> tail_, head_, reverse_;
    std::vector<float> capacity_, residual_;
    std::vector<unsigned char> color_;  // boost::default_color_type per vertex after solve()
};

}  // namespace celkit::paint::detail
