// CutGraph (cut_graph.hpp): the CSR arcs as a Boost.Graph (incidence, vertex-list and edge-list graph,
// as boykov_kolmogorov_max_flow's concept checks require) and the max-flow call.
#include "cut_graph.hpp"

#include <boost/graph/boykov_kolmogorov_max_flow.hpp>
#include <boost/graph/graph_traits.hpp>
#include <boost/iterator/counting_iterator.hpp>
#include <boost/iterator/iterator_facade.hpp>
#include <boost/property_map/property_map.hpp>
#include <limits>

#include "celkit/core/error.hpp"

namespace celkit::paint::detail {

namespace {

using Edge = CutGraph::Edge;

// Arcs k, k+1, ...: out-edges of one vertex (a contiguous CSR range) or, for edges(), all arcs.
class ArcIterator : public boost::iterator_facade<ArcIterator, Edge, boost::random_access_traversal_tag, Edge> {
public:
    ArcIterator() = default;
    explicit ArcIterator(std::size_t k) : k_(k) {}

private:
    friend class boost::iterator_core_access;
    Edge dereference() const { return {k_}; }
    bool equal(const ArcIterator& o) const { return k_ == o.k_; }
    void increment() { ++k_; }
    void decrement() { --k_; }
    void advance(std::ptrdiff_t n) { k_ = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(k_) + n); }
    std::ptrdiff_t distance_to(const ArcIterator& o) const
    {
        return static_cast<std::ptrdiff_t>(o.k_) - static_cast<std::ptrdiff_t>(k_);
    }
    std::size_t k_ = 0;
};

struct EdgeIndexMap {
    using key_type = Edge;
    using value_type = std::size_t;
    using reference = std::size_t;
    using category = boost::readable_property_map_tag;
};
std::size_t get(EdgeIndexMap, const Edge& e) { return e.index; }

struct ReverseEdgeMap {
    const CutGraph* g;
    using key_type = Edge;
    using value_type = Edge;
    using reference = Edge;
    using category = boost::readable_property_map_tag;
};
Edge get(const ReverseEdgeMap& m, const Edge& e) { return {m.g->reverse(e.index)}; }

}  // namespace

}  // namespace celkit::paint::detail

namespace boost {
template <>
struct graph_traits<celkit::paint::detail::CutGraph> {
    using vertex_descriptor = std::size_t;
    using edge_descriptor = celkit::paint::detail::CutGraph::Edge;
    using directed_category = directed_tag;
    using edge_parallel_category = allow_parallel_edge_tag;
    struct traversal_category : incidence_graph_tag, vertex_list_graph_tag, edge_list_graph_tag {};
    using vertex_iterator = counting_iterator<std::size_t>;
    using out_edge_iterator = celkit::paint::detail::ArcIterator;
    using edge_iterator = celkit::paint::detail::ArcIterator;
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
std::size_t source(const CutGraph::Edge& e, const CutGraph& g) { return g.tail(e.index); }
std::size_t target(const CutGraph::Edge& e, const CutGraph& g) { return g.head(e.index); }
std::pair<ArcIterator, ArcIterator> out_edges(std::size_t v, const CutGraph& g)
{
    return {ArcIterator(g.arc_begin(v)), ArcIterator(g.arc_end(v))};
}
std::size_t out_degree(std::size_t v, const CutGraph& g) { return g.arc_end(v) - g.arc_begin(v); }
std::pair<boost::counting_iterator<std::size_t>, boost::counting_iterator<std::size_t>> vertices(const CutGraph& g)
{
    return {boost::counting_iterator<std::size_t>(0), boost::counting_iterator<std::size_t>(g.vertex_count())};
}
std::size_t num_vertices(const CutGraph& g) { return g.vertex_count(); }
std::pair<ArcIterator, ArcIterator> edges(const CutGraph& g) { return {ArcIterator(0), ArcIterator(g.arc_count())}; }
std::size_t num_edges(const CutGraph& g) { return g.arc_count(); }

CutGraph::CutGraph(std::size_t nodes) : nodes_(nodes), source_cap_(nodes, 0.0f), sink_cap_(nodes, 0.0f)
{
    if (nodes == 0) throw InvalidArgument("cut graph: at least one node");
    if (nodes + 2 > std::numeric_limits<std::uint32_t>::max()) throw InvalidArgument("cut graph: too many nodes");
}

void CutGraph::add_edge(std::size_t a, std::size_t b, float capacity)
{
    if (a >= nodes_ || b >= nodes_ || a == b) throw InvalidArgument("cut graph: bad edge");
    edges_.push_back({static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b), capacity});
}

void CutGraph::add_terminals(std::size_t node, float source_capacity, float sink_capacity)
{
    if (node >= nodes_) throw InvalidArgument("cut graph: bad node");
    source_cap_[node] += source_capacity;
    sink_cap_[node] += sink_capacity;
}

// Counting sort of the arcs by tail vertex; each arc's reverse is found by construction order.
void CutGraph::build()
{
    const std::size_t v = vertex_count();
    std::vector<std::size_t> degree(v + 1, 0);
    for (const Pending& e : edges_) ++degree[e.a], ++degree[e.b];
    for (std::size_t p = 0; p < nodes_; ++p) {
        if (source_cap_[p] > 0.0f) ++degree[p], ++degree[source()];
        if (sink_cap_[p] > 0.0f) ++degree[p], ++degree[sink()];
    }
    first_.assign(v + 1, 0);
    for (std::size_t i = 0; i < v; ++i) first_[i + 1] = first_[i] + degree[i];
    const std::size_t arcs = first_[v];
    if (arcs >= std::numeric_limits<std::uint32_t>::max()) throw InvalidArgument("cut graph: too many arcs");
    tail_.resize(arcs), head_.resize(arcs), reverse_.resize(arcs), capacity_.resize(arcs);
    std::vector<std::size_t> fill(first_.begin(), first_.end() - 1);
    auto pair = [&](std::size_t a, std::size_t b, float ab, float ba) {
        const std::size_t i = fill[a]++, j = fill[b]++;
        tail_[i] = static_cast<std::uint32_t>(a), head_[i] = static_cast<std::uint32_t>(b);
        tail_[j] = static_cast<std::uint32_t>(b), head_[j] = static_cast<std::uint32_t>(a);
        reverse_[i] = static_cast<std::uint32_t>(j), reverse_[j] = static_cast<std::uint32_t>(i);
        capacity_[i] = ab, capacity_[j] = ba;
    };
    for (const Pending& e : edges_) pair(e.a, e.b, e.capacity, e.capacity);
    for (std::size_t p = 0; p < nodes_; ++p) {
        if (source_cap_[p] > 0.0f) pair(source(), p, source_cap_[p], 0.0f);
        if (sink_cap_[p] > 0.0f) pair(p, sink(), sink_cap_[p], 0.0f);
    }
    edges_.clear();
    edges_.shrink_to_fit();
}

double CutGraph::solve()
{
    if (!color_.empty()) throw Error("cut graph: solve() runs once");
    build();
    residual_.assign(arc_count(), 0.0f);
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

bool CutGraph::source_side(std::size_t node) const
{
    if (color_.empty()) throw Error("cut graph: source_side() before solve()");
    if (node >= nodes_) throw InvalidArgument("cut graph: bad node");
    // Boost's BK colours the source's search tree black; free vertices (gray) join the sink side.
    return color_[node] == static_cast<unsigned char>(boost::black_color);
}

}  // namespace celkit::paint::detail
