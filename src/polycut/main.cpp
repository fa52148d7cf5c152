// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// The `polycut` command: a thin layer over the CGAL Polycube headers (see ARCHITECTURE.md §4).

#include "json.h"
#include "options.h"
#include "candidate_search.h"
#include "progress.h"
#include "report.h"

#include <CGAL/Polycube/IO/labels.h>
#include <CGAL/Polycube/Segmentation.h>
#include <CGAL/Polycube/axis_orientation.h>
#include <CGAL/Polycube/boundary_optimization.h>
#include <CGAL/Polycube/exact_polycube.h>
#include <CGAL/Polycube/hill_climbing.h>
#include <CGAL/Polycube/label_faces.h>
#include <CGAL/Polycube/polycube_candidates.h>
#include <CGAL/Polycube/polycube_chart_defects.h>
#include <CGAL/Polycube/chart_level_split.h>
#include <CGAL/Polycube/chart_label_flip.h>
#include <CGAL/Polycube/polycube_deformation.h>
#include <CGAL/Polycube/turning_points.h>
#include <CGAL/Polycube/read_input_mesh.h>
#include <CGAL/Polycube/surface_metrics.h>
#include <CGAL/Polycube/tetrahedralize.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/global_control.h>
#endif

#include <algorithm>
#include <exception>
#include <filesystem>
#include <functional>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#ifndef POLYCUBE_VERSION
#define POLYCUBE_VERSION "unknown"
#endif

namespace PC = CGAL::Polycube;
typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;

namespace {

int run(const polycut::Options& opt)
{
  namespace fs = std::filesystem;
  polycut::Progress progress(opt.quiet);

#ifdef CGAL_LINKED_WITH_TBB
  std::unique_ptr<tbb::global_control> threads;
  if(opt.threads > 0)
    threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, opt.threads);
#endif

  const fs::path outdir = opt.output_directory.empty()
                            ? fs::path("polycut_out") / fs::path(opt.input).stem()
                            : fs::path(opt.output_directory);

  polycut::Json report = polycut::Json::object();
  report["version"] = POLYCUBE_VERSION;
  polycut::Json& timing = report["timing_s"];
  timing = polycut::Json::object();

  // --- load --------------------------------------------------------------------------
  progress.begin("load");
  Mesh input_mesh;
  PC::Input_report input;
  PC::read_input_mesh(opt.input, input_mesh, input); // throws PC::Input_error
  timing["load"] = progress.end("load", std::to_string(input.faces) + " faces, genus " + std::to_string(input.genus));
  for(const std::string& r : input.repairs)
    progress.warning("repaired: " + r);
  for(const std::string& w : input.warnings)
    progress.warning(w);
  report["input"] = polycut::input_section(input);

  // --- orientation: the rotation in which the faces look most along the axes ---------------
  // (PC::best_axis_orientation()); `mesh` is the input, rotated when that gains enough
  progress.begin("orientation");
  const PC::Axis_orientation orientation = PC::best_axis_orientation(input_mesh);
  const bool rotated = opt.best_orientation() && orientation.gain() >= polycut::min_orientation_gain;
  Mesh mesh = input_mesh;
  if(rotated)
    for(Mesh::Vertex_index v : mesh.vertices())
    {
      const K::Point_3& p = mesh.point(v);
      const std::array<double, 3> q = orientation.rotate({{p.x(), p.y(), p.z()}});
      mesh.point(v) = K::Point_3(q[0], q[1], q[2]);
    }
  report["orientation"] = polycut::orientation_section(orientation, opt.best_orientation() ? "best" : "input", rotated);
  timing["orientation"] = progress.end(
    "orientation", rotated ? "rotated by " + std::to_string(orientation.angle) + " degrees, misalignment " +
                               std::to_string(orientation.input_misalignment) + " -> " +
                               std::to_string(orientation.misalignment)
                           : "input axes, misalignment " + std::to_string(orientation.input_misalignment) +
                               " (a rotation of " + std::to_string(orientation.angle) + " degrees would gain " +
                               std::to_string(orientation.gain()) +
                               (opt.best_orientation() ? ", below " + std::to_string(polycut::min_orientation_gain)
                                                       : std::string("; --orientation input")) +
                               ")");
  // the turning points on the input's surface
  const auto in_input_axes = [&](PC::Monotonicity_analysis m) {
    if(rotated)
      for(PC::Turning_point& tp : m.turning_points)
        tp.position = orientation.rotate_back(tp.position);
    return m;
  };

  std::error_code ec;
  fs::create_directories(outdir, ec);
  if(ec || !fs::is_directory(outdir))
    throw std::runtime_error("cannot create the output folder '" + outdir.string() + "'" +
                             (ec ? ": " + ec.message() : std::string()));

  // --- parameters ----------------------------------------------------------------------
  const PC::Energy_weighting weighting =
    opt.energy_weighting == "none"          ? PC::Energy_weighting::NONE
    : opt.energy_weighting == "scale_free" ? PC::Energy_weighting::SCALE_FREE
                                           : PC::Energy_weighting::AREA_LENGTH;
  polycut::Json& parameters = report["parameters"];
  parameters["compactness"] = opt.compactness;
  parameters["fidelity_sigma"] = 0.2;
  parameters["compactness_sigma"] = 0.25;
  parameters["energy_weighting"] = opt.energy_weighting;
  parameters["hill_climbing"] = opt.hill_climbing;
  parameters["stage"] = polycut::stage_name(opt.stage);
  parameters["threads"] = opt.threads;
  parameters["boundary_optimization"] = opt.boundary_optimization ? "on" : "off";
  parameters["slivers"] = opt.absorb_slivers ? "absorb" : "keep";
  parameters["realizability_iterations"] = opt.realizability_iterations;
  parameters["repair_realizability"] = opt.repair_realizability ? "on" : "off";
  parameters["untangling_work_limit"] = opt.untangling_work_limit;
  parameters["untangling_time_limit"] = opt.untangling_time_limit;
  parameters["tetgen_switches"] = opt.tetgen_switches;
  parameters["tetgen_retries"] = polycut::Json::array(opt.tetgen_retries);
  parameters["stronger_untangling"] = opt.stronger_untangling ? "on" : "off";
  parameters["enforce_side_orders"] = opt.enforce_side_orders ? "on" : "off";
  parameters["level_splits"] = opt.level_splits ? "on" : "off";
  parameters["chart_flips"] = opt.chart_flips ? "on" : "off";
  parameters["misaligned_pieces"] = opt.misaligned_pieces ? "on" : "off";
  parameters["orientation"] = opt.best_orientation() ? "best" : "input";
  parameters["min_orientation_gain"] = polycut::min_orientation_gain;
  // a given labeling is not labeled again at other compactness values
  parameters["compactness_retries"] =
    polycut::Json::array(opt.labels_file.empty() ? opt.compactness_retries : std::vector<double>());
  parameters["axis_stretches"] =
    polycut::Json::array(opt.labels_file.empty() ? opt.axis_stretches : std::vector<double>());

  // --- graph cut (§3.1) ----------------------------------------------------------------
  const std::size_t rounds = opt.stage == polycut::Stage::GRAPHCUT ? 0 : 3;
  parameters["max_corner_split_rounds"] = rounds;
  parameters["perturbation_delta"] = 0.01;
  parameters["perturbation_radius"] = 0.05;
  // the named parameters of the topological step at compactness c (with the exact stage's
  // `enforce_side_orders`, which every solve of a labeling takes from them)
  const auto parameters_at = [&](double c) {
    return PC::parameters::enforce_side_orders(
      opt.enforce_side_orders,
      PC::parameters::max_corner_split_rounds(
        rounds, PC::parameters::compactness(c, PC::parameters::energy_weighting(weighting))));
  };
  typedef decltype(parameters_at(1.)) Labeling_parameters;
  // the graph cut of §3.1 at compactness c: labels and the result
  const auto graph_cut = [&](const PC::Labeling_energy& e, std::vector<std::size_t>& l) {
    // the reader collects garbage: face indices are 0..n-1 in input order
    return PC::internal::label_faces_impl(e, PC::internal::face_one_rings(mesh, get(CGAL::face_index, mesh)), rounds, l);
  };
  const Labeling_parameters np = parameters_at(opt.compactness);
  const PC::Labeling_energy energy(mesh, np);
  std::vector<std::size_t> labels;
  PC::Segmentation<Mesh> seg(mesh);
  polycut::Json& labeling = report["labeling"];
  PC::Monotonicity_analysis initial_mono;
  // when the search went on for realizability: the first valid, all-monotone labeling it met
  std::vector<std::size_t> first_valid_monotone_labels, unsplit_labels;
  const PC::Hill_climbing_mode mode = opt.hill_climbing == "none" ? PC::Hill_climbing_mode::NONE
                                      : opt.hill_climbing == "restartable" ? PC::Hill_climbing_mode::RESTARTABLE
                                                                          : PC::Hill_climbing_mode::FAST;
  // the hill climbing of §3.2 on `m` (the mesh, or a copy scaled along an axis) from the labels l,
  // with energy e of parameters p; progress under `step`
  const auto hill_climb = [&](const Mesh& m, const PC::Labeling_energy& e, const Labeling_parameters& p,
                              std::vector<std::size_t>& l, const std::string& step) {
    const std::function<void(const PC::Hill_climbing_progress&)> on_iteration =
      [&progress, step](const PC::Hill_climbing_progress& hp) {
        progress.update(step, "iteration " + std::to_string(hp.iteration) + ", " +
                                std::to_string(hp.frozen_charts) + " charts frozen, " +
                                std::to_string(hp.turning_points) + " turning points and " +
                                std::to_string(hp.defects) + " defects left");
      };
    return PC::hill_climb(m, e, l,
                          PC::parameters::hill_climbing_mode(
                            mode, PC::parameters::hill_climbing_callback(
                                    on_iteration, PC::parameters::absorb_sliver_charts(
                                                    opt.absorb_slivers, PC::parameters::max_realizability_iterations(
                                                                          std::size_t(opt.realizability_iterations), p)))));
  };
  // the topological step again (graph cut and hill climbing) on `m` (the mesh, or a copy scaled
  // along an axis) with parameters p, for the retries of the candidate chain: its report entry gets
  // the iterations and the stop reason (or why the graph cut failed) and the time, added to `time`;
  // false when the graph cut failed
  const auto label_again = [&](const Mesh& m, const Labeling_parameters& p, const std::string& step,
                               std::vector<std::size_t>& l, PC::Hill_climbing_result& hr, polycut::Json& entry,
                               double& time) {
    progress.begin(step);
    const PC::Labeling_energy e(m, p);
    const PC::Initial_labeling_result r = graph_cut(e, l);
    if(!r.success)
    {
      entry["graphcut_failed"] = r.message;
      const double t = progress.end(step, "graph cut failed");
      entry["time_s"] = t;
      time += t;
      progress.warning(step + ": graph cut failed: " + r.message);
      return false;
    }
    hr = hill_climb(m, e, p, l, step);
    entry["iterations"] = hr.iterations;
    entry["stop_reason"] = hr.stop_reason;
    const double t = progress.end(step, std::to_string(hr.iterations) + " iterations, " + hr.stop_reason);
    entry["time_s"] = t;
    time += t;
    return true;
  };
  const bool given = !opt.labels_file.empty();
  if(given)
  {
    // --- a labeling given in a file, instead of the topological step (§3.1, §3.2) ----------
    progress.begin("labels");
    std::string error;
    if(!PC::IO::read_labels(opt.labels_file, labels, error, num_faces(mesh)))
      throw std::runtime_error(error);
    parameters["labels"] = opt.labels_file;
    labeling["source"] = "file";
    labeling["initial"] = polycut::labeling_section(seg, energy, labels, np, &initial_mono);
    timing["labels"] = progress.end("labels", std::to_string(labels.size()) + " labels read from " + opt.labels_file);
  }
  else
  {
    labeling["source"] = "topological_step";
    progress.begin("graphcut");
    const PC::Initial_labeling_result lr = graph_cut(energy, labels);
    timing["graphcut"] = progress.end("graphcut", "energy " + std::to_string(lr.energy) + ", " +
                                                    std::to_string(lr.split_corners) + " corners split");
    if(!lr.success)
      throw std::runtime_error("graph cut failed: " + lr.message);
    labeling["initial"] = polycut::labeling_section(seg, energy, labels, np, &initial_mono);
    labeling["graphcut"] = polycut::labeling_section(seg, energy, lr.graphcut_labels, np);
    labeling["corner_split"]["rounds"] = lr.corner_split_rounds;
    labeling["corner_split"]["split_corners"] = lr.split_corners;
    labeling["corner_split"]["remaining_high_valence_corners"] = lr.remaining_high_valence_corners;
  }
  const std::vector<std::size_t> initial_labels = labels;

  // --- hill climbing (§3.2) -------------------------------------------------------------
  if(!given && opt.stage != polycut::Stage::GRAPHCUT)
  {
    progress.begin("hill climbing");
    const PC::Hill_climbing_result hc = hill_climb(mesh, energy, np, labels, "hill climbing");
    polycut::Json& h = labeling["hill_climbing"];
    h["mode"] = PC::hill_climbing_mode_name(hc.mode);
    h["iterations"] = hc.iterations;
    h["restarts"] = hc.restarts;
    h["frozen_charts"] = hc.frozen_charts;
    h["graph_cuts"] = hc.graph_cuts;
    h["merged_charts"] = hc.merged_charts;
    h["start_compactness"] = hc.start_compactness; // 0: the search started from the initial labeling
    h["collapsing_triangles_before_cleanup"] = hc.collapsing_triangles_before_cleanup;
    h["collapsing_triangles"] = hc.collapsing_triangles;
    h["collapse_relabeled_faces"] = hc.collapse_relabeled_faces;
    h["cap_reached"] = hc.cap_reached;
    h["realizability_iterations"] = hc.realizability_iterations;
    h["unrealizable_score"] = hc.unrealizable_score;
    h["split_charts"] = hc.split_charts;
    h["level_split_charts"] = hc.level_split_charts;
    first_valid_monotone_labels = hc.first_valid_monotone_labels;
    unsplit_labels = hc.unsplit_labels;
    h["stop_reason"] = hc.stop_reason;
    timing["hill_climbing"] = progress.end("hill climbing", std::to_string(hc.iterations) + " iterations, " +
                                                              hc.stop_reason + "; collapsing triangles " +
                                                              std::to_string(hc.collapsing_triangles_before_cleanup) +
                                                              " -> " + std::to_string(hc.collapsing_triangles));
  }

  // --- boundary optimization (§3.2.2) on an approximate PolyCube, and the exact PolyCube (§4) --
  // of the labeling of the search; when that PolyCube keeps inverted elements and the search went
  // on for realizability, also of the labeling before its chart splits and of the first valid,
  // all-monotone labeling (where the paper's search stops); then the labelings at other compactness
  // values, and the steps that make more labelings from the kept candidate (candidate_search.h).
  // The candidate with the fewest inverted elements is kept.
  polycut::Candidate_search<Mesh, decltype(parameters_at)> search(mesh, opt, progress, timing, parameters, parameters_at);
  polycut::Json compactness_retries = polycut::Json::array();
  std::size_t retries_run = 0;
  polycut::Json axis_stretches = polycut::Json::array(); // the labelings of the input scaled along an axis
  std::size_t stretches_run = 0;
  if(opt.stage == polycut::Stage::POLYCUBE)
  {
    // the labeling of the search at compactness c, then, while inverted elements remain, the one
    // before its chart splits and the first valid, all-monotone one of that search
    const auto solve_labelings = [&](double c, const std::vector<std::size_t>& search_labels,
                                     const std::vector<std::size_t>& unsplit, const std::vector<std::size_t>& first_labels) {
      search.solve("search", c, search_labels);
      if(search.has_inverted_elements() && !unsplit.empty())
        search.solve("unsplit", c, unsplit);
      if(search.has_inverted_elements() && !first_labels.empty() && first_labels != unsplit)
        search.solve("first_valid_monotone", c, first_labels);
    };
    if(given)
      search.solve("given", opt.compactness, labels);
    else
      solve_labelings(opt.compactness, labels, unsplit_labels, first_valid_monotone_labels);
    // while inverted elements remain: the topological step again at other compactness values (not
    // for a given labeling)
    double retry_time = 0.;
    for(double factor : given ? std::vector<double>() : opt.compactness_retries)
    {
      if(!search.has_inverted_elements())
        break;
      const double c = factor * opt.compactness;
      polycut::Json retry = polycut::Json::object();
      retry["compactness"] = c;
      ++retries_run;
      std::vector<std::size_t> l;
      PC::Hill_climbing_result hr;
      const bool labeled =
        label_again(mesh, parameters_at(c), "labeling at compactness " + std::to_string(c), l, hr, retry, retry_time);
      compactness_retries.push_back(retry);
      if(labeled)
        solve_labelings(c, l, hr.unsplit_labels, hr.first_valid_monotone_labels);
    }
    if(!opt.compactness_retries.empty())
      timing["compactness_retries"] = retry_time;
    if(opt.level_splits)
      search.split_charts_at_levels();
    if(opt.chart_flips)
      search.flip_misaligned_charts();
    if(opt.misaligned_pieces)
      search.relabel_misaligned_pieces();
    if(search.retetrahedralize())
      timing["tetgen_retries"] = search.tetgen_retries_time();
    if(opt.stronger_untangling)
      search.untangle_stronger();
    // while inverted elements remain: the topological step again on the input scaled by each factor
    // along each axis in turn, its labeling solved on the input itself (not for a given labeling).
    // Compressing an axis tilts the normals towards it, so the fidelity favours its labels: a tunnel
    // winding around another one, labeled as a straight tube of the other axes (which no PolyCube
    // map can realize), gets steps of that axis (bench/RESULTS.md, thirty-third session).
    double stretch_time = 0.;
    for(double factor : given ? std::vector<double>() : opt.axis_stretches)
      for(int axis = 0; axis < 3 && search.has_inverted_elements(); ++axis)
      {
        const std::string name = std::string(1, "xyz"[axis]);
        Mesh stretched = mesh;
        for(Mesh::Vertex_index v : stretched.vertices())
        {
          const K::Point_3& p = mesh.point(v);
          std::array<double, 3> q{{p.x(), p.y(), p.z()}};
          q[axis] *= factor;
          stretched.point(v) = K::Point_3(q[0], q[1], q[2]);
        }
        polycut::Json entry = polycut::Json::object();
        ++stretches_run;
        entry["axis"] = name;
        entry["factor"] = factor;
        std::vector<std::size_t> l;
        PC::Hill_climbing_result hr;
        const bool labeled = label_again(stretched, np, "labeling with " + name + " scaled by " + std::to_string(factor),
                                         l, hr, entry, stretch_time);
        entry["valid_and_all_monotone"] = labeled && hr.valid && hr.all_monotone;
        axis_stretches.push_back(entry);
        // a labeling that the search could not make valid and all-monotone is not solved; its
        // final labeling is solved again even when its first PolyCube has more inverted elements
        // than the kept one (lion_recon with y scaled by 0.8: 1 / 1, then 0 / 0; bench/RESULTS.md,
        // thirty-fourth session), as in the TetGen retries
        if(labeled && hr.valid && hr.all_monotone)
          search.solve("axis_stretch_" + name, opt.compactness, l, opt.tetgen_switches, true);
      }
    if(stretches_run > 0)
      timing["axis_stretches"] = stretch_time;
  }
  const PC::Polycube_candidate* const kept = search.kept(); // null below stage polycube
  if(kept)
  {
    labels = kept->labels;
    if(opt.boundary_optimization)
    {
      polycut::Json b = polycut::Json::object();
      if(kept->boundary_optimization_ran)
      {
        b = polycut::boundary_optimization_section(kept->boundary_optimization);
        b["deformation_misalignment"] = kept->approximate->misalignment;
        timing["approximate_deformation"] = kept->time_approximate;
        timing["boundary_optimization"] = kept->time_boundary_optimization;
      }
      else
      {
        b["ran"] = false;
        b["reason"] = kept->boundary_optimization_error;
      }
      report["boundary_optimization"] = b;
    }
  }

  // --- outputs ---------------------------------------------------------------------------
  progress.begin("write");
  // the final labeling's energy is the one of the compactness that made it
  const Labeling_parameters final_np = parameters_at(kept ? kept->compactness : opt.compactness);
  std::unique_ptr<PC::Labeling_energy> retry_energy;
  if(kept && kept->compactness != opt.compactness)
    retry_energy.reset(new PC::Labeling_energy(mesh, final_np));
  const PC::Labeling_energy& final_energy = retry_energy ? *retry_energy : energy;
  if(retries_run > 0)
    labeling["compactness_retries"] = compactness_retries;
  if(stretches_run > 0)
    labeling["axis_stretches"] = axis_stretches;
  PC::Monotonicity_analysis final_mono;
  labeling["final"] = polycut::labeling_section(seg, final_energy, labels, final_np, &final_mono);
  const bool valid = seg.is_valid(), monotone = final_mono.all_monotone();
  const auto write_or_throw = [](bool ok, const fs::path& p) {
    if(!ok)
      throw std::runtime_error("cannot write '" + p.string() + "'");
  };
  if(!given) // the graph-cut labeling
    write_or_throw(PC::IO::write_labels((outdir / "initial_labels.txt").string(), initial_labels),
                   outdir / "initial_labels.txt");
  write_or_throw(PC::IO::write_labels((outdir / "labels.txt").string(), labels), outdir / "labels.txt");
  write_or_throw(PC::IO::write_segmentation_PLY((outdir / "segmentation.ply").string(), input_mesh, labels),
                 outdir / "segmentation.ply");
  write_or_throw(PC::write_turning_points_xyz((outdir / "turning_points.xyz").string(), in_input_axes(initial_mono)),
                 outdir / "turning_points.xyz");
  write_or_throw(PC::write_turning_points_xyz((outdir / "final_turning_points.xyz").string(), in_input_axes(final_mono)),
                 outdir / "final_turning_points.xyz");
  timing["write"] = progress.end("write", outdir.string());
  if(!valid || !monotone)
    progress.warning(std::string("the final labeling is ") + (valid ? "valid" : "not valid") + " and " +
                     (monotone ? "all-monotone" : "not all-monotone") + " (see report.json labeling.final)");

  // --- exact PolyCube (§4): the kept candidate ------------------------------------------
  if(kept)
  {
    const PC::Polycube_result& pc = kept->polycube;
    polycut::Json& j = report["polycube"];
    j["labeling"] = kept->source;
    j["compactness"] = kept->compactness;
    j["repair_realizability"] = kept->repair_realizability && opt.repair_realizability;
    j["solved_again"] = kept->solved_again;
    j["untangling_inner_iterations"] = kept->untangling_inner_iterations;
    j["untangling_stall_iterations"] = kept->untangling_stall_iterations;
    j["tetgen_switches"] = kept->tetgen_switches;
    j["candidates"] = search.candidates();
    j["level_splits"] = search.level_splits();
    j["chart_flips"] = search.chart_flips();
    j["misaligned_pieces"] = search.misaligned_pieces();
    j["tetgen_retries"] = search.tetgen_retries();
    j["tetrahedra"] = pc.tets.tetrahedra.size();
    j["points"] = pc.tets.points.size();
    j["flipped_tetrahedra"] = pc.flipped_tetrahedra;
    j["flipped_triangles"] = pc.flipped_triangles;
    j["flipped_tetrahedra_before_untangling"] = pc.flipped_tetrahedra_before_untangling;
    j["flipped_triangles_before_untangling"] = pc.flipped_triangles_before_untangling;
    j["max_planarity_deviation"] = pc.max_planarity_deviation;
    j["iterations"] = pc.iterations;
    j["split_edges"] = pc.split_edges;
    j["split_tetrahedra"] = pc.split_tetrahedra;
    j["split_facets"] = pc.split_facets;
    j["order_violations"] = pc.order_violations;
    j["untangling_iterations"] = pc.untangling_moves;
    j["fixed_flat_elements"] = pc.fixed_flat_elements;
    j["relabeled_faces"] = pc.relabeled_faces;
    j["merged_charts"] = pc.merged_charts;
    j["invalid_chart_polygons"] = pc.invalid_chart_polygons;
    j["straightened_boundary_vertices"] = pc.straightened_boundary_vertices;
    j["enforced_side_orders"] = pc.enforced_side_orders;
    j["contradictory_chart_sides"] = pc.contradictory_chart_sides;
    j["charts_with_handles"] = pc.charts_with_handles;
    j["realizability_moves"] = pc.realizability_moves;
    j["local_moves"] = pc.local_moves;
    j["locally_relabeled_faces"] = pc.locally_relabeled_faces;
    j["fan_relabeled_faces"] = pc.fan_relabeled_faces;
    j["refined_edges"] = pc.refined_edges;
    j["collapsed_edges"] = pc.collapsed_edges;
    j["refilled_cavities"] = pc.refilled_cavities;
    j["tetrahedron_flips"] = pc.tetrahedron_flips;
    j["reembedded_charts"] = pc.reembedded_charts;
    j["unfolded_sides"] = pc.unfolded_sides;
    j["surface_self_intersects"] = pc.surface_self_intersects;
    j["untangling_time_limit_reached"] = pc.untangling_time_limit_reached;
    j["untangling_work_limit_reached"] = pc.untangling_work_limit_reached;
    j["warnings"] = polycut::Json::array(pc.warnings);
    // why the PolyCube is not clean, chart by chart (empty when every chart is)
    polycut::Json defects = polycut::Json::array();
    for(const PC::Polycube_chart_defect& d : PC::polycube_chart_defects(mesh, pc))
    {
      polycut::Json e;
      e["face"] = d.face;
      e["label"] = std::string(PC::label_name(d.label));
      e["faces"] = d.faces;
      e["loops"] = d.loops;
      e["corners"] = d.corners;
      e["genus"] = d.genus;
      e["polygon"] = d.polygon;
      e["inverted_triangles"] = d.inverted_triangles;
      defects.push_back(e);
    }
    j["chart_defects"] = defects;
    if(pc.relabeled_faces > 0)
    {
      // faces relabeled at chart corners so that they can be untangled: the PolyCube's labeling is
      // the final one
      labels = pc.labels;
      labeling["final"] = polycut::labeling_section(seg, final_energy, labels, final_np, &final_mono);
      write_or_throw(PC::IO::write_labels((outdir / "labels.txt").string(), labels), outdir / "labels.txt");
      write_or_throw(PC::IO::write_segmentation_PLY((outdir / "segmentation.ply").string(), input_mesh, labels),
                     outdir / "segmentation.ply");
      write_or_throw(PC::write_turning_points_xyz((outdir / "final_turning_points.xyz").string(), in_input_axes(final_mono)),
                     outdir / "final_turning_points.xyz");
    }
    timing["tet_mesh"] = pc.time_tet_mesh + (kept->approximate ? kept->approximate->time_tet_mesh : 0.);
    timing["deformation"] = pc.time_deformation;
    std::vector<std::array<double, 3> > surface(pc.polycube_points.begin(),
                                                pc.polycube_points.begin() + std::ptrdiff_t(mesh.number_of_vertices()));
    const PC::Surface_map_metrics m = PC::compute_surface_map_metrics(input_mesh, surface, labels);
    polycut::Json& mj = report["metrics"];
    mj["direction"] = "angle and area distortion: input -> polycube; L2 stretch: polycube -> input";
    mj["angle_distortion"] = m.angle_distortion;
    mj["area_distortion"] = m.area_distortion;
    mj["l2_stretch"] = m.l2_stretch;
    mj["stretch_efficiency"] = m.stretch_efficiency;
    mj["flipped_triangles"] = m.flipped_triangles;
    mj["degenerate_input_triangles"] = m.degenerate_input_triangles;
    mj["nearly_degenerate_triangles"] = m.nearly_degenerate_triangles;
    if(m.nearly_degenerate_triangles > 0)
      progress.warning(std::to_string(m.nearly_degenerate_triangles) +
                       " surface triangles nearly degenerate in the PolyCube (not inverted, but their area shrinks more "
                       "than 10^8 times): they dominate the distortion metrics");
    write_or_throw(PC::write_polycube_off((outdir / "polycube.off").string(), mesh, pc), outdir / "polycube.off");
    // the tetrahedral mesh of the input's volume, in the input's axes: the surface points are the
    // input's, the interior ones rotated back
    std::vector<std::array<double, 3> > input_points;
    if(rotated)
    {
      input_points.reserve(pc.tets.points.size());
      for(Mesh::Vertex_index v : input_mesh.vertices())
      {
        const K::Point_3& p = input_mesh.point(v);
        input_points.push_back({{p.x(), p.y(), p.z()}});
      }
      for(std::size_t i = input_points.size(); i < pc.tets.points.size(); ++i)
        input_points.push_back(orientation.rotate_back(pc.tets.points[i]));
      const std::size_t inverted = PC::internal::count_inverted_tetrahedra(pc.tets, input_points);
      report["orientation"]["inverted_input_tetrahedra"] = inverted;
      if(inverted > 0)
        progress.warning(std::to_string(inverted) + " tetrahedra of tets.mesh are not positive once rotated back to the "
                         "input's axes (rounding of nearly flat tetrahedra)");
    }
    write_or_throw(PC::write_medit((outdir / "tets.mesh").string(), pc.tets, input_points), outdir / "tets.mesh");
    write_or_throw(PC::write_medit((outdir / "polycube_tets.mesh").string(), pc.tets, pc.polycube_points),
                   outdir / "polycube_tets.mesh");
    if(search.candidates_tried() > 1)
      progress.message("kept the exact PolyCube of the " +
                       std::string(kept->source == "search"                 ? "labeling of the search"
                                   : kept->source == "given"                ? "given labeling"
                                   : kept->source == "unsplit"              ? "labeling of the search before its chart splits"
                                   : kept->source == "first_valid_monotone" ? "first valid, all-monotone labeling"
                                   : kept->source == "level_split"          ? "labeling with charts split at a level"
                                   : kept->source == "chart_flip"           ? "labeling with misaligned charts flipped"
                                   : kept->source == "misaligned_pieces"    ? "labeling with misaligned pieces of charts relabeled"
                                   : kept->source == "axis_stretch_x"       ? "labeling of the input scaled along x"
                                   : kept->source == "axis_stretch_y"       ? "labeling of the input scaled along y"
                                   : kept->source == "axis_stretch_z"       ? "labeling of the input scaled along z"
                                                                            : kept->source.c_str()) +
                       (kept->compactness != opt.compactness ? " at compactness " + std::to_string(kept->compactness) : std::string()) +
                       (kept->repair_realizability ? "" : " without relabelings for realizability") +
                       (kept->solved_again ? " (its final labeling solved again)" : "") +
                       (kept->tetgen_switches != opt.tetgen_switches
                          ? " on the tetrahedral mesh of TetGen switches " + kept->tetgen_switches
                          : std::string()) +
                       (search.kept_stronger_untangling() ? " with the stronger untangling" : "") +
                       " (fewer inverted elements)");
    for(const std::string& w : pc.warnings)
      progress.warning(w);
  }
  timing["total"] = progress.total();

  const fs::path report_path = outdir / "report.json";
  std::ofstream os(report_path);
  report.write(os);
  os << '\n';
  write_or_throw(bool(os), report_path);
  if(rotated)
    progress.message("the input was rotated by " + std::to_string(orientation.angle) +
                     " degrees: labels.txt and polycube.off are in the rotated axes (report.json orientation)");
  progress.message("results in " + outdir.string() + "/ (labels.txt, segmentation.ply, report.json, ...)");
  return 0;
}

} // namespace

int main(int argc, char** argv)
{
  std::vector<std::string> args(argv + 1, argv + argc);
  polycut::Options opt;
  std::string error;
  switch(polycut::parse_options(args, opt, error))
  {
  case polycut::Parse_outcome::HELP: std::cout << polycut::usage(); return 0;
  case polycut::Parse_outcome::VERSION: std::cout << "polycut (CGAL Polycube) " << POLYCUBE_VERSION << '\n'; return 0;
  case polycut::Parse_outcome::ERROR: std::cerr << "polycut: " << error << '\n'; return 2;
  case polycut::Parse_outcome::RUN: break;
  }
  try
  {
    return run(opt);
  }
  catch(const PC::Input_error& e)
  {
    std::cerr << "polycut: error: " << e.what() << '\n'; // the message names the file
  }
  catch(const std::bad_alloc&)
  {
    std::cerr << "polycut: error: out of memory\n";
  }
  catch(const std::exception& e)
  {
    std::cerr << "polycut: error: " << e.what() << '\n';
  }
  return 1;
}
