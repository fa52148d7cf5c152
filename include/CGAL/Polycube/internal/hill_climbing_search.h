// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// The search of hill_climb() (§3.2): six branches relabeled by graph cuts with accumulated
// perturbations, charts frozen once valid and monotone, small stuck charts merged.

#ifndef CGAL_POLYCUBE_INTERNAL_HILL_CLIMBING_SEARCH_H
#define CGAL_POLYCUBE_INTERNAL_HILL_CLIMBING_SEARCH_H

#include <CGAL/Polycube/Hill_climbing_result.h>
#include <CGAL/Polycube/Alpha_expansion.h>
#include <CGAL/Polycube/Labeling_energy.h>
#include <CGAL/Polycube/Multilabel_energy.h>
#include <CGAL/Polycube/Segmentation.h>
#include <CGAL/Polycube/internal/collapsed_triangles.h>
#include <CGAL/Polycube/internal/chart_split.h>
#include <CGAL/Polycube/internal/hill_climbing_branch.h>
#include <CGAL/Polycube/internal/labeling_feasibility.h>
#include <CGAL/Polycube/label.h>
#include <CGAL/Polycube/label_faces.h>
#include <CGAL/Polycube/parameters.h>
#include <CGAL/Polycube/turning_points.h>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/parallel_for.h>
#endif

#include <algorithm>
#include <array>
#include <chrono>
#ifdef CGAL_POLYCUBE_DEBUG
#include <iostream>
#endif
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace CGAL {
namespace Polycube {

/// \cond SKIP_IN_MANUAL
namespace internal {

// the search of hill_climb(), without the final removal of collapsing triangles
template <typename TriangleMesh, typename NamedParameters>
Hill_climbing_result hill_climb_search(const TriangleMesh& tm, const Labeling_energy& energy,
                                       std::vector<std::size_t>& labels, const NamedParameters& np,
                                       bool absorb_slivers)
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  typedef std::chrono::steady_clock Clock;
  typedef Segmentation<TriangleMesh> Seg;
  typedef internal::Hill_climbing_branch<Seg> Branch;

  CGAL_precondition(labels.size() == energy.number_of_faces());
  const Clock::time_point start = Clock::now();
  const auto elapsed = [&start]() { return std::chrono::duration<double>(Clock::now() - start).count(); };

  Hill_climbing_result result;
  result.mode = choose_parameter(get_parameter(np, internal_np::hill_climbing_mode), Hill_climbing_mode::FAST);
  const double delta = choose_parameter(get_parameter(np, internal_np::perturbation_delta), 0.01);
  const double radius_fraction = choose_parameter(get_parameter(np, internal_np::perturbation_radius), 0.05);
  const std::size_t max_iterations =
    choose_parameter(get_parameter(np, internal_np::max_hill_climbing_iterations), std::size_t(500));
  const double time_limit = choose_parameter(get_parameter(np, internal_np::time_limit), 300.);
  const bool remove_collapsing = choose_parameter(get_parameter(np, internal_np::remove_collapsing_triangles), true);
  const std::size_t max_realizability =
    choose_parameter(get_parameter(np, internal_np::max_realizability_iterations), std::size_t(30));
  const std::function<void(const Hill_climbing_progress&)> callback = choose_parameter(
    get_parameter(np, internal_np::hill_climbing_callback), std::function<void(const Hill_climbing_progress&)>());
  CGAL_precondition(delta > 0. && radius_fraction > 0.);

  internal::Hill_climbing_shared shared(energy);
  shared.delta = delta;
  shared.absorb_slivers = absorb_slivers;
  {
    Seg probe(tm);
    shared.init_geometry(probe, radius_fraction);
    if(max_realizability > 0 && result.mode != Hill_climbing_mode::NONE)
      shared.init_realizability(probe);
  }

  // The start labeling, analysed once: done already?
  std::vector<std::unique_ptr<Branch> > branches;
  const std::size_t nb = result.mode == Hill_climbing_mode::NONE ? 1 : 6;
  for(std::size_t b = 0; b < nb; ++b)
    branches.emplace_back(new Branch(tm, shared, b, labels));
  const auto analyse = [&](Branch& br) { br.analyse(shared, np); };
  for(auto& br : branches)
    analyse(*br);
  const auto source_of_freeze = [&]() -> const Branch* {
    return shared.freeze_source < branches.size() ? branches[shared.freeze_source].get() : nullptr;
  };

  const auto finish = [&](Branch& br, const std::string& reason) {
    labels = br.labels;
    result.valid = br.seg.is_valid();
    result.all_monotone = br.mono.all_monotone();
    result.stop_reason = reason;
    result.branch = br.direction;
    result.unrealizable_score = br.unrealizable == std::size_t(-1) ? 0 : br.unrealizable;
  };

  // Realizability: a valid, all-monotone labeling whose chart sides no choice of chart planes can
  // realize does not end the search; its charts on those sides are unfrozen and its corners there
  // become defects, for at most `max_realizability` more iterations. The best valid, all-monotone
  // labeling met (lowest realizability score, then lowest energy) is returned if none is realizable.
  struct Best_valid_monotone
  {
    std::vector<std::size_t> labels;
    std::size_t score = std::size_t(-1), branch = 0;
    double energy = std::numeric_limits<double>::infinity();
  } best_vm;
  // the first valid, all-monotone labeling met (where the paper's search stops: the lowest energy among
  // the branches that get there at the same iteration)
  std::vector<std::size_t> first_vm;
  double first_vm_energy = std::numeric_limits<double>::infinity();
  bool first_vm_closed = false;
  const auto record = [&](Branch& br) {
    if(!br.is_valid_monotone() || br.unrealizable == std::size_t(-1))
      return;
    const double e = energy.evaluate(br.labels);
    if(!first_vm_closed && e < first_vm_energy)
    {
      first_vm = br.labels;
      first_vm_energy = e;
    }
    if(br.unrealizable < best_vm.score || (br.unrealizable == best_vm.score && e < best_vm.energy))
    {
      best_vm.labels = br.labels;
      best_vm.score = br.unrealizable;
      best_vm.energy = e;
      best_vm.branch = br.direction;
    }
  };
  // once the first valid, all-monotone labeling is met (where the paper's search stops), the
  // realizability defects come into play (before, the search is the paper's, step for step)
  const auto close_first_valid_monotone = [&]() {
    if(first_vm.empty() || first_vm_closed)
      return;
    first_vm_closed = true;
    shared.realizability_active = true;
    for(auto& br : branches)
      br->analyse(shared, np);
  };
  const auto unfreeze_unrealizable = [&]() {
    std::vector<std::size_t> faces;
    for(auto& br : branches)
      if(br->unrealizable != std::size_t(-1) && br->unrealizable > 0)
        for(std::size_t c : br->unrealizable_charts)
          faces.insert(faces.end(), br->seg.chart_faces(c).begin(), br->seg.chart_faces(c).end());
    if(faces.empty() || shared.unfreeze(faces) == 0)
      return;
    for(auto& br : branches)
      for(std::size_t f = 0; f < br->labels.size(); ++f)
        br->refresh_unary(shared, f);
  };
  bool finished_best_vm = false;
  const auto finish_best_valid_monotone = [&](const std::string& reason) {
    finished_best_vm = true;
    labels = best_vm.labels;
    result.valid = result.all_monotone = true;
    result.stop_reason = reason;
    result.branch = best_vm.branch;
    result.unrealizable_score = best_vm.score;
  };

  const std::vector<std::size_t> start_labels = labels;
  const std::size_t start_score = branches[0]->paper_score();
  record(*branches[0]);
  close_first_valid_monotone();
  if(branches[0]->is_done())
  {
    finish(*branches[0], "the start labeling is valid and all-monotone");
    result.energy = energy.evaluate(labels);
    return result;
  }
  if(result.mode == Hill_climbing_mode::NONE)
  {
    finish(*branches[0], "hill climbing disabled");
    result.energy = energy.evaluate(labels);
    return result;
  }

  // a start labeling without all six labels (the §3.1 graph cut drops labels at a very high
  // compactness) is far from any valid labeling: restart from the §3.1 labeling at a lower
  // compactness (c / 1.5, c / 1.5^2, ...), the first one with all six labels, and search from there
  // with the energy at the requested compactness
  {
    const auto has_all_labels = [](const std::vector<std::size_t>& l) {
      std::array<bool, NUMBER_OF_LABELS> used{};
      for(std::size_t x : l)
        used[x] = true;
      return std::find(used.begin(), used.end(), false) == used.end();
    };
    if(!has_all_labels(labels))
    {
      const std::vector<std::vector<std::size_t> > rings =
        internal::face_one_rings(tm, CGAL::get_initialized_face_index_map(tm, np));
      double c = energy.compactness();
      for(int k = 0; k < 6 && result.start_compactness == 0.; ++k)
      {
        c /= 1.5;
        const Labeling_energy reduced(
          tm, parameters::compactness(
                c, parameters::fidelity_sigma(
                     energy.fidelity_sigma(),
                     parameters::compactness_sigma(energy.compactness_sigma(),
                                                   parameters::energy_weighting(energy.weighting(), np)))));
        std::vector<std::size_t> l;
        const Initial_labeling_result r = internal::label_faces_impl(
          reduced, rings, choose_parameter(get_parameter(np, internal_np::max_corner_split_rounds), std::size_t(3)), l);
        if(r.success && has_all_labels(l) && energy.evaluate(l) < std::numeric_limits<double>::infinity())
        {
          result.start_compactness = c;
          labels = l;
          for(auto& br : branches)
          {
            br->labels = l;
            br->analyse(shared, np);
          }
        }
      }
      record(*branches[0]);
      close_first_valid_monotone();
      if(branches[0]->is_done())
      {
        finish(*branches[0], "the labeling at compactness " + std::to_string(result.start_compactness) +
                               " is valid and all-monotone (labels were missing at the requested compactness)");
        result.energy = energy.evaluate(labels);
        return result;
      }
    }
  }

  result.frozen_charts += shared.freeze_good_charts(branches);
  for(auto& br : branches)
    br->after_freeze(shared, source_of_freeze(), np);

  const auto for_each_branch = [&](const std::function<void(Branch&)>& f) {
#ifdef CGAL_LINKED_WITH_TBB
    tbb::parallel_for(std::size_t(0), branches.size(), [&](std::size_t b) { f(*branches[b]); });
#else
    for(auto& br : branches)
      f(*br);
#endif
  };

  const std::vector<std::array<std::size_t, 3> > triangles = internal::segmentation_triangles(branches[0]->seg);
  std::vector<std::size_t> failed_cleanup;
  Branch* winner = nullptr;
  std::size_t best_score_seen = (std::numeric_limits<std::size_t>::max)(), iterations_without_progress = 0;
  for(std::size_t it = 0; it < max_iterations; ++it)
  {
    if(elapsed() > time_limit)
    {
      result.cap_reached = true;
      result.stop_reason = "time limit reached";
      break;
    }
    ++result.iterations;
    for_each_branch([&](Branch& br) {
      br.perturb(shared);
      br.relabel(shared);
      br.analyse(shared, np);
    });
#ifdef CGAL_POLYCUBE_DEBUG
    std::cerr << "it " << it << " frozen faces " << shared.number_of_frozen_faces << " |";
    for(auto& br : branches)
    {
      if(!(energy.evaluate(br->labels) < std::numeric_limits<double>::infinity()))
        std::cerr << "hill_climb: iteration " << it << " branch " << br->direction << " infeasible after relabel\n";
      std::cerr << " b" << br->direction << ": ch " << br->seg.number_of_charts() << " def " << br->defects.size()
                << " tp " << br->mono.number_of_turning_points() << " sc " << br->score << " st " << br->step;
    }
    std::cerr << "\n";
#endif
    result.graph_cuts += branches.size();
    for(auto& br : branches)
      record(*br);
    close_first_valid_monotone();
    unfreeze_unrealizable();

    // a branch that reached a valid, all-monotone (and realizable) labeling ends the search
    double best_energy = std::numeric_limits<double>::infinity();
    for(auto& br : branches)
      if(br->is_done())
      {
        const double e = energy.evaluate(br->labels);
        if(e < best_energy)
        {
          best_energy = e;
          winner = br.get();
        }
      }
    if(winner != nullptr)
    {
      finish(*winner, best_vm.score == std::size_t(-1) || result.realizability_iterations == 0
                        ? "valid and all-monotone" : "valid, all-monotone and realizable");
      break;
    }
    if(best_vm.score != std::size_t(-1) && ++result.realizability_iterations > max_realizability)
    {
      --result.realizability_iterations;
      finish_best_valid_monotone("valid and all-monotone; " + std::to_string(max_realizability) +
                                 " more iterations did not make it realizable");
      break;
    }

    // the paper merges a chart with fewer than four neighbours into a neighbour when the search
    // cannot remove it; do it as soon as the best branch has not improved for a while
    {
      Branch& best = *shared.best_branch(branches);
      if(best.score < best_score_seen)
      {
        best_score_seen = best.score;
        iterations_without_progress = 0;
      }
      else if(++iterations_without_progress >= 15)
      {
        iterations_without_progress = 0;
        const std::vector<std::size_t> saved = best.labels;
        const std::size_t merged = best.merge_small_charts(shared, np);
        record(best);
        close_first_valid_monotone();
        if(merged > 0 && best.is_done())
        {
          result.merged_charts = merged;
          winner = &best;
          finish(best, "valid and all-monotone after merging small charts");
          break;
        }
        best.labels = saved; // the merge ignores frozen charts: keep searching from the saved state
        // (a clean-up that failed is not retried on the same labeling)
        if(remove_collapsing && best.labels != failed_cleanup &&
           !internal::collapsing_triangles(triangles, best.labels, best.seg.number_of_vertices()).empty())
        {
          // a last turning point is often a one-face notch, which is also a collapsing triangle
          failed_cleanup = best.labels;
          const internal::Collapse_cleanup_result c = internal::remove_collapsing_triangles(best.seg, best.labels, np);
          if(c.relabeled_faces > 0)
          {
            best.analyse(shared, np);
            record(best);
            close_first_valid_monotone();
            if(best.is_done())
            {
              winner = &best;
              finish(best, "valid and all-monotone after removing collapsing triangles");
              break;
            }
            best.labels = saved;
          }
        }
        best.analyse(shared, np);
      }
    }

    // freeze what became good, in branch order, in every branch
    result.frozen_charts += shared.freeze_good_charts(branches);

    if(result.mode == Hill_climbing_mode::RESTARTABLE)
    {
      // restart every branch from the first branch with an event (a freeze or a chart split)
      Branch* source = nullptr;
      for(auto& br : branches)
        if(br->frozen_here > 0 || br->chart_split)
        {
          source = br.get();
          break;
        }
      if(source != nullptr)
      {
        ++result.restarts;
        for(auto& br : branches)
          if(br.get() != source)
            br->restart_from(*source, shared);
      }
    }
    for(auto& br : branches)
      br->after_freeze(shared, source_of_freeze(), np);
#ifdef CGAL_POLYCUBE_DEBUG
    for(auto& br : branches)
      if(!(energy.evaluate(br->labels) < std::numeric_limits<double>::infinity()))
        std::cerr << "hill_climb: iteration " << it << " branch " << br->direction << " infeasible after freeze\n";
#endif

    if(callback)
    {
      Hill_climbing_progress p;
      p.iteration = result.iterations;
      p.frozen_charts = result.frozen_charts;
      p.frozen_faces = shared.number_of_frozen_faces;
      const Branch& best = *shared.best_branch(branches);
      p.turning_points = best.mono.number_of_turning_points();
      p.defects = best.defects.size();
      p.elapsed = elapsed();
      callback(p);
    }
    if(it + 1 == max_iterations)
    {
      result.cap_reached = true;
      result.stop_reason = "iteration cap reached";
    }
  }

  if(winner == nullptr && !finished_best_vm && best_vm.score != std::size_t(-1))
  {
    // a cap stopped the search after a valid, all-monotone labeling was met
    finish_best_valid_monotone("valid and all-monotone; " + result.stop_reason + " before it was realizable");
  }
  else if(winner == nullptr && !finished_best_vm)
  {
    Branch& best = *shared.best_branch(branches);
    result.merged_charts = best.merge_small_charts(shared, np);
    if(best.paper_score() > start_score)
    {
      // the search made things worse: return the start labeling, analysed
      best.labels = start_labels;
      best.analyse(shared, np);
      result.merged_charts = 0;
      result.stop_reason += "; no branch got closer to a valid labeling than the start, which is returned";
    }
    finish(best, result.stop_reason.empty() ? "stopped" : result.stop_reason);
    if(result.valid && result.all_monotone)
      result.stop_reason += "; valid and all-monotone after merging small charts";
  }
  if(!first_vm.empty() && first_vm != labels)
    result.first_valid_monotone_labels.swap(first_vm);
  result.energy = energy.evaluate(labels);
  return result;
}

} // namespace internal
/// \endcond

} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_INTERNAL_HILL_CLIMBING_SEARCH_H
