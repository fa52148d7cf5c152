// The end-to-end test of the chain of candidate PolyCubes of `polycut --stage polycube` on the
// embedded default mesh (whose first candidate keeps inverted elements, so that every step runs):
// the report's candidates, level splits, chart flips, misaligned pieces, TetGen and compactness
// retries and the stronger untangling against their contracts (the axis stretches, which come
// after them, are off here: their own test, on a shared mesh, follows). Its own executable: the chain takes
// 13-16 minutes on 2 cores, so it gets a longer timeout and starts first (test/Polycube/CMakeLists.txt).
// No CGAL header here: this translation unit stays cheap to compile.

#include "polycut_test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <set>
#include <string>
#include <vector>

using namespace polycut_test;

TEST(PolycutCommand, PolycubeStageWritesThePolycubeAndItsMetrics)
{
  const fs::path out = temp_dir("polycube");
  check_run(default_mesh, out, "--stage polycube --quiet --axis-stretches none");
  for(const char* f : {"polycube.off", "tets.mesh", "polycube_tets.mesh"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const Value rep = read_json(out / "report.json");
  ASSERT_TRUE(rep.has("polycube"));
  EXPECT_TRUE(rep["parameters"]["axis_stretches"].array.empty());
  EXPECT_FALSE(rep["labeling"].has("axis_stretches"));
  EXPECT_FALSE(rep["timing_s"].has("axis_stretches"));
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


namespace {

// the points and faces of an OFF file of triangles (as polycube.off)
void read_off(const fs::path& p, std::vector<std::array<double, 3> >& points, std::vector<std::array<std::size_t, 3> >& faces)
{
  std::ifstream is(p);
  std::string head;
  std::size_t nv = 0, nf = 0, ne = 0;
  is >> head >> nv >> nf >> ne;
  ASSERT_EQ(head, "OFF");
  points.resize(nv);
  for(std::array<double, 3>& q : points)
    is >> q[0] >> q[1] >> q[2];
  faces.resize(nf);
  for(std::array<std::size_t, 3>& f : faces)
  {
    std::size_t k = 0;
    is >> k >> f[0] >> f[1] >> f[2];
    ASSERT_EQ(k, 3u);
  }
  ASSERT_TRUE(bool(is));
}

// the points and tetrahedra of a Medit file (as polycube_tets.mesh), 0-based
void read_medit(const fs::path& p, std::vector<std::array<double, 3> >& points, std::vector<std::array<std::size_t, 4> >& tets)
{
  std::ifstream is(p);
  std::string word;
  while(is >> word)
  {
    std::size_t n = 0, ref = 0;
    if(word == "Vertices")
    {
      is >> n;
      points.resize(n);
      for(std::array<double, 3>& q : points)
        is >> q[0] >> q[1] >> q[2] >> ref;
    }
    else if(word == "Tetrahedra")
    {
      is >> n;
      tets.resize(n);
      for(std::array<std::size_t, 4>& t : tets)
      {
        is >> t[0] >> t[1] >> t[2] >> t[3] >> ref;
        for(std::size_t& v : t)
          --v;
      }
    }
  }
}


// independently of the library: every face of out/polycube.off lies in a plane of its label's axis
// and faces along its label; every tetrahedron of out/polycube_tets.mesh is positive
void expect_exact_polycube_without_inverted_elements(const fs::path& out, const Value& rep)
{
  std::vector<std::array<double, 3> > points, tet_points;
  std::vector<std::array<std::size_t, 3> > faces;
  std::vector<std::array<std::size_t, 4> > tets;
  read_off(out / "polycube.off", points, faces);
  read_medit(out / "polycube_tets.mesh", tet_points, tets);
  const std::vector<int> labels = read_int_lines(out / "labels.txt");
  ASSERT_EQ(labels.size(), faces.size());
  const double diag = rep["input"]["bbox_diagonal"].number;
  std::size_t off_plane = 0, against = 0, negative = 0;
  for(std::size_t f = 0; f < faces.size(); ++f)
  {
    const std::size_t axis = std::size_t(labels[f]) / 2;
    const double sign = labels[f] % 2 == 0 ? 1. : -1.;
    const std::array<double, 3>&a = points[faces[f][0]], &b = points[faces[f][1]], &c = points[faces[f][2]];
    if(std::abs(a[axis] - b[axis]) > 1e-9 * diag || std::abs(a[axis] - c[axis]) > 1e-9 * diag)
      ++off_plane;
    const std::size_t i = (axis + 1) % 3, j = (axis + 2) % 3;
    if(sign * ((b[i] - a[i]) * (c[j] - a[j]) - (b[j] - a[j]) * (c[i] - a[i])) <= 0.)
      ++against;
  }
  for(const std::array<std::size_t, 4>& t : tets)
  {
    const std::array<double, 3>&a = tet_points[t[0]], &b = tet_points[t[1]], &c = tet_points[t[2]], &d = tet_points[t[3]];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]},
                 w[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
    if(u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) + u[2] * (v[0] * w[1] - v[1] * w[0]) <= 0.)
      ++negative;
  }
  EXPECT_EQ(tets.size(), std::size_t(rep["polycube"]["tetrahedra"].number));
  EXPECT_EQ(off_plane, 0u);
  EXPECT_EQ(against, 0u);
  EXPECT_EQ(negative, 0u);
}

} // namespace

// in_volume_twist: a box with a straight tunnel along x and a second one winding once around it.
// Its labelings by the normals give the winding tunnel only Y and Z charts, a straight tube in the
// PolyCube, which no map of the volume can realize (the second tunnel cannot unwind around the
// first): every candidate keeps inverted elements. Compressing x by 0.6 labels the winding
// tunnel's steps along x (bench/RESULTS.md, thirty-third session); that labeling, solved on the
// input, gives an exact PolyCube without inverted elements. The other steps are off to keep the test short.
TEST(PolycutCommand, AxisStretchesLabelTheStepsOfAWindingTunnel)
{
  const std::string mesh = shared_dir + "/data/meshes/in_volume_twist_remeshed.off";
  if(!fs::exists(mesh))
    GTEST_SKIP() << mesh << " is absent (the shared data folder is not next to the project)";
  const fs::path out = temp_dir("axis_stretches");
  check_run(mesh, out,
            "--stage polycube --quiet --compactness-retries none --level-splits off --chart-flips off "
            "--misaligned-pieces off --tetgen-retries none --stronger-untangling off --untangling-time-limit 100000");
  const Value rep = read_json(out / "report.json");
  ASSERT_EQ(rep["parameters"]["axis_stretches"].array.size(), 2u); // the default 0.6,0.8
  EXPECT_EQ(rep["parameters"]["axis_stretches"].array[0].number, 0.6);
  EXPECT_EQ(rep["parameters"]["axis_stretches"].array[1].number, 0.8);
  const auto inverted_of = [](const Value& c) { return c["flipped_tetrahedra"].number + c["flipped_triangles"].number; };
  const Value& cands = rep["polycube"]["candidates"];
  ASSERT_GE(cands.array.size(), 2u);
  // the labelings of the search first, all with inverted elements; then the one of x compressed
  std::size_t first_stretch = cands.array.size();
  for(std::size_t i = 0; i < cands.array.size(); ++i)
  {
    const std::string& source = cands.array[i]["labeling"].string;
    if(source.rfind("axis_stretch_", 0) == 0)
      first_stretch = std::min(first_stretch, i);
    else
    {
      EXPECT_LT(i, first_stretch) << "the axis stretches come last";
      EXPECT_TRUE(source == "search" || source == "unsplit" || source == "first_valid_monotone") << source;
      EXPECT_GT(inverted_of(cands.array[i]), 0.) << "candidate " << i << " (" << source << ")";
    }
  }
  ASSERT_LT(first_stretch, cands.array.size());
  EXPECT_EQ(cands.array[first_stretch]["labeling"].string, "axis_stretch_x");
  EXPECT_EQ(cands.array[first_stretch]["compactness"].number, 3.);
  const Value& st = rep["labeling"]["axis_stretches"];
  ASSERT_EQ(st.array.size(), 1u) << "x by 0.6 gives a clean PolyCube: y, z and 0.8 are not tried";
  EXPECT_EQ(st.array[0]["axis"].string, "x");
  EXPECT_EQ(st.array[0]["factor"].number, 0.6);
  EXPECT_TRUE(st.array[0]["valid_and_all_monotone"].b);
  EXPECT_GT(st.array[0]["iterations"].number, 0.);
  EXPECT_TRUE(rep["timing_s"].has("axis_stretches"));
  // the kept PolyCube: the stretched labeling's, clean
  const Value& pc = rep["polycube"];
  EXPECT_EQ(pc["labeling"].string, "axis_stretch_x");
  EXPECT_EQ(pc["flipped_tetrahedra"].number, 0.);
  EXPECT_EQ(pc["flipped_triangles"].number, 0.);
  EXPECT_EQ(pc["invalid_chart_polygons"].number, 0.);
  EXPECT_TRUE(pc["warnings"].array.empty());
  EXPECT_TRUE(rep["labeling"]["final"]["valid"].b);
  EXPECT_TRUE(rep["labeling"]["final"]["all_monotone"].b);
  expect_exact_polycube_without_inverted_elements(out, rep);
}

// lion_recon: its labelings by the normals keep inverted elements in every candidate of the chain
// (10 / 17 at best, bench/RESULTS.md). With y scaled by 0.8 the topological step gives a labeling
// whose exact PolyCube, solved on the input itself (as the axis stretches do, here given back with
// --labels to keep the test short), has no inverted element once its final labeling is solved
// again (bench/RESULTS.md, thirty-fourth session).
TEST(PolycutCommand, LionReconLabeledWithYScaledByPointEightIsClean)
{
  const std::string mesh = shared_dir + "/data/meshes/lion_recon.off";
  if(!fs::exists(mesh))
    GTEST_SKIP() << mesh << " is absent (the shared data folder is not next to the project)";
  std::vector<std::array<double, 3> > points;
  std::vector<std::array<std::size_t, 3> > faces;
  read_off(mesh, points, faces);
  const fs::path scaled = temp_dir("lion_y08") / "lion_recon_y08.off";
  {
    std::ofstream os(scaled);
    os.precision(17);
    os << "OFF\n" << points.size() << ' ' << faces.size() << " 0\n";
    for(const std::array<double, 3>& q : points)
      os << q[0] << ' ' << q[1] * 0.8 << ' ' << q[2] << '\n';
    for(const std::array<std::size_t, 3>& f : faces)
      os << "3 " << f[0] << ' ' << f[1] << ' ' << f[2] << '\n';
    ASSERT_TRUE(bool(os));
  }
  // the labeling of the scaled copy, in its own axes (as the axis stretches label it)
  const fs::path lab = temp_dir("lion_y08_label");
  check_run(scaled.string(), lab, "--stage label --quiet --orientation input");
  const Value lrep = read_json(lab / "report.json");
  ASSERT_TRUE(lrep["labeling"]["final"]["valid"].b);
  ASSERT_TRUE(lrep["labeling"]["final"]["all_monotone"].b);
  EXPECT_EQ(lrep["labeling"]["final"]["contradictory_chart_sides"].number, 0.);
  // solved on the input
  const fs::path out = temp_dir("lion_y08_polycube");
  const Command_result r = run_polycut("\"" + mesh + "\" -o \"" + out.string() + "\" --stage polycube --quiet --labels \"" +
                                       (lab / "labels.txt").string() +
                                       "\" --tetgen-retries none --stronger-untangling off --untangling-time-limit 100000");
  ASSERT_EQ(r.status, 0) << r.output;
  const Value rep = read_json(out / "report.json");
  const Value& pc = rep["polycube"];
  EXPECT_EQ(pc["labeling"].string, "given");
  EXPECT_TRUE(pc["solved_again"].b);
  EXPECT_EQ(pc["flipped_tetrahedra"].number, 0.);
  EXPECT_EQ(pc["flipped_triangles"].number, 0.);
  EXPECT_EQ(pc["invalid_chart_polygons"].number, 0.);
  for(const Value& w : pc["warnings"].array) // the untangling's work limit and the relabeled faces may be reported
    EXPECT_EQ(w.string.find("inverted"), std::string::npos) << w.string;
  expect_exact_polycube_without_inverted_elements(out, rep);
}
