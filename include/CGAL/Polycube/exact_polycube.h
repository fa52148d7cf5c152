// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// The exact PolyCube of PolyCut §4: the deformation of §3.2.2 with soft planarity terms, then hard
// planarity by variable elimination (one unknown per chart for its axis coordinate), chart order
// kept along each axis, inverted elements counted with exact predicates and untangled.

#ifndef CGAL_POLYCUBE_EXACT_POLYCUBE_H
#define CGAL_POLYCUBE_EXACT_POLYCUBE_H

#include <CGAL/Polycube/polycube_deformation.h>
#include <CGAL/Polycube/internal/collapsed_triangles.h>
#include <CGAL/Polycube/internal/deformation_foldover_free.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <set>
#include <tuple>
#include <unordered_map>
#include <string>
#include <vector>

namespace CGAL {
namespace Polycube {

/*!
 * \ingroup PkgPolycubeRef
 * The result of `compute_exact_polycube()`.
 */
struct Polycube_result
{
  Tetrahedral_mesh tets;                              ///< the input volume (after the splits)
  std::vector<std::array<double, 3> > polycube_points; ///< the PolyCube image of `tets.points`; the first `num_vertices(tm)` are the PolyCube surface
  std::size_t flipped_tetrahedra = 0;                 ///< tetrahedra not positively oriented in the PolyCube (exact predicate), after untangling
  std::size_t flipped_triangles = 0;                  ///< surface triangles whose PolyCube normal does not point along their label (exact predicate), after untangling
  std::size_t flipped_tetrahedra_before_untangling = 0; ///< the same count right after hard planarity
  std::size_t flipped_triangles_before_untangling = 0;  ///< the same count right after hard planarity
  double max_planarity_deviation = 0;                 ///< max over charts of the spread of the axis coordinate, relative to the bbox diagonal
  std::size_t iterations = 0;                         ///< soft planarity passes done (plus 1 for the hard solve)
  std::size_t charts = 0;                             ///< charts of the labeling
  std::size_t split_edges = 0;                        ///< interior edges with both ends on the surface split
  std::size_t split_tetrahedra = 0;                   ///< tetrahedra with 2 or more surface facets split
  std::size_t order_violations = 0;                   ///< chart pairs whose order along their axis could not be kept
  std::size_t untangling_moves = 0;                   ///< outer iterations (decreases of the barrier parameter) of the untangling
  std::size_t fixed_flat_elements = 0;                ///< tetrahedra and triangles that the chart planes force flat (cannot be untangled)
  std::size_t relabeled_faces = 0;                    ///< faces relabeled at chart corners so that they can be untangled
  std::vector<std::size_t> labels;                    ///< the labeling of the PolyCube: the input labels, with the faces relabeled at corners
  double bbox_diagonal = 0;                           ///< of the input
  std::vector<std::string> warnings;                  ///< e.g. inverted elements left (each a sentence)
  double time_tet_mesh = 0;   ///< seconds spent in TetGen and the tet-mesh preparation
  double time_deformation = 0; ///< seconds spent in the deformation
};

/// \cond SKIP_IN_MANUAL
namespace internal {

typedef CGAL::Exact_predicates_inexact_constructions_kernel Polycube_kernel;

// tetrahedra not positively oriented (CGAL's filtered exact predicate)
inline std::size_t count_inverted_tetrahedra(const Tetrahedral_mesh& tm, const std::vector<Vec3>& p,
                                             std::vector<char>* inverted = nullptr)
{
  typedef Polycube_kernel::Point_3 P;
  std::size_t n = 0;
  if(inverted)
    inverted->assign(tm.tetrahedra.size(), 0);
  for(std::size_t t = 0; t < tm.tetrahedra.size(); ++t)
  {
    const Tet& T = tm.tetrahedra[t];
    const P a(p[T[0]][0], p[T[0]][1], p[T[0]][2]), b(p[T[1]][0], p[T[1]][1], p[T[1]][2]),
            c(p[T[2]][0], p[T[2]][1], p[T[2]][2]), d(p[T[3]][0], p[T[3]][1], p[T[3]][2]);
    if(CGAL::orientation(a, b, c, d) != CGAL::POSITIVE)
    {
      ++n;
      if(inverted)
        (*inverted)[t] = 1;
    }
  }
  return n;
}

// whether triangle t (label l) is flipped or degenerate: the sign of its normal along the label
// axis, exactly (2D orientation of its projection on the plane of the two other axes)
inline bool is_flipped_triangle(const Tri& t, std::size_t l, const std::vector<Vec3>& p)
{
  typedef Polycube_kernel::Point_2 P2;
  const int a = int(label_axis(l)), i = (a + 1) % 3, j = (a + 2) % 3;
  const P2 q0(p[t[0]][i], p[t[0]][j]), q1(p[t[1]][i], p[t[1]][j]), q2(p[t[2]][i], p[t[2]][j]);
  const CGAL::Orientation o = CGAL::orientation(q0, q1, q2);
  return int(o) * label_sign(l) <= 0;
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

// reduced variables of axis a: charts of axis a sharing a vertex form one group (one unknown);
// every other point has its own unknown
struct Axis_variables
{
  std::vector<std::size_t> var;          // per point
  std::size_t number_of_groups = 0;      // groups are variables 0 .. number_of_groups - 1
  std::size_t number_of_variables = 0;
  std::vector<std::size_t> chart_group;  // per chart of axis a, else -1
  std::vector<std::vector<std::size_t> > group_vertices;
  bool merged_opposite_labels = false;
};

inline Axis_variables make_axis_variables(int a, const Chart_decomposition& cd, const std::vector<Tri>& tris,
                                          std::size_t number_of_points)
{
  Axis_variables av;
  const std::size_t nc = cd.chart_label.size();
  Union_find uf(nc);
  std::vector<std::size_t> vertex_chart(number_of_points, std::size_t(-1));
  for(std::size_t f = 0; f < tris.size(); ++f)
  {
    const std::size_t c = cd.face_chart[f];
    if(int(label_axis(cd.chart_label[c])) != a)
      continue;
    for(std::size_t v : tris[f])
    {
      if(vertex_chart[v] == std::size_t(-1))
        vertex_chart[v] = c;
      else
        uf.unite(vertex_chart[v], c);
    }
  }
  av.chart_group.assign(nc, std::size_t(-1));
  std::vector<std::size_t> root_group(nc, std::size_t(-1)), group_label;
  for(std::size_t c = 0; c < nc; ++c)
  {
    if(int(label_axis(cd.chart_label[c])) != a)
      continue;
    const std::size_t r = uf.find(c);
    if(root_group[r] == std::size_t(-1))
    {
      root_group[r] = av.number_of_groups++;
      group_label.push_back(cd.chart_label[c]);
    }
    av.chart_group[c] = root_group[r];
    if(group_label[root_group[r]] != cd.chart_label[c])
      av.merged_opposite_labels = true;
  }
  av.var.assign(number_of_points, 0);
  av.group_vertices.assign(av.number_of_groups, {});
  std::size_t next = av.number_of_groups;
  for(std::size_t v = 0; v < number_of_points; ++v)
  {
    if(vertex_chart[v] != std::size_t(-1))
    {
      av.var[v] = root_group[uf.find(vertex_chart[v])];
      av.group_vertices[av.var[v]].push_back(v);
    }
    else
      av.var[v] = next++;
  }
  av.number_of_variables = next;
  return av;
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
  std::unordered_map<std::uint64_t, std::size_t> edge_face;
  edge_face.reserve(3 * tris.size());
  for(std::size_t f = 0; f < tris.size(); ++f)
    for(int k = 0; k < 3; ++k)
      edge_face.emplace((std::uint64_t(tris[f][k]) << 32) | std::uint64_t(tris[f][(k + 1) % 3]), f);
  // per chart pair (A < B): outgoing boundary edge of each vertex
  std::map<std::pair<std::size_t, std::size_t>, std::multimap<std::size_t, std::size_t> > next;
  for(std::size_t f = 0; f < tris.size(); ++f)
    for(int k = 0; k < 3; ++k)
    {
      const std::size_t u = tris[f][k], v = tris[f][(k + 1) % 3];
      const auto it = edge_face.find((std::uint64_t(v) << 32) | std::uint64_t(u));
      if(it == edge_face.end())
        continue;
      const std::size_t A = cd.face_chart[f], B = cd.face_chart[it->second];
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

// the result of one hard-planarity solve followed by the untangling
struct Planar_untangled
{
  std::vector<Vec3> points;
  std::size_t order_violations = 0;
  std::size_t flipped_tetrahedra_before_untangling = 0;
  std::size_t flipped_triangles_before_untangling = 0;
  std::vector<std::size_t> inverted_triangles; // after untangling (exact predicate)
  bool merged_opposite_labels = false;
  Foldover_free_statistics untangling;
};

// hard planarity by variable elimination from the soft solution u (the rest points and identity
// rotations of `def` must be set to u), chart order kept, then the untangling of foldover_free.h
template <class Deformation>
Planar_untangled planar_untangled(const Tetrahedral_mesh& tets, Deformation& def, const Chart_decomposition& cd,
                                  const std::vector<Tri>& tris, const std::vector<Vec3>& points,
                                  const std::vector<std::size_t>& labels, const std::vector<Vec3>& u, double diag,
                                  unsigned int max_untangling_iterations, bool verbose,
                                  const std::vector<Vec3>* start = nullptr)
{
  Planar_untangled pu;
  std::vector<Vec3>& h = pu.points;
  h = u;
  Reduced_coordinates rc;
  std::array<Axis_variables, 3> avs;
  for(int a = 0; a < 3; ++a)
  {
    avs[std::size_t(a)] = make_axis_variables(a, cd, tris, h.size());
    pu.merged_opposite_labels = pu.merged_opposite_labels || avs[std::size_t(a)].merged_opposite_labels;
  }
  const std::array<std::vector<Order_pair>, 3> required = boundary_order_pairs(cd, tris, points, avs);
  for(int a = 0; a < 3; ++a)
  {
    const Axis_variables& av = avs[std::size_t(a)];
    rc.var[a] = av.var;
    rc.offset[a] = rc.size;
    rc.planes[a] = av.number_of_groups;
    rc.size += av.number_of_variables;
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
      continue;
    }
    std::vector<Order_pair> pairs = required[std::size_t(a)];
    std::set<std::pair<std::size_t, std::size_t> > known;
    for(const Order_pair& p : pairs)
      known.insert(std::make_pair(p.hi, p.lo));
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
    pu.order_violations += violated;
    for(std::size_t v = 0; v < h.size(); ++v)
      h[v][a] = z(Eigen::Index(av.var[v]));
  }
  pu.flipped_tetrahedra_before_untangling = count_inverted_tetrahedra(tets, h);
  pu.flipped_triangles_before_untangling = count_flipped_triangles(tris, labels, h);
  if((pu.flipped_tetrahedra_before_untangling > 0 || pu.flipped_triangles_before_untangling > 0) &&
     max_untangling_iterations > 0)
  {
    Foldover_free_untangler::Settings fs;
    fs.max_outer_iterations = max_untangling_iterations;
    if(verbose)
      fs.log = &std::cerr;
    Foldover_free_untangler untangler(tets, tris, labels, rc, fs);
    std::vector<double> x(rc.size, 0.);
    for(std::size_t v = 0; v < h.size(); ++v)
      for(int a = 0; a < 3; ++a)
        x[rc.index(v, a)] = h[v][a];
    untangler.run(x);
    for(std::size_t v = 0; v < h.size(); ++v)
      for(int a = 0; a < 3; ++a)
        h[v][a] = x[rc.index(v, a)];
    pu.untangling = untangler.statistics();
    if(verbose)
      std::cerr << "polycube: untangling: " << pu.untangling.outer_iterations << " outer iterations, "
                << pu.untangling.evaluations << " evaluations, " << pu.untangling.fixed_flat_tetrahedra
                << " tetrahedra and " << pu.untangling.fixed_flat_triangles << " triangles flat by the chart planes"
                << std::endl;
  }
  for(std::size_t f = 0; f < tris.size(); ++f)
    if(is_flipped_triangle(tris[f], labels[f], h))
      pu.inverted_triangles.push_back(f);
  return pu;
}

// the number of charts and of chart adjacencies (a summary of the chart graph)
inline std::pair<std::size_t, std::size_t> chart_graph_size(const std::vector<Tri>& tris, const std::vector<std::size_t>& labels)
{
  const Chart_decomposition cd = compute_charts(tris, labels);
  std::size_t adjacencies = 0;
  for(const auto& n : cd.chart_neighbors)
    adjacencies += n.size();
  return std::make_pair(cd.chart_label.size(), adjacencies);
}

// relabels each face f of `faces` that is the only face of its chart around a corner p (the faces
// across its two edges at p have other labels) to one of these two labels, when no face around
// the vertices of f has the opposite label and the chart graph and the number of collapsing
// triangles do not grow. Returns the number of faces relabeled.
inline std::size_t repair_corner_sectors(const std::vector<Tri>& tris, std::vector<std::size_t>& labels,
                                         const std::vector<std::size_t>& faces, std::size_t number_of_vertices)
{
  std::unordered_map<std::uint64_t, std::size_t> edge_face; // directed edge -> face
  std::vector<std::vector<std::size_t> > vertex_faces(number_of_vertices);
  for(std::size_t f = 0; f < tris.size(); ++f)
    for(int k = 0; k < 3; ++k)
    {
      edge_face.emplace((std::uint64_t(tris[f][k]) << 32) | std::uint64_t(tris[f][(k + 1) % 3]), f);
      vertex_faces[tris[f][k]].push_back(f);
    }
  auto across = [&](std::size_t a, std::size_t b) { // the face holding b -> a
    const auto it = edge_face.find((std::uint64_t(b) << 32) | std::uint64_t(a));
    return it == edge_face.end() ? std::size_t(-1) : it->second;
  };
  const Chart_decomposition cd = compute_charts(tris, labels);
  const std::pair<std::size_t, std::size_t> graph = chart_graph_size(tris, labels);
  const std::size_t collapsing = collapsing_triangles(tris, labels, number_of_vertices).size();
  // the faces alone in their chart around a corner of a given face
  std::set<std::size_t> lonely;
  for(std::size_t f : faces)
    for(std::size_t p : tris[f])
    {
      std::set<std::size_t> charts;
      for(std::size_t g : vertex_faces[p])
        charts.insert(cd.face_chart[g]);
      if(charts.size() < 3)
        continue;
      for(std::size_t g : vertex_faces[p])
      {
        int k = 0;
        while(tris[g][std::size_t(k)] != p)
          ++k;
        const std::size_t q = tris[g][std::size_t((k + 1) % 3)], w = tris[g][std::size_t((k + 2) % 3)];
        const std::size_t g1 = across(p, q), g2 = across(w, p);
        if(g1 != std::size_t(-1) && g2 != std::size_t(-1) && labels[g1] != labels[g] && labels[g2] != labels[g])
          lonely.insert(g);
      }
    }
  std::size_t changed = 0;
  for(std::size_t f : lonely)
  {
    const std::size_t A = labels[f];
    std::set<std::size_t> candidates;
    for(int k = 0; k < 3; ++k)
    {
      const std::size_t g = across(tris[f][std::size_t(k)], tris[f][std::size_t((k + 1) % 3)]);
      if(g != std::size_t(-1) && labels[g] != A)
        candidates.insert(labels[g]);
    }
    for(std::size_t candidate : candidates)
    {
      bool opposite = false;
      for(std::size_t v : tris[f])
        for(std::size_t g : vertex_faces[v])
          opposite = opposite || (g != f && labels[g] == opposite_label(candidate));
      if(opposite)
        continue;
      labels[f] = candidate;
      if(chart_graph_size(tris, labels) == graph && collapsing_triangles(tris, labels, number_of_vertices).size() <= collapsing)
      {
        ++changed;
        break;
      }
      labels[f] = A;
    }
  }
  return changed;
}

} // namespace internal
/// \endcond

/*!
 * \ingroup PkgPolycubeRef
 * computes an exact PolyCube of `tm` for the labeling `labels` (§4 of the paper): the interior is
 * tetrahedralized (TetGen, surface kept, then interior edges with both ends on the surface and
 * tetrahedra with two or more surface facets are split), deformed by the iterations of §3.2.2 with
 * soft planarity terms, then solved once more with hard planarity by variable elimination (the
 * points of each chart share one unknown for the coordinate of its axis, so every chart is exactly
 * planar; this last solve keeps the edge vectors of the soft solution as close as possible, i.e.
 * Eq. 4 with identity rotations on the soft result). The order of the charts along each axis is kept (a chart bounded by two charts of
 * another axis keeps a positive extent between them); inverted tetrahedra and triangles are
 * counted with exact orientation predicates and, when there are any, untangled by local moves
 * that keep every chart plane.
 *
 * \tparam TriangleMesh a model of `FaceListGraph`
 * \tparam NamedParameters a sequence of \ref Polycube_namedparameters "Named Parameters"
 * \param tm a closed, outward-oriented triangle mesh without self-intersections
 * \param labels one label (0..5, see `Label`) per face, indexed by face index
 * \param np an optional sequence of \ref Polycube_namedparameters "Named Parameters" among the ones listed below
 * \cgalNamedParamsBegin
 *   \cgalParamNBegin{tetgen_switches}
 *     \cgalParamDescription{extra TetGen quality switches, added to `pYzQ`}
 *     \cgalParamType{std::string}
 *     \cgalParamDefault{`"q2.0"`}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{number_of_deformation_iterations}
 *     \cgalParamDescription{rotation + Eq. 4 passes without planarity terms, before the soft planarity passes}
 *     \cgalParamType{unsigned int}
 *     \cgalParamDefault{`0`}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{number_of_planarity_iterations}
 *     \cgalParamDescription{maximal number of rotation + Eq. 4 passes with soft planarity terms, before the hard solve;
 *                           after the first three, the passes stop when the misalignment improves by less than 1%}
 *     \cgalParamType{unsigned int}
 *     \cgalParamDefault{`5`}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{soft_planarity_weight}
 *     \cgalParamDescription{weight of the soft planarity terms, relative to the unit weight of the Eq. 4 edge terms}
 *     \cgalParamType{double}
 *     \cgalParamDefault{`1.0`}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{number_of_untangling_iterations}
 *     \cgalParamDescription{maximal number of outer iterations of the untangling (each minimizes the regularized
 *                           barrier energy for one value of its parameter; 0 disables untangling)}
 *     \cgalParamType{unsigned int}
 *     \cgalParamDefault{`200`}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{number_of_corner_repairs}
 *     \cgalParamDescription{maximal number of times the faces left inverted that are alone in their chart around a
 *                           corner are relabeled and hard planarity and untangling run again (0: never relabel)}
 *     \cgalParamType{unsigned int}
 *     \cgalParamDefault{`3`}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{verbose}
 *     \cgalParamDescription{print the stages and the warnings on `std::cerr`}
 *     \cgalParamType{bool}
 *     \cgalParamDefault{`false`}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{vertex_point_map}
 *     \cgalParamDescription{a property map associating points to the vertices of `tm`}
 *     \cgalParamType{a model of `ReadablePropertyMap` with value type a 3D point of a CGAL kernel}
 *     \cgalParamDefault{`boost::get(CGAL::vertex_point, tm)`}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{vertex_index_map}
 *     \cgalParamDescription{a property map associating to each vertex of `tm` a unique index in `[0, num_vertices(tm))`}
 *     \cgalParamType{a model of `ReadablePropertyMap` with value type `std::size_t`}
 *     \cgalParamDefault{an automatically indexed internal map}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{face_index_map}
 *     \cgalParamDescription{a property map associating to each face of `tm` a unique index in `[0, num_faces(tm))`}
 *     \cgalParamType{a model of `ReadablePropertyMap` with value type `std::size_t`}
 *     \cgalParamDefault{an automatically indexed internal map}
 *   \cgalParamNEnd
 * \cgalNamedParamsEnd
 * \returns the tetrahedral mesh, its PolyCube image and what was measured; inverted elements left
 *          are counted in `flipped_tetrahedra` / `flipped_triangles` and named in `warnings`
 * \throws Tetrahedralization_error when the surface self-intersects (checked with
 *         `CGAL::Polygon_mesh_processing::does_self_intersect()` by `tetrahedralize_surface()`: TetGen 1.5 crashes on such input)
 *         or TetGen fails (degenerate input)
 * \throws Deformation_error when the labels do not match the faces or a solve fails
 */
template <class TriangleMesh, class NamedParameters = parameters::Default_named_parameters>
Polycube_result compute_exact_polycube(const TriangleMesh& tm, const std::vector<std::size_t>& labels,
                                       const NamedParameters& np = parameters::default_values())
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  typedef std::chrono::steady_clock Clock;
  const std::string switches = choose_parameter(get_parameter(np, internal_np::tetgen_switches), std::string("q2.0"));
  const unsigned int n_def = choose_parameter(get_parameter(np, internal_np::number_of_deformation_iterations), 0u);
  const unsigned int n_soft = choose_parameter(get_parameter(np, internal_np::number_of_planarity_iterations), 5u);
  const double w_soft = choose_parameter(get_parameter(np, internal_np::soft_planarity_weight), 1.0);
  const unsigned int n_untangle = choose_parameter(get_parameter(np, internal_np::number_of_untangling_iterations), 200u);
  const bool verbose = choose_parameter(get_parameter(np, ::CGAL::internal_np::verbose), false);
  const unsigned int n_repairs = choose_parameter(get_parameter(np, internal_np::number_of_corner_repairs), 3u);

  Polycube_result res;
  std::vector<internal::Vec3> points;
  std::vector<internal::Tri> tris;
  internal::extract_surface(tm, points, tris, np);
  internal::check_labels(tris, labels);
  const double diag = internal::bbox_diagonal(points, points.size());
  res.bbox_diagonal = diag;
  auto warn = [&res, verbose](const std::string& s) {
    res.warnings.push_back(s);
    if(verbose)
      std::cerr << "polycube: warning: " << s << std::endl;
  };

  const auto t0 = Clock::now();
  res.tets = tetrahedralize_surface(points, tris, switches);
  const internal::Tet_preparation_statistics st = internal::prepare_tetrahedral_mesh(res.tets, tris);
  res.split_edges = st.split_edges;
  res.split_tetrahedra = st.split_tetrahedra;
  const auto t1 = Clock::now();
  if(verbose)
    std::cerr << "polycube: " << res.tets.tetrahedra.size() << " tetrahedra, " << res.tets.points.size() << " points ("
              << st.split_edges << " edges and " << st.split_tetrahedra << " tetrahedra split)" << std::endl;

  const internal::Chart_decomposition cd = internal::compute_charts(tris, labels);
  res.charts = cd.chart_label.size();
  Polycube_deformation def(res.tets, tris, labels);
  std::vector<internal::Vec3> u = res.tets.points;
  double mis = def.misalignment(u);
  for(unsigned int k = 0; k < n_def + n_soft; ++k)
  {
    def.set_rest_points(u);
    def.update_rotations(u);
    u = def.solve(k < n_def ? 0. : w_soft);
    const double m = def.misalignment(u);
    if(verbose)
      std::cerr << "polycube: pass " << k + 1 << (k < n_def ? " (Eq. 4)" : " (soft planarity)")
                << ", misalignment " << m << ", " << std::chrono::duration<double>(Clock::now() - t1).count() << " s"
                << std::endl;
    if(k >= n_def)
      ++res.iterations;
    const bool stalled = k >= n_def && k > n_def + 1 && m > 0.99 * mis;
    mis = m;
    if(stalled)
      break;
  }

  // hard planarity by variable elimination, chart order kept: the planar configuration closest (in
  // the Eq. 4 sense, identity rotations) to the converged soft solution; then untangling with the
  // chart planes kept. A triangle that is the only one of its chart around a corner cannot span
  // a 270 degree corner: when such triangles stay inverted they are relabeled and both steps are
  // run again (at most `number_of_corner_repairs` times).
  def.set_rest_points(u);
  def.reset_rotations();
  std::vector<std::size_t> work_labels = labels;
  std::vector<internal::Vec3> h;
  for(unsigned int round = 0;; ++round)
  {
    const internal::Chart_decomposition wcd = internal::compute_charts(tris, work_labels);
    // after a repair, from the previous untangled configuration (only the repaired corners move much)
    internal::Planar_untangled pu = internal::planar_untangled(res.tets, def, wcd, tris, points, work_labels, u, diag,
                                                               n_untangle, verbose, round == 0 ? nullptr : &h);
    h.swap(pu.points);
    res.order_violations = pu.order_violations;
    res.untangling_moves += pu.untangling.outer_iterations;
    res.fixed_flat_elements = pu.untangling.fixed_flat_tetrahedra + pu.untangling.fixed_flat_triangles;
    if(round == 0)
    {
      res.flipped_tetrahedra_before_untangling = pu.flipped_tetrahedra_before_untangling;
      res.flipped_triangles_before_untangling = pu.flipped_triangles_before_untangling;
      if(pu.merged_opposite_labels)
        warn("charts of opposite labels touch (invalid labeling): they were merged into one plane");
    }
    if(round >= n_repairs || pu.inverted_triangles.empty())
      break;
    const std::size_t changed = internal::repair_corner_sectors(tris, work_labels, pu.inverted_triangles, points.size());
    if(verbose)
      std::cerr << "polycube: " << pu.inverted_triangles.size() << " triangles left inverted, " << changed
                << " relabeled at corners" << std::endl;
    if(changed == 0)
      break;
    res.relabeled_faces += changed;
  }
  ++res.iterations;
  res.labels = work_labels;
  if(res.order_violations > 0)
    warn(std::to_string(res.order_violations) + " pairs of charts could not keep their order along their axis");
  if(res.relabeled_faces > 0)
    warn(std::to_string(res.relabeled_faces) + " faces relabeled at chart corners (see Polycube_result::labels)");
  const internal::Chart_decomposition cd_final = internal::compute_charts(tris, work_labels);
  res.flipped_tetrahedra = internal::count_inverted_tetrahedra(res.tets, h);
  res.flipped_triangles = internal::count_flipped_triangles(tris, work_labels, h);
  if(verbose)
    std::cerr << "polycube: " << std::chrono::duration<double>(Clock::now() - t1).count() << " s, inverted tetrahedra "
              << res.flipped_tetrahedra_before_untangling << " -> "
              << res.flipped_tetrahedra << ", inverted triangles " << res.flipped_triangles_before_untangling
              << " -> " << res.flipped_triangles << std::endl;
  if(res.flipped_tetrahedra > 0)
    warn(std::to_string(res.flipped_tetrahedra) + " inverted tetrahedra left in the PolyCube after untangling");
  if(res.flipped_triangles > 0)
    warn(std::to_string(res.flipped_triangles) + " surface triangles left inverted (normal against their label)");
  res.max_planarity_deviation = diag > 0. ? internal::max_chart_spread(cd_final, h) / diag : 0.;
  if(res.max_planarity_deviation > 1e-9)
    warn("a chart is not planar (deviation " + std::to_string(res.max_planarity_deviation) + " of the bbox diagonal)");
  res.polycube_points.swap(h);
  const auto t2 = Clock::now();
  res.time_tet_mesh = std::chrono::duration<double>(t1 - t0).count();
  res.time_deformation = std::chrono::duration<double>(t2 - t1).count();
  return res;
}

/*!
 * \ingroup PkgPolycubeRef
 * writes the PolyCube surface of `result` as an ASCII OFF file: the vertices of `tm` in vertex-index
 * order at their PolyCube positions (the first `num_vertices(tm)` entries of
 * `result.polycube_points`), and the faces of `tm` in face-index order.
 *
 * \tparam TriangleMesh a model of `FaceListGraph`
 * \returns `false` if the file cannot be written or `result` does not match `tm`
 */
template <class TriangleMesh>
bool write_polycube_off(const std::string& filename, const TriangleMesh& tm, const Polycube_result& result)
{
  std::vector<internal::Vec3> points;
  std::vector<internal::Tri> tris;
  internal::extract_surface(tm, points, tris, parameters::default_values());
  if(result.polycube_points.size() < points.size())
    return false;
  std::ofstream os(filename);
  if(!os)
    return false;
  os << std::setprecision(17) << "OFF\n" << points.size() << ' ' << tris.size() << " 0\n";
  for(std::size_t i = 0; i < points.size(); ++i)
    os << result.polycube_points[i][0] << ' ' << result.polycube_points[i][1] << ' ' << result.polycube_points[i][2] << '\n';
  for(const internal::Tri& t : tris)
    os << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  return bool(os);
}

} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_EXACT_POLYCUBE_H
