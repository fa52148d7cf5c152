// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// What the hill climbing of §3.2 (hill_climbing.h) reports, and its named parameters.

#ifndef CGAL_POLYCUBE_HILL_CLIMBING_RESULT_H
#define CGAL_POLYCUBE_HILL_CLIMBING_RESULT_H

#include <CGAL/Polycube/parameters.h>

#include <cstddef>
#include <string>
#include <vector>

namespace CGAL {
namespace Polycube {

/*!
 * \ingroup PkgPolycubeRef
 * The communication strategy between the six search branches of the hill climbing (§3.2).
 */
enum class Hill_climbing_mode
{
  FAST,        ///< charts found valid and monotone in any branch are frozen in all branches; branches are otherwise independent.
  RESTARTABLE, ///< as `FAST`, and all branches restart from the labeling and perturbations of the branch where a chart was frozen or split.
  NONE         ///< no search: the labeling is only analysed.
};

/// \ingroup PkgPolycubeRef
/// returns "fast", "restartable" or "none".
inline const char* hill_climbing_mode_name(Hill_climbing_mode m)
{
  return m == Hill_climbing_mode::FAST ? "fast" : m == Hill_climbing_mode::RESTARTABLE ? "restartable" : "none";
}

/*!
 * \ingroup PkgPolycubeRef
 * The state of the search passed to a progress callback after each iteration.
 */
struct Hill_climbing_progress
{
  std::size_t iteration = 0;         ///< iterations done
  std::size_t frozen_charts = 0;     ///< charts frozen so far
  std::size_t frozen_faces = 0;      ///< faces in frozen charts
  std::size_t turning_points = 0;    ///< turning points left in the best branch
  std::size_t defects = 0;           ///< turning points, invalid corners, invalid charts and corner-free loops left in the best branch
  double elapsed = 0.;               ///< seconds since the start
};

/*!
 * \ingroup PkgPolycubeRef
 * What `hill_climb()` did.
 */
struct Hill_climbing_result
{
  Hill_climbing_mode mode = Hill_climbing_mode::FAST; ///< the strategy used
  std::size_t iterations = 0;       ///< iterations (each relabels every branch once)
  std::size_t restarts = 0;         ///< restarts of the restartable strategy
  std::size_t frozen_charts = 0;    ///< charts frozen during the search
  std::size_t graph_cuts = 0;       ///< graph-cut solves run
  std::size_t merged_charts = 0;    ///< charts with fewer than four neighbours merged into a neighbour at the end
  /// when the start labeling lacked some of the six labels: the lower compactness of the §3.1 labeling the
  /// search started from instead (see `hill_climb()`); 0 otherwise
  double start_compactness = 0.;
  bool valid = false;               ///< the returned labeling is valid (ARCHITECTURE.md §5)
  bool all_monotone = false;        ///< every boundary of the returned labeling is monotone
  bool cap_reached = false;         ///< the iteration or time cap stopped the search
  std::string stop_reason;          ///< why the search stopped, in words
  double energy = 0.;               ///< the unperturbed energy (Eq. 1) of the returned labeling
  std::size_t branch = 0;           ///< the branch (0..5: X_less, X_more, Y_less, Y_more, Z_less, Z_more) whose labeling is returned
  /// the collapsing triangles (faces whose three vertices lie on one plane group of another axis, so that
  /// they degenerate in the exact PolyCube, see `hill_climb()`) of the searched labeling, before the clean-up
  std::size_t collapsing_triangles_before_cleanup = 0;
  std::size_t collapsing_triangles = 0;      ///< the collapsing triangles of the returned labeling
  std::size_t collapse_relabeled_faces = 0;  ///< faces relabeled by the clean-up of collapsing triangles
  /// iterations searched after the first valid, all-monotone labeling because it was not realizable
  /// (see `max_realizability_iterations`)
  std::size_t realizability_iterations = 0;
  /// the realizability score of the searched labeling when it is valid and all-monotone: its chart sides whose
  /// plane orders contradict each other plus four per chart that does not turn as a polygon, has a handle
  /// (genus > 0) or a hole on a plane of its outer loop's extremes, plus two per pair of sides of a chart that
  /// overlap on one plane, measured on the input (0: realizable); 0 also
  /// when not checked
  std::size_t unrealizable_score = 0;
  /// when the search went on for realizability and returns another labeling: the first valid, all-monotone
  /// labeling it met, where the paper's search stops (as `max_realizability_iterations` = 0 returns it, collapsing
  /// triangles removed likewise); empty otherwise. Which of the two gives the better exact PolyCube varies
  /// from mesh to mesh: `polycut --stage polycube` tries this one when the other leaves inverted elements.
  std::vector<std::size_t> first_valid_monotone_labels;
  /// charts split by a strip of another label because their plane group had to lie above itself (a
  /// side whose two end corners lie on that chart, such as a step wall whose top and bottom border
  /// the same chart) or lay on a cycle of plane orders, each kept when the labeling stayed valid and
  /// all-monotone and its realizability score dropped (see `hill_climb()`)
  std::size_t split_charts = 0;
  /// charts with a handle split at a level of their axis, the search run again from the split labeling
  /// (0 or 1, see `hill_climb()`); counted in `iterations` and `graph_cuts` too
  std::size_t level_split_charts = 0;
  /// when charts were split (`split_charts` or `level_split_charts` > 0): the labeling before the splits, collapsing triangles
  /// removed likewise (which of the two gives the better exact PolyCube varies: `polycut --stage
  /// polycube` tries this one too when the other leaves inverted elements); empty otherwise
  std::vector<std::size_t> unsplit_labels;
};

/// \cond SKIP_IN_MANUAL
namespace internal_np {
enum hill_climbing_callback_t { hill_climbing_callback };
enum remove_collapsing_triangles_t { remove_collapsing_triangles };
enum absorb_sliver_charts_t { absorb_sliver_charts };
enum max_realizability_iterations_t { max_realizability_iterations };
}
namespace parameters {
CGAL_POLYCUBE_ADD_NAMED_PARAMETER(hill_climbing_callback_t, hill_climbing_callback)
CGAL_POLYCUBE_ADD_NAMED_PARAMETER(remove_collapsing_triangles_t, remove_collapsing_triangles)
CGAL_POLYCUBE_ADD_NAMED_PARAMETER(absorb_sliver_charts_t, absorb_sliver_charts)
CGAL_POLYCUBE_ADD_NAMED_PARAMETER(max_realizability_iterations_t, max_realizability_iterations)
} // namespace parameters
/// \endcond

} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_HILL_CLIMBING_RESULT_H
