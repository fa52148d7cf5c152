// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Tests of the boundary optimization of §3.2.2 (optimize_chart_boundaries()): the chart graph is
// never changed, validity and monotonicity are kept, the alignment of boundaries with their axes
// (measured here by its own code path on the mesh halfedges) does not get worse and improves on a
// deliberately jagged boundary, and a relabeling that would change the topology is rolled back.

#include "test_shapes.h"

#include <CGAL/Polycube/Labeling_energy.h>
#include <CGAL/Polycube/Segmentation.h>
#include <CGAL/Polycube/boundary_optimization.h>
#include <CGAL/Polycube/hill_climbing.h>
#include <CGAL/Polycube/label_faces.h>
#include <CGAL/Polycube/polycube_deformation.h>
#include <CGAL/Polycube/read_input_mesh.h>
#include <CGAL/Polycube/turning_points.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

namespace PC = CGAL::Polycube;
using namespace Polycube_test;

namespace {

typedef std::vector<std::array<double, 3> > Points;

Points mesh_points(const Mesh& m)
{
  Points p(m.number_of_vertices());
  for(Vertex v : m.vertices())
    p[std::size_t(v)] = {{m.point(v).x(), m.point(v).y(), m.point(v).z()}};
  return p;
}

// The chart graph as the tests see it: chart count, corner count, the label pairs of the boundaries
// (sorted), the labels around each corner (sorted), and the verdicts.
struct Graph
{
  std::size_t charts = 0, corners = 0;
  std::vector<std::pair<std::size_t, std::size_t> > boundary_labels;
  std::vector<std::array<std::size_t, 3> > corner_labels;
  bool valid = false, monotone = false;
  bool operator==(const Graph& o) const
  {
    return charts == o.charts && corners == o.corners && boundary_labels == o.boundary_labels &&
           corner_labels == o.corner_labels && valid == o.valid && monotone == o.monotone;
  }
};

Graph chart_graph(const Mesh& m, const std::vector<std::size_t>& labels)
{
  PC::Segmentation<Mesh> seg(m, labels);
  Graph g;
  g.charts = seg.number_of_charts();
  g.corners = seg.number_of_corners();
  for(std::size_t b = 0; b < seg.number_of_boundaries(); ++b)
  {
    const std::size_t a = seg.chart_label(seg.boundary_left_chart(b)), c = seg.chart_label(seg.boundary_right_chart(b));
    g.boundary_labels.emplace_back((std::min)(a, c), (std::max)(a, c));
  }
  std::sort(g.boundary_labels.begin(), g.boundary_labels.end());
  for(std::size_t v : seg.corners())
  {
    std::vector<std::size_t> l;
    for(std::size_t h : seg.incoming_halfedges(v))
      l.push_back(seg.label(seg.halfedge_face(h)));
    std::sort(l.begin(), l.end());
    l.erase(std::unique(l.begin(), l.end()), l.end());
    std::array<std::size_t, 3> t{{l.size() > 0 ? l[0] : 9, l.size() > 1 ? l[1] : 9, l.size() > 2 ? l[2] : 9}};
    g.corner_labels.push_back(t);
  }
  std::sort(g.corner_labels.begin(), g.corner_labels.end());
  g.valid = seg.is_valid();
  g.monotone = PC::compute_turning_points(seg).all_monotone();
  return g;
}

// Alignment, by its own path: over the mesh edges whose two faces carry different (non-opposite)
// labels a and b, the length-weighted mean of |e . (dir(a) x dir(b))|, with e the unit edge on `pts`.
double mean_alignment(const Mesh& m, const std::vector<std::size_t>& labels, const Points& pts)
{
  double sum = 0., length = 0.;
  for(Mesh::Edge_index e : m.edges())
  {
    const Mesh::Halfedge_index h = m.halfedge(e);
    const std::size_t a = labels[std::size_t(m.face(h))], b = labels[std::size_t(m.face(m.opposite(h)))];
    if(a == b || (a ^ 1) == b)
      continue;
    const std::size_t axis = 3 - a / 2 - b / 2; // the axis orthogonal to both labels
    const auto& p = pts[std::size_t(m.source(h))];
    const auto& q = pts[std::size_t(m.target(h))];
    const double d[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]};
    const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if(len == 0.)
      continue;
    sum += std::abs(d[axis]);
    length += len;
  }
  return length > 0. ? sum / length : 1.;
}

// the box 3 x 2 x 1 (6 x 6 squares per unit) with its normal labeling, the +Z|+Y boundary made jagged:
// every other +Z triangle with an edge on it (away from the corners) is given to +Y
Mesh jagged_box(std::vector<std::size_t>& labels, std::size_t& flipped)
{
  Mesh m = make_box(3, 2, 1, 6);
  labels = normal_labeling(m);
  flipped = 0;
  std::size_t k = 0;
  for(Face f : m.faces())
  {
    if(labels[std::size_t(f)] != PC::POSITIVE_Z)
      continue;
    int on_line = 0;
    for(Vertex v : vertices_around_face(m.halfedge(f), m))
      on_line += std::abs(m.point(v).y() - 2.) < 1e-12 ? 1 : 0;
    const Point c = face_centroid(m, f);
    if(on_line == 2 && c.x() > 0.6 && c.x() < 2.4 && (k++ % 2 == 0))
    {
      labels[std::size_t(f)] = PC::POSITIVE_Y;
      ++flipped;
    }
  }
  return m;
}

} // namespace

TEST(BoundaryOptimization, StraightensAJaggedBoundaryOfABox)
{
  std::vector<std::size_t> labels;
  std::size_t flipped = 0;
  const Mesh m = jagged_box(labels, flipped);
  ASSERT_GE(flipped, 4u);
  const Graph before = chart_graph(m, labels);
  ASSERT_TRUE(before.valid);
  ASSERT_TRUE(before.monotone);
  EXPECT_EQ(before.charts, 6u);
  const Points pts = mesh_points(m); // a box is its own PolyCube
  const double align_before = mean_alignment(m, labels, pts);
  ASSERT_LT(align_before, 0.95);

  const PC::Boundary_optimization_result r = PC::optimize_chart_boundaries(m, labels, pts);
  EXPECT_EQ(chart_graph(m, labels), before);
  const double align_after = mean_alignment(m, labels, pts);
  EXPECT_GT(align_after, align_before + 0.02);
  EXPECT_NEAR(align_after, 1., 1e-9) << "the jagged boundary goes back to the box edge";
  EXPECT_EQ(labels, normal_labeling(m));
  EXPECT_EQ(r.faces_changed, flipped);
  EXPECT_LT(r.energy_after, r.energy_before);
  EXPECT_GT(r.alignment_after, r.alignment_before);
  EXPECT_NEAR(r.alignment_after, 1., 1e-9); // the same figure, signed, by the library
  EXPECT_GE(r.pairs_accepted + r.triplets_accepted, 1u);
  EXPECT_TRUE(r.valid);
  EXPECT_TRUE(r.all_monotone);
  EXPECT_GT(r.pairs_tried, 0u);
  EXPECT_GT(r.triplets_tried, 0u);
}

// with face and vertex index maps of the caller (here reversed), `labels` and the deformed points are
// read and written through them: the same result as with the default indices
TEST(BoundaryOptimization, HonoursTheIndexMapsOfTheCaller)
{
  std::vector<std::size_t> labels;
  std::size_t flipped = 0;
  Mesh m = jagged_box(labels, flipped);
  ASSERT_GE(flipped, 4u);
  const Points pts = mesh_points(m);
  const std::size_t nf = num_faces(m), nv = num_vertices(m);
  auto fim = m.add_property_map<Face, std::size_t>("f:reversed", 0).first;
  auto vim = m.add_property_map<Vertex, std::size_t>("v:reversed", 0).first;
  std::vector<std::size_t> reversed_labels(nf);
  Points reversed_points(nv);
  for(Face f : m.faces())
  {
    fim[f] = nf - 1 - std::size_t(f);
    reversed_labels[fim[f]] = labels[std::size_t(f)];
  }
  for(Vertex v : m.vertices())
  {
    vim[v] = nv - 1 - std::size_t(v);
    reversed_points[vim[v]] = pts[std::size_t(v)];
  }
  std::vector<std::size_t> own = labels;
  const PC::Boundary_optimization_result r0 = PC::optimize_chart_boundaries(m, own, pts);
  ASSERT_EQ(r0.faces_changed, flipped);
  const PC::Boundary_optimization_result r = PC::optimize_chart_boundaries(
    m, reversed_labels, reversed_points, CGAL::parameters::face_index_map(fim).vertex_index_map(vim));
  EXPECT_EQ(r.faces_changed, r0.faces_changed);
  EXPECT_NEAR(r.energy_after, r0.energy_after, 1e-9 * std::abs(r0.energy_after));
  for(Face f : m.faces())
    EXPECT_EQ(reversed_labels[fim[f]], own[std::size_t(f)]) << "face " << std::size_t(f);
}

TEST(BoundaryOptimization, KeepsTheChartGraphOfAStraightLabeling)
{
  // the normal labelings of polycubes are already aligned: nothing to gain, nothing may change
  for(int shape = 0; shape < 3; ++shape)
  {
    SCOPED_TRACE(shape);
    const Mesh m = shape == 0 ? make_stepped(3, 3) : shape == 1 ? make_l_shape(4) : make_box_with_hole(3);
    std::vector<std::size_t> labels = normal_labeling(m);
    const std::vector<std::size_t> start = labels;
    const Graph before = chart_graph(m, labels);
    const Points pts = mesh_points(m);
    const PC::Boundary_optimization_result r = PC::optimize_chart_boundaries(m, labels, pts);
    EXPECT_EQ(chart_graph(m, labels), before);
    EXPECT_EQ(labels, start);
    EXPECT_EQ(r.faces_changed, 0u);
    EXPECT_NEAR(mean_alignment(m, labels, pts), 1., 1e-9);
  }
}

TEST(BoundaryOptimization, JaggedStaircaseOnADeformedModel)
{
  // a staircase, its +Z|+Y boundaries jagged as for the box, on a slightly sheared "deformed" model
  Mesh m = make_stepped(3, 4);
  std::vector<std::size_t> labels = normal_labeling(m);
  std::size_t k = 0;
  for(Face f : m.faces())
  {
    if(labels[std::size_t(f)] != PC::POSITIVE_Z)
      continue;
    int on_line = 0;
    for(Vertex v : vertices_around_face(m.halfedge(f), m))
      on_line += std::abs(m.point(v).y() - 1.) < 1e-12 ? 1 : 0;
    const Point c = face_centroid(m, f);
    const double frac = c.x() - std::floor(c.x());
    if(on_line == 2 && frac > 0.3 && frac < 0.7 && (k++ % 2 == 0))
      labels[std::size_t(f)] = PC::POSITIVE_Y;
  }
  const Graph before = chart_graph(m, labels);
  ASSERT_TRUE(before.valid);
  ASSERT_TRUE(before.monotone);
  Points pts = mesh_points(m);
  for(auto& p : pts)
    p[0] += 0.05 * p[2]; // a mild shear: still close to the PolyCube
  const double align_before = mean_alignment(m, labels, pts);
  const PC::Boundary_optimization_result r = PC::optimize_chart_boundaries(m, labels, pts);
  EXPECT_EQ(chart_graph(m, labels), before);
  EXPECT_GT(r.faces_changed, 0u);
  EXPECT_GT(mean_alignment(m, labels, pts), align_before);
  EXPECT_LE(r.energy_after, r.energy_before);
}

TEST(BoundaryOptimization, RollsBackARelabelingThatChangesTheTopology)
{
  // a box whose "deformed" model has a tall pyramid in the middle of the +Z side: the pyramid's
  // faces look like +-X and +-Y there, so the pairwise relabelings of +Z with its neighbours want
  // islands of those labels inside +Z, new charts, which must be rolled back
  const Mesh m = make_box(3, 2, 1, 6);
  std::vector<std::size_t> labels = normal_labeling(m);
  const std::vector<std::size_t> start = labels;
  const Graph before = chart_graph(m, labels);
  ASSERT_TRUE(before.valid && before.monotone);
  Points pts = mesh_points(m);
  for(auto& p : pts)
    if(std::abs(p[2] - 1.) < 1e-12)
    {
      const double r = (std::max)(std::abs(p[0] - 1.5), std::abs(p[1] - 1.));
      if(r < 0.5)
        p[2] += 10. * (0.5 - r);
    }
  const PC::Boundary_optimization_result r =
    PC::optimize_chart_boundaries(m, labels, pts, PC::parameters::compactness(0.3));
  EXPECT_GE(r.pairs_rolled_back + r.triplets_rolled_back, 1u);
  EXPECT_EQ(chart_graph(m, labels), before);
  EXPECT_EQ(labels, start);
  EXPECT_TRUE(r.valid);
  EXPECT_TRUE(r.all_monotone);
}

TEST(BoundaryOptimization, RealMeshLabeledByHillClimbing)
{
  for(const char* name : {"torus.off", "cube_meshed.off"})
  {
    const std::string path = std::string(POLYCUBE_SHARED_DIR) + "/data/meshes/" + name;
    if(!std::filesystem::exists(path))
      GTEST_SKIP() << path << " is absent (the shared data folder is not next to the project)";
    SCOPED_TRACE(name);
    Mesh m;
    PC::Input_report rep;
    PC::read_input_mesh(path, m, rep);
    const PC::Labeling_energy E(m, PC::parameters::compactness(3.));
    auto lmap = m.add_property_map<Face, std::size_t>("f:test_label", 0).first;
    PC::label_faces(m, lmap, PC::parameters::compactness(3.));
    std::vector<std::size_t> labels(m.number_of_faces());
    for(Face f : m.faces())
      labels[std::size_t(f)] = lmap[f];
    const PC::Hill_climbing_result hc = PC::hill_climb(m, E, labels);
    ASSERT_TRUE(hc.valid && hc.all_monotone) << hc.stop_reason;
    const Graph before = chart_graph(m, labels);
    const PC::Polycube_deformation_result d = PC::compute_polycube_deformation(m, labels);
    const Points pts(d.points.begin(), d.points.begin() + std::ptrdiff_t(m.number_of_vertices()));
    const double align_before = mean_alignment(m, labels, pts);
    const std::vector<std::size_t> start = labels;
    const PC::Boundary_optimization_result r = PC::optimize_chart_boundaries(m, labels, pts);
    EXPECT_EQ(chart_graph(m, labels), before);
    EXPECT_TRUE(r.valid);
    EXPECT_TRUE(r.all_monotone);
    EXPECT_LE(r.energy_after, r.energy_before + 1e-9 * std::abs(r.energy_before));
    const double align_after = mean_alignment(m, labels, pts);
    EXPECT_GE(align_after, align_before - 1e-3);
    std::size_t changed = 0;
    for(std::size_t f = 0; f < labels.size(); ++f)
      changed += labels[f] != start[f] ? 1 : 0;
    EXPECT_EQ(changed, r.faces_changed);
    std::cout << name << ": alignment " << align_before << " -> " << align_after << ", " << r.faces_changed
              << " faces changed, pairs " << r.pairs_accepted << "/" << r.pairs_tried << " (rolled back "
              << r.pairs_rolled_back << "), triplets " << r.triplets_accepted << "/" << r.triplets_tried
              << " (rolled back " << r.triplets_rolled_back << "), " << r.time << " s\n";
  }
}
