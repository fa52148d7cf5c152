// Tests of the `polycut` command: its option parser (unit) and the built executable (end to end):
// outputs, report.json keys, labels round trip, and every malformed input of ../shared/data/bad.
// The chain of candidate PolyCubes on the embedded mesh is in test_polycut_chain.cpp (its own
// executable, for its longer timeout); the helpers of both are in polycut_test_support.h.
// No CGAL header here: this translation unit stays cheap to compile.

#include "../../src/polycut/options.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

#include "polycut_test_support.h"

using namespace polycut_test;

// ---------------------------------------------------------------------------------------------
// option parser

TEST(PolycutOptions, DefaultsAndValues)
{
  polycut::Options o;
  std::string err;
  ASSERT_EQ(polycut::parse_options({"in.off"}, o, err), polycut::Parse_outcome::RUN);
  EXPECT_EQ(o.input, "in.off");
  EXPECT_EQ(o.compactness, 3.);
  EXPECT_EQ(o.stage, polycut::Stage::LABEL);
  EXPECT_EQ(o.hill_climbing, "fast");
  EXPECT_TRUE(o.boundary_optimization);
  EXPECT_FALSE(o.quiet);

  polycut::Options p;
  ASSERT_EQ(polycut::parse_options({"-o", "out", "--compactness=4.5", "--stage", "graphcut", "--hill-climbing",
                                    "restartable", "--threads", "2", "-q", "m.obj", "--energy-weighting", "scale_free"},
                                   p, err),
            polycut::Parse_outcome::RUN)
    << err;
  EXPECT_EQ(p.output_directory, "out");
  EXPECT_DOUBLE_EQ(p.compactness, 4.5);
  EXPECT_EQ(p.stage, polycut::Stage::GRAPHCUT);
  EXPECT_EQ(p.hill_climbing, "restartable");
  EXPECT_EQ(p.threads, 2u);
  EXPECT_TRUE(p.quiet);
  EXPECT_EQ(p.input, "m.obj");
  EXPECT_EQ(p.energy_weighting, "scale_free");
  EXPECT_TRUE(p.boundary_optimization);

  polycut::Options q;
  ASSERT_EQ(polycut::parse_options({"m.off", "--boundary-optimization", "off"}, q, err), polycut::Parse_outcome::RUN) << err;
  EXPECT_FALSE(q.boundary_optimization);
  polycut::Options r;
  r.boundary_optimization = false;
  ASSERT_EQ(polycut::parse_options({"m.off", "--boundary-optimization=on"}, r, err), polycut::Parse_outcome::RUN) << err;
  EXPECT_TRUE(r.boundary_optimization);
  EXPECT_TRUE(p.absorb_slivers);
  polycut::Options k;
  ASSERT_EQ(polycut::parse_options({"m.off", "--slivers", "keep"}, k, err), polycut::Parse_outcome::RUN) << err;
  EXPECT_FALSE(k.absorb_slivers);
  EXPECT_TRUE(k.repair_realizability); // the default
  polycut::Options rr;
  ASSERT_EQ(polycut::parse_options({"m.off", "--repair-realizability", "off"}, rr, err), polycut::Parse_outcome::RUN) << err;
  EXPECT_FALSE(rr.repair_realizability);
  polycut::Options rr_on;
  ASSERT_EQ(polycut::parse_options({"m.off", "--repair-realizability", "on"}, rr_on, err), polycut::Parse_outcome::RUN) << err;
  EXPECT_TRUE(rr_on.repair_realizability);
  EXPECT_FALSE(rr_on.verbose);
  polycut::Options v;
  ASSERT_EQ(polycut::parse_options({"m.off", "-v"}, v, err), polycut::Parse_outcome::RUN) << err;
  EXPECT_TRUE(v.verbose);
  EXPECT_EQ(v.realizability_iterations, 30u); // the default
  polycut::Options ri;
  ASSERT_EQ(polycut::parse_options({"m.off", "--realizability-iterations", "0"}, ri, err), polycut::Parse_outcome::RUN) << err;
  EXPECT_EQ(ri.realizability_iterations, 0u);
  polycut::Options ri12;
  ASSERT_EQ(polycut::parse_options({"m.off", "--realizability-iterations=12"}, ri12, err), polycut::Parse_outcome::RUN) << err;
  EXPECT_EQ(ri12.realizability_iterations, 12u);
  EXPECT_EQ(ri12.compactness_retries, std::vector<double>({2.})); // the default
  EXPECT_EQ(ri12.untangling_work_limit, 1.2e8);                    // the default
  polycut::Options cr;
  ASSERT_EQ(polycut::parse_options({"m.off", "--compactness-retries", "2,0.5,4"}, cr, err), polycut::Parse_outcome::RUN) << err;
  EXPECT_EQ(cr.compactness_retries, std::vector<double>({2., 0.5, 4.}));
  polycut::Options cr_none;
  ASSERT_EQ(polycut::parse_options({"m.off", "--compactness-retries=none"}, cr_none, err), polycut::Parse_outcome::RUN) << err;
  EXPECT_TRUE(cr_none.compactness_retries.empty());
  EXPECT_EQ(ri12.axis_stretches, std::vector<double>({0.6, 0.8})); // the default
  polycut::Options as;
  ASSERT_EQ(polycut::parse_options({"m.off", "--axis-stretches", "0.5,0.75"}, as, err), polycut::Parse_outcome::RUN) << err;
  EXPECT_EQ(as.axis_stretches, std::vector<double>({0.5, 0.75}));
  EXPECT_EQ(as.compactness_retries, std::vector<double>({2.})); // not touched by --axis-stretches
  polycut::Options as_none;
  ASSERT_EQ(polycut::parse_options({"m.off", "--axis-stretches=none"}, as_none, err), polycut::Parse_outcome::RUN) << err;
  EXPECT_TRUE(as_none.axis_stretches.empty());
  EXPECT_EQ(ri12.tetgen_retries, std::vector<std::string>({"q1.5"})); // the default
  polycut::Options tr;
  ASSERT_EQ(polycut::parse_options({"m.off", "--tetgen-retries", "q1.4,q1.8a0.001"}, tr, err), polycut::Parse_outcome::RUN) << err;
  EXPECT_EQ(tr.tetgen_retries, std::vector<std::string>({"q1.4", "q1.8a0.001"}));
  polycut::Options tr_none;
  ASSERT_EQ(polycut::parse_options({"m.off", "--tetgen-retries=none"}, tr_none, err), polycut::Parse_outcome::RUN) << err;
  EXPECT_TRUE(tr_none.tetgen_retries.empty());
  polycut::Options uw;
  ASSERT_EQ(polycut::parse_options({"m.off", "--untangling-work-limit", "5e6"}, uw, err), polycut::Parse_outcome::RUN) << err;
  EXPECT_EQ(uw.untangling_work_limit, 5e6);
  EXPECT_TRUE(uw.stronger_untangling);          // the default
  EXPECT_EQ(uw.untangling_time_limit, 60.);     // the default
  EXPECT_EQ(uw.tetgen_switches, "q2.0");         // the default
  polycut::Options ut;
  ASSERT_EQ(polycut::parse_options({"m.off", "--untangling-time-limit=600"}, ut, err), polycut::Parse_outcome::RUN) << err;
  EXPECT_EQ(ut.untangling_time_limit, 600.);
  for(const std::string sw : {"q1.5", "q1.4/15", "q", "", "q1.8a0.001", "O3/7S1000", "qT0.000001", "a0.5O2"})
  {
    polycut::Options ts;
    ASSERT_EQ(polycut::parse_options({"m.off", "--tetgen-switches", sw}, ts, err), polycut::Parse_outcome::RUN)
      << sw << ": " << err;
    EXPECT_EQ(ts.tetgen_switches, sw);
  }
  polycut::Options su;
  ASSERT_EQ(polycut::parse_options({"m.off", "--stronger-untangling", "off"}, su, err), polycut::Parse_outcome::RUN) << err;
  EXPECT_FALSE(su.stronger_untangling);
  polycut::Options su_on;
  su_on.stronger_untangling = false;
  ASSERT_EQ(polycut::parse_options({"m.off", "--stronger-untangling=on"}, su_on, err), polycut::Parse_outcome::RUN) << err;
  EXPECT_TRUE(su_on.stronger_untangling);
  polycut::Options es;
  EXPECT_FALSE(es.enforce_side_orders); // the default
  ASSERT_EQ(polycut::parse_options({"m.off", "--enforce-side-orders", "on"}, es, err), polycut::Parse_outcome::RUN) << err;
  EXPECT_TRUE(es.enforce_side_orders);
  polycut::Options es_off;
  es_off.enforce_side_orders = true;
  ASSERT_EQ(polycut::parse_options({"m.off", "--enforce-side-orders=off"}, es_off, err), polycut::Parse_outcome::RUN) << err;
  EXPECT_FALSE(es_off.enforce_side_orders);
  polycut::Options ls;
  EXPECT_TRUE(ls.level_splits); // the default
  ASSERT_EQ(polycut::parse_options({"m.off", "--level-splits", "off"}, ls, err), polycut::Parse_outcome::RUN) << err;
  EXPECT_FALSE(ls.level_splits);
  polycut::Options ls_on;
  ls_on.level_splits = false;
  ASSERT_EQ(polycut::parse_options({"m.off", "--level-splits=on"}, ls_on, err), polycut::Parse_outcome::RUN) << err;
  EXPECT_TRUE(ls_on.level_splits);
  polycut::Options cf;
  EXPECT_TRUE(cf.chart_flips); // the default
  ASSERT_EQ(polycut::parse_options({"m.off", "--chart-flips", "off"}, cf, err), polycut::Parse_outcome::RUN) << err;
  EXPECT_FALSE(cf.chart_flips);
  polycut::Options cf_on;
  cf_on.chart_flips = false;
  ASSERT_EQ(polycut::parse_options({"m.off", "--chart-flips=on"}, cf_on, err), polycut::Parse_outcome::RUN) << err;
  EXPECT_TRUE(cf_on.chart_flips);
  polycut::Options mp;
  EXPECT_TRUE(mp.misaligned_pieces); // the default
  ASSERT_EQ(polycut::parse_options({"m.off", "--misaligned-pieces", "off"}, mp, err), polycut::Parse_outcome::RUN) << err;
  EXPECT_FALSE(mp.misaligned_pieces);
  polycut::Options mp_on;
  mp_on.misaligned_pieces = false;
  ASSERT_EQ(polycut::parse_options({"m.off", "--misaligned-pieces=on"}, mp_on, err), polycut::Parse_outcome::RUN) << err;
  EXPECT_TRUE(mp_on.misaligned_pieces);
  EXPECT_TRUE(uw.labels_file.empty()); // the default: the topological step
  polycut::Options lf;
  ASSERT_EQ(polycut::parse_options({"m.off", "--labels", "l.txt", "--stage", "polycube"}, lf, err),
            polycut::Parse_outcome::RUN)
    << err;
  EXPECT_EQ(lf.labels_file, "l.txt");
  polycut::Options lf_label;
  ASSERT_EQ(polycut::parse_options({"m.off", "--labels=l.txt"}, lf_label, err), polycut::Parse_outcome::RUN) << err;
  EXPECT_EQ(lf_label.labels_file, "l.txt");
  // the orientation: best by default, the input's with a given labeling unless best is asked for
  EXPECT_TRUE(uw.orientation.empty());
  EXPECT_TRUE(uw.best_orientation());
  EXPECT_FALSE(lf_label.best_orientation());
  polycut::Options oi;
  ASSERT_EQ(polycut::parse_options({"m.off", "--orientation", "input"}, oi, err), polycut::Parse_outcome::RUN) << err;
  EXPECT_EQ(oi.orientation, "input");
  EXPECT_FALSE(oi.best_orientation());
  polycut::Options ob;
  ASSERT_EQ(polycut::parse_options({"m.off", "--labels", "l.txt", "--orientation=best"}, ob, err),
            polycut::Parse_outcome::RUN)
    << err;
  EXPECT_TRUE(ob.best_orientation());
}

TEST(PolycutOptions, HelpVersionAndErrors)
{
  std::string err;
  polycut::Options o;
  EXPECT_EQ(polycut::parse_options({"--help"}, o, err), polycut::Parse_outcome::HELP);
  EXPECT_EQ(polycut::parse_options({"x.off", "-h"}, o, err), polycut::Parse_outcome::HELP);
  EXPECT_EQ(polycut::parse_options({"--version"}, o, err), polycut::Parse_outcome::VERSION);

  const std::vector<std::vector<std::string> > bad = {
    {},                                   // no input
    {"a.off", "b.off"},                   // two inputs
    {"a.off", "--compactness"},           // missing value
    {"a.off", "--compactness", "-1"},     // not positive
    {"a.off", "--compactness", "3x"},     // not a number
    {"a.off", "--compactness", "nan"},    // not finite
    {"a.off", "--stage", "foo"},          // unknown stage
    {"a.off", "--stage", "hex"},          // not implemented yet
    {"a.off", "--stage", "all"},
    {"a.off", "--hill-climbing", "slow"}, // unknown mode
    {"a.off", "--orientation", "pca"},    // unknown orientation
    {"a.off", "--orientation"},
    {"a.off", "--threads", "0"},          // not positive
    {"a.off", "--threads", "two"},
    {"a.off", "--frobnicate"},            // unknown option
    {"a.off", "--energy-weighting", "x"}, // unknown weighting
    {"a.off", "-o", ""},                  // empty folder
    {"a.off", "--boundary-optimization", "maybe"}, // not on/off
    {"a.off", "--boundary-optimization"},          // missing value
    {"a.off", "--slivers", "merge"},               // not absorb/keep
    {"a.off", "--repair-realizability", "yes"},    // not on/off
    {"a.off", "--realizability-iterations", "-1"}, // not a non-negative integer
    {"a.off", "--realizability-iterations"},       // missing value
    {"a.off", "--compactness-retries", "2,,4"},    // empty factor
    {"a.off", "--compactness-retries", "2,-1"},    // not positive
    {"a.off", "--compactness-retries", "two"},     // not a number
    {"a.off", "--compactness-retries"},            // missing value
    {"a.off", "--axis-stretches", "0.6,"},         // empty factor
    {"a.off", "--axis-stretches", "0"},            // not positive
    {"a.off", "--axis-stretches", "half"},         // not a number
    {"a.off", "--axis-stretches"},                 // missing value
    {"a.off", "--tetgen-retries", "q1.5,"},        // empty switches
    {"a.off", "--tetgen-retries", "q1.5,pY"},      // p and Y are always on
    {"a.off", "--tetgen-retries"},                 // missing value
    {"a.off", "--untangling-work-limit", "0"},     // not positive
    {"a.off", "--untangling-time-limit", "-5"},    // not positive
    {"a.off", "--untangling-time-limit"},          // missing value
    {"a.off", "--tetgen-switches", "q1.5Y"},       // Y (and p, z, Q) are always on
    {"a.off", "--tetgen-switches", "pq1.5"},       // p is always on
    {"a.off", "--tetgen-switches", "r"},           // refinement of a given mesh: not a quality switch
    {"a.off", "--tetgen-switches", "q1.5 a2"},     // a space
    {"a.off", "--tetgen-switches", "a"},           // a volume bound needs its number
    {"a.off", "--tetgen-switches", "S/3"},         // only q and O take a second number
    {"a.off", "--tetgen-switches", "q1..5"},       // not a decimal number
    {"a.off", "--tetgen-switches", "q./2"},        // not a decimal number
    {"a.off", "--tetgen-switches"},                // missing value
    {"a.off", "--level-splits", "maybe"},          // not on/off
    {"a.off", "--chart-flips", "yes"},             // not on/off
    {"a.off", "--misaligned-pieces", "1"},         // not on/off
    {"a.off", "--stronger-untangling", "twice"},   // not on/off
    {"a.off", "--stronger-untangling"},            // missing value
    {"a.off", "--enforce-side-orders", "yes"},     // not on/off
    {"a.off", "--enforce-side-orders"},            // missing value
    {"a.off", "--labels"},                         // missing value
    {"a.off", "--labels", ""},                     // empty file name
    {"a.off", "--labels", "l.txt", "--stage", "graphcut"}, // a labeling replaces the topological step
  };
  for(const auto& args : bad)
  {
    polycut::Options q;
    std::string e;
    EXPECT_EQ(polycut::parse_options(args, q, e), polycut::Parse_outcome::ERROR) << "args: " << args.size();
    EXPECT_FALSE(e.empty());
    EXPECT_EQ(e.find('\n'), std::string::npos) << "one line: " << e;
  }
}

TEST(PolycutOptions, HelpExplainsEveryOption)
{
  const std::string u = polycut::usage();
  for(const char* opt : {"-o", "--compactness", "--stage", "graphcut", "label", "--hill-climbing", "--threads",
                         "--quiet", "--verbose", "--help", "--version", "--energy-weighting", "labels.txt", "report.json",
                         "--boundary-optimization", "--slivers", "--repair-realizability",
                         "--realizability-iterations", "--compactness-retries", "--axis-stretches", "--untangling-work-limit", "--stronger-untangling", "--level-splits", "--chart-flips",
                         "--misaligned-pieces", "--untangling-time-limit", "--tetgen-switches", "--tetgen-retries", "--labels",
                         "--orientation"})
    EXPECT_NE(u.find(opt), std::string::npos) << opt;
}

// ---------------------------------------------------------------------------------------------
// the executable

TEST(PolycutCommand, HelpAndVersion)
{
  Command_result h = run_polycut("--help");
  EXPECT_EQ(h.status, 0);
  EXPECT_NE(h.output.find("usage: polycut"), std::string::npos);
  Command_result v = run_polycut("--version");
  EXPECT_EQ(v.status, 0);
  EXPECT_NE(v.output.find("polycut (CGAL Polycube)"), std::string::npos);
  Command_result u = run_polycut("--no-such-option x.off");
  EXPECT_EQ(u.status, 2);
}


TEST(PolycutCommand, EmbeddedDefaultMesh)
{
  check_run(default_mesh, temp_dir("default"), "--quiet");
}

TEST(PolycutCommand, GraphcutStageStopsBeforeCornerSplitting)
{
  const fs::path out = temp_dir("graphcut");
  check_run(default_mesh, out, "--stage graphcut --quiet");
  // at stage graphcut the final labeling is the pure graph cut
  EXPECT_EQ(read_int_lines(out / "labels.txt"), read_int_lines(out / "initial_labels.txt"));
  const Value rep = read_json(out / "report.json");
  EXPECT_EQ(rep["parameters"]["stage"].string, "graphcut");
}

TEST(PolycutCommand, BoundaryOptimizationOption)
{
  // stage label: no boundary optimization (it needs the approximate PolyCube of stage polycube)
  const fs::path label = temp_dir("bo_label");
  check_run(default_mesh, label, "--quiet");
  EXPECT_FALSE(read_json(label / "report.json").has("boundary_optimization"));

  const std::string mesh = shared_dir + "/data/meshes/torus.off";
  if(!fs::exists(mesh))
    GTEST_SKIP() << mesh << " is absent (the shared data folder is not next to the project)";
  const fs::path off = temp_dir("bo_off"), on = temp_dir("bo_on");
  check_run(mesh, off, "--stage polycube --boundary-optimization off --quiet");
  const Value roff = read_json(off / "report.json");
  EXPECT_EQ(roff["parameters"]["boundary_optimization"].string, "off");
  EXPECT_FALSE(roff.has("boundary_optimization"));
  EXPECT_FALSE(roff["timing_s"].has("boundary_optimization"));
  check_run(mesh, on, "--stage polycube --boundary-optimization on --quiet");
  const Value ron = read_json(on / "report.json");
  ASSERT_TRUE(ron.has("boundary_optimization"));
  EXPECT_TRUE(ron["boundary_optimization"]["ran"].b);
  EXPECT_TRUE(ron["timing_s"].has("boundary_optimization"));
  // the chart graph is kept: same charts and corners as without it, still valid and all-monotone
  for(const char* k : {"charts", "corners", "boundaries"})
    EXPECT_EQ(ron["labeling"]["final"][k].number, roff["labeling"]["final"][k].number) << k;
  EXPECT_TRUE(ron["labeling"]["final"]["valid"].b);
  EXPECT_TRUE(ron["labeling"]["final"]["all_monotone"].b);
  // labels.txt holds the optimized labeling: faces_changed faces differ from the labeling without it
  // (unless the exact PolyCube relabeled corner faces in one of the two runs)
  if(ron["polycube"]["relabeled_faces"].number == 0 && roff["polycube"]["relabeled_faces"].number == 0)
  {
    const std::vector<int> a = read_int_lines(on / "labels.txt"), b = read_int_lines(off / "labels.txt");
    ASSERT_EQ(a.size(), b.size());
    std::size_t diff = 0;
    for(std::size_t i = 0; i < a.size(); ++i)
      diff += a[i] != b[i] ? 1 : 0;
    EXPECT_EQ(double(diff), ron["boundary_optimization"]["faces_changed"].number);
  }
}

TEST(PolycutCommand, CompactnessIsRecordedAndChangesTheResult)
{
  const fs::path a = temp_dir("c1"), b = temp_dir("c6");
  check_run(default_mesh, a, "--compactness 1 --quiet --stage graphcut");
  check_run(default_mesh, b, "--compactness 6 --quiet --stage graphcut");
  const Value ra = read_json(a / "report.json"), rb = read_json(b / "report.json");
  EXPECT_EQ(ra["parameters"]["compactness"].number, 1.);
  EXPECT_EQ(rb["parameters"]["compactness"].number, 6.);
  EXPECT_GT(ra["labeling"]["initial"]["charts"].number, rb["labeling"]["initial"]["charts"].number);
}

TEST(PolycutCommand, ProgressOnStderrAndQuiet)
{
  const fs::path out = temp_dir("progress");
  Command_result loud = run_polycut("\"" + default_mesh + "\" -o \"" + out.string() + "\"");
  ASSERT_EQ(loud.status, 0) << loud.output;
  for(const char* stage : {"load", "graphcut", "write", "results in"})
    EXPECT_NE(loud.output.find(stage), std::string::npos) << stage;
  Command_result quiet = run_polycut("\"" + default_mesh + "\" -o \"" + out.string() + "\" --quiet");
  ASSERT_EQ(quiet.status, 0);
  // no progress; only warnings, which --quiet keeps
  std::istringstream lines(quiet.output);
  for(std::string line; std::getline(lines, line);)
    EXPECT_EQ(line.rfind("polycut: warning: ", 0), 0u) << line;
}

namespace {

// writes the surface of the box [0, n[0]] x [0, n[1]] x [0, n[2]] (a grid of unit squares, each cut in
// two triangles, outward oriented) as OFF, and returns the label of each face (its normal: 0:+X 1:-X
// 2:+Y 3:-Y 4:+Z 5:-Z), in file order
std::vector<int> write_box_off(const fs::path& file, std::array<int, 3> n)
{
  std::map<std::array<int, 3>, std::size_t> index;
  std::vector<std::array<int, 3> > points;
  std::vector<std::array<std::size_t, 3> > triangles;
  std::vector<int> labels;
  const auto vertex = [&](std::array<int, 3> p) {
    const auto it = index.emplace(p, points.size());
    if(it.second)
      points.push_back(p);
    return it.first->second;
  };
  for(int a = 0; a < 3; ++a)
    for(int side = 0; side < 2; ++side)
    {
      const int u = (a + 1) % 3, v = (a + 2) % 3; // u x v = +a: counterclockwise seen from +a
      for(int i = 0; i < n[std::size_t(u)]; ++i)
        for(int j = 0; j < n[std::size_t(v)]; ++j)
        {
          std::array<std::size_t, 4> q;
          const int corner[4][2] = {{i, j}, {i + 1, j}, {i + 1, j + 1}, {i, j + 1}};
          for(int k = 0; k < 4; ++k)
          {
            std::array<int, 3> p;
            p[std::size_t(a)] = side == 0 ? n[std::size_t(a)] : 0;
            p[std::size_t(u)] = corner[k][0];
            p[std::size_t(v)] = corner[k][1];
            q[std::size_t(k)] = vertex(p);
          }
          if(side == 1)
            std::swap(q[1], q[3]); // the -a side: clockwise seen from +a
          triangles.push_back({{q[0], q[1], q[2]}});
          triangles.push_back({{q[0], q[2], q[3]}});
          labels.insert(labels.end(), 2, 2 * a + side);
        }
    }
  std::ofstream os(file);
  os << "OFF\n" << points.size() << ' ' << triangles.size() << " 0\n";
  for(const std::array<int, 3>& p : points)
    os << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
  for(const std::array<std::size_t, 3>& t : triangles)
    os << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  return labels;
}

// writes a torus around Z (radii 2 and 0.5, n x m quads cut in two triangles, outward oriented) as
// OFF; returns its number of faces
std::size_t write_torus_off(const fs::path& file, std::size_t n, std::size_t m)
{
  const double pi = std::acos(-1.);
  std::ofstream os(file);
  os.precision(17);
  os << "OFF\n" << n * m << ' ' << 2 * n * m << " 0\n";
  for(std::size_t i = 0; i < n; ++i)
    for(std::size_t j = 0; j < m; ++j)
    {
      const double u = 2. * pi * double(i) / double(n), v = 2. * pi * double(j) / double(m);
      os << (2. + 0.5 * std::cos(v)) * std::cos(u) << ' ' << (2. + 0.5 * std::cos(v)) * std::sin(u) << ' '
         << 0.5 * std::sin(v) << '\n';
    }
  const auto id = [&](std::size_t i, std::size_t j) { return (i % n) * m + (j % m); };
  for(std::size_t i = 0; i < n; ++i)
    for(std::size_t j = 0; j < m; ++j)
      os << "3 " << id(i, j) << ' ' << id(i + 1, j) << ' ' << id(i + 1, j + 1) << "\n3 " << id(i, j) << ' '
         << id(i + 1, j + 1) << ' ' << id(i, j + 1) << '\n';
  return 2 * n * m;
}

// writes the surface of a union of unit voxels (voxel (i,j,k) = [i,i+1]x[j,j+1]x[k,k+1]), each
// voxel face cut into two triangles, outward oriented, as OFF; returns per face its normal label
// and the centroid of its voxel face
std::vector<std::pair<int, std::array<double, 3> > > write_voxels_off(const fs::path& file,
                                                                     const std::set<std::array<int, 3> >& voxels)
{
  std::map<std::array<int, 3>, std::size_t> index;
  std::vector<std::array<int, 3> > points;
  std::vector<std::array<std::size_t, 3> > triangles;
  std::vector<std::pair<int, std::array<double, 3> > > faces;
  for(const std::array<int, 3>& vx : voxels)
    for(int a = 0; a < 3; ++a)
      for(int side = 0; side < 2; ++side)
      {
        std::array<int, 3> nb = vx;
        nb[std::size_t(a)] += side == 0 ? 1 : -1;
        if(voxels.count(nb))
          continue;
        const std::size_t u = std::size_t(a + 1) % 3, v = std::size_t(a + 2) % 3; // u x v = +a
        std::array<std::size_t, 4> q;
        std::array<double, 3> centroid{{double(vx[0]) + 0.5, double(vx[1]) + 0.5, double(vx[2]) + 0.5}};
        centroid[std::size_t(a)] += side == 0 ? 0.5 : -0.5;
        const int corner[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
        for(int k = 0; k < 4; ++k)
        {
          std::array<int, 3> p = vx;
          p[std::size_t(a)] += side == 0 ? 1 : 0;
          p[u] += corner[k][0];
          p[v] += corner[k][1];
          const auto it = index.emplace(p, points.size());
          if(it.second)
            points.push_back(p);
          q[std::size_t(k)] = it.first->second;
        }
        if(side == 1)
          std::swap(q[1], q[3]);
        triangles.push_back({{q[0], q[1], q[2]}});
        triangles.push_back({{q[0], q[2], q[3]}});
        faces.insert(faces.end(), 2, std::make_pair(2 * a + side, centroid));
      }
  std::ofstream os(file);
  os << "OFF\n" << points.size() << ' ' << triangles.size() << " 0\n";
  for(const std::array<int, 3>& p : points)
    os << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
  for(const std::array<std::size_t, 3>& t : triangles)
    os << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  return faces;
}

void write_int_lines(const fs::path& file, const std::vector<int>& v)
{
  std::ofstream os(file);
  for(int x : v)
    os << x << '\n';
}

// the vertices and the triangles of an OFF file written by the helpers above or by polycut
void read_off(const fs::path& file, std::vector<std::array<double, 3> >& points,
              std::vector<std::array<std::size_t, 3> >& triangles)
{
  std::ifstream is(file);
  std::string header;
  std::size_t nv = 0, nf = 0, ne = 0;
  is >> header >> nv >> nf >> ne;
  points.assign(nv, {{0., 0., 0.}});
  triangles.assign(nf, {{0, 0, 0}});
  for(std::array<double, 3>& p : points)
    is >> p[0] >> p[1] >> p[2];
  for(std::array<std::size_t, 3>& t : triangles)
  {
    std::size_t n = 0;
    is >> n >> t[0] >> t[1] >> t[2];
  }
  ASSERT_TRUE(bool(is)) << file;
}

// rewrites the OFF file `file` with its vertices rotated by `angle_degrees` about the axis `axis`
// through the origin (full precision); returns the rotated vertices
std::vector<std::array<double, 3> > rotate_off(const fs::path& file, double angle_degrees, std::array<double, 3> axis)
{
  std::vector<std::array<double, 3> > points;
  std::vector<std::array<std::size_t, 3> > triangles;
  read_off(file, points, triangles);
  const double len = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
  for(double& x : axis)
    x /= len;
  const double a = angle_degrees * std::acos(-1.) / 180., c = std::cos(a), s = std::sin(a);
  for(std::array<double, 3>& p : points)
  {
    const double d = axis[0] * p[0] + axis[1] * p[1] + axis[2] * p[2];
    const std::array<double, 3> x{{axis[1] * p[2] - axis[2] * p[1], axis[2] * p[0] - axis[0] * p[2],
                                   axis[0] * p[1] - axis[1] * p[0]}};
    for(std::size_t i = 0; i < 3; ++i)
      p[i] = p[i] * c + x[i] * s + axis[i] * d * (1. - c); // Rodrigues
  }
  std::ofstream os(file);
  os.precision(17);
  os << "OFF\n" << points.size() << ' ' << triangles.size() << " 0\n";
  for(const std::array<double, 3>& p : points)
    os << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
  for(const std::array<std::size_t, 3>& t : triangles)
    os << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  return points;
}

// the first `n` vertices of a Medit .mesh file
std::vector<std::array<double, 3> > read_medit_vertices(const fs::path& file, std::size_t n)
{
  std::ifstream is(file);
  std::string word;
  while(is >> word && word != "Vertices") {}
  std::size_t count = 0;
  is >> count;
  std::vector<std::array<double, 3> > points(std::min(n, count));
  for(std::array<double, 3>& p : points)
  {
    int ref = 0;
    is >> p[0] >> p[1] >> p[2] >> ref;
  }
  return points;
}

// a `--labels` run of stage polycube whose step `labeling` (a labeling source) gave the kept
// candidate: clean, with the final labels `expected`, while the given labeling's own exact PolyCube
// (the first candidate) was not
void expect_step_kept_clean(const Value& rep, const std::string& labeling, const std::vector<int>& final_labels,
                            const std::vector<int>& expected)
{
  EXPECT_EQ(rep["polycube"]["labeling"].string, labeling);
  EXPECT_EQ(rep["polycube"]["flipped_tetrahedra"].number, 0.);
  EXPECT_EQ(rep["polycube"]["flipped_triangles"].number, 0.);
  EXPECT_EQ(final_labels, expected);
  const Value& first = rep["polycube"]["candidates"].array.at(0);
  EXPECT_EQ(first["labeling"].string, "given");
  EXPECT_GT(first["flipped_tetrahedra"].number + first["flipped_triangles"].number, 0.);
}

// the same run with the step whose report.json section is `section` turned off: not run, and the
// given labeling kept with its inverted elements
void expect_step_off(const Value& rep, const std::string& section)
{
  EXPECT_EQ(rep["parameters"][section].string, "off");
  EXPECT_FALSE(rep["polycube"][section].has("from"));
  EXPECT_FALSE(rep["timing_s"].has(section));
  EXPECT_EQ(rep["polycube"]["labeling"].string, "given");
  EXPECT_GT(rep["polycube"]["flipped_tetrahedra"].number + rep["polycube"]["flipped_triangles"].number, 0.);
}

} // namespace

TEST(PolycutCommand, RotatesAMisorientedInputToItsBestAxes)
{
  const fs::path dir = temp_dir("orientation"), mesh = dir / "box.off";
  const std::vector<int> normal = write_box_off(mesh, {{3, 2, 2}});
  const std::vector<std::array<double, 3> > input = rotate_off(mesh, 30., {{1., 2., 3.}});

  // by default: labeled and deformed in the axes that undo the rotation
  const fs::path out = dir / "best";
  Command_result r = run_polycut("\"" + mesh.string() + "\" -o \"" + out.string() + "\" --stage polycube");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("orientation: rotated by 30"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("labels.txt and polycube.off are in the rotated axes"), std::string::npos) << r.output;
  const Value rep = read_json(out / "report.json");
  EXPECT_EQ(rep["parameters"]["orientation"].string, "best");
  const Value& o = rep["orientation"];
  EXPECT_EQ(o["mode"].string, "best");
  EXPECT_TRUE(o["rotated"].b);
  EXPECT_NEAR(o["angle_deg"].number, 30., 1e-3);
  EXPECT_GT(o["input_misalignment"].number, 1.1);
  EXPECT_NEAR(o["best_misalignment"].number, 1., 1e-7);
  EXPECT_GE(o["gain"].number, rep["parameters"]["min_orientation_gain"].number);
  ASSERT_EQ(o["best_rotation"].array.size(), 3u);
  EXPECT_EQ(o["inverted_input_tetrahedra"].number, 0.);
  EXPECT_TRUE(rep["timing_s"].has("orientation"));
  // the box's own labeling, in the rotated axes, and its exact PolyCube
  EXPECT_EQ(read_int_lines(out / "labels.txt"), normal);
  EXPECT_EQ(rep["labeling"]["final"]["charts"].number, 6.);
  EXPECT_EQ(rep["labeling"]["final"]["corners"].number, 8.);
  EXPECT_EQ(rep["polycube"]["flipped_tetrahedra"].number, 0.);
  EXPECT_EQ(rep["polycube"]["flipped_triangles"].number, 0.);
  // polycube.off is axis-aligned: each face flat along its label's axis
  std::vector<std::array<double, 3> > pc;
  std::vector<std::array<std::size_t, 3> > tris;
  read_off(out / "polycube.off", pc, tris);
  ASSERT_EQ(pc.size(), input.size());
  ASSERT_EQ(tris.size(), normal.size());
  double worst = 0.;
  for(std::size_t f = 0; f < tris.size(); ++f)
  {
    const std::size_t a = std::size_t(normal[f] / 2);
    worst = std::max({worst, std::abs(pc[tris[f][0]][a] - pc[tris[f][1]][a]), std::abs(pc[tris[f][0]][a] - pc[tris[f][2]][a])});
  }
  EXPECT_LT(worst, 1e-9);
  // tets.mesh and segmentation.ply in the input's axes: the surface vertices are the input's, exactly
  EXPECT_EQ(read_medit_vertices(out / "tets.mesh", input.size()), input);
  std::ifstream ply(out / "segmentation.ply");
  std::string line;
  while(std::getline(ply, line) && line != "end_header") {}
  for(const std::array<double, 3>& p : input)
  {
    std::array<double, 3> q{{0., 0., 0.}};
    ply >> q[0] >> q[1] >> q[2];
    std::getline(ply, line);
    EXPECT_NEAR(q[0], p[0], 1e-12);
    EXPECT_NEAR(q[1], p[1], 1e-12);
    EXPECT_NEAR(q[2], p[2], 1e-12);
  }

  // --orientation input: the input's axes, reported with the rotation that was not applied
  const fs::path in_axes = dir / "input";
  r = run_polycut("\"" + mesh.string() + "\" -o \"" + in_axes.string() + "\" --orientation input");
  ASSERT_EQ(r.status, 0) << r.output;
  const Value ri = read_json(in_axes / "report.json");
  EXPECT_EQ(ri["orientation"]["mode"].string, "input");
  EXPECT_FALSE(ri["orientation"]["rotated"].b);
  EXPECT_NEAR(ri["orientation"]["angle_deg"].number, 30., 1e-3);
  EXPECT_EQ(ri["parameters"]["orientation"].string, "input");
  EXPECT_NE(r.output.find("orientation: input axes"), std::string::npos) << r.output;

  // a given labeling is read in the input's axes, unless --orientation best is given: the labels.txt
  // of the rotated run gives its PolyCube again
  const fs::path given = dir / "given";
  r = run_polycut("\"" + mesh.string() + "\" -o \"" + given.string() + "\" --stage polycube --labels \"" +
                  (out / "labels.txt").string() + "\" --orientation best");
  ASSERT_EQ(r.status, 0) << r.output;
  const Value rg = read_json(given / "report.json");
  EXPECT_TRUE(rg["orientation"]["rotated"].b);
  EXPECT_EQ(rg["polycube"]["labeling"].string, "given");
  EXPECT_EQ(rg["polycube"]["flipped_tetrahedra"].number, 0.);
  EXPECT_EQ(rg["polycube"]["flipped_triangles"].number, 0.);
  const fs::path given_input = dir / "given_input";
  r = run_polycut("\"" + mesh.string() + "\" -o \"" + given_input.string() + "\" --labels \"" +
                  (out / "labels.txt").string() + "\"");
  ASSERT_EQ(r.status, 0) << r.output;
  const Value rgi = read_json(given_input / "report.json");
  EXPECT_EQ(rgi["orientation"]["mode"].string, "input");
  EXPECT_FALSE(rgi["orientation"]["rotated"].b);
}

TEST(PolycutCommand, GivenLabelsReplaceTheTopologicalStep)
{
  const fs::path dir = temp_dir("given"), mesh = dir / "box.off", labels_file = dir / "normal_labels.txt";
  const std::vector<int> normal = write_box_off(mesh, {{3, 2, 2}});
  write_int_lines(labels_file, normal);

  // stage polycube: the exact PolyCube of the given labeling, no graph cut, no hill climbing
  const fs::path out = dir / "polycube";
  Command_result r = run_polycut("\"" + mesh.string() + "\" -o \"" + out.string() + "\" --stage polycube --labels \"" +
                                 labels_file.string() + "\"");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("labels: " + std::to_string(normal.size()) + " labels read"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("graphcut"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("hill climbing"), std::string::npos) << r.output;
  for(const char* f : {"labels.txt", "segmentation.ply", "report.json", "polycube.off", "tets.mesh", "polycube_tets.mesh",
                       "turning_points.xyz", "final_turning_points.xyz"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  EXPECT_FALSE(fs::exists(out / "initial_labels.txt")) << "no graph cut ran";
  // a box is its own PolyCube: nothing to relabel, the labels are the given ones
  EXPECT_EQ(read_int_lines(out / "labels.txt"), normal);
  const Value rep = read_json(out / "report.json");
  EXPECT_EQ(rep["parameters"]["labels"].string, labels_file.string());
  EXPECT_TRUE(rep["parameters"]["compactness_retries"].array.empty());
  EXPECT_TRUE(rep["parameters"]["axis_stretches"].array.empty());
  const Value& lab = rep["labeling"];
  EXPECT_EQ(lab["source"].string, "file");
  EXPECT_FALSE(lab.has("graphcut"));
  EXPECT_FALSE(lab.has("hill_climbing"));
  EXPECT_FALSE(lab.has("compactness_retries"));
  EXPECT_FALSE(lab.has("axis_stretches"));
  EXPECT_EQ(lab["initial"]["charts"].number, 6.);
  EXPECT_EQ(lab["final"]["charts"].number, 6.);
  EXPECT_EQ(lab["final"]["corners"].number, 8.);
  EXPECT_TRUE(lab["final"]["valid"].b);
  EXPECT_TRUE(lab["final"]["all_monotone"].b);
  EXPECT_TRUE(rep["timing_s"].has("labels"));
  EXPECT_FALSE(rep["timing_s"].has("graphcut"));
  EXPECT_FALSE(rep["timing_s"].has("hill_climbing"));
  const Value& pc = rep["polycube"];
  EXPECT_EQ(pc["labeling"].string, "given");
  ASSERT_EQ(pc["candidates"].array.size(), 1u);
  EXPECT_EQ(pc["candidates"].array[0]["labeling"].string, "given");
  EXPECT_EQ(pc["flipped_tetrahedra"].number, 0.);
  EXPECT_EQ(pc["flipped_triangles"].number, 0.);
  EXPECT_LT(pc["max_planarity_deviation"].number, 1e-9);
  EXPECT_EQ(pc["charts_with_handles"].number, 0.);
  ASSERT_EQ(pc["chart_defects"].kind, Value::ARRAY);
  EXPECT_TRUE(pc["chart_defects"].array.empty());
  EXPECT_EQ(rep["metrics"]["flipped_triangles"].number, 0.);
  // clean on the first mesh: no retry on another
  EXPECT_EQ(pc["tetgen_switches"].string, "q2.0");
  EXPECT_TRUE(pc["tetgen_retries"].array.empty());
  EXPECT_FALSE(rep["timing_s"].has("tetgen_retries"));

  // stage label: the given labeling analysed, as it is (here an invalid one: one face of +X made -Y)
  std::vector<int> changed = normal;
  const std::size_t f = std::size_t(std::find(changed.begin(), changed.end(), 0) - changed.begin());
  changed[f] = 3;
  write_int_lines(labels_file, changed);
  const fs::path label = dir / "label";
  r = run_polycut("\"" + mesh.string() + "\" -o \"" + label.string() + "\" --labels \"" + labels_file.string() + "\"");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("not valid"), std::string::npos) << "the final labeling is reported as not valid: " << r.output;
  EXPECT_EQ(read_int_lines(label / "labels.txt"), changed);
  const Value rl = read_json(label / "report.json");
  EXPECT_FALSE(rl.has("polycube"));
  EXPECT_FALSE(rl["labeling"].has("hill_climbing"));
  EXPECT_EQ(rl["labeling"]["final"]["charts"].number, 7.);
  EXPECT_FALSE(rl["labeling"]["final"]["valid"].b);
  EXPECT_FALSE(fs::exists(label / "initial_labels.txt"));

  EXPECT_EQ(rl["labeling"]["final"]["charts_with_handles"].number, 0.);

  // a torus labeled alike all over: one chart, of genus 1, that no plane embeds
  const fs::path torus = dir / "torus.off", torus_labels = dir / "torus_labels.txt";
  write_int_lines(torus_labels, std::vector<int>(write_torus_off(torus, 24, 8), 0));
  r = run_polycut("\"" + torus.string() + "\" -o \"" + (dir / "torus").string() + "\" -q --labels \"" +
                  torus_labels.string() + "\"");
  ASSERT_EQ(r.status, 0) << r.output;
  const Value rt = read_json(dir / "torus" / "report.json");
  EXPECT_EQ(rt["input"]["genus"].number, 1.);
  EXPECT_EQ(rt["labeling"]["final"]["charts"].number, 1.);
  EXPECT_EQ(rt["labeling"]["final"]["charts_with_handles"].number, 1.);
  // its exact PolyCube keeps inverted elements, and polycut says why (3 s; without the level splits
  // and the misaligned pieces, which relabel the half of the chart that looks along -X)
  r = run_polycut("\"" + torus.string() + "\" -o \"" + (dir / "torus_polycube").string() + "\" --stage polycube --labels \"" +
                  torus_labels.string() + "\" --level-splits off --misaligned-pieces off");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("(1 charts with a handle: cannot be clean)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("charts have a handle (genus > 0)"), std::string::npos) << r.output;
  const Value rtp = read_json(dir / "torus_polycube" / "report.json");
  EXPECT_EQ(rtp["polycube"]["charts_with_handles"].number, 1.);
  // and which chart: the only one, of genus 1, without boundary
  ASSERT_EQ(rtp["polycube"]["chart_defects"].array.size(), 1u);
  const Value& defect = rtp["polycube"]["chart_defects"].array[0];
  EXPECT_EQ(defect["face"].number, 0.);
  EXPECT_EQ(defect["label"].string, "+X");
  EXPECT_EQ(defect["faces"].number, double(read_int_lines(dir / "torus_polycube" / "labels.txt").size()));
  EXPECT_EQ(defect["genus"].number, 1.);
  EXPECT_EQ(defect["loops"].number, 0.);
  EXPECT_EQ(defect["corners"].number, 0.);
  EXPECT_EQ(defect["polygon"].string, "no_boundary");
  EXPECT_GT(rtp["polycube"]["flipped_tetrahedra"].number + rtp["polycube"]["flipped_triangles"].number, 0.);
  EXPECT_EQ(rtp["parameters"]["level_splits"].string, "off");
  // the given labeling is solved again on the mesh of q1.5 (the default --tetgen-retries), which
  // cannot make it clean either
  const Value& torus_retries = rtp["polycube"]["tetgen_retries"];
  ASSERT_GE(torus_retries.array.size(), 1u);
  bool torus_retry_kept = false;
  for(const Value& t : torus_retries.array)
  {
    EXPECT_EQ(t["from"].string, "given");
    EXPECT_EQ(t["tetgen_switches"].string, "q1.5");
    EXPECT_GE(t["candidates"].number, 1.);
    torus_retry_kept = torus_retry_kept || t["kept"].b;
  }
  EXPECT_TRUE(rtp["timing_s"].has("tetgen_retries"));
  EXPECT_EQ(rtp["polycube"]["tetgen_switches"].string, torus_retry_kept ? "q1.5" : "q2.0");
  EXPECT_FALSE(rtp["polycube"]["level_splits"].has("rounds"));
  // with the level splits (the default), the chart is split at a level of x, the split searched from:
  // that labeling is kept, and its PolyCube is clean
  r = run_polycut("\"" + torus.string() + "\" -o \"" + (dir / "torus_split").string() + "\" -q --stage polycube --labels \"" +
                  torus_labels.string() + "\"");
  ASSERT_EQ(r.status, 0) << r.output;
  const Value rts = read_json(dir / "torus_split" / "report.json");
  const Value& rounds = rts["polycube"]["level_splits"]["rounds"];
  ASSERT_EQ(rounds.kind, Value::ARRAY);
  ASSERT_EQ(rounds.array.size(), 1u) << "clean after the first round";
  const Value& ls = rounds.array[0];
  EXPECT_EQ(ls["charts"].number, 1.);
  EXPECT_EQ(ls["from"].string, "given");
  EXPECT_TRUE(ls["found"].b);
  EXPECT_GT(ls["splits_tried"].number, 0.);
  EXPECT_EQ(rts["polycube"]["labeling"].string, "level_split");
  EXPECT_EQ(rts["polycube"]["charts_with_handles"].number, 0.);
  EXPECT_EQ(rts["polycube"]["flipped_tetrahedra"].number, 0.);
  EXPECT_EQ(rts["polycube"]["flipped_triangles"].number, 0.);
  EXPECT_GT(rts["labeling"]["final"]["charts"].number, 1.);

  // the box whose top is labeled -Z, against its faces: its exact PolyCube keeps inverted elements;
  // the chart flips turn the top chart over to +Z, which is kept and clean (11 s each; without the
  // level splits)
  std::vector<int> upside_down = normal;
  std::size_t first_top = upside_down.size();
  for(std::size_t f = 0; f < upside_down.size(); ++f)
    if(upside_down[f] == 4)
    {
      upside_down[f] = 5;
      first_top = std::min(first_top, f);
    }
  const fs::path upside_down_labels = dir / "upside_down.txt";
  write_int_lines(upside_down_labels, upside_down);
  r = run_polycut("\"" + mesh.string() + "\" -o \"" + (dir / "flip").string() + "\" -q --stage polycube --labels \"" +
                  upside_down_labels.string() + "\" --level-splits off");
  ASSERT_EQ(r.status, 0) << r.output;
  const Value rf = read_json(dir / "flip" / "report.json");
  EXPECT_EQ(rf["parameters"]["chart_flips"].string, "on");
  const Value& flips = rf["polycube"]["chart_flips"];
  EXPECT_EQ(flips["from"].string, "given");
  EXPECT_EQ(flips["misaligned_charts"].number, 1.);
  EXPECT_EQ(flips["flipped_charts"].number, 1.);
  ASSERT_EQ(flips["flipped"].array.size(), 1u);
  EXPECT_EQ(flips["flipped"].array[0]["face"].number, double(first_top));
  EXPECT_NEAR(flips["flipped"].array[0]["alignment"].number, -1., 1e-9);
  EXPECT_TRUE(flips["kept"].b);
  expect_step_kept_clean(rf, "chart_flip", read_int_lines(dir / "flip" / "labels.txt"), normal);
  r = run_polycut("\"" + mesh.string() + "\" -o \"" + (dir / "no_flip").string() + "\" -q --stage polycube --labels \"" +
                  upside_down_labels.string() + "\" --level-splits off --chart-flips off");
  ASSERT_EQ(r.status, 0) << r.output;
  expect_step_off(read_json(dir / "no_flip" / "report.json"), "chart_flips");

  // a 3 x 3 x 2 slab with a hole through its centre, whose outer +X chart wraps over the top into
  // the hole: the top between the two and the hole's wall looking along -X are labeled +X. The
  // hole's wall is relabeled -X, the top between becomes the wall of +Z that separates it from
  // the +X chart, which gives the normal labeling back, kept and clean (a few seconds each;
  // without the level splits and the chart flips)
  std::set<std::array<int, 3> > slab;
  for(int i = 0; i < 3; ++i)
    for(int j = 0; j < 3; ++j)
      for(int k = 0; k < 2; ++k)
        if(i != 1 || j != 1)
          slab.insert({{i, j, k}});
  const fs::path holed = dir / "slab.off", wrapped_labels = dir / "wrapped.txt";
  const auto slab_faces = write_voxels_off(holed, slab);
  std::vector<int> slab_normal, wrapped;
  std::size_t first_hole_wall = slab_faces.size();
  for(std::size_t f = 0; f < slab_faces.size(); ++f)
  {
    const int l = slab_faces[f].first;
    const std::array<double, 3>& c = slab_faces[f].second;
    slab_normal.push_back(l);
    const bool hole_wall = l == 1 && c[0] == 2.;
    if(hole_wall)
      first_hole_wall = std::min(first_hole_wall, f);
    wrapped.push_back(hole_wall || (l == 4 && c[0] == 2.5 && c[1] == 1.5) ? 0 : l);
  }
  ASSERT_LT(first_hole_wall, slab_faces.size());
  write_int_lines(wrapped_labels, wrapped);
  r = run_polycut("\"" + holed.string() + "\" -o \"" + (dir / "pieces").string() + "\" -q --stage polycube --labels \"" +
                  wrapped_labels.string() + "\" --level-splits off --chart-flips off");
  ASSERT_EQ(r.status, 0) << r.output;
  const Value rp = read_json(dir / "pieces" / "report.json");
  EXPECT_EQ(rp["parameters"]["misaligned_pieces"].string, "on");
  const Value& pieces = rp["polycube"]["misaligned_pieces"];
  EXPECT_EQ(pieces["from"].string, "given");
  EXPECT_GT(pieces["defective_charts"].number, 0.);
  EXPECT_EQ(pieces["misaligned_pieces"].number, 1.);
  EXPECT_EQ(pieces["relabeled_pieces"].number, 1.);
  ASSERT_EQ(pieces["relabeled"].array.size(), 1u);
  const Value& piece = pieces["relabeled"].array[0];
  EXPECT_EQ(piece["face"].number, double(first_hole_wall));
  EXPECT_EQ(piece["faces"].number, 4.);
  EXPECT_EQ(piece["wall_faces"].number, 2.);
  EXPECT_EQ(piece["label"].number, 1.);
  EXPECT_NEAR(piece["alignment"].number, -1., 1e-9);
  EXPECT_EQ(pieces["turning_points"].number, 0.);
  EXPECT_TRUE(pieces["kept"].b);
  EXPECT_TRUE(rp["timing_s"].has("misaligned_pieces"));
  expect_step_kept_clean(rp, "misaligned_pieces", read_int_lines(dir / "pieces" / "labels.txt"), slab_normal);
  r = run_polycut("\"" + holed.string() + "\" -o \"" + (dir / "no_pieces").string() + "\" -q --stage polycube --labels \"" +
                  wrapped_labels.string() + "\" --level-splits off --chart-flips off --misaligned-pieces off");
  ASSERT_EQ(r.status, 0) << r.output;
  expect_step_off(read_json(dir / "no_pieces" / "report.json"), "misaligned_pieces");

  // a labels file that does not fit the mesh: exit status 1, one line naming the file
  write_int_lines(labels_file, std::vector<int>(normal.begin(), normal.end() - 1));
  r = run_polycut("\"" + mesh.string() + "\" -o \"" + (dir / "bad").string() + "\" -q --labels \"" +
                  labels_file.string() + "\"");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("polycut: error: labels file '" + labels_file.string() + "' has " +
                          std::to_string(normal.size() - 1) + " labels, the mesh has " + std::to_string(normal.size()) +
                          " faces"),
            std::string::npos)
    << r.output;
  r = run_polycut("\"" + mesh.string() + "\" -o \"" + (dir / "bad").string() + "\" -q --labels \"" +
                  (dir / "missing.txt").string() + "\"");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("cannot open labels file"), std::string::npos) << r.output;
  r = run_polycut("\"" + mesh.string() + "\" --stage graphcut --labels \"" + labels_file.string() + "\"");
  EXPECT_EQ(r.status, 2) << r.output;
}

TEST(PolycutCommand, SharedMeshes)
{
  for(const char* name : {"fandisk.off", "torus.off"})
  {
    const std::string mesh = shared_dir + "/data/meshes/" + name;
    if(!fs::exists(mesh))
      GTEST_SKIP() << mesh << " is absent (the shared data folder is not next to the project)";
    SCOPED_TRACE(name);
    const fs::path out = temp_dir(name);
    check_run(mesh, out, "--quiet");
    // the topological step's acceptance on these two: valid and all-monotone
    const Value rep = read_json(out / "report.json");
    EXPECT_TRUE(rep["labeling"]["final"]["valid"].b);
    EXPECT_TRUE(rep["labeling"]["final"]["all_monotone"].b);
    EXPECT_EQ(rep["labeling"]["final"]["turning_points"].number, 0.);
  }
}

TEST(PolycutCommand, MissingInputAndUnwritableOutput)
{
  Command_result r = run_polycut("/no/such/mesh.off");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("error"), std::string::npos);
  Command_result w = run_polycut("\"" + default_mesh + "\" -o /proc/polycut_cannot_write_here --quiet");
  EXPECT_EQ(w.status, 1) << w.output;
  EXPECT_NE(w.output.find("output folder"), std::string::npos) << w.output;
}

// Every malformed input of ../shared/data/bad: the outcome its README table asks for.
TEST(PolycutCommand, BadInputs)
{
  const fs::path bad = fs::path(shared_dir) / "data" / "bad";
  if(!fs::exists(bad / "README.md"))
    GTEST_SKIP() << bad << " is absent (the shared data folder is not next to the project)";
  // files that must be refused
  const std::vector<std::string> errors = {
    "empty.off", "garbage.off", "truncated.off", "index_out_of_range.off", "negative_index.off",
    "nan_coordinate.off", "inf_coordinate.off", "open_mesh.off", "nonmanifold_edge.off", "nonmanifold_vertex.off",
    "single_triangle.off", "tetrahedron.off", "zero_volume_pillow.off", "two_components.off", "huge_counts.off",
    "huge_counts2.off", "binary_garbage.stl", "not_a_ply.ply", "wrong_extension.xyz"};
  // files that are repaired (with a warning) and then give a normal result
  const std::vector<std::string> repaired = {"quads_cube.off", "inconsistent_orientation.off", "inward_oriented.off",
                                             "unwelded_soup.off"};
  for(const std::string& f : errors)
  {
    SCOPED_TRACE(f);
    const fs::path out = temp_dir("bad_" + f);
    Command_result r = run_polycut("\"" + (bad / f).string() + "\" -o \"" + out.string() + "\"");
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find("polycut: error: "), std::string::npos) << r.output;
    // one clear line
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_FALSE(fs::exists(out / "labels.txt"));
  }
  for(const std::string& f : repaired)
  {
    SCOPED_TRACE(f);
    const fs::path out = temp_dir("rep_" + f);
    Command_result r = run_polycut("\"" + (bad / f).string() + "\" -o \"" + out.string() + "\"");
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("warning"), std::string::npos) << r.output;
    ASSERT_TRUE(fs::exists(out / "report.json"));
    const Value rep = read_json(out / "report.json");
    EXPECT_FALSE(rep["input"]["repairs"].array.empty());
  }
  // outcomes the table leaves open: never a crash, an error or a result
  for(const std::string& f : {"repeated_index_face.off", "zero_area_faces.off", "self_intersecting.off"})
  {
    SCOPED_TRACE(f);
    const fs::path out = temp_dir("open_" + f);
    Command_result r = run_polycut("\"" + (bad / f).string() + "\" -o \"" + out.string() + "\"");
    EXPECT_TRUE(r.status == 0 || r.status == 1) << r.output;
    if(r.status == 1)
      EXPECT_NE(r.output.find("polycut: error: "), std::string::npos) << r.output;
    else
      EXPECT_TRUE(fs::exists(out / "labels.txt"));
  }
}
