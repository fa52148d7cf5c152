// Tests of the `polycut` command: its option parser (unit) and the built executable (end to end):
// outputs, report.json keys, labels round trip, and every malformed input of ../shared/data/bad.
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

namespace fs = std::filesystem;

namespace {

// ---------------------------------------------------------------------------------------------
// a minimal JSON reader, independent of the writer in src/polycut/json.h
struct Value
{
  enum Kind { NUL, BOOL, NUMBER, STRING, ARRAY, OBJECT } kind = NUL;
  bool b = false;
  double number = 0.;
  std::string string;
  std::vector<Value> array;
  std::map<std::string, Value> object;
  bool has(const std::string& k) const { return kind == OBJECT && object.count(k) > 0; }
  const Value& operator[](const std::string& k) const { return object.at(k); }
};

class Parser
{
public:
  explicit Parser(const std::string& s) : s_(s) {}
  Value parse()
  {
    Value v = value();
    ws();
    if(i_ != s_.size())
      throw std::runtime_error("trailing characters");
    return v;
  }

private:
  void ws()
  {
    while(i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_])))
      ++i_;
  }
  char peek()
  {
    ws();
    if(i_ >= s_.size())
      throw std::runtime_error("unexpected end");
    return s_[i_];
  }
  void expect(char c)
  {
    if(peek() != c)
      throw std::runtime_error(std::string("expected ") + c + " at " + std::to_string(i_));
    ++i_;
  }
  std::string str()
  {
    expect('"');
    std::string out;
    while(i_ < s_.size() && s_[i_] != '"')
    {
      if(s_[i_] == '\\')
      {
        ++i_;
        if(i_ >= s_.size())
          break;
        const char c = s_[i_];
        out += c == 'n' ? '\n' : c == 't' ? '\t' : c == 'r' ? '\r' : c;
        if(c == 'u')
          i_ += 4;
      }
      else
        out += s_[i_];
      ++i_;
    }
    expect('"');
    return out;
  }
  Value value()
  {
    Value v;
    const char c = peek();
    if(c == '{')
    {
      v.kind = Value::OBJECT;
      ++i_;
      if(peek() == '}') { ++i_; return v; }
      for(;;)
      {
        const std::string k = str();
        expect(':');
        v.object[k] = value();
        if(peek() == ',') { ++i_; continue; }
        expect('}');
        return v;
      }
    }
    if(c == '[')
    {
      v.kind = Value::ARRAY;
      ++i_;
      if(peek() == ']') { ++i_; return v; }
      for(;;)
      {
        v.array.push_back(value());
        if(peek() == ',') { ++i_; continue; }
        expect(']');
        return v;
      }
    }
    if(c == '"') { v.kind = Value::STRING; v.string = str(); return v; }
    if(s_.compare(i_, 4, "true") == 0) { v.kind = Value::BOOL; v.b = true; i_ += 4; return v; }
    if(s_.compare(i_, 5, "false") == 0) { v.kind = Value::BOOL; i_ += 5; return v; }
    if(s_.compare(i_, 4, "null") == 0) { i_ += 4; return v; }
    std::size_t used = 0;
    v.number = std::stod(s_.substr(i_, 40), &used);
    if(used == 0)
      throw std::runtime_error("bad number");
    v.kind = Value::NUMBER;
    i_ += used;
    return v;
  }
  const std::string& s_;
  std::size_t i_ = 0;
};

Value read_json(const fs::path& p)
{
  std::ifstream is(p);
  std::stringstream ss;
  ss << is.rdbuf();
  return Parser(ss.str()).parse();
}

// ---------------------------------------------------------------------------------------------
struct Command_result
{
  int status = -1;
  std::string output; // stdout + stderr
};

Command_result run_polycut(const std::string& args)
{
  const std::string cmd = std::string("\"") + POLYCUT_EXECUTABLE + "\" " + args + " 2>&1";
  Command_result r;
  FILE* p = popen(cmd.c_str(), "r");
  if(!p)
    return r;
  std::array<char, 4096> buf;
  std::size_t n;
  while((n = fread(buf.data(), 1, buf.size(), p)) > 0)
    r.output.append(buf.data(), n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + (WIFSIGNALED(st) ? WTERMSIG(st) : 0);
  return r;
}

// the directory of this test process's outputs: removed when the process ends, unless the
// environment variable POLYCUT_KEEP_TEST_OUTPUT is set (to look at the outputs of a failed test)
fs::path process_temp_dir()
{
  return fs::temp_directory_path() / ("polycut_test_" + std::to_string(::getpid()));
}

class Remove_process_temp_dir : public ::testing::Environment
{
public:
  void TearDown() override
  {
    if(std::getenv("POLYCUT_KEEP_TEST_OUTPUT") != nullptr)
      return;
    std::error_code ec;
    fs::remove_all(process_temp_dir(), ec);
  }
};

::testing::Environment* const remove_process_temp_dir =
  ::testing::AddGlobalTestEnvironment(new Remove_process_temp_dir);

fs::path temp_dir(const std::string& name)
{
  fs::path d = process_temp_dir() / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::vector<int> read_int_lines(const fs::path& p)
{
  std::vector<int> v;
  std::ifstream is(p);
  int x;
  while(is >> x)
    v.push_back(x);
  return v;
}

const std::string shared_dir = POLYCUBE_SHARED_DIR;
const std::string default_mesh = std::string(POLYCUBE_SOURCE_DIR) + "/examples/data/elephant.off";

} // namespace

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
                         "--realizability-iterations", "--compactness-retries", "--untangling-work-limit", "--stronger-untangling", "--level-splits", "--chart-flips",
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

namespace {

void check_run(const std::string& mesh, const fs::path& out, const std::string& extra, bool expect_final = true)
{
  Command_result r = run_polycut("\"" + mesh + "\" -o \"" + out.string() + "\" " + extra);
  ASSERT_EQ(r.status, 0) << r.output;
  for(const char* f : {"labels.txt", "initial_labels.txt", "segmentation.ply", "report.json"})
    EXPECT_TRUE(fs::exists(out / f)) << f;

  const Value rep = read_json(out / "report.json");
  for(const char* k : {"version", "input", "parameters", "labeling", "timing_s"})
    EXPECT_TRUE(rep.has(k)) << k;
  const Value& in = rep["input"];
  for(const char* k : {"path", "vertices", "faces", "genus", "components", "bbox_diagonal", "repairs"})
    EXPECT_TRUE(in.has(k)) << k;
  const std::size_t faces = std::size_t(in["faces"].number);
  EXPECT_GT(faces, 0u);
  EXPECT_GT(in["bbox_diagonal"].number, 0.);
  for(const char* k :
      {"compactness", "fidelity_sigma", "compactness_sigma", "energy_weighting", "hill_climbing", "slivers"})
    EXPECT_TRUE(rep["parameters"].has(k)) << k;
  const Value& lab = rep["labeling"];
  ASSERT_TRUE(lab.has("source"));
  EXPECT_EQ(lab["source"].string, extra.find("--labels") == std::string::npos ? "topological_step" : "file");
  ASSERT_TRUE(lab.has("initial"));
  for(const char* k : {"charts", "corners", "turning_points", "invalid_charts", "energy"})
    EXPECT_TRUE(lab["initial"].has(k)) << k;
  if(expect_final)
  {
    ASSERT_TRUE(lab.has("final"));
    for(const char* k : {"charts", "corners", "turning_points", "invalid_charts", "opposite_adjacencies",
                         "corner_valence_histogram", "valid", "all_monotone", "energy", "contradictory_chart_sides",
                         "charts_not_turning_as_polygons", "charts_with_handles", "charts_with_holes_on_outer_planes",
                         "coplanar_overlapping_sides"})
      EXPECT_TRUE(lab["final"].has(k)) << k;
    EXPECT_EQ(lab["final"]["opposite_adjacencies"].number, 0.);
    if(extra.find("graphcut") == std::string::npos)
    {
      ASSERT_TRUE(lab.has("hill_climbing"));
      for(const char* k : {"iterations", "stop_reason", "realizability_iterations", "unrealizable_score", "split_charts",
                            "level_split_charts"})
        EXPECT_TRUE(lab["hill_climbing"].has(k)) << k;
      EXPECT_TRUE(rep["parameters"].has("realizability_iterations"));
    }
  }
  for(const char* k : {"load", "graphcut", "total"})
    EXPECT_TRUE(rep["timing_s"].has(k)) << k;

  // labels: one per face, in 0..5; segmentation.ply carries the same labels
  const std::vector<int> labels = read_int_lines(out / "labels.txt");
  ASSERT_EQ(labels.size(), faces);
  for(int l : labels)
    ASSERT_TRUE(l >= 0 && l <= 5);
  std::set<int> used(labels.begin(), labels.end());
  if(expect_final && lab["final"]["valid"].b)
    EXPECT_EQ(used.size(), 6u) << "a valid labeling of a closed mesh uses all six labels";
  EXPECT_EQ(read_int_lines(out / "initial_labels.txt").size(), faces);

  std::ifstream ply(out / "segmentation.ply");
  std::string line;
  std::size_t nv = 0, nf = 0;
  while(std::getline(ply, line) && line != "end_header")
  {
    std::sscanf(line.c_str(), "element vertex %zu", &nv);
    std::sscanf(line.c_str(), "element face %zu", &nf);
  }
  EXPECT_EQ(nf, faces);
  EXPECT_EQ(nv, std::size_t(in["vertices"].number));
  for(std::size_t i = 0; i < nv && std::getline(ply, line); ++i) {}
  for(std::size_t i = 0; i < nf && std::getline(ply, line); ++i)
  {
    int n, a, b, c, red, green, blue, l;
    ASSERT_EQ(std::sscanf(line.c_str(), "%d %d %d %d %d %d %d %d", &n, &a, &b, &c, &red, &green, &blue, &l), 8);
    ASSERT_EQ(l, labels[i]) << "face " << i;
  }
}

} // namespace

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

TEST(PolycutCommand, PolycubeStageWritesThePolycubeAndItsMetrics)
{
  const fs::path out = temp_dir("polycube");
  check_run(default_mesh, out, "--stage polycube --quiet");
  for(const char* f : {"polycube.off", "tets.mesh", "polycube_tets.mesh"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const Value rep = read_json(out / "report.json");
  ASSERT_TRUE(rep.has("polycube"));
  for(const char* k : {"tetrahedra", "flipped_tetrahedra", "flipped_triangles", "max_planarity_deviation", "iterations",
                       "relabeled_faces", "merged_charts", "invalid_chart_polygons", "straightened_boundary_vertices",
                       "enforced_side_orders", "contradictory_chart_sides", "realizability_moves", "local_moves",
                       "unfolded_sides", "locally_relabeled_faces", "fan_relabeled_faces", "refined_edges", "collapsed_edges", "refilled_cavities", "tetrahedron_flips", "reembedded_charts", "split_edges", "split_tetrahedra", "split_facets", "labeling", "repair_realizability", "solved_again", "candidates",
                       "charts_with_handles", "chart_defects", "level_splits", "chart_flips", "misaligned_pieces",
                       "tetgen_switches", "tetgen_retries"})
    EXPECT_TRUE(rep["polycube"].has(k)) << k;
  // the labeling of the search first; the one before its chart splits and the first valid, all-monotone one only
  // when that leaves inverted elements
  const std::string kept = rep["polycube"]["labeling"].string;
  EXPECT_TRUE(kept == "search" || kept == "unsplit" || kept == "first_valid_monotone" || kept == "level_split" ||
              kept == "chart_flip" || kept == "misaligned_pieces")
    << kept;
  const Value& all_cands = rep["polycube"]["candidates"];
  ASSERT_EQ(all_cands.kind, Value::ARRAY);
  ASSERT_GE(all_cands.array.size(), 1u);
  // the retries on other tetrahedral meshes (checked below) come after the steps, and can keep the
  // labeling of any candidate: of a step's, too, when the step itself did not keep it
  std::set<std::string> kept_by_retry;
  for(const Value& t : rep["polycube"]["tetgen_retries"].array)
    if(t["kept"].b)
      kept_by_retry.insert(t["from"].string);
  const bool later_kept = !kept_by_retry.empty() || rep["polycube"]["chart_flips"]["kept"].b ||
                          rep["polycube"]["misaligned_pieces"]["kept"].b;
  // the level splits run only when every candidate before them keeps inverted elements, and give one
  // labeling to solve per round that finds a valid, all-monotone labeling (a round of the charts
  // together only after one whose labeling was kept; then, when inverted elements remain and
  // several charts are left to split, each of at most 3 alone)
  EXPECT_EQ(rep["parameters"]["level_splits"].string, "on");
  const Value& ls = rep["polycube"]["level_splits"];
  std::size_t level_labelings = 0, first_level = all_cands.array.size();
  for(std::size_t i = 0; i < all_cands.array.size(); ++i)
    if(all_cands.array[i]["labeling"].string == "level_split" && all_cands.array[i]["untangling_inner_iterations"].number == 50.)
      first_level = std::min(first_level, i);
  for(std::size_t j = 0; j < first_level; ++j)
    EXPECT_GT(all_cands.array[j]["flipped_tetrahedra"].number + all_cands.array[j]["flipped_triangles"].number, 0.);
  if(ls.has("rounds"))
  {
    ASSERT_EQ(ls["rounds"].kind, Value::ARRAY);
    ASSERT_GE(ls["rounds"].array.size(), 1u);
    EXPECT_LE(ls["rounds"].array.size(), 6u);
    std::size_t together = 0, alone = 0;
    bool last_kept = true, any_kept = false;
    std::set<double> alone_faces;
    for(const Value& round : ls["rounds"].array)
    {
      EXPECT_TRUE(round.has("charts") && round.has("from"));
      level_labelings += round.has("found") && round["found"].b ? 1u : 0u;
      if(round.has("face"))
      {
        ++alone;
        EXPECT_EQ(round["charts"].number, 1.);
        EXPECT_TRUE(alone_faces.insert(round["face"].number).second) << "each chart alone once";
      }
      else
      {
        EXPECT_EQ(alone, 0u) << "the charts together before each alone";
        EXPECT_TRUE(last_kept) << "a round of the charts together only after a kept one";
        ++together;
      }
      if(round["charts"].number > 0.)
      {
        ASSERT_TRUE(round.has("kept"));
        EXPECT_TRUE(!round["kept"].b || (round.has("found") && round["found"].b));
        any_kept = any_kept || round["kept"].b;
        if(!round.has("face"))
          last_kept = round["kept"].b;
      }
    }
    EXPECT_LE(together, 3u);
    EXPECT_LE(alone, 3u);
    // a level-split labeling is kept only by a round that says so, or by a retry of it; a kept round's
    // labeling stays unless a later step or retry keeps another
    if(kept == "level_split")
      EXPECT_TRUE(any_kept || kept_by_retry.count("level_split"));
    if(any_kept && !later_kept)
      EXPECT_EQ(kept, "level_split");
  }
  else
    EXPECT_NE(kept, "level_split");
  EXPECT_EQ(first_level < all_cands.array.size(), level_labelings > 0);
  EXPECT_EQ(rep["timing_s"].has("level_splits"), ls.has("rounds"));
  // the chart flips run after the level splits, when inverted elements remain: a section then, kept
  // only when its labeling gave the kept candidate
  EXPECT_EQ(rep["parameters"]["chart_flips"].string, "on");
  const Value& cf = rep["polycube"]["chart_flips"];
  EXPECT_EQ(rep["timing_s"].has("chart_flips"), cf.has("from"));
  if(cf.has("from"))
  {
    EXPECT_LE(cf["flipped_charts"].number, cf["misaligned_charts"].number);
    EXPECT_EQ(cf["flipped"].array.size(), std::size_t(cf["flipped_charts"].number));
    for(const Value& f : cf["flipped"].array)
      EXPECT_LT(f["alignment"].number, 0.3);
    if(kept == "chart_flip")
      EXPECT_TRUE(cf["kept"].b || kept_by_retry.count("chart_flip"));
    if(cf["kept"].b) // the misaligned pieces or a retry, later, can give the kept candidate
      EXPECT_TRUE(kept == "chart_flip" || kept == "misaligned_pieces" || !kept_by_retry.empty()) << kept;
  }
  else
    EXPECT_NE(kept, "chart_flip");
  EXPECT_EQ(rep["parameters"]["misaligned_pieces"].string, "on");
  const Value& mp = rep["polycube"]["misaligned_pieces"];
  EXPECT_EQ(rep["timing_s"].has("misaligned_pieces"), mp.has("from"));
  if(mp.has("from"))
  {
    EXPECT_LE(mp["relabeled_pieces"].number, mp["misaligned_pieces"].number);
    EXPECT_EQ(mp["relabeled"].array.size(), std::size_t(mp["relabeled_pieces"].number));
    for(const Value& f : mp["relabeled"].array)
    {
      EXPECT_LT(f["alignment"].number, -0.3);
      EXPECT_GE(f["faces"].number, 3.);
      EXPECT_LE(f["label"].number, 5.);
    }
    EXPECT_EQ(mp.has("turning_points"), mp["relabeled_pieces"].number > 0.);
    if(kept == "misaligned_pieces")
      EXPECT_TRUE(mp["kept"].b || kept_by_retry.count("misaligned_pieces"));
    if(mp["kept"].b && kept_by_retry.empty())
      EXPECT_EQ(kept, "misaligned_pieces");
  }
  else
    EXPECT_NE(kept, "misaligned_pieces");
  // the last candidate is the kept one's labeling solved with the stronger untangling (twice the
  // inner and stall iterations) when every other keeps inverted elements; the others have the
  // default untangling
  Value cands = all_cands;
  const auto inverted_of = [](const Value& c) { return c["flipped_tetrahedra"].number + c["flipped_triangles"].number; };
  const bool stronger = cands.array.back()["untangling_inner_iterations"].number != 50.;
  Value strong;
  if(stronger)
  {
    strong = cands.array.back();
    cands.array.pop_back();
    ASSERT_GE(cands.array.size(), 1u);
  }
  double fewest_ordinary = 1e300;
  std::size_t first_fewest = 0;
  for(std::size_t i = 0; i < cands.array.size(); ++i)
  {
    const Value& c = cands.array[i];
    EXPECT_EQ(c["untangling_inner_iterations"].number, 50.);
    EXPECT_EQ(c["untangling_stall_iterations"].number, 4.);
    if(inverted_of(c) < fewest_ordinary)
    {
      fewest_ordinary = inverted_of(c);
      first_fewest = i;
    }
  }
  EXPECT_EQ(rep["parameters"]["stronger_untangling"].string, "on");
  EXPECT_EQ(stronger, fewest_ordinary > 0.);
  EXPECT_EQ(rep["timing_s"].has("stronger_untangling"), stronger);
  const bool strong_kept = stronger && inverted_of(strong) < fewest_ordinary;
  EXPECT_EQ(rep["polycube"]["untangling_inner_iterations"].number, strong_kept ? 100. : 50.);
  EXPECT_EQ(rep["polycube"]["untangling_stall_iterations"].number, strong_kept ? 8. : 4.);
  if(stronger)
  {
    EXPECT_EQ(strong["untangling_inner_iterations"].number, 100.);
    EXPECT_EQ(strong["untangling_stall_iterations"].number, 8.);
    const Value& from = cands.array[first_fewest];
    EXPECT_EQ(strong["labeling"].string, from["labeling"].string);
    EXPECT_EQ(strong["compactness"].number, from["compactness"].number);
    EXPECT_EQ(strong["repair_realizability"].b, from["repair_realizability"].b);
    EXPECT_EQ(strong["solved_again"].b, from["solved_again"].b);
    EXPECT_EQ(strong["tetgen_switches"].string, from["tetgen_switches"].string);
  }
  // the retries on other tetrahedral meshes (default q1.5) run after the other steps, when every
  // candidate before them keeps inverted elements: the kept candidate's final labeling on the mesh
  // of q1.5, then those of the runners-up (at most 2, fewest inverted elements first), each while
  // inverted elements remain; before them every candidate has the mesh of q2.0 (--tetgen-switches)
  EXPECT_EQ(rep["parameters"]["tetgen_switches"].string, "q2.0");
  ASSERT_EQ(rep["parameters"]["tetgen_retries"].array.size(), 1u);
  EXPECT_EQ(rep["parameters"]["tetgen_retries"].array[0].string, "q1.5");
  const Value& tr = rep["polycube"]["tetgen_retries"];
  ASSERT_EQ(tr.kind, Value::ARRAY);
  std::size_t first_retry = cands.array.size();
  for(std::size_t i = 0; i < cands.array.size(); ++i)
    if(cands.array[i]["tetgen_switches"].string != "q2.0")
    {
      EXPECT_EQ(cands.array[i]["tetgen_switches"].string, "q1.5");
      first_retry = std::min(first_retry, i);
    }
  double inverted_before_retries = 1e300;
  for(std::size_t i = 0; i < first_retry; ++i)
    inverted_before_retries = std::min(inverted_before_retries, inverted_of(cands.array[i]));
  EXPECT_EQ(tr.array.empty(), inverted_before_retries == 0.);
  EXPECT_LE(tr.array.size(), 3u);
  EXPECT_EQ(rep["timing_s"].has("tetgen_retries"), !tr.array.empty());
  bool retry_kept = false;
  std::size_t next = first_retry; // the first candidate of each retry, in turn
  double fewest_so_far = inverted_before_retries;
  for(std::size_t k = 0; k < tr.array.size(); ++k)
  {
    const Value& t = tr.array[k];
    EXPECT_EQ(t["tetgen_switches"].string, "q1.5");
    EXPECT_EQ(t["from_tetgen_switches"].string, "q2.0");
    EXPECT_EQ(t["rank"].number, double(k));
    EXPECT_GT(t["from_inverted_elements"].number, 0.);
    if(k == 0)
      EXPECT_EQ(t["from_inverted_elements"].number, inverted_before_retries) << "the kept candidate first";
    else
      EXPECT_GE(t["from_inverted_elements"].number, tr.array[k - 1]["from_inverted_elements"].number);
    EXPECT_GT(fewest_so_far, 0.) << "a retry runs only while inverted elements remain";
    ASSERT_LT(next, cands.array.size());
    EXPECT_EQ(cands.array[next]["labeling"].string, t["from"].string);
    ASSERT_GE(t["candidates"].number, 1.);
    double fewest_here = 1e300;
    for(std::size_t i = next; i < next + std::size_t(t["candidates"].number) && i < cands.array.size(); ++i)
      fewest_here = std::min(fewest_here, inverted_of(cands.array[i]));
    EXPECT_EQ(t["kept"].b, fewest_here < fewest_so_far) << "retry " << k;
    fewest_so_far = std::min(fewest_so_far, fewest_here);
    retry_kept = retry_kept || t["kept"].b;
    next += std::size_t(t["candidates"].number);
  }
  EXPECT_EQ(next, tr.array.empty() ? first_retry : cands.array.size()) << "the retries' candidates come last";
  EXPECT_EQ(rep["polycube"]["tetgen_switches"].string,
            strong_kept ? strong["tetgen_switches"].string : std::string(retry_kept ? "q1.5" : "q2.0"));
  EXPECT_EQ(cands.array[0]["labeling"].string, "search");
  if(cands.array[0]["flipped_tetrahedra"].number + cands.array[0]["flipped_triangles"].number == 0.)
    EXPECT_EQ(cands.array.size(), 1u); // a clean first candidate is kept without trying another
  // a candidate is solved again without relabelings for realizability only when it made some and
  // kept inverted elements; the kept one (the first with the fewest inverted elements) has them.
  // Labelings at compactness 2 x 3 (the default retry) come only after every candidate at 3 kept
  // inverted elements (on this mesh they do)
  const double c0 = rep["parameters"]["compactness"].number;
  EXPECT_EQ(c0, 3.);
  double fewest = 1e300, kept_compactness = 0.;
  bool retried = false, clean_before = false;
  for(std::size_t i = 0; i < cands.array.size(); ++i)
  {
    const Value& c = cands.array[i];
    for(const char* k : {"repair_realizability", "solved_again", "relabeled_faces", "realizability_moves", "time_s", "compactness"})
      EXPECT_TRUE(c.has(k)) << k;
    const double inverted = c["flipped_tetrahedra"].number + c["flipped_triangles"].number;
    if(c["compactness"].number != c0)
    {
      EXPECT_EQ(c["compactness"].number, 2. * c0);
      EXPECT_FALSE(clean_before) << "a retry after a clean candidate";
      retried = true;
    }
    clean_before = clean_before || inverted == 0.;
    if(inverted < fewest)
    {
      fewest = inverted;
      kept_compactness = c["compactness"].number;
    }
    if(!c["repair_realizability"].b && !c["solved_again"].b) // (a labeling solved again is checked below)
    {
      ASSERT_GE(i, 1u);
      const Value& before = cands.array[i - 1];
      EXPECT_EQ(before["labeling"].string, c["labeling"].string);
      EXPECT_TRUE(before["repair_realizability"].b);
      EXPECT_GT(before["realizability_moves"].number, 0.);
      EXPECT_GT(before["flipped_tetrahedra"].number + before["flipped_triangles"].number, 0.);
      EXPECT_EQ(c["realizability_moves"].number, 0.);
    }
  }
  // the candidates of one labeling (same source and compactness): when the one of them with the
  // fewest inverted elements relabeled faces, kept inverted elements and has fewer than every
  // candidate before them, its final labeling is solved again, after them; that one's too when it
  // has fewer inverted elements, relabeled faces and keeps inverted elements
  const auto to_solve_again = [&](const Value& c) { return c["relabeled_faces"].number > 0. && inverted_of(c) > 0.; };
  for(std::size_t i = 0; i < cands.array.size(); ++i)
  {
    const Value& c = cands.array[i];
    const auto same_labeling = [&](const Value& d) {
      return d["labeling"].string == c["labeling"].string && d["compactness"].number == c["compactness"].number &&
             d["tetgen_switches"].string == c["tetgen_switches"].string;
    };
    if(i > 0 && same_labeling(cands.array[i - 1]))
      continue; // not the first of its labeling
    std::size_t end = i, best = i, again = 0;
    while(end < cands.array.size() && same_labeling(cands.array[end]))
      ++end;
    for(std::size_t j = i; j < end; ++j)
    {
      if(cands.array[j]["solved_again"].b)
        ++again;
      else
      {
        EXPECT_EQ(again, 0u) << "solved again before another candidate of its labeling";
        if(inverted_of(cands.array[j]) < inverted_of(cands.array[best]))
          best = j;
      }
    }
    double fewest_before = 1e300;
    for(std::size_t j = 0; j < i; ++j)
      fewest_before = std::min(fewest_before, inverted_of(cands.array[j]));
    EXPECT_LE(again, 2u);
    EXPECT_EQ(again > 0, to_solve_again(cands.array[best]) && inverted_of(cands.array[best]) < fewest_before) << i;
    if(again > 0)
      EXPECT_EQ(cands.array[end - again]["repair_realizability"].b, cands.array[best]["repair_realizability"].b);
    if(again == 1)
    {
      const Value& last = cands.array[end - 1];
      EXPECT_FALSE(inverted_of(last) < inverted_of(cands.array[best]) && to_solve_again(last)) << "not solved again";
    }
    if(again == 2)
    {
      const Value& first_again = cands.array[end - 2];
      EXPECT_LT(inverted_of(first_again), inverted_of(cands.array[best]));
      EXPECT_TRUE(to_solve_again(first_again));
    }
  }
  EXPECT_EQ(fewest, fewest_ordinary);
  EXPECT_EQ(rep["polycube"]["flipped_tetrahedra"].number + rep["polycube"]["flipped_triangles"].number,
            strong_kept ? inverted_of(strong) : fewest);
  EXPECT_EQ(rep["polycube"]["compactness"].number, kept_compactness);
  bool all_at_c0_inverted = true;
  for(const Value& c : cands.array)
    if(c["compactness"].number == c0 && c["flipped_tetrahedra"].number + c["flipped_triangles"].number == 0.)
      all_at_c0_inverted = false;
  EXPECT_EQ(retried, all_at_c0_inverted);
  EXPECT_EQ(rep["labeling"].has("compactness_retries"), retried);
  if(retried)
  {
    const Value& r = rep["labeling"]["compactness_retries"];
    ASSERT_EQ(r.kind, Value::ARRAY);
    ASSERT_EQ(r.array.size(), 1u);
    EXPECT_EQ(r.array[0]["compactness"].number, 2. * c0);
    EXPECT_GT(r.array[0]["iterations"].number, 0.);
    EXPECT_TRUE(rep["timing_s"].has("compactness_retries"));
  }
  EXPECT_GT(rep["polycube"]["tetrahedra"].number, 0.);
  EXPECT_LE(rep["polycube"]["max_planarity_deviation"].number, 1e-9);
  ASSERT_TRUE(rep.has("metrics"));
  for(const char* k : {"angle_distortion", "area_distortion", "stretch_efficiency", "l2_stretch", "flipped_triangles",
                       "degenerate_input_triangles", "nearly_degenerate_triangles"})
    EXPECT_TRUE(rep["metrics"].has(k)) << k;
  EXPECT_GE(rep["metrics"]["angle_distortion"].number, 1.);
  EXPECT_GE(rep["metrics"]["area_distortion"].number, 1.);
  EXPECT_TRUE(rep["timing_s"].has("tet_mesh"));
  EXPECT_TRUE(rep["timing_s"].has("deformation"));
  // TetGen ran once (for the approximate PolyCube, whose mesh the exact one reuses): its time is
  // in tet_mesh, not in approximate_deformation
  EXPECT_GT(rep["timing_s"]["tet_mesh"].number, 0.);
  // boundary optimization (§3.2.2) ran before the exact PolyCube (default on)
  EXPECT_EQ(rep["parameters"]["boundary_optimization"].string, "on");
  ASSERT_TRUE(rep.has("boundary_optimization"));
  const Value& bo = rep["boundary_optimization"];
  EXPECT_TRUE(bo["ran"].b);
  for(const char* k : {"rounds", "pairs_tried", "pairs_accepted", "pairs_rolled_back", "triplets_tried",
                       "triplets_accepted", "triplets_rolled_back", "faces_changed", "energy_before", "energy_after",
                       "alignment_before", "alignment_after", "valid", "all_monotone"})
    EXPECT_TRUE(bo.has(k)) << k;
  EXPECT_GT(bo["pairs_tried"].number, 0.);
  EXPECT_LE(bo["pairs_accepted"].number + bo["pairs_rolled_back"].number, bo["pairs_tried"].number);
  EXPECT_LE(bo["energy_after"].number, bo["energy_before"].number);
  EXPECT_LE(bo["faces_changed"].number, rep["input"]["faces"].number);
  EXPECT_TRUE(rep["timing_s"].has("approximate_deformation"));
  EXPECT_TRUE(rep["timing_s"].has("boundary_optimization"));
  // the labeling it starts from is valid and all-monotone on this mesh, and it keeps it so
  EXPECT_TRUE(bo["valid"].b);
  EXPECT_TRUE(bo["all_monotone"].b);
  // polycube.off: same vertex count and faces as the input
  std::ifstream off(out / "polycube.off");
  std::string head;
  std::size_t nv = 0, nf = 0;
  off >> head >> nv >> nf;
  EXPECT_EQ(head, "OFF");
  EXPECT_EQ(nv, std::size_t(rep["input"]["vertices"].number));
  EXPECT_EQ(nf, std::size_t(rep["input"]["faces"].number));
  // an inverted element is never written silently
  if(rep["polycube"]["flipped_tetrahedra"].number > 0 || rep["polycube"]["flipped_triangles"].number > 0)
    EXPECT_FALSE(rep["polycube"]["warnings"].array.empty());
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
  const Value& lab = rep["labeling"];
  EXPECT_EQ(lab["source"].string, "file");
  EXPECT_FALSE(lab.has("graphcut"));
  EXPECT_FALSE(lab.has("hill_climbing"));
  EXPECT_FALSE(lab.has("compactness_retries"));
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
