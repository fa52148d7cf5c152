// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team

#ifndef CGAL_POLYCUBE_INTERNAL_GRAPH_CUT_FLOW_GRAPH_H
#define CGAL_POLYCUBE_INTERNAL_GRAPH_CUT_FLOW_GRAPH_H

#include <CGAL/assertions.h>

#include <boost/graph/graph_traits.hpp>
#include <boost/graph/properties.hpp>
#include <boost/iterator/counting_iterator.hpp>
#include <boost/property_map/property_map.hpp>

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <boost/graph/boykov_kolmogorov_max_flow.hpp>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace CGAL {
namespace Polycube {
namespace internal {

// A static directed graph in compressed-sparse-row form, modelling the Boost.Graph concepts that
// boost::boykov_kolmogorov_max_flow needs (VertexListGraph, EdgeListGraph, IncidenceGraph).
// Vertices and edges are 32-bit indices; all per-edge and per-vertex data lives in plain arrays
// that are rebuilt in place (their capacity is kept), so rebuilding allocates nothing once warm.
//
// Layout used by the expansion: vertices 0..m-1 are the variable nodes, m is the source, m+1 the sink.
// The out-edges of a node p are, in this order: p->t, p->s (reverse of s->p), then its pair edges.
// p->t first makes BK's lookup_edge(p, t) (a linear scan of out_edges) O(1).
class Flow_graph
{
public:
  typedef std::uint32_t vertex_descriptor;
  typedef std::uint32_t edge_descriptor;
  typedef boost::counting_iterator<std::uint32_t> out_edge_iterator;
  typedef boost::counting_iterator<std::uint32_t> vertex_iterator;
  typedef boost::counting_iterator<std::uint32_t> edge_iterator;
  typedef boost::directed_tag directed_category;
  typedef boost::allow_parallel_edge_tag edge_parallel_category;
  struct traversal_category : boost::incidence_graph_tag, boost::vertex_list_graph_tag, boost::edge_list_graph_tag {};
  typedef std::uint32_t vertices_size_type;
  typedef std::uint32_t edges_size_type;
  typedef std::uint32_t degree_size_type;

  static vertex_descriptor null_vertex() { return vertex_descriptor(-1); }

  // --- building ---------------------------------------------------------------------------
  // Two passes: reset(nv), count_out_edge(v) for each edge, finish_counting(), then
  // add_edge_pair(u, v) which creates u->v and v->u (reverse of each other) and returns u->v.
  void reset(std::uint32_t nv)
  {
    nv_ = nv;
    first_.assign(std::size_t(nv) + 1, 0);
  }
  void count_out_edges(std::uint32_t v, std::uint32_t k) { first_[v + 1] += k; }
  void finish_counting()
  {
    for(std::size_t v = 0; v < nv_; ++v)
      first_[v + 1] += first_[v];
    const std::size_t ne = first_[nv_];
    ne_ = static_cast<std::uint32_t>(ne);
    fill_.assign(first_.begin(), first_.end() - 1);
    head_.resize(ne);
    tail_.resize(ne);
    rev_.resize(ne);
    cap_.assign(ne, 0.);
    res_.resize(ne);
    pred_.resize(nv_);
    color_.resize(nv_);
    dist_.resize(nv_);
  }
  edge_descriptor add_edge_pair(std::uint32_t u, std::uint32_t v)
  {
    const std::uint32_t e = fill_[u]++, er = fill_[v]++;
    CGAL_assertion(e < first_[u + 1] && er < first_[v + 1]);
    head_[e] = v; tail_[e] = u; rev_[e] = er;
    head_[er] = u; tail_[er] = v; rev_[er] = e;
    return e;
  }
  bool is_complete() const
  {
    for(std::size_t v = 0; v < nv_; ++v)
      if(fill_[v] != first_[v + 1])
        return false;
    return true;
  }

  // --- data ---------------------------------------------------------------------------------
  std::uint32_t nv() const { return nv_; }
  std::uint32_t ne() const { return ne_; }
  std::uint32_t first_out(std::uint32_t v) const { return first_[v]; }
  std::uint32_t reverse(std::uint32_t e) const { return rev_[e]; }
  double* capacities() { return cap_.data(); }

  // runs boost::boykov_kolmogorov_max_flow on the current capacities and returns the flow.
  double max_flow(std::uint32_t s, std::uint32_t t)
  {
    // Property maps of class type (found by argument-dependent lookup): raw pointers only work
    // when boost's pointer get/put happen to be declared before the BK header is parsed.
    typedef boost::typed_identity_property_map<std::uint32_t> Id;
    const Id id;
    return boost::boykov_kolmogorov_max_flow(*this, boost::make_iterator_property_map(cap_.data(), id),
                                             boost::make_iterator_property_map(res_.data(), id),
                                             boost::make_iterator_property_map(rev_.data(), id),
                                             boost::make_iterator_property_map(pred_.data(), id),
                                             boost::make_iterator_property_map(color_.data(), id),
                                             boost::make_iterator_property_map(dist_.data(), id), id, s, t);
  }
  // Layout-specific (variables 0..nvar-1, each with out-edges [v->t, v->s, pair edges...]): pushes flow
  // greedily along the paths s->u->v->t, u->v a pair edge, and returns the flow pushed. The residual
  // capacities are written back as capacities, so a max flow computed afterwards plus this value is the
  // max flow of the original graph, and its minimum cut is a minimum cut of the original graph.
  // Cheap (one pass over the edges); it removes most of the tiny terminal excesses that otherwise each
  // cost BK one long augmenting path.
  double pre_push(std::uint32_t nvar)
  {
    double pushed = 0.;
    for(std::uint32_t u = 0; u < nvar; ++u)
    {
      const std::uint32_t su = rev_[first_[u] + 1];   // s->u
      if(cap_[su] <= 0.)
        continue;
      for(std::uint32_t e = first_[u] + 2; e < first_[u + 1]; ++e)
      {
        const std::uint32_t v = head_[e];
        const std::uint32_t vt = first_[v];            // v->t
        const double f = (std::min)((std::min)(cap_[su], cap_[vt]), cap_[e]);
        if(f > 0.)
        {
          cap_[su] -= f;
          cap_[vt] -= f;
          cap_[e] -= f;
          cap_[rev_[e]] += f;
          pushed += f;
          if(cap_[su] <= 0.)
            break;
        }
      }
    }
    return pushed;
  }

  // after max_flow(): true if v is in the source tree (the source side of the minimum cut)
  bool is_source_side(std::uint32_t v) const { return color_[v] == boost::black_color; }
  // after max_flow(): the capacity of the cut (source side = black vertices); equals the flow (debugging)
  double cut_capacity() const
  {
    double c = 0.;
    for(std::uint32_t e = 0; e < ne_; ++e)
      if(is_source_side(tail_[e]) && !is_source_side(head_[e]))
        c += cap_[e];
    return c;
  }

  // --- Boost.Graph free functions ------------------------------------------------------------
  friend std::pair<vertex_iterator, vertex_iterator> vertices(const Flow_graph& g)
  { return std::make_pair(vertex_iterator(0), vertex_iterator(g.nv_)); }
  friend std::uint32_t num_vertices(const Flow_graph& g) { return g.nv_; }
  friend std::pair<edge_iterator, edge_iterator> edges(const Flow_graph& g)
  { return std::make_pair(edge_iterator(0), edge_iterator(g.ne_)); }
  friend std::uint32_t num_edges(const Flow_graph& g) { return g.ne_; }
  friend std::pair<out_edge_iterator, out_edge_iterator> out_edges(std::uint32_t v, const Flow_graph& g)
  { return std::make_pair(out_edge_iterator(g.first_[v]), out_edge_iterator(g.first_[v + 1])); }
  friend std::uint32_t out_degree(std::uint32_t v, const Flow_graph& g) { return g.first_[v + 1] - g.first_[v]; }
  friend std::uint32_t source(std::uint32_t e, const Flow_graph& g) { return g.tail_[e]; }
  friend std::uint32_t target(std::uint32_t e, const Flow_graph& g) { return g.head_[e]; }

private:
  std::uint32_t nv_ = 0, ne_ = 0;
  std::vector<std::uint32_t> first_, fill_, head_, tail_, rev_, pred_;
  std::vector<double> cap_, res_;
  std::vector<boost::default_color_type> color_;
  std::vector<long> dist_;
};

} // namespace internal
} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_INTERNAL_GRAPH_CUT_FLOW_GRAPH_H
