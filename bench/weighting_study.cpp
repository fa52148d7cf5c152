// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Energy weighting study (issue 4, item 1): for each input mesh, at half / normal / double
// resolution (CGAL isotropic remeshing), and for both Energy_weighting::NONE and AREA_LENGTH,
// run the §3.1 initial labeling (label_faces) and the full topological step (hill_climb), and
// print faces, charts, corners, turning points, validity, monotonicity and time of both labelings.
//
// usage: weighting_study [--time-limit S] [--threads N] [--no-hill-climbing] [--resolutions hnd]
//                        [--weightings none,area_length] [--length-weighted-turning-points]
//                        mesh.off[:compactness] ...
// The compactness defaults to the paper's value for the model (file stem): 4 for bimba and
// lion_recon, 4.5 for armadillo, 3 otherwise. One tab-separated line per run on stdout, starting
// with "RUN"; progress on stderr.

#include <CGAL/Polycube/Labeling_energy.h>
#include <CGAL/Polycube/Segmentation.h>
#include <CGAL/Polycube/hill_climbing.h>
#include <CGAL/Polycube/label_faces.h>
#include <CGAL/Polycube/parameters.h>
#include <CGAL/Polycube/read_input_mesh.h>
#include <CGAL/Polycube/turning_points.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>

#include <tbb/global_control.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

namespace PC = CGAL::Polycube;
namespace PMP = CGAL::Polygon_mesh_processing;

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;
typedef boost::graph_traits<Mesh>::face_descriptor face_descriptor;

namespace {

typedef std::chrono::steady_clock Clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

double mean_edge_length(const Mesh& m)
{
  double s = 0.;
  std::size_t n = 0;
  for(auto e : edges(m))
  {
    s += std::sqrt(CGAL::to_double(CGAL::squared_distance(m.point(source(e, m)), m.point(target(e, m)))));
    ++n;
  }
  return n ? s / double(n) : 0.;
}

std::string stem_of(const std::string& path)
{
  std::string s = path.substr(path.find_last_of("/\\") == std::string::npos ? 0 : path.find_last_of("/\\") + 1);
  const std::string::size_type dot = s.find_last_of('.');
  return dot == std::string::npos ? s : s.substr(0, dot);
}

double paper_compactness(const std::string& stem)
{
  if(stem == "bimba" || stem == "lion_recon" || stem == "chinese_lion")
    return 4.;
  if(stem == "armadillo")
    return 4.5;
  return 3.;
}

struct Labeling_stats
{
  std::size_t charts = 0, corners = 0, turning_points = 0, invalid_charts = 0;
  bool valid = false, monotone = false;
};

// Charts, corners, validity and turning points of `labels`. The turning points are computed with the
// default named parameters, i.e. with the length-weighted (AREA_LENGTH) 2-label edge classification,
// for both weightings, so that the counts are comparable across runs. compute_turning_points() also
// reads `energy_weighting`: with NONE its classification is unweighted, and that is what hill_climb()
// uses internally for a NONE run; its own verdict is printed separately (hc_valid, hc_monotone).
Labeling_stats analyse(PC::Segmentation<Mesh>& seg, const std::vector<std::size_t>& labels)
{
  seg.update(labels);
  PC::Monotonicity_analysis mono;
  PC::compute_turning_points(seg, mono);
  Labeling_stats s;
  s.charts = seg.number_of_charts();
  s.corners = seg.number_of_corners();
  s.turning_points = mono.number_of_turning_points();
  s.valid = seg.is_valid();
  s.monotone = mono.all_monotone();
  return s;
}

// Remeshes `m` to about `factor` times its number of faces; returns false (with a reason) if the
// result is not a closed, valid triangle mesh.
bool remesh(const Mesh& in, double factor, Mesh& out, std::string& why)
{
  out = in;
  const double target = mean_edge_length(in) / std::sqrt(factor);
  PMP::isotropic_remeshing(faces(out), target, out, CGAL::parameters::number_of_iterations(5));
  out.collect_garbage();
  if(!CGAL::is_valid_polygon_mesh(out))
  {
    why = "not a valid polygon mesh";
    return false;
  }
  if(!CGAL::is_triangle_mesh(out))
  {
    why = "not a triangle mesh";
    return false;
  }
  if(!CGAL::is_closed(out))
  {
    why = "not closed";
    return false;
  }
  return true;
}

void run(const std::string& name, const std::string& res, Mesh& mesh, double c, PC::Energy_weighting w,
         bool hill, double time_limit, bool length_tp)
{
  const char* wname = w == PC::Energy_weighting::NONE ? "none" : "area_length";
  std::cerr << "  " << name << " " << res << " (" << num_faces(mesh) << " faces) " << wname << " c=" << c << " ..."
            << std::flush;
  const auto np = PC::parameters::energy_weighting(w, PC::parameters::compactness(c));

  // --- §3.1 initial labeling ---
  const Clock::time_point t0 = Clock::now();
  auto lmap = mesh.add_property_map<face_descriptor, std::size_t>("f:ws_label", 0).first;
  const PC::Initial_labeling_result lr = PC::label_faces(mesh, lmap, np);
  const double t_label = seconds_since(t0);
  std::vector<std::size_t> labels(num_faces(mesh));
  for(face_descriptor f : faces(mesh))
    labels[std::size_t(f)] = lmap[f]; // indices 0..n-1 after collect_garbage
  PC::Segmentation<Mesh> seg(mesh);
  const Labeling_stats ini = analyse(seg, labels);

  // --- §3.2 hill climbing ---
  Labeling_stats fin = ini;
  double t_hill = 0.;
  std::size_t iterations = 0;
  std::string stop = "not run";
  bool hc_valid = ini.valid, hc_mono = ini.monotone;
  if(hill && lr.success)
  {
    const Clock::time_point t1 = Clock::now();
    const PC::Labeling_energy energy(mesh, np);
    // hill_climb() passes its named parameters to compute_turning_points(), which reads
    // `energy_weighting` too; with --length-weighted-turning-points the search always uses the
    // default (length-weighted) detector, whatever the weighting of `energy`.
    const PC::Hill_climbing_result hc =
      length_tp ? PC::hill_climb(mesh, energy, labels,
                                 PC::parameters::time_limit(time_limit, PC::parameters::hill_climbing_mode(
                                                                          PC::Hill_climbing_mode::FAST,
                                                                          PC::parameters::compactness(c))))
                : PC::hill_climb(mesh, energy, labels,
                                 PC::parameters::time_limit(time_limit, PC::parameters::hill_climbing_mode(
                                                                          PC::Hill_climbing_mode::FAST, np)));
    t_hill = seconds_since(t1);
    iterations = hc.iterations;
    stop = hc.stop_reason;
    hc_valid = hc.valid;
    hc_mono = hc.all_monotone;
    fin = analyse(seg, labels);
  }
  std::cerr << " " << ini.charts << "/" << ini.corners << " -> " << fin.charts << "/" << fin.corners << " "
            << (fin.valid ? "valid" : "INVALID") << " " << (fin.monotone ? "monotone" : "NON-MONOTONE") << " "
            << t_label + t_hill << " s\n";
  std::cout << "RUN\t" << name << '\t' << res << '\t' << num_faces(mesh) << '\t' << wname << '\t' << c << '\t'
            << (lr.success ? "ok" : "fail:" + lr.message) << '\t' << ini.charts << '\t' << ini.corners << '\t'
            << ini.turning_points << '\t' << ini.valid << '\t' << ini.monotone << '\t' << t_label << '\t'
            << fin.charts << '\t' << fin.corners << '\t' << fin.turning_points << '\t' << fin.valid << '\t'
            << fin.monotone << '\t' << hc_valid << '\t' << hc_mono << '\t' << iterations << '\t' << t_hill << '\t'
            << stop << std::endl;
}

} // namespace

int main(int argc, char** argv)
{
  double time_limit = 60.;
  int threads = 2;
  bool hill = true;
  bool length_tp = false;
  std::string weightings = "none,area_length";
  std::string resolutions = "hnd";
  std::vector<std::string> inputs;
  for(int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if(a == "--time-limit" && i + 1 < argc)
      time_limit = std::atof(argv[++i]);
    else if(a == "--threads" && i + 1 < argc)
      threads = std::atoi(argv[++i]);
    else if(a == "--length-weighted-turning-points")
      length_tp = true;
    else if(a == "--weightings" && i + 1 < argc)
      weightings = argv[++i];
    else if(a == "--no-hill-climbing")
      hill = false;
    else if(a == "--resolutions" && i + 1 < argc)
      resolutions = argv[++i];
    else if(a == "--help" || a == "-h")
    {
      std::cout << "usage: weighting_study [--time-limit S] [--threads N] [--no-hill-climbing] "
                   "[--resolutions hnd] [--weightings none,area_length] [--length-weighted-turning-points] "
                   "mesh[:compactness] ...\n";
      return 0;
    }
    else
      inputs.push_back(a);
  }
  std::unique_ptr<tbb::global_control> tc;
  if(threads > 0)
    tc = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, std::size_t(threads));

  std::cout << "#RUN\tmesh\tres\tfaces\tweighting\tc\tgraphcut\tini_charts\tini_corners\tini_tp\tini_valid\t"
               "ini_monotone\tt_label\tfin_charts\tfin_corners\tfin_tp\tfin_valid\tfin_monotone\thc_valid\t"
               "hc_monotone\thc_iterations\tt_hill\tstop_reason\n";
  int status = 0;
  for(const std::string& in : inputs)
  {
    std::string path = in;
    double c = -1.;
    const std::string::size_type colon = in.find_last_of(':');
    if(colon != std::string::npos && colon > 1)
    {
      path = in.substr(0, colon);
      c = std::atof(in.substr(colon + 1).c_str());
    }
    const std::string name = stem_of(path);
    if(c < 0.)
      c = paper_compactness(name);
    try
    {
      Mesh normal;
      PC::Input_report report;
      PC::read_input_mesh(path, normal, report);
      normal.collect_garbage();
      std::cerr << name << ": " << num_faces(normal) << " faces, mean edge " << mean_edge_length(normal) << '\n';
      for(char r : resolutions)
      {
        Mesh remeshed;
        Mesh* m = &normal;
        std::string res = "normal";
        if(r == 'h' || r == 'd')
        {
          res = r == 'h' ? "half" : "double";
          std::string why;
          const Clock::time_point t = Clock::now();
          if(!remesh(normal, r == 'h' ? 0.5 : 2., remeshed, why))
          {
            std::cerr << "  " << name << " " << res << ": remeshing result " << why << ", skipped\n";
            std::cout << "SKIP\t" << name << '\t' << res << '\t' << why << std::endl;
            status = 1;
            continue;
          }
          std::cerr << "  " << name << " " << res << ": remeshed to " << num_faces(remeshed) << " faces in "
                    << seconds_since(t) << " s\n";
          m = &remeshed;
        }
        for(PC::Energy_weighting w : {PC::Energy_weighting::NONE, PC::Energy_weighting::AREA_LENGTH})
          if(weightings.find(w == PC::Energy_weighting::NONE ? "none" : "area_length") != std::string::npos)
            run(name, res, *m, c, w, hill, time_limit, length_tp);
      }
    }
    catch(const std::exception& e)
    {
      std::cerr << name << ": " << e.what() << '\n';
      std::cout << "ERROR\t" << name << '\t' << e.what() << std::endl;
      status = 1;
    }
  }
  return status;
}
