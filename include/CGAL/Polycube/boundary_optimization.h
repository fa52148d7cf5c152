// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// Boundary optimization of PolyCut §3.2.2 (Eq. 5): pairwise and corner-triplet relabeling of a
// valid labeling on an approximate PolyCube, with the chart graph kept (changes that alter it are
// rolled back).

#ifndef CGAL_POLYCUBE_BOUNDARY_OPTIMIZATION_H
#define CGAL_POLYCUBE_BOUNDARY_OPTIMIZATION_H

#include <CGAL/Polycube/Alpha_expansion.h>
#include <CGAL/Polycube/Labeling_energy.h>
#include <CGAL/Polycube/Multilabel_energy.h>
#include <CGAL/Polycube/Segmentation.h>
#include <CGAL/Polycube/internal/boundary_optimizer.h>
#include <CGAL/Polycube/internal/segmentation_face_order.h>
#include <CGAL/Polycube/label.h>
#include <CGAL/Polycube/parameters.h>
#include <CGAL/Polycube/turning_points.h>

#include <CGAL/assertions.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <boost/property_map/property_map.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

namespace CGAL {
namespace Polycube {

/// \cond SKIP_IN_MANUAL
namespace internal_np {
enum boundary_alignment_sigma_t { boundary_alignment_sigma };
enum number_of_boundary_optimization_rounds_t { number_of_boundary_optimization_rounds };
enum corner_radius_fraction_t { corner_radius_fraction };
} // namespace internal_np
namespace parameters {
CGAL_POLYCUBE_ADD_NAMED_PARAMETER(boundary_alignment_sigma_t, boundary_alignment_sigma)
CGAL_POLYCUBE_ADD_NAMED_PARAMETER(number_of_boundary_optimization_rounds_t, number_of_boundary_optimization_rounds)
CGAL_POLYCUBE_ADD_NAMED_PARAMETER(corner_radius_fraction_t, corner_radius_fraction)
} // namespace parameters
/// \endcond

/*!
 * \ingroup PkgPolycubeRef
 * What `optimize_chart_boundaries()` did.
 */
struct Boundary_optimization_result
{
  std::size_t rounds = 0;               ///< rounds run (each visits every chart pair, then every corner)
  std::size_t pairs_tried = 0;          ///< pairwise relabelings solved
  std::size_t pairs_accepted = 0;       ///< pairwise relabelings that changed faces and were kept
  std::size_t pairs_rolled_back = 0;    ///< pairwise relabelings that changed the chart graph, validity or monotonicity, undone
  std::size_t triplets_tried = 0;       ///< corner-triplet relabelings solved
  std::size_t triplets_accepted = 0;    ///< corner-triplet relabelings that changed faces and were kept
  std::size_t triplets_rolled_back = 0; ///< corner-triplet relabelings undone
  std::size_t faces_changed = 0;        ///< faces whose final label differs from the input label
  double energy_before = 0.;            ///< the §3.2.2 energy (deformed fidelity + Eq. 5 compactness) of the input labeling
  double energy_after = 0.;             ///< the same energy of the output labeling
  /// the length-weighted mean of \f$e \cdot d\f$ over the boundary edges of the input labeling, on the
  /// deformed surface (1: every boundary edge along its target orientation)
  double alignment_before = 0.;
  double alignment_after = 0.;          ///< the same for the output labeling
  bool valid = false;                   ///< the output labeling is valid
  bool all_monotone = false;            ///< every boundary of the output labeling is monotone
  double time = 0.;                     ///< seconds spent
};


/*!
 * \ingroup PkgPolycubeRef
 * improves the alignment of the chart boundaries of a labeling with their target orientations, on an
 * approximate PolyCube of it, while keeping the chart topology: the boundary optimization of
 * PolyCut (§3.2.2, Eq. 5).
 *
 * <b>Energy.</b> The energy of Eq. 1, with both terms computed on the deformed surface
 * `deformed_points`: the fidelity of Eq. 2 with the deformed face normals (and the weights of
 * `energy_weighting`, from the deformed areas), and the compactness of Eq. 5,
 * \f$C_{pq} = 1 - e^{-\frac12 ((e_{pq} \cdot d - 1) / \sigma)^2}\f$, paid (times `c` and the deformed
 * edge weight) on each edge whose two faces have different labels. \f$e_{pq}\f$ is the unit
 * direction of the edge on the deformed surface, oriented as in §3.2.1 (`compute_turning_points()`):
 * the face of the left chart's label on its left. \f$d\f$ is the target orientation of the boundary
 * between the two labels: its axis \f$\pm\, dir(left) \times dir(right)\f$, the sign chosen so that the
 * boundary, walked from its start corner to its end corner with its left chart on the left, runs
 * along \f$d\f$ on the deformed surface. So a straight boundary along its PolyCube edge costs nothing,
 * a jagged or slanted one pays for every edge that deviates.
 *
 * <b>Relabeling.</b> In each round, every pair of charts sharing a boundary is relabeled by graph cut
 * (`Alpha_expansion` over a `Multilabel_energy` of its active faces): the faces of the two charts are
 * active, except those having a vertex on one of their other boundaries (fixed), and only the two
 * chart labels are allowed; when two charts share several boundaries, each face follows the target
 * orientation of the nearest one. Then every corner of valence 3: the faces of its three charts whose
 * deformed centroid lies within `corner_radius_fraction` times the (deformed) length of the shortest
 * boundary incident to the corner, reached from the corner through such faces, are active (those
 * touching a fourth chart stay fixed), with only the three labels allowed. With three labels the
 * per-edge table of Eq. 5 is not always a metric (a non-submodular expansion move); the largest
 * violation of the triangle inequality of each table is added to its off-diagonal entries.
 * After each relabeling that changes faces, the segmentation is analysed (`Segmentation`,
 * `compute_turning_points()` on the input geometry): the change is kept only if the charts, their
 * adjacency (as the list of boundaries between chart pairs) and the corners (as the sets of charts
 * around them) are unchanged, and the labeling stays valid and all-monotone if it was, with no more
 * turning points and no more collapsing triangles (faces that degenerate in the exact PolyCube, see
 * `hill_climb()`); otherwise it is rolled back. Rounds stop when one keeps no change.
 *
 * \tparam TriangleMesh a model of `FaceListGraph` and `HalfedgeListGraph`
 * \tparam NamedParameters a sequence of \ref Polycube_namedparameters "Named Parameters"
 * \param tm a closed triangle mesh
 * \param labels the labeling (one label per face index, typically valid and all-monotone, from
 *        `hill_climb()`), replaced by the result
 * \param deformed_points the approximate PolyCube: one position per vertex index, for example the
 *        first `num_vertices(tm)` points of `Polycube_deformation_result::points` of
 *        `compute_polycube_deformation()`
 * \param np an optional sequence of \ref Polycube_namedparameters "Named Parameters" among the ones listed below
 * \cgalNamedParamsBegin
 *   \cgalParamNBegin{compactness}
 *     \cgalParamDescription{the factor `c` of Eq. 1, applied to the Eq. 5 term}
 *     \cgalParamType{double}
 *     \cgalParamDefault{`3`}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{boundary_alignment_sigma}
 *     \cgalParamDescription{\f$\sigma\f$ of Eq. 5. The paper gives no value; the default is the \f$\sigma\f$ of
 *       the compactness of Eq. 3, for which a boundary edge at 25 degrees from its orientation costs
 *       0.08, at 45 degrees 0.5 and at 90 degrees 1}
 *     \cgalParamType{double}
 *     \cgalParamDefault{`0.25`}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{number_of_boundary_optimization_rounds}
 *     \cgalParamDescription{the maximal number of rounds (pairs, then corners)}
 *     \cgalParamType{std::size_t}
 *     \cgalParamDefault{`3`}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{corner_radius_fraction}
 *     \cgalParamDescription{the radius of a corner's window, as a fraction of the length of its shortest incident boundary}
 *     \cgalParamType{double}
 *     \cgalParamDefault{`1/3` (the paper's)}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{fidelity_sigma, energy_weighting}
 *     \cgalParamDescription{as for `Labeling_energy` (Eq. 2, weights)}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{turning_point_unary_sigma, turning_point_pairwise_sigma}
 *     \cgalParamDescription{passed to `compute_turning_points()` for the monotonicity checks}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{vertex_point_map}
 *     \cgalParamDescription{a property map associating points to the vertices of `tm` (the input geometry, on which validity and monotonicity are checked)}
 *     \cgalParamDefault{`boost::get(CGAL::vertex_point, tm)`}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{vertex_index_map}
 *     \cgalParamDescription{a property map associating to each vertex of `tm` a unique index in `[0, num_vertices(tm))`, the index of `deformed_points`}
 *     \cgalParamDefault{an automatically indexed internal map}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{face_index_map}
 *     \cgalParamDescription{a property map associating to each face of `tm` a unique index in `[0, num_faces(tm))`, the index of `labels`}
 *     \cgalParamDefault{an automatically indexed internal map}
 *   \cgalParamNEnd
 * \cgalNamedParamsEnd
 * \returns the counts (pairs and triplets tried, kept, rolled back), the faces changed, the energy
 *          and the alignment before and after, the final verdicts and the time
 * \pre `CGAL::is_triangle_mesh(tm)`, `CGAL::is_closed(tm)`, `labels.size() == num_faces(tm)`,
 *      `deformed_points.size() >= num_vertices(tm)`.
 */
template <typename TriangleMesh, typename NamedParameters = parameters::Default_named_parameters>
Boundary_optimization_result optimize_chart_boundaries(const TriangleMesh& tm, std::vector<std::size_t>& labels,
                                                       const std::vector<std::array<double, 3> >& deformed_points,
                                                       const NamedParameters& np = parameters::default_values())
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  typedef typename boost::graph_traits<TriangleMesh>::vertex_descriptor vertex_descriptor;
  const auto t0 = std::chrono::steady_clock::now();

  CGAL_precondition(labels.size() == static_cast<std::size_t>(num_faces(tm)));
  CGAL_precondition(deformed_points.size() >= static_cast<std::size_t>(num_vertices(tm)));
  const double c = choose_parameter(get_parameter(np, internal_np::compactness), 3.);
  const double sigma = choose_parameter(get_parameter(np, internal_np::boundary_alignment_sigma), 0.25);
  const std::size_t rounds =
    choose_parameter(get_parameter(np, internal_np::number_of_boundary_optimization_rounds), std::size_t(3));
  const double radius_fraction = choose_parameter(get_parameter(np, internal_np::corner_radius_fraction), 1. / 3.);
  CGAL_precondition(c >= 0. && sigma > 0. && radius_fraction > 0.);

  auto vpm = choose_parameter(get_parameter(np, CGAL::internal_np::vertex_point), get_const_property_map(CGAL::vertex_point, tm));
  typedef Segmentation<TriangleMesh, decltype(vpm)> Seg;
  Seg seg(tm, vpm);
  // the optimizer works in the segmentation's face order; `labels` follows the face index map of `np`
  auto fim = CGAL::get_initialized_face_index_map(tm, np);
  const internal::Segmentation_face_order order(seg, fim);
  std::vector<std::size_t> segmentation_index(order.index.size());
  for(std::size_t i = 0; i < order.index.size(); ++i)
    segmentation_index[order.index[i]] = i;
  typedef typename boost::graph_traits<TriangleMesh>::face_descriptor face_descriptor;
  typedef internal::Segmentation_face_index_map<face_descriptor, decltype(fim)> Seg_fim;
  const Seg_fim seg_fim{&segmentation_index, fim};

  // the fidelity (Eq. 2) and its weights on the deformed surface, indexed like the segmentation
  auto vim = CGAL::get_initialized_vertex_index_map(tm, np);
  typedef internal::Deformed_point_map<vertex_descriptor, decltype(vim)> Dmap;
  const Dmap dmap{&deformed_points, vim};
  typedef CGAL::Named_function_parameters<Dmap, CGAL::internal_np::vertex_point_t, NamedParameters> With_points;
  const Labeling_energy deformed_energy(
    tm, CGAL::Named_function_parameters<Seg_fim, CGAL::internal_np::face_index_t, With_points>(seg_fim, With_points(dmap, np)));

  std::vector<internal::Bo_vec> dpos(seg.number_of_vertices());
  for(std::size_t v = 0; v < dpos.size(); ++v)
    dpos[v] = deformed_points[static_cast<std::size_t>(get(vim, seg.vertex(v)))];
  internal::Boundary_optimizer<Seg, NamedParameters> opt(seg, deformed_energy, dpos, c, sigma, radius_fraction, np);
  Boundary_optimization_result res;
  std::vector<std::size_t> seg_labels = order.labels(labels);
  opt.run(seg_labels, rounds, res);
  order.unorder(seg_labels, labels);
  res.time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_BOUNDARY_OPTIMIZATION_H
