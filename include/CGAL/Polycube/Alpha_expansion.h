// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team

#ifndef CGAL_POLYCUBE_ALPHA_EXPANSION_H
#define CGAL_POLYCUBE_ALPHA_EXPANSION_H

#include <CGAL/Polycube/Multilabel_energy.h>
#include <CGAL/Polycube/internal/bk_max_flow.h>

#include <CGAL/assertions.h>
#include <CGAL/use.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

namespace CGAL {
namespace Polycube {

/*!
 * \ingroup PkgPolycubeRef
 * Options of `Alpha_expansion::solve()`.
 */
struct Alpha_expansion_options
{
  /// the maximal number of cycles over all labels.
  std::size_t max_cycles = 100;
  /// a move is accepted only if it lowers the energy `E` by more than
  /// `relative_tolerance * max(|E|, 1) + 64 * DBL_EPSILON * H`, where `H` is the finite cost that stands for
  /// `+infinity` inside the flow graph (see `Alpha_expansion`). The solve has converged when `L` consecutive
  /// moves (one per label) are all rejected.
  double relative_tolerance = 1e-10;
  /// when the start labeling has an infinite energy: if `true`, start from the constant labeling of lowest finite
  /// energy instead (ties: the smallest label); if `false`, or if no constant labeling is feasible, the solve
  /// returns `Alpha_expansion_status::INFEASIBLE_START` and leaves the labels unchanged.
  bool find_feasible_start = true;
  /// if `true`, the max flow of each move starts from the flow of the previous move with the same label in the
  /// same solve, clipped to the new capacities (flow recycling, Kohli and Torr 2007). The labels, the energies and
  /// the number of moves are the same either way (the minimum cuts do not depend on the initial flow); only the
  /// run time differs.
  bool reuse_flows = true;
  /// if `true`, a move recomputes only the terms of the pairs with a node whose label changed since the last move
  /// with the same label in the same solve (when there are few such nodes; solves over all nodes, or over a subset
  /// without pairs to fixed nodes), and reuses the other terms of that move. The flow graph, and so the labels, the
  /// energies and the number of moves, are the same either way, bit for bit; only the run time and the order of
  /// the edges differ. The solver then keeps, for each label, the terminal costs, edges and ties of its last move
  /// (memory about `L` times that of one move).
  bool incremental_moves = true;
  /// with `incremental_moves`: a move is built incrementally when the nodes whose label changed since the last move
  /// with the same label are at most this fraction of the solved nodes (the work of an incremental move grows with
  /// their number and their pairs; beyond about 1/16 of the nodes a construction from scratch is as fast). A
  /// performance setting only: the result does not depend on it.
  double incremental_max_changed_fraction = 1. / 16.;
};

/*!
 * \ingroup PkgPolycubeRef
 * The outcome of `Alpha_expansion::solve()`.
 */
enum class Alpha_expansion_status
{
  CONVERGED,          ///< no expansion move lowers the energy any more (within the tolerance).
  MAX_CYCLES_REACHED, ///< stopped after `Alpha_expansion_options::max_cycles` cycles; the labeling is feasible and no worse than the start.
  INFEASIBLE_START,   ///< the start labeling has an infinite energy and no feasible start was found; labels are unchanged.
  NON_SUBMODULAR_MOVE ///< a move was not submodular (e.g.\ a non-metric pair table); the labels are the last (feasible) labeling before that move.
};

/*!
 * \ingroup PkgPolycubeRef
 * The result of `Alpha_expansion::solve()`.
 */
struct Alpha_expansion_result
{
  /// the outcome.
  Alpha_expansion_status status = Alpha_expansion_status::INFEASIBLE_START;
  /// the energy of the output labeling, by direct evaluation (`+infinity` if infeasible). For a solve over a
  /// subset of active nodes, only the terms that depend on an active node are counted (unary terms of active
  /// nodes, pairwise terms with at least one active node); the full energy differs from it by a constant.
  double energy = std::numeric_limits<double>::infinity();
  /// the number of cycles over the labels that were started.
  std::size_t cycles = 0;
  /// the number of expansion moves computed (one max flow each).
  std::size_t moves = 0;
  /// the number of expansion moves that lowered the energy and were applied.
  std::size_t accepted_moves = 0;
  /// a human-readable explanation of the status.
  std::string message;

  /// returns `true` if the status is `CONVERGED` or `MAX_CYCLES_REACHED`, i.e.\ the labels are feasible and
  /// the solve ran as designed.
  bool is_success() const
  {
    return status == Alpha_expansion_status::CONVERGED || status == Alpha_expansion_status::MAX_CYCLES_REACHED;
  }
};

/*!
 * \ingroup PkgPolycubeRef
 * What `Alpha_expansion` reports to the move callback after each expansion move (see `Alpha_expansion::set_move_callback()`).
 */
struct Alpha_expansion_move_info
{
  /// the cycle (starting at 1) in which the move took place.
  std::size_t cycle = 0;
  /// the expanded label.
  std::size_t alpha = 0;
  /// the energy before the move (active part for subset solves).
  double energy_before = 0.;
  /// the constant term of the binary energy of the move.
  double constant = 0.;
  /// the max flow (= min cut) value.
  double flow = 0.;
  /// `constant + flow`: the energy of `labels`, as predicted by the graph cut.
  double energy_after = 0.;
  /// the number of nodes that switch to `alpha` in this move.
  std::size_t changed_nodes = 0;
  /// `true` if the move is applied.
  bool accepted = false;
  /// the full labeling with the move applied (whether or not it is accepted); valid during the callback only.
  const std::vector<std::size_t>* labels = nullptr;
};

/*!
 * \ingroup PkgPolycubeRef
 * The class `Alpha_expansion` minimizes a `Multilabel_energy` by alpha-expansion (Boykov, Veksler and Zabih
 * 2001), each move being a binary graph cut built as in Kolmogorov and Zabih (2004) and solved by the package's
 * own max flow: the search-tree algorithm of Boykov and Kolmogorov (2004), or a push-relabel preflow (Goldberg
 * and Tarjan 1988, forward or backward) in the moves where it is faster (no flow to start from, many sink
 * capacities, or slow progress of the trees).
 *
 * <b>Hard constraints.</b> Inside the flow graph, every `+infinity` cost (unary or pairwise) is replaced by the
 * finite hard cost `H = 2 S + 1`, where `S` is the sum, over the terms of the solved problem, of their largest
 * finite absolute value (for a pair: weight times the largest finite absolute entry of its table). `H` is not
 * multiplied by the pair weight. Any labeling using a forbidden term then costs more than the current feasible
 * one, so the result is feasible whenever the start is. A move whose pairwise term `B + C - A - D` is negative
 * (below `-1e-10` times the largest of `|A|, |B|, |C|, |D|`) is not submodular: the solve stops and reports it.
 * A metric table (for instance Potts with forbidden opposite labels) never triggers it from a feasible start.
 *
 * <b>Construction of a move.</b> The pairwise part `B + C - A - D` is split over the two directed edges of a
 * pair so that `H` never enters the constant or the terminal edges through a cancellation. Pairs whose two
 * mixed assignments are both forbidden tie their nodes; such nodes are contracted into one. Pairs without
 * capacity in the move are left out of the flow graph; pairs of weight `0` (which only forbid label pairs) are
 * visited from the nodes whose label can make them matter. Capacities are rounded to multiples of a power of
 * two `q` close to `H * 2^-45`, which makes every operation of the max flow exact;
 * `constant + flow` then differs from the direct evaluation of the move by at most `q / 2` times the number
 * of rounded capacities (in practice about `1e-12 H` or less). Exactness also makes the cut independent of
 * the order of the augmentations: a node takes `alpha` unless it is on the smallest source side among the
 * minimum cuts (it keeps its label when keeping and taking `alpha` are equally good).
 *
 * <b>Reuse.</b> The pairs of the solved part (all nodes: built by the constructor; a subset: by each call) are
 * listed once per call. Each move writes the capacities of its nonzero edges into a compressed-sparse-row graph
 * whose arrays, like all work arrays of the max flow (search trees, queues, timestamps, distance labels), are
 * kept between moves and solves: a warm solver allocates nothing. The edge set itself is that of the move (it
 * depends on the labels: pairs without capacity are left out, forbidden pairs add edges or contract nodes only
 * next to the nodes labelled with a label forbidden next to `alpha`), so the arcs are re-sorted per move, which
 * costs about 3 % of a solve. The max flow of a move starts from the flow of the previous move with the same
 * label (flow recycling, Kohli and Torr 2007; `Alpha_expansion_options::reuse_flows`): in the late cycles, where
 * few labels change, it leaves few augmentations to do. The cut and the flow value do not depend on it. The terms
 * of a move (edges, terminal costs, ties, constant) are kept for the next move with the same label, which then
 * recomputes only those of the pairs with a node whose label changed in between
 * (`Alpha_expansion_options::incremental_moves`): the same flow graph, bit for bit, up to the order of its edges.
 *
 * The solver is deterministic: labels are expanded in the order `0, ..., L-1`, cycle after cycle, with no
 * threads. The unary costs and the pair weights of the energy may change between solves; its pairs may not.
 */
class Alpha_expansion
{
public:
  /// the type of the callback called after each move.
  typedef std::function<void(const Alpha_expansion_move_info&)> Move_callback;

  /// creates a solver for `energy`, which it keeps by reference, and builds the flow graph of the full problem.
  explicit Alpha_expansion(const Multilabel_energy& energy)
    : energy_(energy), n_(energy.number_of_nodes()), l_(energy.number_of_labels()), np_(energy.number_of_pairs())
  {
    // node -> incident pairs (CSR)
    node_pair_first_.assign(n_ + 1, 0);
    const std::vector<std::uint32_t>& pp = energy_.pair_first_nodes();
    const std::vector<std::uint32_t>& pq = energy_.pair_second_nodes();
    for(std::size_t i = 0; i < np_; ++i)
    {
      ++node_pair_first_[pp[i] + 1];
      ++node_pair_first_[pq[i] + 1];
    }
    for(std::size_t v = 0; v < n_; ++v)
      node_pair_first_[v + 1] += node_pair_first_[v];
    node_pairs_.resize(2 * np_);
    std::vector<std::uint32_t> fill(node_pair_first_.begin(), node_pair_first_.end() - 1);
    for(std::size_t i = 0; i < np_; ++i)
    {
      node_pairs_[fill[pp[i]]++] = static_cast<std::uint32_t>(i);
      node_pairs_[fill[pq[i]]++] = static_cast<std::uint32_t>(i);
    }
    stamp_.assign(n_, 0);
    local_of_.assign(n_, 0);

    std::vector<std::uint32_t> all(n_);
    std::iota(all.begin(), all.end(), std::uint32_t(0));
    build_view(full_, all.data(), all.size());
  }

  /// sets a function called after every expansion move (for tests and debugging); an empty function disables it.
  void set_move_callback(const Move_callback& callback) { callback_ = callback; }

  /// minimizes the energy over all nodes, starting from `labels`, which receives the result.
  /// \pre `labels.size() == energy.number_of_nodes()`, every label is `< energy.number_of_labels()`, and the
  /// pairs of the energy are those it had when the solver was created.
  Alpha_expansion_result solve(std::vector<std::size_t>& labels,
                               const Alpha_expansion_options& options = Alpha_expansion_options())
  {
    check_input(labels);
    return run(full_, labels, options);
  }

  /// minimizes the energy over the nodes of `active_nodes`, all other nodes keeping their label in `labels`:
  /// the pairwise terms between an active and a fixed node act as unary terms of the active node, and the
  /// terms between fixed nodes are ignored. The cost of the call is proportional to the number of active nodes
  /// and of their incident pairs, not to the number of nodes. `Alpha_expansion_result::energy` counts only the
  /// terms that depend on an active node.
  /// \pre same as `solve(labels, options)`; the active nodes are distinct nodes.
  Alpha_expansion_result solve(std::vector<std::size_t>& labels, const std::vector<std::size_t>& active_nodes,
                               const Alpha_expansion_options& options = Alpha_expansion_options())
  {
    check_input(labels);
    subset_nodes_.resize(active_nodes.size());
    for(std::size_t i = 0; i < active_nodes.size(); ++i)
    {
      CGAL_precondition(active_nodes[i] < n_);
      subset_nodes_[i] = static_cast<std::uint32_t>(active_nodes[i]);
    }
    build_view(subset_, subset_nodes_.data(), subset_nodes_.size());
    return run(subset_, labels, options);
  }

  /// returns the finite cost standing for `+infinity` in the last solve.
  double hard_cost() const { return hard_; }

private:
  // i, j: local indices of the pair's first and second node; tab: offset of its table in table_data()
  struct Internal_pair { std::uint32_t pair, i, j, tab; };
  struct Boundary_pair { std::uint32_t pair, i, fixed; bool active_is_first; };
  // an internal pair as a move reads it: local nodes, table offset, index in View::internal, weight
  struct Move_pair { std::uint32_t i, j, tab, k; double w; };
  struct Terminal_costs { double s, t; }; // cost of taking alpha, of keeping the label
  // the terms of a move kept for the next move with the same label (see build_incremental_move())
  struct Tie { std::uint32_t i, j; };
  struct Constant_entry { std::uint32_t i, j, k; double A, a, b; };     // a, b: the negative parts, else 0
  struct Move_cache
  {
    bool valid = false;
    std::size_t log_pos = 0;                  // the length of change_log_ when the move was built
    std::vector<Terminal_costs> tc;           // the terminal costs of the move's nodes
    std::vector<internal::Bk_max_flow::Edge> edges; // before contraction; tag: index in pairs_
    std::vector<Tie> weighted_ties, zero_ties; // every tie, also those that were redundant
    std::vector<Constant_entry> constants;    // the pairs with a nonzero contribution to the constant, in order
  };
  struct View
  {
    std::vector<std::uint32_t> nodes;        // local -> global
    std::vector<Internal_pair> internal;
    std::vector<Boundary_pair> boundary;
  };

  void check_input(const std::vector<std::size_t>& labels) const
  {
    CGAL_precondition(labels.size() == n_);
    CGAL_precondition_msg(energy_.number_of_pairs() == np_ && energy_.number_of_nodes() == n_,
                          "the pairs of the energy changed after the solver was created");
    CGAL_USE(labels); // the labels are checked in run(), over the solved part only
  }

  // builds the local problem over `nodes` (buffers are reused)
  void build_view(View& v, const std::uint32_t* nodes, std::size_t m)
  {
    CGAL_precondition(m + 2 < (std::size_t(1) << 32));
    ++current_stamp_;
    if(current_stamp_ == 0) // wrapped around
    {
      std::fill(stamp_.begin(), stamp_.end(), 0u);
      current_stamp_ = 1;
    }
    v.nodes.assign(nodes, nodes + m);
    for(std::size_t i = 0; i < m; ++i)
    {
      CGAL_precondition_msg(stamp_[nodes[i]] != current_stamp_, "duplicate active node");
      stamp_[nodes[i]] = current_stamp_;
      local_of_[nodes[i]] = static_cast<std::uint32_t>(i);
    }
    const std::vector<std::uint32_t>& pp = energy_.pair_first_nodes();
    const std::vector<std::uint32_t>& pq = energy_.pair_second_nodes();
    const std::vector<std::uint32_t>& pt = energy_.pair_tables();
    const std::uint32_t LL = static_cast<std::uint32_t>(l_ * l_);
    v.internal.clear();
    v.boundary.clear();
    for(std::size_t i = 0; i < m; ++i)
    {
      const std::uint32_t p = nodes[i];
      for(std::uint32_t k = node_pair_first_[p]; k < node_pair_first_[p + 1]; ++k)
      {
        const std::uint32_t pair = node_pairs_[k];
        const bool first = (pp[pair] == p);
        const std::uint32_t q = first ? pq[pair] : pp[pair];
        if(stamp_[q] == current_stamp_)
        {
          if(first)
            v.internal.push_back(Internal_pair{pair, static_cast<std::uint32_t>(i), local_of_[q], pt[pair] * LL});
        }
        else
          v.boundary.push_back(Boundary_pair{pair, static_cast<std::uint32_t>(i), q, first});
      }
    }
    CGAL_precondition_msg(2 * v.internal.size() + 8 < (std::size_t(1) << 32),
                          "the flow graph must have fewer than 2^32 arcs");
    CGAL_precondition_msg(std::size_t(LL) * energy_.number_of_pair_tables() < (std::size_t(1) << 32),
                          "too many pair tables");
  }

  // energy of the part of the problem that depends on the view's nodes (+inf if infeasible)
  double view_energy(const View& v, const std::vector<std::size_t>& labels) const
  {
    double e = 0.;
    for(std::uint32_t p : v.nodes)
      e += energy_.unary_costs(p)[labels[p]];
    for(const Internal_pair& ip : v.internal)
      e += energy_.pair_cost(ip.pair, labels[v.nodes[ip.i]], labels[v.nodes[ip.j]]);
    for(const Boundary_pair& bp : v.boundary)
    {
      const std::size_t la = labels[v.nodes[bp.i]], lf = labels[bp.fixed];
      e += bp.active_is_first ? energy_.pair_cost(bp.pair, la, lf) : energy_.pair_cost(bp.pair, lf, la);
    }
    return e;
  }

  double compute_hard_cost(const View& v) const
  {
    double sum = 0.;
    for(std::uint32_t p : v.nodes)
    {
      const double* d = energy_.unary_costs(p);
      double mx = 0.;
      for(std::size_t l = 0; l < l_; ++l)
        if(std::isfinite(d[l]))
          mx = (std::max)(mx, std::abs(d[l]));
      sum += mx;
    }
    const std::vector<double>& w = energy_.pair_weights();
    const std::vector<std::uint32_t>& t = energy_.pair_tables();
    for(const Internal_pair& ip : v.internal)
      sum += w[ip.pair] * energy_.pair_table_max_abs_finite(t[ip.pair]);
    for(const Boundary_pair& bp : v.boundary)
      sum += w[bp.pair] * energy_.pair_table_max_abs_finite(t[bp.pair]);
    return 2. * sum + 1.;
  }

  // Capacities are rounded to multiples of a power of two q ~ H * 2^-46, so that every sum and difference the
  // max flow computes is exact: no tiny residual capacities survive an augmentation (with raw doubles they keep
  // trees alive and cause long series of useless augmentations), and the minimum cut that is returned (the one
  // with the smallest source side) does not depend on the order of the augmentations. The rounding error per
  // capacity is <= q/2.
  double quantize(double x) const
  {
    const double magic = 6755399441055744.0; // 1.5 * 2^52: (y + magic) - magic rounds y to an integer
    double y = x * inv_quantum_;
    y = (y + magic) - magic;
    return y * quantum_;
  }

  // The binary energy of a pair in a move: E(x_p, x_q) = A + a x_p + b x_q + c1 (1 - x_p) x_q + c2 x_p (1 - x_q),
  // c1 + c2 = S = B + C - A - D. Splitting the pairwise part over both directed edges keeps the hard cost H out
  // of the terminal edges and of the constant, where it would cancel catastrophically. Returns false if the term
  // is not submodular (S below -1e-10 times the largest of |A|, |B|, |C|, |D|); a slightly negative S is 0.
  static bool move_coefficients(double A, double B, double C, double D, double& S, double& a, double& b, double& c1,
                                double& c2)
  {
    S = B + C - A - D;
    if(S < 0.)
    {
      const double scale = (std::max)((std::max)(std::abs(A), std::abs(B)), (std::max)(std::abs(C), std::abs(D)));
      if(S < -1e-10 * scale)
        return false;
      S = 0.;
    }
    // c2 = clamp(C - A, 0, S); each coefficient is a difference of two terms (no long cancellations)
    if(C - A <= 0.)     { c2 = 0.; c1 = S; a = C - A; b = D - C; }
    else if(C - A >= S) { c2 = S; c1 = 0.; a = D - B; b = B - A; }
    else                { c2 = C - A; c1 = B - D; a = 0.; b = D - A; }
    return true;
  }

  std::string non_submodular_text(const View& v, std::size_t alpha, std::size_t k, std::size_t fp, std::size_t fq,
                                  double S) const
  {
    const Internal_pair& ip = v.internal[pairs_[k].k];
    std::ostringstream os;
    os << "non-submodular move: expanding label " << alpha << " on pair " << ip.pair << " (nodes "
       << v.nodes[ip.i] << ", " << v.nodes[ip.j] << ", labels " << fp << ", " << fq
       << "): B + C - A - D = " << S << " < 0";
    return os.str();
  }

  // Builds the flow graph of the move of label alpha (edges, terminal costs in tc_, ties in parent_, the pair part
  // of the constant) from the terms of the last move with label alpha (cache) and the nodes whose label changed
  // since (change_log_ from cache.log_pos): the same graph as a construction from scratch, bit for bit, up to the
  // order of the edges. A pair's terms depend only on the labels of its nodes, so only the pairs with a changed
  // node are recomputed; a node's terminal costs are recomputed, in the order of its pairs (the order in which the
  // construction from scratch sums them), if it or a weighted neighbour changed; the constant is summed again
  // over the pairs with a nonzero contribution, in the order of the pairs (the others add exact zeros). Sets
  // `non_submodular` (and the message) instead if a recomputed pair is not submodular.
  void build_incremental_move(const View& v, std::size_t alpha, bool all_zero_pairs, Move_cache& cache,
                              double& constant, std::size_t& unions, bool& non_submodular, std::string& message,
                              bool reuse)
  {
    const double inf = std::numeric_limits<double>::infinity();
    const double* tables = energy_.table_data().data();
    const std::size_t L = l_;
    const double H = hard_;
    const double* talpha = tables + alpha * L;
    const std::uint32_t M = static_cast<std::uint32_t>(v.nodes.size());
    if(++dirty_time_ == 0) // wrapped around
    {
      std::fill(dirty_stamp_.begin(), dirty_stamp_.end(), 0u);
      std::fill(affected_stamp_.begin(), affected_stamp_.end(), 0u);
      dirty_time_ = 1;
    }
    const std::uint32_t now = dirty_time_;
    dirty_.clear();
    for(std::size_t p = cache.log_pos; p < change_log_.size(); ++p)
    {
      const std::uint32_t i = change_log_[p];
      if(dirty_stamp_[i] != now)
      {
        dirty_stamp_[i] = now;
        dirty_.push_back(i);
      }
    }
    auto clean = [&](std::uint32_t i) { return dirty_stamp_[i] != now; };
    // the entries A, B, C, D of weighted pair k at the current labels (as in the construction from scratch)
    auto weighted_entries = [&](std::size_t k, double& A, double& B, double& C, double& D, std::size_t& fp,
                                std::size_t& fq) -> bool
    {
      const Move_pair& mp = pairs_[k];
      fp = lab_[mp.i];
      fq = lab_[mp.j];
      const double tb = tables[mp.tab + fp * L + alpha], tc = talpha[mp.tab + fq], td = talpha[mp.tab + alpha];
      const double ta = tables[mp.tab + fp * L + fq];
      const double w = mp.w;
      A = (ta == inf) ? H : w * ta;
      B = (tb == inf) ? H : w * tb;
      C = (tc == inf) ? H : w * tc;
      D = (td == inf) ? H : w * td;
      return tb == inf && tc == inf; // tie
    };

    // --- terminal costs (the cached ones are those of the last move; tc_ is swapped back by the caller)
    tc_.swap(cache.tc);
    affected_.clear();
    for(std::uint32_t d : dirty_)
    {
      if(affected_stamp_[d] != now)
      {
        affected_stamp_[d] = now;
        affected_.push_back(d);
      }
      for(std::uint32_t x = wfirst_[d]; x < wfirst_[d + 1]; ++x)
      {
        const Move_pair& mp = pairs_[wadj_[x]];
        const std::uint32_t o = (mp.i == d) ? mp.j : mp.i;
        if(affected_stamp_[o] != now)
        {
          affected_stamp_[o] = now;
          affected_.push_back(o);
        }
      }
    }
    for(std::uint32_t u : affected_)
    {
      const double* du = energy_.unary_costs(v.nodes[u]);
      const double da = du[alpha];
      double cs = (da == inf) ? H : da, ct = du[lab_[u]];
      for(std::uint32_t x = wfirst_[u]; x < wfirst_[u + 1]; ++x)
      {
        const std::uint32_t k = wadj_[x];
        double A, B, C, D, S, a, b, c1, c2;
        std::size_t fp, fq;
        weighted_entries(k, A, B, C, D, fp, fq);
        if(!move_coefficients(A, B, C, D, S, a, b, c1, c2))
          continue; // a changed pair (a pair of unchanged nodes was submodular in the last move): reported below
        if(pairs_[k].i == u) { if(a >= 0.) cs += a; else ct -= a; }
        else                 { if(b >= 0.) cs += b; else ct -= b; }
      }
      tc_[u].s = cs;
      tc_[u].t = ct;
    }

    // --- the terms of the pairs of unchanged nodes are kept; those of the other pairs are recomputed
    auto keep_clean = [&](auto& list)
    {
      std::size_t out = 0;
      for(std::size_t x = 0; x < list.size(); ++x)
        if(clean(list[x].i) && clean(list[x].j))
          list[out++] = list[x];
      list.resize(out);
    };
    std::vector<internal::Bk_max_flow::Edge>& edges = cache.edges;
    {
      std::size_t out = 0;
      for(std::size_t x = 0; x < edges.size(); ++x)
        if(clean(edges[x].u) && clean(edges[x].v))
          edges[out++] = edges[x];
      edges.resize(out);
    }
    keep_clean(cache.weighted_ties);
    keep_clean(cache.constants);
    new_constants_.clear();
    new_edges_.clear();
    for(std::uint32_t d : dirty_)
    {
      for(std::uint32_t x = wfirst_[d]; x < wfirst_[d + 1]; ++x)
      {
        const std::uint32_t k = wadj_[x];
        const Move_pair& mp = pairs_[k];
        const std::uint32_t o = (mp.i == d) ? mp.j : mp.i;
        if(!clean(o) && o < d)
          continue; // done from o
        double A, B, C, D, S, a, b, c1, c2;
        std::size_t fp, fq;
        const bool tie = weighted_entries(k, A, B, C, D, fp, fq);
        if(!move_coefficients(A, B, C, D, S, a, b, c1, c2))
        {
          message = non_submodular_text(v, alpha, k, fp, fq, S);
          non_submodular = true;
          return;
        }
        if(A != 0. || a < 0. || b < 0.)
          new_constants_.push_back(Constant_entry{mp.i, mp.j, k, A, (a >= 0.) ? 0. : a, (b >= 0.) ? 0. : b});
        if(tie)
          cache.weighted_ties.push_back(Tie{mp.i, mp.j});
        else if(S > 0.)
        {
          const double q1 = quantize(c1), q2 = quantize(c2);
          if(q1 > 0. || q2 > 0.)
            new_edges_.push_back(internal::Bk_max_flow::Edge{mp.i, mp.j, k, q1, q2, 0.});
        }
      }
    }
    // the constant: the contributions in the order of the pairs
    auto by_pair = [](const Constant_entry& x, const Constant_entry& y) { return x.k < y.k; };
    std::sort(new_constants_.begin(), new_constants_.end(), by_pair);
    merged_constants_.resize(cache.constants.size() + new_constants_.size());
    std::merge(cache.constants.begin(), cache.constants.end(), new_constants_.begin(), new_constants_.end(),
               merged_constants_.begin(), by_pair);
    cache.constants.swap(merged_constants_);
    constant = 0.;
    for(const Constant_entry& ce : cache.constants)
    {
      constant += ce.A;
      constant += ce.a;
      constant += ce.b;
    }

    // --- zero-weight pairs: a tie if both mixed entries are forbidden, a hard edge if one is
    if(!all_zero_pairs)
    {
      keep_clean(cache.zero_ties);
#ifndef CGAL_NO_ASSERTIONS
      for(std::size_t t = 0; t < energy_.number_of_pair_tables(); ++t)
        CGAL_assertion(tables[t * L * L + alpha * L + alpha] != inf); // D is finite (else all_zero_pairs)
#endif
      for(std::uint32_t d : dirty_)
      {
        const std::size_t ld = lab_[d];
        for(std::uint32_t z = zfirst_[d]; z < zfirst_[d + 1]; ++z)
        {
          const Zero_entry& ze = zadj_[z];
          const std::uint32_t o = ze.other;
          if(!clean(o) && o < d)
            continue; // done from o
          const bool first = (ze.tab_first & 1u) != 0;
          const std::size_t lo = lab_[o];
          const std::size_t fp = first ? ld : lo, fq = first ? lo : ld;
          const double* tab = tables + (ze.tab_first >> 1);
          const bool hb = tab[fp * L + alpha] == inf, hc = tab[alpha * L + fq] == inf;
          if(!hb && !hc)
            continue;
          if(hb && hc)
          {
            cache.zero_ties.push_back(Tie{d, o});
            continue;
          }
          double S, a, b, c1, c2;
          move_coefficients(0., hb ? H : 0., hc ? H : 0., 0., S, a, b, c1, c2); // S = H > 0
          const double q1 = quantize(c1), q2 = quantize(c2);
          if(q1 > 0. || q2 > 0.)
            new_edges_.push_back(first ? internal::Bk_max_flow::Edge{d, o, zpair_[z], q1, q2, 0.}
                                       : internal::Bk_max_flow::Edge{o, d, zpair_[z], q1, q2, 0.});
        }
      }
    }

    // --- the flow graph and the ties. The edges are kept as a construction from scratch orders them (which
    // changes the work of the search trees, not the cut): those of the weighted pairs in the order of the pairs,
    // then those of the zero-weight pairs (in the order of the last move, the new ones at the end).
    {
      auto by_pair = [](const internal::Bk_max_flow::Edge& x, const internal::Bk_max_flow::Edge& y)
      { return x.tag < y.tag; };
      const std::uint32_t nw = static_cast<std::uint32_t>(weighted_pairs_);
      auto weighted = [nw](const internal::Bk_max_flow::Edge& x) { return x.tag < nw; };
      const auto split = std::partition_point(edges.begin(), edges.end(), weighted);
      const auto new_split = std::stable_partition(new_edges_.begin(), new_edges_.end(), weighted);
      std::sort(new_edges_.begin(), new_split, by_pair);
      merged_edges_.resize(edges.size() + new_edges_.size());
      auto out = std::merge(edges.begin(), split, new_edges_.begin(), new_split, merged_edges_.begin(), by_pair);
      out = std::copy(split, edges.end(), out);
      std::copy(new_split, new_edges_.end(), out);
      edges.swap(merged_edges_);
    }
    flow_.reset(M, false); // every terminal capacity is set by the caller
    if(reuse)
      for(const Warm_flow& wf : warm_flows_[alpha])
        warm_[wf.pair] = wf.flow;
    flow_.set_edges(edges, reuse ? warm_.data() : nullptr); // the list is given back after the move
    unions = 0;
    if(!cache.weighted_ties.empty() || !cache.zero_ties.empty())
      std::iota(parent_.begin(), parent_.begin() + M, std::uint32_t(0));
    for(const Tie& t : cache.weighted_ties)
      unions += unite(t.i, t.j);
    if(unions > 0)
      for(std::uint32_t i = 0; i < M; ++i)
        parent_[i] = parent_[parent_[i]]; // as in the construction from scratch: one pass suffices
    for(const Tie& t : cache.zero_ties)
      if(parent_[t.i] != parent_[t.j])
        unions += unite(t.i, t.j);
  }

  std::uint32_t find(std::uint32_t i)
  {
    while(parent_[i] != i)
    {
      parent_[i] = parent_[parent_[i]];
      i = parent_[i];
    }
    return i;
  }
  // returns 1 if i and j were in different sets (the smaller root becomes the root: deterministic)
  std::size_t unite(std::uint32_t i, std::uint32_t j)
  {
    i = find(i);
    j = find(j);
    if(i == j)
      return 0;
    if(i < j)
      parent_[j] = i;
    else
      parent_[i] = j;
    return 1;
  }

  // calls the move callback, if any
  void report_move(std::size_t cycle, std::size_t alpha, double energy_before, double constant, double flow,
                   std::size_t changed_nodes, bool accepted, const std::vector<std::size_t>& labels) const
  {
    if(!callback_)
      return;
    Alpha_expansion_move_info info;
    info.cycle = cycle;
    info.alpha = alpha;
    info.energy_before = energy_before;
    info.constant = constant;
    info.flow = flow;
    info.energy_after = constant + flow;
    info.changed_nodes = changed_nodes;
    info.accepted = accepted;
    info.labels = &labels;
    callback_(info);
  }

  static std::string status_message(Alpha_expansion_status s)
  {
    switch(s)
    {
      case Alpha_expansion_status::CONVERGED: return "converged: no expansion move lowers the energy";
      case Alpha_expansion_status::MAX_CYCLES_REACHED: return "stopped after the maximal number of cycles";
      case Alpha_expansion_status::INFEASIBLE_START: return "the start labeling is infeasible and no feasible start was found";
      default: return "non-submodular move";
    }
  }

  Alpha_expansion_result run(View& v, std::vector<std::size_t>& labels, const Alpha_expansion_options& options)
  {
    Alpha_expansion_result result;
    const std::size_t m = v.nodes.size();
#ifndef CGAL_NO_PRECONDITIONS
    for(std::uint32_t p : v.nodes)
      CGAL_precondition(labels[p] < l_);
    for(const Boundary_pair& bp : v.boundary)
      CGAL_precondition(labels[bp.fixed] < l_);
#endif
    const double inf = std::numeric_limits<double>::infinity();

    // --- feasible start
    double e_cur = view_energy(v, labels);
    if(!(e_cur < inf))
    {
      if(!options.find_feasible_start)
      {
        result.status = Alpha_expansion_status::INFEASIBLE_START;
        result.message = "the start labeling has an infinite energy (find_feasible_start is off)";
        return result;
      }
      saved_.resize(m);
      for(std::size_t i = 0; i < m; ++i)
        saved_[i] = labels[v.nodes[i]];
      double best = inf;
      std::size_t best_label = 0;
      for(std::size_t c = 0; c < l_; ++c)
      {
        for(std::uint32_t p : v.nodes)
          labels[p] = c;
        const double e = view_energy(v, labels);
        if(e < best)
        {
          best = e;
          best_label = c;
        }
      }
      if(!(best < inf))
      {
        for(std::size_t i = 0; i < m; ++i)
          labels[v.nodes[i]] = saved_[i];
        result.status = Alpha_expansion_status::INFEASIBLE_START;
        result.message = "the start labeling has an infinite energy and no constant labeling is feasible";
        return result;
      }
      for(std::uint32_t p : v.nodes)
        labels[p] = best_label;
      e_cur = best;
    }

    hard_ = compute_hard_cost(v);
    quantum_ = std::ldexp(1., std::ilogb(hard_) + 1 + 6 - 52);
    inv_quantum_ = 1. / quantum_;
    if(m == 0 || l_ < 2)
    {
      result.status = Alpha_expansion_status::CONVERGED;
      result.energy = e_cur;
      result.message = status_message(result.status);
      return result;
    }

    tc_.resize(m);
    lab_.resize(m);
    label_count_.assign(l_, 0);
    for(std::size_t i = 0; i < m; ++i)
    {
      lab_[i] = static_cast<std::uint32_t>(labels[v.nodes[i]]);
      ++label_count_[lab_[i]];
    }
    if(parent_.size() < m)
      parent_.resize(m);
    const std::vector<double>& weights = energy_.pair_weights();
    changed_.clear();
    changed_.reserve(m);
    // the pairs, weighted ones first, then those of weight 0, each in their order (one pass, without a branch):
    // a pair of weight 0 only matters in a move if one of its entries is +infinity, which is tested first
    const std::size_t n_internal = v.internal.size();
    pairs_.resize(n_internal);
    zero_pairs_.resize(n_internal);
    std::size_t n_zero = 0;
    weighted_pairs_ = 0;
    for(std::size_t k = 0; k < n_internal; ++k)
    {
      const Internal_pair& ip = v.internal[k];
      const double w = weights[ip.pair];
      const Move_pair mp{ip.i, ip.j, ip.tab, static_cast<std::uint32_t>(k), w};
      pairs_[weighted_pairs_] = mp;
      zero_pairs_[n_zero] = mp;
      weighted_pairs_ += (w != 0.);
      n_zero += (w == 0.);
    }
    std::copy(zero_pairs_.begin(), zero_pairs_.begin() + n_zero, pairs_.begin() + weighted_pairs_);
    // node -> zero-weight pairs (CSR), used when few labels make such pairs matter (see the moves); kept from
    // the previous solve when its zero-weight pairs were the same (the usual case: same pairs, new costs)
    const bool use_zero_adjacency = n_zero > m && l_ * energy_.number_of_pair_tables() < n_zero;
    auto same_pair = [](const Move_pair& a, const Move_pair& b)
    { return a.i == b.i && a.j == b.j && a.tab == b.tab && a.k == b.k; };
    const bool same_zero_pairs = zadj_nodes_ == m && zadj_weighted_ == weighted_pairs_ && zadj_pairs_.size() == n_zero
                                 && std::equal(zero_pairs_.begin(), zero_pairs_.begin() + n_zero, zadj_pairs_.begin(), same_pair);
    if(use_zero_adjacency && !same_zero_pairs)
    {
      zadj_pairs_.assign(zero_pairs_.begin(), zero_pairs_.begin() + n_zero);
      zadj_nodes_ = m;
      zadj_weighted_ = weighted_pairs_;
      zfirst_.assign(m + 1, 0);
      for(std::size_t k = weighted_pairs_; k < pairs_.size(); ++k)
      {
        ++zfirst_[pairs_[k].i + 1];
        ++zfirst_[pairs_[k].j + 1];
      }
      // each node's entries: first those whose other node has a smaller index, from zfirst_ to zmid_ (in the
      // order of the pairs within each part)
      zmid_.assign(m, 0);
      for(std::size_t k = weighted_pairs_; k < pairs_.size(); ++k)
        ++zmid_[(std::max)(pairs_[k].i, pairs_[k].j)];
      for(std::size_t i = 0; i < m; ++i)
      {
        zfirst_[i + 1] += zfirst_[i];
        zmid_[i] += zfirst_[i];
      }
      zadj_.resize(2 * n_zero);
      zpair_.resize(2 * n_zero);
      zfill_.assign(zfirst_.begin(), zfirst_.end() - 1);
      zfill_hi_.assign(zmid_.begin(), zmid_.end());
      for(std::size_t k = weighted_pairs_; k < pairs_.size(); ++k)
      {
        const Move_pair& mp = pairs_[k];
        CGAL_assertion(mp.tab < (std::uint32_t(1) << 31));
        const std::uint32_t zi = (mp.j < mp.i) ? zfill_[mp.i]++ : zfill_hi_[mp.i]++;
        const std::uint32_t zj = (mp.i < mp.j) ? zfill_[mp.j]++ : zfill_hi_[mp.j]++;
        zadj_[zi] = Zero_entry{mp.j, (mp.tab << 1) | 1u};
        zadj_[zj] = Zero_entry{mp.i, mp.tab << 1};
        zpair_[zi] = zpair_[zj] = static_cast<std::uint32_t>(k);
      }
    }
    if(use_zero_adjacency)
      trigger_.resize(l_);
    const double* tables = energy_.table_data().data();
    const std::vector<std::uint32_t>& ptab = energy_.pair_tables();
    const std::size_t L = l_;
    const double H = hard_;
    const double round_off = 64. * std::numeric_limits<double>::epsilon() * H;
    const std::uint32_t M = static_cast<std::uint32_t>(m);
    const std::size_t n_weighted = weighted_pairs_;

    // flow recycling: the nonzero edge flows of the last move of each label, as (index in pairs_, flow)
    const bool reuse = options.reuse_flows;
    if(reuse)
    {
      warm_flows_.resize(L);
      for(auto& wf : warm_flows_)
        wf.clear();
      if(warm_.size() < pairs_.size())
        warm_.resize(pairs_.size(), 0.); // all zero between moves
    }
    // incremental moves: per label, the terms of its last move (see Move_cache), the nodes whose label changed since
    // (change_log_), and node -> weighted pairs in the order of the pairs (CSR), to recompute a node's terminal costs
    const bool caching = options.incremental_moves && v.boundary.empty();
    // from a constant labeling, the first cycle changes most labels: its moves are not kept (never reused)
    const bool constant_start = std::find(label_count_.begin(), label_count_.end(), m) != label_count_.end();
    if(caching)
    {
      caches_.resize(L);
      for(Move_cache& c : caches_)
      {
        c.valid = false;
        c.tc.resize(m);
      }
      change_log_.clear();
      if(dirty_stamp_.size() != m)
      {
        dirty_stamp_.assign(m, 0);
        affected_stamp_.assign(m, 0);
        dirty_time_ = 0;
      }
      // kept from the previous solve when its weighted pairs were the same
      const bool same_weighted_pairs = wadj_nodes_ == m && wadj_pairs_.size() == n_weighted
                                       && std::equal(pairs_.begin(), pairs_.begin() + n_weighted, wadj_pairs_.begin(), same_pair);
      if(!same_weighted_pairs)
      {
        wadj_nodes_ = m;
        wadj_pairs_.assign(pairs_.begin(), pairs_.begin() + n_weighted);
        wfirst_.assign(m + 1, 0);
        for(std::size_t k = 0; k < n_weighted; ++k)
        {
          ++wfirst_[pairs_[k].i + 1];
          ++wfirst_[pairs_[k].j + 1];
        }
        for(std::size_t i = 0; i < m; ++i)
          wfirst_[i + 1] += wfirst_[i];
        wadj_.resize(2 * n_weighted);
        zfill_.assign(wfirst_.begin(), wfirst_.end() - 1);
        for(std::size_t k = 0; k < n_weighted; ++k)
        {
          wadj_[zfill_[pairs_[k].i]++] = static_cast<std::uint32_t>(k);
          wadj_[zfill_[pairs_[k].j]++] = static_cast<std::uint32_t>(k);
        }
      }
    }

    std::size_t failures = 0;
    bool converged = false;
    bool non_submodular = false;
    std::string non_submodular_message;
    while(!converged && !non_submodular && result.cycles < options.max_cycles)
    {
      ++result.cycles;
      for(std::size_t alpha = 0; alpha < L; ++alpha)
      {
        if(label_count_[alpha] == m)
        {
          // every node is labelled alpha: the move is the identity (no edge, no change); it is counted, not built
          ++result.moves;
          if(reuse)
            warm_flows_[alpha].clear();
          report_move(result.cycles, alpha, e_cur, e_cur, 0., 0, false, labels);
          if(++failures >= L)
          {
            converged = true;
            break;
          }
          continue;
        }
        bool all_zero_pairs = true;                      // scan every zero-weight pair
        if(use_zero_adjacency)
        {
          // a zero-weight pair contributes only if one of its labels is in the `trigger` set for alpha
          all_zero_pairs = false;
          for(std::size_t l = 0; l < L; ++l)
            trigger_[l] = 0;
          for(std::size_t t = 0; t < energy_.number_of_pair_tables() && !all_zero_pairs; ++t)
          {
            const double* tab = tables + t * L * L;
            if(tab[alpha * L + alpha] == inf)
              all_zero_pairs = true;
            for(std::size_t l = 0; l < L; ++l)
              if(tab[l * L + alpha] == inf || tab[alpha * L + l] == inf)
                trigger_[l] = 1;
          }
        }
        // a move is built incrementally from the last move with label alpha when few labels changed since;
        // otherwise from scratch, and then recorded for the next move with label alpha
        const bool cacheable = caching && (!all_zero_pairs || n_zero == 0);
        Move_cache* cache = cacheable ? &caches_[alpha] : nullptr;
        const bool incremental = cacheable && cache->valid
                                 && double(change_log_.size() - cache->log_pos) <= options.incremental_max_changed_fraction * double(m);
        const bool record = cacheable && !incremental && !(constant_start && result.cycles == 1);
        double constant = 0.;
        std::size_t unions = 0;
        if(incremental)
        {
          build_incremental_move(v, alpha, all_zero_pairs, *cache, constant, unions, non_submodular,
                                 non_submodular_message, reuse);
          if(non_submodular)
          {
            tc_.swap(cache->tc);
            if(reuse)
              for(const Warm_flow& wf : warm_flows_[alpha])
                warm_[wf.pair] = 0.;
            break;
          }
        }
        else
        {
        if(record)
        {
          cache->weighted_ties.clear();
          cache->zero_ties.clear();
          cache->constants.clear();
        }
        // --- unary and boundary terms: cs = cost of taking alpha (x = 1), ct = cost of keeping the label;
        // the nodes with a trigger label are listed (without a branch: they are hard to predict)
        std::size_t n_triggered = 0;
        if(!all_zero_pairs)
          triggered_.resize(m + 1);
        for(std::size_t i = 0; i < m; ++i)
        {
          const double* d = energy_.unary_costs(v.nodes[i]);
          const double da = d[alpha];
          tc_[i].s = (da == inf) ? H : da;
          tc_[i].t = d[lab_[i]]; // finite: the current labeling is feasible
          if(!all_zero_pairs)
          {
            triggered_[n_triggered] = static_cast<std::uint32_t>(i);
            n_triggered += trigger_[lab_[i]];
          }
        }
        for(const Boundary_pair& bp : v.boundary)
        {
          const double* tab = tables + std::size_t(ptab[bp.pair]) * L * L;
          const double w = weights[bp.pair];
          const std::size_t la = lab_[bp.i], lf = labels[bp.fixed];
          double keep, take;
          if(bp.active_is_first) { keep = tab[la * L + lf]; take = tab[alpha * L + lf]; }
          else                   { keep = tab[lf * L + la]; take = tab[lf * L + alpha]; }
          tc_[bp.i].t += (keep == inf) ? H : w * keep;
          tc_[bp.i].s += (take == inf) ? H : w * take;
        }
        // --- pairwise terms
        flow_.reset(M, false); // every terminal capacity is set below
        if(reuse)
          for(const Warm_flow& wf : warm_flows_[alpha])
            warm_[wf.pair] = wf.flow;
        const double* talpha = tables + alpha * L;       // row alpha of table 0; add mp.tab
        // processes pair k of pairs_, whose fields (read from pairs_ or, for a zero-weight pair, from the
        // zero-weight adjacency) are passed; returns false if the move is not submodular
        auto add_pair_term = [&](std::uint32_t pi, std::uint32_t pj, std::uint32_t table_offset, double w, std::size_t k) -> bool
        {
          const std::size_t fp = lab_[pi], fq = lab_[pj];
          const double tb = tables[table_offset + fp * L + alpha], tc = talpha[table_offset + fq], td = talpha[table_offset + alpha];
          double A, B, C, D;
          if(k < n_weighted)
          {
            const double ta = tables[table_offset + fp * L + fq];
            A = (ta == inf) ? H : w * ta;
            B = (tb == inf) ? H : w * tb;
            C = (tc == inf) ? H : w * tc;
            D = (td == inf) ? H : w * td;
          }
          else
          {
            // weight 0: the finite entries cost nothing, and A is finite (the current labeling is feasible)
            if(tb != inf && tc != inf && td != inf)
              return true;
            A = 0.;
            B = (tb == inf) ? H : 0.;
            C = (tc == inf) ? H : 0.;
            D = (td == inf) ? H : 0.;
          }
          double S, a, b, c1, c2;
          if(!move_coefficients(A, B, C, D, S, a, b, c1, c2))
          {
            non_submodular_message = non_submodular_text(v, alpha, k, fp, fq, S);
            non_submodular = true;
            return false;
          }
          constant += A;
          if(a >= 0.) tc_[pi].s += a; else { constant += a; tc_[pi].t -= a; }
          if(b >= 0.) tc_[pj].s += b; else { constant += b; tc_[pj].t -= b; }
          if(record && k < n_weighted && (A != 0. || a < 0. || b < 0.))
            cache->constants.push_back(Constant_entry{pi, pj, static_cast<std::uint32_t>(k), A, (a >= 0.) ? 0. : a,
                                                      (b >= 0.) ? 0. : b});
          if(tb == inf && tc == inf)        // p and q must end on the same side of the cut
          {
            // contracted into one node below: the edge would be dropped by the contraction (which keeps the
            // order of the other edges), so it is not added
            if(unions == 0)
              std::iota(parent_.begin(), parent_.begin() + m, std::uint32_t(0));
            unions += unite(pi, pj);
            if(record)
              cache->weighted_ties.push_back(Tie{pi, pj});
          }
          else if(S > 0.)
          {
            // p->q is cut when p keeps its label and q takes alpha, q->p when p takes alpha and q keeps its label
            const double q1 = quantize(c1), q2 = quantize(c2);
            if(q1 > 0. || q2 > 0.)
              flow_.add_edge(pi, pj, q1, q2, reuse ? warm_[k] : 0., static_cast<std::uint32_t>(k));
          }
          return true;
        };
        const std::size_t n_scanned = all_zero_pairs ? pairs_.size() : n_weighted;
        for(std::size_t k = 0; k < n_scanned && !non_submodular; ++k)
        {
          const Move_pair& mp = pairs_[k];
          add_pair_term(mp.i, mp.j, mp.tab, mp.w, k);
        }
        // (when the weighted pairs tie every node into one, the zero-weight pairs can add nothing that the
        // contraction keeps: unless the move is recorded, they are not visited; e.g. the first move from a constant
        // labeling, of the label forbidden next to it)
        if(!all_zero_pairs && (record || unions + 1 < M))
        {
          // most tied zero-weight pairs join nodes already tied by the weighted pairs: with every node pointing
          // to its root, equal parents prove it without a find
          if(unions > 0)
            for(std::uint32_t i = 0; i < M; ++i)
              parent_[i] = parent_[parent_[i]]; // roots are the smallest index of their set: one pass suffices
          // A zero-weight pair is processed from its node of smaller index if that node has a trigger label, else
          // from the other one: the entries towards smaller indices (zfirst_ to zmid_) are skipped when the other
          // node has a trigger label. (The order of the pairs does not matter here: a tie or a hard edge of a
          // zero-weight pair adds nothing to the terminal costs or to the constant, D being finite.)
          for(std::size_t t = 0; t < n_triggered && !non_submodular; ++t)
          {
            const std::uint32_t i = triggered_[t];
            const std::size_t li = lab_[i];
            for(std::uint32_t z = zfirst_[i]; z < zfirst_[i + 1]; ++z)
            {
              const Zero_entry& ze = zadj_[z];
              const std::size_t lo = lab_[ze.other];
              if(z < zmid_[i] && trigger_[lo])
                continue; // processed from the other node
              // the entries B, C of the move read from the table (A and D are finite): both finite -> no term;
              // both forbidden -> the nodes are tied and nothing else (see add_pair_term)
              const bool first = (ze.tab_first & 1u) != 0;
              const std::size_t fp = first ? li : lo, fq = first ? lo : li;
              const double* tab = tables + (ze.tab_first >> 1);
              const bool hb = tab[fp * L + alpha] == inf, hc = tab[alpha * L + fq] == inf;
              CGAL_assertion(tab[alpha * L + alpha] != inf);
              if(!hb && !hc)
                continue;
              if(hb && hc)
              {
                if(unions == 0)
                  std::iota(parent_.begin(), parent_.begin() + m, std::uint32_t(0));
                if(parent_[i] != parent_[ze.other])
                  unions += unite(i, ze.other);
                if(record) // every tie: one that is redundant now may not be after a later change
                  cache->zero_ties.push_back(Tie{i, ze.other});
                continue;
              }
              if(!(first ? add_pair_term(i, ze.other, ze.tab_first >> 1, 0., zpair_[z])
                         : add_pair_term(ze.other, i, ze.tab_first >> 1, 0., zpair_[z])))
                break;
            }
          }
        }
        if(non_submodular)
        {
          if(reuse)
            for(const Warm_flow& wf : warm_flows_[alpha])
              warm_[wf.pair] = 0.;
          break;
        }
        } // from scratch
        if(cacheable)
        {
          cache->valid = incremental || record;
          cache->log_pos = change_log_.size();
        }
        // --- cut. Pairs whose two mixed assignments are both forbidden (e.g. two neighbours labelled opposite
        // to alpha) force their nodes onto the same side; their components are contracted into single nodes
        // (on the full graph such moves need very long augmenting paths through hard edges).
        const std::uint32_t* comp = nullptr;
        if(unions == 0)
        {
          for(std::uint32_t i = 0; i < M; ++i)
          {
            const double mn = (std::min)(tc_[i].s, tc_[i].t);
            constant += mn;
            flow_.set_terminal(i, quantize(tc_[i].s - mn) - quantize(tc_[i].t - mn));
          }
        }
        else
        {
          // a root is the smallest index of its set, so it is met before the other nodes of its set: one pass
          // numbers the components (in the order of their roots) and sums their costs (in the order of the nodes)
          comp_.resize(m);
          root_id_.resize(m);
          scs_.resize(m);
          sct_.resize(m);
          std::uint32_t K = 0;
          for(std::uint32_t i = 0; i < M; ++i)
          {
            const std::uint32_t r = find(i);
            if(r == i)
            {
              scs_[K] = sct_[K] = 0.;
              root_id_[i] = K++;
            }
            const std::uint32_t c = root_id_[r];
            comp_[i] = c;
            scs_[c] += tc_[i].s;
            sct_[c] += tc_[i].t;
          }
          flow_.contract(comp_.data(), K, false);
          for(std::uint32_t c = 0; c < K; ++c)
          {
            const double mn = (std::min)(scs_[c], sct_[c]);
            constant += mn;
            flow_.set_terminal(c, quantize(scs_[c] - mn) - quantize(sct_[c] - mn));
          }
          comp = comp_.data();
        }
        if(cacheable)
          cache->tc.swap(tc_); // the terminal costs of this move, for the next move with label alpha
        const double flow = flow_.max_flow();
        if(reuse)
        {
          std::vector<Warm_flow>& wfs = warm_flows_[alpha];
          for(const Warm_flow& wf : wfs)
            warm_[wf.pair] = 0.;
          // the nonzero flows, kept without a branch (whether a flow is zero is hard to predict)
          const std::size_t ne = flow_.number_of_edges();
          wfs.resize(ne);
          std::size_t nw = 0;
          for(std::size_t e = 0; e < ne; ++e)
          {
            const double f = flow_.edge_flow(e);
            wfs[nw] = Warm_flow{flow_.edge_tag(e), f};
            nw += (f != 0.);
          }
          wfs.resize(nw);
        }
        if(cacheable)
          flow_.edges_before_contraction(cache->edges); // the edges of this move, for the next move with label alpha
        ++result.moves;
        const double e_new = constant + flow;
        changed_.clear();
        for(std::uint32_t i = 0; i < M; ++i)
          if(lab_[i] != alpha && !flow_.is_source_side(comp ? comp[i] : i))
            changed_.push_back(i);
        saved_label_.clear();
        for(std::uint32_t i : changed_)
        {
          saved_label_.push_back(lab_[i]);
          lab_[i] = static_cast<std::uint32_t>(alpha);
          labels[v.nodes[i]] = alpha;
        }
        const double tol = options.relative_tolerance * (std::max)(std::abs(e_cur), 1.) + round_off;
        const bool accepted = !changed_.empty() && e_new < e_cur - tol;
        report_move(result.cycles, alpha, e_cur, constant, flow, changed_.size(), accepted, labels);
        if(accepted)
        {
#ifdef CGAL_POLYCUBE_DEBUG
          const double direct = view_energy(v, labels);
          CGAL_assertion(std::abs(direct - e_new) <= 1e-9 * (std::max)(std::abs(direct), 1.) + round_off);
#endif
          e_cur = e_new;
          ++result.accepted_moves;
          if(caching)
            change_log_.insert(change_log_.end(), changed_.begin(), changed_.end());
          failures = 1;
          for(std::size_t k = 0; k < changed_.size(); ++k)
          {
            --label_count_[saved_label_[k]];
            ++label_count_[alpha];
          }
        }
        else
        {
          for(std::size_t k = 0; k < changed_.size(); ++k)
          {
            lab_[changed_[k]] = saved_label_[k];
            labels[v.nodes[changed_[k]]] = saved_label_[k];
          }
          ++failures;
        }
        if(failures >= L)
        {
          converged = true;
          break;
        }
      }
    }

    result.energy = view_energy(v, labels);
    CGAL_postcondition(result.energy < inf);
    if(non_submodular)
    {
      result.status = Alpha_expansion_status::NON_SUBMODULAR_MOVE;
      result.message = non_submodular_message;
    }
    else
    {
      result.status = converged ? Alpha_expansion_status::CONVERGED : Alpha_expansion_status::MAX_CYCLES_REACHED;
      result.message = status_message(result.status);
    }
    return result;
  }

  const Multilabel_energy& energy_;
  std::size_t n_, l_, np_;
  std::vector<std::uint32_t> node_pair_first_, node_pairs_;
  std::vector<std::uint32_t> stamp_, local_of_;
  std::uint32_t current_stamp_ = 0;
  View full_, subset_;
  internal::Bk_max_flow flow_;
  std::vector<std::uint32_t> parent_, comp_, root_id_;
  std::vector<double> scs_, sct_;
  std::vector<std::uint32_t> subset_nodes_, lab_;
  std::vector<Terminal_costs> tc_;
  std::vector<Move_cache> caches_;
  std::vector<std::uint32_t> change_log_;   // the nodes changed by the accepted moves of the solve, in order
  std::vector<std::uint32_t> dirty_stamp_, affected_stamp_, dirty_, affected_, wfirst_, wadj_;
  std::uint32_t dirty_time_ = 0;
  std::vector<Move_pair> wadj_pairs_; // the weighted pairs wfirst_, wadj_ were built for, and their number of nodes
  std::size_t wadj_nodes_ = 0;
  std::vector<Constant_entry> new_constants_, merged_constants_;
  std::vector<internal::Bk_max_flow::Edge> new_edges_, merged_edges_;
  std::vector<Move_pair> pairs_, zero_pairs_;
  // the zero-weight pairs the zero-weight adjacency (zfirst_, zadj_, ...) was built for, with the number of
  // nodes and of weighted pairs of that solve
  std::vector<Move_pair> zadj_pairs_;
  std::size_t zadj_nodes_ = 0, zadj_weighted_ = 0;
  std::size_t weighted_pairs_ = 0;
  // a zero-weight pair seen from one of its nodes: the other node, and the table offset times 2 plus 1 if the
  // node is the pair's first node (8 bytes: the scan is memory-bound); zpair_: the index in pairs_, read rarely
  struct Zero_entry { std::uint32_t other, tab_first; };
  std::vector<std::uint32_t> zfirst_, zmid_, zfill_, zfill_hi_, zpair_;
  std::vector<Zero_entry> zadj_;
  std::vector<char> trigger_;
  std::vector<std::uint32_t> triggered_; // the nodes with a trigger label in the current move, in order
  std::vector<std::uint32_t> changed_, saved_label_;
  std::vector<std::size_t> label_count_; // the number of nodes with each label
  struct Warm_flow { std::uint32_t pair; double flow; };
  std::vector<std::vector<Warm_flow> > warm_flows_;
  std::vector<double> warm_;
  std::vector<std::size_t> saved_;
  double hard_ = 1., quantum_ = 1., inv_quantum_ = 1.;
  Move_callback callback_;
};

} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_ALPHA_EXPANSION_H
