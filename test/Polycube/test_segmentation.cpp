// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// Tests of the segmentation analysis (Segmentation.h), of the turning points (turning_points.h),
// of the exact two-label chain / cycle solver (internal/two_label_chain.h) and of the best axis
// orientation of the input (axis_orientation.h).

#include "test_shapes.h"

#include <CGAL/Polycube/Segmentation.h>
#include <CGAL/Polycube/axis_orientation.h>
#include <CGAL/Polycube/turning_points.h>

#include <CGAL/Polygon_mesh_processing/compute_normal.h>

#include <CGAL/Real_timer.h>
#include <CGAL/Timer.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <set>
#include <string>
#include <utility>

namespace PC = CGAL::Polycube;
using namespace Polycube_test;

typedef PC::Segmentation<Mesh> Seg;

namespace {

// ---------------------------------------------------------------------------------------------
// independent checks

// Euler characteristic of the open region made of the faces of each chart:
// faces - interior edges + interior vertices (vertices whose whole one-ring is in the chart).
std::vector<long> open_chart_euler(const Mesh& m, const Seg& seg)
{
  std::vector<long> chi(seg.number_of_charts(), 0);
  for(Face fc : m.faces())
    ++chi[seg.face_chart(std::size_t(fc))];
  for(auto ed : m.edges())
  {
    auto h = m.halfedge(ed);
    const std::size_t a = seg.face_chart(std::size_t(m.face(h))), b = seg.face_chart(std::size_t(m.face(m.opposite(h))));
    if(a == b)
      --chi[a];
  }
  for(Vertex vx : m.vertices())
  {
    std::set<std::size_t> cs;
    for(Face fc : CGAL::faces_around_target(m.halfedge(vx), m))
      cs.insert(seg.face_chart(std::size_t(fc)));
    if(cs.size() == 1)
      ++chi[*cs.begin()];
  }
  return chi;
}

// checks every structural invariant of an analysis against the mesh
void check_invariants(const Mesh& m, const Seg& seg)
{
  // charts partition the faces
  std::size_t total = 0;
  double area = 0.;
  std::vector<int> seen(m.number_of_faces(), 0);
  for(std::size_t c = 0; c < seg.number_of_charts(); ++c)
  {
    total += seg.chart_number_of_faces(c);
    area += seg.chart_area(c);
    for(std::size_t f : seg.chart_faces(c))
    {
      ++seen[f];
      EXPECT_EQ(seg.face_chart(f), c);
      EXPECT_EQ(seg.label(f), seg.chart_label(c));
    }
  }
  EXPECT_EQ(total, m.number_of_faces());
  for(int s : seen)
    EXPECT_EQ(s, 1);
  double mesh_area = 0.;
  for(std::size_t f = 0; f < seg.number_of_faces(); ++f)
    mesh_area += seg.face_area(f);
  EXPECT_NEAR(area, mesh_area, 1e-9 * mesh_area);

  // charts are edge-connected maximal sets of equal labels
  for(std::size_t h = 0; h < seg.number_of_halfedges(); ++h)
  {
    const std::size_t f = seg.halfedge_face(h), g = seg.halfedge_face(seg.halfedge_opposite(h));
    EXPECT_EQ(seg.label(f) == seg.label(g), seg.face_chart(f) == seg.face_chart(g));
  }

  // boundaries: connected chains, from corner to corner (or closed loops without corner)
  std::size_t boundary_halfedges = 0, non_loops = 0;
  for(std::size_t b = 0; b < seg.number_of_boundaries(); ++b)
  {
    const PC::Index_range hs = seg.boundary_halfedges(b);
    ASSERT_FALSE(hs.empty());
    boundary_halfedges += hs.size();
    const std::size_t L = seg.boundary_left_chart(b), R = seg.boundary_right_chart(b);
    EXPECT_NE(L, R);
    for(std::size_t i = 0; i < hs.size(); ++i)
    {
      const std::size_t h = hs[i];
      EXPECT_EQ(seg.face_chart(seg.halfedge_face(h)), L);
      EXPECT_EQ(seg.face_chart(seg.halfedge_face(seg.halfedge_opposite(h))), R);
      EXPECT_EQ(seg.halfedge_boundary(h), b);
      EXPECT_EQ(seg.halfedge_boundary(seg.halfedge_opposite(h)), b);
      // the mesh halfedge has the same endpoints
      EXPECT_EQ(std::size_t(m.source(seg.halfedge(h))), seg.halfedge_source(h));
      EXPECT_EQ(std::size_t(m.target(seg.halfedge(h))), seg.halfedge_target(h));
      if(i + 1 < hs.size())
      {
        EXPECT_EQ(seg.halfedge_target(h), seg.halfedge_source(hs[i + 1]));
        EXPECT_EQ(seg.vertex_valence(seg.halfedge_target(h)), 2u);
      }
    }
    if(seg.boundary_is_loop(b))
    {
      EXPECT_EQ(seg.halfedge_target(hs.back()), seg.halfedge_source(hs.front()));
      EXPECT_EQ(seg.vertex_valence(seg.halfedge_source(hs.front())), 2u);
    }
    else
    {
      ++non_loops;
      EXPECT_TRUE(seg.is_corner(seg.boundary_source_corner(b)));
      EXPECT_TRUE(seg.is_corner(seg.boundary_target_corner(b)));
    }
  }
  std::size_t boundary_edges = 0;
  for(std::size_t h = 0; h < seg.number_of_halfedges(); ++h)
  {
    if(h < seg.halfedge_opposite(h) && seg.is_boundary_halfedge(h))
      ++boundary_edges;
    EXPECT_EQ(seg.halfedge_boundary(h) != Seg::NONE, seg.is_boundary_halfedge(h));
  }
  EXPECT_EQ(boundary_halfedges, boundary_edges);

  // corners: valence = number of label changes around the vertex, recomputed with the mesh API
  std::size_t corners = 0;
  for(Vertex v : m.vertices())
  {
    std::vector<std::size_t> ring;
    for(Face f : CGAL::faces_around_target(m.halfedge(v), m))
      ring.push_back(seg.label(std::size_t(f)));
    std::size_t changes = 0;
    for(std::size_t i = 0; i < ring.size(); ++i)
      if(ring[i] != ring[(i + 1) % ring.size()])
        ++changes;
    EXPECT_EQ(seg.vertex_valence(std::size_t(v)), std::max<std::size_t>(changes, 1));
    if(changes >= 3)
      ++corners;
  }
  EXPECT_EQ(corners, seg.number_of_corners());

  // chart sides and loops
  std::size_t sides = 0, loop_halfedges = 0;
  for(std::size_t c = 0; c < seg.number_of_charts(); ++c)
  {
    sides += seg.chart_number_of_boundaries(c);
    for(std::size_t l : seg.chart_loops(c))
    {
      EXPECT_EQ(seg.loop_chart(l), c);
      const PC::Index_range hs = seg.loop_halfedges(l);
      loop_halfedges += hs.size();
      for(std::size_t i = 0; i < hs.size(); ++i)
      {
        EXPECT_EQ(seg.face_chart(seg.halfedge_face(hs[i])), c);
        EXPECT_EQ(seg.halfedge_target(hs[i]), seg.halfedge_source(hs[(i + 1) % hs.size()]));
      }
    }
    for(std::size_t n : seg.chart_neighbors(c))
      EXPECT_NE(n, c);
  }
  EXPECT_EQ(sides, 2 * seg.number_of_boundaries());
  EXPECT_EQ(loop_halfedges, 2 * boundary_edges);

  // Euler: chi(surface) = #corners - #open boundaries + sum over charts of chi(open chart)
  long chi_mesh = long(m.number_of_vertices()) - long(m.number_of_edges()) + long(m.number_of_faces());
  long chi = long(seg.number_of_corners()) - long(non_loops);
  for(long x : open_chart_euler(m, seg))
    chi += x;
  EXPECT_EQ(chi, chi_mesh);

  // validity counters agree with the per-element accessors
  const PC::Segmentation_validity& v = seg.validity();
  std::size_t few = 0, bad = 0, loops = 0;
  for(std::size_t c = 0; c < seg.number_of_charts(); ++c)
    few += seg.chart_neighbors(c).size() < 4 ? 1 : 0;
  for(std::size_t x : seg.corners())
    bad += seg.vertex_valence(x) != 3 ? 1 : 0;
  for(std::size_t b = 0; b < seg.number_of_boundaries(); ++b)
    loops += seg.boundary_is_loop(b) ? 1 : 0;
  EXPECT_EQ(v.charts_with_few_neighbors, few);
  EXPECT_EQ(v.invalid_corners, bad);
  EXPECT_EQ(v.corner_free_loops, loops);
  std::size_t hist = 0;
  for(const auto& e : v.corner_valence_histogram)
    hist += e.second;
  EXPECT_EQ(hist, seg.number_of_corners());
}

// brute-force count of face pairs sharing a vertex (first) / an edge (second) with opposite labels
std::pair<std::size_t, std::size_t> brute_force_opposite_pairs(const Mesh& m, const std::vector<std::size_t>& labels)
{
  std::set<std::pair<std::size_t, std::size_t> > vertex_pairs, edge_pairs;
  for(Vertex v : m.vertices())
  {
    std::vector<std::size_t> fs;
    for(Face f : CGAL::faces_around_target(m.halfedge(v), m))
      fs.push_back(std::size_t(f));
    for(std::size_t a : fs)
      for(std::size_t b : fs)
        if(a < b && PC::are_opposite_labels(labels[a], labels[b]))
          vertex_pairs.insert({a, b});
  }
  for(auto e : m.edges())
  {
    std::size_t a = std::size_t(m.face(m.halfedge(e))), b = std::size_t(m.face(m.opposite(m.halfedge(e))));
    if(PC::are_opposite_labels(labels[a], labels[b]))
      edge_pairs.insert({std::min(a, b), std::max(a, b)});
  }
  return {vertex_pairs.size(), edge_pairs.size()};
}

struct Expected
{
  std::size_t charts, corners, boundaries;
};

// Left/right convention: with d = dir(left) x dir(right) and the left chart on the left of the
// boundary halfedges, boundaries along convex polycube edges are all positive, along concave edges
// all negative.
void check_signs(const Seg& seg, const PC::Monotonicity_analysis& tp, std::size_t expected_concave)
{
  std::size_t concave = 0;
  for(std::size_t b = 0; b < seg.number_of_boundaries(); ++b)
  {
    const std::size_t n = seg.boundary_halfedges(b).size();
    int sum = 0;
    for(std::size_t i = 0; i < n; ++i)
      sum += tp.edge_signs[tp.boundaries[b].first_edge + i];
    EXPECT_EQ(std::size_t(std::abs(sum)), n) << "boundary " << b << " mixes signs";
    if(sum < 0)
      ++concave;
  }
  EXPECT_EQ(concave, expected_concave);
}

void check_clean_polycube(const Mesh& m, const Expected& e, std::size_t max_loops_per_chart = 1,
                          std::size_t concave_edges = 0)
{
  const std::vector<std::size_t> labels = normal_labeling(m);
  Seg seg(m, labels);
  check_invariants(m, seg);
  EXPECT_EQ(seg.number_of_charts(), e.charts);
  EXPECT_EQ(seg.number_of_corners(), e.corners);
  EXPECT_EQ(seg.number_of_boundaries(), e.boundaries);
  for(std::size_t v : seg.corners())
    EXPECT_EQ(seg.vertex_valence(v), 3u);
  const PC::Segmentation_validity& val = seg.validity();
  EXPECT_TRUE(val.valid) << val;
  EXPECT_EQ(val.opposite_adjacencies, 0u);
  EXPECT_EQ(val.charts_with_few_neighbors, 0u);
  EXPECT_EQ(val.invalid_corners, 0u);
  EXPECT_EQ(val.corner_free_loops, 0u);
  ASSERT_EQ(val.corner_valence_histogram.size(), 1u);
  EXPECT_EQ(val.corner_valence_histogram.at(3), e.corners);
  for(std::size_t c = 0; c < seg.number_of_charts(); ++c)
  {
    EXPECT_GE(seg.chart_number_of_boundary_loops(c), 1u);
    EXPECT_LE(seg.chart_number_of_boundary_loops(c), max_loops_per_chart);
    EXPECT_GE(seg.chart_neighbors(c).size(), 4u);
  }
  const PC::Monotonicity_analysis tp = PC::compute_turning_points(seg);
  EXPECT_EQ(tp.number_of_turning_points(), 0u);
  EXPECT_TRUE(tp.all_monotone());
  ASSERT_EQ(tp.boundaries.size(), seg.number_of_boundaries());
  for(const PC::Boundary_monotonicity& b : tp.boundaries)
  {
    EXPECT_TRUE(b.has_axis);
    EXPECT_EQ(b.number_of_segments, 1u);
  }
  check_signs(seg, tp, concave_edges);
}

// ---------------------------------------------------------------------------------------------
// crafted labelings on the top side (z = 1) of the subdivided unit cube

// cell (i, j) of the top side of make_subdivided_cube(n) containing face f, or false
bool top_cell(const Mesh& m, Face f, int n, int& i, int& j)
{
  const Point c = face_centroid(m, f);
  if(std::abs(c.z() - 1.) > 1e-9)
    return false;
  i = int(std::floor(c.x() * n));
  j = int(std::floor(c.y() * n));
  return true;
}

template <class Predicate>
std::vector<std::size_t> relabel_top(const Mesh& m, int n, std::size_t label, Predicate in_region,
                                     std::vector<std::size_t> labels)
{
  for(Face f : m.faces())
  {
    int i, j;
    if(top_cell(m, f, n, i, j) && in_region(i, j))
      labels[std::size_t(f)] = label;
  }
  return labels;
}

std::size_t vertex_at(const Mesh& m, double x, double y, double z)
{
  for(Vertex v : m.vertices())
    if(CGAL::squared_distance(m.point(v), Point(x, y, z)) < 1e-18)
      return std::size_t(v);
  return Seg::NONE;
}

} // namespace

// =============================================================================================
// two-label chain / cycle solver

TEST(SegmentationTwoLabelChain, MatchesBruteForceOnChainsAndCycles)
{
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(0., 1.);
  PC::internal::Two_label_chain_solver solver;
  for(int trial = 0; trial < 400; ++trial)
  {
    const std::size_t n = 1 + trial % 12;
    const bool cycle = (trial / 12) % 2 == 1;
    std::vector<std::array<double, 2> > unary(n);
    std::vector<double> pairwise(n);
    for(std::size_t i = 0; i < n; ++i)
    {
      unary[i] = {{u(rng), u(rng)}};
      pairwise[i] = 0.6 * u(rng);
    }
    std::vector<unsigned char> labels(n);
    const double e = solver.solve(unary.data(), pairwise.data(), n, cycle, labels.data());
    EXPECT_NEAR(e, PC::internal::Two_label_chain_solver::energy(unary.data(), pairwise.data(), n, cycle, labels.data()),
                1e-12);
    double best = 1e300;
    std::vector<unsigned char> x(n);
    for(std::size_t mask = 0; mask < (std::size_t(1) << n); ++mask)
    {
      for(std::size_t i = 0; i < n; ++i)
        x[i] = static_cast<unsigned char>((mask >> i) & 1);
      best = std::min(best, PC::internal::Two_label_chain_solver::energy(unary.data(), pairwise.data(), n, cycle, x.data()));
    }
    EXPECT_NEAR(e, best, 1e-12) << "n=" << n << " cycle=" << cycle;
  }
}

TEST(SegmentationTwoLabelChain, CycleClosingTermIsPaid)
{
  // chain optimum 0,0,1,1 would cost 1 switch; on a cycle it needs 2 switches
  std::vector<std::array<double, 2> > unary = {{{0., 1.}}, {{0., 1.}}, {{1., 0.}}, {{1., 0.}}};
  std::vector<double> pairwise = {0.3, 0.3, 0.3, 0.3};
  std::vector<unsigned char> labels(4);
  PC::internal::Two_label_chain_solver solver;
  EXPECT_NEAR(solver.solve(unary.data(), pairwise.data(), 4, false, labels.data()), 0.3, 1e-12);
  EXPECT_NEAR(solver.solve(unary.data(), pairwise.data(), 4, true, labels.data()), 0.6, 1e-12);
  pairwise = {1.5, 1.5, 1.5, 1.5}; // switching twice (3) costs more than 2 wrong edges (2)
  EXPECT_NEAR(solver.solve(unary.data(), pairwise.data(), 4, true, labels.data()), 2., 1e-12);
  EXPECT_EQ(labels[0], labels[3]);
}

// =============================================================================================
// clean polycubes with their normal labeling

TEST(Segmentation, SubdividedCube)
{
  check_clean_polycube(make_subdivided_cube(6), {6, 8, 12});
}

TEST(Segmentation, CubeWithoutSubdivision)
{
  check_clean_polycube(make_subdivided_cube(1), {6, 8, 12});
}

TEST(Segmentation, RotatedBox)
{
  check_clean_polycube(make_rotated_box(8., 4), {6, 8, 12});
}

TEST(Segmentation, Sphere)
{
  check_clean_polycube(make_sphere(12), {6, 8, 12});
}

TEST(Segmentation, LShape)
{
  check_clean_polycube(make_l_shape(4), {8, 12, 18}, 1, 1);
}

TEST(Segmentation, Stepped)
{
  check_clean_polycube(make_stepped(3, 3), {10, 16, 24}, 1, 2);
}

TEST(Segmentation, BoxWithSquareHole)
{
  const Mesh m = make_box_with_hole(3);
  long chi = long(m.number_of_vertices()) - long(m.number_of_edges()) + long(m.number_of_faces());
  ASSERT_EQ(chi, 0); // genus 1
  check_clean_polycube(m, {10, 16, 24}, 2, 4);
  Seg seg(m, normal_labeling(m));
  std::size_t annuli = 0;
  for(std::size_t c = 0; c < seg.number_of_charts(); ++c)
  {
    if(seg.chart_number_of_boundary_loops(c) == 2)
    {
      ++annuli;
      EXPECT_EQ(PC::label_axis(seg.chart_label(c)), 2u); // top and bottom
      EXPECT_EQ(seg.chart_number_of_boundaries(c), 8u);
      EXPECT_EQ(seg.chart_neighbors(c).size(), 8u);
    }
  }
  EXPECT_EQ(annuli, 2u);
}

TEST(Segmentation, FaceLabelMapAndUpdate)
{
  Mesh m = make_l_shape(2);
  const std::vector<std::size_t> labels = normal_labeling(m);
  auto lmap = m.add_property_map<Face, int>("f:test_label", 0).first;
  for(Face f : m.faces())
    lmap[f] = int(labels[std::size_t(f)]);
  Seg a(m, lmap);
  Seg b(m, labels);
  EXPECT_EQ(a.number_of_charts(), b.number_of_charts());
  EXPECT_EQ(a.face_charts(), b.face_charts());
  // update() reuses the object: a constant labeling, then the normal labeling again
  a.update(std::vector<std::size_t>(m.number_of_faces(), 4));
  EXPECT_EQ(a.number_of_charts(), 1u);
  EXPECT_EQ(a.number_of_boundaries(), 0u);
  EXPECT_EQ(a.number_of_corners(), 0u);
  EXPECT_EQ(a.chart_number_of_boundary_loops(0), 0u);
  EXPECT_FALSE(a.is_valid());
  EXPECT_EQ(a.validity().charts_with_few_neighbors, 1u);
  check_invariants(m, a);
  a.update(lmap);
  EXPECT_EQ(a.face_charts(), b.face_charts());
  EXPECT_EQ(a.number_of_boundaries(), 18u);
  check_invariants(m, a);
}

TEST(Segmentation, PreconditionsThrow)
{
  Mesh m = make_subdivided_cube(2);
  Seg seg(m);
  EXPECT_THROW(seg.update(std::vector<std::size_t>(3, 0)), CGAL::Precondition_exception);
  EXPECT_THROW(seg.update(std::vector<std::size_t>(m.number_of_faces(), 6)), CGAL::Precondition_exception);
  Mesh open = make_subdivided_cube(2);
  CGAL::Euler::remove_face(open.halfedge(*open.faces().begin()), open);
  open.collect_garbage();
  EXPECT_THROW(Seg bad(open), CGAL::Precondition_exception);
}

// =============================================================================================
// crafted labelings: each rule reported by the right counter

TEST(Segmentation, OppositeLabelsAcrossAnEdge)
{
  const int n = 6;
  const Mesh m = make_subdivided_cube(n);
  std::vector<std::size_t> labels = normal_labeling(m);
  // one triangle in the middle of the top (+Z) side gets -Z
  for(Face f : m.faces())
  {
    int i, j;
    if(top_cell(m, f, n, i, j) && i == 3 && j == 3)
    {
      labels[std::size_t(f)] = PC::NEGATIVE_Z;
      break;
    }
  }
  Seg seg(m, labels);
  check_invariants(m, seg);
  const auto expected = brute_force_opposite_pairs(m, labels);
  EXPECT_EQ(expected.second, 3u);
  EXPECT_EQ(seg.validity().opposite_adjacencies, expected.first);
  EXPECT_EQ(seg.validity().opposite_edge_adjacencies, 3u);
  EXPECT_GT(seg.validity().opposite_adjacencies, 3u); // faces sharing only a vertex too
  EXPECT_FALSE(seg.is_valid());
  // the -Z boundary has no axis
  const PC::Monotonicity_analysis tp = PC::compute_turning_points(seg);
  std::size_t without_axis = 0;
  for(std::size_t b = 0; b < seg.number_of_boundaries(); ++b)
    if(!tp.boundaries[b].has_axis)
    {
      ++without_axis;
      EXPECT_TRUE(seg.boundary_has_opposite_labels(b));
    }
  EXPECT_EQ(without_axis, 1u);
}

TEST(Segmentation, OppositeLabelsAtAVertexOnly)
{
  const Mesh m = make_subdivided_cube(6);
  std::vector<std::size_t> labels = normal_labeling(m);
  const std::size_t v = vertex_at(m, 0.5, 0.5, 1.);
  ASSERT_NE(v, Seg::NONE);
  std::vector<std::size_t> ring;
  for(Face f : CGAL::faces_around_target(m.halfedge(Vertex(v)), m))
    ring.push_back(std::size_t(f));
  ASSERT_EQ(ring.size(), 6u);
  labels[ring[0]] = PC::POSITIVE_X;
  labels[ring[3]] = PC::NEGATIVE_X; // shares only v with ring[0]
  Seg seg(m, labels);
  check_invariants(m, seg);
  EXPECT_EQ(seg.validity().opposite_adjacencies, 1u);
  EXPECT_EQ(seg.validity().opposite_edge_adjacencies, 0u);
  EXPECT_EQ(brute_force_opposite_pairs(m, labels), std::make_pair(std::size_t(1), std::size_t(0)));
  ASSERT_EQ(seg.opposite_label_vertices().size(), 1u);
  EXPECT_EQ(seg.opposite_label_vertices()[0], v);
  EXPECT_FALSE(seg.is_valid());
}

TEST(Segmentation, ChartWithThreeNeighbours)
{
  // With only 6 labels, a chart with 3 neighbours around valence-3 corners needs an opposite pair
  // (its 3 neighbours are pairwise adjacent, so they use the 3 axes). Here: a -Z block at a top corner.
  const int n = 6;
  const Mesh m = make_subdivided_cube(n);
  const std::vector<std::size_t> labels =
    relabel_top(m, n, PC::NEGATIVE_Z, [](int i, int j) { return i >= 4 && j >= 4; }, normal_labeling(m));
  Seg seg(m, labels);
  check_invariants(m, seg);
  EXPECT_EQ(seg.number_of_charts(), 7u);
  EXPECT_EQ(seg.validity().charts_with_few_neighbors, 1u);
  std::size_t found = 0;
  for(std::size_t c = 0; c < seg.number_of_charts(); ++c)
    if(seg.chart_label(c) == PC::NEGATIVE_Z && seg.chart_area(c) < 0.5)
    {
      ++found;
      EXPECT_EQ(seg.chart_neighbors(c).size(), 3u);
      EXPECT_TRUE(seg.chart_has_few_neighbors(c));
      EXPECT_EQ(seg.chart_number_of_boundaries(c), 3u);
    }
  EXPECT_EQ(found, 1u);
  EXPECT_EQ(seg.validity().invalid_corners, 0u);
  EXPECT_EQ(seg.validity().corner_free_loops, 0u);
  EXPECT_GT(seg.validity().opposite_adjacencies, 0u);
}

TEST(Segmentation, ChartWithTwoNeighboursIsTheOnlyViolation)
{
  const int n = 8;
  const Mesh m = make_subdivided_cube(n);
  // a +X tongue entering the top side from its -Y edge
  const std::vector<std::size_t> labels =
    relabel_top(m, n, PC::POSITIVE_X, [](int i, int j) { return (i == 3 || i == 4) && j <= 3; }, normal_labeling(m));
  Seg seg(m, labels);
  check_invariants(m, seg);
  const PC::Segmentation_validity& v = seg.validity();
  EXPECT_FALSE(v.valid);
  EXPECT_EQ(v.charts_with_few_neighbors, 1u);
  EXPECT_EQ(v.opposite_adjacencies, 0u);
  EXPECT_EQ(v.invalid_corners, 0u);
  EXPECT_EQ(v.corner_free_loops, 0u);
  EXPECT_EQ(seg.number_of_charts(), 7u);
  EXPECT_EQ(seg.number_of_corners(), 10u);
}

TEST(Segmentation, ValenceFourCorner)
{
  const int n = 8;
  const Mesh m = make_subdivided_cube(n);
  std::vector<std::size_t> labels = normal_labeling(m);
  labels = relabel_top(m, n, PC::POSITIVE_Y, [n](int i, int j) { return i < n / 2 && j >= n / 2; }, labels);
  labels = relabel_top(m, n, PC::POSITIVE_X, [n](int i, int j) { return i >= n / 2 && j < n / 2; }, labels);
  Seg seg(m, labels);
  check_invariants(m, seg);
  const std::size_t centre = vertex_at(m, 0.5, 0.5, 1.);
  ASSERT_NE(centre, Seg::NONE);
  EXPECT_EQ(seg.vertex_valence(centre), 4u);
  EXPECT_TRUE(seg.is_corner(centre));
  const PC::Segmentation_validity& v = seg.validity();
  EXPECT_EQ(v.invalid_corners, 1u);
  ASSERT_EQ(v.corner_valence_histogram.count(4), 1u);
  EXPECT_EQ(v.corner_valence_histogram.at(4), 1u);
  EXPECT_EQ(v.opposite_adjacencies, 0u);
  EXPECT_EQ(v.corner_free_loops, 0u);
  EXPECT_FALSE(v.valid);
  // the two +Z quadrants touch only at the centre: two charts
  std::size_t plus_z = 0;
  for(std::size_t c = 0; c < seg.number_of_charts(); ++c)
    plus_z += seg.chart_label(c) == PC::POSITIVE_Z ? 1 : 0;
  EXPECT_EQ(plus_z, 2u);
}

TEST(Segmentation, CornerFreeLoop)
{
  const int n = 8;
  const Mesh m = make_subdivided_cube(n);
  const std::vector<std::size_t> labels = relabel_top(
    m, n, PC::POSITIVE_X, [](int i, int j) { return i >= 3 && i <= 5 && j >= 2 && j <= 5; }, normal_labeling(m));
  Seg seg(m, labels);
  check_invariants(m, seg);
  const PC::Segmentation_validity& v = seg.validity();
  EXPECT_EQ(v.corner_free_loops, 1u);
  EXPECT_EQ(v.opposite_adjacencies, 0u);
  EXPECT_EQ(v.invalid_corners, 0u);
  EXPECT_EQ(v.charts_with_few_neighbors, 1u); // the island has a single neighbour
  EXPECT_EQ(seg.number_of_charts(), 7u);
  EXPECT_EQ(seg.number_of_boundaries(), 13u);
  std::size_t loop = Seg::NONE;
  for(std::size_t b = 0; b < seg.number_of_boundaries(); ++b)
    if(seg.boundary_is_loop(b))
      loop = b;
  ASSERT_NE(loop, Seg::NONE);
  EXPECT_EQ(seg.boundary_halfedges(loop).size(), 2u * (3 + 4));
  EXPECT_EQ(seg.boundary_source_corner(loop), Seg::NONE);
  for(std::size_t c = 0; c < seg.number_of_charts(); ++c)
  {
    if(seg.chart_label(c) == PC::POSITIVE_Z)
      EXPECT_EQ(seg.chart_number_of_boundary_loops(c), 2u); // annulus
    else
      EXPECT_EQ(seg.chart_number_of_boundary_loops(c), 1u);
  }
  // a closed loop always reverses along its axis: two turning points on the loop, none elsewhere
  const PC::Monotonicity_analysis tp = PC::compute_turning_points(seg);
  EXPECT_EQ(tp.number_of_non_monotone_boundaries, 1u);
  EXPECT_FALSE(tp.boundaries[loop].is_monotone);
  EXPECT_EQ(tp.boundaries[loop].number_of_segments, 2u);
  ASSERT_EQ(tp.number_of_turning_points(), 2u);
  for(const PC::Turning_point& t : tp.turning_points)
    EXPECT_EQ(t.boundary, loop);
}

// =============================================================================================
// turning points

TEST(SegmentationTurningPoints, ZigZagBoundary)
{
  const int n = 12;
  const double h = 1. / n;
  const Mesh m = make_subdivided_cube(n);
  // +X grows onto the top side: a strip along x = 1, a bar going -x at y in [5h, 7h] and a hook
  // hanging from it towards -y. The +X / +Z boundary goes +y from y = 0 to 5h, back -y to 2h, then
  // +y to 1: two turning points, one on the run y = 5h (x in [8h, 10h]), one on y = 2h (x in [6h, 8h]).
  auto region = [](int i, int j) {
    return i >= 10 || (i >= 6 && i <= 9 && (j == 5 || j == 6)) || (i >= 6 && i <= 7 && j >= 2 && j <= 4);
  };
  const std::vector<std::size_t> labels = relabel_top(m, n, PC::POSITIVE_X, region, normal_labeling(m));
  Seg seg(m, labels);
  check_invariants(m, seg);
  EXPECT_TRUE(seg.is_valid()) << seg.validity();
  EXPECT_EQ(seg.number_of_charts(), 6u);

  const PC::Monotonicity_analysis tp = PC::compute_turning_points(seg);
  EXPECT_EQ(tp.number_of_non_monotone_boundaries, 1u);
  ASSERT_EQ(tp.number_of_turning_points(), 2u);
  std::size_t zig = tp.turning_points[0].boundary;
  EXPECT_EQ(tp.boundaries[zig].number_of_segments, 3u);
  std::set<std::size_t> labels_of_zig = {seg.chart_label(seg.boundary_left_chart(zig)),
                                         seg.chart_label(seg.boundary_right_chart(zig))};
  EXPECT_EQ(labels_of_zig, (std::set<std::size_t>{PC::POSITIVE_X, PC::POSITIVE_Z}));
  EXPECT_EQ(std::abs(tp.boundaries[zig].axis[1]), 1.);
  bool on_first = false, on_second = false;
  for(const PC::Turning_point& t : tp.turning_points)
  {
    EXPECT_EQ(t.boundary, zig);
    EXPECT_EQ(t.left_chart, seg.boundary_left_chart(zig));
    EXPECT_EQ(t.right_chart, seg.boundary_right_chart(zig));
    EXPECT_EQ(seg.point(t.vertex), t.position);
    EXPECT_NEAR(t.position[2], 1., 1e-12);
    const double x = t.position[0], y = t.position[1];
    if(std::abs(y - 5 * h) < 1e-9 && x > 8 * h - 1e-9 && x < 10 * h + 1e-9)
      on_first = true;
    if(std::abs(y - 2 * h) < 1e-9 && x > 6 * h - 1e-9 && x < 8 * h + 1e-9)
      on_second = true;
  }
  EXPECT_TRUE(on_first);
  EXPECT_TRUE(on_second);
  // signs: the three edges going back (-y) have the opposite sign of the first edge
  const PC::Index_range hs = seg.boundary_halfedges(zig);
  int back = 0, forth = 0;
  for(std::size_t i = 0; i < hs.size(); ++i)
  {
    const auto& p = seg.point(seg.halfedge_source(hs[i]));
    const auto& q = seg.point(seg.halfedge_target(hs[i]));
    const double dy = (q[1] - p[1]) * tp.boundaries[zig].axis[1];
    const int sign = tp.edge_signs[tp.boundaries[zig].first_edge + i];
    if(std::abs(dy) > 1e-12)
    {
      EXPECT_EQ(sign, dy > 0 ? 1 : -1) << "edge " << i;
      (dy > 0 ? forth : back)++;
    }
  }
  EXPECT_EQ(std::min(back, forth), 3); // 3 edges from y = 5h down to 2h

  // writing them
  const std::string xyz = "test_segmentation_turning_points.xyz", ply = "test_segmentation_turning_points.ply";
  ASSERT_TRUE(PC::write_turning_points_xyz(xyz, tp));
  ASSERT_TRUE(PC::write_turning_points_ply(ply, tp));
  std::ifstream in(xyz);
  std::string line;
  std::size_t lines = 0;
  while(std::getline(in, line))
    ++lines;
  EXPECT_EQ(lines, 2u);
  std::ifstream pin(ply);
  std::getline(pin, line);
  EXPECT_EQ(line, "ply");
  std::remove(xyz.c_str());
  std::remove(ply.c_str());
}

TEST(SegmentationTurningPoints, OneEdgeBacktrackIsSmoothedOutByThePairwiseTerm)
{
  // Same construction as the zig-zag, but the boundary goes back by one edge only (y = 5h -> 4h).
  // Gain of a negative label there: |e|/mean|e| * (U(+) - U(-)) = 0.879 * 0.915 = 0.80; cost of the
  // two joints at right angles: 2 * exp(-1/2 (1/1.2)^2) = 1.41. So no turning point with the
  // paper's sigmas; with a tiny pairwise sigma the joints are cheap and the backtrack shows.
  const int n = 12;
  const Mesh m = make_subdivided_cube(n);
  auto region = [](int i, int j) { return i >= 10 || (i >= 7 && i <= 9 && j == 5) || (i == 7 && j == 4); };
  const std::vector<std::size_t> labels = relabel_top(m, n, PC::POSITIVE_X, region, normal_labeling(m));
  Seg seg(m, labels);
  check_invariants(m, seg);
  EXPECT_TRUE(seg.is_valid()) << seg.validity();
  EXPECT_EQ(PC::compute_turning_points(seg).number_of_turning_points(), 0u);
  EXPECT_EQ(PC::compute_turning_points(seg, PC::parameters::energy_weighting(PC::Energy_weighting::NONE))
              .number_of_turning_points(), 0u);
  const PC::Monotonicity_analysis sharp =
    PC::compute_turning_points(seg, PC::parameters::turning_point_pairwise_sigma(0.3));
  EXPECT_EQ(sharp.number_of_turning_points(), 2u);
  EXPECT_EQ(sharp.number_of_non_monotone_boundaries, 1u);
}

TEST(SegmentationTurningPoints, StaircaseBoundaryIsMonotone)
{
  // a staircase (edges alternating along and across the axis) never goes back: no turning point
  const int n = 12;
  const Mesh m = make_subdivided_cube(n);
  const std::vector<std::size_t> labels =
    relabel_top(m, n, PC::POSITIVE_X, [](int i, int j) { return i >= 11 - j / 2; }, normal_labeling(m));
  Seg seg(m, labels);
  check_invariants(m, seg);
  EXPECT_TRUE(seg.is_valid()) << seg.validity();
  const PC::Monotonicity_analysis tp = PC::compute_turning_points(seg);
  EXPECT_EQ(tp.number_of_turning_points(), 0u);
  // both weightings and other sigmas agree here
  EXPECT_EQ(PC::compute_turning_points(seg, PC::parameters::energy_weighting(PC::Energy_weighting::NONE))
              .number_of_turning_points(), 0u);
  EXPECT_EQ(PC::compute_turning_points(seg, PC::parameters::turning_point_unary_sigma(0.5,
                                              PC::parameters::turning_point_pairwise_sigma(1.0)))
              .number_of_turning_points(), 0u);
}

TEST(SegmentationTurningPoints, SigmaMustBePositive)
{
  const Mesh m = make_subdivided_cube(2);
  Seg seg(m, normal_labeling(m));
  EXPECT_THROW(PC::compute_turning_points(seg, PC::parameters::turning_point_unary_sigma(0.)),
               CGAL::Precondition_exception);
}

// =============================================================================================
// real mesh and timing

TEST(Segmentation, BunnyNormalLabeling)
{
  const std::string path = std::string(POLYCUBE_SHARED_DIR) + "/data/meshes/bunny.off";
  std::ifstream in(path);
  if(!in)
    GTEST_SKIP() << "mesh not found: " << path;
  Mesh m;
  ASSERT_TRUE(bool(in >> m));
  ASSERT_GT(m.number_of_faces(), 0u);
  const std::vector<std::size_t> labels = normal_labeling(m);
  Seg seg(m, labels);
  check_invariants(m, seg);
  const PC::Monotonicity_analysis tp = PC::compute_turning_points(seg);
  EXPECT_EQ(tp.boundaries.size(), seg.number_of_boundaries());
  std::size_t signs = 0;
  for(std::size_t b = 0; b < seg.number_of_boundaries(); ++b)
    signs += seg.boundary_halfedges(b).size();
  EXPECT_EQ(tp.edge_signs.size(), signs);
  for(const PC::Turning_point& t : tp.turning_points)
  {
    EXPECT_FALSE(tp.boundaries[t.boundary].is_monotone);
    EXPECT_FALSE(seg.is_corner(t.vertex));
  }

  CGAL::Real_timer timer;
  CGAL::Timer cpu; // process CPU time: the machine is shared, wall time varies with the load
  const int runs = 50;
  timer.start();
  cpu.start();
  for(int r = 0; r < runs; ++r)
    seg.update(labels);
  timer.stop();
  cpu.stop();
  const double update_ms = 1000. * timer.time() / runs, update_cpu_ms = 1000. * cpu.time() / runs;
  timer.reset();
  timer.start();
  PC::Monotonicity_analysis tp2;
  for(int r = 0; r < runs; ++r)
    PC::compute_turning_points(seg, tp2);
  timer.stop();
  std::cout << "[ bunny    ] " << m.number_of_faces() << " faces, " << seg.number_of_charts() << " charts, "
            << seg.number_of_corners() << " corners, " << seg.number_of_boundaries() << " boundaries, "
            << tp.number_of_turning_points() << " turning points; " << seg.validity() << "\n"
            << "[ timing   ] update(): " << update_ms << " ms wall, " << update_cpu_ms << " ms CPU; compute_turning_points(): "
            << 1000. * timer.time() / runs << " ms" << std::endl;
}

TEST(Segmentation, SharedMeshesNormalLabelingInvariants)
{
  const std::string dir = std::string(POLYCUBE_SHARED_DIR) + "/data/meshes";
  if(!std::filesystem::is_directory(dir))
    GTEST_SKIP() << "folder not found: " << dir;
  std::vector<std::string> files;
  for(const auto& e : std::filesystem::directory_iterator(dir))
    if(e.path().extension() == ".off")
      files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  ASSERT_FALSE(files.empty());
  for(const std::string& file : files)
  {
    SCOPED_TRACE(file);
    std::ifstream in(file);
    Mesh m;
    ASSERT_TRUE(bool(in >> m));
    Seg seg(m, normal_labeling(m));
    check_invariants(m, seg);
    const PC::Monotonicity_analysis tp = PC::compute_turning_points(seg);
    ASSERT_EQ(tp.boundaries.size(), seg.number_of_boundaries());
    std::size_t non_monotone = 0;
    for(const PC::Boundary_monotonicity& b : tp.boundaries)
      non_monotone += b.is_monotone ? 0 : 1;
    EXPECT_EQ(non_monotone, tp.number_of_non_monotone_boundaries);
    std::cout << "[ mesh     ] " << std::filesystem::path(file).filename().string() << ": " << m.number_of_faces()
              << " faces, " << seg.number_of_charts() << " charts, " << seg.number_of_corners() << " corners, "
              << tp.number_of_turning_points() << " turning points" << std::endl;
  }
}

TEST(Segmentation, UpdateTiming50k)
{
  const Mesh m = make_sphere(65); // 50700 faces
  std::vector<std::size_t> labels = normal_labeling(m);
  Seg seg(m, labels);
  check_invariants(m, seg);
  // a noisier labeling too: every 7th face relabelled to a neighbouring axis
  std::vector<std::size_t> noisy = labels;
  for(std::size_t f = 0; f < noisy.size(); f += 7)
    noisy[f] = (noisy[f] + 2) % 6;
  CGAL::Real_timer timer;
  CGAL::Timer cpu;
  const int runs = 50;
  double t[2], c[2];
  for(int k = 0; k < 2; ++k)
  {
    timer.reset();
    cpu.reset();
    timer.start();
    cpu.start();
    for(int r = 0; r < runs; ++r)
      seg.update(k == 0 ? labels : noisy);
    timer.stop();
    cpu.stop();
    t[k] = 1000. * timer.time() / runs;
    c[k] = 1000. * cpu.time() / runs;
  }
  check_invariants(m, seg);
  std::cout << "[ timing   ] " << m.number_of_faces() << " faces: update() " << t[0] << " ms wall / " << c[0]
            << " ms CPU (6 charts), " << t[1] << " ms wall / " << c[1] << " ms CPU (noisy, " << seg.number_of_charts()
            << " charts)" << std::endl;
}

// ---------------------------------------------------------------------------------------------
// best axis orientation

namespace {

// the largest deviation from an axis of the rotated unit normals of `m`: 1 - max_i |(R n)_i|
double max_axis_deviation(const Mesh& m, const PC::Axis_orientation& o)
{
  double worst = 0.;
  for(Face f : m.faces())
  {
    const Vector n = CGAL::Polygon_mesh_processing::compute_face_normal(f, m);
    const std::array<double, 3> r = o.rotate({{n.x(), n.y(), n.z()}});
    worst = std::max(worst, 1. - std::max({std::abs(r[0]), std::abs(r[1]), std::abs(r[2])}));
  }
  return worst;
}

} // namespace

TEST(AxisOrientation, AnAxisAlignedBoxKeepsItsAxes)
{
  const Mesh box = make_box(3, 2, 1, 2);
  const PC::Axis_orientation o = PC::best_axis_orientation(box);
  EXPECT_NEAR(o.input_misalignment, 1., 1e-12);
  EXPECT_NEAR(o.misalignment, 1., 1e-12);
  EXPECT_EQ(o.gain(), 0.);
  EXPECT_NEAR(o.angle, 0., 1e-9);
  for(std::size_t i = 0; i < 3; ++i)
    for(std::size_t j = 0; j < 3; ++j)
      EXPECT_NEAR(o.rotation[i][j], i == j ? 1. : 0., 1e-12);
}

TEST(AxisOrientation, UndoesTheRotationOfABox)
{
  for(double angle : {10., 30., 40.})
  {
    SCOPED_TRACE(angle);
    const Mesh m = make_rotated_box(angle, 2);
    const PC::Axis_orientation o = PC::best_axis_orientation(m);
    EXPECT_GT(o.input_misalignment, 1.05);
    EXPECT_NEAR(o.misalignment, 1., 1e-9);
    EXPECT_NEAR(o.gain(), 1., 1e-8);
    // below 45 degrees the rotation of smallest angle is the inverse of the one applied
    EXPECT_NEAR(o.angle, angle, 1e-4);
    EXPECT_LT(max_axis_deviation(m, o), 1e-9);
    // a rotation: orthonormal, of determinant 1, undone by rotate_back()
    for(std::size_t i = 0; i < 3; ++i)
      for(std::size_t j = 0; j < 3; ++j)
      {
        double d = 0.;
        for(std::size_t k = 0; k < 3; ++k)
          d += o.rotation[i][k] * o.rotation[j][k];
        EXPECT_NEAR(d, i == j ? 1. : 0., 1e-12);
      }
    const auto& r = o.rotation;
    EXPECT_NEAR(r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1]) - r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0]) +
                  r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]),
                1., 1e-12);
    const std::array<double, 3> p{{0.3, -1.2, 2.5}}, q = o.rotate_back(o.rotate(p));
    for(std::size_t i = 0; i < 3; ++i)
      EXPECT_NEAR(q[i], p[i], 1e-12);
    // deterministic
    const PC::Axis_orientation again = PC::best_axis_orientation(m);
    EXPECT_EQ(again.rotation, o.rotation);
    EXPECT_EQ(again.misalignment, o.misalignment);
  }
}

TEST(AxisOrientation, ReturnsTheSmallestOfTheEquivalentRotations)
{
  // 60 degrees about Z is 30 degrees back from the next quarter turn
  Mesh m = make_box(3, 2, 1, 1);
  rotate(m, 60., Vector(0, 0, 1), Point(0, 0, 0));
  const PC::Axis_orientation o = PC::best_axis_orientation(m);
  EXPECT_NEAR(o.angle, 30., 1e-4);
  EXPECT_NEAR(o.misalignment, 1., 1e-9);
  EXPECT_NEAR(o.rotation[2][2], 1., 1e-9); // about Z
  EXPECT_LT(max_axis_deviation(m, o), 1e-9);
  // the vertex_point_map named parameter: the input's own points give the same orientation
  const PC::Axis_orientation p =
    PC::best_axis_orientation(m, CGAL::parameters::vertex_point_map(get(CGAL::vertex_point, m)));
  EXPECT_EQ(p.rotation, o.rotation);
}
