// Tests of the §3.1 initial labeling (Labeling_energy, label_faces) and of the §3.2 hill climbing.

#include "test_shapes.h"

#include <CGAL/Polycube/IO/labels.h>
#include <CGAL/Polycube/Labeling_energy.h>
#include <CGAL/Polycube/Segmentation.h>
#include <CGAL/Polycube/chart_validity.h>
#include <CGAL/Polycube/hill_climbing.h>
#include <CGAL/Polycube/label_faces.h>
#include <CGAL/Polycube/read_input_mesh.h>
#include <CGAL/Polycube/turning_points.h>
#include <CGAL/Polycube/internal/realizability_repair.h>

#include <CGAL/Polygon_mesh_processing/compute_normal.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/global_control.h>
#endif

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <vector>

namespace PC = CGAL::Polycube;
using Polycube_test::Mesh;

namespace {

std::vector<std::size_t> run_label_faces(const Mesh& m, double c, PC::Initial_labeling_result* out = nullptr,
                                         std::size_t rounds = 3)
{
  auto lm = const_cast<Mesh&>(m).add_property_map<Mesh::Face_index, std::size_t>("f:test_label", 0).first;
  PC::Initial_labeling_result r =
    PC::label_faces(m, lm, PC::parameters::max_corner_split_rounds(rounds, PC::parameters::compactness(c)));
  std::vector<std::size_t> labels(m.number_of_faces());
  for(Mesh::Face_index f : faces(m))
    labels[std::size_t(f)] = lm[f];
  const_cast<Mesh&>(m).remove_property_map(lm);
  if(out)
    *out = r;
  return labels;
}

// independent check of the hard constraint: faces sharing a vertex never carry opposite labels
std::size_t opposite_pairs_by_vertex(const Mesh& m, const std::vector<std::size_t>& labels)
{
  std::size_t n = 0;
  for(Mesh::Vertex_index v : vertices(m))
  {
    std::vector<std::size_t> ring;
    for(Mesh::Face_index f : CGAL::faces_around_target(m.halfedge(v), m))
      ring.push_back(labels[std::size_t(f)]);
    for(std::size_t i = 0; i < ring.size(); ++i)
      for(std::size_t j = i + 1; j < ring.size(); ++j)
        if((ring[i] ^ ring[j]) == 1)
          ++n;
  }
  return n;
}

// Eq. 1 evaluated straight from the mesh, with the paper's formulas (an independent code path);
// reference_faces > 0: the scale-free weights (means of a uniform mesh of that many faces)
double direct_energy(const Mesh& m, const std::vector<std::size_t>& labels, double c, bool area_length,
                     double reference_faces = 0.)
{
  double total_area = 0., total_length = 0.;
  for(Mesh::Face_index f : faces(m))
    total_area += CGAL::to_double(CGAL::Polygon_mesh_processing::face_area(f, m));
  for(Mesh::Edge_index e : edges(m))
    total_length += std::sqrt(CGAL::to_double(CGAL::squared_distance(m.point(m.source(m.halfedge(e))),
                                                                       m.point(m.target(m.halfedge(e))))));
  const double mean_area = reference_faces > 0. ? total_area / reference_faces : total_area / double(m.number_of_faces());
  const double mean_length = reference_faces > 0. ? std::sqrt(4. / std::sqrt(3.) * total_area / reference_faces)
                                                  : total_length / double(m.number_of_edges());
  double E = 0.;
  for(Mesh::Face_index f : faces(m))
  {
    const auto n = CGAL::Polygon_mesh_processing::compute_face_normal(f, m);
    const std::size_t l = labels[std::size_t(f)];
    const double d = (l % 2 == 0 ? 1. : -1.) * n[int(l / 2)];
    const double w = area_length ? CGAL::to_double(CGAL::Polygon_mesh_processing::face_area(f, m)) / mean_area : 1.;
    E += w * (1. - std::exp(-0.5 * std::pow((d - 1.) / 0.2, 2)));
  }
  for(Mesh::Edge_index e : edges(m))
  {
    const auto h = m.halfedge(e);
    const Mesh::Face_index p = m.face(h), q = m.face(m.opposite(h));
    if(labels[std::size_t(p)] == labels[std::size_t(q)])
      continue;
    const double dot = CGAL::Polygon_mesh_processing::compute_face_normal(p, m) *
                       CGAL::Polygon_mesh_processing::compute_face_normal(q, m);
    const double len = std::sqrt(CGAL::to_double(CGAL::squared_distance(m.point(m.source(h)), m.point(m.target(h)))));
    const double w = area_length ? len / mean_length : 1.;
    E += c * w * std::exp(-0.5 * std::pow((dot - 1.) / 0.25, 2));
  }
  return E;
}

struct Analysis
{
  std::size_t charts, corners, turning_points;
  bool valid, monotone;
};

Analysis analyse(const Mesh& m, const std::vector<std::size_t>& labels)
{
  PC::Segmentation<Mesh> seg(m);
  seg.update(labels);
  const PC::Monotonicity_analysis mono = PC::compute_turning_points(seg);
  return Analysis{seg.number_of_charts(), seg.number_of_corners(), mono.number_of_turning_points(), seg.is_valid(),
                  mono.all_monotone()};
}

} // namespace

// ---------------------------------------------------------------------------------------------
// §3.1

TEST(LabelFaces, AxisAlignedPolycubesGetTheirNormalLabeling)
{
  struct Case { const char* name; Mesh mesh; std::size_t charts, corners; };
  std::vector<Case> cases;
  cases.push_back({"cube", Polycube_test::make_subdivided_cube(6), 6, 8});
  cases.push_back({"L-shape", Polycube_test::make_l_shape(4), 8, 12});
  cases.push_back({"stepped", Polycube_test::make_stepped(3, 4), 10, 16});
  cases.push_back({"box with hole", Polycube_test::make_box_with_hole(4), 10, 16});
  for(const Case& c : cases)
  {
    SCOPED_TRACE(c.name);
    const std::vector<std::size_t> labels = run_label_faces(c.mesh, 3.);
    EXPECT_EQ(labels, Polycube_test::normal_labeling(c.mesh));
    const Analysis a = analyse(c.mesh, labels);
    EXPECT_EQ(a.charts, c.charts);
    EXPECT_EQ(a.corners, c.corners);
    EXPECT_EQ(a.turning_points, 0u);
    EXPECT_TRUE(a.valid);
  }
}

TEST(LabelFaces, SphereAndRotatedBoxGiveSixValidCharts)
{
  for(int k = 0; k < 2; ++k)
  {
    const Mesh m = k == 0 ? Polycube_test::make_sphere(12) : Polycube_test::make_rotated_box(8., 6);
    SCOPED_TRACE(k == 0 ? "sphere" : "rotated box");
    const std::vector<std::size_t> labels = run_label_faces(m, 3.);
    const Analysis a = analyse(m, labels);
    EXPECT_EQ(a.charts, 6u);
    EXPECT_EQ(a.corners, 8u);
    EXPECT_TRUE(a.valid);
    EXPECT_TRUE(a.monotone);
  }
}

TEST(LabelFaces, EnergyMatchesDirectEvaluationForBothWeightings)
{
  const Mesh m = Polycube_test::make_sphere(10);
  for(bool area_length : {false, true})
  {
    const PC::Energy_weighting w = area_length ? PC::Energy_weighting::AREA_LENGTH : PC::Energy_weighting::NONE;
    const PC::Labeling_energy E(m, PC::parameters::energy_weighting(w, PC::parameters::compactness(2.5)));
    // a few labelings: the normal one and perturbed ones
    std::vector<std::size_t> labels = Polycube_test::normal_labeling(m);
    EXPECT_NEAR(E.evaluate(labels), direct_energy(m, labels, 2.5, area_length), 1e-9 * E.evaluate(labels));
    for(std::size_t f = 0; f < labels.size(); f += 7)
      labels[f] = (labels[f] + 2) % 6;
    const double e = E.evaluate(labels);
    if(opposite_pairs_by_vertex(m, labels) == 0)
      EXPECT_NEAR(e, direct_energy(m, labels, 2.5, area_length), 1e-9 * e);
    else
      EXPECT_EQ(e, std::numeric_limits<double>::infinity());
  }
}

TEST(LabelFaces, ScaleFreeEnergyMatchesDirectEvaluationAndIgnoresResolution)
{
  const Mesh coarse = Polycube_test::make_sphere(10), fine = Polycube_test::make_sphere(20);
  double energies[2];
  int k = 0;
  for(const Mesh* m : {&coarse, &fine})
  {
    const PC::Labeling_energy E(*m, PC::parameters::energy_weighting(PC::Energy_weighting::SCALE_FREE,
                                                                     PC::parameters::compactness(3.)));
    const std::vector<std::size_t> labels = Polycube_test::normal_labeling(*m);
    const double e = E.evaluate(labels);
    EXPECT_NEAR(e, direct_energy(*m, labels, 3., true, PC::SCALE_FREE_REFERENCE_FACES), 1e-9 * e);
    energies[k++] = e;
  }
  // four times the faces, same shape and same labeling: the same energy up to discretization
  EXPECT_NEAR(energies[1], energies[0], 0.05 * energies[0]);
  // while AREA_LENGTH grows with the resolution
  const PC::Labeling_energy Ec(coarse, PC::parameters::compactness(3.)), Ef(fine, PC::parameters::compactness(3.));
  EXPECT_GT(Ef.evaluate(Polycube_test::normal_labeling(fine)), 2. * Ec.evaluate(Polycube_test::normal_labeling(coarse)));
}

TEST(LabelFaces, GraphCutIsFeasibleAndSingleFaceLocallyOptimal)
{
  const std::string bunny = std::string(POLYCUBE_SHARED_DIR) + "/data/meshes/bunny.off";
  std::vector<Mesh> meshes;
  meshes.push_back(Polycube_test::make_sphere(14));
  meshes.push_back(Polycube_test::make_rotated_box(20., 8));
  if(std::filesystem::exists(bunny))
  {
    Mesh m;
    PC::Input_report rep;
    PC::read_input_mesh(bunny, m, rep);
    meshes.push_back(m);
  }
  else
    std::cout << "[ SKIPPED  ] bunny part: " << bunny << " is absent\n";
  for(const Mesh& m : meshes)
  {
    PC::Initial_labeling_result r;
    const std::vector<std::size_t> labels = run_label_faces(m, 3., &r, 0); // pure graph cut
    EXPECT_EQ(labels, r.graphcut_labels);
    EXPECT_EQ(opposite_pairs_by_vertex(m, labels), 0u);
    const PC::Labeling_energy E(m, PC::parameters::compactness(3.));
    const double e = E.evaluate(labels);
    EXPECT_NEAR(e, direct_energy(m, labels, 3., true), 1e-9 * e); // AREA_LENGTH, the default
    EXPECT_NEAR(e, r.graphcut_energy, 1e-9 * e);
    // no single-face change that keeps feasibility lowers the energy (an expansion local optimum
    // contains every single-face move); local energy differences, checked against a full
    // evaluation on a sample
    std::vector<std::vector<std::pair<std::size_t, double> > > edge_nb(labels.size());
    std::vector<std::vector<std::size_t> > vertex_nb(labels.size());
    for(const auto& ep : E.edge_pairs())
    {
      edge_nb[ep.p].emplace_back(ep.q, ep.compactness);
      edge_nb[ep.q].emplace_back(ep.p, ep.compactness);
    }
    for(const auto& vp : E.vertex_pairs())
    {
      vertex_nb[vp.first].push_back(vp.second);
      vertex_nb[vp.second].push_back(vp.first);
    }
    std::vector<std::size_t> trial = labels;
    std::size_t improving = 0, checked = 0;
    for(std::size_t f = 0; f < labels.size(); ++f)
      for(std::size_t l = 0; l < 6; ++l)
      {
        if(l == labels[f])
          continue;
        bool feasible = true;
        double delta = E.fidelity(f, l) - E.fidelity(f, labels[f]);
        for(const auto& n : edge_nb[f])
        {
          feasible = feasible && (labels[n.first] ^ l) != 1;
          delta += (labels[n.first] != l ? n.second : 0.) - (labels[n.first] != labels[f] ? n.second : 0.);
        }
        for(std::size_t g : vertex_nb[f])
          feasible = feasible && (labels[g] ^ l) != 1;
        if(feasible && delta < -1e-9 * e)
          ++improving;
        if(f % 997 == 0) // the local difference is the global one
        {
          trial[f] = l;
          const double e2 = E.evaluate(trial);
          if(feasible)
            EXPECT_NEAR(e2 - e, delta, 1e-9 * e);
          else
            EXPECT_EQ(e2, std::numeric_limits<double>::infinity());
          trial[f] = labels[f];
          ++checked;
        }
      }
    EXPECT_GT(checked, 0u);
    EXPECT_EQ(improving, 0u);
  }
}

TEST(LabelFaces, CornerSplittingRemovesHighValenceCorners)
{
  // A sphere with a compactness so low that the cut is noisy: corners of valence > 3 appear.
  const Mesh m = Polycube_test::make_sphere(16);
  PC::Initial_labeling_result r;
  const std::vector<std::size_t> labels = run_label_faces(m, 0.05, &r, 5);
  PC::Segmentation<Mesh> seg(m);
  seg.update(r.graphcut_labels);
  std::size_t before = 0;
  for(std::size_t v : seg.corners())
    before += seg.vertex_valence(v) > 3 ? 1 : 0;
  seg.update(labels);
  std::size_t after = 0;
  for(std::size_t v : seg.corners())
    after += seg.vertex_valence(v) > 3 ? 1 : 0;
  EXPECT_EQ(after, r.remaining_high_valence_corners);
  if(before > 0)
  {
    EXPECT_GT(r.split_corners, 0u);
    EXPECT_LT(after, before);
  }
  EXPECT_EQ(opposite_pairs_by_vertex(m, labels), 0u);
}

TEST(LabelFaces, CompactnessReducesCharts)
{
  // the embedded default mesh (CGAL's elephant): a real shape, shipped with the project
  Mesh m;
  PC::Input_report rep;
  PC::read_input_mesh(std::string(POLYCUBE_SOURCE_DIR) + "/examples/data/elephant.off", m, rep);
  std::size_t previous = std::numeric_limits<std::size_t>::max();
  for(double c : {0.5, 2., 6.})
  {
    const std::size_t charts = analyse(m, run_label_faces(m, c, nullptr, 0)).charts;
    EXPECT_LT(charts, previous) << "c = " << c;
    previous = charts;
  }
  const Mesh sphere = Polycube_test::make_sphere(16);
  EXPECT_EQ(analyse(sphere, run_label_faces(sphere, 5., nullptr, 0)).charts, 6u);
}

TEST(LabelsFile, RoundTrip)
{
  const Mesh m = Polycube_test::make_l_shape(3);
  const std::vector<std::size_t> labels = Polycube_test::normal_labeling(m);
  const std::string file = (std::filesystem::temp_directory_path() / "polycube_labels_roundtrip.txt").string();
  ASSERT_TRUE(PC::IO::write_labels(file, labels));
  std::vector<std::size_t> back;
  std::string error;
  ASSERT_TRUE(PC::IO::read_labels(file, back, error, labels.size())) << error;
  EXPECT_EQ(back, labels);
  EXPECT_FALSE(PC::IO::read_labels(file, back, error, labels.size() + 1));
  EXPECT_NE(error.find("has " + std::to_string(labels.size()) + " labels, the mesh has " +
                       std::to_string(labels.size() + 1) + " faces"),
            std::string::npos)
    << error;
  EXPECT_FALSE(PC::IO::read_labels(file, back, error, labels.size() - 1));
  EXPECT_NE(error.find("has more than " + std::to_string(labels.size() - 1) + " labels, the mesh has " +
                       std::to_string(labels.size() - 1) + " faces"),
            std::string::npos)
    << error;
  {
    std::ofstream os(file);
    os << "0 1 7\n";
  }
  EXPECT_FALSE(PC::IO::read_labels(file, back, error));
  EXPECT_NE(error.find("'7'"), std::string::npos);
  std::filesystem::remove(file);
}

// ---------------------------------------------------------------------------------------------
// §3.2

namespace {

PC::Hill_climbing_result climb(const Mesh& m, std::vector<std::size_t>& labels, PC::Hill_climbing_mode mode,
                               double c = 3.)
{
  const PC::Labeling_energy E(m, PC::parameters::compactness(c));
  return PC::hill_climb(m, E, labels,
                        PC::parameters::hill_climbing_mode(mode, PC::parameters::max_hill_climbing_iterations(std::size_t(400))));
}

} // namespace

TEST(HillClimbing, ValidMonotoneStartIsKept)
{
  const Mesh m = Polycube_test::make_stepped(3, 3);
  std::vector<std::size_t> labels = Polycube_test::normal_labeling(m);
  const std::vector<std::size_t> start = labels;
  const PC::Hill_climbing_result r = climb(m, labels, PC::Hill_climbing_mode::FAST);
  EXPECT_EQ(labels, start);
  EXPECT_EQ(r.iterations, 0u);
  EXPECT_TRUE(r.valid);
  EXPECT_TRUE(r.all_monotone);
}

TEST(HillClimbing, ZigZagBoundaryIsStraightened)
{
  // A cube whose +Z/+X boundary is made non-monotone by hand: a zig-zag band of +X faces
  // climbing onto the top.
  const Mesh m = Polycube_test::make_subdivided_cube(12);
  std::vector<std::size_t> labels = Polycube_test::normal_labeling(m);
  for(Mesh::Face_index f : faces(m))
  {
    const auto c = Polycube_test::face_centroid(m, f);
    if(labels[std::size_t(f)] == PC::POSITIVE_Z && c.x() > 0.8 && c.y() > 0.3 && c.y() < 0.6)
      labels[std::size_t(f)] = PC::POSITIVE_X;
  }
  const Analysis before = analyse(m, labels);
  ASSERT_FALSE(before.monotone);
  ASSERT_GT(before.turning_points, 0u);
  for(PC::Hill_climbing_mode mode : {PC::Hill_climbing_mode::FAST, PC::Hill_climbing_mode::RESTARTABLE})
  {
    std::vector<std::size_t> l = labels;
    const PC::Hill_climbing_result r = climb(m, l, mode);
    const Analysis after = analyse(m, l);
    EXPECT_TRUE(r.valid);
    EXPECT_TRUE(r.all_monotone);
    EXPECT_TRUE(after.valid); // checked again by an independent analysis
    EXPECT_TRUE(after.monotone);
    EXPECT_EQ(after.charts, 6u);
    EXPECT_EQ(opposite_pairs_by_vertex(m, l), 0u);
    EXPECT_FALSE(r.cap_reached);
  }
}

TEST(HillClimbing, NoneModeOnlyAnalyses)
{
  const Mesh m = Polycube_test::make_sphere(10);
  std::vector<std::size_t> labels = run_label_faces(m, 0.3, nullptr, 0);
  const std::vector<std::size_t> start = labels;
  const PC::Hill_climbing_result r = climb(m, labels, PC::Hill_climbing_mode::NONE, 0.3);
  EXPECT_EQ(labels, start);
  EXPECT_EQ(r.iterations, 0u);
  EXPECT_EQ(r.valid, analyse(m, labels).valid);
}

TEST(HillClimbing, DeterministicWhateverTheThreads)
{
  // the embedded elephant needs dozens of iterations with all six branches
  Mesh m;
  PC::Input_report rep;
  PC::read_input_mesh(std::string(POLYCUBE_SOURCE_DIR) + "/examples/data/elephant.off", m, rep);
  std::vector<std::size_t> a = run_label_faces(m, 3.);
  std::vector<std::size_t> b = a;
  const PC::Hill_climbing_result ra = climb(m, a, PC::Hill_climbing_mode::FAST);
  EXPECT_GT(ra.iterations, 5u);
  PC::Hill_climbing_result rb;
  {
#ifdef CGAL_LINKED_WITH_TBB
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
#endif
    rb = climb(m, b, PC::Hill_climbing_mode::FAST);
  }
  EXPECT_EQ(a, b);
  EXPECT_EQ(ra.iterations, rb.iterations);
  EXPECT_EQ(ra.frozen_charts, rb.frozen_charts);
}

TEST(HillClimbing, MissingLabelsAreGrownBack)
{
  // a start with two labels only (as the §3.1 graph cut gives on bunny at c = 17): -Y on a cap,
  // -Z elsewhere; the four missing labels must come back for the labeling to become valid
  const Mesh m = Polycube_test::make_sphere(10);
  std::vector<std::size_t> labels(m.number_of_faces(), PC::NEGATIVE_Z);
  for(Mesh::Face_index f : faces(m))
    if(Polycube_test::face_centroid(m, f).y() < -0.5)
      labels[std::size_t(f)] = PC::NEGATIVE_Y;
  ASSERT_EQ(opposite_pairs_by_vertex(m, labels), 0u);
  const PC::Hill_climbing_result r = climb(m, labels, PC::Hill_climbing_mode::FAST);
  // the search restarted from the §3.1 labeling at a lower compactness
  EXPECT_GT(r.start_compactness, 0.);
  EXPECT_LT(r.start_compactness, 3.);
  const std::set<std::size_t> used(labels.begin(), labels.end());
  EXPECT_EQ(used.size(), 6u);
  const Analysis a = analyse(m, labels);
  EXPECT_TRUE(r.valid) << r.stop_reason;
  EXPECT_TRUE(r.all_monotone) << r.stop_reason;
  EXPECT_TRUE(a.valid);
  EXPECT_TRUE(a.monotone);
  EXPECT_EQ(opposite_pairs_by_vertex(m, labels), 0u);
}

// The acceptance check of the topological step on small real meshes (the benchmark runs all).
TEST(HillClimbing, RealMeshesEndValidAndMonotone)
{
  for(const char* name : {"fandisk.off", "kitten.off", "cuboid_torus_with_step_remeshed.off"})
  {
    const std::string path = std::string(POLYCUBE_SHARED_DIR) + "/data/meshes/" + name;
    if(!std::filesystem::exists(path))
      GTEST_SKIP() << path << " is absent (the shared data folder is not next to the project)";
    SCOPED_TRACE(name);
    Mesh m;
    PC::Input_report rep;
    PC::read_input_mesh(path, m, rep);
    std::vector<std::size_t> labels = run_label_faces(m, 3.);
    const PC::Labeling_energy E(m, PC::parameters::compactness(3.));
    const PC::Hill_climbing_result r = PC::hill_climb(m, E, labels);
    const Analysis a = analyse(m, labels);
    EXPECT_TRUE(r.valid) << r.stop_reason;
    EXPECT_TRUE(r.all_monotone) << r.stop_reason;
    EXPECT_TRUE(a.valid);
    EXPECT_TRUE(a.monotone);
    EXPECT_EQ(opposite_pairs_by_vertex(m, labels), 0u);
    EXPECT_NEAR(r.energy, E.evaluate(labels), 1e-9 * r.energy);
  }
}

// Slivers (a few faces, valid by the rules) are absorbed by their neighbours: on the wrench, the
// search that absorbs them ends with fewer slivers and fewer corners than the one that does not.
TEST(HillClimbing, SliversAreAbsorbed)
{
  const std::string path = std::string(POLYCUBE_SHARED_DIR) + "/data/meshes/wrench.off";
  if(!std::filesystem::exists(path))
    GTEST_SKIP() << path << " is absent (the shared data folder is not next to the project)";
  Mesh m;
  PC::Input_report rep;
  PC::read_input_mesh(path, m, rep);
  const std::vector<std::size_t> start = run_label_faces(m, 3.);
  const PC::Labeling_energy E(m, PC::parameters::compactness(3.));
  const std::size_t sliver_faces = std::max<std::size_t>(10, num_faces(m) / 2000);
  PC::Segmentation<Mesh> seg(m);
  double total_area = 0.;
  for(std::size_t f = 0; f < seg.number_of_faces(); ++f)
    total_area += seg.face_area(f);
  auto slivers = [&](const std::vector<std::size_t>& labels) {
    seg.update(labels);
    std::size_t n = 0;
    for(std::size_t c = 0; c < seg.number_of_charts(); ++c)
      n += seg.chart_faces(c).size() <= sliver_faces && seg.chart_area(c) < 0.0005 * total_area ? 1 : 0;
    return n;
  };
  std::vector<std::size_t> kept = start, absorbed = start;
  const PC::Hill_climbing_result rk = PC::hill_climb(m, E, kept, PC::parameters::absorb_sliver_charts(false));
  const PC::Hill_climbing_result ra = PC::hill_climb(m, E, absorbed);
  ASSERT_TRUE(rk.valid && rk.all_monotone) << rk.stop_reason;
  ASSERT_TRUE(ra.valid && ra.all_monotone) << ra.stop_reason;
  EXPECT_LT(slivers(absorbed), slivers(kept));
  seg.update(kept);
  const std::size_t corners_kept = seg.corners().size();
  seg.update(absorbed);
  EXPECT_LT(seg.corners().size(), corners_kept);
  EXPECT_EQ(opposite_pairs_by_vertex(m, absorbed), 0u);
}

// the triangles and points of m, in the segmentation's order
static void triangles_and_points(const PC::Segmentation<Mesh>& seg, std::vector<std::array<std::size_t, 3> >& tris,
                                 std::vector<std::array<double, 3> >& points)
{
  tris = PC::internal::segmentation_triangles(seg);
  points.resize(seg.number_of_vertices());
  for(std::size_t v = 0; v < points.size(); ++v)
    points[v] = seg.point(v);
}

// the realizability score (polycube_plane_order.h) of a labeling of m, on its input points
static std::size_t realizability_score(const Mesh& m, const std::vector<std::size_t>& labels)
{
  const PC::Segmentation<Mesh> seg(m);
  std::vector<std::array<std::size_t, 3> > tris;
  std::vector<std::array<double, 3> > points;
  triangles_and_points(seg, tris, points);
  return PC::internal::unrealizable_labeling(tris, points, labels).score();
}

// reads fertility.off of the shared data into m and returns its §3.1 labeling at c = 3 in
// `start`; false when the shared data is absent
static bool fertility_and_start(Mesh& m, std::vector<std::size_t>& start, std::string& path)
{
  path = std::string(POLYCUBE_SHARED_DIR) + "/data/meshes/fertility.off";
  if(!std::filesystem::exists(path))
    return false;
  PC::Input_report rep;
  PC::read_input_mesh(path, m, rep);
  start = run_label_faces(m, 3.);
  return true;
}

// The first valid, all-monotone labeling the search meets on fertility cannot be realized by chart
// planes; by default the search goes on until it finds one that is (or for
// max_realizability_iterations more iterations), and the result is still valid and all-monotone.
TEST(HillClimbing, SearchGoesOnForARealizableLabelingOnFertility)
{
  Mesh m;
  std::vector<std::size_t> start;
  std::string path;
  if(!fertility_and_start(m, start, path))
    GTEST_SKIP() << path << " is absent (the shared data folder is not next to the project)";
  const PC::Labeling_energy E(m, PC::parameters::compactness(3.));
  std::vector<std::size_t> first = start, searched = start;
  const PC::Hill_climbing_result r0 = PC::hill_climb(m, E, first, PC::parameters::max_realizability_iterations(0));
  const PC::Hill_climbing_result r = PC::hill_climb(m, E, searched);
  ASSERT_TRUE(r0.valid && r0.all_monotone) << r0.stop_reason;
  ASSERT_TRUE(r.valid && r.all_monotone) << r.stop_reason;
  EXPECT_EQ(r0.realizability_iterations, 0u);
  EXPECT_EQ(r0.unrealizable_score, 0u); // not checked
  const std::size_t s0 = realizability_score(m, first), s = realizability_score(m, searched);
  ASSERT_GT(s0, 0u);
  EXPECT_GT(r.realizability_iterations, 0u);
  EXPECT_LT(s, s0);
  EXPECT_EQ(opposite_pairs_by_vertex(m, searched), 0u);
  // the first valid, all-monotone labeling of the search is the one the paper's stop returns
  ASSERT_FALSE(r.first_valid_monotone_labels.empty());
  EXPECT_EQ(r.first_valid_monotone_labels, first);
  EXPECT_TRUE(r0.first_valid_monotone_labels.empty());
}

// The hill-climbing labeling of fertility (without the realizability search) is valid and
// all-monotone but its chart planes cannot realize it; the realizability moves make it more
// realizable and keep it valid, by the better of the two greedy paths.
TEST(HillClimbing, RealizabilityRepairOnFertility)
{
  Mesh m;
  std::vector<std::size_t> labels;
  std::string path;
  if(!fertility_and_start(m, labels, path))
    GTEST_SKIP() << path << " is absent (the shared data folder is not next to the project)";
  const PC::Labeling_energy E(m, PC::parameters::compactness(3.));
  const PC::Hill_climbing_result r = PC::hill_climb(m, E, labels, PC::parameters::max_realizability_iterations(0));
  ASSERT_TRUE(r.valid && r.all_monotone) << r.stop_reason;
  PC::Segmentation<Mesh> seg(m);
  std::vector<std::array<std::size_t, 3> > tris;
  std::vector<std::array<double, 3> > points;
  triangles_and_points(seg, tris, points);
  const std::size_t before = PC::internal::unrealizable_labeling(tris, points, labels).score();
  ASSERT_GT(before, 0u);
  const PC::internal::Labeling_acceptance valid = [&seg](const std::vector<std::size_t>& l) {
    seg.update(l);
    return seg.is_valid();
  };
  // the two greedy paths: accepted moves only, and through labelings the acceptance refuses
  std::vector<std::vector<std::size_t> > vertex_faces(points.size());
  for(std::size_t f = 0; f < tris.size(); ++f)
    for(std::size_t v : tris[f])
      vertex_faces[v].push_back(f);
  const PC::internal::Triangle_adjacency adjacency(tris);
  std::vector<std::size_t> each = labels, through = labels;
  std::size_t each_score = 0, through_score = 0;
  PC::internal::realizability_path(tris, points, vertex_faces, adjacency, each, valid, true, 32, each_score);
  const std::size_t through_moves =
    PC::internal::realizability_path(tris, points, vertex_faces, adjacency, through, valid, false, 32, through_score);
  EXPECT_EQ(each_score, PC::internal::unrealizable_labeling(tris, points, each).score());
  if(through_moves > 0)
  {
    EXPECT_TRUE(valid(through)); // the path's result is an accepted labeling
    EXPECT_EQ(through_score, PC::internal::unrealizable_labeling(tris, points, through).score());
    EXPECT_LT(through_score, before);
  }
  // an acceptance that refuses every other labeling: nothing is kept
  const std::vector<std::size_t> start = labels;
  std::vector<std::size_t> unchanged = labels;
  const PC::internal::Labeling_acceptance only_start = [&start](const std::vector<std::size_t>& l) { return l == start; };
  EXPECT_EQ(PC::internal::repair_unrealizable_labeling(tris, points, unchanged, only_start), 0u);
  EXPECT_EQ(unchanged, start);

  const std::size_t moves = PC::internal::repair_unrealizable_labeling(tris, points, labels, valid);
  EXPECT_GT(moves, 0u);
  const std::size_t after = PC::internal::unrealizable_labeling(tris, points, labels).score();
  EXPECT_LT(after, before);
  EXPECT_EQ(after, std::min(each_score, through_moves > 0 ? through_score : each_score));
  seg.update(labels);
  EXPECT_TRUE(seg.is_valid());
  EXPECT_EQ(opposite_pairs_by_vertex(m, labels), 0u);
}

// ---------------------------------------------------------------------------------------------
// Collapsing triangles (faces that degenerate in the exact PolyCube) and their clean-up

namespace {

// independent definition on a labeling whose charts of one label form one plane group each and
// whose opposite labels never touch: a face collapses when its three vertices all touch a face of
// one label L of another axis
std::set<std::size_t> collapsing_by_definition(const Mesh& m, const std::vector<std::size_t>& labels)
{
  std::set<std::size_t> out;
  for(Mesh::Face_index f : faces(m))
    for(std::size_t L = 0; L < 6; ++L)
    {
      if(L / 2 == labels[std::size_t(f)] / 2)
        continue;
      bool all = true;
      for(Mesh::Vertex_index v : CGAL::vertices_around_face(m.halfedge(f), m))
      {
        bool touches = false;
        for(Mesh::Face_index g : CGAL::faces_around_target(m.halfedge(v), m))
          touches = touches || labels[std::size_t(g)] == L;
        all = all && touches;
      }
      if(all)
        out.insert(std::size_t(f));
    }
  return out;
}

std::vector<std::array<std::size_t, 3> > mesh_triangles(const Mesh& m)
{
  std::vector<std::array<std::size_t, 3> > tris;
  for(Mesh::Face_index f : faces(m))
  {
    std::array<std::size_t, 3> t;
    std::size_t k = 0;
    for(Mesh::Vertex_index v : CGAL::vertices_around_face(m.halfedge(f), m))
      t[k++] = std::size_t(v);
    tris.push_back(t);
  }
  return tris;
}

std::set<std::size_t> collapsing_faces(const Mesh& m, const std::vector<std::size_t>& labels)
{
  std::set<std::size_t> out;
  for(const auto& ct : PC::internal::collapsing_triangles(mesh_triangles(m), labels, m.number_of_vertices()))
    out.insert(ct.face);
  return out;
}

} // namespace

TEST(CollapsingTriangles, NormalLabelingsHaveNone)
{
  for(const Mesh& m : {Polycube_test::make_subdivided_cube(6), Polycube_test::make_l_shape(4),
                       Polycube_test::make_stepped(3, 3)})
    EXPECT_TRUE(collapsing_faces(m, Polycube_test::normal_labeling(m)).empty());
}

TEST(CollapsingTriangles, NotchedBoundaryIsFoundAndRemoved)
{
  // On the +X side of a cube, the triangle of a top-row quad that has one vertex on the top edge is
  // relabeled +Z: the other triangle of the quad then has its three vertices on the +Z chart.
  const Mesh m = Polycube_test::make_subdivided_cube(12);
  std::vector<std::size_t> labels = Polycube_test::normal_labeling(m);
  std::size_t notch = std::size_t(-1), known = std::size_t(-1);
  for(Mesh::Face_index f : faces(m))
  {
    const auto c = Polycube_test::face_centroid(m, f);
    if(labels[std::size_t(f)] != PC::POSITIVE_X || c.z() < 11. / 12. || c.y() < 5. / 12. || c.y() > 6. / 12.)
      continue;
    std::size_t on_top = 0;
    for(Mesh::Vertex_index v : CGAL::vertices_around_face(m.halfedge(f), m))
      on_top += m.point(v).z() > 1. - 1e-9 ? 1 : 0;
    (on_top == 1 ? notch : known) = std::size_t(f);
  }
  ASSERT_NE(notch, std::size_t(-1));
  ASSERT_NE(known, std::size_t(-1));
  labels[notch] = PC::POSITIVE_Z;

  const std::set<std::size_t> found = collapsing_faces(m, labels);
  EXPECT_EQ(found, collapsing_by_definition(m, labels));
  EXPECT_EQ(found.count(known), 1u);
  const auto list = PC::internal::collapsing_triangles(mesh_triangles(m), labels, m.number_of_vertices());
  for(const auto& ct : list)
    if(ct.face == known)
    {
      EXPECT_EQ(ct.axis, 2u);
      EXPECT_EQ(ct.group_label, std::size_t(PC::POSITIVE_Z));
    }

  // the clean-up runs after the search in every mode, NONE included
  const Analysis before = analyse(m, labels);
  const PC::Labeling_energy E(m, PC::parameters::compactness(3.));
  std::vector<std::size_t> l = labels;
  const PC::Hill_climbing_result r =
    PC::hill_climb(m, E, l, PC::parameters::hill_climbing_mode(PC::Hill_climbing_mode::NONE));
  EXPECT_EQ(r.collapsing_triangles_before_cleanup, found.size());
  EXPECT_EQ(r.collapsing_triangles, 0u);
  EXPECT_GT(r.collapse_relabeled_faces, 0u);
  EXPECT_TRUE(collapsing_by_definition(m, l).empty());
  // the notch itself collapses (its vertices are all on the +X chart): either it returns to +X or
  // the known face joins it
  EXPECT_EQ(found.count(notch), 1u);
  EXPECT_TRUE(l[known] == std::size_t(PC::POSITIVE_Z) || l[notch] == std::size_t(PC::POSITIVE_X));
  const Analysis after = analyse(m, l);
  EXPECT_TRUE(after.valid || !before.valid);
  EXPECT_TRUE(after.monotone || !before.monotone);
  EXPECT_EQ(r.valid, after.valid);
  EXPECT_EQ(r.all_monotone, after.monotone);
  EXPECT_EQ(opposite_pairs_by_vertex(m, l), 0u);
  EXPECT_NEAR(r.energy, E.evaluate(l), 1e-9 * std::abs(r.energy));

  // counted but kept when the clean-up is disabled
  std::vector<std::size_t> k = labels;
  const PC::Hill_climbing_result rk = PC::hill_climb(
    m, E, k,
    PC::parameters::hill_climbing_mode(PC::Hill_climbing_mode::NONE, PC::parameters::remove_collapsing_triangles(false)));
  EXPECT_EQ(k, labels);
  EXPECT_EQ(rk.collapsing_triangles, found.size());
}

TEST(CollapsingTriangles, StaircaseBoundaryStaysValidAndMonotone)
{
  // a slanted +X/+Z boundary: a staircase of triangles, some with two edges on the boundary
  const Mesh m = Polycube_test::make_subdivided_cube(12);
  std::vector<std::size_t> labels = Polycube_test::normal_labeling(m);
  for(Mesh::Face_index f : faces(m))
  {
    const auto c = Polycube_test::face_centroid(m, f);
    if(labels[std::size_t(f)] == PC::POSITIVE_X && c.z() > 0.7 + 0.12 * c.y())
      labels[std::size_t(f)] = PC::POSITIVE_Z;
  }
  const Analysis before = analyse(m, labels);
  ASSERT_TRUE(before.valid);
  ASSERT_TRUE(before.monotone);
  const std::set<std::size_t> found = collapsing_faces(m, labels);
  ASSERT_FALSE(found.empty());
  EXPECT_EQ(found, collapsing_by_definition(m, labels));
  for(PC::Hill_climbing_mode mode : {PC::Hill_climbing_mode::NONE, PC::Hill_climbing_mode::FAST})
  {
    std::vector<std::size_t> l = labels;
    const PC::Hill_climbing_result r = climb(m, l, mode);
    EXPECT_EQ(r.collapsing_triangles_before_cleanup, found.size());
    EXPECT_EQ(r.collapsing_triangles, 0u);
    EXPECT_TRUE(collapsing_faces(m, l).empty());
    const Analysis after = analyse(m, l);
    EXPECT_TRUE(after.valid);
    EXPECT_TRUE(after.monotone);
    EXPECT_TRUE(r.valid);
    EXPECT_TRUE(r.all_monotone);
  }
}

// kiss: a +X chart at the mouths wraps around a +Z chart that borders it twice at two heights, so
// two of its sides overlap on one plane. The search counts such pairs as unrealizable and the chart
// splits after it try strips for them: the labeling returned has none (2 when only the splits count
// them), the first valid, all-monotone labeling the search met has some (4). Its +Z chart on top has
// a handle then: split at a level and searched again, the labeling returned has no chart with a handle
// and is realizable (score 0; 1 handle and score 4 without the level splits).
TEST(HillClimbing, SidesOverlappingOnOnePlaneAndAHandleOnKiss)
{
  const std::string path = std::string(POLYCUBE_SHARED_DIR) + "/data/meshes/kiss.off";
  if(!std::filesystem::exists(path))
    GTEST_SKIP() << path << " is absent (the shared data folder is not next to the project)";
  Mesh m;
  PC::Input_report rep;
  PC::read_input_mesh(path, m, rep);
  std::vector<std::size_t> labels = run_label_faces(m, 3.);
  const PC::Labeling_energy E(m, PC::parameters::compactness(3.));
  const PC::Hill_climbing_result r = PC::hill_climb(m, E, labels);
  ASSERT_TRUE(r.valid && r.all_monotone) << r.stop_reason;
  PC::Segmentation<Mesh> seg(m);
  const std::vector<PC::internal::Tri> tris = PC::internal::segmentation_triangles(seg);
  std::vector<PC::internal::Vec3> points(seg.number_of_vertices());
  for(std::size_t v = 0; v < points.size(); ++v)
    points[v] = seg.point(v);
  const auto pairs = [&](const std::vector<std::size_t>& l) {
    return PC::internal::unrealizable_labeling(tris, points, l, nullptr, true).overlapping_sides.size();
  };
  const std::vector<std::size_t>& first = r.first_valid_monotone_labels.empty() ? labels : r.first_valid_monotone_labels;
  std::cerr << "kiss: overlapping pairs " << pairs(first) << " first valid, all-monotone, " << pairs(labels)
            << " returned; " << r.stop_reason << std::endl;
  EXPECT_GT(pairs(first), 0u);
  EXPECT_EQ(pairs(labels), 0u);
  const PC::internal::Unrealizable_labeling u = PC::internal::unrealizable_labeling(tris, points, labels, nullptr, true);
  EXPECT_TRUE(u.handles.empty());
  EXPECT_EQ(u.score(), 0u);
  EXPECT_EQ(r.unrealizable_score, 0u);
  EXPECT_EQ(r.level_split_charts, 1u);
  EXPECT_FALSE(r.unsplit_labels.empty());
}
