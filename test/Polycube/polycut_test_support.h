// Helpers of the end-to-end tests of the `polycut` command (test_polycut_command.cpp and
// test_polycut_chain.cpp): a minimal JSON reader, running the built executable, per-process
// temporary folders (removed when the process ends) and the checks common to every run.
// No CGAL header here: the translation units that include it stay cheap to compile.

#ifndef POLYCUBE_TEST_POLYCUT_TEST_SUPPORT_H
#define POLYCUBE_TEST_POLYCUT_TEST_SUPPORT_H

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


namespace polycut_test {

namespace fs = std::filesystem;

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

inline Value read_json(const fs::path& p)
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

inline Command_result run_polycut(const std::string& args)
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
inline fs::path process_temp_dir()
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

inline ::testing::Environment* const remove_process_temp_dir =
  ::testing::AddGlobalTestEnvironment(new Remove_process_temp_dir);

inline fs::path temp_dir(const std::string& name)
{
  fs::path d = process_temp_dir() / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

inline std::vector<int> read_int_lines(const fs::path& p)
{
  std::vector<int> v;
  std::ifstream is(p);
  int x;
  while(is >> x)
    v.push_back(x);
  return v;
}

inline const std::string shared_dir = POLYCUBE_SHARED_DIR;
inline const std::string default_mesh = std::string(POLYCUBE_SOURCE_DIR) + "/examples/data/elephant.off";


inline void check_run(const std::string& mesh, const fs::path& out, const std::string& extra, bool expect_final = true)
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


} // namespace polycut_test

#endif // POLYCUBE_TEST_POLYCUT_TEST_SUPPORT_H
