// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team

#ifndef CGAL_POLYCUBE_TURNING_POINTS_H
#define CGAL_POLYCUBE_TURNING_POINTS_H

#include <CGAL/Polycube/label.h>
#include <CGAL/Polycube/parameters.h>
#include <CGAL/Polycube/Segmentation.h>
#include <CGAL/Polycube/internal/two_label_chain.h>

#include <CGAL/assertions.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <ostream>
#include <string>
#include <vector>

namespace CGAL {
namespace Polycube {

/*!
 * \ingroup PkgPolycubeRef
 * A turning point (paper §3.2.1): a vertex of a chart boundary where the orientation of the
 * boundary with respect to its axis switches sign.
 */
struct Turning_point
{
  std::size_t vertex;              ///< vertex index (in the `Segmentation`'s numbering)
  std::array<double, 3> position;  ///< position of the vertex
  std::size_t boundary;            ///< boundary index in the `Segmentation`
  std::size_t left_chart;          ///< left chart of the boundary
  std::size_t right_chart;         ///< right chart of the boundary
};

/*!
 * \ingroup PkgPolycubeRef
 * The monotonicity of one boundary of a `Segmentation`.
 */
struct Boundary_monotonicity
{
  /// `false` when the two charts have opposite labels (no axis is defined; such a boundary is
  /// invalid anyway and counted by `Segmentation_validity::opposite_adjacencies`).
  bool has_axis = false;
  /// the oriented boundary axis `d = dir(left label) x dir(right label)`, a unit coordinate vector.
  std::array<double, 3> axis{{0., 0., 0.}};
  /// `true` when the boundary has at most one segment.
  bool is_monotone = true;
  /// the number of maximal runs of edges with the same sign (0 when `has_axis` is `false`).
  std::size_t number_of_segments = 0;
  /// the position of this boundary's first edge sign in `Monotonicity_analysis::edge_signs`.
  std::size_t first_edge = 0;
};

/*!
 * \ingroup PkgPolycubeRef
 * The result of `compute_turning_points()`.
 */
struct Monotonicity_analysis
{
  /// one entry per boundary of the analysed `Segmentation`, in the same order.
  std::vector<Boundary_monotonicity> boundaries;
  /// the sign (`+1`, `-1`, or `0` for boundaries without axis) of every boundary edge, in the order
  /// of the concatenation of the boundaries' halfedges (`Segmentation::boundary_offset()`).
  std::vector<signed char> edge_signs;
  /// all turning points, grouped by boundary and in boundary order.
  std::vector<Turning_point> turning_points;
  /// the number of non-monotone boundaries.
  std::size_t number_of_non_monotone_boundaries = 0;

  /// returns `true` if every boundary is monotone.
  bool all_monotone() const { return number_of_non_monotone_boundaries == 0; }
  /// returns the number of turning points.
  std::size_t number_of_turning_points() const { return turning_points.size(); }
};

/// \cond SKIP_IN_MANUAL
namespace internal {
struct Turning_point_workspace
{
  std::vector<std::array<double, 2> > unary;
  std::vector<double> pairwise;
  std::vector<std::array<double, 3> > directions;
  std::vector<unsigned char> labels;
  Two_label_chain_solver solver;
};
} // namespace internal
/// \endcond

/*!
 * \ingroup PkgPolycubeRef
 * classifies the edges of every boundary of `seg` as positive or negative along the boundary axis
 * with the two-label optimisation of the paper (§3.2.1), and reports the boundaries with more than
 * one segment (non-monotone) and the joints between segments (turning points).
 *
 * For a boundary with left chart label `a` and right chart label `b` (not opposite), the axis is
 * `d = dir(a) x dir(b)`. Its edges `e_i` (unit directions `t_i` following the boundary, lengths
 * `l_i`) get a label `x_i` in {+1, -1} minimising
 * \f[ E(x) = \sum_i w_i U_i(x_i) + \sum_{i} [x_i \neq x_{i+1}]\, P_i, \f]
 * \f[ U_i(x) = 1 - \exp\left(-\tfrac12 \left(\tfrac{x\, t_i \cdot d - 1}{\sigma_u}\right)^2\right), \qquad
 *     P_i = \exp\left(-\tfrac12 \left(\tfrac{t_i \cdot t_{i+1} - 1}{\sigma_p}\right)^2\right), \f]
 * i.e. the unary term is the complement of a Gaussian of the dot product (like Eq. 2, zero for an
 * edge along `x d`) and the pairwise term a Gaussian of the dot product of consecutive edges (like
 * Eq. 3: cutting between collinear edges costs 1, at a sharp turn much less). The weight is
 * `w_i = l_i / mean edge length of the mesh` by default (`Energy_weighting::AREA_LENGTH` or `SCALE_FREE`), so that
 * very short edges weigh little, or `w_i = 1` (`Energy_weighting::NONE`, the sums as printed).
 * On an open boundary (from corner to corner) the pairs are consecutive edges; on a corner-free
 * loop the last and the first edges are consecutive too. The minimum is computed exactly by
 * dynamic programming (on a cycle, both labels of the first edge are tried).
 * A chain has `1 + #sign changes` segments, a cycle `max(1, #sign changes)`; the turning points are
 * the vertices between two consecutive edges of different signs.
 *
 * \tparam TriangleMesh, VertexPointMap the template parameters of `seg`
 * \tparam NamedParameters a sequence of \ref Polycube_namedparameters "Named Parameters"
 *
 * \param seg an up-to-date segmentation
 * \param result receives the analysis; its buffers are reused
 * \param np an optional sequence of \ref Polycube_namedparameters "Named Parameters" among the ones listed below
 *
 * \cgalNamedParamsBegin
 *   \cgalParamNBegin{turning_point_unary_sigma}
 *     \cgalParamDescription{the width \f$\sigma_u\f$ of the Gaussian of the unary term}
 *     \cgalParamType{double}
 *     \cgalParamDefault{`0.9`}
 *     \cgalParamExtra{must be positive}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{turning_point_pairwise_sigma}
 *     \cgalParamDescription{the width \f$\sigma_p\f$ of the Gaussian of the pairwise term}
 *     \cgalParamType{double}
 *     \cgalParamDefault{`1.2`}
 *     \cgalParamExtra{must be positive}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{energy_weighting}
 *     \cgalParamDescription{whether the unary terms are weighted by relative edge length}
 *     \cgalParamType{`CGAL::Polycube::Energy_weighting`}
 *     \cgalParamDefault{`Energy_weighting::AREA_LENGTH` (`SCALE_FREE` weights edge lengths the same way)}
 *   \cgalParamNEnd
 * \cgalNamedParamsEnd
 */
template <class TriangleMesh, class VertexPointMap, class NamedParameters = parameters::Default_named_parameters>
void compute_turning_points(const Segmentation<TriangleMesh, VertexPointMap>& seg, Monotonicity_analysis& result,
                            const NamedParameters& np = parameters::default_values())
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  const double sigma_u = choose_parameter(get_parameter(np, internal_np::turning_point_unary_sigma), 0.9);
  const double sigma_p = choose_parameter(get_parameter(np, internal_np::turning_point_pairwise_sigma), 1.2);
  const Energy_weighting weighting =
    choose_parameter(get_parameter(np, internal_np::energy_weighting), Energy_weighting::AREA_LENGTH);
  CGAL_precondition_msg(sigma_u > 0. && sigma_p > 0., "the turning point sigmas must be positive");

  static thread_local internal::Turning_point_workspace ws;
  const double mean_length = seg.mean_edge_length() > 0. ? seg.mean_edge_length() : 1.;

  const std::size_t nb = seg.number_of_boundaries();
  result.boundaries.assign(nb, Boundary_monotonicity());
  result.edge_signs.clear();
  result.turning_points.clear();
  result.number_of_non_monotone_boundaries = 0;

  for(std::size_t b = 0; b < nb; ++b)
  {
    Boundary_monotonicity& bm = result.boundaries[b];
    const Index_range hs = seg.boundary_halfedges(b);
    const std::size_t n = hs.size();
    bm.first_edge = result.edge_signs.size();
    const std::size_t left = seg.boundary_left_chart(b), right = seg.boundary_right_chart(b);
    const std::size_t la = seg.chart_label(left), lb = seg.chart_label(right);
    if(are_opposite_labels(la, lb))
    {
      result.edge_signs.insert(result.edge_signs.end(), n, static_cast<signed char>(0));
      continue;
    }
    bm.has_axis = true;
    const std::array<double, 3> da = label_direction(la), db = label_direction(lb);
    bm.axis = {{da[1] * db[2] - da[2] * db[1], da[2] * db[0] - da[0] * db[2], da[0] * db[1] - da[1] * db[0]}};
    const std::array<double, 3>& d = bm.axis;

    const bool cycle = seg.boundary_is_loop(b);
    ws.unary.resize(n);
    ws.pairwise.assign(n, 0.);
    ws.directions.resize(n);
    ws.labels.resize(n);
    for(std::size_t i = 0; i < n; ++i)
    {
      const std::array<double, 3>& p = seg.point(seg.halfedge_source(hs[i]));
      const std::array<double, 3>& q = seg.point(seg.halfedge_target(hs[i]));
      std::array<double, 3> t{{q[0] - p[0], q[1] - p[1], q[2] - p[2]}};
      const double len = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
      if(len > 0.)
        for(double& x : t)
          x /= len;
      ws.directions[i] = t;
      const double dot = t[0] * d[0] + t[1] * d[1] + t[2] * d[2];
      const double w = (weighting != Energy_weighting::NONE) ? len / mean_length : 1.;
      const double up = (dot - 1.) / sigma_u, un = (-dot - 1.) / sigma_u;
      ws.unary[i][0] = w * (1. - std::exp(-0.5 * up * up)); // label 0: positive
      ws.unary[i][1] = w * (1. - std::exp(-0.5 * un * un)); // label 1: negative
    }
    for(std::size_t i = 0; i < n; ++i)
    {
      if(i + 1 == n && !cycle)
        break;
      const std::array<double, 3>& t0 = ws.directions[i];
      const std::array<double, 3>& t1 = ws.directions[(i + 1) % n];
      const double z = (t0[0] * t1[0] + t0[1] * t1[1] + t0[2] * t1[2] - 1.) / sigma_p;
      ws.pairwise[i] = std::exp(-0.5 * z * z);
    }
    ws.solver.solve(ws.unary.data(), ws.pairwise.data(), n, cycle, ws.labels.data());

    std::size_t changes = 0;
    for(std::size_t i = 0; i < n; ++i)
    {
      result.edge_signs.push_back(ws.labels[i] == 0 ? static_cast<signed char>(1) : static_cast<signed char>(-1));
      const bool last = (i + 1 == n);
      if(last && !cycle)
        break;
      const std::size_t j = last ? 0 : i + 1;
      if(ws.labels[i] != ws.labels[j])
      {
        ++changes;
        const std::size_t v = seg.halfedge_target(hs[i]);
        result.turning_points.push_back(Turning_point{v, seg.point(v), b, left, right});
      }
    }
    bm.number_of_segments = cycle ? (changes == 0 ? 1 : changes) : changes + 1;
    bm.is_monotone = bm.number_of_segments <= 1;
    if(!bm.is_monotone)
      ++result.number_of_non_monotone_boundaries;
  }
}

/*!
 * \ingroup PkgPolycubeRef
 * returns the analysis of `compute_turning_points(seg, result, np)`.
 * \tparam TriangleMesh, VertexPointMap the template parameters of `seg`
 * \tparam NamedParameters a sequence of \ref Polycube_namedparameters "Named Parameters"
 * \param seg an up-to-date segmentation
 * \param np the named parameters of `compute_turning_points(seg, result, np)`
 */
template <class TriangleMesh, class VertexPointMap, class NamedParameters = parameters::Default_named_parameters>
Monotonicity_analysis compute_turning_points(const Segmentation<TriangleMesh, VertexPointMap>& seg,
                                             const NamedParameters& np = parameters::default_values())
{
  Monotonicity_analysis result;
  compute_turning_points(seg, result, np);
  return result;
}

/*!
 * \ingroup PkgPolycubeRef
 * writes the turning points of `analysis` to `os`, one per line: `x y z boundary left_chart right_chart vertex`.
 * \returns `os.good()`
 */
inline bool write_turning_points_xyz(std::ostream& os, const Monotonicity_analysis& analysis)
{
  const std::streamsize old = os.precision(17);
  for(const Turning_point& tp : analysis.turning_points)
    os << tp.position[0] << ' ' << tp.position[1] << ' ' << tp.position[2] << ' ' << tp.boundary << ' '
       << tp.left_chart << ' ' << tp.right_chart << ' ' << tp.vertex << '\n';
  os.precision(old);
  return os.good();
}

/*!
 * \ingroup PkgPolycubeRef
 * writes the turning points of `analysis` to the file `filename` in the format of
 * `write_turning_points_xyz(std::ostream&, const Monotonicity_analysis&)`
 * (the first three columns are readable as an XYZ point cloud, e.g. by MeshLab or ParaView).
 * \returns `true` on success
 */
inline bool write_turning_points_xyz(const std::string& filename, const Monotonicity_analysis& analysis)
{
  std::ofstream os(filename);
  return os && write_turning_points_xyz(os, analysis);
}

/*!
 * \ingroup PkgPolycubeRef
 * writes the turning points of `analysis` to the file `filename` as an ASCII PLY point cloud, with
 * yellow vertices (as in the paper's figures) and the properties `boundary`, `left_chart`,
 * `right_chart` and `vertex`.
 * \returns `true` on success
 */
inline bool write_turning_points_ply(const std::string& filename, const Monotonicity_analysis& analysis)
{
  std::ofstream os(filename);
  if(!os)
    return false;
  os << "ply\nformat ascii 1.0\ncomment turning points (PolyCut 3.2.1)\nelement vertex " << analysis.turning_points.size()
     << "\nproperty double x\nproperty double y\nproperty double z\n"
        "property uchar red\nproperty uchar green\nproperty uchar blue\n"
        "property uint boundary\nproperty uint left_chart\nproperty uint right_chart\nproperty uint vertex\nend_header\n";
  os.precision(17);
  for(const Turning_point& tp : analysis.turning_points)
    os << tp.position[0] << ' ' << tp.position[1] << ' ' << tp.position[2] << " 255 230 0 " << tp.boundary << ' '
       << tp.left_chart << ' ' << tp.right_chart << ' ' << tp.vertex << '\n';
  return os.good();
}

} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_TURNING_POINTS_H
