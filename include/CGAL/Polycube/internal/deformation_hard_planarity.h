// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// Hard planarity of PolyCut §4 by variable elimination (one unknown per chart plane group and
// axis), the plane orders it must keep, the exact counts of inverted elements, and the untangling
// that follows (deformation_foldover_free.h).

#ifndef CGAL_POLYCUBE_INTERNAL_DEFORMATION_HARD_PLANARITY_H
#define CGAL_POLYCUBE_INTERNAL_DEFORMATION_HARD_PLANARITY_H

#include <CGAL/Polycube/label.h>
#include <CGAL/Polycube/tetrahedralize.h>
#include <CGAL/Polycube/internal/deformation_foldover_free.h>
#include <CGAL/Polycube/internal/polycube_chart_polygons.h>
#include <CGAL/Polycube/internal/polycube_plane_order.h>
#include <CGAL/Polycube/internal/deformation_tet_mesh.h>
#include <CGAL/Polycube/internal/union_find.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <iostream>
#include <limits>
#include <map>
#include <set>
#include <tuple>
#include <unordered_map>
#include <utility>
#include <vector>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/parallel_for.h>
#endif

namespace CGAL {
namespace Polycube {
namespace internal {

// f(0), f(1), f(2): in parallel (TBB, when linked) for independent per-axis work, e.g. the three
// systems of the hard solve, which are factorized separately. Each call must touch only its
// axis's data, so that the result does not depend on the threads.
template <class F>
void for_each_axis(const F& f)
{
#ifdef CGAL_LINKED_WITH_TBB
  tbb::parallel_for(0, 3, [&f](int a) { f(a); });
#else
  for(int a = 0; a < 3; ++a)
    f(a);
#endif
}

typedef CGAL::Exact_predicates_inexact_constructions_kernel Polycube_kernel;

// whether tetrahedron T is not positively oriented at the points p (CGAL's filtered exact predicate)
inline bool is_inverted_tetrahedron(const Tet& T, const std::vector<Vec3>& p)
{
  typedef Polycube_kernel::Point_3 P;
  const P a(p[T[0]][0], p[T[0]][1], p[T[0]][2]), b(p[T[1]][0], p[T[1]][1], p[T[1]][2]),
          c(p[T[2]][0], p[T[2]][1], p[T[2]][2]), d(p[T[3]][0], p[T[3]][1], p[T[3]][2]);
  return CGAL::orientation(a, b, c, d) != CGAL::POSITIVE;
}

// tetrahedra not positively oriented
inline std::size_t count_inverted_tetrahedra(const Tetrahedral_mesh& tm, const std::vector<Vec3>& p,
                                             std::vector<char>* inverted = nullptr)
{
  std::size_t n = 0;
  if(inverted)
    inverted->assign(tm.tetrahedra.size(), 0);
  for(std::size_t t = 0; t < tm.tetrahedra.size(); ++t)
  {
    if(is_inverted_tetrahedron(tm.tetrahedra[t], p))
    {
      ++n;
      if(inverted)
        (*inverted)[t] = 1;
    }
  }
  return n;
}

// the shape ratio below which a triangle's image counts as degenerate: its doubled area over its
// longest edge squared (about its smallest angle, in radians, for a thin triangle). Pairs of
// vertices landing on one corner point make images of ratio 1e-14 to 1e-11, whose orientation is
// positive by rounding only (grayloc); thin input triangles reach 9e-6 (gearwheel).
constexpr double degenerate_triangle_ratio = 1e-10;

// whether triangle t (label l) is flipped or degenerate: the sign of its normal along the label
// axis, exactly (2D orientation of its projection on the plane of the two other axes), or a
// projection whose shape ratio is below degenerate_triangle_ratio
inline bool is_flipped_triangle(const Tri& t, std::size_t l, const std::vector<Vec3>& p)
{
  typedef Polycube_kernel::Point_2 P2;
  const int a = int(label_axis(l)), i = (a + 1) % 3, j = (a + 2) % 3;
  const P2 q0(p[t[0]][i], p[t[0]][j]), q1(p[t[1]][i], p[t[1]][j]), q2(p[t[2]][i], p[t[2]][j]);
  const CGAL::Orientation o = CGAL::orientation(q0, q1, q2);
  if(int(o) * label_sign(l) <= 0)
    return true;
  const double ux = q1.x() - q0.x(), uy = q1.y() - q0.y(), vx = q2.x() - q0.x(), vy = q2.y() - q0.y(),
               wx = q2.x() - q1.x(), wy = q2.y() - q1.y();
  const double longest2 = std::max(ux * ux + uy * uy, std::max(vx * vx + vy * vy, wx * wx + wy * wy));
  return std::abs(ux * vy - uy * vx) <= degenerate_triangle_ratio * longest2;
}

inline std::size_t count_flipped_triangles(const std::vector<Tri>& tris, const std::vector<std::size_t>& labels,
                                           const std::vector<Vec3>& p)
{
  std::size_t n = 0;
  for(std::size_t f = 0; f < tris.size(); ++f)
    n += is_flipped_triangle(tris[f], labels[f], p) ? 1 : 0;
  return n;
}

inline double bbox_diagonal(const std::vector<Vec3>& p, std::size_t n)
{
  if(n == 0)
    return 0.;
  Vec3 lo = p[0], hi = p[0];
  for(std::size_t i = 1; i < n; ++i)
    for(int c = 0; c < 3; ++c)
    {
      lo[c] = std::min(lo[c], p[i][c]);
      hi[c] = std::max(hi[c], p[i][c]);
    }
  return norm3(sub3(hi, lo));
}

// max over charts of (max - min) of the axis coordinate of its vertices
inline double max_chart_spread(const Chart_decomposition& cd, const std::vector<Vec3>& p)
{
  double m = 0.;
  for(std::size_t c = 0; c < cd.chart_label.size(); ++c)
  {
    const int a = int(label_axis(cd.chart_label[c]));
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for(std::size_t v : cd.chart_vertices[c])
    {
      lo = std::min(lo, p[v][a]);
      hi = std::max(hi, p[v][a]);
    }
    if(hi >= lo)
      m = std::max(m, hi - lo);
  }
  return m;
}

struct Order_pair
{
  std::size_t hi, lo; // groups
  double gap;         // soft gap (> 0)
};

// pairs of groups of axis a that bound a common chart of another axis: their order (from the soft
// solution u) must be kept, or that chart gets a negative extent along a
inline std::vector<Order_pair> order_pairs(int a, const Chart_decomposition& cd, const Axis_variables& av,
                                           const std::vector<Vec3>& u, double eps)
{
  std::vector<double> mean(av.number_of_groups, 0.);
  for(std::size_t g = 0; g < av.number_of_groups; ++g)
  {
    for(std::size_t v : av.group_vertices[g])
      mean[g] += u[v][a];
    if(!av.group_vertices[g].empty())
      mean[g] /= double(av.group_vertices[g].size());
  }
  std::set<std::pair<std::size_t, std::size_t> > seen;
  std::vector<Order_pair> pairs;
  for(std::size_t c = 0; c < cd.chart_label.size(); ++c)
  {
    if(int(label_axis(cd.chart_label[c])) == a)
      continue;
    std::vector<std::size_t> gs;
    for(std::size_t n : cd.chart_neighbors[c])
      if(av.chart_group[n] != std::size_t(-1))
        gs.push_back(av.chart_group[n]);
    std::sort(gs.begin(), gs.end());
    gs.erase(std::unique(gs.begin(), gs.end()), gs.end());
    for(std::size_t i = 0; i < gs.size(); ++i)
      for(std::size_t j = 0; j < gs.size(); ++j)
      {
        const std::size_t A = gs[i], B = gs[j];
        if(A == B || !(mean[A] - mean[B] > eps))
          continue;
        if(seen.insert(std::make_pair(A, B)).second)
          pairs.push_back(Order_pair{A, B, mean[A] - mean[B]});
      }
  }
  return pairs;
}

// the order of the chart planes required by the labeling and the input geometry: a boundary
// between charts A and B (axes a and b) runs along the third axis c from corner p to corner q; the
// direction of that run in the input (the sum of its edge vectors along c, the edges oriented as
// in the triangles of A) must be kept in the PolyCube, so the plane of axis c through q must lie
// beyond the plane through p in that direction. Returns the pairs of plane groups of axis c for
// each c, with the input run length as gap.
inline std::array<std::vector<Order_pair>, 3> boundary_order_pairs(const Chart_decomposition& cd, const std::vector<Tri>& tris,
                                                                   const std::vector<Vec3>& points,
                                                                   const std::array<Axis_variables, 3>& av)
{
  std::array<std::vector<Order_pair>, 3> pairs;
  const std::size_t n = points.size();
  std::vector<std::size_t> charts_at(n, 0);
  for(const auto& cv : cd.chart_vertices)
    for(std::size_t v : cv)
      ++charts_at[v];
  // directed boundary edges u -> v of A = face_chart of the triangle holding u -> v, B the other side
  const Triangle_adjacency adjacency(tris);
  // per chart pair (A < B): outgoing boundary edge of each vertex
  std::map<std::pair<std::size_t, std::size_t>, std::multimap<std::size_t, std::size_t> > next;
  for(std::size_t f = 0; f < tris.size(); ++f)
    for(int k = 0; k < 3; ++k)
    {
      const std::size_t u = tris[f][k], v = tris[f][(k + 1) % 3], g = adjacency.twin[f][std::size_t(k)];
      if(g == std::size_t(-1))
        continue;
      const std::size_t A = cd.face_chart[f], B = cd.face_chart[g];
      if(A < B)
        next[std::make_pair(A, B)].emplace(u, v);
    }
  std::set<std::tuple<int, std::size_t, std::size_t> > seen;
  for(const auto& e : next)
  {
    const int a = int(label_axis(cd.chart_label[e.first.first])), b = int(label_axis(cd.chart_label[e.first.second]));
    if(a == b)
      continue;
    const int c = 3 - a - b;
    for(const auto& start : e.second)
    {
      const std::size_t p = start.first;
      if(charts_at[p] < 3)
        continue;
      double run = 0.;
      std::size_t u = p, v = start.second, steps = 0;
      for(;;)
      {
        run += points[v][c] - points[u][c];
        if(charts_at[v] >= 3 || ++steps > n)
          break;
        const auto it = e.second.find(v);
        if(it == e.second.end())
          break;
        u = v;
        v = it->second;
      }
      const std::size_t q = v;
      if(charts_at[q] < 3)
        continue;
      const std::size_t gp = av[c].var[p], gq = av[c].var[q];
      if(gp == gq || gp >= av[c].number_of_groups || gq >= av[c].number_of_groups || run == 0.)
        continue;
      const std::size_t hi = run > 0. ? gq : gp, lo = run > 0. ? gp : gq;
      if(seen.insert(std::make_tuple(c, hi, lo)).second)
        pairs[c].push_back(Order_pair{hi, lo, std::abs(run)});
    }
  }
  return pairs;
}

// the orders that keep each hole of a chart inside its outer loop: along each in-plane axis a, the
// lowest plane of axis a met by the hole lies above the lowest one met by the outer loop, and the
// highest below the highest, as on the input (`points`; the outer loop is the one of largest area
// there). Returns the pairs of plane groups for each axis, with the input distance as gap.
inline std::array<std::vector<Order_pair>, 3> hole_order_pairs(const Chart_decomposition& cd, const std::vector<Tri>& tris,
                                                               const std::vector<Vec3>& points,
                                                               const std::array<Axis_variables, 3>& av)
{
  std::array<std::vector<Order_pair>, 3> pairs;
  const Chart_loops cl = chart_loops(cd, tris, points.size());
  for(std::size_t c = 0; c < cd.chart_label.size(); ++c)
  {
    const std::vector<Chart_loop>& loops = cl.loops[c];
    if(loops.size() < 2)
      continue;
    const std::size_t outer = outer_loop(loops, cd.chart_label[c], points);
    for(int a = 0; a < 3; ++a)
    {
      if(a == int(label_axis(cd.chart_label[c])))
        continue;
      // per loop: its lowest and highest plane groups of axis a, by the mean input coordinate of
      // the loop's vertices on each group
      std::vector<std::pair<std::pair<double, std::size_t>, std::pair<double, std::size_t> > > extremes(loops.size());
      bool complete = true;
      for(std::size_t i = 0; i < loops.size() && complete; ++i)
        complete = loop_extreme_groups(loops[i], av[std::size_t(a)], a, points, extremes[i].first, extremes[i].second);
      if(!complete)
        continue;
      for(std::size_t h = 0; h < loops.size(); ++h)
      {
        if(h == outer)
          continue;
        const auto &o = extremes[outer], &e = extremes[h];
        if(e.first.second != o.first.second && e.first.first > o.first.first)
          pairs[std::size_t(a)].push_back(Order_pair{e.first.second, o.first.second, e.first.first - o.first.first});
        if(e.second.second != o.second.second && o.second.first > e.second.first)
          pairs[std::size_t(a)].push_back(Order_pair{o.second.second, e.second.second, o.second.first - e.second.first});
      }
    }
  }
  return pairs;
}

// the orders that keep the volume between two charts of opposite labels of axis a positive: a
// tetrahedron edge, or a path of edges through at most `max_interior_points` points off the charts
// of axis a, going down along a in the soft solution u, joins a point of a chart of label +a to a
// point of a chart of label -a; the path is inside the volume, so the plane of the +a chart must
// stay above that of the -a chart, or the column of volume between them turns over. Returns the
// pairs of plane groups of axis a, each with the largest difference seen as gap.
inline std::vector<Order_pair> thickness_order_pairs(int a, const Axis_variables& av, const std::vector<Tri>& tris,
                                                     const std::vector<std::size_t>& labels,
                                                     const std::vector<std::pair<std::size_t, std::size_t> >& edges,
                                                     const std::vector<Vec3>& u, double eps,
                                                     unsigned int max_interior_points = 1)
{
  // per point: +1 on charts of label +a only, -1 on charts of label -a only, else 0
  std::vector<int> side(u.size(), 0);
  std::vector<char> mixed(u.size(), 0);
  for(std::size_t f = 0; f < tris.size(); ++f)
  {
    if(int(label_axis(labels[f])) != a)
      continue;
    const int sg = label_sign(labels[f]);
    for(std::size_t v : tris[f])
    {
      if(side[v] != 0 && side[v] != sg)
        mixed[v] = 1;
      side[v] = sg;
    }
  }
  for(std::size_t v = 0; v < u.size(); ++v)
    if(mixed[v] || (side[v] != 0 && av.var[v] >= av.number_of_groups))
      side[v] = 0;
  std::map<std::pair<std::size_t, std::size_t>, double> gaps;
  auto add = [&](std::size_t top, std::size_t bottom) {
    const double d = u[top][a] - u[bottom][a];
    const std::size_t A = av.var[top], B = av.var[bottom];
    if(A == B || !(d > eps))
      return;
    double& g = gaps[std::make_pair(A, B)];
    g = std::max(g, d);
  };
  std::vector<std::vector<std::size_t> > adjacent(u.size());
  for(const auto& e : edges)
  {
    adjacent[e.first].push_back(e.second);
    adjacent[e.second].push_back(e.first);
  }
  // from each point of a +a chart, the paths going down along a through at most
  // `max_interior_points` points off the charts of axis a, to a point of a -a chart
  std::vector<std::size_t> stamp(u.size(), std::size_t(-1));
  for(std::size_t v = 0; v < u.size(); ++v)
  {
    if(side[v] <= 0)
      continue;
    std::vector<std::size_t> front(1, v);
    stamp[v] = v;
    for(unsigned int depth = 0; depth <= max_interior_points && !front.empty(); ++depth)
    {
      std::vector<std::size_t> next;
      for(std::size_t x : front)
        for(std::size_t y : adjacent[x])
        {
          if(!(u[y][a] < u[x][a]) || stamp[y] == v)
            continue;
          stamp[y] = v;
          if(side[y] < 0)
            add(v, y);
          else if(side[y] == 0 && av.var[y] >= av.number_of_groups && depth < max_interior_points)
            next.push_back(y);
        }
      front.swap(next);
    }
  }
  std::vector<Order_pair> pairs;
  for(const auto& g : gaps)
    pairs.push_back(Order_pair{g.first.first, g.first.second, g.second});
  return pairs;
}

// the unknowns of the untangling: per axis, the plane groups first, then the free coordinates
inline Reduced_coordinates reduced_coordinates(const std::array<Axis_variables, 3>& avs)
{
  Reduced_coordinates rc;
  for(int a = 0; a < 3; ++a)
  {
    const Axis_variables& av = avs[std::size_t(a)];
    rc.var[a] = av.var;
    rc.offset[a] = rc.size;
    rc.planes[a] = av.number_of_groups;
    rc.size += av.number_of_variables;
  }
  return rc;
}

// the result of one hard-planarity solve followed by the untangling
struct Planar_untangled
{
  std::vector<Vec3> points;
  std::size_t order_violations = 0;
  std::size_t flipped_tetrahedra_before_untangling = 0;
  std::size_t flipped_triangles_before_untangling = 0;
  std::vector<std::size_t> inverted_triangles; // after untangling (exact predicate)
  bool merged_opposite_labels = false;
  bool polygons_valid = false; // every chart's PolyCube face is a valid polygon after the hard solve
  std::size_t contradictory_sides = 0; // chart sides whose required plane order lies on a cycle of orders
  std::size_t enforced_side_orders = 0; // plane orders of chart sides enforced after the hard solve (0: not kept)
  Foldover_free_statistics untangling;
};

// The plane orders that the chart sides require (polycube_plane_order.h). When some chart polygon
// of the hard solution h is invalid, the plane offsets closest to those of h (weighted by the
// number of points on each plane) that satisfy the orders without cycle are computed, and the
// other unknowns are solved again with these planes fixed. The convexity of the sides is measured
// on each of `references` (e.g. the input, the soft solution, h), and taken as measured or with
// the quarter turns of the loops corrected (correct_side_directions()): the candidate that leaves
// the fewest invalid chart polygons is kept, if it leaves fewer than h. Returns the orders enforced (0 when
// none is kept); `contradictory` receives the number of orders on a cycle for the reference kept
// (or the fewest): the labeling cannot realize those sides.
template <class Deformation>
std::size_t enforce_side_orders(Deformation& def, const Chart_decomposition& cd, const std::vector<Tri>& tris,
                                std::size_t number_of_surface_points, const std::array<Axis_variables, 3>& avs,
                                const std::vector<const std::vector<Vec3>*>& references, double diag,
                                std::vector<Vec3>& h, std::size_t& contradictory, bool apply = true,
                                const std::array<std::vector<Order_pair>, 3>* extra_orders = nullptr)
{
  const double tol = 1e-9 * diag;
  const std::size_t invalid_before = invalid_chart_polygons(cd, tris, h, number_of_surface_points, tol).size();
  contradictory = 0;
  if(invalid_before == 0)
    return 0;
  const Chart_loops cl = chart_loops(cd, tris, number_of_surface_points);
  std::size_t best_invalid = invalid_before, best_enforced = 0;
  contradictory = std::size_t(-1);
  std::array<std::vector<double>, 3> best_z;
  for(std::size_t candidate = 0; candidate < 2 * references.size(); ++candidate)
  {
    const std::vector<Vec3>* ref = references[candidate / 2];
    std::vector<Chart_side> sides = chart_sides(cl, cd, tris, *ref);
    // the directions as measured, then with the loops' quarter turns corrected
    if(candidate % 2 == 1 && correct_side_directions(cl, cd, sides) == 0)
      continue;
    const std::array<std::vector<Plane_order>, 3> orders = plane_orders(sides, avs);
    std::array<std::vector<double>, 3> z;
    std::vector<Vec3> p = h;
    std::size_t enforced = 0, cycles = 0;
    bool converged = true;
    for(int a = 0; a < 3 && converged; ++a)
    {
      const Axis_variables& av = avs[std::size_t(a)];
      const std::vector<Plane_order>& ord = orders[std::size_t(a)];
      const std::vector<std::size_t> cyclic = cyclic_plane_orders(ord, av.number_of_groups);
      cycles += cyclic.size();
      std::vector<char> drop(ord.size(), 0);
      for(std::size_t k : cyclic)
        drop[k] = 1;
      std::vector<Plane_order> kept;
      for(std::size_t k = 0; k < ord.size(); ++k)
        if(!drop[k])
        {
          Plane_order o = ord[k];
          // half the run on the reference, between 0.1 % and 0.5 % of the diagonal
          const Chart_side& sd = sides[o.side];
          const double run = double(sd.direction) * ((*ref)[sd.last][a] - (*ref)[sd.first][a]);
          o.gap = std::min(5e-3 * diag, std::max(1e-3 * diag, 0.5 * run));
          kept.push_back(o);
        }
      if(extra_orders != nullptr && !(*extra_orders)[std::size_t(a)].empty())
      {
        // the extra orders (e.g. the holes inside their outer loops) with the side orders kept,
        // except those on a cycle with them (the kept side orders alone have none)
        const std::size_t first_extra = kept.size();
        for(const Order_pair& e : (*extra_orders)[std::size_t(a)])
          if(e.hi != e.lo)
            kept.push_back(Plane_order{e.hi, e.lo, std::size_t(-1), std::min(5e-3 * diag, std::max(1e-3 * diag, 0.5 * e.gap))});
        std::vector<char> cyclic_extra(kept.size(), 0);
        for(std::size_t k : cyclic_plane_orders(kept, av.number_of_groups))
          cyclic_extra[k] = k >= first_extra;
        std::size_t n = 0;
        for(std::size_t k = 0; k < kept.size(); ++k)
          if(!cyclic_extra[k])
            kept[n++] = kept[k];
        kept.resize(n);
      }
      std::vector<double>& za = z[std::size_t(a)];
      std::vector<double> w(av.number_of_groups, 0.);
      za.assign(av.number_of_groups, 0.);
      for(std::size_t g = 0; g < av.number_of_groups; ++g)
      {
        for(std::size_t v : av.group_vertices[g])
          za[g] += h[v][a];
        w[g] = double(std::max<std::size_t>(1, av.group_vertices[g].size()));
        za[g] /= w[g];
      }
      if(!apply)
        continue; // only the cycles are counted
      converged = project_plane_offsets(za, w, kept, 1e-9 * diag) <= 1e-6 * diag; // without cycles it converges
      enforced += kept.size();
      for(std::size_t v = 0; v < p.size(); ++v)
        if(av.var[v] < av.number_of_groups)
          p[v][a] = za[av.var[v]];
    }
    const std::size_t invalid =
      converged && apply ? invalid_chart_polygons(cd, tris, p, number_of_surface_points, tol).size() : invalid_before;
    if(invalid < best_invalid)
    {
      best_invalid = invalid;
      best_enforced = enforced;
      best_z = z;
      contradictory = cycles;
    }
    else if(best_enforced == 0)
      contradictory = std::min(contradictory, cycles);
  }
  if(best_enforced == 0)
    return 0;
  for_each_axis([&](int a) {
    const Axis_variables& av = avs[std::size_t(a)];
    std::vector<std::pair<std::size_t, double> > fixed;
    for(std::size_t g = 0; g < av.number_of_groups; ++g)
      fixed.emplace_back(g, best_z[std::size_t(a)][g]);
    const Eigen::VectorXd x = def.solve_reduced(a, av.var, av.number_of_variables, {}, fixed);
    for(std::size_t v = 0; v < h.size(); ++v)
      h[v][a] = x(Eigen::Index(av.var[v]));
  });
  return best_enforced;
}

// hard planarity by variable elimination from the soft solution u (the rest points and identity
// rotations of `def` must be set to u), chart order kept, or from the planes of a previous planar
// configuration `start`; the untangling is left to `untangle_planar()`
template <class Deformation>
Planar_untangled hard_planar_solve(const Tetrahedral_mesh& tets, Deformation& def, const Chart_decomposition& cd,
                                   const std::vector<Tri>& tris, const std::vector<Vec3>& points,
                                   const std::vector<std::size_t>& labels, const std::vector<Vec3>& u, double diag,
                                   const std::vector<Vec3>* start = nullptr, bool enforce_orders = false)
{
  Planar_untangled pu;
  std::vector<Vec3>& h = pu.points;
  h = u;
  const std::array<Axis_variables, 3> avs = all_axis_variables(cd, tris, h.size());
  for(const Axis_variables& av : avs)
    pu.merged_opposite_labels = pu.merged_opposite_labels || av.merged_opposite_labels;
  std::array<std::vector<Order_pair>, 3> required = boundary_order_pairs(cd, tris, points, avs);
  {
    const std::array<std::vector<Order_pair>, 3> holes = hole_order_pairs(cd, tris, points, avs);
    for(int a = 0; a < 3; ++a)
      required[std::size_t(a)].insert(required[std::size_t(a)].end(), holes[std::size_t(a)].begin(), holes[std::size_t(a)].end());
  }
  std::array<std::size_t, 3> violations{{0, 0, 0}};
  for_each_axis([&](int a) {
    const Axis_variables& av = avs[std::size_t(a)];
    // the orders required by the boundaries, then those of the soft solution that do not contradict them
    if(start)
    {
      // from a previous planar configuration: each plane at the mean of its points there
      std::vector<double> z(av.number_of_variables, 0.);
      std::vector<std::size_t> count(av.number_of_variables, 0);
      for(std::size_t v = 0; v < h.size(); ++v)
      {
        z[av.var[v]] += (*start)[v][a];
        ++count[av.var[v]];
      }
      for(std::size_t v = 0; v < h.size(); ++v)
        h[v][a] = z[av.var[v]] / double(count[av.var[v]]);
      return;
    }
    std::vector<Order_pair> pairs = required[std::size_t(a)];
    std::set<std::pair<std::size_t, std::size_t> > known;
    for(const Order_pair& p : pairs)
      known.insert(std::make_pair(p.hi, p.lo));
    for(const Order_pair& p : thickness_order_pairs(a, av, tris, labels, def.edges(), u, 1e-9 * diag))
      if(!known.count(std::make_pair(p.lo, p.hi)) && known.insert(std::make_pair(p.hi, p.lo)).second)
        pairs.push_back(p);
    for(const Order_pair& p : order_pairs(a, cd, av, u, 1e-9 * diag))
      if(!known.count(std::make_pair(p.lo, p.hi)) && known.insert(std::make_pair(p.hi, p.lo)).second)
        pairs.push_back(p);
    std::vector<std::size_t> degree(av.number_of_variables, 0);
    for(const auto& e : def.edges())
      if(av.var[e.first] != av.var[e.second])
      {
        ++degree[av.var[e.first]];
        ++degree[av.var[e.second]];
      }
    std::vector<typename Deformation::Order_penalty> penalties;
    std::set<std::size_t> active;
    Eigen::VectorXd z;
    std::size_t violated = 0;
    for(int round = 0; round < 8; ++round)
    {
      z = def.solve_reduced(a, av.var, av.number_of_variables, penalties);
      violated = 0;
      bool added = false;
      for(std::size_t k = 0; k < pairs.size(); ++k)
      {
        const Order_pair& p = pairs[k];
        if(z(Eigen::Index(p.hi)) - z(Eigen::Index(p.lo)) < 0.05 * p.gap)
        {
          ++violated;
          if(active.insert(k).second)
          {
            const double w = 10. * double(std::max<std::size_t>(1, std::max(degree[p.hi], degree[p.lo])));
            penalties.push_back(typename Deformation::Order_penalty{p.hi, p.lo, 0.5 * p.gap, w});
            added = true;
          }
        }
      }
      if(violated == 0 || !added)
        break;
    }
    violations[std::size_t(a)] = violated;
    for(std::size_t v = 0; v < h.size(); ++v)
      h[v][a] = z(Eigen::Index(av.var[v]));
  });
  pu.order_violations += violations[0] + violations[1] + violations[2];
  if(!start)
  {
    const std::vector<Vec3> hard = h;
    // a face whose hole lies outside it (the soft hole orders of `required` violated): the hole
    // orders are enforced with those of the sides
    std::array<std::vector<Order_pair>, 3> hole_orders;
    if(enforce_orders && has_hole_outside(cd, tris, h, points.size(), 1e-9 * diag))
      hole_orders = hole_order_pairs(cd, tris, points, avs);
    const bool holes = !hole_orders[0].empty() || !hole_orders[1].empty() || !hole_orders[2].empty();
    pu.enforced_side_orders =
      enforce_side_orders(def, cd, tris, points.size(), avs, {&points, &u, &hard}, diag, h, pu.contradictory_sides,
                          enforce_orders, holes ? &hole_orders : nullptr);
  }
  pu.flipped_tetrahedra_before_untangling = count_inverted_tetrahedra(tets, h);
  pu.flipped_triangles_before_untangling = count_flipped_triangles(tris, labels, h);
  // when every PolyCube face is a valid polygon, the planes can stay: the straight-boundary step
  // of the caller untangles with them fixed
  pu.polygons_valid = invalid_chart_polygons(cd, tris, h, points.size(), 1e-9 * diag).empty();
  return pu;
}

// the untangling of foldover_free.h of the result `pu` of `hard_planar_solve()` (called with the
// same `start`), then the triangles left inverted
inline void untangle_planar(Planar_untangled& pu, const Tetrahedral_mesh& tets, const Chart_decomposition& cd,
                            const std::vector<Tri>& tris, const std::vector<std::size_t>& labels,
                            const Foldover_free_untangler::Settings& settings, bool verbose,
                            bool from_start, bool skip_when_polygons_valid = false)
{
  std::vector<Vec3>& h = pu.points;
  if((pu.flipped_tetrahedra_before_untangling > 0 || pu.flipped_triangles_before_untangling > 0) &&
     settings.max_outer_iterations > 0 && settings.max_seconds > 0. && settings.max_work > 0. &&
     !(skip_when_polygons_valid && pu.polygons_valid))
  {
    Foldover_free_untangler::Settings fs = settings;
    // from the hard solve, the planes move too (the lowest and highest of each axis fixed); from a
    // previous untangled configuration, they stay and only the region around the inverted elements moves
    fs.fixed_planes = from_start;
    if(verbose)
      fs.log = &std::cerr;
    const Reduced_coordinates rc = reduced_coordinates(all_axis_variables(cd, tris, h.size()));
    Foldover_free_untangler untangler(tets, tris, labels, rc, fs);
    std::vector<char> none;
    std::vector<double> x = rc.unknowns(h, {}, none);
    untangler.run(x);
    rc.points(x, h);
    pu.untangling = untangler.statistics();
    if(verbose)
      std::cerr << "polycube: untangling: " << pu.untangling.outer_iterations << " outer iterations, "
                << pu.untangling.evaluations << " evaluations, " << pu.untangling.fixed_flat_tetrahedra
                << " tetrahedra and " << pu.untangling.fixed_flat_triangles << " triangles flat by the chart planes"
                << std::endl;
  }
  pu.inverted_triangles.clear();
  for(std::size_t f = 0; f < tris.size(); ++f)
    if(is_flipped_triangle(tris[f], labels[f], h))
      pu.inverted_triangles.push_back(f);
}

// hard planarity (`hard_planar_solve()`), then the untangling (`untangle_planar()`)
template <class Deformation>
Planar_untangled planar_untangled(const Tetrahedral_mesh& tets, Deformation& def, const Chart_decomposition& cd,
                                  const std::vector<Tri>& tris, const std::vector<Vec3>& points,
                                  const std::vector<std::size_t>& labels, const std::vector<Vec3>& u, double diag,
                                  const Foldover_free_untangler::Settings& settings, bool verbose,
                                  const std::vector<Vec3>* start = nullptr, bool skip_when_polygons_valid = false,
                                  bool enforce_orders = false)
{
  Planar_untangled pu = hard_planar_solve(tets, def, cd, tris, points, labels, u, diag, start, enforce_orders);
  untangle_planar(pu, tets, cd, tris, labels, settings, verbose, start != nullptr, skip_when_polygons_valid);
  return pu;
}

} // namespace internal
} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_INTERNAL_DEFORMATION_HARD_PLANARITY_H
