// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team

#ifndef CGAL_POLYCUBE_INTERNAL_BK_MAX_FLOW_H
#define CGAL_POLYCUBE_INTERNAL_BK_MAX_FLOW_H

#include <CGAL/assertions.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace CGAL {
namespace Polycube {
namespace internal {

// Max flow / min cut by the augmenting-path algorithm of Boykov and Kolmogorov ("An experimental comparison
// of min-cut/max-flow algorithms for energy minimization in vision", IEEE PAMI 26(9), 2004): a search tree
// grows from the source (S) and one from the sink (T); when they touch, the path is augmented; the nodes cut
// off from their tree (orphans) look for a new parent in the same tree, or become free.
//
// Written for the expansion moves of Alpha_expansion:
// * the terminal edges are not arcs: each node carries one residual terminal capacity `tr` (tr > 0: source ->
//   node, tr < 0: node -> sink; an s->v and v->t pair of capacities cs, ct is given as tr = cs - ct, the
//   min(cs, ct) being a constant of the cut);
// * the graph is given as an edge list (one call per undirected edge with both directed capacities) and
//   turned into a compressed-sparse-row arc array by max_flow(); every array (nodes, arcs, edge list, orphan
//   queue) keeps its capacity between problems, so a solver reused for many problems of similar size
//   allocates nothing once warm;
// * the orphan adoption uses timestamps and distances to the terminal (the heuristics of the paper's
//   implementation notes): a node whose origin was checked at the current time is known to be rooted, and
//   among the candidate parents the closest to the terminal is chosen; growth re-parents a node to a closer one;
// * a greedy one-hop pre-push (source -> u -> v -> sink) runs first; then, when the sink capacities are about
//   as many as the source capacities, or when the trees exceed a work budget, a push-relabel preflow (FIFO,
//   global relabelling; Goldberg and Tarjan 1988) moves the excess before the trees (re)start, forward
//   (source capacity towards the sink) or backward (sink capacity towards the source), whichever has the
//   smaller total. The excess that cannot reach the sink stays as source capacity (the result is then a
//   maximum preflow), and backward the deficit that cannot reach the source stays as sink capacity (a
//   maximum "reverse preflow": its nodes are on the sink side); either way the value and the minimum cut are
//   those of a maximum flow.
//
// The algorithm does not depend on exact arithmetic, but the caller gets a deterministic and exactly
// balanced result when all capacities are multiples of a common power of two (no rounding then occurs).
// At termination the source tree is the set of nodes reachable in the residual graph from the source (and
// from the nodes with excess, which belong to every minimum cut's source side): the
// source side of the minimum cut with the smallest source set, which does not depend on the order of the
// augmentations (so neither on the node order nor on the arc order).
class Bk_max_flow
{
public:
  typedef std::uint32_t Index;
  // an edge as given to add_edge() (see edges_before_contraction())
  struct Edge
  {
    Index u, v, tag;
    double cap_uv, cap_vu, flow0; // capacities; initial flow (u -> v)
  };

  // --- building ---------------------------------------------------------------------------------------
  // starts a new problem with `n` nodes, no edge and zero terminal capacities (undefined ones if
  // `zero_terminals` is false: the caller then sets every one of them, or contracts the graph)
  void reset(Index n, bool zero_terminals = true)
  {
    CGAL_precondition(n < NONE - 3);
    n_ = n;
    nodes_.resize(n);
    if(zero_terminals)
      for(Node& v : nodes_)
        v.tr = 0.;
    edges_.clear();
    has_initial_flow_ = false;
    contracted_ = false;
  }
  Index number_of_nodes() const { return n_; }
  std::size_t number_of_edges() const { return edges_.size(); }

  // adds `cap_source` to the capacity of source -> u and `cap_sink` to that of u -> sink (the cut
  // constant min(cap_source, cap_sink) is not returned by max_flow(); the caller accounts for it)
  void add_terminal(Index u, double cap_source, double cap_sink)
  {
    CGAL_precondition(u < n_ && cap_source >= 0. && cap_sink >= 0.);
    nodes_[u].tr += cap_source - cap_sink;
  }
  // sets the residual terminal capacity of u: `tr > 0` is source -> u, `tr < 0` is u -> sink
  void set_terminal(Index u, double tr)
  {
    CGAL_precondition(u < n_);
    nodes_[u].tr = tr;
  }
  // renames every node u to comp[u] (comp[u] < k for all u), merging the nodes of equal image, and drops the
  // edges whose two ends merge; the terminal capacities are reset to zero (set them afterwards; undefined if
  // `zero_terminals` is false: the caller then sets every one of them); the order of the remaining edges is kept.
  // The edges given before the contraction are kept (see edges_before_contraction()).
  void contract(const Index* comp, Index k, bool zero_terminals = true)
  {
    CGAL_precondition(!contracted_);
    std::size_t out = 0;
    contracted_edges_.resize(edges_.size());
    for(std::size_t e = 0; e < edges_.size(); ++e)
    {
      const Index u = comp[edges_[e].u], v = comp[edges_[e].v];
      CGAL_assertion(u < k && v < k);
      if(u == v)
        continue;
      contracted_edges_[out] = edges_[e];
      contracted_edges_[out].u = u;
      contracted_edges_[out].v = v;
      ++out;
    }
    contracted_edges_.resize(out);
    edges_.swap(contracted_edges_);
    contracted_ = true;
    n_ = k;
    nodes_.resize(k);
    if(zero_terminals)
      for(Node& v : nodes_)
        v.tr = 0.;
  }
  // adds the arcs u -> v (capacity cap_uv) and v -> u (capacity cap_vu); returns the edge's index.
  // `initial_flow` (from u to v; negative: from v to u), clipped to [-cap_vu, cap_uv], is a flow that max_flow()
  // starts from: it is routed on the edge and taken from / given to the terminal capacities of u and v
  // (a reparametrization, as in the dynamic graph cuts of Kohli and Torr, PAMI 2007: every cut changes by the
  // same constant, so the minimum cuts are those of the graph without it, and max_flow() returns the same value).
  // A good initial flow (e.g. the flow of a similar problem) saves most augmentations. `tag` is a number
  // kept with the edge through contract() (see edge_tag()).
  std::size_t add_edge(Index u, Index v, double cap_uv, double cap_vu, double initial_flow = 0., Index tag = 0)
  {
    CGAL_precondition(u < n_ && v < n_ && u != v && cap_uv >= 0. && cap_vu >= 0.);

    const double f = (std::min)((std::max)(initial_flow, -cap_vu), cap_uv);
    edges_.push_back(Edge{u, v, tag, cap_uv, cap_vu, f});
    if(f != 0.)
      has_initial_flow_ = true;
    return edges_.size() - 1;
  }
  // Sets the edges of a new problem (after reset(), before any add_edge()): those of `edges`, which is swapped with
  // the solver's (empty) edge list, with the initial flow of each edge read from `initial_flows[tag]` (clipped as in
  // add_edge()), or zero if `initial_flows` is null. For a list kept from a previous problem
  // (edges_before_contraction()), without a copy.
  void set_edges(std::vector<Edge>& edges, const double* initial_flows)
  {
    CGAL_precondition(edges_.empty() && !contracted_);
    edges_.swap(edges);
    bool nonzero = false;
    for(Edge& ed : edges_)
    {
      CGAL_precondition(ed.u < n_ && ed.v < n_ && ed.u != ed.v && ed.cap_uv >= 0. && ed.cap_vu >= 0.);
      const double f = initial_flows ? (std::min)((std::max)(initial_flows[ed.tag], -ed.cap_vu), ed.cap_uv) : 0.;
      ed.flow0 = f;
      nonzero |= (f != 0.);
    }
    has_initial_flow_ = nonzero;
  }
  // Swaps `edges` with the edge list of the problem as it was before contract() (or without contraction, the edge
  // list itself, after which edge_flow() and edge_tag() must not be called until the next reset()).
  void edges_before_contraction(std::vector<Edge>& edges)
  {
    (contracted_ ? contracted_edges_ : edges_).swap(edges);
  }
  // the tag given to edge k by add_edge()
  Index edge_tag(std::size_t k) const
  {
    CGAL_precondition(k < edges_.size());
    return edges_[k].tag;
  }

  // --- solving ----------------------------------------------------------------------------------------
  // computes a maximum flow and returns its value (not counting the constants min(cs, ct) of add_terminal())
  double max_flow()
  {
    CGAL_precondition_msg(2 * edges_.size() < std::size_t(NONE - 3), "too many edges");
    const bool warm = has_initial_flow_;
    // With an initial flow, the value is the total sink capacity before it is routed minus the sink capacity
    // left at the end: every unit that reaches the sink (in pre_push(), push_relabel() or augment()) lowers
    // the sink capacity by as much, and routing the initial flow changes every cut by the same constant
    // (see add_edge()). Exact, hence equal to the capacity of the final cut, when the capacities are
    // multiples of a common power of two q and these sums stay below 2^53 q.
    const double sink_capacity = build_arcs(); // also routes the initial flow
    flow_ = 0.;
    if(!warm)
      pre_push(); // with an initial flow, few short paths are left: not worth a pass over the arcs
    // Choice of the method (both give the same flow value and the same cut). Without an initial flow, or when
    // the sink capacities are about as many as the source capacities (the flow then typically spreads over many
    // small capacities far apart), push-relabel moves most of the flow in far fewer operations than the
    // search trees, which then only finish; with a good initial flow little is left to move, and the trees alone
    // do it. (When the sink capacities were few, the trees were faster than the forward push-relabel; the
    // backward one, chosen then, pulls them from the sources faster than the trees: fertility_52k, -35 % in
    // that move.) Push-relabel leaves a maximum (pre)flow, so the cut is then found by one search.
    std::size_t sources = 0, sinks = 0;
    init_trees(sources, sinks);
    if((!warm || 2 * sinks >= sources) && sinks > 0)
    {
      flow_ += push_relabel();
      mark_source_side();
    }
    else if(!run(work_budget_factor_ * (std::size_t(n_) + arcs_.size())))
    {
      // the search trees make slow progress (typically: flow spread over many small sink capacities far
      // from the sources): push-relabel moves the rest of the flow
      flow_ += push_relabel();
      mark_source_side();
    }
    if(warm)
      flow_ = sink_capacity - total_sink_capacity();
    return flow_;
  }

  // the search trees give up (and push-relabel takes over) after about `factor * (nodes + arcs)` arc visits
  // in augmentations and adoptions; 0 forces push-relabel first (for tests; the result does not change)
  void set_work_budget_factor(std::size_t factor) { work_budget_factor_ = factor; }

  // --- results (after max_flow()) ---------------------------------------------------------------------
  // true if u is on the source side of the minimum cut (u is in the source tree)
  bool is_source_side(Index u) const
  {
    CGAL_precondition(u < n_);
    return nodes_[u].parent != NONE && !nodes_[u].sink;
  }
  // the flow on edge k, from its u to its v (negative: from v to u)
  double edge_flow(std::size_t k) const
  {
    CGAL_precondition(k < edges_.size());
    return edges_[k].cap_uv - arcs_[edge_arc_[k]].rcap;
  }
  // the residual terminal capacity of u (same sign convention as set_terminal())
  double residual_terminal(Index u) const
  {
    CGAL_precondition(u < n_);
    return nodes_[u].tr;
  }

private:
  static const Index NONE = Index(-1);        // parent of a free node; end of the active list
  static const Index TERMINAL = Index(-2);    // parent of a node linked to its terminal
  static const Index ORPHAN = Index(-3);      // parent of an orphan
  static const Index INFINITE_DIST = Index(-1);

  struct Node
  {
    double tr;        // residual terminal capacity (> 0: from the source, < 0: to the sink)
    Index parent;     // arc from this node to its parent in its tree, or NONE / TERMINAL / ORPHAN
    Index next;       // next active node (NONE: not active; the last active node points to itself)
    Index ts;         // time at which dist was known to be valid
    Index dist;       // distance to the terminal along the tree (valid at time ts)
    bool sink;        // tree tag: false = source tree, true = sink tree (meaningful if parent != NONE)
  };
  struct Arc
  {
    double rcap;      // residual capacity
    Index head;       // node the arc points to
    Index sister;     // reverse arc
  };

  // builds the arcs and routes the initial flow; returns the total sink capacity before that routing if there
  // is an initial flow (0 otherwise), summed in the pass over the nodes
  double build_arcs()
  {
    // counts in first_[v + 2], prefix sums: first_[v + 1] = start of v; the scatter increments first_[v + 1],
    // which ends as the start of v + 1 (first_[0] = 0)
    const std::size_t m = edges_.size();
    first_.assign(std::size_t(n_) + 2, 0);
    for(std::size_t k = 0; k < m; ++k)
    {
      ++first_[edges_[k].u + 2];
      ++first_[edges_[k].v + 2];
    }
    double sink_capacity = 0.;
    if(has_initial_flow_)
      for(Index v = 0; v < n_; ++v)
      {
        first_[v + 2] += first_[v + 1];
        sink_capacity -= (nodes_[v].tr < 0.) ? nodes_[v].tr : 0.;
      }
    else
      for(Index v = 0; v < n_; ++v)
        first_[v + 2] += first_[v + 1];
    arcs_.resize(2 * m);
    edge_arc_.resize(m);
    for(std::size_t k = 0; k < m; ++k)
    {
      const Edge& ed = edges_[k];
      const Index u = ed.u, v = ed.v;
      const Index au = first_[u + 1]++, av = first_[v + 1]++;
      arcs_[au].rcap = ed.cap_uv - ed.flow0;
      arcs_[au].head = v;
      arcs_[au].sister = av;
      arcs_[av].rcap = ed.cap_vu + ed.flow0;
      arcs_[av].head = u;
      arcs_[av].sister = au;
      edge_arc_[k] = au;
      // the initial flow is on the arcs; it is taken from the terminal capacities of the edge's ends (adding a
      // zero flow changes nothing: no test, whose outcome would be hard to predict)
      if(has_initial_flow_)
      {
        nodes_[u].tr -= ed.flow0;
        nodes_[v].tr += ed.flow0;
      }
    }
    return sink_capacity;
  }
  // the sum of the sink capacities; four partial sums break the chain of dependent additions (the sum is exact,
  // so independent of the order, when the capacities are multiples of a common power of two)
  double total_sink_capacity() const
  {
    double c[4] = {0., 0., 0., 0.};
    const Index n4 = n_ & ~Index(3);
    for(Index v = 0; v < n4; v += 4)
      for(Index k = 0; k < 4; ++k)
        c[k] -= (nodes_[v + k].tr < 0.) ? nodes_[v + k].tr : 0.;
    for(Index v = n4; v < n_; ++v)
      c[0] -= (nodes_[v].tr < 0.) ? nodes_[v].tr : 0.;
    return (c[0] + c[1]) + (c[2] + c[3]);
  }
  Index arc_begin(Index v) const { return first_[v]; }
  Index arc_end(Index v) const { return first_[v + 1]; }

  // Greedy saturation of the paths source -> u -> v -> sink (u with source excess, v with sink excess):
  // one pass over the arcs; it removes most short paths before the trees are grown.
  void pre_push()
  {
    for(Index u = 0; u < n_; ++u)
    {
      Node& nu = nodes_[u];
      if(nu.tr <= 0.)
        continue;
      for(Index a = arc_begin(u), e = arc_end(u); a < e; ++a)
      {
        Arc& arc = arcs_[a];
        Node& nv = nodes_[arc.head];
        if(arc.rcap > 0. && nv.tr < 0.)
        {
          const double f = (std::min)((std::min)(nu.tr, -nv.tr), arc.rcap);
          nu.tr -= f;
          nv.tr += f;
          arc.rcap -= f;
          arcs_[arc.sister].rcap += f;
          flow_ += f;
          if(nu.tr <= 0.)
            break;
        }
      }
    }
  }

  // global relabelling: exact distances to the sink in the residual graph (nodes with sink capacity are at
  // distance 1, unreachable nodes get `unreachable`)
  void global_relabel(Index unreachable)
  {
    order_.clear();
    for(Index v = 0; v < n_; ++v)
    {
      Node& nv = nodes_[v];
      if(nv.tr < 0.)
      {
        nv.dist = 1;
        order_.push_back(v);
      }
      else
        nv.dist = unreachable;
    }
    for(std::size_t h = 0; h < order_.size(); ++h)
    {
      const Index v = order_[h];
      const Index d = nodes_[v].dist + 1;
      for(Index a = arc_begin(v), e = arc_end(v); a < e; ++a)
      {
        const Arc& arc = arcs_[a];
        Node& nu = nodes_[arc.head];
        if(nu.dist == unreachable && arcs_[arc.sister].rcap > 0.)
        {
          nu.dist = d;
          order_.push_back(arc.head);
        }
      }
    }
  }

  // Push-relabel preflow (Goldberg and Tarjan), first phase only, FIFO selection with global relabelling:
  // moves the source excess towards the nodes with sink capacity until no excess can reach them. The excess
  // that is left stays at its node as a source capacity, which leaves the maximum flow value and the minimum
  // cut with the smallest source side unchanged (the nodes with excess are on the source side of every
  // minimum cut); the search trees then only have to confirm the cut. Returns the flow that reached the sink.
  // It runs in the direction that has the smaller total to move (source capacities forward, sink capacities
  // backward): most of it typically cannot be moved, and that part costs relabels until a global relabelling
  // sees it stuck. Backward, the sink capacity that is left is on the sink side of every minimum cut; the
  // search trees find the same cut either way.
  double push_relabel()
  {
    double source_total = 0., sink_total = 0.;
    for(const Node& v : nodes_)
    {
      source_total += (v.tr > 0.) ? v.tr : 0.;
      sink_total -= (v.tr < 0.) ? v.tr : 0.;
    }
    if(!(sink_total < source_total))
      return push_relabel_forward();
    // Backward: forward on the reversed graph (each arc holding its sister's residual capacity, the terminal
    // capacities negated: the sink capacity is pushed back to the nodes with source capacity, i.e. flow is pulled
    // from them), which is restored afterwards. (Reversing the graph costs a pass over the arcs; the pushes then
    // read the capacity of the arc they scan, not its sister's: about 5 % faster than a backward variant of the
    // loops, with the same operations on the same numbers.)
    reverse_graph();
    const double f = push_relabel_forward();
    reverse_graph();
    return f;
  }
  void reverse_graph()
  {
    for(Node& v : nodes_)
      v.tr = -v.tr;
    for(std::size_t k = 0; k < edge_arc_.size(); ++k)
    {
      Arc& a = arcs_[edge_arc_[k]];
      std::swap(a.rcap, arcs_[a.sister].rcap);
    }
  }
  double push_relabel_forward()
  {
    const Index unreachable = n_ + 1;
    double absorbed = 0.;
    global_relabel(unreachable);
    queue_.clear();
    for(Index v = 0; v < n_; ++v)
    {
      Node& nv = nodes_[v];
      nv.next = arc_begin(v); // current arc
      if(nv.tr > 0. && nv.dist < unreachable)
        queue_.push_back(v);
    }
    const std::size_t relabel_period = 4 * std::size_t(n_) + arcs_.size();
    std::size_t work = 0;
    std::size_t h = 0;
    while(h < queue_.size())
    {
      if(work > relabel_period)
      {
        work = 0;
        global_relabel(unreachable);
        std::size_t out = 0;
        for(std::size_t k = h; k < queue_.size(); ++k)
        {
          const Index v = queue_[k];
          nodes_[v].next = arc_begin(v);
          if(nodes_[v].dist < unreachable)
            queue_[out++] = v;
        }
        queue_.resize(out);
        h = 0;
        continue;
      }
      const Index u = queue_[h++];
      Node& nu = nodes_[u];
      // discharge u
      while(nu.tr > 0. && nu.dist < unreachable)
      {
        const Index target = nu.dist - 1;
        Index a = nu.next;
        const Index e = arc_end(u);
        for(; a < e; ++a)
        {
          Arc& arc = arcs_[a];
          const double r = arc.rcap;
          if(r <= 0.)
            continue;
          Node& nv = nodes_[arc.head];
          if(nv.dist != target)
            continue;
          const double f = (std::min)(nu.tr, r);
          const double before = nv.tr;
          nu.tr -= f;
          nv.tr += f;
          arc.rcap -= f;
          arcs_[arc.sister].rcap += f;
          if(before < 0.)
            absorbed += (std::min)(f, -before);
          if(before <= 0. && nv.tr > 0.)
            queue_.push_back(arc.head);
          if(nu.tr <= 0.)
            break;
        }
        nu.next = a;
        if(nu.tr <= 0.)
          break;
        // relabel
        Index dmin = unreachable;
        Index amin = arc_begin(u);
        for(Index b = arc_begin(u); b < e; ++b)
        {
          const Arc& arc = arcs_[b];
          if(arc.rcap > 0. && nodes_[arc.head].dist < dmin)
          {
            dmin = nodes_[arc.head].dist;
            amin = b;
          }
        }
        work += 12 + (e - arc_begin(u));
        nu.dist = (dmin + 1 < unreachable) ? dmin + 1 : unreachable;
        nu.next = amin;
      }
    }
    return absorbed;
  }

  // after a maximum (pre)flow: marks as the source side (see is_source_side()) the nodes reachable in the
  // residual graph from the nodes with source capacity (or excess), which is what the search trees end with
  void mark_source_side()
  {
    order_.clear();
    for(Index v = 0; v < n_; ++v)
    {
      Node& nv = nodes_[v];
      nv.sink = false;
      if(nv.tr > 0.)
      {
        nv.parent = TERMINAL;
        order_.push_back(v);
      }
      else
        nv.parent = NONE;
    }
    for(std::size_t h = 0; h < order_.size(); ++h)
    {
      const Index v = order_[h];
      for(Index a = arc_begin(v), e = arc_end(v); a < e; ++a)
      {
        const Arc& arc = arcs_[a];
        Node& nu = nodes_[arc.head];
        if(nu.parent == NONE && arc.rcap > 0.)
        {
          nu.parent = TERMINAL;
          order_.push_back(arc.head);
        }
      }
    }
  }

  // every node with a terminal capacity is a tree root and active; counts the nodes with source and with sink
  // capacity
  void init_trees(std::size_t& sources, std::size_t& sinks)
  {
    active_first_ = active_last_ = NONE;
    orphans_.clear();
    time_ = 0;
    sources = sinks = 0;
    for(Index v = 0; v < n_; ++v)
    {
      Node& nv = nodes_[v];
      nv.next = NONE;
      nv.ts = 0;
      sources += (nv.tr > 0.);
      sinks += (nv.tr < 0.);
      if(nv.tr != 0.)
      {
        nv.sink = nv.tr < 0.;
        nv.parent = TERMINAL;
        nv.dist = 1;
        activate(v);
      }
      else
      {
        nv.parent = NONE;
        nv.sink = false;
        nv.dist = 0;
      }
    }
  }

  void activate(Index v)
  {
    Node& nv = nodes_[v];
    if(nv.next != NONE)
      return;
    nv.next = v; // last of the list
    if(active_last_ == NONE)
      active_first_ = v;
    else
      nodes_[active_last_].next = v;
    active_last_ = v;
  }
  // pops the first active node that is still in a tree (NONE if there is none)
  Index next_active()
  {
    while(active_first_ != NONE)
    {
      const Index v = active_first_;
      Node& nv = nodes_[v];
      active_first_ = (nv.next == v) ? NONE : nv.next;
      if(active_first_ == NONE)
        active_last_ = NONE;
      nv.next = NONE;
      if(nv.parent != NONE)
        return v;
    }
    return NONE;
  }

  // runs the search-tree algorithm until termination (returns true) or until about `budget` arc visits were
  // spent in augmentations and adoptions (returns false; the flow is then valid but not maximal)
  bool run(std::size_t budget)
  {
    work_ = 0;
    Index current = NONE;
    for(;;)
    {
      Index i = current;
      if(i != NONE)
      {
        nodes_[i].next = NONE;
        if(nodes_[i].parent == NONE)
          i = NONE;
      }
      if(i == NONE)
      {
        i = next_active();
        if(i == NONE)
          break;
      }
      // --- growth: look for an arc from the source tree to the sink tree at i
      Index bridge = NONE; // an arc from a source-tree node to a sink-tree node
      Node& ni = nodes_[i];
      if(!ni.sink)
      {
        for(Index a = arc_begin(i), e = arc_end(i); a < e; ++a)
        {
          const Arc& arc = arcs_[a];
          if(arc.rcap <= 0.)
            continue;
          Node& nj = nodes_[arc.head];
          if(nj.parent == NONE)
          {
            nj.sink = false;
            nj.parent = arc.sister;
            nj.ts = ni.ts;
            nj.dist = ni.dist + 1;
            activate(arc.head);
          }
          else if(nj.sink)
          {
            bridge = a;
            break;
          }
          else if(nj.ts <= ni.ts && nj.dist > ni.dist)
          {
            nj.parent = arc.sister;
            nj.ts = ni.ts;
            nj.dist = ni.dist + 1;
          }
        }
      }
      else
      {
        for(Index a = arc_begin(i), e = arc_end(i); a < e; ++a)
        {
          const Arc& arc = arcs_[a];
          if(arcs_[arc.sister].rcap <= 0.)
            continue;
          Node& nj = nodes_[arc.head];
          if(nj.parent == NONE)
          {
            nj.sink = true;
            nj.parent = arc.sister;
            nj.ts = ni.ts;
            nj.dist = ni.dist + 1;
            activate(arc.head);
          }
          else if(!nj.sink)
          {
            bridge = arc.sister;
            break;
          }
          else if(nj.ts <= ni.ts && nj.dist > ni.dist)
          {
            nj.parent = arc.sister;
            nj.ts = ni.ts;
            nj.dist = ni.dist + 1;
          }
        }
      }
      ++time_;
      if(bridge != NONE)
      {
        nodes_[i].next = i; // keeps i out of the active list while it is being processed
        current = i;
        augment(bridge);
        adopt_orphans();
        if(work_ > budget)
          return false;
      }
      else
        current = NONE;
    }
    return true;
  }

  void make_orphan(Index v)
  {
    nodes_[v].parent = ORPHAN;
    orphans_.push_back(v);
  }

  // augments along source -> ... -> tail(bridge) -> head(bridge) -> ... -> sink
  void augment(Index bridge)
  {
    const Index u0 = arcs_[arcs_[bridge].sister].head; // tail of the bridge
    const Index v0 = arcs_[bridge].head;
    // bottleneck
    double b = arcs_[bridge].rcap;
    Index k = u0;
    for(;;)
    {
      const Index pa = nodes_[k].parent;
      if(pa == TERMINAL)
        break;
      b = (std::min)(b, arcs_[arcs_[pa].sister].rcap); // parent -> k
      ++work_;
      k = arcs_[pa].head;
    }
    b = (std::min)(b, nodes_[k].tr);
    k = v0;
    for(;;)
    {
      const Index pa = nodes_[k].parent;
      if(pa == TERMINAL)
        break;
      b = (std::min)(b, arcs_[pa].rcap); // k -> parent
      ++work_;
      k = arcs_[pa].head;
    }
    b = (std::min)(b, -nodes_[k].tr);
    CGAL_assertion(b > 0.);
    // push
    arcs_[bridge].rcap -= b;
    arcs_[arcs_[bridge].sister].rcap += b;
    k = u0;
    for(;;)
    {
      const Index pa = nodes_[k].parent;
      if(pa == TERMINAL)
        break;
      Arc& down = arcs_[arcs_[pa].sister];
      down.rcap -= b;
      arcs_[pa].rcap += b;
      const Index up = arcs_[pa].head;
      if(down.rcap <= 0.)
        make_orphan(k);
      k = up;
    }
    nodes_[k].tr -= b;
    if(nodes_[k].tr <= 0.)
    {
      nodes_[k].tr = 0.;
      make_orphan(k);
    }
    k = v0;
    for(;;)
    {
      const Index pa = nodes_[k].parent;
      if(pa == TERMINAL)
        break;
      Arc& upa = arcs_[pa];
      upa.rcap -= b;
      arcs_[upa.sister].rcap += b;
      const Index up = upa.head;
      if(upa.rcap <= 0.)
        make_orphan(k);
      k = up;
    }
    nodes_[k].tr += b;
    if(nodes_[k].tr >= 0.)
    {
      nodes_[k].tr = 0.;
      make_orphan(k);
    }
    flow_ += b;
  }

  // distance from v to its terminal if v's chain of parents reaches it (INFINITE_DIST if it meets an orphan);
  // marks the chain with the current time
  Index origin_distance(Index j)
  {
    Index d = 0;
    Index k = j;
    for(;;)
    {
      Node& nk = nodes_[k];
      if(nk.ts == time_)
      {
        d += nk.dist;
        break;
      }
      const Index pa = nk.parent;
      ++d;
      if(pa == TERMINAL)
      {
        nk.ts = time_;
        nk.dist = 1;
        break;
      }
      if(pa == ORPHAN)
        return INFINITE_DIST;
      k = arcs_[pa].head;
    }
    // mark the chain: distances decrease by one towards the terminal
    Index dd = d;
    for(k = j; nodes_[k].ts != time_; k = arcs_[nodes_[k].parent].head)
    {
      nodes_[k].ts = time_;
      nodes_[k].dist = dd--;
    }
    return d;
  }

  void adopt_orphans()
  {
    for(std::size_t h = 0; h < orphans_.size(); ++h)
    {
      const Index i = orphans_[h];
      Node& ni = nodes_[i];
      const bool sink = ni.sink;
      Index best = NONE, dmin = INFINITE_DIST;
      work_ += 1 + arc_end(i) - arc_begin(i);
      for(Index a = arc_begin(i), e = arc_end(i); a < e; ++a)
      {
        const Arc& arc = arcs_[a];
        // a parent must be able to send flow to i (source tree) or receive flow from i (sink tree)
        const double r = sink ? arc.rcap : arcs_[arc.sister].rcap;
        if(r <= 0.)
          continue;
        const Node& nj = nodes_[arc.head];
        if(nj.sink != sink || nj.parent == NONE)
          continue;
        const Index d = origin_distance(arc.head);
        if(d < dmin)
        {
          best = a;
          dmin = d;
        }
      }
      if(best != NONE)
      {
        ni.parent = best;
        ni.ts = time_;
        ni.dist = dmin + 1;
        continue;
      }
      // no parent: i becomes free; its tree neighbours may grow into it again, its children are orphans
      for(Index a = arc_begin(i), e = arc_end(i); a < e; ++a)
      {
        const Arc& arc = arcs_[a];
        const Index j = arc.head;
        Node& nj = nodes_[j];
        if(nj.sink != sink || nj.parent == NONE)
          continue;
        const double r = sink ? arc.rcap : arcs_[arc.sister].rcap;
        if(r > 0.)
          activate(j);
        if(nj.parent != TERMINAL && nj.parent != ORPHAN && arcs_[nj.parent].head == i)
          make_orphan(j);
      }
      ni.parent = NONE;
    }
    orphans_.clear();
  }

  Index n_ = 0;
  std::vector<Node> nodes_;
  std::vector<Arc> arcs_;
  std::vector<Index> first_, edge_arc_; // first_: arcs of v are [first_[v], first_[v + 1])
  std::vector<Edge> edges_, contracted_edges_; // after contract(): the contracted edges, the edges before
  bool has_initial_flow_ = false, contracted_ = false;
  std::vector<Index> orphans_, order_, queue_;
  std::size_t work_ = 0;
  std::size_t work_budget_factor_ = 16;
  Index active_first_ = NONE, active_last_ = NONE;
  Index time_ = 0;
  double flow_ = 0.;
};

} // namespace internal
} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_INTERNAL_BK_MAX_FLOW_H
