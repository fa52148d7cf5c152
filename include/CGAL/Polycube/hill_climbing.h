// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// The hill climbing of §3.2, hill_climb(): the search (internal/hill_climbing_search.h), then the
// removal of collapsing triangles, the chart splits for realizability and the level splits of
// charts with a handle. What it reports: Hill_climbing_result.h.

#ifndef CGAL_POLYCUBE_HILL_CLIMBING_H
#define CGAL_POLYCUBE_HILL_CLIMBING_H

#include <CGAL/Polycube/Hill_climbing_result.h>
#include <CGAL/Polycube/Labeling_energy.h>
#include <CGAL/Polycube/Segmentation.h>
#include <CGAL/Polycube/parameters.h>
#include <CGAL/Polycube/turning_points.h>
#include <CGAL/Polycube/internal/chart_split.h>
#include <CGAL/Polycube/internal/collapsed_triangles.h>
#include <CGAL/Polycube/internal/hill_climbing_search.h>
#include <CGAL/Polycube/internal/polycube_plane_order.h>

#include <cstddef>
#include <string>
#include <vector>

namespace CGAL {
namespace Polycube {

/*!
 * \ingroup PkgPolycubeRef
 * turns a labeling into a valid labeling with monotone boundaries by the hill-climbing local
 * search of PolyCut (§3.2).
 *
 * At each iteration, every chart that is valid (at least four neighbours, corners of valence 3,
 * no corner-free loop, no opposite label nearby) and whose boundaries are all monotone is
 * <em>frozen</em>: its faces keep their label, and faces sharing an edge or a vertex with it may
 * take neither its label nor the opposite one. Six branches {X_less, X_more, Y_less, Y_more,
 * Z_less, Z_more} then perturb the fidelity costs around each remaining defect (turning point,
 * corner of valence greater than 3, corner-free loop) by an additive bias `perturbation_delta`
 * within `perturbation_radius` of it (X_less adds it to the ±X labels, X_more to the four others),
 * and relabel the faces that are not frozen, within twice the radius of a defect, by graph cut.
 * A chart with fewer than four neighbours and no turning point has its own label penalized on its
 * faces in every branch, so that it is absorbed (unless it is the only chart of its label). So has
 * a sliver (a chart of a few faces, see `absorb_sliver_charts`), which is moreover never frozen:
 * valid by the rules, a sliver is usually squeezed between its neighbours' planes in the exact
 * PolyCube (`compute_exact_polycube()`), and absorbing slivers removes many corners.
 *
 * A closed surface needs all six labels, but at a very high compactness the alpha-expansion of
 * §3.1 can end in a local minimum that lacks some (bunny at \f$c = 17\f$: two labels). When the start
 * labeling lacks labels, the search starts instead from the §3.1 labeling (graph cut and corner
 * splitting) at the compactness \f$c / 1.5^k\f$, for the smallest \f$k \le 6\f$ that gives all six labels
 * (`Hill_climbing_result::start_compactness`), and goes on with `energy`. A label still missing
 * during the search is favoured on the faces whose normal is closest to it, by a bias on the
 * other labels that doubles at each iteration while the label is missing. The search stops as soon as a branch is valid and
 * all-monotone (the lowest unperturbed energy wins among branches that get there at the same
 * iteration, then the lowest branch index).
 *
 * Where the paper is silent: perturbations accumulate (a defect that persists is biased again at
 * the next iteration, at its new position, so no matching of turning points between iterations is
 * needed); a branch whose labeling did not change multiplies its next bias increment by 1.25 (up to
 * three times `perturbation_delta`), and returns to `perturbation_delta` once it changes; after a
 * freeze, the other branches take the frozen charts, are repaired greedily where they conflict with
 * them and relabeled by graph cut four rings around the repair (or take the labeling of the branch
 * that froze the charts when the repair fails); when the best branch has not improved for 15
 * iterations, its charts with fewer than four neighbours are merged into a neighbour, or else its
 * collapsing triangles (see below) are relabeled, which ends the search if that makes it valid and
 * all-monotone (a last turning point is often a one-face notch, which is a collapsing triangle); when a
 * cap is hit the labeling of the branch with the fewest defects (then the lowest energy) is
 * returned, with `valid` / `all_monotone` saying what it is — never silently. At the end, charts
 * with fewer than four neighbours are merged into the neighbour they share the longest boundary
 * with, when that keeps the labeling free of opposite labels.
 *
 * <b>Realizability</b> (not in the paper). A valid, all-monotone labeling can still be impossible to
 * realize by chart planes: the sides of its charts can require plane orders that contradict each
 * other (a chart of axis \f$a\f$ both above and below another one, when a slanted chart meets
 * charts at several heights), or a chart's sides can fail to turn as a polygon's, or (on an input of
 * genus > 0) a chart can have a handle, which no plane embeds, or a hole of a chart can meet the
 * lowest or highest plane of the chart's outer loop along an in-plane axis (a wall of the hole and a
 * side of the outer loop are charts of one axis that touch, so they share a plane, while a hole lies
 * strictly inside its outer loop), or two sides of a chart whose neighbours are charts of one plane
 * group can overlap along the axis they run along (both lie on one line of the chart's face, which
 * would touch itself there; counted when the overlap covers three quarters of the shorter side, here
 * and in the chart splits below, not in the relabelings of `compute_exact_polycube()`). This is measured
 * on the input, as in `compute_exact_polycube()` (`Polycube_result::contradictory_chart_sides`,
 * `Polycube_result::charts_with_handles`), and scored as the contradictory sides plus four per
 * chart that does not turn as a polygon, has a handle or such a hole, plus two per pair of overlapping sides. The points of a shortest handle cycle of
 * such a chart (one about every perturbation radius) become defects perturbed like turning points;
 * for a hole on a plane of its outer loop, the end corners of the chart's sides along that plane and
 * the vertices where the charts of that plane meet. When
 * the first valid, all-monotone labeling met has a positive score, the search does not stop: the
 * charts on those sides and at their end corners are unfrozen (and never frozen again), the corners
 * become defects, perturbed like turning points, and those of the charts that are small (under 2 %
 * of the area, not the only chart of their label) have their label penalized like a chart with fewer
 * than four neighbours, for at most `max_realizability_iterations` more iterations. It stops at the first realizable valid, all-monotone labeling, or else returns the
 * valid, all-monotone labeling met with the lowest score (then the lowest energy)
 * (`Hill_climbing_result::realizability_iterations`, `Hill_climbing_result::unrealizable_score`). Up to
 * the first valid, all-monotone labeling the search is the paper's, step for step: that labeling is
 * the one `max_realizability_iterations` = 0 returns (the search then stops there, as in the paper),
 * and it is also returned in `Hill_climbing_result::first_valid_monotone_labels` when the search
 * returns another one.
 *
 * <b>Chart splits.</b> A chart side whose two end corners lie on one plane group of the axis it
 * runs along asks that plane to lie above itself, typically a step wall whose top and bottom border
 * the same chart, which climbs from one level to the other along a slope elsewhere. Likewise, two
 * orders of a cycle meet on a plane group, one order's corner going to it and the other's leaving
 * it; and two sides of a chart overlapping on one plane ask that their neighbour, when it is one
 * chart, lie on two planes (between the first corners of the two sides). Perturbations at the corners
 * cannot answer these: when both corners lie on one chart of the group, that chart has to be split
 * between them. When the returned labeling is valid, all-monotone
 * and not realizable (and `max_realizability_iterations` is not 0), strips of another label are
 * proposed across such a chart (self orders first, then at most 16 corner pairs of cycles, then the
 * overlapping sides): for each
 * label of another axis, the cheapest path of faces from one arc of the chart's boundary between the
 * two corners to the other, away from the corners, where faces whose normals lean toward that label
 * cost exponentially less and steps back along the strip's direction cost more, widened by one or
 * two rings of faces. The cheapest first, the first strip that keeps the labeling valid and
 * all-monotone and lowers its realizability score is kept, and the search for strips starts again
 * (8 rounds and 48 strips tried at most)
 * (`Hill_climbing_result::split_charts`; the labeling before the splits is returned in
 * `Hill_climbing_result::unsplit_labels`). This is not in the paper.
 *
 * <b>Level splits of charts with a handle.</b> A chart of genus > 0 (a handle) is no planar polygon,
 * and a strip across it leaves the chart on both of its sides. It is cut at a level of its own axis
 * instead: the chart's faces that a plane of that axis crosses become walls between its faces below
 * and above the plane, which become charts at two heights (as the PolyCube of a slope has a step).
 * Each wall takes the label of another axis along which its faces' normals lean most, among those
 * not opposite to a chart it touches; pieces of the chart of fewer than 10 faces join the walls.
 * The levels are the quantiles 0.5, 0.4, 0.6, ..., 0.2, 0.8 of the heights of the chart's faces and
 * of its shortest handle cycle, each wall also widened by a ring of faces. A level split that leaves
 * the labeling valid, all-monotone and more realizable is kept like a strip (first, at most 64 tried).
 * When the returned labeling still is not realizable, the search runs again from the (at most 3) valid
 * level splits with the fewest turning points, and the result with the lowest realizability score
 * below the returned one's is kept (`Hill_climbing_result::level_split_charts`). This is not in the
 * paper.
 *
 * <b>Collapsing triangles.</b> In the exact PolyCube (`compute_exact_polycube()`), the charts of an
 * axis \f$b\f$ that share a vertex form one <em>plane group</em>, whose vertices all get the same
 * coordinate \f$b\f$. A face of label axis \f$a\f$ whose three vertices all lie on (faces of) one
 * plane group of an axis \f$b \neq a\f$ shares two coordinates between its three vertices: it
 * degenerates to a segment whatever the deformation does. After the search (in every mode, `NONE`
 * included), such faces are relabeled: each takes the label of that plane group (alone, or with its
 * edge-neighbours of its own label), and the change is kept only if it lowers the number of
 * collapsing triangles, adds no opposite labels and keeps the labeling as valid and as monotone as
 * it was (checked by the segmentation analysis; rolled back otherwise), in rounds until none is
 * left or a round changes nothing. `Hill_climbing_result::collapsing_triangles` is what is left.
 *
 * The result does not depend on the number of threads.
 *
 * \tparam TriangleMesh a model of `FaceListGraph` and `HalfedgeListGraph`
 * \param tm the closed triangle mesh of `energy`
 * \param energy the labeling energy of `tm` (its faces in face index order)
 * \param labels the start labeling (for example `Initial_labeling_result::graphcut_labels` after
 *        corner splitting), replaced by the result; it must have no opposite labels on faces sharing
 *        an edge or a vertex
 * \param np an optional sequence of \ref Polycube_namedparameters "Named Parameters" among the ones listed below
 * \cgalNamedParamsBegin
 *   \cgalParamNBegin{hill_climbing_mode}
 *     \cgalParamDescription{the strategy}
 *     \cgalParamType{`CGAL::Polycube::Hill_climbing_mode`}
 *     \cgalParamDefault{`Hill_climbing_mode::FAST`}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{perturbation_delta}
 *     \cgalParamDescription{the additive fidelity bias \f$\delta\f$ per iteration (times the face weight of the energy)}
 *     \cgalParamType{double}
 *     \cgalParamDefault{`0.01`}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{perturbation_radius}
 *     \cgalParamDescription{the radius of a perturbation, as a fraction of the bounding-box diagonal}
 *     \cgalParamType{double}
 *     \cgalParamDefault{`0.05`}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{max_hill_climbing_iterations}
 *     \cgalParamDescription{the iteration cap}
 *     \cgalParamType{std::size_t}
 *     \cgalParamDefault{`500`}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{time_limit}
 *     \cgalParamDescription{the time cap, in seconds (checked between iterations)}
 *     \cgalParamType{double}
 *     \cgalParamDefault{`300`}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{turning_point_unary_sigma, turning_point_pairwise_sigma}
 *     \cgalParamDescription{passed to `compute_turning_points()`}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{max_corner_split_rounds}
 *     \cgalParamDescription{passed to the §3.1 labeling when the start labeling lacks labels (see above)}
 *     \cgalParamType{std::size_t}
 *     \cgalParamDefault{`3`}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{remove_collapsing_triangles}
 *     \cgalParamDescription{whether collapsing triangles are relabeled after the search (they are counted in any case)}
 *     \cgalParamType{bool}
 *     \cgalParamDefault{`true`}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{absorb_sliver_charts}
 *     \cgalParamDescription{whether slivers (charts of at most max(10, F / 2000) faces and 0.05 % of the area) are
 *                           kept from being frozen and their label penalized so that their neighbours absorb them,
 *                           as for charts with fewer than four neighbours (the search still ends at the first valid,
 *                           all-monotone labeling, slivers or not): valid by the rules, a sliver is usually
 *                           squeezed between the planes of its neighbours in the exact PolyCube. When the search
 *                           does not reach a valid, all-monotone labeling this way, it is run again without}
 *     \cgalParamType{bool}
 *     \cgalParamDefault{`true`}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{max_realizability_iterations}
 *     \cgalParamDescription{the iterations searched on after the first valid, all-monotone labeling when it is not
 *                           realizable by chart planes (see above); 0: stop at the first valid, all-monotone labeling}
 *     \cgalParamType{std::size_t}
 *     \cgalParamDefault{`30`}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{hill_climbing_callback}
 *     \cgalParamDescription{called after each iteration with the progress of the search}
 *     \cgalParamType{`std::function<void(const Hill_climbing_progress&)>`}
 *     \cgalParamDefault{none}
 *   \cgalParamNEnd
 * \cgalNamedParamsEnd
 * \pre `labels.size() == energy.number_of_faces()`
 */
template <typename TriangleMesh, typename NamedParameters = parameters::Default_named_parameters>
Hill_climbing_result hill_climb(const TriangleMesh& tm, const Labeling_energy& energy, std::vector<std::size_t>& labels,
                                const NamedParameters& np = parameters::default_values())
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  const bool absorb_slivers = choose_parameter(get_parameter(np, internal_np::absorb_sliver_charts), true);
  const std::vector<std::size_t> start = labels;
  Hill_climbing_result result = internal::hill_climb_search(tm, energy, labels, np, absorb_slivers);
  if(absorb_slivers && !(result.valid && result.all_monotone))
  {
    // slivers cannot always be absorbed: search again without absorbing them
    std::vector<std::size_t> again = start;
    Hill_climbing_result r = internal::hill_climb_search(tm, energy, again, np, false);
    if(r.valid && r.all_monotone)
    {
      r.iterations += result.iterations;
      r.graph_cuts += result.graph_cuts;
      r.stop_reason += " (searched again without absorbing slivers)";
      result = r;
      labels.swap(again);
    }
  }
  // a valid, all-monotone labeling whose chart must lie above itself (a self order), on a cycle of
  // plane orders or on one plane with two overlapping sides of another chart: a strip of another
  // label across that chart, along its most tilted faces
  if(result.valid && result.all_monotone &&
     choose_parameter(get_parameter(np, internal_np::max_realizability_iterations), std::size_t(30)) > 0)
  {
    Segmentation<TriangleMesh> seg(tm);
    const std::vector<std::size_t> before = labels;
    std::size_t score = result.unrealizable_score;
    result.split_charts = internal::split_unrealizable_charts(seg, labels, np, score);
    result.unrealizable_score = score;
    if(result.split_charts > 0)
    {
      result.unsplit_labels = before;
      result.energy = energy.evaluate(labels);
      result.stop_reason += "; " + std::to_string(result.split_charts) + " charts split by a strip" +
                            (score == 0 ? ", realizable" : "");
    }
    // a chart with a handle left: its level splits that are valid but not all-monotone, searched
    // from (the search removes their turning points locally)
    if(score > 0)
    {
      const std::vector<std::size_t> unsplit = labels;
      const std::vector<internal::Tri> tris = internal::segmentation_triangles(seg);
      const std::vector<internal::Vec3> points = internal::segmentation_points(seg);
      for(std::vector<std::size_t>& l : internal::level_split_starts(seg, labels, np))
      {
        const Hill_climbing_result r = internal::hill_climb_search(tm, energy, l, np, absorb_slivers);
        result.iterations += r.iterations;
        result.graph_cuts += r.graph_cuts;
        if(!(r.valid && r.all_monotone))
          continue;
        const std::size_t s = internal::unrealizable_labeling(tris, points, l, nullptr, true).score();
        if(s < score)
        {
          score = s;
          labels.swap(l);
        }
      }
      if(labels != unsplit)
      {
        if(result.unsplit_labels.empty())
          result.unsplit_labels = before;
        result.unrealizable_score = score;
        result.level_split_charts = 1;
        result.energy = energy.evaluate(labels);
        result.stop_reason += "; a chart with a handle split at a level and searched again" +
                              std::string(score == 0 ? ", realizable" : "");
      }
    }
  }
  if(choose_parameter(get_parameter(np, internal_np::remove_collapsing_triangles), true))
  {
    Segmentation<TriangleMesh> seg(tm);
    if(!result.first_valid_monotone_labels.empty())
    {
      internal::remove_collapsing_triangles(seg, result.first_valid_monotone_labels, np);
      if(result.first_valid_monotone_labels == labels)
        result.first_valid_monotone_labels.clear();
    }
    if(!result.unsplit_labels.empty())
      internal::remove_collapsing_triangles(seg, result.unsplit_labels, np);
    const internal::Collapse_cleanup_result c = internal::remove_collapsing_triangles(seg, labels, np);
    result.collapsing_triangles_before_cleanup = c.before;
    result.collapsing_triangles = c.after;
    result.collapse_relabeled_faces = c.relabeled_faces;
    if(c.relabeled_faces > 0)
    {
      Monotonicity_analysis mono;
      compute_turning_points(seg, mono, np);
      const bool was_done = result.valid && result.all_monotone;
      result.valid = seg.is_valid();
      result.all_monotone = mono.all_monotone();
      result.energy = energy.evaluate(labels);
      if(!was_done && result.valid && result.all_monotone)
        result.stop_reason += "; valid and all-monotone after removing collapsing triangles";
    }
  }
  else
  {
    Segmentation<TriangleMesh> seg(tm);
    result.collapsing_triangles = result.collapsing_triangles_before_cleanup =
      internal::collapsing_triangles(internal::segmentation_triangles(seg), labels, seg.number_of_vertices()).size();
  }
  return result;
}

} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_HILL_CLIMBING_H
