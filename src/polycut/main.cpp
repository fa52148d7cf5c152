// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// The `polycut` command: a thin layer over the CGAL Polycube headers (see ARCHITECTURE.md §4).

#include "json.h"
#include "options.h"
#include "progress.h"
#include "report.h"

#include <CGAL/Polycube/IO/labels.h>
#include <CGAL/Polycube/label_faces.h>
#include <CGAL/Polycube/read_input_mesh.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/global_control.h>
#endif

#include <exception>
#include <filesystem>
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
  Mesh mesh;
  PC::Input_report input;
  PC::read_input_mesh(opt.input, mesh, input); // throws PC::Input_error
  timing["load"] = progress.end("load", std::to_string(input.faces) + " faces, genus " + std::to_string(input.genus));
  for(const std::string& r : input.repairs)
    progress.warning("repaired: " + r);
  for(const std::string& w : input.warnings)
    progress.warning(w);
  report["input"] = polycut::input_section(input);

  std::error_code ec;
  fs::create_directories(outdir, ec);
  if(ec || !fs::is_directory(outdir))
    throw std::runtime_error("cannot create the output folder '" + outdir.string() + "'" +
                             (ec ? ": " + ec.message() : std::string()));

  // --- parameters ----------------------------------------------------------------------
  const PC::Energy_weighting weighting =
    opt.energy_weighting == "none" ? PC::Energy_weighting::NONE : PC::Energy_weighting::AREA_LENGTH;
  polycut::Json& parameters = report["parameters"];
  parameters["compactness"] = opt.compactness;
  parameters["fidelity_sigma"] = 0.2;
  parameters["compactness_sigma"] = 0.25;
  parameters["energy_weighting"] = opt.energy_weighting;
  parameters["hill_climbing"] = opt.hill_climbing;
  parameters["stage"] = polycut::stage_name(opt.stage);
  parameters["threads"] = opt.threads;

  // --- graph cut (§3.1) ----------------------------------------------------------------
  progress.begin("graphcut");
  const std::size_t rounds = opt.stage == polycut::Stage::GRAPHCUT ? 0 : 3;
  parameters["max_corner_split_rounds"] = rounds;
  auto label_map = mesh.add_property_map<Mesh::Face_index, std::size_t>("f:polycube_label", 0).first;
  const PC::Initial_labeling_result lr =
    PC::label_faces(mesh, label_map,
                    PC::parameters::max_corner_split_rounds(
                      rounds, PC::parameters::compactness(opt.compactness, PC::parameters::energy_weighting(weighting))));
  // the reader collects garbage: face indices are 0..n-1 in input order
  std::vector<std::size_t> labels(mesh.number_of_faces());
  for(Mesh::Face_index f : faces(mesh))
    labels[std::size_t(f)] = label_map[f];
  timing["graphcut"] = progress.end("graphcut", "energy " + std::to_string(lr.energy) + ", " +
                                                  std::to_string(lr.split_corners) + " corners split");
  if(!lr.success)
    throw std::runtime_error("graph cut failed: " + lr.message);

  // --- outputs ---------------------------------------------------------------------------
  progress.begin("write");
  const auto write_or_throw = [](bool ok, const fs::path& p) {
    if(!ok)
      throw std::runtime_error("cannot write '" + p.string() + "'");
  };
  write_or_throw(PC::IO::write_labels((outdir / "initial_labels.txt").string(), lr.graphcut_labels),
                 outdir / "initial_labels.txt");
  write_or_throw(PC::IO::write_labels((outdir / "labels.txt").string(), labels), outdir / "labels.txt");
  write_or_throw(PC::IO::write_segmentation_PLY((outdir / "segmentation.ply").string(), mesh, labels),
                 outdir / "segmentation.ply");

  polycut::Json& labeling = report["labeling"];
  labeling["initial"] = polycut::labeling_section(mesh, lr.graphcut_labels, lr.graphcut_energy);
  labeling["final"] = polycut::labeling_section(mesh, labels, lr.energy);
  labeling["corner_split"]["rounds"] = lr.corner_split_rounds;
  labeling["corner_split"]["split_corners"] = lr.split_corners;
  labeling["corner_split"]["remaining_high_valence_corners"] = lr.remaining_high_valence_corners;
  timing["write"] = progress.end("write", outdir.string());
  timing["total"] = progress.total();

  const fs::path report_path = outdir / "report.json";
  std::ofstream os(report_path);
  report.write(os);
  os << '\n';
  write_or_throw(bool(os), report_path);
  progress.message("results in " + outdir.string() + "/ (labels.txt, segmentation.ply, report.json)");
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
    std::cerr << "polycut: error: " << opt.input << ": " << e.what() << '\n';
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
