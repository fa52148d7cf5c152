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
#include <CGAL/Polycube/internal/deformation_untangle.h>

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
  std::size_t untangling_moves = 0;                   ///< vertex moves accepted by the untangling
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
 *     \cgalParamDescription{maximal number of untangling sweeps (0 disables untangling)}
 *     \cgalParamType{unsigned int}
 *     \cgalParamDefault{`100`}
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
  const unsigned int n_untangle = choose_parameter(get_parameter(np, internal_np::number_of_untangling_iterations), 100u);
  const bool verbose = choose_parameter(get_parameter(np, ::CGAL::internal_np::verbose), false);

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
  // the Eq. 4 sense, identity rotations) to the converged soft solution
  def.set_rest_points(u);
  def.reset_rotations();
  std::vector<internal::Vec3> h = u;
  for(int a = 0; a < 3; ++a)
  {
    const internal::Axis_variables av = internal::make_axis_variables(a, cd, tris, h.size());
    if(av.merged_opposite_labels)
      warn(std::string("charts of labels +") + "XYZ"[a] + " and -" + "XYZ"[a] +
           " touch (invalid labeling): they were merged into one plane");
    const std::vector<internal::Order_pair> pairs = internal::order_pairs(a, cd, av, u, 1e-9 * diag);
    std::vector<std::size_t> degree(av.number_of_variables, 0);
    for(const auto& e : def.edges())
      if(av.var[e.first] != av.var[e.second])
      {
        ++degree[av.var[e.first]];
        ++degree[av.var[e.second]];
      }
    std::vector<Polycube_deformation::Order_penalty> penalties;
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
        const internal::Order_pair& p = pairs[k];
        if(z(Eigen::Index(p.hi)) - z(Eigen::Index(p.lo)) < 0.05 * p.gap)
        {
          ++violated;
          if(active.insert(k).second)
          {
            const double w = 10. * double(std::max<std::size_t>(1, std::max(degree[p.hi], degree[p.lo])));
            penalties.push_back(Polycube_deformation::Order_penalty{p.hi, p.lo, 0.5 * p.gap, w});
            added = true;
          }
        }
      }
      if(violated == 0 || !added)
        break;
    }
    res.order_violations += violated;
    for(std::size_t v = 0; v < h.size(); ++v)
      h[v][a] = z(Eigen::Index(av.var[v]));
  }
  ++res.iterations;
  if(res.order_violations > 0)
    warn(std::to_string(res.order_violations) + " pairs of charts could not keep their order along their axis");

  if(verbose)
    std::cerr << "polycube: hard planarity done, " << std::chrono::duration<double>(Clock::now() - t1).count() << " s"
              << std::endl;
  // inverted elements: count, untangle, count again
  res.flipped_tetrahedra_before_untangling = internal::count_inverted_tetrahedra(res.tets, h);
  res.flipped_triangles_before_untangling = internal::count_flipped_triangles(tris, labels, h);
  if((res.flipped_tetrahedra_before_untangling > 0 || res.flipped_triangles_before_untangling > 0) && n_untangle > 0)
  {
    std::vector<std::array<bool, 3> > fixed(h.size(), std::array<bool, 3>{{false, false, false}});
    for(std::size_t f = 0; f < tris.size(); ++f)
      for(std::size_t v : tris[f])
        fixed[v][label_axis(labels[f])] = true;
    res.untangling_moves = internal::untangle(res.tets, tris, labels, fixed, h, n_untangle);
  }
  res.flipped_tetrahedra = internal::count_inverted_tetrahedra(res.tets, h);
  res.flipped_triangles = internal::count_flipped_triangles(tris, labels, h);
  if(verbose)
    std::cerr << "polycube: " << std::chrono::duration<double>(Clock::now() - t1).count() << " s, inverted tetrahedra "
              << res.flipped_tetrahedra_before_untangling << " -> "
              << res.flipped_tetrahedra << ", inverted triangles " << res.flipped_triangles_before_untangling
              << " -> " << res.flipped_triangles << std::endl;
  if(res.flipped_tetrahedra > 0)
    warn(std::to_string(res.flipped_tetrahedra) + " inverted tetrahedra left in the PolyCube after untangling");
  if(res.flipped_triangles > 0)
    warn(std::to_string(res.flipped_triangles) + " surface triangles left inverted (normal against their label)");
  res.max_planarity_deviation = diag > 0. ? internal::max_chart_spread(cd, h) / diag : 0.;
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
