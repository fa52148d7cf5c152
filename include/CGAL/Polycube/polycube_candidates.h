// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// The geometric step of PolyCut for one labeling, as the `polycut` command runs it: the boundary
// optimization of §3.2.2 on an approximate PolyCube, then the exact PolyCube of §4; when that
// PolyCube was computed with relabelings for realizability and keeps inverted elements, the same
// labeling again without them (the measure of realizability is necessary, not sufficient). The
// caller chooses among the candidates (e.g. `fewest_inverted_candidate()`).

#ifndef CGAL_POLYCUBE_POLYCUBE_CANDIDATES_H
#define CGAL_POLYCUBE_POLYCUBE_CANDIDATES_H

#include <CGAL/Polycube/boundary_optimization.h>
#include <CGAL/Polycube/exact_polycube.h>
#include <CGAL/Polycube/parameters.h>
#include <CGAL/Polycube/polycube_deformation.h>

#include <array>
#include <cstddef>
#include <exception>
#include <memory>
#include <string>
#include <vector>

namespace CGAL {
namespace Polycube {

/// \cond SKIP_IN_MANUAL
namespace internal_np {
enum optimize_boundaries_t { optimize_boundaries };
enum solve_again_below_t { solve_again_below };
} // namespace internal_np
namespace parameters {
CGAL_POLYCUBE_ADD_NAMED_PARAMETER(optimize_boundaries_t, optimize_boundaries)
CGAL_POLYCUBE_ADD_NAMED_PARAMETER(solve_again_below_t, solve_again_below)
} // namespace parameters
/// \endcond

/*!
 * \ingroup PkgPolycubeRef
 * A labeling to turn into exact PolyCubes with `solve_polycube_labeling()`.
 */
struct Polycube_labeling
{
  std::string source;              ///< a name for reports, e.g. `"search"` or `"first_valid_monotone"`
  double compactness = 3.;         ///< the compactness of the topological step that made it: the energy of its boundary optimization
  std::vector<std::size_t> labels; ///< one label (0..5) per face, indexed by face index
};

/*!
 * \ingroup PkgPolycubeRef
 * One exact PolyCube made by `solve_polycube_labeling()`, with what led to it.
 */
struct Polycube_candidate
{
  std::string source;                 ///< `Polycube_labeling::source`
  double compactness = 0.;            ///< `Polycube_labeling::compactness`
  bool repair_realizability = true;   ///< whether the exact PolyCube could relabel for realizability (`repair_unrealizable_labeling`)
  bool solved_again = false;          ///< the labeling is the final one (its relabelings included) of the candidate before, solved again
  unsigned int untangling_inner_iterations = 50; ///< `number_of_untangling_inner_iterations` of its exact PolyCube
  unsigned int untangling_stall_iterations = 4;  ///< `untangling_stall_iterations` of its exact PolyCube
  std::string tetgen_switches = internal::default_tetgen_switches(); ///< `tetgen_switches` of its tetrahedral mesh
  std::vector<std::size_t> labels;    ///< the labeling given to the exact PolyCube: after the boundary optimization when it ran
  bool boundary_optimization_ran = false;   ///< the boundary optimization ran (it was asked and its approximate PolyCube could be computed)
  std::string boundary_optimization_error;  ///< why it did not run although it was asked (the exact PolyCube then meets the same problem)
  Boundary_optimization_result boundary_optimization; ///< what the boundary optimization did, when it ran
  bool shared_boundary_optimization = false; ///< the boundary optimization and the approximate PolyCube are those of the candidate before (same labeling)
  std::shared_ptr<const Polycube_deformation_result> approximate; ///< the approximate PolyCube of the boundary optimization (its tetrahedral mesh is reused), when it ran
  double time_approximate = 0.;           ///< seconds of the approximate PolyCube's deformation (TetGen counts in `polycube.time_tet_mesh`)
  double time_boundary_optimization = 0.; ///< seconds of the boundary optimization
  Polycube_result polycube;              ///< the exact PolyCube

  /// the inverted tetrahedra and triangles of the exact PolyCube
  std::size_t inverted_elements() const { return polycube.flipped_tetrahedra + polycube.flipped_triangles; }

  /// the seconds this candidate added: its boundary optimization unless shared, and its exact PolyCube
  double own_time() const
  {
    return (shared_boundary_optimization ? 0. : time_approximate + time_boundary_optimization) + polycube.time_tet_mesh +
           polycube.time_deformation;
  }
};

/// \cond SKIP_IN_MANUAL
namespace internal {

// a new candidate with the source, the compactness, the boundary optimization and the approximate
// PolyCube of `from` (its labels and exact PolyCube to be set)
inline Polycube_candidate candidate_sharing_boundary_optimization(const Polycube_candidate& from)
{
  Polycube_candidate c;
  c.source = from.source;
  c.compactness = from.compactness;
  c.repair_realizability = from.repair_realizability;
  c.untangling_inner_iterations = from.untangling_inner_iterations;
  c.untangling_stall_iterations = from.untangling_stall_iterations;
  c.tetgen_switches = from.tetgen_switches;
  c.boundary_optimization_ran = from.boundary_optimization_ran;
  c.boundary_optimization_error = from.boundary_optimization_error;
  c.boundary_optimization = from.boundary_optimization;
  c.shared_boundary_optimization = true;
  c.approximate = from.approximate;
  c.time_approximate = from.time_approximate;
  c.time_boundary_optimization = from.time_boundary_optimization;
  return c;
}

} // namespace internal
/// \endcond

/*!
 * \ingroup PkgPolycubeRef
 * Computes the exact PolyCubes of a labeling as the `polycut` command does, and appends them to
 * `candidates`:
 * 1. when `optimize_boundaries` is true, the approximate PolyCube of the labeling
 *    (`compute_polycube_deformation()`) and the boundary optimization on it
 *    (`optimize_chart_boundaries()`, §3.2.2) with the labeling's compactness; when the approximate
 *    PolyCube cannot be computed, the reason is kept and the labeling goes on unchanged;
 * 2. the exact PolyCube of the (optimized) labeling (`compute_exact_polycube()`, §4), reusing the
 *    tetrahedral mesh of the approximate PolyCube;
 * 3. when that PolyCube was computed with relabelings for realizability and keeps inverted
 *    elements, the exact PolyCube of the same optimized labeling without them;
 * 4. when the candidate with the fewest inverted elements so far keeps some and its exact PolyCube
 *    relabeled faces (`Polycube_result::relabeled_faces`: the relabelings at corners, for
 *    realizability, the merges of small charts), the exact PolyCube of its final labeling
 *    (`Polycube_result::labels`), with the same `repair_unrealizable_labeling`
 *    (`Polycube_candidate::solved_again`), when it has fewer inverted elements than
 *    `solve_again_below`; once more from that one when it has fewer inverted elements, relabeled
 *    faces and keeps inverted elements. Started from the final labeling, the
 *    deformation, the hard planarity and the untangling no longer go through the configurations of
 *    the labels replaced.
 *
 * \tparam TriangleMesh a model of `FaceListGraph`
 * \tparam NamedParameters a sequence of \ref Polycube_namedparameters "Named Parameters"
 * \param tm a closed, outward-oriented triangle mesh without self-intersections
 * \param labeling the labeling, one label per face indexed by face index
 * \param candidates receives one to four candidates, in the order they were computed
 * \param np the named parameters of `optimize_chart_boundaries()` (the compactness is the
 *        labeling's) and of `compute_exact_polycube()`, and:
 * \cgalNamedParamsBegin
 *   \cgalParamNBegin{optimize_boundaries}
 *     \cgalParamDescription{whether the boundary optimization runs first}
 *     \cgalParamType{`bool`}
 *     \cgalParamDefault{`true`}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{solve_again_below}
 *     \cgalParamDescription{step 4 runs only when the best candidate has fewer inverted elements than this
 *       (e.g. the fewest of the candidates of other labelings, which a caller keeping the best would keep anyway)}
 *     \cgalParamType{`std::size_t`}
 *     \cgalParamDefault{`std::size_t(-1)` (no bound)}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{repair_unrealizable_labeling}
 *     \cgalParamDescription{passed to `compute_exact_polycube()` for the first candidate; when false, no second candidate is made}
 *     \cgalParamType{`bool`}
 *     \cgalParamDefault{`true`}
 *   \cgalParamNEnd
 * \cgalNamedParamsEnd
 * \returns the number of candidates appended (1 to 4)
 * \pre `labeling.labels.size() == num_faces(tm)`
 */
template <typename TriangleMesh, typename NamedParameters = parameters::Default_named_parameters>
std::size_t solve_polycube_labeling(const TriangleMesh& tm, const Polycube_labeling& labeling,
                                    std::vector<Polycube_candidate>& candidates,
                                    const NamedParameters& np = parameters::default_values())
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  CGAL_precondition(labeling.labels.size() == static_cast<std::size_t>(num_faces(tm)));
  const bool optimize = choose_parameter(get_parameter(np, internal_np::optimize_boundaries), true);
  const bool repair = choose_parameter(get_parameter(np, internal_np::repair_unrealizable_labeling), true);
  const std::size_t again_below =
    choose_parameter(get_parameter(np, internal_np::solve_again_below), std::size_t(-1));

  Polycube_candidate c;
  c.source = labeling.source;
  c.compactness = labeling.compactness;
  c.repair_realizability = repair;
  c.untangling_inner_iterations =
    choose_parameter(get_parameter(np, internal_np::number_of_untangling_inner_iterations), 50u);
  c.untangling_stall_iterations = choose_parameter(get_parameter(np, internal_np::untangling_stall_iterations), 4u);
  c.tetgen_switches = internal::tetgen_switches_of(np, internal::default_tetgen_switches());
  c.labels = labeling.labels;
  if(optimize)
  {
    std::shared_ptr<Polycube_deformation_result> d;
    try
    {
      d = std::make_shared<Polycube_deformation_result>(compute_polycube_deformation(tm, c.labels, np));
    }
    catch(const std::exception& e)
    {
      c.boundary_optimization_error = e.what();
    }
    if(d)
    {
      c.time_approximate = d->time_deformation;
      const std::vector<std::array<double, 3> > deformed(d->points.begin(),
                                                         d->points.begin() + std::ptrdiff_t(num_vertices(tm)));
      c.boundary_optimization =
        optimize_chart_boundaries(tm, c.labels, deformed, parameters::compactness(labeling.compactness, np));
      c.time_boundary_optimization = c.boundary_optimization.time;
      c.boundary_optimization_ran = true;
      c.approximate = d;
    }
  }
  c.polycube = compute_exact_polycube(
    tm, c.labels,
    parameters::approximate_polycube(c.approximate.get(), parameters::repair_unrealizable_labeling(repair, np)));
  const bool again = repair && c.polycube.realizability_moves > 0 && c.inverted_elements() > 0;
  const std::size_t first_index = candidates.size();
  candidates.push_back(std::move(c));
  if(again)
  {
    // the same optimized labeling without relabelings for realizability
    Polycube_candidate w = internal::candidate_sharing_boundary_optimization(candidates.back());
    w.repair_realizability = false;
    w.labels = candidates.back().labels;
    w.polycube = compute_exact_polycube(
      tm, w.labels,
      parameters::approximate_polycube(w.approximate.get(), parameters::repair_unrealizable_labeling(false, np)));
    candidates.push_back(std::move(w));
  }
  // the best of these, when it relabeled faces and keeps inverted elements: its final labeling
  // solved again, and that one's too while the result has fewer inverted elements
  std::size_t best = first_index;
  for(std::size_t i = first_index; i < candidates.size(); ++i)
    if(candidates[i].inverted_elements() < candidates[best].inverted_elements())
      best = i;
  for(unsigned int round = 0; round < 2; ++round)
  {
    if(candidates[best].inverted_elements() == 0 || candidates[best].polycube.relabeled_faces == 0 ||
       (round == 0 && candidates[best].inverted_elements() >= again_below))
      break;
    Polycube_candidate r = internal::candidate_sharing_boundary_optimization(candidates[best]);
    r.solved_again = true;
    r.labels = candidates[best].polycube.labels;
    r.polycube = compute_exact_polycube(
      tm, r.labels,
      parameters::approximate_polycube(r.approximate.get(),
                                       parameters::repair_unrealizable_labeling(r.repair_realizability, np)));
    candidates.push_back(std::move(r));
    if(candidates.back().inverted_elements() >= candidates[best].inverted_elements())
      break;
    best = candidates.size() - 1;
  }
  return candidates.size() - first_index;
}

/*!
 * \ingroup PkgPolycubeRef
 * Computes the exact PolyCube of the labeling of a candidate again, with other named parameters:
 * e.g. a stronger untangling (`number_of_untangling_inner_iterations`, `untangling_stall_iterations`)
 * for the candidate kept when every candidate keeps inverted elements. The result has the source,
 * the compactness, the boundary optimization and the approximate PolyCube of `from`; its exact
 * PolyCube is `compute_exact_polycube()` of `from.labels` (the labeling given to the exact PolyCube
 * of `from`, not its final one) with `from.repair_realizability`, the approximate PolyCube of
 * `from` and `np`. The untangling of the shared meshes is chaotic (see `bench/RESULTS.md`): a
 * stronger one can end with more inverted elements, so a caller keeps the candidate with fewer.
 *
 * \tparam TriangleMesh a model of `FaceListGraph`
 * \tparam NamedParameters a sequence of \ref Polycube_namedparameters "Named Parameters"
 * \param tm the mesh that `from` was computed for
 * \param from a candidate of `solve_polycube_labeling()` on `tm`
 * \param np the named parameters of `compute_exact_polycube()` (`approximate_polycube` and
 *        `repair_unrealizable_labeling` are those of `from`; so is the tetrahedral mesh when `from`
 *        has an approximate PolyCube, else it is made with `tetgen_switches`, by default
 *        `from.tetgen_switches`)
 * \pre `from.labels.size() == num_faces(tm)`
 */
template <typename TriangleMesh, typename NamedParameters = parameters::Default_named_parameters>
Polycube_candidate solve_polycube_candidate_again(const TriangleMesh& tm, const Polycube_candidate& from,
                                                  const NamedParameters& np = parameters::default_values())
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  CGAL_precondition(from.labels.size() == static_cast<std::size_t>(num_faces(tm)));
  Polycube_candidate c = internal::candidate_sharing_boundary_optimization(from);
  c.solved_again = from.solved_again;
  c.labels = from.labels;
  c.untangling_inner_iterations =
    choose_parameter(get_parameter(np, internal_np::number_of_untangling_inner_iterations), 50u);
  c.untangling_stall_iterations = choose_parameter(get_parameter(np, internal_np::untangling_stall_iterations), 4u);
  // the tetrahedral mesh of the approximate PolyCube is reused; without one it is made again, with
  // the switches of `np`, by default those of `from`
  if(!c.approximate)
    c.tetgen_switches = internal::tetgen_switches_of(np, from.tetgen_switches);
  c.polycube = compute_exact_polycube(
    tm, c.labels,
    parameters::approximate_polycube(
      c.approximate.get(),
      parameters::repair_unrealizable_labeling(c.repair_realizability, parameters::tetgen_switches(c.tetgen_switches, np))));
  return c;
}

/*!
 * \ingroup PkgPolycubeRef
 * The index of the candidate with the fewest inverted elements (the first of those), or
 * `candidates.size()` when there is none.
 */
inline std::size_t fewest_inverted_candidate(const std::vector<Polycube_candidate>& candidates)
{
  std::size_t best = candidates.size();
  for(std::size_t i = 0; i < candidates.size(); ++i)
    if(best == candidates.size() || candidates[i].inverted_elements() < candidates[best].inverted_elements())
      best = i;
  return best;
}

} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_POLYCUBE_CANDIDATES_H
