// Two-label min-cut on a 4-connected pixel grid: Boost.Graph's boykov_kolmogorov_max_flow over a graph
// type that models the grid implicitly (no adjacency_list is built per cut), for LazyBrush (Sykora et
// al. 2009), which paints by a sequence of such cuts.
//
// Vertices: pixels 0..N-1, then the source N and the sink N+1. Edges, each with its reverse: a pixel
// has 6 out-edges (left, right, up, down, to the source, to the sink; index p*6 + d, missing border
// neighbours skipped), the source and the sink one per pixel (index 6N + p and 7N + p).
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

namespace celkit::paint::detail {

class GridCut {
public:
    GridCut(int width, int height);

    int width() const { return static_cast<int>(w_); }
    int height() const { return static_cast<int>(h_); }

    // Capacity of the (undirected) edge between pixel (x, y) and its right / lower neighbour.
    void set_right(int x, int y, float capacity);
    void set_down(int x, int y, float capacity);
    // Terminal links of pixel (x, y): cost of putting it on the sink side (source link) and on the
    // source side (sink link).
    void set_terminals(int x, int y, float source, float sink);

    // Runs the max-flow; returns the flow (= the cut's capacity).
    double solve();
    // After solve(): whether pixel (x, y) ended on the source side.
    bool source_side(int x, int y) const;

    // ---- the graph, for Boost (public for the traits and free functions in grid_cut.cpp) ----
    struct Edge {
        std::size_t index, src, dst;
        bool operator==(const Edge& o) const { return index == o.index; }
        bool operator!=(const Edge& o) const { return index != o.index; }
    };
    std::size_t pixels() const { return w_ * h_; }
    std::size_t vertex_count() const { return pixels() + 2; }
    std::size_t edge_count() const { return 8 * pixels(); }
    std::size_t source() const { return pixels(); }
    std::size_t sink() const { return pixels() + 1; }
    bool has_edge(std::size_t p, std::size_t d) const;
    std::size_t neighbour(std::size_t p, std::size_t d) const;
    Edge out_edge(std::size_t v, std::size_t k) const;
    std::size_t out_edge_slots(std::size_t v) const { return v < pixels() ? 6 : pixels(); }
    std::size_t reverse(std::size_t e) const;

private:
    std::size_t index(int x, int y) const { return static_cast<std::size_t>(y) * w_ + static_cast<std::size_t>(x); }
    std::size_t w_, h_;
    std::vector<float> capacity_, residual_;
    std::vector<unsigned char> color_;  // boost::default_color_type per vertex after solve()
};

}  // namespace celkit::paint::detail
