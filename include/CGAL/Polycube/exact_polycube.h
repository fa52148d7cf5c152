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

#include <CGAL/Polycube/Segmentation.h>
#include <CGAL/Polycube/polycube_deformation.h>
#include <CGAL/Polycube/turning_points.h>
#include <CGAL/Polycube/internal/chart_handles.h>
#include <CGAL/Polycube/internal/collapsed_triangles.h>
#include <CGAL/Polycube/internal/deformation_corner_repair.h>
#include <CGAL/Polycube/internal/deformation_hard_planarity.h>
#include <CGAL/Polycube/internal/deformation_last_repairs.h>
#include <CGAL/Polycube/internal/deformation_straight_boundaries.h>
#include <CGAL/Polycube/internal/polycube_chart_polygons.h>
#include <CGAL/Polycube/internal/realizability_repair.h>
#include <CGAL/Polycube/internal/segmentation_face_order.h>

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
#include <type_traits>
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
  std::size_t flipped_triangles = 0;                  ///< surface triangles whose PolyCube normal does not point along their label (exact predicate) or whose image is degenerate (doubled area below 1e-10 times its longest edge squared), after untangling
  std::size_t flipped_tetrahedra_before_untangling = 0; ///< the same count right after hard planarity
  std::size_t flipped_triangles_before_untangling = 0;  ///< the same count right after hard planarity
  double max_planarity_deviation = 0;                 ///< max over charts of the spread of the axis coordinate, relative to the bbox diagonal
  std::size_t iterations = 0;                         ///< soft planarity passes done (plus 1 for the hard solve)
  std::size_t charts = 0;                             ///< charts of the labeling
  std::size_t split_edges = 0;                        ///< interior edges with both ends on the surface split
  std::size_t split_tetrahedra = 0;                   ///< tetrahedra with 2 or more surface facets, split through their interior facets
  std::size_t split_facets = 0;                       ///< interior facets with three surface points split at their centroid (the tetrahedra with 2 or more surface facets among them), so that none lies flat on a chart plane
  std::size_t order_violations = 0;                   ///< chart pairs whose order along their axis could not be kept
  std::size_t untangling_moves = 0;                   ///< outer iterations (decreases of the barrier parameter) of the untangling
  std::size_t fixed_flat_elements = 0;                ///< tetrahedra and triangles that the chart planes force flat (cannot be untangled)
  std::size_t relabeled_faces = 0;                    ///< faces whose label differs from the input's in `labels`: relabeled at chart corners, in merged charts, away from collapsing triangles or for realizability
  std::size_t merged_charts = 0;                      ///< small charts whose PolyCube face could not be embedded, merged into a neighbour (their faces count in `relabeled_faces`)
  bool surface_self_intersects = false;                ///< tested when inverted tetrahedra remain but no triangle is inverted: the PolyCube surface intersects itself
  std::size_t invalid_chart_polygons = 0;             ///< charts whose PolyCube face (the polygon through its corners) is not simple and counterclockwise, or has a hole outside its outer loop or inside another hole, after hard planarity and untangling
  std::size_t straightened_boundary_vertices = 0;     ///< chart-boundary vertices placed on their PolyCube edge by arc length (0 when that step did not help)
  std::size_t enforced_side_orders = 0;              ///< plane orders required by the chart sides enforced after the first hard solve (0: not asked, not needed or not better; see `enforce_side_orders`)
  std::size_t realizability_moves = 0;               ///< relabelings made by `repair_unrealizable_labeling` (their faces count in `relabeled_faces`)
  std::size_t local_moves = 0;                       ///< vertices moved by the last greedy clean-up of the inverted elements
  std::size_t unfolded_sides = 0;                    ///< chart sides whose vertices were out of order along their PolyCube edge after the untangling, placed again by arc length
  std::size_t refined_edges = 0;                     ///< interior edges of tetrahedra inverted after the untangling split at a new vertex (midpoint in the input), each kept when fewer tetrahedra around it are inverted; counted in `tets`
  std::size_t collapsed_edges = 0;                   ///< edges of tetrahedra inverted after the edge splits collapsed into one of their ends, removing an interior vertex, each when the input stays positive and fewer tetrahedra of its star are inverted; counted in `tets`
  std::size_t tetrahedron_flips = 0;                 ///< flips (2-3 flips of an interior facet, removals of an interior edge with a new triangulation of its ring) of tetrahedra inverted after the cavities were filled again, each with its new tetrahedra positive in the input and fewer of them inverted in the PolyCube, some followed by greedy moves of the vertices around them; the connectivity of `tets` changes, its points stay
  std::size_t refilled_cavities = 0;                 ///< cavities around tetrahedra inverted after the edge splits and collapses (the stars of a few neighbouring interior vertices: one, two, three, or an interior vertex with its interior neighbours within one or two steps) filled again by a cone from one new vertex, placed at the centre of its kernel in the input and in the PolyCube; when no such set does it, the stars of sets with a surface vertex (a surface vertex of the tetrahedron, or one of its vertices with a neighbour), whose surface triangles stay; counted in `tets`
  std::size_t reembedded_charts = 0;                  ///< charts with inverted triangles after the untangling embedded again in their PolyCube face (mean value weights on the input, boundary kept or placed by arc length), the volume untangled with the surface fixed; kept when that leaves fewer inverted elements
  std::size_t locally_relabeled_faces = 0;           ///< faces alone in their chart at a corner, inverted after the untangling, relabeled with their vertices snapped to the planes of their new charts (they count in `relabeled_faces`)
  std::size_t fan_relabeled_faces = 0;               ///< faces around a boundary vertex of an inverted triangle, relabeled after the untangling to the chart across the boundary (they count in `relabeled_faces`)
  std::size_t contradictory_chart_sides = 0;         ///< chart sides whose required plane order contradicts others (a cycle of orders) after the first hard solve: the labeling cannot realize them
  std::size_t charts_with_handles = 0;               ///< charts of `labels` of genus > 0 (possible on inputs of genus > 0): no plane embeds them, so their triangles cannot all be untangled
  bool untangling_time_limit_reached = false;         ///< the untangling stopped at `untangling_time_limit` (wall clock)
  bool untangling_work_limit_reached = false;         ///< the untangling stopped at `untangling_work_limit`
  std::vector<std::size_t> labels;                    ///< the labeling of the PolyCube: the input labels, with the faces relabeled at corners
  double bbox_diagonal = 0;                           ///< of the input
  std::vector<std::string> warnings;                  ///< e.g. inverted elements left (each a sentence)
  double time_tet_mesh = 0;   ///< seconds spent in TetGen and the tet-mesh preparation
  double time_deformation = 0; ///< seconds spent in the deformation
};



/*!
 * \ingroup PkgPolycubeRef
 * computes an exact PolyCube of `tm` for the labeling `labels` (§4 of the paper): the interior is
 * tetrahedralized (TetGen, surface kept, then interior edges with both ends on the surface and
 * interior facets with three surface points are split, the latter splitting the tetrahedra with
 * two or more surface facets), deformed by the iterations of §3.2.2 with
 * soft planarity terms, then solved once more with hard planarity by variable elimination (the
 * points of each chart share one unknown for the coordinate of its axis, so every chart is exactly
 * planar; this solve keeps the edge vectors of the soft solution as close as possible, i.e. Eq. 4
 * with identity rotations on the soft result). The order of the chart planes is kept: a boundary
 * between two charts runs along the third axis in the direction it has on the input, and the planes
 * through its end corners are ordered accordingly; a hole of a chart stays inside its outer loop
 * (along each in-plane axis, the hole's lowest and highest planes lie between the outer loop's, as
 * on the input); two charts of opposite labels of one axis joined through the volume (a
 * tetrahedron edge, or two through an interior vertex, going down along that axis in the soft
 * solution from the chart of positive label to the other) keep their order, so that the volume
 * between them keeps a positive thickness; plus the orders of the soft solution that do not
 * contradict these.
 *
 * Inverted tetrahedra and triangles are counted with exact orientation predicates and, when there
 * are any, untangled: the regularized barrier energy of Garanzha et al. ("Foldover-free maps in 50
 * lines of code", 2021) of the map from the input elements to the PolyCube elements (tetrahedra, and
 * surface triangles projected on their chart plane) is minimized with a decreasing regularization,
 * first with the chart planes free (the lowest and highest of each axis fixed). When some PolyCube
 * face is not a valid polygon after the hard solve, the orders that the chart sides require are
 * analysed: each side (between two corners) runs along an axis in the direction that the convexity
 * of its edge and the orientation of its chart fix, so the planes through its end corners must be
 * ordered. Sides whose orders form a cycle cannot be realized by the labeling
 * (`Polycube_result::contradictory_chart_sides`). With `enforce_side_orders`, the plane offsets
 * closest to the hard solution that satisfy the other orders are computed and the other unknowns
 * solved again with them, when that leaves fewer invalid faces. When a face's hole lies outside it
 * after the hard solve (its planes crossed those of its outer loop), the orders that keep each hole
 * inside its outer loop (the hole's lowest and highest planes along each in-plane axis inside the
 * outer loop's, as on the input) are enforced too. When the enforcement leaves every face valid,
 * the first untangling leaves the planes where they are (one moving them takes the faces back
 * across each other). Then, as in §4 of
 * the paper, each chart whose PolyCube face (the polygon through its corners, which are the
 * intersections of the chart planes) is simple and counterclockwise gets its boundary vertices
 * placed on the PolyCube edges by arc length on the input, and fixed; the untangling runs again
 * with the planes and these boundaries kept, moving the unknowns within three rings of the
 * inverted elements (the chart interiors in their planes and the volume). This is kept unless it
 * leaves more inverted elements (it also runs when none is inverted: the boundaries become straight
 * and nearly degenerate elements are spread out).
 *
 * Before any solve, triangles that collapse in every exact PolyCube of the labeling (their three
 * vertices on the plane of one chart of another axis) are relabeled away, validity and monotonicity
 * kept; this clean-up runs again after every repair of the labeling below. When, after the merges
 * of small charts below, PolyCube faces are still not valid polygons and
 * `repair_unrealizable_labeling` is on, the labeling is relabeled around the sides whose orders
 * contradict each other and the charts whose loops do not turn as a polygon's (measured on the
 * input): a small chart absorbed, one ring of faces moved across the side, or the side flipped,
 * along the better of two greedy paths (one keeps the labeling valid at every move, the other may
 * pass through invalid labelings and ends at the best valid one it met).
 * These moves are undone unless the next hard solve leaves fewer invalid PolyCube faces.
 *
 * When inverted triangles remain, the labeling is repaired and the hard solve and the untangling
 * run again (`number_of_corner_repairs` times at most): small charts (at most 50 faces, or 0.2 % of
 * the faces) whose PolyCube face is not a valid polygon are merged into a neighbour when the
 * segmentation stays valid (every chart with four or more neighbours, corners of valence 3, no
 * opposite labels at a vertex), and a face alone in its chart around a corner, which cannot span a
 * 270 degree corner, is relabeled to a neighbouring chart (the chart graph kept; the inverted face
 * first, one face per corner). The round with the
 * fewest inverted elements is kept; its labeling is `Polycube_result::labels`. When elements stay
 * inverted, a greedy pass moves each free vertex of an inverted element toward the centroid of its
 * neighbours, or to the best point of a line through it (a free axis, toward that centroid, the
 * gradient of an inverted element), or by a relaxation on the half-spaces of its star, along its
 * free axes (the chart planes stay), when that leaves fewer inverted elements around it, then
 * paired moves (a vertex moved where its inverted element is positive, the vertices of the elements
 * this inverts then moved) (`Polycube_result::local_moves`). A chart side whose vertices were left out of order
 * along its PolyCube edge (folded back past a corner: the triangles on both sides of it are then
 * inverted together, which no single vertex move repairs) is also placed again on its edge by arc
 * length before the greedy pass; this is kept when it ends with fewer inverted elements than the
 * greedy pass alone (`Polycube_result::unfolded_sides`). Faces alone in their chart at a corner
 * that are still inverted then are relabeled as in a repair round, their vertices snapped to the
 * planes of their new charts, and the greedy pass runs again, when that leaves fewer inverted
 * elements (`Polycube_result::locally_relabeled_faces`). Triangles still inverted next to a chart
 * boundary then have the faces of one chart around one of their boundary vertices relabeled to the
 * chart across that boundary (the side moves across the vertex: e.g. the vertex next to a corner
 * is folded back past it because the chart across cannot span its corner sector with its few
 * triangles there), or one of them to the label across one of its edges; a relabeling is tried
 * when the chart graph stays the same, no opposite labels meet and no new defect appears, its
 * vertices are snapped to their new planes and the greedy pass runs again; the first that leaves
 * fewer inverted elements is kept, up to 8 rounds (`Polycube_result::fan_relabeled_faces`). A chart that still has inverted
 * triangles, and whose PolyCube face is a valid polygon, is then embedded again as in §4 of the
 * paper: its interior vertices at the mean value combination (weights measured on the input) of
 * their neighbours, with its boundary kept, or its sides out of order placed by arc length, or all
 * of its sides placed by arc length (the variant without inverted triangles in the chart with the
 * fewest in its neighbours); the charts embedded again stay fixed while the other charts (in their
 * planes) and the volume are untangled around them and the greedy pass runs; this is kept when it
 * leaves fewer inverted elements (`Polycube_result::reembedded_charts`). Tetrahedra still inverted have interior
 * edges split at a new vertex (midpoint in the input), each kept when fewer tetrahedra around the
 * edge are inverted, and the greedy pass runs again (`Polycube_result::refined_edges`; `tets`
 * includes the new points and tetrahedra). Tetrahedra inverted after that have an edge collapsed
 * into one of its ends, which removes an interior vertex: the other tetrahedra of its star take that
 * end in its place, in the input and in the PolyCube; a collapse is made when the input tetrahedra
 * stay positive (the star is then the same ball, cut anew) and fewer tetrahedra of the star are
 * inverted in the PolyCube, and the greedy pass runs again (`Polycube_result::collapsed_edges`;
 * `tets` no longer has the removed points). Tetrahedra inverted after that have a few
 * neighbouring interior vertices removed together (one, two, three in a triangle or a path, then an
 * interior vertex with its interior neighbours within one or two steps, at most 12), and the union of their stars (a cavity whose
 * boundary must be one sphere) filled again by the cone from one new vertex, placed in the input
 * and in the PolyCube at the centre of the kernel of the cavity's boundary (the point farthest
 * inside the planes of its faces, an exact linear program); this is made when the input cone is
 * positive and the PolyCube cone has fewer inverted tetrahedra than the cavity, and the greedy pass
 * runs again (`Polycube_result::refilled_cavities`). When no such set of interior vertices does it,
 * the stars of a surface vertex of the tetrahedron, or of one of its vertices with a neighbour when
 * one of the two is on the surface, are tried the same way: their surface vertices and triangles
 * stay on the cavity's boundary, and the cone's vertex is a new one when the set has no interior
 * vertex. Tetrahedra inverted after that are flipped
 * away with their vertices kept: the 2-3 flip of one of their interior facets, or the removal of
 * one of their interior edges with a new triangulation of its ring (3-2, 4-4, ... flips), made when
 * the new tetrahedra are positive in the input (they then fill the same region: the input stays a
 * valid mesh with the same surface triangles) and fewer of them are inverted in the PolyCube; else
 * two flips that together leave fewer inverted, or, when at most 8 tetrahedra are inverted, a flip
 * around one followed by greedy moves of the vertices around it; the greedy pass runs again
 * (`Polycube_result::tetrahedron_flips`).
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
 *   \cgalParamNBegin{approximate_polycube}
 *     \cgalParamDescription{the result of `compute_polycube_deformation()` on `tm` (with the same `tetgen_switches`):
 *                           its tetrahedral mesh is reused instead of running TetGen again (its deformed points are not)}
 *     \cgalParamType{`const Polycube_deformation_result*`}
 *     \cgalParamDefault{`nullptr`}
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
 *   \cgalParamNBegin{number_of_untangling_inner_iterations}
 *     \cgalParamDescription{maximal number of iterations of the minimization (L-BFGS) in each outer iteration of the
 *                           untangling}
 *     \cgalParamType{unsigned int}
 *     \cgalParamDefault{`50`}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{untangling_stall_iterations}
 *     \cgalParamDescription{the untangling stops after this many outer iterations at a small barrier parameter
 *                           without fewer inverted elements (elements that cannot be untangled keep det J slightly
 *                           below 0)}
 *     \cgalParamType{unsigned int}
 *     \cgalParamDefault{`4`}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{untangling_work_limit}
 *     \cgalParamDescription{number of element evaluations (elements in the energy times evaluations of the energy)
 *                           after which the untangling stops, over all its runs; a deterministic limit
 *                           (the default takes 10-15 s on a 2-core machine of 2026)}
 *     \cgalParamType{double}
 *     \cgalParamDefault{`1.2e8`}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{enforce_side_orders}
 *     \cgalParamDescription{whether the plane orders required by the chart sides are enforced after the hard solve
 *                           (see above; measured on the shared meshes: fewer invalid PolyCube faces after the hard
 *                           solve, but about as many inverted elements in the end; with the holes' orders, see
 *                           above)}
 *     \cgalParamType{bool}
 *     \cgalParamDefault{`false`}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{repair_unrealizable_labeling}
 *     \cgalParamDescription{whether, when PolyCube faces are still not valid polygons after the hard solve and the
 *                           merges of small charts, the labeling is relabeled around the chart sides whose plane orders
 *                           contradict each other and the charts whose loops do not turn as a polygon's (measured on the
 *                           input): a small chart (at most 1/40 of the faces) absorbed, one ring of faces moved across
 *                           the side, or the side flipped, each kept when the labeling stays valid and gets more
 *                           realizable. Boundaries may become non-monotone. The moves are undone unless the next hard
 *                           solve leaves fewer invalid PolyCube faces (see `bench/RESULTS.md`)}
 *     \cgalParamType{bool}
 *     \cgalParamDefault{`true`}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{untangling_time_limit}
 *     \cgalParamDescription{seconds (wall clock) after which the untangling stops, over all its runs: a safety
 *                           limit, which makes the result depend on the machine when it is reached}
 *     \cgalParamType{double}
 *     \cgalParamDefault{`60`}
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
 * \throws Deformation_error when the labels do not match the faces, a solve fails or `approximate_polycube` is
 *         not one of `tm`
 */
template <class TriangleMesh, class NamedParameters = parameters::Default_named_parameters>
Polycube_result compute_exact_polycube(const TriangleMesh& tm, const std::vector<std::size_t>& labels,
                                       const NamedParameters& np = parameters::default_values())
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  typedef std::chrono::steady_clock Clock;
  const std::string switches = internal::tetgen_switches_of(np, internal::default_tetgen_switches());
  const unsigned int n_def = choose_parameter(get_parameter(np, internal_np::number_of_deformation_iterations), 0u);
  const unsigned int n_soft = choose_parameter(get_parameter(np, internal_np::number_of_planarity_iterations), 5u);
  const double w_soft = choose_parameter(get_parameter(np, internal_np::soft_planarity_weight), 1.0);
  const unsigned int n_untangle = choose_parameter(get_parameter(np, internal_np::number_of_untangling_iterations), 200u);
  const unsigned int n_untangle_inner =
    choose_parameter(get_parameter(np, internal_np::number_of_untangling_inner_iterations), 50u);
  const unsigned int n_untangle_stall = choose_parameter(get_parameter(np, internal_np::untangling_stall_iterations), 4u);
  const bool verbose = choose_parameter(get_parameter(np, ::CGAL::internal_np::verbose), false);
  const unsigned int n_repairs = choose_parameter(get_parameter(np, internal_np::number_of_corner_repairs), 3u);
  const double untangle_seconds = choose_parameter(get_parameter(np, internal_np::untangling_time_limit), 60.);
  const double untangle_work = choose_parameter(get_parameter(np, internal_np::untangling_work_limit), 1.2e8);
  const bool enforce_orders = choose_parameter(get_parameter(np, internal_np::enforce_side_orders), false);
  const bool repair_realizability =
    choose_parameter(get_parameter(np, internal_np::repair_unrealizable_labeling), true);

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
  // the untangler's settings for `max_outer_iterations` outer iterations, `work` element evaluations
  // and `seconds` of wall clock
  const auto untangler_settings = [&](unsigned int max_outer_iterations, double work, double seconds) {
    internal::Foldover_free_untangler::Settings fs;
    fs.max_outer_iterations = max_outer_iterations;
    fs.max_inner_iterations = n_untangle_inner;
    fs.stall_iterations = n_untangle_stall;
    fs.max_work = work;
    fs.max_seconds = seconds;
    if(verbose)
      fs.log = &std::cerr;
    return fs;
  };
  // the tetrahedral mesh of an approximate PolyCube of the same surface is reused (no TetGen run)
  const Polycube_deformation_result* approximate = choose_parameter(
    get_parameter(np, internal_np::approximate_polycube), static_cast<const Polycube_deformation_result*>(nullptr));
  if(approximate != nullptr)
  {
    if(approximate->tets.number_of_surface_points != points.size() || approximate->tets.points.size() < points.size())
      throw Deformation_error("the approximate PolyCube passed to compute_exact_polycube() is not one of this mesh");
    for(std::size_t v = 0; v < points.size(); ++v)
      if(approximate->tets.points[v] != points[v])
        throw Deformation_error("the approximate PolyCube passed to compute_exact_polycube() is not one of this mesh");
    res.tets = approximate->tets;
    res.split_edges = approximate->split_edges;
    res.split_tetrahedra = approximate->split_tetrahedra;
    res.split_facets = approximate->split_facets;
  }
  else
  {
    res.tets = tetrahedralize_surface(points, tris, switches);
    const internal::Tet_preparation_statistics st = internal::prepare_tetrahedral_mesh(res.tets, tris);
    res.split_edges = st.split_edges;
    res.split_tetrahedra = st.split_tetrahedra;
    res.split_facets = st.split_facets;
  }
  const auto t1 = Clock::now();
  if(verbose)
    std::cerr << "polycube: " << res.tets.tetrahedra.size() << " tetrahedra, " << res.tets.points.size() << " points ("
              << res.split_edges << " edges, " << res.split_facets << " facets and " << res.split_tetrahedra
              << " tetrahedra split"
              << (approximate ? ", from the approximate PolyCube" : "") << ")" << std::endl;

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
  const auto t_untangle = Clock::now();
  double work_done = 0.;
  std::size_t best_inverted = std::size_t(-1), best_merged = 0, best_straightened = 0;
  const std::size_t small_chart_faces = std::max<std::size_t>(50, tris.size() / 500);
  // repairs of the labeling must not make it less valid or less monotone (paper's rules, on the
  // input geometry of `tm`: the vertex points and face indices of `np`)
  const auto vpm = choose_parameter(get_parameter(np, ::CGAL::internal_np::vertex_point),
                                    get_const_property_map(CGAL::vertex_point, tm));
  Segmentation<TriangleMesh, typename std::decay<decltype(vpm)>::type> seg(tm, vpm);
  const internal::Segmentation_face_order seg_order(seg, CGAL::get_initialized_face_index_map(tm, np));
  auto labeling_defects = [&seg, &seg_order](const std::vector<std::size_t>& l) {
    seg.update(seg_order.labels(l));
    const Monotonicity_analysis mono = compute_turning_points(seg);
    return (seg.is_valid() ? 0 : std::size_t(1) << 32) + mono.number_of_non_monotone_boundaries;
  };
  // relabels the triangles that collapse in any exact PolyCube of `l` (all three vertices on one
  // plane group of another axis, internal/collapsed_triangles.h), validity and monotonicity kept;
  // returns the number of faces changed
  auto remove_collapsing = [&](std::vector<std::size_t>& l) -> std::size_t {
    std::vector<std::size_t> sl = seg_order.labels(l);
    const internal::Collapse_cleanup_result c = internal::remove_collapsing_triangles(seg, sl, np);
    if(verbose && c.before > 0)
      std::cerr << "polycube: collapsing triangles " << c.before << " -> " << c.after << ", " << c.relabeled_faces
                << " faces relabeled, " << std::chrono::duration<double>(Clock::now() - t1).count() << " s" << std::endl;
    if(c.relabeled_faces > 0)
      seg_order.unorder(sl, l);
    return c.relabeled_faces;
  };
  // the labeling may come with collapsing triangles (e.g. from the boundary optimization)
  remove_collapsing(work_labels);
  std::size_t input_defects = labeling_defects(work_labels);
  const internal::Labeling_acceptance no_new_defects = [&](const std::vector<std::size_t>& l) {
    return labeling_defects(l) <= input_defects;
  };
  std::vector<internal::Vec3> best_points;
  std::vector<std::size_t> best_labels;
  // small charts whose PolyCube face is not a valid polygon right after the hard solve are merged
  // into a neighbour before any untangling (each merge is followed by a new hard solve)
  bool realizability_tried = false;
  unsigned int realizability_round = 0;
  std::size_t invalid_before_realizability = 0, defects_before_realizability = 0;
  std::vector<std::size_t> labels_before_realizability;
  // the last hard solve and its labels: the first round below starts from it when the labels did
  // not change since
  internal::Planar_untangled hard;
  std::vector<std::size_t> hard_labels;
  for(unsigned int pre = 0; pre < n_repairs + (realizability_tried ? 1u : 0u); ++pre)
  {
    const internal::Chart_decomposition wcd = internal::compute_charts(tris, work_labels);
    hard = internal::hard_planar_solve(res.tets, def, wcd, tris, points, work_labels, u, diag, nullptr, enforce_orders);
    hard_labels = work_labels;
    const std::vector<std::size_t> invalid = internal::invalid_chart_polygons(wcd, tris, hard.points, points.size(), 1e-9 * diag);
    if(realizability_tried && res.realizability_moves > 0 && pre == realizability_round && invalid.size() >= invalid_before_realizability)
    {
      // the measure of realizability can be wrong (e.g. bumps on a face): the moves are undone
      // unless the hard solve has fewer invalid PolyCube faces after them
      if(verbose)
        std::cerr << "polycube: hard solve: " << invalid.size() << " chart polygons invalid after the relabelings for realizability: undone" << std::endl;
      work_labels.swap(labels_before_realizability);
      input_defects = defects_before_realizability;
      res.realizability_moves = 0;
      break;
    }
    const std::size_t merged = internal::merge_small_charts(tris, work_labels, invalid, small_chart_faces, points.size(), no_new_defects);
    if(merged > 0)
      remove_collapsing(work_labels);
    if(verbose)
      std::cerr << "polycube: hard solve: " << invalid.size() << " chart polygons invalid, "
                << hard.flipped_tetrahedra_before_untangling << " tetrahedra and " << hard.flipped_triangles_before_untangling
                << " triangles inverted, " << merged << " small charts merged, " << std::chrono::duration<double>(Clock::now() - t1).count() << " s"
                << std::endl;
    if(merged == 0 && !realizability_tried && repair_realizability && !invalid.empty())
    {
      // PolyCube faces that are not valid polygons remain: moves around the sides the chart planes
      // cannot realize, kept when the labeling stays valid (its boundaries may become
      // non-monotone), then a new hard solve; the later repairs compare with the result
      realizability_tried = true;
      realizability_round = pre + 1;
      invalid_before_realizability = invalid.size();
      labels_before_realizability = work_labels;
      defects_before_realizability = input_defects;
      const internal::Labeling_acceptance valid = [&seg, &seg_order](const std::vector<std::size_t>& l) {
        seg.update(seg_order.labels(l));
        return seg.is_valid();
      };
      res.realizability_moves = internal::repair_unrealizable_labeling(tris, points, work_labels, valid);
      if(verbose)
        std::cerr << "polycube: " << res.realizability_moves << " relabelings for realizability, "
                  << std::chrono::duration<double>(Clock::now() - t1).count() << " s" << std::endl;
      if(res.realizability_moves > 0)
      {
        remove_collapsing(work_labels);
        input_defects = labeling_defects(work_labels);
        continue;
      }
    }
    if(merged == 0)
      break;
    res.merged_charts += merged;
  }
  for(unsigned int round = 0;; ++round)
  {
    const internal::Chart_decomposition wcd = internal::compute_charts(tris, work_labels);
    // after a repair, from the previous untangled configuration (only the repaired corners move much)
    const double left = untangle_seconds - std::chrono::duration<double>(Clock::now() - t_untangle).count();
    internal::Planar_untangled pu;
    if(round == 0 && !hard_labels.empty() && hard_labels == work_labels)
    {
      pu = std::move(hard);
      // planes put in order by the enforcement of the side orders, every face a valid polygon:
      // they stay (an untangling that moves them takes the faces back across each other), and the
      // straight-boundary step below untangles around them
      internal::untangle_planar(pu, res.tets, wcd, tris, work_labels,
                                untangler_settings(n_untangle, 0.5 * untangle_work, left), verbose, false,
                                pu.enforced_side_orders > 0);
    }
    else
      pu = internal::planar_untangled(res.tets, def, wcd, tris, points, work_labels, u, diag,
                                      untangler_settings(round == 0 ? n_untangle : 0u, 0.5 * untangle_work, left),
                                      verbose, round == 0 ? nullptr : &h, false, enforce_orders);
    work_done += pu.untangling.work;
    res.untangling_time_limit_reached = res.untangling_time_limit_reached || pu.untangling.time_cap_reached;
    res.untangling_work_limit_reached = res.untangling_work_limit_reached || pu.untangling.work_cap_reached;
    h.swap(pu.points);
    res.order_violations = pu.order_violations;
    res.untangling_moves += pu.untangling.outer_iterations;
    res.fixed_flat_elements = pu.untangling.fixed_flat_tetrahedra + pu.untangling.fixed_flat_triangles;
    if(round == 0)
    {
      res.enforced_side_orders = pu.enforced_side_orders;
      res.contradictory_chart_sides = pu.contradictory_sides == std::size_t(-1) ? 0 : pu.contradictory_sides;
      res.flipped_tetrahedra_before_untangling = pu.flipped_tetrahedra_before_untangling;
      res.flipped_triangles_before_untangling = pu.flipped_triangles_before_untangling;
      if(pu.merged_opposite_labels)
        warn("charts of opposite labels touch (invalid labeling): they were merged into one plane");
    }
    // §4: the boundaries of the charts whose PolyCube face is a valid polygon are placed on their
    // PolyCube edges by arc length and fixed; the chart interiors and the volume are untangled
    // around them. Kept unless it leaves more inverted elements.
    std::size_t straightened = 0;
    {
      const std::size_t inv = internal::count_inverted_tetrahedra(res.tets, h) + pu.inverted_triangles.size();
      // the first round leaves a fifth of the work for the repair rounds
      const double budget = (round == 0 ? 0.8 : 1.) * untangle_work - work_done;
      // also without inverted elements: the boundaries become straight and nearly degenerate
      // elements (e.g. after a repair snapped faces to a new plane) are spread out
      if(n_untangle > 0 && budget > 0.)
      {
        const internal::Foldover_free_untangler::Settings fs = untangler_settings(
          n_untangle, budget,
          std::max(0., untangle_seconds - std::chrono::duration<double>(Clock::now() - t_untangle).count()));
        internal::Straight_boundaries sb =
          internal::straighten_boundaries_and_untangle(res.tets, wcd, tris, points, work_labels, h, diag, fs);
        work_done += sb.untangling.work;
        res.untangling_time_limit_reached = res.untangling_time_limit_reached || sb.untangling.time_cap_reached;
        res.untangling_work_limit_reached = res.untangling_work_limit_reached || sb.untangling.work_cap_reached;
        res.untangling_moves += sb.untangling.outer_iterations;
        if(verbose)
          std::cerr << "polycube: straight boundaries on " << sb.valid_charts << " charts (" << sb.invalid_charts
                    << " chart polygons invalid), " << sb.placed_vertices << " boundary vertices placed ("
                    << sb.released_vertices << " released): inverted "
                    << inv << " -> " << sb.inverted_tetrahedra + sb.inverted_triangles << std::endl;
        if(sb.inverted_tetrahedra + sb.inverted_triangles <= inv)
        {
          h.swap(sb.points);
          straightened = sb.placed_vertices;
          pu.inverted_triangles.clear();
          for(std::size_t f = 0; f < tris.size(); ++f)
            if(internal::is_flipped_triangle(tris[f], work_labels[f], h))
              pu.inverted_triangles.push_back(f);
        }
      }
    }
    // keep the best round: a repair round cut short by a limit can end worse than the one before
    const std::size_t inverted = internal::count_inverted_tetrahedra(res.tets, h) + pu.inverted_triangles.size();
    if(inverted < best_inverted)
    {
      best_inverted = inverted;
      best_points = h;
      best_labels = work_labels;
      best_merged = res.merged_charts;
      best_straightened = straightened;
    }
    if(round >= n_repairs || pu.inverted_triangles.empty() || res.untangling_time_limit_reached ||
       work_done >= untangle_work)
      break;
    // small charts whose PolyCube face is not a valid polygon are merged into a neighbour, then
    // faces alone in their chart at a corner are relabeled
    const std::vector<std::size_t> invalid = internal::invalid_chart_polygons(wcd, tris, h, points.size(), 1e-9 * diag);
    const std::vector<std::size_t> before_merge = work_labels;
    const std::size_t merged = internal::merge_small_charts(tris, work_labels, invalid, small_chart_faces, points.size(), no_new_defects);
    std::size_t changed = 0;
    for(std::size_t f = 0; f < tris.size(); ++f)
      changed += work_labels[f] != before_merge[f] ? 1 : 0;
    res.merged_charts += merged;
    const std::size_t corner_changed = internal::repair_corner_sectors(tris, work_labels, pu.inverted_triangles, points.size(), no_new_defects);
    changed += corner_changed;
    if(merged + corner_changed > 0)
      changed += remove_collapsing(work_labels);
    if(verbose)
      std::cerr << "polycube: " << pu.inverted_triangles.size() << " triangles left inverted, " << invalid.size()
                << " chart polygons invalid, " << merged << " small charts merged, " << changed << " faces relabeled"
                << std::endl;
    if(changed == 0)
      break;
  }
  if(verbose && best_labels != work_labels)
    std::cerr << "polycube: the last repair round ended worse (" << best_inverted << " inverted elements before it): undone"
              << std::endl;
  h.swap(best_points);
  work_labels.swap(best_labels);
  // the last repairs of the inverted elements left (internal/deformation_last_repairs.h): greedy
  // moves, relabelings at corners and around boundary vertices, charts embedded again, then edge
  // splits, collapses, refilled cavities and flips of the tetrahedra
  if(best_inverted > 0)
  {
    const auto reembedding_settings = [&]() {
      return untangler_settings(
        n_untangle, 0.25 * untangle_work,
        std::max(0., untangle_seconds - std::chrono::duration<double>(Clock::now() - t_untangle).count()));
    };
    const internal::Last_repairs last = internal::repair_last_inverted_elements(
      res.tets, tris, points, work_labels, h, diag, n_repairs, no_new_defects, n_untangle > 0, reembedding_settings, verbose);
    res.local_moves = last.local_moves;
    res.unfolded_sides = last.unfolded_sides;
    res.locally_relabeled_faces = last.locally_relabeled_faces;
    res.fan_relabeled_faces = last.fan_relabeled_faces;
    res.reembedded_charts = last.reembedded_charts;
    res.refined_edges = last.refined_edges;
    res.collapsed_edges = last.collapsed_edges;
    res.refilled_cavities = last.refilled_cavities;
    res.tetrahedron_flips = last.tetrahedron_flips;
  }
  for(std::size_t f = 0; f < tris.size(); ++f)
    res.relabeled_faces += work_labels[f] != labels[f] ? 1 : 0;
  res.merged_charts = best_merged;
  res.straightened_boundary_vertices = best_straightened;
  res.invalid_chart_polygons =
    internal::invalid_chart_polygons(internal::compute_charts(tris, work_labels), tris, h, points.size(), 1e-9 * diag).size();
  ++res.iterations;
  res.labels = work_labels;
  if(res.order_violations > 0)
    warn(std::to_string(res.order_violations) + " pairs of charts could not keep their order along their axis");
  if(res.untangling_time_limit_reached)
    warn("the untangling stopped at its time limit (untangling_time_limit)");
  if(res.untangling_work_limit_reached)
    warn("the untangling stopped at its work limit (untangling_work_limit)");
  if(res.relabeled_faces > 0)
    warn(std::to_string(res.relabeled_faces) + " faces relabeled (see Polycube_result::labels)");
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
  if(res.flipped_tetrahedra > 0 && res.flipped_triangles == 0)
  {
    // the surface is a valid PolyCube chart by chart: is it one surface without overlaps?
    res.surface_self_intersects =
      surface_self_intersects(std::vector<internal::Vec3>(h.begin(), h.begin() + std::ptrdiff_t(points.size())), tris);
    if(res.surface_self_intersects)
      warn("the PolyCube surface intersects itself: with these chart planes its volume cannot be embedded");
  }
  if(res.contradictory_chart_sides > 0 && res.invalid_chart_polygons > 0)
    warn(std::to_string(res.contradictory_chart_sides) +
         " chart sides require plane orders that contradict each other (the labeling cannot realize them)");
  if(res.invalid_chart_polygons > 0)
    warn(std::to_string(res.invalid_chart_polygons) +
         " charts have a PolyCube face that is not a simple counterclockwise polygon (their planes cannot realize them)");
  if(res.flipped_triangles > 0)
    warn(std::to_string(res.flipped_triangles) + " surface triangles left inverted (normal against their label)");
  res.charts_with_handles = internal::chart_handles(tris, cd_final, points, internal::Triangle_adjacency(tris)).size();
  if(res.charts_with_handles > 0)
    warn(std::to_string(res.charts_with_handles) +
         " charts have a handle (genus > 0): no plane embeds them (the labeling cannot realize them)");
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
