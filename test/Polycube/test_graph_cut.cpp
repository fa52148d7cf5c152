// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Tests of Multilabel_energy and Alpha_expansion (issue 3).

#include "dual_mesh.h"

#include <CGAL/Polycube/Alpha_expansion.h>
#include <CGAL/Polycube/Multilabel_energy.h>
#include <CGAL/Polycube/internal/bk_max_flow.h>
#include <CGAL/Polycube/label.h>

#include <CGAL/boost/graph/alpha_expansion_graphcut.h>

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/boykov_kolmogorov_max_flow.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <queue>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

using CGAL::Polycube::Alpha_expansion;
using CGAL::Polycube::Alpha_expansion_move_info;
using CGAL::Polycube::Alpha_expansion_options;
using CGAL::Polycube::Alpha_expansion_result;
using CGAL::Polycube::Alpha_expansion_status;
using CGAL::Polycube::Multilabel_energy;

namespace {

const double INF = std::numeric_limits<double>::infinity();

bool near_rel(double a, double b, double rel = 1e-9)
{
  return std::abs(a - b) <= rel * std::max({1., std::abs(a), std::abs(b)});
}

std::vector<double> potts_table(std::size_t L, bool forbid_opposite)
{
  std::vector<double> t(L * L, 1.);
  for(std::size_t a = 0; a < L; ++a)
  {
    t[a * L + a] = 0.;
    if(forbid_opposite && (a ^ 1) < L)
      t[a * L + (a ^ 1)] = INF;
  }
  return t;
}

// metric table: truncated linear |a-b| (capped at 2), forbidden opposites optional (the result stays metric
// because +inf terms keep the triangle inequality)
std::vector<double> truncated_linear_table(std::size_t L, bool forbid_opposite)
{
  std::vector<double> t(L * L, 0.);
  for(std::size_t a = 0; a < L; ++a)
    for(std::size_t b = 0; b < L; ++b)
    {
      double d = std::abs(double(a) - double(b));
      t[a * L + b] = (a == b) ? 0. : 1. + std::min(d, 2.) * 0.5;
      if(forbid_opposite && (a ^ 1) == b)
        t[a * L + b] = INF;
    }
  return t;
}

struct Random_problem
{
  std::size_t n, L;
  std::vector<std::array<std::size_t, 2> > pairs;
};

// random connected-ish graph: a path plus random extra edges
std::vector<std::array<std::size_t, 2> > random_pairs(std::size_t n, std::size_t extra, std::mt19937& rng)
{
  std::vector<std::array<std::size_t, 2> > pairs;
  std::set<std::pair<std::size_t, std::size_t> > seen;
  for(std::size_t i = 1; i < n; ++i)
  {
    std::size_t j = std::uniform_int_distribution<std::size_t>(0, i - 1)(rng);
    pairs.push_back({{j, i}});
    seen.insert({std::min(i, j), std::max(i, j)});
  }
  for(std::size_t k = 0; k < extra && n > 2; ++k)
  {
    std::size_t a = std::uniform_int_distribution<std::size_t>(0, n - 1)(rng);
    std::size_t b = std::uniform_int_distribution<std::size_t>(0, n - 1)(rng);
    if(a == b || seen.count({std::min(a, b), std::max(a, b)}))
      continue;
    seen.insert({std::min(a, b), std::max(a, b)});
    pairs.push_back({{a, b}});
  }
  return pairs;
}

// random energy with one metric table (Potts or truncated linear), optional forbidden opposites and some
// forbidden unary labels
Multilabel_energy random_energy(std::size_t n, std::size_t L, std::size_t extra, bool forbid_opposite,
                                bool truncated, double forbidden_unary_rate, std::mt19937& rng,
                                std::vector<std::array<std::size_t, 2> >* pairs_out = nullptr)
{
  Multilabel_energy e(n, L);
  std::uniform_real_distribution<double> u(0., 1.);
  for(std::size_t p = 0; p < n; ++p)
    for(std::size_t l = 0; l < L; ++l)
      e.set_unary(p, l, (l != 0 && u(rng) < forbidden_unary_rate) ? INF : u(rng));
  const std::size_t t = e.add_pair_table(truncated ? truncated_linear_table(L, forbid_opposite)
                                                   : potts_table(L, forbid_opposite));
  std::vector<std::array<std::size_t, 2> > pairs = random_pairs(n, extra, rng);
  for(const auto& pq : pairs)
    e.add_pair(pq[0], pq[1], 0.02 + 0.15 * u(rng), t);
  if(pairs_out)
    *pairs_out = pairs;
  return e;
}

// minimum over all 2^n expansion moves of alpha from `labels`
double best_expansion_move(const Multilabel_energy& e, const std::vector<std::size_t>& labels, std::size_t alpha)
{
  const std::size_t n = labels.size();
  double best = INF;
  std::vector<std::size_t> x(n);
  for(std::uint64_t mask = 0; mask < (std::uint64_t(1) << n); ++mask)
  {
    for(std::size_t p = 0; p < n; ++p)
      x[p] = ((mask >> p) & 1) ? alpha : labels[p];
    best = std::min(best, e.energy(x));
  }
  return best;
}

double brute_force_optimum(const Multilabel_energy& e)
{
  const std::size_t n = e.number_of_nodes(), L = e.number_of_labels();
  std::vector<std::size_t> x(n, 0);
  double best = INF;
  while(true)
  {
    best = std::min(best, e.energy(x));
    std::size_t k = 0;
    while(k < n && ++x[k] == L)
      x[k++] = 0;
    if(k == n)
      break;
  }
  return best;
}

bool has_forbidden(const Multilabel_energy& e, const std::vector<std::size_t>& labels)
{
  return !std::isfinite(e.energy(labels));
}

using Polycube_test::Dual_mesh;
using Polycube_test::fidelity;
using Polycube_test::read_dual_mesh;

// CGAL's Potts solver on the same problem (unary from `e`, Potts weights)
double cgal_potts(const Multilabel_energy& e, const std::vector<std::array<std::size_t, 2> >& pairs,
                  const std::vector<double>& weights, std::vector<std::size_t>& labels)
{
  const std::size_t n = e.number_of_nodes(), L = e.number_of_labels();
  std::vector<std::pair<std::size_t, std::size_t> > edges;
  for(const auto& pq : pairs)
    edges.emplace_back(pq[0], pq[1]);
  std::vector<std::vector<double> > cost(L, std::vector<double>(n));
  for(std::size_t l = 0; l < L; ++l)
    for(std::size_t p = 0; p < n; ++p)
      cost[l][p] = e.unary(p, l);
  return CGAL::alpha_expansion_graphcut(edges, weights, cost, labels,
                                        CGAL::Alpha_expansion_boost_adjacency_list_tag());
}

} // namespace

// ------------------------------------------------------------------------------------------------
TEST(Multilabel_energy, StoresAndEvaluates)
{
  Multilabel_energy e(3, 2);
  EXPECT_EQ(e.number_of_nodes(), 3u);
  EXPECT_EQ(e.number_of_labels(), 2u);
  EXPECT_EQ(e.number_of_pairs(), 0u);
  EXPECT_EQ(e.unary(1, 1), 0.);
  e.set_unary(0, 1, 2.5);
  e.set_unary(2, 0, INF);
  std::size_t t = e.add_pair_table({0., 1., INF, 0.});
  std::size_t a = e.add_pair(0, 1, 2., t);
  std::size_t b = e.add_pair(1, 2, 0., t);
  EXPECT_EQ(a, 0u);
  EXPECT_EQ(b, 1u);
  EXPECT_EQ(e.number_of_pairs(), 2u);
  EXPECT_EQ(e.pair_cost(a, 0, 1), 2.);
  EXPECT_EQ(e.pair_cost(a, 1, 0), INF);
  EXPECT_EQ(e.pair_cost(b, 1, 0), INF); // +inf stays +inf with weight 0
  EXPECT_EQ(e.pair_cost(b, 0, 1), 0.);
  EXPECT_EQ(e.energy({1, 1, 1}), 2.5);
  EXPECT_EQ(e.energy({0, 1, 1}), 2.);
  EXPECT_EQ(e.energy({0, 0, 0}), INF);
  e.set_pair_weight(a, 3.);
  EXPECT_EQ(e.energy({0, 1, 1}), 3.);
}

TEST(Multilabel_energy, PreconditionsThrow)
{
  Multilabel_energy e(3, 2);
  EXPECT_THROW(e.add_pair_table({0., 1., 1.}), CGAL::Precondition_exception);
  std::size_t t = e.add_pair_table({0., 1., 1., 0.});
  EXPECT_THROW(e.add_pair(1, 1, 1., t), CGAL::Precondition_exception);
  EXPECT_THROW(e.add_pair(0, 3, 1., t), CGAL::Precondition_exception);
  EXPECT_THROW(e.add_pair(0, 1, -1., t), CGAL::Precondition_exception);
  EXPECT_THROW(e.set_unary(0, 2, 1.), CGAL::Precondition_exception);
  EXPECT_THROW(e.set_unary(0, 0, std::nan("")), CGAL::Precondition_exception);
  Alpha_expansion ae(e);
  std::vector<std::size_t> bad_size(2, 0), bad_label{0, 2, 0};
  EXPECT_THROW(ae.solve(bad_size), CGAL::Precondition_exception);
  EXPECT_THROW(ae.solve(bad_label), CGAL::Precondition_exception);
  std::vector<std::size_t> labels(3, 0);
  EXPECT_THROW(ae.solve(labels, std::vector<std::size_t>{0, 0}), CGAL::Precondition_exception);
  e.add_pair(0, 1, 1., t);
  EXPECT_THROW(ae.solve(labels), CGAL::Precondition_exception); // pairs changed after construction
}

// Each move: constant + max flow == direct evaluation of the proposed labeling; energy never increases;
// forbidden labels/pairs never appear.
TEST(Alpha_expansion, MoveEnergyEqualsDirectEvaluation)
{
  std::mt19937 rng(12345);
  std::size_t checked = 0;
  for(int trial = 0; trial < 60; ++trial)
  {
    const std::size_t n = 20 + trial * 3, L = (trial % 3 == 0) ? 4 : 6;
    Multilabel_energy e = random_energy(n, L, 2 * n, true, trial % 2 == 1, 0.1, rng);
    Alpha_expansion ae(e);
    double last = INF;
    bool ok = true;
    ae.set_move_callback([&](const Alpha_expansion_move_info& info) {
      const double direct = e.energy(*info.labels);
      if(!near_rel(info.constant + info.flow, direct, 1e-9) || !near_rel(info.energy_after, direct, 1e-9))
        ok = false;
      if(info.energy_before > last + 1e-12)
        ok = false;
      last = info.energy_before;
      ++checked;
    });
    std::vector<std::size_t> labels(n, 0);
    Alpha_expansion_result r = ae.solve(labels);
    ASSERT_TRUE(r.is_success()) << r.message;
    EXPECT_EQ(r.status, Alpha_expansion_status::CONVERGED);
    EXPECT_TRUE(ok) << "trial " << trial;
    EXPECT_LE(r.energy, last + 1e-9 * std::max(1., std::abs(last)));
    EXPECT_TRUE(near_rel(r.energy, e.energy(labels)));
    EXPECT_FALSE(has_forbidden(e, labels));
    EXPECT_GT(r.accepted_moves, 0u);
  }
  EXPECT_GT(checked, 500u);
}

// L = 2, submodular: from the constant start 0, the single 1-expansion is the exact binary problem.
TEST(Alpha_expansion, BinarySubmodularReachesBruteForceOptimum)
{
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1., 1.);
  for(int trial = 0; trial < 200; ++trial)
  {
    const std::size_t n = 2 + trial % 11; // up to 12
    Multilabel_energy e(n, 2);
    for(std::size_t p = 0; p < n; ++p)
      for(std::size_t l = 0; l < 2; ++l)
        e.set_unary(p, l, u(rng));
    for(const auto& pq : random_pairs(n, n, rng))
    {
      // random submodular table: V01 + V10 >= V00 + V11, entries >= 0, some +inf
      double v00 = 0.5 * (u(rng) + 1.), v11 = 0.5 * (u(rng) + 1.);
      double v01 = 0.5 * (u(rng) + 1.), v10 = v00 + v11 - v01 + 0.5 * (u(rng) + 1.);
      if(v10 < 0.)
        v10 = 0., v01 = std::max(v01, v00 + v11);
      if(trial % 4 == 0 && u(rng) > 0.6)
        v10 = INF;
      std::size_t t = e.add_pair_table({v00, v01, v10, v11});
      e.add_pair(pq[0], pq[1], 0.5 * (u(rng) + 1.), t);
    }
    Alpha_expansion ae(e);
    std::vector<std::size_t> labels(n, 0);
    if(!std::isfinite(e.energy(labels)))
      continue;
    Alpha_expansion_result r = ae.solve(labels);
    ASSERT_EQ(r.status, Alpha_expansion_status::CONVERGED) << r.message;
    const double opt = brute_force_optimum(e);
    EXPECT_TRUE(near_rel(r.energy, opt, 1e-9)) << "trial " << trial << ": " << r.energy << " vs " << opt;
    EXPECT_TRUE(near_rel(e.energy(labels), opt, 1e-9));
  }
}

// Multi-label results are expansion-local optima (brute force over all 2^n moves of every label).
TEST(Alpha_expansion, ResultIsExpansionLocalOptimum)
{
  std::mt19937 rng(99);
  for(int trial = 0; trial < 60; ++trial)
  {
    const std::size_t n = 6 + trial % 5, L = (trial % 2) ? 6 : 4;
    Multilabel_energy e = random_energy(n, L, n, trial % 3 != 0, trial % 2 == 0, 0.15, rng);
    Alpha_expansion ae(e);
    std::vector<std::size_t> labels(n, 0);
    std::vector<std::size_t> start = labels;
    Alpha_expansion_result r = ae.solve(labels);
    ASSERT_TRUE(r.is_success()) << r.message;
    EXPECT_FALSE(has_forbidden(e, labels));
    EXPECT_LE(r.energy, e.energy(start) + 1e-12);
    for(std::size_t alpha = 0; alpha < L; ++alpha)
    {
      const double best = best_expansion_move(e, labels, alpha);
      EXPECT_GE(best, r.energy - 1e-9 * std::max(1., r.energy)) << "trial " << trial << " alpha " << alpha;
    }
  }
}

// A label that only touches its opposite cannot appear in one move; several cycles fix that. Large random
// PolyCut-like problems: forbidden pairs never appear from a feasible start.
TEST(Alpha_expansion, ForbiddenPairsNeverAppearFromFeasibleStart)
{
  std::mt19937 rng(2024);
  for(int trial = 0; trial < 20; ++trial)
  {
    const std::size_t n = 500;
    Multilabel_energy e = random_energy(n, 6, 3 * n, true, trial % 2 == 0, 0.2, rng);
    Alpha_expansion ae(e);
    std::size_t moves_seen = 0;
    bool feasible_all_along = true;
    ae.set_move_callback([&](const Alpha_expansion_move_info& info) {
      ++moves_seen;
      if(!std::isfinite(e.energy(*info.labels)))
        feasible_all_along = false;
    });
    std::vector<std::size_t> labels(n, 0);
    Alpha_expansion_result r = ae.solve(labels);
    ASSERT_TRUE(r.is_success()) << r.message;
    EXPECT_TRUE(feasible_all_along);
    EXPECT_FALSE(has_forbidden(e, labels));
    EXPECT_EQ(moves_seen, r.moves);
  }
}

TEST(Alpha_expansion, Deterministic)
{
  std::mt19937 rng(5);
  Multilabel_energy e = random_energy(2000, 6, 4000, true, false, 0.1, rng);
  std::vector<std::size_t> a(2000, 0), b(2000, 0), c(2000, 0);
  Alpha_expansion ae1(e), ae2(e);
  Alpha_expansion_result r1 = ae1.solve(a), r2 = ae2.solve(b), r3 = ae1.solve(c);
  EXPECT_EQ(a, b);
  EXPECT_EQ(a, c);
  EXPECT_EQ(r1.energy, r2.energy);
  EXPECT_EQ(r1.energy, r3.energy);
  EXPECT_EQ(r1.moves, r2.moves);
  EXPECT_EQ(r1.cycles, r3.cycles);
}

// Active subsets: inactive nodes unchanged; same result as a full solve of the reduced problem in which the
// fixed neighbours are folded into unary terms; the reported energy is the active part.
TEST(Alpha_expansion, ActiveSubset)
{
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(0., 1.);
  for(int trial = 0; trial < 20; ++trial)
  {
    const std::size_t n = 300, L = 6;
    std::vector<std::array<std::size_t, 2> > pairs;
    Multilabel_energy e = random_energy(n, L, 2 * n, true, trial % 2 == 1, 0.05, rng, &pairs);
    Alpha_expansion ae(e);
    std::vector<std::size_t> labels(n, 0);
    ASSERT_TRUE(ae.solve(labels).is_success());
    // perturb the unary costs of a window and re-solve on it
    std::vector<std::size_t> active;
    std::vector<char> is_active(n, 0);
    for(std::size_t p = 0; p < n; ++p)
      if(u(rng) < 0.2)
      {
        active.push_back(p);
        is_active[p] = 1;
        for(std::size_t l = 0; l < L; ++l)
          if(std::isfinite(e.unary(p, l)))
            e.set_unary(p, l, u(rng));
      }
    std::reverse(active.begin(), active.end()); // any order
    const std::vector<std::size_t> before = labels;
    Alpha_expansion_result r = ae.solve(labels, active);
    ASSERT_TRUE(r.is_success()) << r.message;
    for(std::size_t p = 0; p < n; ++p)
    {
      if(!is_active[p])
      {
        EXPECT_EQ(labels[p], before[p]);
      }
    }
    EXPECT_FALSE(has_forbidden(e, labels));
    // active part of the energy
    double fixed_part = 0.;
    for(std::size_t i = 0; i < pairs.size(); ++i)
      if(!is_active[pairs[i][0]] && !is_active[pairs[i][1]])
        fixed_part += e.pair_cost(i, labels[pairs[i][0]], labels[pairs[i][1]]);
    for(std::size_t p = 0; p < n; ++p)
      if(!is_active[p])
        fixed_part += e.unary(p, labels[p]);
    EXPECT_TRUE(near_rel(r.energy + fixed_part, e.energy(labels), 1e-9));
    EXPECT_LE(e.energy(labels), e.energy(before) + 1e-9);

    // reduced problem over the active nodes (in `active` order)
    std::vector<std::size_t> local(n, std::size_t(-1));
    for(std::size_t i = 0; i < active.size(); ++i)
      local[active[i]] = i;
    Multilabel_energy red(active.size(), L);
    for(std::size_t i = 0; i < active.size(); ++i)
      for(std::size_t l = 0; l < L; ++l)
        red.set_unary(i, l, e.unary(active[i], l));
    std::size_t t = red.add_pair_table(std::vector<double>(e.pair_table(0), e.pair_table(0) + L * L));
    for(std::size_t i = 0; i < pairs.size(); ++i)
    {
      std::size_t p = pairs[i][0], q = pairs[i][1];
      if(is_active[p] && is_active[q])
        red.add_pair(local[p], local[q], e.pair_weight(i), t);
      else if(is_active[p] != is_active[q])
      {
        std::size_t a = is_active[p] ? p : q;
        for(std::size_t l = 0; l < L; ++l)
        {
          double c = is_active[p] ? e.pair_cost(i, l, before[q]) : e.pair_cost(i, before[p], l);
          red.set_unary(local[a], l, red.unary(local[a], l) + c);
        }
      }
    }
    std::vector<std::size_t> red_labels(active.size());
    for(std::size_t i = 0; i < active.size(); ++i)
      red_labels[i] = before[active[i]];
    Alpha_expansion ar(red);
    Alpha_expansion_result rr = ar.solve(red_labels);
    ASSERT_TRUE(rr.is_success());
    EXPECT_TRUE(near_rel(rr.energy, r.energy, 1e-9)) << rr.energy << " vs " << r.energy;
    std::size_t diff = 0;
    for(std::size_t i = 0; i < active.size(); ++i)
      diff += (red_labels[i] != labels[active[i]]);
    EXPECT_EQ(diff, 0u);
  }
}

TEST(Alpha_expansion, ActiveSubsetOfAllNodesEqualsFullSolve)
{
  std::mt19937 rng(77);
  Multilabel_energy e = random_energy(400, 6, 800, true, true, 0.1, rng);
  Alpha_expansion ae(e);
  std::vector<std::size_t> a(400, 0), b(400, 0), all(400);
  for(std::size_t i = 0; i < 400; ++i)
    all[i] = i;
  Alpha_expansion_result r1 = ae.solve(a), r2 = ae.solve(b, all);
  EXPECT_EQ(a, b);
  EXPECT_TRUE(near_rel(r1.energy, r2.energy, 1e-12));
  EXPECT_TRUE(near_rel(r1.energy, e.energy(a), 1e-12));
  // empty active set: nothing changes
  std::vector<std::size_t> c = a;
  Alpha_expansion_result r3 = ae.solve(c, std::vector<std::size_t>());
  EXPECT_EQ(r3.status, Alpha_expansion_status::CONVERGED);
  EXPECT_EQ(c, a);
  EXPECT_EQ(r3.energy, 0.);
}

TEST(Alpha_expansion, InfeasibleStart)
{
  // chain 0-1-2 with opposite labels forbidden; start +X -X +X is infeasible
  Multilabel_energy e(3, 6);
  std::size_t t = e.add_pair_table(potts_table(6, true));
  e.add_pair(0, 1, 1., t);
  e.add_pair(1, 2, 1., t);
  for(std::size_t l = 0; l < 6; ++l)
  {
    e.set_unary(0, l, l == 0 ? 0. : 1.);
    e.set_unary(1, l, l == 1 ? 0. : 1.);
    e.set_unary(2, l, l == 0 ? 0. : 1.);
  }
  Alpha_expansion ae(e);
  std::vector<std::size_t> labels{0, 1, 0};
  Alpha_expansion_options no_repair;
  no_repair.find_feasible_start = false;
  Alpha_expansion_result r = ae.solve(labels, no_repair);
  EXPECT_EQ(r.status, Alpha_expansion_status::INFEASIBLE_START);
  EXPECT_FALSE(r.is_success());
  EXPECT_EQ(labels, (std::vector<std::size_t>{0, 1, 0}));
  r = ae.solve(labels);
  EXPECT_TRUE(r.is_success()) << r.message;
  EXPECT_TRUE(std::isfinite(e.energy(labels)));
  EXPECT_TRUE(near_rel(r.energy, 1.)); // all +X: node 1 pays 1 (better than any split, which costs >= 2)

  // no constant labeling is feasible: node p forbids label p for every label
  Multilabel_energy f(6, 6);
  for(std::size_t p = 0; p < 6; ++p)
    f.set_unary(p, p, INF);
  Alpha_expansion af(f);
  std::vector<std::size_t> lf{0, 0, 0, 0, 0, 0};
  r = af.solve(lf);
  EXPECT_EQ(r.status, Alpha_expansion_status::INFEASIBLE_START);
  EXPECT_EQ(lf, (std::vector<std::size_t>(6, 0)));
  EXPECT_FALSE(r.message.empty());
}

TEST(Alpha_expansion, NonSubmodularMoveIsReported)
{
  // non-metric table: V(0,2) = 10 > V(0,1) + V(1,2) = 2
  Multilabel_energy e(2, 3);
  std::size_t t = e.add_pair_table({0., 1., 10., 1., 0., 1., 10., 1., 0.});
  e.add_pair(0, 1, 1., t);
  e.set_unary(0, 2, 100.);
  e.set_unary(1, 0, 100.);
  Alpha_expansion ae(e);
  std::vector<std::size_t> labels{0, 2};
  Alpha_expansion_result r = ae.solve(labels);
  EXPECT_EQ(r.status, Alpha_expansion_status::NON_SUBMODULAR_MOVE);
  EXPECT_FALSE(r.is_success());
  EXPECT_NE(r.message.find("non-submodular"), std::string::npos) << r.message;
  EXPECT_EQ(labels, (std::vector<std::size_t>{0, 2}));
  EXPECT_TRUE(near_rel(r.energy, 10.));

  // control: the metric version of the table is solved
  Multilabel_energy m(2, 3);
  std::size_t tm = m.add_pair_table({0., 1., 2., 1., 0., 1., 2., 1., 0.});
  m.add_pair(0, 1, 1., tm);
  m.set_unary(0, 2, 100.);
  m.set_unary(1, 0, 100.);
  Alpha_expansion am(m);
  std::vector<std::size_t> lm{0, 2};
  r = am.solve(lm);
  EXPECT_EQ(r.status, Alpha_expansion_status::CONVERGED);
  EXPECT_TRUE(near_rel(r.energy, 0.));
  EXPECT_EQ(lm, (std::vector<std::size_t>{1, 1}));
}

TEST(Alpha_expansion, MaxCyclesReached)
{
  std::mt19937 rng(3);
  Multilabel_energy e = random_energy(200, 6, 400, true, false, 0., rng);
  Alpha_expansion ae(e);
  std::vector<std::size_t> labels(200, 0);
  Alpha_expansion_options o;
  o.max_cycles = 1;
  Alpha_expansion_result r = ae.solve(labels, o);
  EXPECT_EQ(r.cycles, 1u);
  EXPECT_EQ(r.status, Alpha_expansion_status::MAX_CYCLES_REACHED);
  EXPECT_TRUE(r.is_success());
  EXPECT_LE(r.moves, 6u);
}

// Potts: same energy as CGAL::alpha_expansion_graphcut (Boost adjacency-list backend)
TEST(Alpha_expansion, PottsMatchesCGALOnRandomGraphs)
{
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0., 1.);
  for(int trial = 0; trial < 30; ++trial)
  {
    const std::size_t n = 50 + 10 * trial, L = 3 + trial % 4;
    Multilabel_energy e(n, L);
    for(std::size_t p = 0; p < n; ++p)
      for(std::size_t l = 0; l < L; ++l)
        e.set_unary(p, l, u(rng));
    const std::size_t t = e.add_pair_table(potts_table(L, false));
    std::vector<std::array<std::size_t, 2> > pairs = random_pairs(n, 2 * n, rng);
    std::vector<double> w;
    for(const auto& pq : pairs)
    {
      w.push_back(0.4 * u(rng));
      e.add_pair(pq[0], pq[1], w.back(), t);
    }
    std::vector<std::size_t> ours(n, 0), theirs(n, 0);
    Alpha_expansion ae(e);
    Alpha_expansion_result r = ae.solve(ours);
    ASSERT_EQ(r.status, Alpha_expansion_status::CONVERGED);
    cgal_potts(e, pairs, w, theirs);
    EXPECT_TRUE(near_rel(e.energy(ours), e.energy(theirs), 1e-9))
        << "trial " << trial << ": " << e.energy(ours) << " vs CGAL " << e.energy(theirs);
  }
}

TEST(Alpha_expansion, PottsMatchesCGALOnBunnyDual)
{
  const std::string file = std::string(POLYCUBE_SHARED_DIR) + "/data/meshes/bunny.off";
  Dual_mesh dm;
  if(!std::ifstream(file))
    GTEST_SKIP() << "mesh not found: " << file;
  ASSERT_TRUE(read_dual_mesh(file, dm)) << "cannot read " << file;
  const std::size_t n = dm.normals.size(), L = 6;
  ASSERT_GT(n, 20000u);
  Multilabel_energy e(n, L);
  for(std::size_t f = 0; f < n; ++f)
    for(std::size_t l = 0; l < L; ++l)
      e.set_unary(f, l, fidelity(dm.normals[f], l));
  const std::size_t t = e.add_pair_table(potts_table(L, false));
  std::vector<double> w;
  for(std::size_t i = 0; i < dm.edge_pairs.size(); ++i)
  {
    const double x = (dm.edge_dot[i] - 1.) / 0.25;
    w.push_back(3. * std::exp(-0.5 * x * x));
    e.add_pair(dm.edge_pairs[i][0], dm.edge_pairs[i][1], w.back(), t);
  }
  std::vector<std::size_t> ours(n, 0), theirs(n, 0);
  Alpha_expansion ae(e);
  Alpha_expansion_result r = ae.solve(ours);
  ASSERT_EQ(r.status, Alpha_expansion_status::CONVERGED);
  const double theirs_flow = cgal_potts(e, dm.edge_pairs, w, theirs);
  EXPECT_TRUE(near_rel(e.energy(ours), e.energy(theirs), 1e-9))
      << e.energy(ours) << " vs CGAL " << e.energy(theirs);
  EXPECT_TRUE(near_rel(theirs_flow, e.energy(theirs), 1e-9));
  EXPECT_TRUE(near_rel(r.energy, e.energy(ours), 1e-12));
}

// PolyCut-style energy on the bunny: opposite labels forbidden on edge- and vertex-adjacent faces.
TEST(Alpha_expansion, PolyCutEnergyOnBunnyIsFeasibleAndMoveExact)
{
  const std::string file = std::string(POLYCUBE_SHARED_DIR) + "/data/meshes/bunny.off";
  Dual_mesh dm;
  if(!std::ifstream(file))
    GTEST_SKIP() << "mesh not found: " << file;
  ASSERT_TRUE(read_dual_mesh(file, dm));
  const std::size_t n = dm.normals.size(), L = 6;
  Multilabel_energy e(n, L);
  for(std::size_t f = 0; f < n; ++f)
    for(std::size_t l = 0; l < L; ++l)
      e.set_unary(f, l, fidelity(dm.normals[f], l));
  const std::size_t te = e.add_pair_table(potts_table(L, true));
  std::vector<double> only_forbidden(L * L, 0.);
  for(std::size_t a = 0; a < L; ++a)
    only_forbidden[a * L + (a ^ 1)] = INF;
  const std::size_t tv = e.add_pair_table(only_forbidden);
  for(std::size_t i = 0; i < dm.edge_pairs.size(); ++i)
  {
    const double x = (dm.edge_dot[i] - 1.) / 0.25;
    e.add_pair(dm.edge_pairs[i][0], dm.edge_pairs[i][1], 3. * std::exp(-0.5 * x * x), te);
  }
  for(const auto& pq : dm.vertex_pairs)
    e.add_pair(pq[0], pq[1], 1., tv);
  Alpha_expansion ae(e);
  bool exact = true;
  ae.set_move_callback([&](const Alpha_expansion_move_info& info) {
    if(!near_rel(info.energy_after, e.energy(*info.labels), 1e-9))
    {
      exact = false;
      std::cout << "alpha " << info.alpha << " predicted " << info.energy_after << " direct "
                << e.energy(*info.labels) << " H " << ae.hard_cost() << std::endl;
    }
  });
  std::vector<std::size_t> labels(n, 0);
  Alpha_expansion_result r = ae.solve(labels);
  ASSERT_EQ(r.status, Alpha_expansion_status::CONVERGED) << r.message;
  EXPECT_TRUE(exact);
  EXPECT_TRUE(std::isfinite(e.energy(labels)));
  std::set<std::size_t> used(labels.begin(), labels.end());
  EXPECT_EQ(used.size(), 6u); // a closed surface uses all six directions
}

// ------------------------------------------------------------------------------------------------
// The max flow of the expansion moves (internal::Bk_max_flow) against boost::boykov_kolmogorov_max_flow.

namespace {

struct Flow_problem
{
  std::size_t n = 0;
  std::vector<double> cs, ct;                          // source -> v, v -> sink
  std::vector<std::array<std::size_t, 2> > edges;
  std::vector<std::array<double, 2> > caps;            // u -> v, v -> u
};

Flow_problem random_flow_problem(std::mt19937& rng, bool integral, double sink_rate)
{
  Flow_problem fp;
  fp.n = 1 + rng() % 40;
  std::uniform_real_distribution<double> u(0., 1.);
  auto cap = [&](double zero_rate) {
    if(u(rng) < zero_rate)
      return 0.;
    return integral ? double(1 + rng() % 12) : 10. * u(rng);
  };
  for(std::size_t v = 0; v < fp.n; ++v)
  {
    fp.cs.push_back(cap(0.4));
    fp.ct.push_back(u(rng) < sink_rate ? cap(0.) : 0.);
  }
  const std::size_t m = rng() % (4 * fp.n + 1);
  for(std::size_t k = 0; k < m && fp.n > 1; ++k)
  {
    std::size_t a = rng() % fp.n, b = rng() % fp.n;
    if(a == b)
      continue;
    fp.edges.push_back({{a, b}});
    fp.caps.push_back({{cap(0.3), cap(0.5)}});
  }
  return fp;
}

// boost BK on an adjacency list with explicit terminals; returns the flow, `source_side` = black vertices
double boost_max_flow(const Flow_problem& fp, std::vector<bool>& source_side)
{
  typedef boost::adjacency_list_traits<boost::vecS, boost::vecS, boost::directedS> Traits;
  typedef boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS,
                                boost::property<boost::vertex_index_t, long,
                                boost::property<boost::vertex_color_t, boost::default_color_type,
                                boost::property<boost::vertex_distance_t, long,
                                boost::property<boost::vertex_predecessor_t, Traits::edge_descriptor> > > >,
                                boost::property<boost::edge_capacity_t, double,
                                boost::property<boost::edge_residual_capacity_t, double,
                                boost::property<boost::edge_reverse_t, Traits::edge_descriptor> > > > Graph;
  Graph g(fp.n + 2);
  auto cap = get(boost::edge_capacity, g);
  auto rev = get(boost::edge_reverse, g);
  auto add = [&](std::size_t a, std::size_t b, double c_ab, double c_ba) {
    auto e = boost::add_edge(a, b, g).first, er = boost::add_edge(b, a, g).first;
    cap[e] = c_ab;
    cap[er] = c_ba;
    rev[e] = er;
    rev[er] = e;
  };
  const std::size_t s = fp.n, t = fp.n + 1;
  for(std::size_t v = 0; v < fp.n; ++v)
  {
    add(s, v, fp.cs[v], 0.);
    add(v, t, fp.ct[v], 0.);
  }
  for(std::size_t k = 0; k < fp.edges.size(); ++k)
    add(fp.edges[k][0], fp.edges[k][1], fp.caps[k][0], fp.caps[k][1]);
  const double flow = boost::boykov_kolmogorov_max_flow(g, s, t);
  auto color = get(boost::vertex_color, g);
  source_side.assign(fp.n, false);
  for(std::size_t v = 0; v < fp.n; ++v)
    source_side[v] = (get(color, v) == boost::black_color);
  return flow;
}

// solves fp with ours; checks that the result is a valid (pre)flow of that value into the sink, that the
// cut's capacity equals it and that the source side is the set reachable in the residual graph from the
// source (and from the nodes with excess)
double checked_max_flow(CGAL::Polycube::internal::Bk_max_flow& mf, const Flow_problem& fp,
                        std::vector<bool>& source_side, double tol)
{
  typedef CGAL::Polycube::internal::Bk_max_flow::Index Index;
  mf.reset(static_cast<Index>(fp.n));
  double constant = 0.;
  for(std::size_t v = 0; v < fp.n; ++v)
  {
    mf.add_terminal(static_cast<Index>(v), fp.cs[v], fp.ct[v]);
    constant += std::min(fp.cs[v], fp.ct[v]);
  }
  for(std::size_t k = 0; k < fp.edges.size(); ++k)
    mf.add_edge(static_cast<Index>(fp.edges[k][0]), static_cast<Index>(fp.edges[k][1]), fp.caps[k][0], fp.caps[k][1]);
  const double flow = constant + mf.max_flow();
  source_side.assign(fp.n, false);
  for(std::size_t v = 0; v < fp.n; ++v)
    source_side[v] = mf.is_source_side(static_cast<Index>(v));
  // flow feasibility and conservation: residual terminal tr = (cs - ct) - (net flow leaving v by its arcs)
  std::vector<double> out(fp.n, 0.);
  for(std::size_t k = 0; k < fp.edges.size(); ++k)
  {
    const double f = mf.edge_flow(k);
    EXPECT_LE(f, fp.caps[k][0] + tol);
    EXPECT_GE(f, -fp.caps[k][1] - tol);
    out[fp.edges[k][0]] += f;
    out[fp.edges[k][1]] -= f;
  }
  double into_sink = 0.;
  for(std::size_t v = 0; v < fp.n; ++v)
  {
    const double tr = mf.residual_terminal(static_cast<Index>(v));
    // conservation: the residual terminal capacity is (cs - ct) minus the net flow leaving v by its arcs
    EXPECT_NEAR(tr, fp.cs[v] - fp.ct[v] - out[v], tol) << "conservation at " << v;
    // the result may be a maximum preflow: the excess left at a node (more flow in than ct takes) stays in
    // its residual source capacity, and only nodes of the source side have some; or, after the backward
    // push-relabel, a maximum "reverse preflow": a deficit (more flow out than cs brings) stays in the
    // residual sink capacity, and only nodes of the sink side have some
    if(std::max(tr, 0.) > fp.cs[v] + tol)
    {
      EXPECT_TRUE(mf.is_source_side(static_cast<Index>(v))) << "excess on the sink side at " << v;
    }
    if(std::max(-tr, 0.) > fp.ct[v] + tol)
    {
      EXPECT_FALSE(mf.is_source_side(static_cast<Index>(v))) << "deficit on the source side at " << v;
    }
    // sink flow of v: ct - (residual sink capacity), with the constant min(cs, ct) routed s -> v -> t; a
    // deficit counts negatively (the flow it sent on did not come from the source)
    into_sink += fp.ct[v] - std::max(-tr, 0.);
  }
  EXPECT_NEAR(into_sink, flow, tol);
  // capacity of the cut (source side = S)
  double cut = 0.;
  for(std::size_t v = 0; v < fp.n; ++v)
    cut += source_side[v] ? fp.ct[v] : fp.cs[v];
  for(std::size_t k = 0; k < fp.edges.size(); ++k)
  {
    const std::size_t a = fp.edges[k][0], b = fp.edges[k][1];
    if(source_side[a] && !source_side[b])
      cut += fp.caps[k][0];
    if(source_side[b] && !source_side[a])
      cut += fp.caps[k][1];
  }
  EXPECT_NEAR(cut, flow, tol);
  // the source side is what the source reaches in the residual graph
  std::vector<bool> reach(fp.n, false);
  std::vector<std::vector<std::pair<std::size_t, double> > > res(fp.n);
  for(std::size_t k = 0; k < fp.edges.size(); ++k)
  {
    const double f = mf.edge_flow(k);
    res[fp.edges[k][0]].push_back({fp.edges[k][1], fp.caps[k][0] - f});
    res[fp.edges[k][1]].push_back({fp.edges[k][0], fp.caps[k][1] + f});
  }
  std::queue<std::size_t> q;
  for(std::size_t v = 0; v < fp.n; ++v)
    if(mf.residual_terminal(static_cast<Index>(v)) > tol)
    {
      reach[v] = true;
      q.push(v);
    }
  while(!q.empty())
  {
    const std::size_t v = q.front();
    q.pop();
    for(const auto& wr : res[v])
      if(wr.second > tol && !reach[wr.first])
      {
        reach[wr.first] = true;
        q.push(wr.first);
      }
  }
  EXPECT_EQ(reach, source_side);
  return flow;
}

} // namespace

// Integral capacities (every operation exact): same flow as boost BK and the same cut (the source side with
// the fewest nodes), whichever method runs (search trees, push-relabel first, or the fallback after a budget).
TEST(Bk_max_flow, MatchesBoostOnRandomGraphs)
{
  std::mt19937 rng(2024);
  CGAL::Polycube::internal::Bk_max_flow mf; // reused: every problem runs in the same buffers
  for(int it = 0; it < 3000; ++it)
  {
    const double sink_rate = (it % 3 == 0) ? 0.2 : 0.9; // few sinks: trees; many: push-relabel first
    Flow_problem fp = random_flow_problem(rng, true, sink_rate);
    mf.set_work_budget_factor((it % 5 == 0) ? 0 : 16);  // 0: push-relabel after the first augmentation
    std::vector<bool> ours, theirs;
    const double f = checked_max_flow(mf, fp, ours, 0.);
    const double fb = boost_max_flow(fp, theirs);
    ASSERT_EQ(f, fb) << "iteration " << it;
    ASSERT_EQ(ours, theirs) << "iteration " << it;
  }
}

// Real-valued capacities: the flow value equals boost's up to round-off, and the flow is a valid one.
TEST(Bk_max_flow, RealCapacities)
{
  std::mt19937 rng(7);
  CGAL::Polycube::internal::Bk_max_flow mf;
  for(int it = 0; it < 1000; ++it)
  {
    Flow_problem fp = random_flow_problem(rng, false, (it % 2) ? 0.3 : 0.9);
    mf.set_work_budget_factor((it % 4 == 0) ? 0 : 16);
    std::vector<bool> ours, theirs;
    const double f = checked_max_flow(mf, fp, ours, 1e-9);
    const double fb = boost_max_flow(fp, theirs);
    ASSERT_TRUE(near_rel(f, fb, 1e-12)) << "iteration " << it << ": " << f << " vs " << fb;
  }
}

// Zero-weight pairs that only forbid label pairs (as PolyCut's vertex-adjacent faces), numerous enough for
// the solver's node-centred scan of them: every move is exact, the result feasible and expansion-local-optimal.
TEST(Alpha_expansion, ZeroWeightForbiddingPairs)
{
  std::mt19937 rng(99);
  for(int it = 0; it < 40; ++it)
  {
    const std::size_t n = 9 + it % 4, L = 6;
    std::vector<std::array<std::size_t, 2> > pairs;
    Multilabel_energy e = random_energy(n, L, n, true, it % 2 == 1, 0.1, rng, &pairs);
    std::vector<double> only_forbidden(L * L, 0.);
    for(std::size_t a = 0; a < L; ++a)
      only_forbidden[a * L + (a ^ 1)] = INF;
    const std::size_t tv = e.add_pair_table(only_forbidden);
    std::set<std::pair<std::size_t, std::size_t> > seen;
    for(const auto& pq : pairs)
      seen.insert({std::min(pq[0], pq[1]), std::max(pq[0], pq[1])});
    for(std::size_t p = 0; p < n; ++p)
      for(std::size_t q = p + 1; q < n; ++q)
        if(!seen.count({p, q}) && rng() % 4 != 0)
          e.add_pair(p, q, 0., tv);
    Alpha_expansion ae(e);
    bool exact = true;
    ae.set_move_callback([&](const Alpha_expansion_move_info& info) {
      exact = exact && near_rel(info.energy_after, e.energy(*info.labels), 1e-9);
    });
    std::vector<std::size_t> labels(n, 0);
    Alpha_expansion_result r = ae.solve(labels);
    ASSERT_TRUE(r.is_success()) << r.message;
    EXPECT_TRUE(exact);
    ASSERT_FALSE(has_forbidden(e, labels));
    const double en = e.energy(labels);
    for(std::size_t alpha = 0; alpha < L; ++alpha)
      EXPECT_GE(best_expansion_move(e, labels, alpha), en - 1e-9 * std::max(1., std::abs(en))) << "alpha " << alpha;
  }
}

// Zero-weight pairs with asymmetric forbidden entries and a forbidden diagonal entry: exercises the solver's
// fast path for such pairs in both orientations (forbidden B only, C only, B and C = nodes tied, D). Every
// move is exact and the result feasible and expansion-local-optimal (or the move is reported non-submodular).
TEST(Alpha_expansion, ZeroWeightAsymmetricForbiddingPairs)
{
  std::mt19937 rng(1234);
  int solved = 0;
  for(int it = 0; it < 60; ++it)
  {
    const std::size_t n = 9 + it % 4, L = 6;
    std::vector<std::array<std::size_t, 2> > pairs;
    Multilabel_energy e = random_energy(n, L, n, true, it % 2 == 1, 0.1, rng, &pairs);
    std::vector<double> forbid(L * L, 0.);
    for(std::size_t a = 0; a < L; ++a)
      forbid[a * L + (a ^ 1)] = INF;
    forbid[2 * L + 4] = INF;  // p = 2 next to q = 4, not the other way
    forbid[0 * L + 5] = INF;
    if(it % 3 == 0)
      forbid[5 * L + 5] = INF; // D forbidden when expanding 5
    const std::size_t tv = e.add_pair_table(forbid);
    std::set<std::pair<std::size_t, std::size_t> > seen;
    for(const auto& pq : pairs)
      seen.insert({std::min(pq[0], pq[1]), std::max(pq[0], pq[1])});
    for(std::size_t p = 0; p < n; ++p)
      for(std::size_t q = p + 1; q < n; ++q)
        if(!seen.count({p, q}) && rng() % 4 != 0)
        {
          if(rng() % 2)
            e.add_pair(p, q, 0., tv);
          else
            e.add_pair(q, p, 0., tv);
        }
    Alpha_expansion ae(e);
    bool exact = true;
    ae.set_move_callback([&](const Alpha_expansion_move_info& info) {
      exact = exact && near_rel(info.energy_after, e.energy(*info.labels), 1e-9);
    });
    std::vector<std::size_t> labels(n, 0);
    Alpha_expansion_result r = ae.solve(labels);
    if(r.status == Alpha_expansion_status::NON_SUBMODULAR_MOVE)
      continue;
    ASSERT_TRUE(r.is_success()) << r.message;
    ++solved;
    EXPECT_TRUE(exact);
    ASSERT_FALSE(has_forbidden(e, labels));
    const double en = e.energy(labels);
    for(std::size_t alpha = 0; alpha < L; ++alpha)
      EXPECT_GE(best_expansion_move(e, labels, alpha), en - 1e-9 * std::max(1., std::abs(en))) << "alpha " << alpha;
  }
  EXPECT_GE(solved, 20);
}

// Initial flows (flow recycling): whatever initial flow is given, clipped or not, and with or without a
// contraction, the max flow value and the cut are those of a cold start (integral capacities: exact).
TEST(Bk_max_flow, InitialFlowGivesSameFlowAndCut)
{
  typedef CGAL::Polycube::internal::Bk_max_flow::Index Index;
  std::mt19937 rng(31);
  CGAL::Polycube::internal::Bk_max_flow cold, warm;
  int with_flow = 0;
  for(int it = 0; it < 3000; ++it)
  {
    Flow_problem fp = random_flow_problem(rng, true, (it % 3 == 0) ? 0.2 : 0.9);
    const std::size_t budget = (it % 5 == 0) ? 0 : 16;
    cold.set_work_budget_factor(budget);
    warm.set_work_budget_factor(budget);
    // optional contraction: nodes merged at random (node 0..k-1 images)
    const bool contract = fp.n > 2 && it % 4 == 1;
    std::vector<Index> comp(fp.n);
    Index k = static_cast<Index>(fp.n);
    if(contract)
    {
      k = static_cast<Index>(1 + rng() % (fp.n - 1));
      for(std::size_t v = 0; v < fp.n; ++v)
        comp[v] = static_cast<Index>(v < k ? v : rng() % k);
    }
    std::vector<double> f0(fp.edges.size());
    for(double& f : f0)
      f = double(int(rng() % 31) - 15); // often beyond the capacities: clipped
    for(int w = 0; w < 2; ++w)
    {
      CGAL::Polycube::internal::Bk_max_flow& mf = w ? warm : cold;
      mf.reset(static_cast<Index>(fp.n));
      for(std::size_t e = 0; e < fp.edges.size(); ++e)
        mf.add_edge(static_cast<Index>(fp.edges[e][0]), static_cast<Index>(fp.edges[e][1]), fp.caps[e][0],
                    fp.caps[e][1], w ? f0[e] : 0., static_cast<Index>(e));
      std::vector<double> cs(k, 0.), ct(k, 0.);
      for(std::size_t v = 0; v < fp.n; ++v)
      {
        cs[contract ? comp[v] : v] += fp.cs[v];
        ct[contract ? comp[v] : v] += fp.ct[v];
      }
      if(contract)
        mf.contract(comp.data(), k);
      for(Index v = 0; v < k; ++v)
        mf.add_terminal(v, cs[v], ct[v]);
    }
    for(std::size_t e = 0; e < warm.number_of_edges(); ++e)
    {
      ASSERT_EQ(warm.edge_tag(e), cold.edge_tag(e));
      with_flow += (f0[warm.edge_tag(e)] != 0.);
    }
    const double fc = cold.max_flow(), fw = warm.max_flow();
    ASSERT_EQ(fc, fw) << "iteration " << it;
    for(Index v = 0; v < k; ++v)
      ASSERT_EQ(cold.is_source_side(v), warm.is_source_side(v)) << "iteration " << it << " node " << v;
    // the warm result is a valid flow on the edges
    for(std::size_t e = 0; e < warm.number_of_edges(); ++e)
    {
      const std::size_t oe = warm.edge_tag(e);
      EXPECT_LE(warm.edge_flow(e), fp.caps[oe][0]);
      EXPECT_GE(warm.edge_flow(e), -fp.caps[oe][1]);
    }
  }
  EXPECT_GT(with_flow, 1000);
}

// The solver reuses the flows of the previous move with the same label (Alpha_expansion_options::reuse_flows):
// labels, energies and move counts are the same as without, on random problems, on a re-solve after a cost
// change and on the PolyCut energy of a real mesh.
TEST(Alpha_expansion, FlowReuseGivesSameResult)
{
  Alpha_expansion_options cold_options;
  cold_options.reuse_flows = false;
  std::mt19937 rng(77);
  for(int it = 0; it < 30; ++it)
  {
    const std::size_t n = 50 + rng() % 400;
    Multilabel_energy e = random_energy(n, 3 + it % 4, 2 * n, it % 2 == 0, it % 3 == 0, 0.05, rng);
    Alpha_expansion warm(e), cold(e);
    for(int round = 0; round < 2; ++round)
    {
      if(round == 1) // a cost change between solves
        for(std::size_t p = 0; p < n; p += 3)
          e.set_unary(p, 1, 0.5 * e.unary(p, 1));
      std::vector<std::size_t> a(n, 0), b(n, 0);
      const Alpha_expansion_result ra = warm.solve(a), rb = cold.solve(b, cold_options);
      ASSERT_EQ(a, b) << "iteration " << it;
      EXPECT_EQ(ra.energy, rb.energy);
      EXPECT_EQ(ra.moves, rb.moves);
      EXPECT_EQ(ra.accepted_moves, rb.accepted_moves);
    }
  }
  const std::string file = std::string(POLYCUBE_SHARED_DIR) + "/data/meshes/bunny.off";
  Dual_mesh dm;
  if(!std::ifstream(file) || !read_dual_mesh(file, dm))
    GTEST_SKIP() << "mesh not found: " << file;
  const std::size_t n = dm.normals.size(), L = 6;
  Multilabel_energy e(n, L);
  for(std::size_t f = 0; f < n; ++f)
    for(std::size_t l = 0; l < L; ++l)
      e.set_unary(f, l, fidelity(dm.normals[f], l));
  const std::size_t te = e.add_pair_table(potts_table(L, true));
  std::vector<double> only_forbidden(L * L, 0.);
  for(std::size_t a = 0; a < L; ++a)
    only_forbidden[a * L + (a ^ 1)] = INF;
  const std::size_t tv = e.add_pair_table(only_forbidden);
  for(std::size_t i = 0; i < dm.edge_pairs.size(); ++i)
  {
    const double x = (dm.edge_dot[i] - 1.) / 0.25;
    e.add_pair(dm.edge_pairs[i][0], dm.edge_pairs[i][1], 3. * std::exp(-0.5 * x * x), te);
  }
  for(const auto& pq : dm.vertex_pairs)
    e.add_pair(pq[0], pq[1], 0., tv);
  Alpha_expansion ae(e);
  std::vector<std::pair<double, std::size_t> > warm_moves, cold_moves;
  std::vector<std::pair<double, std::size_t> >* record = &warm_moves;
  ae.set_move_callback([&](const Alpha_expansion_move_info& info) {
    record->push_back({info.energy_after, info.changed_nodes});
  });
  std::vector<std::size_t> a(n, 0), b(n, 0);
  const Alpha_expansion_result ra = ae.solve(a);
  record = &cold_moves;
  const Alpha_expansion_result rb = ae.solve(b, cold_options);
  EXPECT_EQ(a, b);
  EXPECT_EQ(ra.energy, rb.energy);
  EXPECT_EQ(warm_moves, cold_moves); // every move: same predicted energy (bit for bit), same changes
}

// Incremental moves (Alpha_expansion_options::incremental_moves): a move built from the terms of the last move with
// the same label, with the pairs of the changed nodes recomputed, is the move built from scratch. On grid energies
// (regions of labels, so that the late moves change few nodes) with weighted pairs, zero-weight forbidding pairs on
// the diagonals (symmetric and asymmetric tables, sometimes a forbidden diagonal entry, so that some labels are
// built from scratch always) and forbidden unaries: every move has the same predicted energy, constant and flow,
// bit for bit, and the same changes, whether it is built incrementally (at any number of changed nodes) or from
// scratch; also with flow recycling off, for a second solve after a cost change, and for a subset of all nodes.
TEST(Alpha_expansion, IncrementalMovesGiveSameMoves)
{
  struct Move
  {
    double energy_after, constant, flow;
    std::size_t changed;
    bool accepted;
    bool operator==(const Move& o) const
    {
      return std::memcmp(&energy_after, &o.energy_after, sizeof(double)) == 0
             && std::memcmp(&constant, &o.constant, sizeof(double)) == 0
             && std::memcmp(&flow, &o.flow, sizeof(double)) == 0 && changed == o.changed && accepted == o.accepted;
    }
  };
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> u(0., 1.);
  int incremental_useful = 0;
  for(int it = 0; it < 24; ++it)
  {
    const std::size_t W = 20 + 7 * (it % 4), Hh = 18 + 5 * (it % 3), n = W * Hh, L = 6;
    Multilabel_energy e(n, L);
    // smooth label preferences: label l is cheap near its random centre
    std::vector<std::array<double, 2> > centre(L);
    for(auto& c : centre)
      c = {u(rng) * double(W), u(rng) * double(Hh)};
    for(std::size_t y = 0; y < Hh; ++y)
      for(std::size_t x = 0; x < W; ++x)
        for(std::size_t l = 0; l < L; ++l)
        {
          const double dx = double(x) - centre[l][0], dy = double(y) - centre[l][1];
          const double c = std::sqrt(dx * dx + dy * dy) / double(W) + 0.3 * u(rng);
          e.set_unary(y * W + x, l, (l != 0 && u(rng) < 0.03) ? INF : c);
        }
    const bool truncated = it % 2 == 1;
    const std::size_t te = e.add_pair_table(truncated ? truncated_linear_table(L, true) : potts_table(L, it % 5 != 4));
    std::vector<double> forbid(L * L, 0.);
    for(std::size_t a = 0; a < L; ++a)
      forbid[a * L + (a ^ 1)] = INF;
    if(it % 3 == 2)
    {
      forbid[2 * L + 4] = INF; // asymmetric
      forbid[0 * L + 5] = INF;
    }
    if(it % 6 == 5)
      forbid[3 * L + 3] = INF; // expanding 3: every zero-weight pair is scanned, built from scratch
    const std::size_t tv = e.add_pair_table(forbid);
    for(std::size_t y = 0; y < Hh; ++y)
      for(std::size_t x = 0; x < W; ++x)
      {
        const std::size_t p = y * W + x;
        if(x + 1 < W)
          e.add_pair(p, p + 1, 0.05 + 0.2 * u(rng), te);
        if(y + 1 < Hh)
          e.add_pair(p, p + W, 0.05 + 0.2 * u(rng), te);
        if(it % 4 != 3) // it % 4 == 3: no zero-weight pairs
        {
          if(x + 1 < W && y + 1 < Hh)
            rng() % 2 ? e.add_pair(p, p + W + 1, 0., tv) : e.add_pair(p + W + 1, p, 0., tv);
          if(x > 0 && y + 1 < Hh)
            e.add_pair(p, p + W - 1, 0., tv);
        }
      }
    Alpha_expansion_options scratch, incremental, always, cold;
    scratch.incremental_moves = false;
    always.incremental_max_changed_fraction = 1.; // incremental whenever the label was expanded before
    cold = always;
    cold.reuse_flows = false;
    for(const Alpha_expansion_options* opt : {&incremental, &always, &cold})
    {
      Alpha_expansion a(e), b(e);
      std::vector<Move> ma, mb;
      std::vector<Move>* rec = nullptr;
      auto record = [&](const Alpha_expansion_move_info& info) {
        rec->push_back(Move{info.energy_after, info.constant, info.flow, info.changed_nodes, info.accepted});
      };
      a.set_move_callback(record);
      b.set_move_callback(record);
      std::vector<std::size_t> la(n, 0), lb(n, 0);
      for(int round = 0; round < 3; ++round)
      {
        if(round == 1) // a cost change between solves (warm re-solve)
          for(std::size_t p = 0; p < n; p += 5)
            for(std::size_t l = 0; l < L; ++l)
              if(e.unary(p, l) != INF)
                e.set_unary(p, l, e.unary(p, l) * (0.5 + u(rng)));
        ma.clear();
        mb.clear();
        Alpha_expansion_result ra, rb;
        rec = &ma;
        if(round == 2) // a subset of all nodes: no pair to a fixed node
        {
          std::vector<std::size_t> all(n);
          for(std::size_t p = 0; p < n; ++p)
            all[p] = n - 1 - p;
          ra = a.solve(la, all, *opt);
          rec = &mb;
          rb = b.solve(lb, all, scratch);
        }
        else
        {
          ra = a.solve(la, *opt);
          rec = &mb;
          rb = b.solve(lb, scratch);
        }
        ASSERT_EQ(ra.status, rb.status) << "iteration " << it << ", round " << round;
        ASSERT_EQ(la, lb) << "iteration " << it << ", round " << round;
        EXPECT_EQ(ra.energy, rb.energy);
        EXPECT_EQ(ra.moves, rb.moves);
        EXPECT_EQ(ra.accepted_moves, rb.accepted_moves);
        ASSERT_EQ(ma.size(), mb.size());
        for(std::size_t k = 0; k < ma.size(); ++k)
        {
          ASSERT_TRUE(ma[k] == mb[k]) << "iteration " << it << ", round " << round << ", move " << k << ": "
                                      << ma[k].energy_after << " vs " << mb[k].energy_after << ", changed "
                                      << ma[k].changed << " vs " << mb[k].changed;
        }
        if(ra.is_success())
        {
          EXPECT_FALSE(has_forbidden(e, la));
        }
        std::size_t late_small = 0; // moves after the first cycle that changed few nodes
        for(std::size_t k = L; k < ma.size(); ++k)
          late_small += (ma[k].changed > 0 && 16 * ma[k].changed <= n);
        incremental_useful += (late_small > 0);
      }
    }
  }
  EXPECT_GT(incremental_useful, 20); // the late moves did change a few labels (so the incremental path recomputed terms)
}

// The same on the PolyCut energy of the bunny's dual graph (28.6k faces): every move, bit for bit.
TEST(Alpha_expansion, IncrementalMovesOnBunnyPolyCut)
{
  const std::string file = std::string(POLYCUBE_SHARED_DIR) + "/data/meshes/bunny.off";
  Dual_mesh dm;
  if(!std::ifstream(file) || !read_dual_mesh(file, dm))
    GTEST_SKIP() << "mesh not found: " << file;
  const std::size_t n = dm.normals.size(), L = 6;
  Multilabel_energy e(n, L);
  for(std::size_t f = 0; f < n; ++f)
    for(std::size_t l = 0; l < L; ++l)
      e.set_unary(f, l, fidelity(dm.normals[f], l));
  const std::size_t te = e.add_pair_table(potts_table(L, true));
  std::vector<double> only_forbidden(L * L, 0.);
  for(std::size_t a = 0; a < L; ++a)
    only_forbidden[a * L + (a ^ 1)] = INF;
  const std::size_t tv = e.add_pair_table(only_forbidden);
  for(std::size_t i = 0; i < dm.edge_pairs.size(); ++i)
  {
    const double x = (dm.edge_dot[i] - 1.) / 0.25;
    e.add_pair(dm.edge_pairs[i][0], dm.edge_pairs[i][1], 3. * std::exp(-0.5 * x * x), te);
  }
  for(const auto& pq : dm.vertex_pairs)
    e.add_pair(pq[0], pq[1], 0., tv);
  Alpha_expansion ae(e);
  typedef std::array<std::uint64_t, 4> Move_bits;
  std::vector<Move_bits> moves[3];
  std::vector<Move_bits>* record = nullptr;
  ae.set_move_callback([&](const Alpha_expansion_move_info& info) {
    Move_bits m;
    std::memcpy(&m[0], &info.energy_after, 8);
    std::memcpy(&m[1], &info.constant, 8);
    std::memcpy(&m[2], &info.flow, 8);
    m[3] = info.changed_nodes;
    record->push_back(m);
  });
  Alpha_expansion_options scratch, always;
  scratch.incremental_moves = false;
  always.incremental_max_changed_fraction = 1.;
  std::vector<std::size_t> labels[3];
  const Alpha_expansion_options* opts[3] = {&scratch, &always, nullptr};
  Alpha_expansion_options defaults;
  opts[2] = &defaults;
  for(int c = 0; c < 3; ++c)
  {
    labels[c].assign(n, 0);
    record = &moves[c];
    ASSERT_TRUE(ae.solve(labels[c], *opts[c]).is_success());
  }
  EXPECT_EQ(labels[0], labels[1]);
  EXPECT_EQ(labels[0], labels[2]);
  EXPECT_EQ(moves[0], moves[1]);
  EXPECT_EQ(moves[0], moves[2]);
}
