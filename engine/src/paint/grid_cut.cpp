// GridCut (grid_cut.hpp): the implicit grid as a Boost.Graph (incidence, vertex-list and edge-list
// graph, as boykov_kolmogorov_max_flow's concept checks require) and the max-flow call.
#include "grid_cut.hpp"

#include <boost/graph/boykov_kolmogorov_max_flow.hpp>
#include <boost/graph/graph_traits.hpp>
#include <boost/iterator/counting_iterator.hpp>
#include <boost/iterator/iterator_facade.hpp>
#include <boost/property_map/property_map.hpp>

#include "celkit/core/error.hpp"

namespace celkit::paint::detail {

namespace {

using Edge = GridCut::Edge;

class OutEdgeIterator : public boost::iterator_facade<OutEdgeIterator, Edge, boost::forward_traversal_tag, Edge> {
public:
    OutEdgeIterator() = default;
    OutEdgeIterator(const GridCut* g, std::size_t v, std::size_t k) : g_(g), v_(v), k_(k) { skip(); }

private:
    friend class boost::iterator_core_access;
    void skip()
    {
        if (v_ < g_->pixels())
            while (k_ < 6 && !g_->has_edge(v_, k_)) ++k_;
    }
    Edge dereference() const { return g_->out_edge(v_, k_); }
    bool equal(const OutEdgeIterator& o) const { return v_ == o.v_ && k_ == o.k_; }
    void increment()
    {
        ++k_;
        skip();
    }
    const GridCut* g_ = nullptr;
    std::size_t v_ = 0, k_ = 0;
};

std::pair<OutEdgeIterator, OutEdgeIterator> out_edges_of(std::size_t v, const GridCut& g)
{
    return {OutEdgeIterator(&g, v, 0), OutEdgeIterator(&g, v, g.out_edge_slots(v))};
}

// Every edge: the out-edges of vertex 0, 1, ... in turn.
class EdgeIterator : public boost::iterator_facade<EdgeIterator, Edge, boost::forward_traversal_tag, Edge> {
public:
    EdgeIterator() = default;
    EdgeIterator(const GridCut* g, std::size_t v) : g_(g), v_(v)
    {
        if (v_ < g_->vertex_count()) std::tie(it_, end_) = out_edges_of(v_, *g_);
        settle();
    }

private:
    friend class boost::iterator_core_access;
    void settle()
    {
        while (v_ < g_->vertex_count() && it_ == end_)
            if (++v_ < g_->vertex_count()) std::tie(it_, end_) = out_edges_of(v_, *g_);
    }
    Edge dereference() const { return *it_; }
    bool equal(const EdgeIterator& o) const { return v_ == o.v_ && (v_ >= g_->vertex_count() || it_ == o.it_); }
    void increment()
    {
        ++it_;
        settle();
    }
    const GridCut* g_ = nullptr;
    std::size_t v_ = 0;
    OutEdgeIterator it_, end_;
};

struct EdgeIndexMap {
    using key_type = Edge;
    using value_type = std::size_t;
    using reference = std::size_t;
    using category = boost::readable_property_map_tag;
};
std::size_t get(EdgeIndexMap, const Edge& e) { return e.index; }

struct ReverseEdgeMap {
    const GridCut* g;
    using key_type = Edge;
    using value_type = Edge;
    using reference = Edge;
    using category = boost::readable_property_map_tag;
};
Edge get(const ReverseEdgeMap& m, const Edge& e) { return {m.g->reverse(e.index), e.dst, e.src}; }

}  // namespace

}  // namespace celkit::paint::detail

namespace boost {
template <>
struct graph_traits<celkit::paint::detail::GridCut> {
    using vertex_descriptor = std::size_t;
    using edge_descriptor = celkit::paint::detail::GridCut::Edge;
    using directed_category = directed_tag;
    using edge_parallel_category = allow_parallel_edge_tag;
    struct traversal_category : incidence_graph_tag, vertex_list_graph_tag, edge_list_graph_tag {};
    using vertex_iterator = counting_iterator<std::size_t>;
    using out_edge_iterator = celkit::paint::detail::OutEdgeIterator;
    using edge_iterator = celkit::paint::detail::EdgeIterator;
    using degree_size_type = std::size_t;
    using vertices_size_type = std::size_t;
    using edges_size_type = std::size_t;
    using in_edge_iterator = void;
    using adjacency_iterator = void;
    static vertex_descriptor null_vertex() { return static_cast<std::size_t>(-1); }
};
}  // namespace boost

namespace celkit::paint::detail {

// The free functions Boost finds by argument-dependent lookup.
std::size_t source(const GridCut::Edge& e, const GridCut&) { return e.src; }
std::size_t target(const GridCut::Edge& e, const GridCut&) { return e.dst; }
std::pair<OutEdgeIterator, OutEdgeIterator> out_edges(std::size_t v, const GridCut& g) { return out_edges_of(v, g); }
std::size_t out_degree(std::size_t v, const GridCut& g)
{
    std::size_t n = 0;
    for (auto [a, b] = out_edges_of(v, g); a != b; ++a) ++n;
    return n;
}
std::pair<boost::counting_iterator<std::size_t>, boost::counting_iterator<std::size_t>> vertices(const GridCut& g)
{
    return {boost::counting_iterator<std::size_t>(0), boost::counting_iterator<std::size_t>(g.vertex_count())};
}
std::size_t num_vertices(const GridCut& g) { return g.vertex_count(); }
std::pair<EdgeIterator, EdgeIterator> edges(const GridCut& g) { return {EdgeIterator(&g, 0), EdgeIterator(&g, g.vertex_count())}; }
std::size_t num_edges(const GridCut& g) { return g.edge_count(); }

GridCut::GridCut(int width, int height)
    : w_(static_cast<std::size_t>(width)), h_(static_cast<std::size_t>(height))
{
    if (width <= 0 || height <= 0) throw InvalidArgument("grid cut: size must be positive");
    capacity_.assign(edge_count(), 0.0f);
}

bool GridCut::has_edge(std::size_t p, std::size_t d) const
{
    const std::size_t x = p % w_, y = p / w_;
    switch (d) {
        case 0: return x > 0;
        case 1: return x + 1 < w_;
        case 2: return y > 0;
        case 3: return y + 1 < h_;
        default: return true;
    }
}

std::size_t GridCut::neighbour(std::size_t p, std::size_t d) const
{
    switch (d) {
        case 0: return p - 1;
        case 1: return p + 1;
        case 2: return p - w_;
        case 3: return p + w_;
        case 4: return source();
        default: return sink();
    }
}

GridCut::Edge GridCut::out_edge(std::size_t v, std::size_t k) const
{
    if (v == source()) return {6 * pixels() + k, v, k};
    if (v == sink()) return {7 * pixels() + k, v, k};
    return {v * 6 + k, v, neighbour(v, k)};
}

std::size_t GridCut::reverse(std::size_t e) const
{
    const std::size_t n = pixels();
    if (e >= 7 * n) return (e - 7 * n) * 6 + 5;
    if (e >= 6 * n) return (e - 6 * n) * 6 + 4;
    const std::size_t p = e / 6, d = e % 6;
    if (d == 4) return 6 * n + p;
    if (d == 5) return 7 * n + p;
    static constexpr std::size_t opposite[4] = {1, 0, 3, 2};
    return neighbour(p, d) * 6 + opposite[d];
}

void GridCut::set_right(int x, int y, float capacity)
{
    const std::size_t p = index(x, y);
    capacity_[p * 6 + 1] = capacity;
    capacity_[(p + 1) * 6 + 0] = capacity;
}

void GridCut::set_down(int x, int y, float capacity)
{
    const std::size_t p = index(x, y);
    capacity_[p * 6 + 3] = capacity;
    capacity_[(p + w_) * 6 + 2] = capacity;
}

void GridCut::set_terminals(int x, int y, float source_capacity, float sink_capacity)
{
    const std::size_t p = index(x, y), n = pixels();
    capacity_[6 * n + p] = source_capacity;  // source -> p
    capacity_[p * 6 + 5] = sink_capacity;    // p -> sink
    capacity_[p * 6 + 4] = 0.0f;             // reverses of the terminal links carry no capacity
    capacity_[7 * n + p] = 0.0f;
}

double GridCut::solve()
{
    residual_.assign(edge_count(), 0.0f);
    std::vector<boost::default_color_type> color(vertex_count());
    std::vector<long> distance(vertex_count());
    std::vector<Edge> predecessor(vertex_count());
    const auto vertex_id = boost::typed_identity_property_map<std::size_t>();
    const double flow = boost::boykov_kolmogorov_max_flow(
        *this, boost::make_iterator_property_map(capacity_.begin(), EdgeIndexMap{}),
        boost::make_iterator_property_map(residual_.begin(), EdgeIndexMap{}), ReverseEdgeMap{this},
        boost::make_iterator_property_map(predecessor.begin(), vertex_id),
        boost::make_iterator_property_map(color.begin(), vertex_id),
        boost::make_iterator_property_map(distance.begin(), vertex_id), vertex_id, source(), sink());
    color_.resize(color.size());
    for (std::size_t i = 0; i < color.size(); ++i) color_[i] = static_cast<unsigned char>(color[i]);
    return flow;
}

bool GridCut::source_side(int x, int y) const
{
    if (color_.empty()) throw Error("grid cut: source_side() before solve()");
    // Boost's BK colours the source's search tree black; free vertices (gray) join the sink side.
    return color_[index(x, y)] == static_cast<unsigned char>(boost::black_color);
}

}  // namespace celkit::paint::detail
