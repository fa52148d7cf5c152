// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// The candidates of `polycut --stage polycube` (report.json polycube.candidates): labelings solved
// into exact PolyCubes (§3.2.2 boundary optimization and §4), the one with the fewest inverted
// elements kept, and the steps that make more labelings from the kept one while inverted elements
// remain: level splits, chart flips, misaligned pieces, and a stronger untangling.

#ifndef POLYCUT_CANDIDATE_SEARCH_H
#define POLYCUT_CANDIDATE_SEARCH_H

#include "json.h"
#include "options.h"
#include "progress.h"

#include <CGAL/Polycube/Labeling_energy.h>
#include <CGAL/Polycube/chart_label_flip.h>
#include <CGAL/Polycube/chart_level_split.h>
#include <CGAL/Polycube/polycube_candidates.h>
#include <CGAL/Polycube/polycube_chart_defects.h>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace polycut {

// `ParametersAt`: compactness -> the named parameters of the topological step at that compactness
template <typename Mesh, typename ParametersAt>
class Candidate_search
{
  typedef CGAL::Polycube::Polycube_candidate Candidate;

public:
  // `timing` and `parameters`: the report.json sections that the steps add their entries to
  Candidate_search(const Mesh& mesh, const Options& opt, Progress& progress, Json& timing, Json& parameters,
                   const ParametersAt& parameters_at)
    : mesh_(mesh), opt_(opt), progress_(progress), timing_(timing), parameters_(parameters),
      parameters_at_(parameters_at)
  {}

  const Candidate* kept() const { return kept_.get(); }
  bool has_inverted_elements() const { return kept_ && kept_->inverted_elements() > 0; }
  std::size_t candidates_tried() const { return tried_; }
  bool kept_stronger_untangling() const { return kept_stronger_untangling_; }
  const Json& candidates() const { return candidates_; }
  const Json& level_splits() const { return level_splits_; }
  const Json& chart_flips() const { return chart_flips_; }
  const Json& misaligned_pieces() const { return misaligned_pieces_; }
  const Json& tetgen_retries() const { return tetgen_retries_; }
  double tetgen_retries_time() const { return tetgen_retries_time_; }

  // Solves a labeling: the boundary optimization (§3.2.2) on an approximate PolyCube, and the exact
  // PolyCube (§4); when relabelings for realizability were made in a PolyCube that keeps inverted
  // elements, the same labeling is also solved without them (the measure of realizability is
  // necessary, not sufficient: PC::solve_polycube_labeling()); when the best of these relabeled
  // faces, keeps inverted elements and has fewer than the kept candidate, its final labeling is
  // solved again. Keeps a candidate that has fewer inverted elements than the kept one; true when
  // one was kept.
  bool solve(const std::string& source, double c, const std::vector<std::size_t>& l)
  {
    return solve(source, c, l, opt_.tetgen_switches);
  }
  // the same on the tetrahedral mesh of the TetGen switches `tetgen_switches`; with `solve_again_always`,
  // the final labeling is solved again even when the first PolyCube has more inverted elements than
  // the kept candidate (its count foretells little of the second's: bench/RESULTS.md, twenty-eighth
  // session)
  bool solve(const std::string& source, double c, const std::vector<std::size_t>& l, const std::string& tetgen_switches,
             bool solve_again_always = false)
  {
    namespace PC = CGAL::Polycube;
    const PC::Polycube_labeling labeling{source, c, l};
    const std::string step =
      "polycube (" + source + (c != opt_.compactness ? ", compactness " + std::to_string(c) : std::string()) +
      (tetgen_switches != opt_.tetgen_switches ? ", TetGen switches " + tetgen_switches : std::string()) + ")";
    progress_.begin(step);
    const double sigma = 0.25;
    if(opt_.boundary_optimization)
      parameters_["boundary_alignment_sigma"] = sigma;
    std::vector<Candidate> made;
    // its final labeling is solved again only when that can give the kept candidate
    PC::solve_polycube_labeling(
      mesh_, labeling, made,
      PC::parameters::solve_again_below(
        kept_ && !solve_again_always ? kept_->inverted_elements() : std::size_t(-1),
        PC::parameters::optimize_boundaries(
          opt_.boundary_optimization,
          PC::parameters::repair_unrealizable_labeling(
            opt_.repair_realizability,
            PC::parameters::untangling_work_limit(
              opt_.untangling_work_limit,
              PC::parameters::untangling_time_limit(
                opt_.untangling_time_limit,
                PC::parameters::tetgen_switches(
                  tetgen_switches,
                  PC::parameters::boundary_alignment_sigma(sigma, parameters_at_(c)).verbose(opt_.verbose))))))));
    std::string summary;
    for(const Candidate& m : made)
    {
      if(!m.boundary_optimization_error.empty() && !m.shared_boundary_optimization)
        progress_.warning(std::string("boundary optimization skipped: ") + m.boundary_optimization_error);
      if(m.boundary_optimization_ran && !m.shared_boundary_optimization)
        summary += "boundary optimization: " + std::to_string(m.boundary_optimization.faces_changed) + " faces changed; ";
      summary += std::to_string(m.polycube.tets.tetrahedra.size()) + " tetrahedra, " +
                 std::to_string(m.polycube.flipped_tetrahedra) + " inverted, " +
                 std::to_string(m.polycube.flipped_triangles) + " flipped triangles" +
                 (m.repair_realizability ? "" : " (without relabelings for realizability)") +
                 (m.solved_again ? " (its final labeling solved again)" : "") +
                 (m.polycube.charts_with_handles > 0
                    ? " (" + std::to_string(m.polycube.charts_with_handles) + " charts with a handle: cannot be clean)"
                    : std::string()) +
                 "; ";
    }
    progress_.end(step, summary.substr(0, summary.size() - 2));
    bool replaced = false;
    for(Candidate& m : made)
      replaced = consider(std::move(m)) || replaced;
    return replaced;
  }

  // While inverted elements remain: the charts of the kept candidate whose PolyCube face is not a
  // valid polygon or that have a handle, split at a level of their axis
  // (PC::split_charts_at_levels()), again from the result while that gives the kept candidate (3
  // rounds at most); then, when several charts were split together and inverted elements remain,
  // each of them alone (at most 3, those with the most inverted triangles first), each from the
  // kept candidate; after a kept round, the next is taken among the charts to split of the new kept
  // candidate (those of the old one may be split or valid now).
  void split_charts_at_levels()
  {
    Json rounds = Json::array();
    std::size_t rounds_run = 0;
    double time = 0.;
    // one round: the charts of the kept candidate holding `faces` split at a level, and the result
    // solved; true when that gives the kept candidate
    const auto round = [&](const std::vector<std::size_t>& faces, bool single) {
      Json ls = Json::object();
      ls["charts"] = faces.size();
      ls["from"] = kept_->source;
      if(single)
        ls["face"] = faces.front();
      ++rounds_run;
      const std::string step = "level splits of " + std::to_string(faces.size()) + " charts (" + kept_->source + ")";
      progress_.begin(step);
      const double c = kept_->compactness;
      const auto p = parameters_at_(c);
      const CGAL::Polycube::Labeling_energy e(mesh_, p);
      const std::vector<std::size_t> from = kept_->labels;
      const CGAL::Polycube::Level_split_result r = CGAL::Polycube::split_charts_at_levels(mesh_, e, from, faces, p);
      ls["found"] = r.found;
      ls["splits_tried"] = r.splits_tried;
      ls["searches"] = r.searches;
      if(r.found)
      {
        ls["quantile"] = r.quantile;
        ls["hole_cut"] = r.hole_cut;
        ls["rings"] = r.rings;
        ls["searched"] = r.searched;
        ls["unrealizable_score"] = r.unrealizable_score;
      }
      time += progress_.end(step, r.found ? "a valid, all-monotone labeling (score " + std::to_string(r.unrealizable_score) + ")"
                                          : std::string("no valid, all-monotone labeling"));
      const bool improved = r.found && solve("level_split", c, r.labels);
      ls["kept"] = improved;
      rounds.push_back(ls);
      return improved;
    };
    for(unsigned int k = 0; k < 3 && has_inverted_elements(); ++k)
    {
      std::vector<std::size_t> faces;
      for(const auto& d : charts_to_split())
        faces.push_back(d.first);
      if(faces.empty())
      {
        Json ls = Json::object();
        ls["charts"] = 0;
        ls["from"] = kept_->source;
        ++rounds_run;
        rounds.push_back(ls);
        break;
      }
      if(!round(faces, false))
        break;
    }
    if(has_inverted_elements())
    {
      std::vector<std::pair<std::size_t, std::size_t> > charts = sorted_charts_to_split();
      const bool several = charts.size() > 1;
      std::vector<std::size_t> tried; // the faces of the charts split alone
      for(std::size_t k = 0; several && k < 3 && has_inverted_elements(); ++k)
      {
        const auto next = std::find_if(charts.begin(), charts.end(), [&](const std::pair<std::size_t, std::size_t>& d) {
          return std::find(tried.begin(), tried.end(), d.first) == tried.end();
        });
        if(next == charts.end())
          break;
        tried.push_back(next->first);
        if(round(std::vector<std::size_t>(1, next->first), true))
          charts = sorted_charts_to_split();
      }
    }
    if(rounds_run > 0)
    {
      level_splits_["rounds"] = rounds;
      timing_["level_splits"] = time;
    }
  }

  // While inverted elements remain: the misaligned charts near the kept candidate's defective
  // charts flipped to the opposite label of their axis (PC::flip_misaligned_charts()), and that
  // labeling solved.
  void flip_misaligned_charts()
  {
    relabeling_step("chart flips", "chart_flip", "chart_flips", chart_flips_, [&](const std::vector<std::size_t>& faces, double c) {
      const CGAL::Polycube::Chart_flip_result r =
        CGAL::Polycube::flip_misaligned_charts(mesh_, kept_->labels, faces, parameters_at_(c));
      chart_flips_["misaligned_charts"] = r.misaligned_charts;
      chart_flips_["flipped_charts"] = r.flipped_faces.size();
      Json flipped = Json::array();
      for(std::size_t k = 0; k < r.flipped_faces.size(); ++k)
      {
        Json fj = Json::object();
        fj["face"] = r.flipped_faces[k];
        fj["alignment"] = r.alignments[k];
        flipped.push_back(fj);
      }
      chart_flips_["flipped"] = flipped;
      return std::make_pair(r, std::to_string(r.flipped_faces.size()) + " of " + std::to_string(r.misaligned_charts) +
                                 " misaligned charts flipped");
    });
  }

  // While inverted elements remain: the pieces of the charts near the kept candidate's defective
  // charts whose faces look against their label, relabeled (with a wall of another axis when they
  // get the opposite label: PC::relabel_misaligned_pieces()), and that labeling solved.
  void relabel_misaligned_pieces()
  {
    relabeling_step("misaligned pieces", "misaligned_pieces", "misaligned_pieces", misaligned_pieces_,
                    [&](const std::vector<std::size_t>& faces, double c) {
      const CGAL::Polycube::Piece_relabel_result r =
        CGAL::Polycube::relabel_misaligned_pieces(mesh_, kept_->labels, faces, parameters_at_(c));
      misaligned_pieces_["misaligned_pieces"] = r.misaligned_pieces;
      misaligned_pieces_["relabeled_pieces"] = r.relabeled_faces.size();
      Json relabeled = Json::array();
      for(std::size_t k = 0; k < r.relabeled_faces.size(); ++k)
      {
        Json pj = Json::object();
        pj["face"] = r.relabeled_faces[k];
        pj["faces"] = r.piece_sizes[k];
        pj["wall_faces"] = r.wall_sizes[k];
        pj["label"] = r.piece_labels[k];
        pj["alignment"] = r.alignments[k];
        relabeled.push_back(pj);
      }
      misaligned_pieces_["relabeled"] = relabeled;
      if(r.found)
        misaligned_pieces_["turning_points"] = r.turning_points;
      return std::make_pair(r, std::to_string(r.relabeled_faces.size()) + " of " + std::to_string(r.misaligned_pieces) +
                                 " misaligned pieces relabeled");
    });
  }

  // While inverted elements remain: the kept candidate's final labeling (its relabelings included),
  // then those of the runners-up (the `max_runners_up` other candidates with the fewest inverted
  // elements, distinct final labelings or compactnesses), solved again on the tetrahedral mesh of each of
  // `opt_.tetgen_retries` in turn (each final labeling solved again when relabelings were made), each
  // kept when it has fewer inverted elements than the kept candidate then. Some inverted tetrahedra are owed to the mesh, not to the labeling:
  // dancing_children's last two span a gap between two charts of its PolyCube whatever the labeling
  // steps do, and are gone on the meshes of q1.4 to q1.6; and the order of two labelings on one mesh
  // need not be their order on another (in_volume_twist_remeshed: bench/RESULTS.md, twenty-seventh
  // and twenty-eighth sessions). True when one ran.
  bool retetrahedralize()
  {
    bool ran = false;
    for(const std::string& switches : opt_.tetgen_retries)
    {
      if(!has_inverted_elements())
        break;
      // taken before the solves, which change the kept candidate and the runners-up
      std::vector<Solved_labeling> todo{Solved_labeling{kept_->source, kept_->compactness, kept_->polycube.labels,
                                                        kept_->tetgen_switches, kept_->inverted_elements()}};
      for(const Solved_labeling& r : runners_up_)
        if(r.compactness != kept_->compactness || r.labels != kept_->polycube.labels)
          todo.push_back(r);
      for(std::size_t rank = 0; rank < todo.size() && has_inverted_elements(); ++rank)
      {
        const Solved_labeling& from = todo[rank];
        if(switches == from.tetgen_switches)
          continue;
        const std::size_t before = tried_;
        const auto start = std::chrono::steady_clock::now();
        Json entry = Json::object();
        entry["tetgen_switches"] = switches;
        entry["rank"] = rank;
        entry["from"] = from.source;
        entry["from_tetgen_switches"] = from.tetgen_switches;
        entry["from_inverted_elements"] = from.inverted_elements;
        entry["kept"] = solve(from.source, from.compactness, from.labels, switches, true);
        entry["candidates"] = tried_ - before;
        const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        entry["time_s"] = t;
        tetgen_retries_time_ += t;
        tetgen_retries_.push_back(entry);
        ran = true;
      }
    }
    return ran;
  }

  // When every candidate keeps inverted elements: the kept one's labeling once more with a stronger
  // untangling (the untangling is chaotic: kept only when it leaves fewer inverted elements).
  void untangle_stronger()
  {
    namespace PC = CGAL::Polycube;
    if(!has_inverted_elements())
      return;
    const std::string step = "polycube (" + kept_->source + ", stronger untangling)";
    progress_.begin(step);
    Candidate s = PC::solve_polycube_candidate_again(
      mesh_, *kept_,
      PC::parameters::number_of_untangling_inner_iterations(
        2u * kept_->untangling_inner_iterations,
        PC::parameters::untangling_stall_iterations(
          2u * kept_->untangling_stall_iterations,
          PC::parameters::untangling_work_limit(
            opt_.untangling_work_limit,
            PC::parameters::untangling_time_limit(
              opt_.untangling_time_limit,
              PC::parameters::enforce_side_orders(
                opt_.enforce_side_orders,
                PC::parameters::tetgen_switches(kept_->tetgen_switches).verbose(opt_.verbose)))))));
    timing_["stronger_untangling"] = progress_.end(step, std::to_string(s.polycube.flipped_tetrahedra) + " inverted, " +
                                                           std::to_string(s.polycube.flipped_triangles) +
                                                           " flipped triangles");
    kept_stronger_untangling_ = consider(std::move(s));
  }

private:
  // the entry of a candidate in report.json polycube.candidates
  static Json describe(const Candidate& c)
  {
    Json e = Json::object();
    e["labeling"] = c.source;
    e["compactness"] = c.compactness;
    e["repair_realizability"] = c.repair_realizability;
    e["solved_again"] = c.solved_again;
    e["untangling_inner_iterations"] = c.untangling_inner_iterations;
    e["untangling_stall_iterations"] = c.untangling_stall_iterations;
    e["tetgen_switches"] = c.tetgen_switches;
    e["relabeled_faces"] = c.polycube.relabeled_faces;
    e["realizability_moves"] = c.polycube.realizability_moves;
    e["flipped_tetrahedra"] = c.polycube.flipped_tetrahedra;
    e["flipped_triangles"] = c.polycube.flipped_triangles;
    e["time_s"] = c.own_time();
    return e;
  }

  // a step that relabels the kept candidate near its defective charts, while inverted elements
  // remain: `relabel(faces, compactness)` fills `section` and returns the result (with `found` and
  // `labels`) and a summary; the labeling found is solved as a candidate of source `source`, and
  // the step's time is timing_s[`key`]
  template <typename Relabel>
  void relabeling_step(const std::string& title, const std::string& source, const std::string& key, Json& section,
                       const Relabel& relabel)
  {
    if(!has_inverted_elements())
      return;
    const std::string step = title + " (" + kept_->source + ")";
    progress_.begin(step);
    const std::vector<std::size_t> faces = defective_chart_faces();
    const double c = kept_->compactness;
    section["from"] = kept_->source;
    section["defective_charts"] = faces.size();
    const auto r = relabel(faces, c);
    const double t = progress_.end(step, r.second);
    section["kept"] = r.first.found && solve(source, c, r.first.labels);
    timing_[key] = t;
  }

  // records a candidate, and keeps it when it has fewer inverted elements than the kept one
  bool consider(Candidate&& m)
  {
    candidates_.push_back(describe(m));
    ++tried_;
    if(kept_ && m.inverted_elements() >= kept_->inverted_elements())
    {
      remember_runner_up(m);
      return false;
    }
    if(kept_)
      remember_runner_up(*kept_);
    kept_.reset(new Candidate(std::move(m)));
    return true;
  }

  // a candidate not kept (or no longer) among the runners-up, when its final labeling at its
  // compactness (which the boundary optimization of a solve depends on) is new and it is among the
  // `max_runners_up` with the fewest inverted elements (the first of equals stays)
  void remember_runner_up(const Candidate& c)
  {
    const std::vector<std::size_t>& labels = c.polycube.labels;
    const std::size_t inverted = c.inverted_elements();
    const auto same = std::find_if(runners_up_.begin(), runners_up_.end(), [&](const Solved_labeling& r) {
      return r.compactness == c.compactness && r.labels == labels;
    });
    if(same != runners_up_.end())
    {
      if(same->inverted_elements <= inverted)
        return;
      runners_up_.erase(same);
    }
    const auto at = std::find_if(runners_up_.begin(), runners_up_.end(),
                                 [&](const Solved_labeling& r) { return r.inverted_elements > inverted; });
    runners_up_.insert(at, Solved_labeling{c.source, c.compactness, labels, c.tetgen_switches, inverted});
    if(runners_up_.size() > max_runners_up)
      runners_up_.pop_back();
  }

  // the charts of the kept candidate whose PolyCube face is not a valid polygon or that have a
  // handle, with the number of their inverted triangles
  std::vector<std::pair<std::size_t, std::size_t> > charts_to_split() const
  {
    std::vector<std::pair<std::size_t, std::size_t> > out;
    for(const CGAL::Polycube::Polycube_chart_defect& d : CGAL::Polycube::polycube_chart_defects(mesh_, kept_->polycube))
      if(d.polygon != "valid" || d.genus > 0)
        out.emplace_back(d.face, d.inverted_triangles);
    return out;
  }
  // the same, those with the most inverted triangles first
  std::vector<std::pair<std::size_t, std::size_t> > sorted_charts_to_split() const
  {
    std::vector<std::pair<std::size_t, std::size_t> > charts = charts_to_split();
    std::stable_sort(charts.begin(), charts.end(),
                     [](const std::pair<std::size_t, std::size_t>& x, const std::pair<std::size_t, std::size_t>& y) {
                       return x.second > y.second;
                     });
    return charts;
  }
  // a face of each defective chart of the kept candidate (PC::polycube_chart_defects())
  std::vector<std::size_t> defective_chart_faces() const
  {
    std::vector<std::size_t> faces;
    for(const CGAL::Polycube::Polycube_chart_defect& d : CGAL::Polycube::polycube_chart_defects(mesh_, kept_->polycube))
      faces.push_back(d.face);
    return faces;
  }

  const Mesh& mesh_;
  const Options& opt_;
  Progress& progress_;
  Json& timing_;
  Json& parameters_;
  ParametersAt parameters_at_;
  std::unique_ptr<Candidate> kept_;
  // a candidate's final labeling, to be solved on another tetrahedral mesh
  struct Solved_labeling
  {
    std::string source;
    double compactness;
    std::vector<std::size_t> labels;
    std::string tetgen_switches;
    std::size_t inverted_elements;
  };
  static constexpr std::size_t max_runners_up = 2;
  std::vector<Solved_labeling> runners_up_; // fewest inverted elements first (retetrahedralize())
  Json candidates_ = Json::array();
  std::size_t tried_ = 0;
  bool kept_stronger_untangling_ = false;
  Json level_splits_ = Json::object();      // the level splits' section (empty: not run)
  Json chart_flips_ = Json::object();       // the chart flips' section (empty: not run)
  Json misaligned_pieces_ = Json::object(); // the piece relabelings' section (empty: not run)
  Json tetgen_retries_ = Json::array();     // the solves on other tetrahedral meshes (empty: none ran)
  double tetgen_retries_time_ = 0.;
};

} // namespace polycut

#endif // POLYCUT_CANDIDATE_SEARCH_H
