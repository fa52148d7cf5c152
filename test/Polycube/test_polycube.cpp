// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// Tests of the deformation stage: tetrahedral mesh preparation, Eq. 4 (polycube_deformation.h),
// the exact PolyCube (exact_polycube.h) and the surface map metrics (surface_metrics.h).

#include "test_shapes.h"

#include <CGAL/Polycube/exact_polycube.h>
#include <CGAL/Polycube/polycube_chart_defects.h>
#include <CGAL/Polycube/polycube_candidates.h>
#include <CGAL/Polycube/polycube_deformation.h>
#include <CGAL/Polycube/surface_metrics.h>

#include <CGAL/boost/graph/IO/OFF.h>

#include <gtest/gtest.h>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/global_control.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <map>
#include <set>
#include <vector>

namespace PC = CGAL::Polycube;
using namespace Polycube_test;

namespace {

typedef std::array<double, 3> V3;

void surface_arrays(const Mesh& m, std::vector<V3>& pts, std::vector<PC::internal::Tri>& tris)
{
  PC::internal::extract_surface(m, pts, tris, CGAL::parameters::default_values());
}

std::vector<V3> mesh_points(const Mesh& m)
{
  std::vector<V3> p;
  std::vector<PC::internal::Tri> t;
  surface_arrays(m, p, t);
  return p;
}

double diagonal(const Mesh& m)
{
  const std::vector<V3> p = mesh_points(m);
  return PC::internal::bbox_diagonal(p, p.size());
}

// every chart planar, every triangle axis-aligned along its label, no inverted element
void expect_exact_polycube(const Mesh& m, const std::vector<std::size_t>& labels, const PC::Polycube_result& r)
{
  const double diag = diagonal(m);
  ASSERT_EQ(r.polycube_points.size(), r.tets.points.size());
  EXPECT_LE(r.max_planarity_deviation, 1e-9);
  EXPECT_EQ(r.flipped_tetrahedra, 0u);
  EXPECT_EQ(r.flipped_triangles, 0u);
  EXPECT_EQ(r.order_violations, 0u);
  EXPECT_EQ(PC::internal::count_inverted_tetrahedra(r.tets, r.polycube_points), 0u);
  std::vector<V3> p;
  std::vector<PC::internal::Tri> tris;
  surface_arrays(m, p, tris);
  const PC::internal::Chart_decomposition cd = PC::internal::compute_charts(tris, labels);
  // recompute the planarity independently, per chart
  for(std::size_t c = 0; c < cd.chart_label.size(); ++c)
  {
    const std::size_t a = PC::label_axis(cd.chart_label[c]);
    double lo = 1e300, hi = -1e300;
    for(std::size_t v : cd.chart_vertices[c])
    {
      lo = std::min(lo, r.polycube_points[v][a]);
      hi = std::max(hi, r.polycube_points[v][a]);
    }
    EXPECT_LE(hi - lo, 1e-9 * diag) << "chart " << c;
  }
  const std::vector<V3>& q = r.polycube_points;
  std::size_t not_aligned = 0;
  for(std::size_t f = 0; f < tris.size(); ++f)
  {
    const V3 n = PC::internal::cross3(PC::internal::sub3(q[tris[f][1]], q[tris[f][0]]),
                                      PC::internal::sub3(q[tris[f][2]], q[tris[f][0]]));
    const std::size_t a = PC::label_axis(labels[f]);
    const double len = PC::internal::norm3(n);
    if(!(len > 0.) || n[a] * PC::label_sign(labels[f]) < len * (1. - 1e-9))
      ++not_aligned;
  }
  EXPECT_EQ(not_aligned, 0u);
  for(const std::string& w : r.warnings)
    ADD_FAILURE() << "warning: " << w;
}

// sign of (plane of chart A - plane of chart B) for every pair of charts of the same axis, on
// positions p, for pairs whose input planes differ by more than tol
std::map<std::pair<std::size_t, std::size_t>, int> chart_order(const PC::internal::Chart_decomposition& cd,
                                                               const std::vector<V3>& p)
{
  std::map<std::pair<std::size_t, std::size_t>, int> order;
  const std::size_t nc = cd.chart_label.size();
  for(std::size_t i = 0; i < nc; ++i)
    for(std::size_t j = 0; j < nc; ++j)
    {
      const std::size_t a = PC::label_axis(cd.chart_label[i]);
      if(i == j || a != PC::label_axis(cd.chart_label[j]))
        continue;
      const double zi = p[cd.chart_vertices[i][0]][a], zj = p[cd.chart_vertices[j][0]][a];
      order[std::make_pair(i, j)] = (zi > zj + 1e-6) ? 1 : (zi < zj - 1e-6 ? -1 : 0);
    }
  return order;
}

} // namespace

TEST(PolycubeDeformation, TetMeshPreparation)
{
  const Mesh m = make_l_shape(2);
  std::vector<V3> pts;
  std::vector<PC::internal::Tri> tris;
  surface_arrays(m, pts, tris);
  PC::Tetrahedral_mesh tm = PC::tetrahedralize_surface(pts, tris, "");
  double vol0 = 0.;
  for(const auto& t : tm.tetrahedra)
    vol0 += PC::internal::signed_volume6(tm.points[t[0]], tm.points[t[1]], tm.points[t[2]], tm.points[t[3]]);
  const PC::internal::Tet_preparation_statistics st = PC::internal::prepare_tetrahedral_mesh(tm, tris);
  EXPECT_GT(st.split_edges + st.split_tetrahedra, 0u); // a CDT of a coarse box has such edges
  EXPECT_EQ(PC::internal::count_inverted_tetrahedra(tm, tm.points), 0u);
  double vol1 = 0.;
  for(const auto& t : tm.tetrahedra)
    vol1 += PC::internal::signed_volume6(tm.points[t[0]], tm.points[t[1]], tm.points[t[2]], tm.points[t[3]]);
  EXPECT_NEAR(vol0, vol1, 1e-9 * vol0);
  EXPECT_NEAR(vol1 / 6., 3., 1e-9);
  std::set<std::uint64_t> surface_edges;
  std::set<PC::internal::Tri> facets;
  for(const auto& t : tris)
  {
    facets.insert(PC::internal::sorted_triple(t[0], t[1], t[2]));
    for(int k = 0; k < 3; ++k)
      surface_edges.insert(PC::internal::edge_key(t[k], t[(k + 1) % 3]));
  }
  std::size_t bad_edges = 0, bad_tets = 0, facets_found = 0;
  for(const auto& t : tm.tetrahedra)
  {
    for(const auto& e : PC::internal::tet_edges)
      if(t[e[0]] < tm.number_of_surface_points && t[e[1]] < tm.number_of_surface_points &&
         surface_edges.count(PC::internal::edge_key(t[e[0]], t[e[1]])) == 0)
        ++bad_edges;
    int nf = 0;
    for(const auto& f : PC::internal::tet_facets)
      nf += facets.count(PC::internal::sorted_triple(t[f[0]], t[f[1]], t[f[2]])) ? 1 : 0;
    facets_found += std::size_t(nf);
    std::size_t surface_vertices = 0;
    for(std::size_t v : t)
      surface_vertices += v < tm.number_of_surface_points ? 1 : 0;
    if(nf > 1 || surface_vertices == 4)
      ++bad_tets;
  }
  EXPECT_EQ(bad_edges, 0u);
  EXPECT_EQ(bad_tets, 0u);
  EXPECT_EQ(facets_found, tris.size()); // the boundary is still exactly the input surface
}

// a triangular bipyramid made of two tetrahedra: each has three surface facets, and the facet
// between them has three surface points (flat on the chart plane when its points lie on one
// chart). It is split at its centroid into six tetrahedra, each with one surface facet.
TEST(PolycubeDeformation, TetMeshPreparationSplitsFacetsOfSurfacePoints)
{
  const double s3 = std::sqrt(3.) / 2.;
  PC::Tetrahedral_mesh tm;
  tm.points = {V3{{1., 0., 0.}}, V3{{-0.5, s3, 0.}}, V3{{-0.5, -s3, 0.}}, V3{{0., 0., 1.}}, V3{{0., 0., -1.}}};
  tm.number_of_surface_points = 5;
  tm.tetrahedra = {{{0, 1, 2, 3}}, {{0, 2, 1, 4}}};
  const std::vector<PC::internal::Tri> tris{{{0, 1, 3}}, {{1, 2, 3}}, {{2, 0, 3}}, {{1, 0, 4}}, {{2, 1, 4}}, {{0, 2, 4}}};
  auto volume6 = [&]() {
    double v = 0.;
    for(const auto& t : tm.tetrahedra)
      v += PC::internal::signed_volume6(tm.points[t[0]], tm.points[t[1]], tm.points[t[2]], tm.points[t[3]]);
    return v;
  };
  const double vol0 = volume6();
  ASSERT_EQ(PC::internal::count_inverted_tetrahedra(tm, tm.points), 0u);
  const PC::internal::Tet_preparation_statistics st = PC::internal::prepare_tetrahedral_mesh(tm, tris);
  EXPECT_EQ(st.split_edges, 0u);
  EXPECT_EQ(st.split_tetrahedra, 2u);
  EXPECT_EQ(st.split_facets, 1u);
  ASSERT_EQ(tm.points.size(), 6u);
  EXPECT_NEAR(tm.points[5][0], 0., 1e-12); // the centroid of the facet (0, 1, 2)
  EXPECT_NEAR(tm.points[5][2], 0., 1e-12);
  ASSERT_EQ(tm.tetrahedra.size(), 6u);
  EXPECT_EQ(PC::internal::count_inverted_tetrahedra(tm, tm.points), 0u);
  EXPECT_NEAR(volume6(), vol0, 1e-12);
  std::set<PC::internal::Tri> facets;
  for(const auto& t : tris)
    facets.insert(PC::internal::sorted_triple(t[0], t[1], t[2]));
  std::size_t found = 0;
  for(const auto& t : tm.tetrahedra)
  {
    std::size_t surface_vertices = 0, surface_facets = 0;
    for(std::size_t v : t)
      surface_vertices += v < tm.number_of_surface_points ? 1 : 0;
    for(const auto& f : PC::internal::tet_facets)
      surface_facets += facets.count(PC::internal::sorted_triple(t[f[0]], t[f[1]], t[f[2]]));
    EXPECT_EQ(surface_vertices, 3u);
    EXPECT_EQ(surface_facets, 1u);
    found += surface_facets;
  }
  EXPECT_EQ(found, tris.size()); // the boundary is still exactly the surface
}

TEST(PolycubeDeformation, Eq4WithIdentityRotationsReturnsTheInput)
{
  const Mesh m = make_sphere(4);
  std::vector<V3> pts;
  std::vector<PC::internal::Tri> tris;
  surface_arrays(m, pts, tris);
  PC::Tetrahedral_mesh tm = PC::tetrahedralize_surface(pts, tris, "q2.0");
  PC::internal::prepare_tetrahedral_mesh(tm, tris);
  PC::Polycube_deformation def(tm, tris, normal_labeling(m));
  const std::vector<V3> u = def.solve(0.);
  double err = 0.;
  for(std::size_t i = 0; i < u.size(); ++i)
    for(int c = 0; c < 3; ++c)
      err = std::max(err, std::abs(u[i][c] - tm.points[i][c]));
  EXPECT_LT(err, 1e-9);
  // with soft planarity terms the identity is no longer the minimum (the sphere is not flat)
  const std::vector<V3> w = def.solve(1.);
  double moved = 0.;
  for(std::size_t i = 0; i < w.size(); ++i)
    moved = std::max(moved, std::abs(w[i][0] - tm.points[i][0]));
  EXPECT_GT(moved, 1e-3);
}

TEST(PolycubeDeformation, ApproximatePolycubeImprovesAlignment)
{
  const Mesh m = make_sphere(6);
  const PC::Polycube_deformation_result r = PC::compute_polycube_deformation(m, normal_labeling(m));
  EXPECT_GE(r.iterations, 1u);
  EXPECT_LT(r.misalignment, 0.5 * r.initial_misalignment);
  EXPECT_EQ(PC::internal::count_inverted_tetrahedra(r.tets, r.points), 0u);
}

TEST(PolycubeDeformation, BadLabelsThrow)
{
  const Mesh m = make_subdivided_cube(2);
  std::vector<std::size_t> labels = normal_labeling(m);
  labels.pop_back();
  EXPECT_THROW(PC::compute_exact_polycube(m, labels), PC::Deformation_error);
  labels = normal_labeling(m);
  labels[0] = 7;
  EXPECT_THROW(PC::compute_exact_polycube(m, labels), PC::Deformation_error);
}

TEST(ExactPolycube, CubeIsItselfUpToScale)
{
  const Mesh m = make_subdivided_cube(4);
  const std::vector<std::size_t> labels = normal_labeling(m);
  const PC::Polycube_result r = PC::compute_exact_polycube(m, labels);
  expect_exact_polycube(m, labels, r);
  const std::vector<V3> p = mesh_points(m);
  // best similarity without rotation: q = s p + t (s from the extents along x)
  double plo = 1e300, phi = -1e300, qlo = 1e300, qhi = -1e300;
  for(std::size_t i = 0; i < p.size(); ++i)
  {
    plo = std::min(plo, p[i][0]);
    phi = std::max(phi, p[i][0]);
    qlo = std::min(qlo, r.polycube_points[i][0]);
    qhi = std::max(qhi, r.polycube_points[i][0]);
  }
  const double s = (qhi - qlo) / (phi - plo);
  EXPECT_GT(s, 0.5);
  V3 t{{0., 0., 0.}};
  for(std::size_t i = 0; i < p.size(); ++i)
    for(int c = 0; c < 3; ++c)
      t[c] += (r.polycube_points[i][c] - s * p[i][c]) / double(p.size());
  double err = 0.;
  for(std::size_t i = 0; i < p.size(); ++i)
    for(int c = 0; c < 3; ++c)
      err = std::max(err, std::abs(r.polycube_points[i][c] - s * p[i][c] - t[c]));
  EXPECT_LT(err, 1e-6);
}

TEST(ExactPolycube, SphereWithNormalLabeling)
{
  const Mesh m = make_sphere(8);
  const std::vector<std::size_t> labels = normal_labeling(m);
  const PC::Polycube_result r = PC::compute_exact_polycube(m, labels);
  expect_exact_polycube(m, labels, r);
  EXPECT_EQ(r.charts, 6u);
  const PC::Surface_map_metrics mm = PC::compute_surface_map_metrics(m, r.polycube_points, labels);
  EXPECT_EQ(mm.flipped_triangles, 0u);
  EXPECT_GE(mm.angle_distortion, 1.);
  EXPECT_LT(mm.angle_distortion, 1.5);
  EXPECT_GT(mm.stretch_efficiency, 0.5);
  EXPECT_LE(mm.stretch_efficiency, 1.);
}

// the untangling stops at its (deterministic) work limit, says so, and gives the same result twice
TEST(ExactPolycube, UntanglingWorkLimitIsDeterministic)
{
  const Mesh m = make_sphere(8);
  const std::vector<std::size_t> labels = normal_labeling(m);
  const auto np = PC::parameters::untangling_work_limit(2000.);
  const PC::Polycube_result a = PC::compute_exact_polycube(m, labels, np);
  const PC::Polycube_result b = PC::compute_exact_polycube(m, labels, np);
  ASSERT_GT(a.flipped_tetrahedra_before_untangling + a.flipped_triangles_before_untangling, 0u);
  EXPECT_TRUE(a.untangling_work_limit_reached);
  EXPECT_FALSE(a.untangling_time_limit_reached);
  EXPECT_NE(std::find_if(a.warnings.begin(), a.warnings.end(),
                         [](const std::string& w) { return w.find("work limit") != std::string::npos; }),
            a.warnings.end());
  EXPECT_EQ(a.polycube_points, b.polycube_points);
  EXPECT_EQ(a.labels, b.labels);
  // without the limit the same input is fully untangled (SphereWithNormalLabeling)
  const PC::Polycube_result c = PC::compute_exact_polycube(m, labels);
  EXPECT_FALSE(c.untangling_work_limit_reached);
  EXPECT_EQ(c.flipped_tetrahedra, 0u);
}

// the untangling's inner iterations and stall iterations reach the untangler; a candidate solved
// again with the same parameters is the same PolyCube, with others it is another
TEST(PolycubeCandidates, CandidateSolvedAgainWithAnotherUntangling)
{
  const Mesh m = make_sphere(8);
  const PC::Polycube_labeling l{"normal", 3., normal_labeling(m)};
  std::vector<PC::Polycube_candidate> made;
  ASSERT_EQ(PC::solve_polycube_labeling(m, l, made, PC::parameters::optimize_boundaries(false)), 1u);
  const PC::Polycube_candidate& c = made[0];
  ASSERT_GT(c.polycube.flipped_tetrahedra_before_untangling + c.polycube.flipped_triangles_before_untangling, 0u)
    << "the untangling does not run on this input: the test needs another";
  EXPECT_EQ(c.untangling_inner_iterations, 50u);
  EXPECT_EQ(c.untangling_stall_iterations, 4u);
  const PC::Polycube_candidate same = PC::solve_polycube_candidate_again(m, c);
  EXPECT_EQ(same.source, c.source);
  EXPECT_EQ(same.labels, c.labels);
  EXPECT_EQ(same.repair_realizability, c.repair_realizability);
  EXPECT_TRUE(same.shared_boundary_optimization);
  EXPECT_EQ(same.polycube.polycube_points, c.polycube.polycube_points);
  // one L-BFGS iteration per barrier step: other points, more barrier steps
  const PC::Polycube_candidate weak =
    PC::solve_polycube_candidate_again(m, c, PC::parameters::number_of_untangling_inner_iterations(1u));
  EXPECT_EQ(weak.untangling_inner_iterations, 1u);
  EXPECT_EQ(weak.untangling_stall_iterations, 4u);
  EXPECT_EQ(weak.labels, c.labels);
  EXPECT_NE(weak.polycube.polycube_points, c.polycube.polycube_points);
  EXPECT_GT(weak.polycube.untangling_moves, c.polycube.untangling_moves);
  EXPECT_LE(weak.polycube.max_planarity_deviation, 1e-9);
}

// a candidate records the TetGen switches of its tetrahedral mesh; solved again without an
// approximate PolyCube, it is made on the mesh of other switches when asked, else on its own
TEST(PolycubeCandidates, CandidateSolvedAgainOnAnotherTetrahedralMesh)
{
  const Mesh m = make_sphere(8);
  const PC::Polycube_labeling l{"normal", 3., normal_labeling(m)};
  std::vector<PC::Polycube_candidate> made;
  ASSERT_EQ(PC::solve_polycube_labeling(m, l, made, PC::parameters::optimize_boundaries(false)), 1u);
  const PC::Polycube_candidate& c = made[0];
  EXPECT_EQ(c.tetgen_switches, "q2.0");
  ASSERT_FALSE(c.approximate);
  const PC::Polycube_candidate same = PC::solve_polycube_candidate_again(m, c);
  EXPECT_EQ(same.tetgen_switches, "q2.0");
  EXPECT_EQ(same.polycube.tets.tetrahedra, c.polycube.tets.tetrahedra);
  // a smaller radius-edge bound: more interior points
  const PC::Polycube_candidate finer =
    PC::solve_polycube_candidate_again(m, c, PC::parameters::tetgen_switches("q1.2")); // a string literal too
  EXPECT_EQ(finer.tetgen_switches, "q1.2");
  EXPECT_GT(finer.polycube.tets.points.size(), c.polycube.tets.points.size());
  EXPECT_EQ(finer.polycube.tets.number_of_surface_points, c.polycube.tets.number_of_surface_points);
  EXPECT_EQ(finer.labels, c.labels);
  expect_exact_polycube(m, finer.polycube.labels, finer.polycube);
  // solved from that one, the finer mesh stays
  EXPECT_EQ(PC::solve_polycube_candidate_again(m, finer).polycube.tets.points.size(), finer.polycube.tets.points.size());
  // with a boundary optimization, the tetrahedral mesh of its approximate PolyCube is reused whatever is asked
  std::vector<PC::Polycube_candidate> optimized;
  ASSERT_EQ(PC::solve_polycube_labeling(m, l, optimized, PC::parameters::tetgen_switches(std::string("q1.2"))), 1u);
  EXPECT_EQ(optimized[0].tetgen_switches, "q1.2");
  ASSERT_TRUE(optimized[0].approximate);
  const PC::Polycube_candidate kept_mesh =
    PC::solve_polycube_candidate_again(m, optimized[0], PC::parameters::tetgen_switches(std::string("q2.0")));
  EXPECT_EQ(kept_mesh.tetgen_switches, "q1.2");
  EXPECT_EQ(kept_mesh.polycube.tets.tetrahedra, optimized[0].polycube.tets.tetrahedra);
}

// a tetrahedron that cannot be untangled (every unknown fixed) stops the untangling after
// `stall_iterations` outer iterations at a small eps
TEST(ExactPolycube, UntanglerStopsAfterItsStallIterations)
{
  PC::Tetrahedral_mesh tm;
  tm.points = {{{0., 0., 0.}}, {{1., 0., 0.}}, {{0., 1., 0.}}, {{0., 0., 1.}}};
  tm.tetrahedra = {{{0, 1, 2, 3}}};
  tm.number_of_surface_points = 0;
  PC::internal::Reduced_coordinates rc;
  for(int a = 0; a < 3; ++a)
  {
    rc.var[a] = {0, 1, 2, 3};
    rc.offset[a] = rc.size;
    rc.size += 4;
  }
  std::vector<double> mirrored(rc.size, 0.);
  for(std::size_t u = 0; u < 4; ++u)
    for(int a = 0; a < 3; ++a)
      mirrored[rc.index(u, a)] = (a == 0 ? -1. : 1.) * tm.points[u][std::size_t(a)];
  const std::vector<char> fixed(rc.size, 1);
  std::size_t outer[2] = {0, 0};
  for(unsigned int k = 0; k < 2; ++k)
  {
    PC::internal::Foldover_free_untangler::Settings s;
    s.fixed_unknowns = &fixed;
    s.stall_iterations = 4u + 3u * k;
    PC::internal::Foldover_free_untangler u(tm, {}, {}, rc, s);
    std::vector<double> x = mirrored;
    ASSERT_LT(u.min_det(x), 0.);
    u.run(x);
    EXPECT_EQ(x, mirrored);
    EXPECT_EQ(u.statistics().inverted_left, 1u);
    EXPECT_LT(u.statistics().outer_iterations, s.max_outer_iterations);
    outer[k] = u.statistics().outer_iterations;
  }
  EXPECT_EQ(outer[1], outer[0] + 3u);
}

TEST(ExactPolycube, RotatedBoxWithNormalLabeling)
{
  const Mesh m = make_rotated_box(20., 3);
  const std::vector<std::size_t> labels = normal_labeling(m);
  const PC::Polycube_result r = PC::compute_exact_polycube(m, labels);
  expect_exact_polycube(m, labels, r);
  EXPECT_EQ(r.charts, 6u);
}

TEST(ExactPolycube, LShapeKeepsItsConcaveCorner)
{
  const Mesh m = make_l_shape(3);
  const std::vector<std::size_t> labels = normal_labeling(m);
  const PC::Polycube_result r = PC::compute_exact_polycube(m, labels);
  expect_exact_polycube(m, labels, r);
  std::vector<V3> p;
  std::vector<PC::internal::Tri> tris;
  surface_arrays(m, p, tris);
  const PC::internal::Chart_decomposition cd = PC::internal::compute_charts(tris, labels);
  EXPECT_EQ(cd.chart_label.size(), 8u);
  EXPECT_EQ(chart_order(cd, p), chart_order(cd, r.polycube_points));
}

// the geometric step of one labeling as polycut runs it: boundary optimization on the approximate
// PolyCube, then the exact PolyCube, which reuses the approximate one's tetrahedral mesh; a clean
// result makes no second candidate
TEST(PolycubeCandidates, OneLabelingWithAndWithoutBoundaryOptimization)
{
  const Mesh m = make_l_shape(3);
  const PC::Polycube_labeling l{"normal", 3., normal_labeling(m)};
  std::vector<PC::Polycube_candidate> made;
  ASSERT_EQ(PC::solve_polycube_labeling(m, l, made), 1u);
  ASSERT_EQ(made.size(), 1u);
  const PC::Polycube_candidate& c = made[0];
  EXPECT_EQ(c.source, "normal");
  EXPECT_EQ(c.compactness, 3.);
  EXPECT_TRUE(c.repair_realizability);
  EXPECT_TRUE(c.boundary_optimization_ran);
  EXPECT_TRUE(c.boundary_optimization_error.empty());
  ASSERT_TRUE(c.approximate);
  EXPECT_EQ(c.polycube.tets.tetrahedra, c.approximate->tets.tetrahedra); // no second TetGen run
  EXPECT_EQ(c.boundary_optimization.faces_changed, 0u); // the normal labeling of a polycube is optimal
  EXPECT_EQ(c.labels, l.labels);
  EXPECT_EQ(c.inverted_elements(), 0u);
  expect_exact_polycube(m, c.labels, c.polycube);
  EXPECT_GE(c.own_time(), c.polycube.time_deformation);
  // the same without the boundary optimization: nothing of it, the same exact PolyCube
  ASSERT_EQ(PC::solve_polycube_labeling(m, l, made, PC::parameters::optimize_boundaries(false)), 1u);
  ASSERT_EQ(made.size(), 2u);
  EXPECT_FALSE(made[1].boundary_optimization_ran);
  EXPECT_FALSE(made[1].approximate);
  EXPECT_EQ(made[1].time_approximate + made[1].time_boundary_optimization, 0.);
  EXPECT_EQ(made[1].polycube.polycube_points.size(), made[1].polycube.tets.points.size());
  EXPECT_EQ(made[1].inverted_elements(), 0u);
  // the first of the fewest inverted elements
  EXPECT_EQ(PC::fewest_inverted_candidate(made), 0u);
  made[0].polycube.flipped_triangles = 2;
  EXPECT_EQ(PC::fewest_inverted_candidate(made), 1u);
  EXPECT_EQ(PC::fewest_inverted_candidate({}), 0u);
}

// a labeling whose exact PolyCube relabels faces and keeps inverted elements (the argmax-normal
// labeling of gearwheel, without boundary optimization): its final labeling is solved again,
// once more only when that helped; never with solve_again_below at or under the best candidate
TEST(PolycubeCandidates, FinalLabelingSolvedAgain)
{
  const std::string path = std::string(POLYCUBE_SHARED_DIR) + "/data/meshes/gearwheel.off";
  Mesh m;
  if(!std::ifstream(path) || !CGAL::IO::read_OFF(path, m))
    GTEST_SKIP() << "no " << path << " (shared data absent)";
  const PC::Polycube_labeling l{"normal", 3., normal_labeling(m)};
  std::vector<PC::Polycube_candidate> made;
  const std::size_t n = PC::solve_polycube_labeling(m, l, made, PC::parameters::optimize_boundaries(false));
  ASSERT_EQ(n, made.size());
  // the candidates of the labeling itself, then those solved again
  std::size_t first_again = 0;
  while(first_again < made.size() && !made[first_again].solved_again)
    ++first_again;
  ASSERT_GE(first_again, 1u);
  std::size_t best = 0;
  for(std::size_t i = 0; i < first_again; ++i)
  {
    EXPECT_EQ(made[i].labels, l.labels);
    if(made[i].inverted_elements() < made[best].inverted_elements())
      best = i;
  }
  const PC::Polycube_candidate& b = made[best];
  ASSERT_GT(b.polycube.relabeled_faces, 0u) << "this labeling no longer needs relabelings: the test needs another";
  ASSERT_GT(b.inverted_elements(), 0u) << "this labeling has a clean PolyCube now: the test needs another";
  ASSERT_GE(made.size(), first_again + 1);
  ASSERT_LE(made.size(), first_again + 2);
  const PC::Polycube_candidate& again = made[first_again];
  EXPECT_TRUE(again.solved_again);
  EXPECT_EQ(again.labels, b.polycube.labels);
  EXPECT_NE(again.labels, l.labels);
  EXPECT_EQ(again.repair_realizability, b.repair_realizability);
  EXPECT_EQ(again.source, "normal");
  EXPECT_FALSE(again.boundary_optimization_ran);
  EXPECT_TRUE(again.shared_boundary_optimization);
  EXPECT_LE(again.polycube.max_planarity_deviation, 1e-9);
  EXPECT_EQ(PC::internal::count_inverted_tetrahedra(again.polycube.tets, again.polycube.polycube_points),
            again.polycube.flipped_tetrahedra);
  const bool twice = again.inverted_elements() < b.inverted_elements() && again.polycube.relabeled_faces > 0 &&
                     again.inverted_elements() > 0;
  EXPECT_EQ(made.size(), first_again + (twice ? 2u : 1u));
  if(twice)
  {
    EXPECT_TRUE(made.back().solved_again);
    EXPECT_EQ(made.back().labels, again.polycube.labels);
  }
  // not solved again when its best candidate cannot beat solve_again_below
  std::vector<PC::Polycube_candidate> bounded;
  PC::solve_polycube_labeling(m, l, bounded,
                              PC::parameters::solve_again_below(b.inverted_elements(), PC::parameters::optimize_boundaries(false)));
  ASSERT_EQ(bounded.size(), first_again);
  for(std::size_t i = 0; i < first_again; ++i)
  {
    EXPECT_FALSE(bounded[i].solved_again);
    EXPECT_EQ(bounded[i].inverted_elements(), made[i].inverted_elements()); // deterministic
  }
}

TEST(ExactPolycube, SteppedKeepsItsConcaveCorners)
{
  const Mesh m = make_stepped(3, 2);
  const std::vector<std::size_t> labels = normal_labeling(m);
  const PC::Polycube_result r = PC::compute_exact_polycube(m, labels);
  expect_exact_polycube(m, labels, r);
  std::vector<V3> p;
  std::vector<PC::internal::Tri> tris;
  surface_arrays(m, p, tris);
  const PC::internal::Chart_decomposition cd = PC::internal::compute_charts(tris, labels);
  EXPECT_EQ(cd.chart_label.size(), 10u);
  EXPECT_EQ(chart_order(cd, p), chart_order(cd, r.polycube_points));
}

TEST(ExactPolycube, BoxWithHole)
{
  const Mesh m = make_box_with_hole(2);
  const std::vector<std::size_t> labels = normal_labeling(m);
  const PC::Polycube_result r = PC::compute_exact_polycube(m, labels);
  expect_exact_polycube(m, labels, r);
  EXPECT_EQ(r.charts, 10u);
}

TEST(SurfaceMetrics, IdentityMap)
{
  const Mesh m = make_sphere(4);
  const PC::Surface_map_metrics mm = PC::compute_surface_map_metrics(m, mesh_points(m));
  EXPECT_NEAR(mm.angle_distortion, 1., 1e-12);
  EXPECT_NEAR(mm.area_distortion, 1., 1e-12);
  EXPECT_NEAR(mm.l2_stretch, 1., 1e-12);
  EXPECT_NEAR(mm.stretch_efficiency, 1., 1e-12);
  EXPECT_EQ(mm.flipped_triangles, 0u);
}

TEST(SurfaceMetrics, UniformScalingIsFree)
{
  const Mesh m = make_sphere(4);
  std::vector<V3> q = mesh_points(m);
  for(auto& p : q)
    for(double& c : p)
      c = 3. * c + 1.;
  const PC::Surface_map_metrics mm = PC::compute_surface_map_metrics(m, q);
  EXPECT_NEAR(mm.angle_distortion, 1., 1e-12);
  EXPECT_NEAR(mm.area_distortion, 1., 1e-12);
  EXPECT_NEAR(mm.stretch_efficiency, 1., 1e-12);
}

TEST(SurfaceMetrics, AffineScalingOfACube)
{
  // unit cube mapped by diag(2, 1, 1): the 2 faces orthogonal to X keep sigma = (1, 1), the 4
  // others get sigma = (2, 1). A_in = 6, A_pc = 2 + 4 * 2 = 10, squared scale s2 = 0.6.
  const Mesh m = make_subdivided_cube(3);
  std::vector<V3> q = mesh_points(m);
  for(auto& p : q)
    p[0] *= 2.;
  const PC::Surface_map_metrics mm = PC::compute_surface_map_metrics(m, q, normal_labeling(m));
  const double s2 = 0.6;
  // X faces: sigma1 sigma2 = s2, (sigma1^2 + sigma2^2)/2 = s2; other faces: 2 s2 and 2.5 s2
  const double angle = (2. * 1. + 4. * (2.5 / 2.)) / 6.;
  const double area = (2. * 0.5 * (s2 + 1. / s2) + 4. * 0.5 * (2. * s2 + 1. / (2. * s2))) / 6.;
  const double l2 = std::sqrt((2. * (s2 / (s2 * s2)) + 4. * (2.5 * s2 / (4. * s2 * s2))) / 6.);
  EXPECT_NEAR(mm.input_area, 6., 1e-12);
  EXPECT_NEAR(mm.polycube_area, 10., 1e-12);
  EXPECT_NEAR(mm.angle_distortion, angle, 1e-12);
  EXPECT_NEAR(mm.area_distortion, area, 1e-12);
  EXPECT_NEAR(mm.l2_stretch, l2, 1e-12);
  EXPECT_NEAR(mm.stretch_efficiency, 1. / (l2 * l2), 1e-12);
  EXPECT_LE(mm.stretch_efficiency, 1.);
  EXPECT_GE(mm.l2_stretch, 1.);
  EXPECT_EQ(mm.flipped_triangles, 0u);
}

TEST(SurfaceMetrics, NearlyDegenerateTrianglesAreCounted)
{
  // the cube with one vertex of its top grid moved towards the midpoint of an edge of its link
  // (the star of a grid vertex is convex): the triangle of that edge keeps a positive area 1e-10
  // times its own, the others stay positive too; none is flipped, and only that one is nearly
  // degenerate
  const Mesh m = make_subdivided_cube(2);
  std::vector<V3> q = mesh_points(m);
  Vertex v;
  for(Vertex u : m.vertices())
    if(m.point(u) == Point(0.5, 0.5, 1.))
      v = u;
  ASSERT_TRUE(v != Vertex());
  const auto h = m.halfedge(v); // h points to v: the face of h holds v, the source of h and next's target
  const Point a = m.point(m.source(h)), b = m.point(m.target(m.next(h)));
  const double eps = 1e-10;
  for(int k = 0; k < 3; ++k)
    q[std::size_t(v)][std::size_t(k)] = 0.5 * (a[k] + b[k]) + eps * (m.point(v)[k] - 0.5 * (a[k] + b[k]));
  const PC::Surface_map_metrics mm = PC::compute_surface_map_metrics(m, q, normal_labeling(m));
  EXPECT_EQ(mm.flipped_triangles, 0u);
  EXPECT_EQ(mm.nearly_degenerate_triangles, 1u);
  EXPECT_GT(mm.angle_distortion, 1e7) << "the nearly degenerate triangle dominates the mean";
  const PC::Surface_map_metrics identity = PC::compute_surface_map_metrics(m, mesh_points(m), normal_labeling(m));
  EXPECT_EQ(identity.nearly_degenerate_triangles, 0u);
}

// the exact stage counts a triangle as flipped when its image is flipped or degenerate: two of
// its vertices landing on one point up to rounding (grayloc's corners), its orientation positive
// by rounding only, is degenerate; a thin but sound triangle (smallest angle about 1e-6) is not
TEST(ExactPolycube, NearlyDegenerateImagesCountAsFlipped)
{
  using V = PC::internal::Vec3;
  const PC::internal::Tri t{{0, 1, 2}};
  const auto flipped = [&](const std::vector<V>& p, std::size_t label) {
    return PC::internal::is_flipped_triangle(t, label, p);
  };
  // a triangle in the plane z = 5, counterclockwise seen from +Z
  const std::vector<V> sound = {{{0., 0., 5.}}, {{1., 0., 5.}}, {{0., 1., 5.}}};
  EXPECT_FALSE(flipped(sound, 4));
  EXPECT_TRUE(flipped(sound, 5)) << "against its label";
  const std::vector<V> thin = {{{0., 0., 5.}}, {{1., 0., 5.}}, {{0.5, 1e-6, 5.}}};
  EXPECT_FALSE(flipped(thin, 4));
  const std::vector<V> collapsed = {{{89.5709, -378.762, 5.}}, {{89.558, -378.762, 5.}},
                                    {{89.5709, -378.762 - 1e-13, 5.}}};
  ASSERT_EQ(CGAL::orientation(PC::internal::Polycube_kernel::Point_2(collapsed[0][0], collapsed[0][1]),
                              PC::internal::Polycube_kernel::Point_2(collapsed[1][0], collapsed[1][1]),
                              PC::internal::Polycube_kernel::Point_2(collapsed[2][0], collapsed[2][1])),
            CGAL::POSITIVE)
    << "positive by rounding";
  EXPECT_TRUE(flipped(collapsed, 4));
  EXPECT_TRUE(flipped(std::vector<V>(3, V{{1., 2., 3.}}), 4)) << "one point";
}

TEST(SurfaceMetrics, PlanarStretch)
{
  // one flat square split in two triangles, stretched by (2, 1): sigma = (2, 1) everywhere,
  // scaled by 1/sqrt(2): angle 1.25, area 1, L2 stretch sqrt(1.25), efficiency 0.8
  Mesh m;
  const auto a = m.add_vertex(Point(0, 0, 0)), b = m.add_vertex(Point(1, 0, 0)), c = m.add_vertex(Point(1, 1, 0)),
             d = m.add_vertex(Point(0, 1, 0));
  m.add_face(a, b, c);
  m.add_face(a, c, d);
  const std::vector<V3> q = {{{0, 0, 0}}, {{2, 0, 0}}, {{2, 1, 0}}, {{0, 1, 0}}};
  const PC::Surface_map_metrics mm = PC::compute_surface_map_metrics(m, q);
  EXPECT_NEAR(mm.angle_distortion, 1.25, 1e-12);
  EXPECT_NEAR(mm.area_distortion, 1., 1e-12);
  EXPECT_NEAR(mm.l2_stretch, std::sqrt(1.25), 1e-12);
  EXPECT_NEAR(mm.stretch_efficiency, 0.8, 1e-12);
}

TEST(SurfaceMetrics, FlippedTrianglesAreCountedNotAveraged)
{
  // mirror x -> -x: triangles labeled +-Y or +-Z get a normal against their label (flipped); the
  // X faces are mapped isometrically and stay the only ones in the means
  const Mesh m = make_subdivided_cube(2);
  std::vector<V3> q = mesh_points(m);
  for(auto& p : q)
    p[0] = -p[0];
  const std::vector<std::size_t> labels = normal_labeling(m);
  std::size_t yz = 0;
  for(std::size_t l : labels)
    yz += PC::label_axis(l) != 0 ? 1 : 0;
  const PC::Surface_map_metrics with_labels = PC::compute_surface_map_metrics(m, q, labels);
  EXPECT_EQ(with_labels.flipped_triangles, yz);
  EXPECT_EQ(yz, 2u * 2u * 2u * 4u);
  EXPECT_NEAR(with_labels.angle_distortion, 1., 1e-12);
  EXPECT_NEAR(with_labels.area_distortion, 1., 1e-12);
  const PC::Surface_map_metrics without = PC::compute_surface_map_metrics(m, q);
  EXPECT_EQ(without.flipped_triangles, yz);
  // one collapsed triangle counts as flipped too
  std::vector<V3> q2 = mesh_points(m);
  const auto h = m.halfedge(*m.faces().begin());
  q2[std::size_t(m.target(h))] = q2[std::size_t(m.source(h))];
  EXPECT_GE(PC::compute_surface_map_metrics(m, q2).flipped_triangles, 1u);
}

TEST(ExactPolycube, WritesPolycubeOffWithInputVerticesAndFaces)
{
  const Mesh m = make_l_shape(2);
  const std::vector<std::size_t> labels = normal_labeling(m);
  const PC::Polycube_result r = PC::compute_exact_polycube(m, labels);
  const std::string file = ::testing::TempDir() + "polycube_test_l.off";
  ASSERT_TRUE(PC::write_polycube_off(file, m, r));
  Mesh back;
  ASSERT_TRUE(CGAL::IO::read_OFF(file, back));
  EXPECT_EQ(back.number_of_vertices(), m.number_of_vertices());
  EXPECT_EQ(back.number_of_faces(), m.number_of_faces());
  for(Vertex v : back.vertices())
    for(int c = 0; c < 3; ++c)
      EXPECT_DOUBLE_EQ(back.point(v)[c], r.polycube_points[std::size_t(v)][c]);
  for(Face f : back.faces())
  {
    auto h = back.halfedge(f), h0 = m.halfedge(f);
    for(int k = 0; k < 3; ++k, h = back.next(h), h0 = m.next(h0))
      EXPECT_EQ(std::size_t(back.target(h)), std::size_t(m.target(h0)));
  }
  std::remove(file.c_str());
}

TEST(ExactPolycube, SelfIntersectingInputThrowsTetrahedralizationError)
{
  Mesh m = make_subdivided_cube(2);
  const Mesh other = make_subdivided_cube(2);
  std::map<Vertex, Vertex> vmap;
  for(Vertex v : other.vertices())
  {
    const Point& p = other.point(v);
    vmap[v] = m.add_vertex(Point(p.x() + 0.5, p.y() + 0.25, p.z() + 0.3));
  }
  for(Face f : other.faces())
  {
    std::vector<Vertex> vs;
    for(Vertex v : CGAL::vertices_around_face(other.halfedge(f), other))
      vs.push_back(vmap[v]);
    m.add_face(vs);
  }
  EXPECT_THROW(PC::compute_exact_polycube(m, normal_labeling(m)), PC::Tetrahedralization_error);

  // the wrapper itself refuses it too (TetGen 1.5 would crash on it)
  std::vector<std::array<double, 3> > pts;
  for(Vertex v : m.vertices())
    pts.push_back({{m.point(v).x(), m.point(v).y(), m.point(v).z()}});
  std::vector<std::array<std::size_t, 3> > tris;
  for(Face f : m.faces())
  {
    std::array<std::size_t, 3> t;
    int k = 0;
    for(Vertex v : CGAL::vertices_around_face(m.halfedge(f), m))
      t[k++] = std::size_t(v);
    tris.push_back(t);
  }
  EXPECT_THROW(PC::tetrahedralize_surface(pts, tris), PC::Tetrahedralization_error);
  // and a non-manifold triangle set
  std::vector<std::array<std::size_t, 3> > bad = tris;
  bad.push_back(tris.front());
  EXPECT_THROW(PC::tetrahedralize_surface(pts, bad), PC::Tetrahedralization_error);
}

TEST(ExactPolycube, InvertedTetrahedraAreCountedAndUntangled)
{
  const Mesh m = make_sphere(6);
  const std::vector<std::size_t> labels = normal_labeling(m);
  PC::Polycube_result r = PC::compute_exact_polycube(m, labels);
  ASSERT_EQ(r.flipped_tetrahedra, 0u);
  // mirrored: every tetrahedron is inverted (exact predicate)
  std::vector<V3> mirrored = r.polycube_points;
  for(auto& p : mirrored)
    p[0] = -p[0];
  EXPECT_EQ(PC::internal::count_inverted_tetrahedra(r.tets, mirrored), r.tets.tetrahedra.size());
  // push an interior point far through its neighbours, then untangle with the chart planes fixed
  std::vector<V3> p = r.polycube_points;
  const std::size_t v = r.tets.number_of_surface_points; // first interior point
  ASSERT_LT(v, p.size());
  std::vector<std::size_t> nb;
  for(const auto& t : r.tets.tetrahedra)
    if(std::find(t.begin(), t.end(), v) != t.end())
      for(std::size_t w : t)
        if(w != v)
          nb.push_back(w);
  ASSERT_FALSE(nb.empty());
  const std::size_t w = nb.front();
  for(int c = 0; c < 3; ++c)
    p[v][c] = p[w][c] + 0.7 * (p[w][c] - p[v][c]);
  const std::size_t before = PC::internal::count_inverted_tetrahedra(r.tets, p);
  EXPECT_GT(before, 0u);
  std::vector<V3> pts;
  std::vector<PC::internal::Tri> tris;
  surface_arrays(m, pts, tris);
  const PC::internal::Chart_decomposition cd = PC::internal::compute_charts(tris, labels);
  PC::internal::Reduced_coordinates rc;
  for(int a = 0; a < 3; ++a)
  {
    const PC::internal::Axis_variables av = PC::internal::make_axis_variables(a, cd, tris, p.size());
    rc.var[a] = av.var;
    rc.offset[a] = rc.size;
    rc.planes[a] = av.number_of_groups;
    rc.size += av.number_of_variables;
  }
  std::vector<double> x(rc.size, 0.);
  for(std::size_t u = 0; u < p.size(); ++u)
    for(int a = 0; a < 3; ++a)
      x[rc.index(u, a)] = p[u][a];
  {
    // with free planes (the lowest and highest of each axis fixed), over the whole mesh
    PC::internal::Foldover_free_untangler::Settings free_planes;
    free_planes.fixed_planes = false;
    PC::internal::Foldover_free_untangler untangler(r.tets, tris, labels, rc, free_planes);
    std::vector<double> y = x;
    untangler.run(y);
    EXPECT_GT(untangler.min_det(y), 0.);
    std::vector<V3> py = p;
    for(std::size_t u = 0; u < p.size(); ++u)
      for(int a = 0; a < 3; ++a)
        py[u][a] = y[rc.index(u, a)];
    EXPECT_EQ(PC::internal::count_inverted_tetrahedra(r.tets, py), 0u);
    EXPECT_EQ(PC::internal::count_flipped_triangles(tris, labels, py), 0u);
    for(int a = 0; a < 3; ++a)
    {
      // the extreme planes stay
      const auto lo = std::min_element(x.begin() + std::ptrdiff_t(rc.offset[a]), x.begin() + std::ptrdiff_t(rc.offset[a] + rc.planes[a]));
      const auto hi = std::max_element(x.begin() + std::ptrdiff_t(rc.offset[a]), x.begin() + std::ptrdiff_t(rc.offset[a] + rc.planes[a]));
      EXPECT_EQ(y[std::size_t(lo - x.begin())], *lo);
      EXPECT_EQ(y[std::size_t(hi - x.begin())], *hi);
    }
  }
  PC::internal::Foldover_free_untangler untangler(r.tets, tris, labels, rc, PC::internal::Foldover_free_untangler::Settings());
  EXPECT_LT(untangler.min_det(x), 0.);
  untangler.run(x);
  EXPECT_GT(untangler.statistics().outer_iterations, 0u);
  EXPECT_EQ(untangler.statistics().fixed_flat_tetrahedra + untangler.statistics().fixed_flat_triangles, 0u);
  EXPECT_GT(untangler.min_det(x), 0.);
  const std::vector<V3> q = p;
  for(std::size_t u = 0; u < p.size(); ++u)
    for(int a = 0; a < 3; ++a)
      p[u][a] = x[rc.index(u, a)];
  EXPECT_EQ(PC::internal::count_inverted_tetrahedra(r.tets, p), 0u);
  EXPECT_EQ(PC::internal::count_flipped_triangles(tris, labels, p), 0u);
  for(std::size_t f = 0; f < tris.size(); ++f)
    for(std::size_t u : tris[f])
    {
      const std::size_t a = PC::label_axis(labels[f]);
      EXPECT_EQ(p[u][a], q[u][a]); // chart planes untouched
    }
}

// the untangler's terms of two tetrahedra (two triangles) at once are those of one at a time, bit
// for bit, for positive, inverted and flat elements and for large and tiny eps
TEST(ExactPolycube, PairedUntanglingTermsAreTheScalarTermsBitForBit)
{
#ifndef CGAL_POLYCUBE_FOLDOVER_PAIRS
  GTEST_SKIP() << "this compiler has no vector extensions: the untangler computes one term at a time";
#else
  namespace I = PC::internal;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uni(-1., 1.);
  std::vector<double> x(64);
  auto random_tet = [&](bool flat) {
    I::Foldover_free_tetrahedron t;
    for(std::size_t e = 0; e < 12; ++e)
      t.x[e] = std::uint32_t(rng() % x.size());
    if(flat) // corners 1 and 2 on one point: det J = 0
      for(int a = 0; a < 3; ++a)
        t.x[std::size_t(6 + a)] = t.x[std::size_t(3 + a)];
    for(double& m : t.minv)
      m = uni(rng);
    t.weight = 0.5 + 0.5 * uni(rng);
    return t;
  };
  auto same_bits = [](double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; };
  std::size_t inverted = 0, positive = 0;
  for(int trial = 0; trial < 2000; ++trial)
  {
    for(double& v : x)
      v = uni(rng);
    const I::Foldover_free_tetrahedron t0 = random_tet(trial % 17 == 0), t1 = random_tet(trial % 23 == 0);
    for(double eps : {1., 1e-3, 1e-12})
    {
      double g0[12], g1[12], h0[12], h1[12], f[2];
      const double f0 = I::foldover_term(t0, x.data(), eps, 0.5, g0), f1 = I::foldover_term(t1, x.data(), eps, 0.5, g1);
      I::foldover_terms(t0, t1, x.data(), eps, 0.5, h0, h1, f);
      ASSERT_TRUE(same_bits(f[0], f0)) << f[0] << " " << f0;
      ASSERT_TRUE(same_bits(f[1], f1)) << f[1] << " " << f1;
      for(int e = 0; e < 12; ++e)
      {
        ASSERT_TRUE(same_bits(h0[e], g0[e])) << trial << " " << e;
        ASSERT_TRUE(same_bits(h1[e], g1[e])) << trial << " " << e;
      }
      // without the gradient, the same terms
      I::foldover_terms(t0, t1, x.data(), eps, 0.5, nullptr, nullptr, f);
      ASSERT_TRUE(same_bits(f[0], f0) && same_bits(f[1], f1));
    }
    const double d = I::foldover_det(t0, x.data());
    inverted += d < 0. ? 1 : 0;
    positive += d > 0. ? 1 : 0;
    // two triangles
    I::Foldover_free_triangle r0, r1;
    for(I::Foldover_free_triangle* r : {&r0, &r1})
    {
      for(std::size_t e = 0; e < 6; ++e)
        r->x[e] = std::uint32_t(rng() % x.size());
      for(double& m : r->minv)
        m = uni(rng);
      r->weight = 0.5 + 0.5 * uni(rng);
    }
    if(trial % 19 == 0) // corners 1 and 2 on one point: det J = 0
      for(int a = 0; a < 2; ++a)
        r0.x[std::size_t(4 + a)] = r0.x[std::size_t(2 + a)];
    for(double eps : {1., 1e-3, 1e-12})
    {
      double g0[6], g1[6], h0[6], h1[6], f[2];
      const double f0 = I::foldover_term(r0, x.data(), eps, 0.5, g0), f1 = I::foldover_term(r1, x.data(), eps, 0.5, g1);
      I::foldover_terms(r0, r1, x.data(), eps, 0.5, h0, h1, f);
      ASSERT_TRUE(same_bits(f[0], f0) && same_bits(f[1], f1)) << trial;
      for(int e = 0; e < 6; ++e)
        ASSERT_TRUE(same_bits(h0[e], g0[e]) && same_bits(h1[e], g1[e])) << trial << " " << e;
    }
  }
  EXPECT_GT(inverted, 100u); // both branches of chi were compared
  EXPECT_GT(positive, 100u);
#endif
}

// the Morton order of the untangler's elements: the corners of a cube, x the fastest bit; ties
// keep their order
TEST(ExactPolycube, MortonOrderOfTheUntanglerElements)
{
  std::vector<PC::internal::Vec3> c;
  for(int i = 7; i >= 0; --i)
    c.push_back({{double(i & 1), double((i >> 1) & 1), double((i >> 2) & 1)}});
  c.push_back({{0., 0., 0.}}); // the same key as c[7]
  const std::vector<std::size_t> o = PC::internal::morton_order(c);
  const std::vector<std::size_t> expected = {7, 8, 6, 5, 4, 3, 2, 1, 0};
  EXPECT_EQ(o, expected);
  EXPECT_TRUE(PC::internal::morton_order({}).empty());
}

// the passes of the L-BFGS two-loop recursion (lbfgs_minimizer.h) are the update of d followed by
// the dot product summed in order, bit for bit (here in two separate loops)
TEST(ExactPolycube, LbfgsPassesAreTheUpdateThenTheOrderedDotProduct)
{
  namespace I = PC::internal;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> uni(-1., 1.);
  const std::size_t n = 1001; // odd: the vectorized loops' last element too
  auto random_vector = [&] {
    std::vector<double> v(n);
    for(double& e : v)
      e = uni(rng) * std::exp(20. * uni(rng));
    return v;
  };
  auto dot = [n](const std::vector<double>& a, const std::vector<double>& b) {
    double s = 0.;
    for(std::size_t i = 0; i < n; ++i)
      s += a[i] * b[i];
    return s;
  };
  auto same_bits = [](double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; };
  const std::vector<double> g = random_vector(), s = random_vector(), y = random_vector();
  const double c = uni(rng);
  std::vector<double> d(n), e(n);
  const std::pair<double, double> first = I::lbfgs_negate_dot(d.data(), g.data(), s.data(), n);
  for(std::size_t i = 0; i < n; ++i)
    e[i] = -g[i];
  EXPECT_TRUE(same_bits(first.first, dot(g, g)));
  EXPECT_TRUE(same_bits(first.second, dot(s, e)));
  EXPECT_EQ(d, e);
  const double sub = I::lbfgs_subtract_dot(d.data(), c, y.data(), s.data(), n);
  for(std::size_t i = 0; i < n; ++i)
    e[i] -= c * y[i];
  EXPECT_TRUE(same_bits(sub, dot(s, e)));
  EXPECT_EQ(d, e);
  const double scaled = I::lbfgs_scale_dot(d.data(), c, y.data(), n);
  for(std::size_t i = 0; i < n; ++i)
    e[i] *= c;
  EXPECT_TRUE(same_bits(scaled, dot(y, e)));
  EXPECT_EQ(d, e);
  const double added = I::lbfgs_add_dot(d.data(), s.data(), c, y.data(), n);
  for(std::size_t i = 0; i < n; ++i)
    e[i] += s[i] * c;
  EXPECT_TRUE(same_bits(added, dot(y, e)));
  EXPECT_EQ(d, e);
  double sum = 0.;
  for(double v : g)
    sum += v;
  EXPECT_TRUE(same_bits(I::sum_in_order(g.data(), n), sum));
  // the accepted step over a subset of the unknowns: s = xn - x, y = gn - g, x = xn
  std::vector<std::size_t> idx;
  for(std::size_t i = 0; i < n; i += 3)
    idx.push_back(i);
  std::vector<double> x = random_vector(), xn = random_vector(), full = random_vector();
  const std::vector<double> x0 = x, gk(idx.size(), 0.5);
  std::vector<double> gn(idx.size()), sv(idx.size()), yv(idx.size());
  const std::pair<double, double> curvature = I::lbfgs_accept(x, xn, idx, full, gk, gn, sv, yv);
  double sy = 0., yy = 0.;
  for(std::size_t k = 0; k < idx.size(); ++k)
  {
    EXPECT_EQ(gn[k], full[idx[k]]);
    EXPECT_EQ(sv[k], xn[idx[k]] - x0[idx[k]]);
    EXPECT_EQ(yv[k], full[idx[k]] - 0.5);
    EXPECT_EQ(x[idx[k]], xn[idx[k]]);
    sy += sv[k] * yv[k];
    yy += yv[k] * yv[k];
  }
  EXPECT_EQ(x[1], x0[1]) << "the other unknowns stay";
  EXPECT_TRUE(same_bits(curvature.first, sy));
  EXPECT_TRUE(same_bits(curvature.second, yy));
}

#ifdef CGAL_LINKED_WITH_TBB
// the exact PolyCube (hard solves per axis in parallel, untangling energy and gradient in
// parallel) does not depend on the number of threads
TEST(ExactPolycube, SameResultWhateverTheThreads)
{
  const Mesh m = make_sphere(20);
  const std::vector<std::size_t> labels = normal_labeling(m);
  const PC::Polycube_result a = PC::compute_exact_polycube(m, labels);
  ASSERT_GT(a.flipped_tetrahedra_before_untangling + a.flipped_triangles_before_untangling, 0u)
    << "the untangling does not run on this input: the test needs another";
  ASSERT_GT(a.tets.tetrahedra.size(), 4096u) << "too small for the parallel paths";
  PC::Polycube_result b;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    b = PC::compute_exact_polycube(m, labels);
  }
  EXPECT_EQ(a.polycube_points, b.polycube_points);
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_EQ(a.flipped_tetrahedra, b.flipped_tetrahedra);
  EXPECT_EQ(a.untangling_moves, b.untangling_moves);
}
#endif

// elements that the chart planes force flat are recognized (and left out of the energy)
TEST(ExactPolycube, UntanglerRecognizesElementsForcedFlat)
{
  PC::Tetrahedral_mesh tm;
  tm.points = {{{0., 0., 0.}}, {{1., 0., 0.}}, {{0., 1., 0.}}, {{0., 0., 1.}}, {{1., 1., 1.}}};
  tm.tetrahedra = {{{0, 1, 2, 3}}, {{1, 2, 3, 4}}};
  tm.number_of_surface_points = 5;
  const std::vector<PC::internal::Tri> tris = {{{0, 2, 1}}}; // normal -Z
  const std::vector<std::size_t> labels = {5};
  PC::internal::Reduced_coordinates rc;
  for(int a = 0; a < 3; ++a)
  {
    rc.var[a] = {0, 1, 2, 3, 4};
    rc.offset[a] = rc.size;
    rc.size += 5;
  }
  {
    PC::internal::Foldover_free_untangler u(tm, tris, labels, rc, PC::internal::Foldover_free_untangler::Settings());
    EXPECT_EQ(u.statistics().fixed_flat_tetrahedra, 0u);
    EXPECT_EQ(u.statistics().fixed_flat_triangles, 0u);
  }
  // points 1, 2, 3 share their x and y unknowns: they are collinear, both tetrahedra are flat;
  // the triangle (0, 2, 1) has x and y of 1 and 2 shared: 1 and 2 coincide in its plane
  rc.var[0] = {0, 1, 1, 1, 2};
  rc.var[1] = {0, 1, 1, 1, 2};
  PC::internal::Foldover_free_untangler u(tm, tris, labels, rc, PC::internal::Foldover_free_untangler::Settings());
  EXPECT_EQ(u.statistics().fixed_flat_tetrahedra, 2u);
  EXPECT_EQ(u.statistics().fixed_flat_triangles, 1u);
}

// the plane orders required by the boundaries hold on a polycube input (its own PolyCube)
TEST(ExactPolycube, BoundaryOrderPairsHoldOnPolycubeInputs)
{
  for(const Mesh& m : {make_l_shape(3), make_stepped(3, 2), make_box_with_hole(2)})
  {
    const std::vector<std::size_t> labels = normal_labeling(m);
    std::vector<V3> pts;
    std::vector<PC::internal::Tri> tris;
    surface_arrays(m, pts, tris);
    const PC::internal::Chart_decomposition cd = PC::internal::compute_charts(tris, labels);
    std::array<PC::internal::Axis_variables, 3> av;
    for(int a = 0; a < 3; ++a)
      av[std::size_t(a)] = PC::internal::make_axis_variables(a, cd, tris, pts.size());
    const auto pairs = PC::internal::boundary_order_pairs(cd, tris, pts, av);
    for(int a = 0; a < 3; ++a)
    {
      // every axis has two or more planes, whose extreme ones bound a common chart of another axis
      EXPECT_FALSE(pairs[std::size_t(a)].empty());
      std::vector<double> plane(av[std::size_t(a)].number_of_groups, 0.);
      for(std::size_t g = 0; g < plane.size(); ++g)
        plane[g] = pts[av[std::size_t(a)].group_vertices[g].front()][a];
      for(const PC::internal::Order_pair& p : pairs[std::size_t(a)])
      {
        EXPECT_GT(p.gap, 0.);
        EXPECT_GT(plane[p.hi], plane[p.lo]);
      }
    }
  }
}

// a tetrahedron edge (or two, through an interior vertex) from a face of label +a down to one of
// label -a keeps the +a plane above the -a plane: on a box, exactly one such pair per axis
TEST(ExactPolycube, ThicknessOrderPairsOfABox)
{
  const Mesh m = make_subdivided_cube(3);
  const std::vector<std::size_t> labels = normal_labeling(m);
  const PC::Polycube_result r = PC::compute_exact_polycube(m, labels);
  std::vector<V3> pts;
  std::vector<PC::internal::Tri> tris;
  surface_arrays(m, pts, tris);
  const PC::internal::Chart_decomposition cd = PC::internal::compute_charts(tris, labels);
  const auto edges = PC::internal::tetrahedral_mesh_edges(r.tets);
  for(int a = 0; a < 3; ++a)
  {
    const PC::internal::Axis_variables av = PC::internal::make_axis_variables(a, cd, tris, r.tets.points.size());
    ASSERT_EQ(av.number_of_groups, 2u);
    std::size_t top = 0;
    for(std::size_t f = 0; f < tris.size(); ++f)
      if(PC::label_axis(labels[f]) == std::size_t(a) && PC::label_sign(labels[f]) > 0)
        top = av.var[tris[f][0]];
    const auto pairs = PC::internal::thickness_order_pairs(a, av, tris, labels, edges, r.tets.points, 1e-9);
    ASSERT_EQ(pairs.size(), 1u) << "axis " << a;
    EXPECT_EQ(pairs[0].hi, top);
    EXPECT_EQ(pairs[0].lo, 1 - top);
    EXPECT_GT(pairs[0].gap, 0.5); // the cube has side 1: some path crosses most of it
    EXPECT_LE(pairs[0].gap, 1. + 1e-12);
    // longer paths through the volume find the same order, with a gap at least as large
    const auto deeper = PC::internal::thickness_order_pairs(a, av, tris, labels, edges, r.tets.points, 1e-9, 3);
    ASSERT_EQ(deeper.size(), 1u);
    EXPECT_EQ(deeper[0].hi, top);
    EXPECT_GE(deeper[0].gap, pairs[0].gap);
    EXPECT_LE(deeper[0].gap, 1. + 1e-12);
    // turned upside down (the soft solution mirrored along a), no path goes down from +a to -a
    std::vector<V3> mirrored = r.tets.points;
    for(V3& p : mirrored)
      p[std::size_t(a)] = -p[std::size_t(a)];
    EXPECT_TRUE(PC::internal::thickness_order_pairs(a, av, tris, labels, edges, mirrored, 1e-9).empty());
  }
}

namespace {

// the faces around vertex v, their labels, and those of them alone in their label around v
struct Faces_at_vertex
{
  std::vector<std::size_t> around, alone;
  std::set<std::size_t> labels;
};

Faces_at_vertex faces_at_vertex(const std::vector<PC::internal::Tri>& tris, const std::vector<std::size_t>& labels,
                                std::size_t v)
{
  Faces_at_vertex r;
  for(std::size_t f = 0; f < tris.size(); ++f)
    if(std::find(tris[f].begin(), tris[f].end(), v) != tris[f].end())
    {
      r.around.push_back(f);
      r.labels.insert(labels[f]);
    }
  for(std::size_t f : r.around)
  {
    std::size_t same = 0;
    for(std::size_t g : r.around)
      same += labels[g] == labels[f] ? 1 : 0;
    if(same == 1)
      r.alone.push_back(f);
  }
  return r;
}

} // namespace

// a face alone in its chart around a corner is relabeled to a neighbouring label without changing
// the chart graph; a face that is not alone there is kept
TEST(ExactPolycube, CornerSectorRepair)
{
  const Mesh m = make_subdivided_cube(3);
  const std::vector<std::size_t> labels = normal_labeling(m);
  std::vector<V3> pts;
  std::vector<PC::internal::Tri> tris;
  surface_arrays(m, pts, tris);
  // faces at a cube corner (a vertex of 3 charts, one per label), alone or not in their chart there
  std::vector<std::size_t> alone, shared;
  for(std::size_t v = 0; v < pts.size(); ++v)
  {
    const Faces_at_vertex at = faces_at_vertex(tris, labels, v);
    if(at.labels.size() < 3)
      continue;
    for(std::size_t f : at.around)
      (std::find(at.alone.begin(), at.alone.end(), f) != at.alone.end() ? alone : shared).push_back(f);
  }
  ASSERT_FALSE(alone.empty());
  ASSERT_FALSE(shared.empty());
  std::vector<std::size_t> l = labels;
  EXPECT_EQ(PC::internal::repair_corner_sectors(tris, l, {shared.front()}, pts.size()), 0u);
  EXPECT_EQ(l, labels);
  EXPECT_EQ(PC::internal::repair_corner_sectors(tris, l, {alone.front()}, pts.size()), 1u);
  EXPECT_NE(l[alone.front()], labels[alone.front()]);
  for(std::size_t f = 0; f < tris.size(); ++f)
    if(f != alone.front())
      EXPECT_EQ(l[f], labels[f]);
  EXPECT_EQ(PC::internal::chart_graph_size(tris, l), PC::internal::chart_graph_size(tris, labels));
  // and the exact PolyCube of the repaired labeling has no inverted element
  const PC::Polycube_result r = PC::compute_exact_polycube(m, l);
  EXPECT_EQ(r.flipped_tetrahedra, 0u);
  EXPECT_EQ(r.flipped_triangles, 0u);
  EXPECT_EQ(r.labels, l);
}

// where two faces are alone in their charts at the same corner, the inverted one is the one
// relabeled (rocker_arm: relabeling the other face instead left its last inverted triangle), and
// one relabeling per corner is enough
TEST(ExactPolycube, CornerSectorRepairRelabelsTheInvertedFace)
{
  const Mesh m = make_subdivided_cube(3);
  const std::vector<std::size_t> labels = normal_labeling(m);
  std::vector<V3> pts;
  std::vector<PC::internal::Tri> tris;
  surface_arrays(m, pts, tris);
  std::size_t first = 0, last = 0;
  bool found = false;
  for(std::size_t v = 0; v < pts.size() && !found; ++v)
  {
    const Faces_at_vertex at = faces_at_vertex(tris, labels, v);
    if(at.labels.size() == 3 && at.alone.size() >= 2)
    {
      first = *std::min_element(at.alone.begin(), at.alone.end());
      last = *std::max_element(at.alone.begin(), at.alone.end());
      found = true;
    }
  }
  ASSERT_TRUE(found) << "no cube corner with two faces alone in their charts";
  // the face of the larger index is the inverted one (the faces are otherwise tried in index order)
  std::vector<std::size_t> l = labels;
  EXPECT_EQ(PC::internal::repair_corner_sectors(tris, l, {last}, pts.size()), 1u);
  EXPECT_NE(l[last], labels[last]);
  EXPECT_EQ(l[first], labels[first]);
  EXPECT_EQ(PC::internal::chart_graph_size(tris, l), PC::internal::chart_graph_size(tris, labels));
}

// a labeling that comes with a collapsing triangle (all three vertices on the plane of another
// chart, so degenerate in every exact PolyCube) is cleaned up before the solve
TEST(ExactPolycube, CollapsingTrianglesAreRelabeledBeforeTheSolve)
{
  // on the +X side of a cube, the triangle of a top-row quad with one vertex on the top edge is
  // relabeled +Z: the other triangle of the quad then has its three vertices on the +Z chart
  const Mesh m = make_subdivided_cube(6);
  std::vector<std::size_t> labels = normal_labeling(m);
  std::size_t notch = std::size_t(-1);
  for(Mesh::Face_index f : faces(m))
  {
    const auto c = face_centroid(m, f);
    if(labels[std::size_t(f)] != PC::POSITIVE_X || c.z() < 5. / 6. || c.y() < 2. / 6. || c.y() > 3. / 6.)
      continue;
    std::size_t on_top = 0;
    for(Mesh::Vertex_index v : CGAL::vertices_around_face(m.halfedge(f), m))
      on_top += m.point(v).z() > 1. - 1e-9 ? 1 : 0;
    if(on_top == 1)
      notch = std::size_t(f);
  }
  ASSERT_NE(notch, std::size_t(-1));
  labels[notch] = PC::POSITIVE_Z;
  std::vector<V3> pts;
  std::vector<PC::internal::Tri> tris;
  surface_arrays(m, pts, tris);
  ASSERT_FALSE(PC::internal::collapsing_triangles(tris, labels, pts.size()).empty());

  // without repair rounds, so that only the clean-up before the solve can relabel
  const PC::Polycube_result r = PC::compute_exact_polycube(m, labels, PC::parameters::number_of_corner_repairs(0));
  EXPECT_TRUE(PC::internal::collapsing_triangles(tris, r.labels, pts.size()).empty());
  EXPECT_GT(r.relabeled_faces, 0u);
  std::size_t differ = 0;
  for(std::size_t f = 0; f < labels.size(); ++f)
    differ += r.labels[f] != labels[f] ? 1 : 0;
  EXPECT_EQ(r.relabeled_faces, differ);
  EXPECT_EQ(r.flipped_tetrahedra, 0u);
  EXPECT_EQ(r.flipped_triangles, 0u);
  EXPECT_LE(r.max_planarity_deviation, 1e-9);
}

// the greedy clean-up after the untangling: a vertex pushed out of its star (an interior vertex, and
// a chart-interior surface vertex within its plane) goes back, the chart planes kept
TEST(ExactPolycube, GreedyLocalMovesUntangleADisplacedVertex)
{
  const Mesh m = make_subdivided_cube(3);
  const std::vector<std::size_t> labels = normal_labeling(m);
  const PC::Polycube_result r = PC::compute_exact_polycube(m, labels);
  ASSERT_EQ(r.flipped_tetrahedra, 0u);
  ASSERT_EQ(r.local_moves, 0u); // nothing inverted: the clean-up does not run
  std::vector<V3> pts;
  std::vector<PC::internal::Tri> tris;
  surface_arrays(m, pts, tris);
  const std::size_t ns = pts.size();
  ASSERT_GT(r.polycube_points.size(), ns) << "the cube's tetrahedral mesh has no interior vertex";
  // the interior vertex nearest to the centre, and a surface vertex inside the +Z face
  std::size_t inner = ns, top = ns;
  double best = 1e300, best_top = 1e300;
  for(std::size_t v = 0; v < r.polycube_points.size(); ++v)
  {
    const V3& q = r.polycube_points[v];
    const double dc = (q[0] - 0.5) * (q[0] - 0.5) + (q[1] - 0.5) * (q[1] - 0.5) + (q[2] - 0.5) * (q[2] - 0.5);
    if(v >= ns && dc < best)
    {
      best = dc;
      inner = v;
    }
    const double dt = (q[0] - 0.5) * (q[0] - 0.5) + (q[1] - 0.5) * (q[1] - 0.5);
    if(v < ns && q[2] > 1. - 1e-9 && dt < best_top)
    {
      best_top = dt;
      top = v;
    }
  }
  ASSERT_LT(inner, r.polycube_points.size());
  ASSERT_LT(top, ns);
  for(int which = 0; which < 2; ++which)
  {
    std::vector<V3> h = r.polycube_points;
    const std::size_t v = which == 0 ? inner : top;
    // pushed along x out of its star: the interior vertex out of the cube, the surface vertex by 0.4
    // (the cells of the +Z face have side 1/3)
    if(which == 0)
      h[v][0] = 1.25;
    else
      h[v][0] += 0.4;
    const std::size_t inverted = PC::internal::count_inverted_tetrahedra(r.tets, h) +
                                 PC::internal::count_flipped_triangles(tris, labels, h);
    ASSERT_GT(inverted, 0u) << "vertex " << v;
    const std::size_t moves = PC::internal::greedy_local_untangling(r.tets, tris, labels, ns, h);
    EXPECT_GE(moves, 1u);
    EXPECT_EQ(PC::internal::count_inverted_tetrahedra(r.tets, h), 0u) << "vertex " << v;
    EXPECT_EQ(PC::internal::count_flipped_triangles(tris, labels, h), 0u) << "vertex " << v;
    // every surface vertex keeps the planes of its charts
    for(std::size_t f = 0; f < tris.size(); ++f)
    {
      const std::size_t a = PC::label_axis(labels[f]);
      for(std::size_t u : tris[f])
        EXPECT_EQ(h[u][a], r.polycube_points[u][a]);
    }
  }
}

// the greedy clean-up on pairs of displaced vertices: two interior vertices of one tetrahedron of
// the cube's exact PolyCube swapped (each then lies in the other's star, inverting elements around
// both); the paired moves alone lower the number of inverted elements, and the greedy moves,
// single and paired, untangle every such swap
TEST(ExactPolycube, GreedyLocalMovesUntangleSwappedVertices)
{
  const Mesh m = make_subdivided_cube(4);
  const std::vector<std::size_t> labels = normal_labeling(m);
  const PC::Polycube_result r = PC::compute_exact_polycube(m, labels);
  ASSERT_EQ(r.flipped_tetrahedra + r.flipped_triangles, 0u);
  std::vector<V3> pts;
  std::vector<PC::internal::Tri> tris;
  surface_arrays(m, pts, tris);
  const std::size_t ns = pts.size();
  std::size_t swaps = 0, untangled = 0;
  for(const auto& T : r.tets.tetrahedra)
  {
    std::vector<std::size_t> inner;
    for(std::size_t v : T)
      if(v >= ns)
        inner.push_back(v);
    if(inner.size() < 2)
      continue;
    std::vector<V3> h = r.polycube_points;
    std::swap(h[inner[0]], h[inner[1]]);
    const std::size_t before = PC::internal::count_inverted_tetrahedra(r.tets, h);
    if(before == 0)
      continue;
    ++swaps;
    // the paired moves alone (no pass of single moves) lower the count
    std::vector<V3> paired = h;
    PC::internal::greedy_local_untangling(r.tets, tris, labels, ns, paired, 0);
    EXPECT_LT(PC::internal::count_inverted_tetrahedra(r.tets, paired), before);
    EXPECT_EQ(PC::internal::count_flipped_triangles(tris, labels, paired), 0u);
    PC::internal::greedy_local_untangling(r.tets, tris, labels, ns, h);
    const std::size_t after = PC::internal::count_inverted_tetrahedra(r.tets, h);
    EXPECT_LE(after, before);
    untangled += after == 0 ? 1 : 0;
    EXPECT_EQ(PC::internal::count_flipped_triangles(tris, labels, h), 0u);
    if(swaps == 20)
      break;
  }
  ASSERT_GT(swaps, 0u);
  EXPECT_EQ(untangled, swaps);
}

// the local corner repair after the untangling: a face alone in its chart at a cube corner is
// taken into a neighbouring chart (the exact PolyCube of that labeling is the geometry); with its
// old label back it is flat against that label, and relabel_corners_locally() relabels a face at
// that corner, snaps its vertices to the planes of their charts and leaves nothing inverted
TEST(ExactPolycube, CornerRelabeledLocallyAfterTheUntangling)
{
  const Mesh m = make_subdivided_cube(3);
  const std::vector<std::size_t> labels = normal_labeling(m);
  std::vector<V3> pts;
  std::vector<PC::internal::Tri> tris;
  surface_arrays(m, pts, tris);
  const std::size_t ns = pts.size();
  // a face alone in its chart at a cube corner, and the smaller label across its edges at the corner
  std::size_t face = std::size_t(-1), target = std::size_t(-1);
  for(std::size_t v = 0; v < ns && face == std::size_t(-1); ++v)
  {
    const Faces_at_vertex at = faces_at_vertex(tris, labels, v);
    if(at.labels.size() != 3 || at.alone.empty())
      continue;
    face = at.alone.front();
    std::set<std::size_t> others = at.labels;
    others.erase(labels[face]);
    target = *others.begin();
  }
  ASSERT_NE(face, std::size_t(-1)) << "no face alone in its chart at a cube corner";
  std::vector<std::size_t> moved = labels;
  moved[face] = target;
  const PC::Polycube_result r = PC::compute_exact_polycube(m, moved);
  ASSERT_EQ(r.flipped_tetrahedra + r.flipped_triangles, 0u);
  ASSERT_EQ(r.labels[face], target); // (the exact stage may relabel around it)
  std::vector<V3> h = r.polycube_points;
  std::vector<std::size_t> l = r.labels;
  l[face] = labels[face];
  ASSERT_TRUE(PC::internal::is_flipped_triangle(tris[face], l[face], h));
  const std::vector<std::size_t> before = l;
  const std::size_t relabeled = PC::internal::relabel_corners_locally(r.tets, tris, l, ns, h, {});
  EXPECT_GE(relabeled, 1u);
  std::size_t differ = 0;
  for(std::size_t f = 0; f < tris.size(); ++f)
    differ += l[f] != before[f] ? 1 : 0;
  EXPECT_EQ(differ, relabeled);
  EXPECT_EQ(PC::internal::chart_graph_size(tris, l), PC::internal::chart_graph_size(tris, before));
  EXPECT_EQ(PC::internal::count_inverted_tetrahedra(r.tets, h), 0u);
  EXPECT_EQ(PC::internal::count_flipped_triangles(tris, l, h), 0u);
  // every chart is still planar
  const PC::internal::Chart_decomposition cd = PC::internal::compute_charts(tris, l);
  EXPECT_LE(PC::internal::max_chart_spread(cd, h), 1e-12);
  // nothing inverted: nothing to do
  EXPECT_EQ(PC::internal::relabel_corners_locally(r.tets, tris, l, ns, h, {}), 0u);
}

// the local fan relabeling after the untangling: the faces of one chart around a vertex on a cube
// edge are taken into the chart across the edge (the exact PolyCube of that labeling is the
// geometry); with their old label back they lie flat in the other chart's plane, inverted against
// their label. No face is alone at a corner, so the corner repair does nothing; the fan relabeling
// moves the side across the vertex again and leaves nothing inverted, the chart graph kept.
TEST(ExactPolycube, FanRelabeledLocallyAfterTheUntangling)
{
  const Mesh m = make_subdivided_cube(3);
  const std::vector<std::size_t> labels = normal_labeling(m);
  std::vector<V3> pts;
  std::vector<PC::internal::Tri> tris;
  surface_arrays(m, pts, tris);
  const std::size_t ns = pts.size();
  // a vertex on a cube edge (two labels) whose faces of one label are at least two
  std::vector<std::size_t> fan;
  std::size_t target = std::size_t(-1);
  for(std::size_t v = 0; v < ns && fan.empty(); ++v)
  {
    const Faces_at_vertex at = faces_at_vertex(tris, labels, v);
    if(at.labels.size() != 2)
      continue;
    const std::size_t own = *at.labels.begin();
    for(std::size_t f : at.around)
      if(labels[f] == own)
        fan.push_back(f);
    if(fan.size() < 2)
      fan.clear();
    else
      target = *at.labels.rbegin();
  }
  ASSERT_FALSE(fan.empty()) << "no vertex on a cube edge with two faces of one label";
  std::vector<std::size_t> moved = labels;
  for(std::size_t f : fan)
    moved[f] = target;
  const PC::Polycube_result r = PC::compute_exact_polycube(m, moved);
  ASSERT_EQ(r.flipped_tetrahedra + r.flipped_triangles, 0u);
  for(std::size_t f : fan)
    ASSERT_EQ(r.labels[f], target); // (the exact stage may relabel around it)
  std::vector<V3> h = r.polycube_points;
  std::vector<std::size_t> l = r.labels;
  for(std::size_t f : fan)
    l[f] = labels[f];
  for(std::size_t f : fan)
    ASSERT_TRUE(PC::internal::is_flipped_triangle(tris[f], l[f], h));
  const std::vector<std::size_t> before = l;
  {
    std::vector<V3> h2 = h;
    std::vector<std::size_t> l2 = l;
    EXPECT_EQ(PC::internal::relabel_corners_locally(r.tets, tris, l2, ns, h2, {}), 0u);
  }
  const std::size_t relabeled = PC::internal::relabel_fans_locally(r.tets, tris, l, ns, h, {});
  EXPECT_GE(relabeled, 1u);
  std::size_t differ = 0;
  for(std::size_t f = 0; f < tris.size(); ++f)
    differ += l[f] != before[f] ? 1 : 0;
  EXPECT_GE(differ, 1u);
  EXPECT_LE(differ, relabeled);
  EXPECT_EQ(PC::internal::chart_graph_size(tris, l), PC::internal::chart_graph_size(tris, before));
  EXPECT_EQ(PC::internal::count_inverted_tetrahedra(r.tets, h), 0u);
  EXPECT_EQ(PC::internal::count_flipped_triangles(tris, l, h), 0u);
  const PC::internal::Chart_decomposition cd = PC::internal::compute_charts(tris, l);
  EXPECT_LE(PC::internal::max_chart_spread(cd, h), 1e-12);
  // nothing inverted: nothing to do
  EXPECT_EQ(PC::internal::relabel_fans_locally(r.tets, tris, l, ns, h, {}), 0u);
}

// the sweep of the line search: the middle of the interval where the most affine functions are
// positive, the one nearest to 0 among equals
TEST(ExactPolycube, BestParameterOnALine)
{
  // t - 1 > 0, 3 - t > 0, -t - 5 > 0: two hold on (-10, -5) and on (1, 3), the nearer to 0 wins
  EXPECT_DOUBLE_EQ(PC::internal::best_parameter_on_line({{-1., 1.}, {3., -1.}, {-5., -1.}}, 10.), 2.);
  // the interval is cut at the reach: (1, 2) -> 1.5
  EXPECT_DOUBLE_EQ(PC::internal::best_parameter_on_line({{-1., 1.}, {3., -1.}}, 2.), 1.5);
  // one function on (-10, -2), another on (1, 10), a third never: the middle nearer to 0
  EXPECT_DOUBLE_EQ(PC::internal::best_parameter_on_line({{-4., -2.}, {-1., 1.}, {-100., 0.}}, 10.), 5.5);
  // a constant positive function counts everywhere; no reach: no move
  EXPECT_DOUBLE_EQ(PC::internal::best_parameter_on_line({{1., 0.}, {-1., 1.}}, 4.), 2.5);
  EXPECT_DOUBLE_EQ(PC::internal::best_parameter_on_line({{-1., 1.}}, 0.), 0.);
}

// the split of interior edges of inverted tetrahedra: an interior vertex of the cube's exact
// PolyCube pushed out of the cube inverts tetrahedra around it; splits lower their number, keep
// the input tetrahedra positive and their total volume, and leave the surface alone
namespace {

// the total volume of `t` at the points `p`, and the number of its tetrahedra that are not positive
std::pair<double, std::size_t> total_and_negative_volume(const PC::Tetrahedral_mesh& t, const std::vector<V3>& p)
{
  double total = 0.;
  std::size_t negative = 0;
  for(const auto& T : t.tetrahedra)
  {
    const V3 a = p[T[0]], b = p[T[1]], c = p[T[2]], d = p[T[3]];
    const V3 u{{b[0] - a[0], b[1] - a[1], b[2] - a[2]}}, v{{c[0] - a[0], c[1] - a[1], c[2] - a[2]}},
      w{{d[0] - a[0], d[1] - a[1], d[2] - a[2]}};
    const double det = u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) + u[2] * (v[0] * w[1] - v[1] * w[0]);
    total += det / 6.;
    negative += det <= 0. ? 1 : 0;
  }
  return std::make_pair(total, negative);
}

// each surface triangle is a facet of exactly one tetrahedron, every other facet of exactly two,
// and every point is a vertex of some tetrahedron
void expect_tetrahedral_mesh_of_the_surface(const PC::Tetrahedral_mesh& tets, const std::vector<PC::internal::Tri>& tris)
{
  std::map<std::array<std::size_t, 3>, std::size_t> facets;
  std::vector<char> used(tets.points.size(), 0);
  for(const auto& T : tets.tetrahedra)
    for(int k = 0; k < 4; ++k)
    {
      ASSERT_LT(T[k], tets.points.size());
      used[T[k]] = 1;
      std::array<std::size_t, 3> f{{T[(k + 1) % 4], T[(k + 2) % 4], T[(k + 3) % 4]}};
      std::sort(f.begin(), f.end());
      ++facets[f];
    }
  std::size_t surface = 0;
  for(const PC::internal::Tri& t : tris)
  {
    std::array<std::size_t, 3> f{{t[0], t[1], t[2]}};
    std::sort(f.begin(), f.end());
    EXPECT_EQ(facets[f], 1u);
    ++surface;
  }
  std::size_t single = 0;
  for(const auto& fc : facets)
  {
    EXPECT_LE(fc.second, 2u);
    single += fc.second == 1 ? 1 : 0;
  }
  EXPECT_EQ(single, surface);
  EXPECT_EQ(std::count(used.begin(), used.end(), char(0)), 0);
}

} // namespace

// the exact PolyCube of a subdivided cube (clean), with its first interior vertex then pushed out
// through the +X side in the PolyCube, which inverts tetrahedra of its star
struct ExactPolycubeDisplacedVertex : ::testing::Test
{
  void SetUp() override
  {
    const Mesh m = make_subdivided_cube(3);
    r = PC::compute_exact_polycube(m, normal_labeling(m));
    ASSERT_EQ(r.flipped_tetrahedra + r.flipped_triangles, 0u);
    EXPECT_EQ(r.refined_edges, 0u); // nothing inverted: nothing split
    EXPECT_EQ(r.collapsed_edges, 0u); // nor collapsed
    std::vector<V3> pts;
    surface_arrays(m, pts, tris);
    ns = pts.size();
    ASSERT_GT(r.polycube_points.size(), ns);
    tets = r.tets;
    h = r.polycube_points;
    h[ns][0] = 1.6;
    before = PC::internal::count_inverted_tetrahedra(tets, h);
    ASSERT_GT(before, 0u);
  }

  // after a change of `tets`: the input tetrahedra are positive and fill the same volume, the
  // surface points are where they were in both embeddings, and `tets` is a mesh of the surface
  void expect_same_surface_and_positive_input(double input_volume) const
  {
    const auto after_input = total_and_negative_volume(tets, tets.points);
    EXPECT_EQ(after_input.second, 0u);
    EXPECT_NEAR(after_input.first, input_volume, 1e-12);
    for(std::size_t v = 0; v < ns; ++v)
    {
      EXPECT_EQ(tets.points[v], r.tets.points[v]);
      EXPECT_EQ(h[v], r.polycube_points[v]);
    }
    expect_tetrahedral_mesh_of_the_surface(tets, tris);
  }

  // `repair` (a change of `tets` and `h` that returns a count) counts more than 0 and leaves no
  // inverted tetrahedron, the surface and a positive input of the same volume; called again, it
  // counts 0 and changes nothing. Returns its first count.
  template <class Repair>
  std::size_t expect_full_repair(Repair repair)
  {
    const double input_volume = total_and_negative_volume(tets, tets.points).first;
    const std::size_t count = repair(tets, h);
    EXPECT_GT(count, 0u);
    EXPECT_EQ(tets.points.size(), h.size());
    EXPECT_EQ(PC::internal::count_inverted_tetrahedra(tets, h), 0u);
    expect_same_surface_and_positive_input(input_volume);
    const PC::Tetrahedral_mesh unchanged = tets;
    EXPECT_EQ(repair(tets, h), 0u);
    EXPECT_EQ(tets.tetrahedra, unchanged.tetrahedra);
    return count;
  }

  PC::Polycube_result r;
  std::vector<PC::internal::Tri> tris;
  std::size_t ns = 0;
  PC::Tetrahedral_mesh tets;
  std::vector<V3> h;
  std::size_t before = 0;
};

TEST_F(ExactPolycubeDisplacedVertex, EdgeSplitsAroundInvertedTetrahedra)
{
  const double input_volume = total_and_negative_volume(tets, tets.points).first;
  const std::size_t splits = PC::internal::split_edges_of_inverted_tetrahedra(tets, h, tris);
  EXPECT_GT(splits, 0u);
  EXPECT_EQ(tets.points.size(), h.size());
  EXPECT_EQ(tets.points.size(), r.tets.points.size() + splits);
  EXPECT_GT(tets.tetrahedra.size(), r.tets.tetrahedra.size());
  EXPECT_LT(PC::internal::count_inverted_tetrahedra(tets, h), before);
  expect_same_surface_and_positive_input(input_volume);
}

// an interior vertex pushed out through a side: collapsing one of its edges removes it, and with it
// the tetrahedra it inverts
TEST_F(ExactPolycubeDisplacedVertex, EdgeCollapsesRemoveInvertedTetrahedra)
{
  const std::size_t collapses = expect_full_repair(
    [](PC::Tetrahedral_mesh& t, std::vector<V3>& p) { return PC::internal::collapse_edges_of_inverted_tetrahedra(t, p); });
  EXPECT_EQ(tets.points.size() + collapses, r.tets.points.size()); // one interior point fewer each
  EXPECT_LT(tets.tetrahedra.size(), r.tets.tetrahedra.size());
}

// an interior vertex pushed out through a side: the cavity of its star (or of its star with a
// neighbour's) is filled again by a cone from a new vertex inside it, in the input and the PolyCube
TEST_F(ExactPolycubeDisplacedVertex, CavitiesRefilledAroundInvertedTetrahedra)
{
  expect_full_repair([](PC::Tetrahedral_mesh& t, std::vector<V3>& p) {
    return PC::internal::refill_cavities_of_inverted_tetrahedra(t, p);
  });
  EXPECT_LE(tets.points.size(), r.tets.points.size()); // each cavity's new vertex replaces one of its own
}

// the greedy moves restricted strictly to a region (every vertex but the displaced one) move no
// vertex outside it, not even in their paired moves, and never leave more inverted elements
TEST_F(ExactPolycubeDisplacedVertex, StrictRegionOfTheGreedyMoves)
{
  std::vector<char> region(h.size(), 1);
  region[ns] = 0;
  const std::vector<std::size_t> labels = r.labels;
  const std::vector<V3> start = h;
  const std::size_t inverted = before + PC::internal::count_flipped_triangles(tris, labels, h);
  PC::internal::Greedy_local_untangler untangler(tets, tris, labels, ns, h);
  untangler.restrict_to(&region, true);
  untangler.single_passes(10);
  untangler.paired_rounds(4);
  EXPECT_EQ(h[ns], start[ns]);
  EXPECT_LE(PC::internal::count_inverted_tetrahedra(tets, h) + PC::internal::count_flipped_triangles(tris, labels, h),
            inverted);
}

namespace {

// the facets of `t` in one tetrahedron only (its boundary), each sorted
std::multiset<std::array<std::size_t, 3> > boundary_facets(const PC::Tetrahedral_mesh& t)
{
  std::map<std::array<std::size_t, 3>, int> count;
  for(const auto& T : t.tetrahedra)
    for(int skip = 0; skip < 4; ++skip)
    {
      std::array<std::size_t, 3> f;
      std::size_t n = 0;
      for(int k = 0; k < 4; ++k)
        if(k != skip)
          f[n++] = T[std::size_t(k)];
      std::sort(f.begin(), f.end());
      ++count[f];
    }
  std::multiset<std::array<std::size_t, 3> > out;
  for(const auto& fc : count)
    if(fc.second == 1)
      out.insert(fc.first);
  return out;
}

// `tets` made positive in the input by swapping two vertices where needed
void orient_positively(PC::Tetrahedral_mesh& tets)
{
  for(auto& T : tets.tetrahedra)
    if(PC::internal::is_inverted_tetrahedron(T, tets.points))
      std::swap(T[2], T[3]);
}

// flips `tets` (PolyCube points h) and checks that the inverted tetrahedra go (to `expected_left`),
// while the input stays positive with the same volume and boundary and the points stay
std::size_t expect_flips(PC::Tetrahedral_mesh& tets, std::vector<V3>& h, std::size_t expected_left)
{
  const auto input_before = total_and_negative_volume(tets, tets.points);
  EXPECT_EQ(input_before.second, 0u);
  const auto boundary_before = boundary_facets(tets);
  const std::vector<V3> points = tets.points, image = h;
  const std::size_t flips = PC::internal::flip_inverted_tetrahedra(tets, h, {}, {});
  EXPECT_EQ(total_and_negative_volume(tets, h).second, expected_left);
  const auto input_after = total_and_negative_volume(tets, tets.points);
  EXPECT_EQ(input_after.second, 0u);
  EXPECT_NEAR(input_after.first, input_before.first, 1e-12);
  EXPECT_EQ(boundary_facets(tets), boundary_before);
  EXPECT_EQ(tets.points, points);
  EXPECT_EQ(h, image); // without surface triangles nor moves
  return flips;
}

// two tetrahedra on the facet (0, 1, 2), apexes (0.25, 0.25, 1) and `apex` in the input, the
// second apex inside the first tetrahedron in the PolyCube (which inverts the second)
void two_tetrahedra_on_a_facet(const V3& apex, PC::Tetrahedral_mesh& tets, std::vector<V3>& h)
{
  tets.points = {{{0., 0., 0.}}, {{1., 0., 0.}}, {{0., 1., 0.}}, {{0.25, 0.25, 1.}}, apex};
  tets.number_of_surface_points = 5;
  tets.tetrahedra = {{{0, 1, 2, 3}}, {{2, 1, 0, 4}}};
  orient_positively(tets);
  h = tets.points;
  h[4] = {{0.25, 0.25, 0.5}};
  ASSERT_EQ(total_and_negative_volume(tets, h).second, 1u);
}

} // namespace

// two tetrahedra on a facet, the apex of the second moved inside the first in the PolyCube: the 2-3
// flip of the facet makes three tetrahedra around the edge between the apexes, positive in both
TEST(TetrahedronFlips, TwoThreeFlipOfTheFacetOfAnInvertedTetrahedron)
{
  PC::Tetrahedral_mesh tets;
  std::vector<V3> h;
  two_tetrahedra_on_a_facet({{0.25, 0.25, -1.}}, tets, h);
  EXPECT_EQ(expect_flips(tets, h, 0), 1u);
  EXPECT_EQ(tets.tetrahedra.size(), 3u);
  for(const auto& T : tets.tetrahedra) // around the new edge (3, 4)
    EXPECT_TRUE(std::count(T.begin(), T.end(), 3u) == 1 && std::count(T.begin(), T.end(), 4u) == 1);
}

// the same, but in the input the segment between the apexes misses the facet: the flip would invert
// the input, so nothing is flipped
TEST(TetrahedronFlips, NoFlipThatInvertsTheInput)
{
  PC::Tetrahedral_mesh tets;
  std::vector<V3> h;
  two_tetrahedra_on_a_facet({{2., 2., -1.}}, tets, h);
  const auto before = tets.tetrahedra;
  EXPECT_EQ(expect_flips(tets, h, 1), 0u);
  EXPECT_EQ(tets.tetrahedra, before);
}

// k tetrahedra around the edge (u, w) of a bipyramid over a k-gon, u and w moved sideways past the
// polygon in the PolyCube: the edge is removed, its ring triangulated anew (3-2, 4-4, ... flips)
TEST(TetrahedronFlips, EdgeRemovalsOfBipyramids)
{
  for(std::size_t k = 3; k <= 6; ++k)
  {
    PC::Tetrahedral_mesh tets;
    tets.points = {{{0., 0., 1.}}, {{0., 0., -1.}}};
    for(std::size_t i = 0; i < k; ++i)
    {
      const double a = 2. * CGAL_PI * double(i) / double(k);
      tets.points.push_back({{std::cos(a), std::sin(a), 0.}});
    }
    tets.number_of_surface_points = tets.points.size();
    for(std::size_t i = 0; i < k; ++i)
      tets.tetrahedra.push_back({{0, 1, 2 + i, 2 + (i + 1) % k}});
    orient_positively(tets);
    std::vector<V3> h = tets.points;
    h[0] = {{1.5, 0., 1.}};
    h[1] = {{1.5, 0., -1.}};
    ASSERT_GT(total_and_negative_volume(tets, h).second, 0u) << k;
    EXPECT_GT(expect_flips(tets, h, 0), 0u) << k;
    EXPECT_EQ(tets.tetrahedra.size(), 2 * (k - 2)) << k;
    for(const auto& T : tets.tetrahedra) // the edge (u, w) is gone
      EXPECT_FALSE(std::count(T.begin(), T.end(), 0u) == 1 && std::count(T.begin(), T.end(), 1u) == 1) << k;
  }
}

// on the exact PolyCube of a sphere (a cube): flips that keep the input positive but invert
// tetrahedra in the PolyCube (a 2-3 flip, an edge removal) are undone by the flips of the inverted
// tetrahedra
TEST(TetrahedronFlips, UndoFlipsThatInvertedTetrahedraOfASpherePolycube)
{
  const Mesh m = make_sphere(8);
  const std::vector<std::size_t> labels = normal_labeling(m);
  const PC::Polycube_result r = PC::compute_exact_polycube(m, labels);
  ASSERT_EQ(r.flipped_tetrahedra + r.flipped_triangles, 0u);
  for(const bool edge_removal : {false, true})
  {
    PC::Tetrahedral_mesh tets = r.tets;
    std::vector<V3> h = r.polycube_points;
    // the first flip (in tetrahedron order) of the wanted kind that inverts tetrahedra
    bool made = false;
    {
      PC::internal::Tet_flipper flipper(tets, h);
      for(std::size_t t = 0; t < tets.tetrahedra.size() && !made; ++t)
        for(const PC::internal::Tet_flip& f : flipper.flips_of(t))
          if(flipper.gain(f) < 0 && (f.removed.size() == 2) != edge_removal)
          {
            flipper.apply(f);
            made = true;
            break;
          }
      flipper.compact();
    }
    ASSERT_TRUE(made) << edge_removal;
    ASSERT_GT(total_and_negative_volume(tets, h).second, 0u);
    EXPECT_GT(expect_flips(tets, h, 0), 0u) << edge_removal;
  }
}

// the polygon triangulations behind the edge removals: the Catalan numbers, each of k - 2 triangles
// the unit cube cut into the six tetrahedra around its diagonal (0, 7), no interior vertex, the
// corner (1, 1, 0) moved in to (0.55, 0.45, 0.5) in the PolyCube, past the plane y = z of the
// tetrahedron (0, 1, 3, 7), which inverts it: there is no interior vertex to move, so the star of a
// surface vertex (the whole cube) is filled again by a cone from a new interior vertex (the cube's
// PolyCube boundary still has a kernel); the surface triangles and points stay
TEST(CavityRefill, StarOfASurfaceVertexFromANewVertex)
{
  PC::Tetrahedral_mesh tets;
  for(std::size_t v = 0; v < 8; ++v)
    tets.points.push_back({{double(v & 1), double((v >> 1) & 1), double((v >> 2) & 1)}});
  tets.number_of_surface_points = 8;
  tets.tetrahedra = {{{0, 1, 3, 7}}, {{0, 3, 2, 7}}, {{0, 2, 6, 7}}, {{0, 6, 4, 7}}, {{0, 4, 5, 7}}, {{0, 5, 1, 7}}};
  orient_positively(tets);
  std::vector<V3> h = tets.points;
  h[3] = {{0.55, 0.45, 0.5}};
  ASSERT_EQ(total_and_negative_volume(tets, h).second, 1u);
  const auto boundary_before = boundary_facets(tets);
  EXPECT_EQ(boundary_before.size(), 12u);
  const std::vector<V3> surface = tets.points;
  // the cavity of the whole cube: its boundary is the 12 surface triangles; one tetrahedron, or
  // two that share only a vertex or an edge, are (not) one closed surface around a ball
  PC::internal::Cavity cube, one, pinched, edge;
  ASSERT_TRUE(PC::internal::make_cavity_of_tetrahedra({0, 1, 2, 3, 4, 5}, tets.tetrahedra, cube));
  EXPECT_EQ(cube.cone.size(), 12u);
  EXPECT_TRUE(PC::internal::make_cavity_of_tetrahedra({0}, tets.tetrahedra, one));
  EXPECT_EQ(one.cone.size(), 4u);
  EXPECT_FALSE(PC::internal::make_cavity_of_tetrahedra({0, 3}, tets.tetrahedra, edge)); // the diagonal only
  PC::Tetrahedral_mesh apart = tets;
  apart.points.push_back({{-1., -1., -1.}});
  apart.points.push_back({{-1., 0., -1.}});
  apart.points.push_back({{0., -1., -1.}});
  apart.tetrahedra.push_back({{0, 8, 9, 10}});
  EXPECT_FALSE(PC::internal::make_cavity_of_tetrahedra({0, 6}, apart.tetrahedra, pinched)); // vertex 0 only
  // the repair
  EXPECT_EQ(PC::internal::refill_cavities_of_inverted_tetrahedra(tets, h), 1u);
  EXPECT_EQ(total_and_negative_volume(tets, h).second, 0u);
  const auto input = total_and_negative_volume(tets, tets.points);
  EXPECT_EQ(input.second, 0u);
  EXPECT_NEAR(input.first, 1., 1e-12);
  EXPECT_EQ(boundary_facets(tets), boundary_before);
  ASSERT_EQ(tets.points.size(), 9u); // the new vertex, after the surface's
  ASSERT_EQ(h.size(), 9u);
  EXPECT_TRUE(std::equal(surface.begin(), surface.end(), tets.points.begin()));
  EXPECT_EQ(tets.tetrahedra.size(), 12u); // the cone over the surface triangles
  for(const auto& T : tets.tetrahedra)
    EXPECT_EQ(std::count(T.begin(), T.end(), 8u), 1);
  for(int a = 0; a < 3; ++a) // inside the cube in the input
    EXPECT_TRUE(tets.points[8][std::size_t(a)] > 0. && tets.points[8][std::size_t(a)] < 1.);
}

TEST(TetrahedronFlips, PolygonTriangulations)
{
  const std::size_t catalan[] = {1, 1, 2, 5, 14, 42, 132};
  for(std::size_t k = 3; k <= 8; ++k)
  {
    std::vector<std::vector<std::array<std::size_t, 3> > > ts;
    PC::internal::polygon_triangulations(0, k - 1, ts);
    EXPECT_EQ(ts.size(), catalan[k - 2]) << k;
    std::set<std::vector<std::array<std::size_t, 3> > > distinct;
    for(auto t : ts)
    {
      EXPECT_EQ(t.size(), k - 2);
      std::sort(t.begin(), t.end());
      distinct.insert(t);
    }
    EXPECT_EQ(distinct.size(), ts.size()) << k;
  }
}

// the larger sets of interior vertices whose cavity is filled again when no single vertex, pair or
// triangle of them repairs it: the paths u - w - x (x not a neighbour of u), then u with its
// interior neighbours within one and two steps, as long as they are small enough
TEST_F(ExactPolycubeDisplacedVertex, LargerCavitiesArePathsThenRings)
{
  std::vector<std::set<std::size_t> > adjacent(tets.points.size());
  for(const PC::internal::Tet& T : tets.tetrahedra)
    for(std::size_t a : T)
      for(std::size_t b : T)
        if(a != b && a >= ns && b >= ns)
          adjacent[a].insert(b);
  const auto neighbours = [&](std::size_t v) { return std::vector<std::size_t>(adjacent[v].begin(), adjacent[v].end()); };
  std::size_t u = std::size_t(-1), expected_paths = 0;
  for(std::size_t a = ns; a < tets.points.size() && u == std::size_t(-1); ++a)
  {
    std::size_t paths = 0;
    for(std::size_t w : adjacent[a])
      for(std::size_t x : adjacent[w])
        paths += x != a && adjacent[a].count(x) == 0 ? 1 : 0;
    if(paths > 0)
    {
      u = a;
      expected_paths = paths;
    }
  }
  ASSERT_NE(u, std::size_t(-1)) << "an interior vertex with an interior vertex two steps away";
  std::set<std::size_t> one_ring(adjacent[u].begin(), adjacent[u].end()), two_rings;
  one_ring.insert(u);
  for(std::size_t v : one_ring)
  {
    two_rings.insert(v);
    two_rings.insert(adjacent[v].begin(), adjacent[v].end());
  }
  ASSERT_GT(two_rings.size(), one_ring.size());
  const std::size_t large = two_rings.size();
  const auto sets = PC::internal::larger_cavity_sets(u, neighbours, large);
  ASSERT_EQ(sets.size(), expected_paths + 2);
  std::set<std::vector<std::size_t> > distinct;
  for(std::size_t k = 0; k < expected_paths; ++k)
  {
    const std::vector<std::size_t>& S = sets[k];
    ASSERT_EQ(S.size(), 3u);
    EXPECT_TRUE(std::is_sorted(S.begin(), S.end()));
    EXPECT_TRUE(distinct.insert(S).second);
    ASSERT_EQ(std::count(S.begin(), S.end(), u), 1);
    // the two others: one neighbour of u, and one neighbour of it that is not a neighbour of u
    std::vector<std::size_t> others;
    for(std::size_t v : S)
      if(v != u)
        others.push_back(v);
    const bool first_is_w = adjacent[u].count(others[0]) > 0 && adjacent[u].count(others[1]) == 0;
    const bool second_is_w = adjacent[u].count(others[1]) > 0 && adjacent[u].count(others[0]) == 0;
    ASSERT_TRUE(first_is_w || second_is_w);
    EXPECT_EQ(adjacent[others[0]].count(others[1]), 1u);
  }
  EXPECT_EQ(std::set<std::size_t>(sets[expected_paths].begin(), sets[expected_paths].end()), one_ring);
  EXPECT_EQ(std::set<std::size_t>(sets[expected_paths + 1].begin(), sets[expected_paths + 1].end()), two_rings);
  // the rings only while they are small enough
  EXPECT_EQ(PC::internal::larger_cavity_sets(u, neighbours, large - 1).size(), expected_paths + 1);
  EXPECT_EQ(PC::internal::larger_cavity_sets(u, neighbours, one_ring.size() - 1).size(), expected_paths);
}

// the cavity of one or two neighbouring interior vertices is a ball whose kernel holds their
// positions; that of two interior vertices with disjoint stars is two balls, refused
TEST_F(ExactPolycubeDisplacedVertex, CavityOfNeighbouringInteriorVertices)
{
  std::vector<std::vector<std::size_t> > vertex_tets(tets.points.size());
  for(std::size_t t = 0; t < tets.tetrahedra.size(); ++t)
    for(std::size_t v : tets.tetrahedra[t])
      vertex_tets[v].push_back(t);
  const std::size_t u = ns;
  std::set<std::size_t> star_vertices;
  for(std::size_t t : vertex_tets[u])
    star_vertices.insert(tets.tetrahedra[t].begin(), tets.tetrahedra[t].end());
  std::size_t w = std::size_t(-1), far = std::size_t(-1);
  for(std::size_t v : star_vertices)
    if(v > u && w == std::size_t(-1))
      w = v;
  for(std::size_t v = ns + 1; v < tets.points.size() && far == std::size_t(-1); ++v)
  {
    bool disjoint = star_vertices.count(v) == 0;
    for(std::size_t t : vertex_tets[v])
      for(std::size_t x : tets.tetrahedra[t])
        disjoint = disjoint && star_vertices.count(x) == 0;
    if(disjoint)
      far = v;
  }
  ASSERT_NE(w, std::size_t(-1)) << "an interior neighbour of the first interior vertex";
  PC::internal::Cavity one, two, apart;
  ASSERT_TRUE(PC::internal::make_cavity({u}, tets.tetrahedra, vertex_tets, one));
  EXPECT_EQ(one.tetrahedra.size(), vertex_tets[u].size());
  EXPECT_EQ(one.cone.size(), vertex_tets[u].size()); // each tetrahedron of a star has one face on its link
  ASSERT_TRUE(PC::internal::make_cavity({u, w}, tets.tetrahedra, vertex_tets, two));
  std::size_t around_edge = 0;
  for(std::size_t t : vertex_tets[u])
    around_edge += std::count(tets.tetrahedra[t].begin(), tets.tetrahedra[t].end(), w);
  EXPECT_EQ(two.tetrahedra.size(), vertex_tets[u].size() + vertex_tets[w].size() - around_edge);
  EXPECT_EQ(two.cone.size(), two.tetrahedra.size() - around_edge);
  // in the input, the kernel of the pair's cavity is not empty, and its centre sees every face
  V3 centre;
  ASSERT_TRUE(PC::internal::cone_chebyshev_centre(two.cone, tets.points, centre));
  for(PC::internal::Tet C : two.cone)
  {
    std::vector<V3> p(4);
    for(int k = 0; k < 4; ++k)
      p[std::size_t(k)] = C[std::size_t(k)] == PC::internal::Cavity::apex ? centre : tets.points[C[std::size_t(k)]];
    EXPECT_FALSE(PC::internal::is_inverted_tetrahedron({{0, 1, 2, 3}}, p));
  }
  // the PolyCube star of the vertex pushed out to x = 1.6: its kernel lies inside the cube, where
  // the cone from its centre is positive
  V3 image;
  ASSERT_TRUE(PC::internal::cone_chebyshev_centre(one.cone, h, image));
  EXPECT_LT(image[0], 1.);
  for(PC::internal::Tet C : one.cone)
  {
    std::vector<V3> p(4);
    for(int k = 0; k < 4; ++k)
      p[std::size_t(k)] = C[std::size_t(k)] == PC::internal::Cavity::apex ? image : h[C[std::size_t(k)]];
    EXPECT_FALSE(PC::internal::is_inverted_tetrahedron({{0, 1, 2, 3}}, p));
  }
  ASSERT_NE(far, std::size_t(-1)) << "an interior vertex whose star does not touch that of the first";
  EXPECT_FALSE(PC::internal::make_cavity({u, far}, tets.tetrahedra, vertex_tets, apart));
}

// a chart-interior vertex pushed out of its PolyCube face, past a side: the chart is embedded
// again with mean value weights, the other charts and the boundary stay, and the volume follows
TEST_F(ExactPolycubeDisplacedVertex, ChartEmbeddedAgainAfterAnInteriorVertexLeftItsFace)
{
  namespace I = PC::internal;
  const std::vector<V3> exact = r.polycube_points;
  const std::vector<V3> input(r.tets.points.begin(), r.tets.points.begin() + std::ptrdiff_t(ns));
  const I::Chart_decomposition cd = I::compute_charts(tris, r.labels);
  ASSERT_EQ(cd.chart_label.size(), 6u);
  const I::Chart_loops cl = I::chart_loops(cd, tris, ns);
  // an interior vertex of the +X chart, moved in y past the chart's side (beyond the cube)
  std::size_t moved = ns;
  for(std::size_t v : cd.chart_vertices[cd.face_chart[0]])
    if(cl.charts_at[v] == 1)
      moved = v;
  ASSERT_LT(moved, ns);
  const std::size_t chart = cd.face_chart[0];
  const int axis = int(PC::label_axis(cd.chart_label[chart]));
  const int i = (axis + 1) % 3;
  double lo = exact[0][i], hi = exact[0][i];
  for(std::size_t v = 0; v < ns; ++v)
  {
    lo = std::min(lo, exact[v][i]);
    hi = std::max(hi, exact[v][i]);
  }
  std::vector<V3> moved_out = exact;
  moved_out[moved][i] = hi + 0.5 * (hi - lo);
  ASSERT_GT(I::count_flipped_triangles(tris, r.labels, moved_out), 0u);
  I::Foldover_free_untangler::Settings fs;
  const I::Chart_reembedding re = I::reembed_inverted_charts(r.tets, cd, tris, input, r.labels, moved_out, 1., fs);
  EXPECT_EQ(re.charts, 1u);
  std::size_t interior = 0;
  for(std::size_t v : cd.chart_vertices[chart])
    interior += cl.charts_at[v] == 1 ? 1 : 0;
  EXPECT_EQ(re.moved_vertices, interior); // the boundary was in order: kept
  EXPECT_EQ(I::count_flipped_triangles(tris, r.labels, re.points), 0u);
  EXPECT_EQ(I::count_inverted_tetrahedra(r.tets, re.points), 0u);
  for(std::size_t v = 0; v < ns; ++v)
  {
    if(cl.charts_at[v] == 1 &&
       std::binary_search(cd.chart_vertices[chart].begin(), cd.chart_vertices[chart].end(), v))
    {
      // inside the face, on the chart's plane
      EXPECT_EQ(re.points[v][axis], exact[v][axis]);
      EXPECT_GT(re.points[v][i], lo);
      EXPECT_LT(re.points[v][i], hi);
    }
    else
      EXPECT_EQ(re.points[v], exact[v]) << v; // the boundary and the other charts stay
  }
  // nothing inverted on the surface: nothing embedded again
  const I::Chart_reembedding none = I::reembed_inverted_charts(r.tets, cd, tris, input, r.labels, exact, 1., fs);
  EXPECT_EQ(none.charts, 0u);
  EXPECT_EQ(none.points, exact);
}

// a concave PolyCube face (an L): the mean value embedding of a square grid inverts triangles at
// the concave corner; untangled in the plane with the boundary fixed, none is inverted, the
// boundary and the chart plane stay
TEST(ChartEmbedding, ConcaveFaceUntangledInItsPlane)
{
  namespace I = PC::internal;
  const std::size_t n = 5; // a 5 x 5 grid of [0, 4]^2 in the plane z = 1, label +Z
  std::vector<V3> input;
  for(std::size_t j = 0; j < n; ++j)
    for(std::size_t i = 0; i < n; ++i)
      input.push_back({{double(i), double(j), 1.}});
  std::vector<I::Tri> tris;
  for(std::size_t j = 0; j + 1 < n; ++j)
    for(std::size_t i = 0; i + 1 < n; ++i)
    {
      const std::size_t a = j * n + i, b = a + 1, c = a + n, d = c + 1;
      tris.push_back({{a, b, d}});
      tris.push_back({{a, d, c}});
    }
  // the square's boundary, counterclockwise from (0, 0), placed on the L [0,4]^2 minus ]2,4]^2
  // with the same unit steps
  std::vector<std::size_t> walk;
  for(std::size_t i = 0; i < 4; ++i)
    walk.push_back(i);
  for(std::size_t j = 0; j < 4; ++j)
    walk.push_back(j * n + 4);
  for(std::size_t i = 4; i > 0; --i)
    walk.push_back(4 * n + i);
  for(std::size_t j = 4; j > 0; --j)
    walk.push_back(j * n);
  const double L[16][2] = {{0, 0}, {1, 0}, {2, 0}, {3, 0}, {4, 0}, {4, 1}, {4, 2}, {3, 2},
                           {2, 2}, {2, 3}, {2, 4}, {1, 4}, {0, 4}, {0, 3}, {0, 2}, {0, 1}};
  std::vector<V3> p = input;
  std::vector<std::size_t> charts_at(input.size(), 1);
  for(std::size_t k = 0; k < walk.size(); ++k)
  {
    p[walk[k]] = {{L[k][0], L[k][1], 1.}};
    charts_at[walk[k]] = 2;
  }
  std::vector<std::size_t> faces(tris.size());
  for(std::size_t f = 0; f < faces.size(); ++f)
    faces[f] = f;
  const std::vector<std::size_t> labels(tris.size(), 4);
  ASSERT_TRUE(I::embed_chart_interior(faces, tris, charts_at, 4, input, p));
  ASSERT_GT(I::count_flipped_triangles(tris, labels, p), 0u); // the mean value embedding folds
  const std::vector<V3> embedded = p;
  I::untangle_chart_in_plane(faces, tris, charts_at, 4, input, p, I::Foldover_free_untangler::Settings());
  EXPECT_EQ(I::count_flipped_triangles(tris, labels, p), 0u);
  for(std::size_t v = 0; v < p.size(); ++v)
  {
    EXPECT_EQ(p[v][2], 1.);
    if(charts_at[v] != 1)
      EXPECT_EQ(p[v], embedded[v]) << v;
    else
    {
      // inside the L
      EXPECT_GT(std::min(p[v][0], p[v][1]), 0.);
      EXPECT_LT(std::max(p[v][0], p[v][1]), 4.);
      EXPECT_FALSE(p[v][0] > 2. && p[v][1] > 2.) << v;
    }
  }
}

// --- chart polygons, straight boundaries, small-chart merge (§4) ------------------------------

namespace {

// a loop over points 0..n-1 of `p`, every point a corner
PC::internal::Chart_loop corner_loop(std::size_t n)
{
  PC::internal::Chart_loop loop;
  for(std::size_t i = 0; i < n; ++i)
  {
    loop.vertices.push_back(i);
    loop.corners.push_back(i);
  }
  return loop;
}

// points in the plane z = 1 (label +Z: in-plane axes x, y, counterclockwise seen from +z)
std::vector<V3> plane_points(const std::vector<std::pair<double, double> >& xy)
{
  std::vector<V3> p;
  for(const auto& q : xy)
    p.push_back(V3{{q.first, q.second, 1.}});
  return p;
}

} // namespace

TEST(ChartPolygons, OrientationAndSimplicity)
{
  using PC::internal::corner_polygon_area2;
  using PC::internal::corner_polygons_are_simple;
  const std::size_t plus_z = 4; // +Z
  ASSERT_EQ(PC::label_axis(plus_z), 2u);
  ASSERT_GT(PC::label_sign(plus_z), 0);
  // a counterclockwise square, and the same square clockwise
  const std::vector<V3> square = plane_points({{0, 0}, {1, 0}, {1, 1}, {0, 1}});
  const std::vector<V3> reversed = plane_points({{0, 0}, {0, 1}, {1, 1}, {1, 0}});
  EXPECT_DOUBLE_EQ(corner_polygon_area2(corner_loop(4), plus_z, square), 2.);
  EXPECT_DOUBLE_EQ(corner_polygon_area2(corner_loop(4), plus_z, reversed), -2.);
  EXPECT_DOUBLE_EQ(corner_polygon_area2(corner_loop(4), plus_z + 1, square), -2.); // seen from -z
  EXPECT_TRUE(corner_polygons_are_simple({corner_loop(4)}, plus_z, square, 1e-12));
  // an L (six corners) is simple
  const std::vector<V3> ell = plane_points({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}});
  EXPECT_TRUE(corner_polygons_are_simple({corner_loop(6)}, plus_z, ell, 1e-12));
  EXPECT_GT(corner_polygon_area2(corner_loop(6), plus_z, ell), 0.);
  // a rectilinear polygon with the right turns whose notch crosses the opposite side
  const std::vector<V3> crossing =
    plane_points({{0, 0}, {3, 0}, {3, 2}, {2, 2}, {2, -1}, {1, -1}, {1, 2}, {0, 2}});
  EXPECT_FALSE(corner_polygons_are_simple({corner_loop(8)}, plus_z, crossing, 1e-12));
  // a notch whose bottom touches the opposite side (collinear overlap)
  const std::vector<V3> touching =
    plane_points({{0, 0}, {3, 0}, {3, 2}, {2, 2}, {2, 0}, {1, 0}, {1, 2}, {0, 2}});
  EXPECT_FALSE(corner_polygons_are_simple({corner_loop(8)}, plus_z, touching, 1e-12));
  // a zero-length side
  const std::vector<V3> degenerate = plane_points({{0, 0}, {1, 0}, {1, 0}, {1, 1}, {0, 1}});
  EXPECT_FALSE(corner_polygons_are_simple({corner_loop(5)}, plus_z, degenerate, 1e-12));
  // and why, as polycube_chart_defects() reports it
  using PC::internal::Chart_polygon_status;
  using PC::internal::corner_polygons_status;
  EXPECT_EQ(corner_polygons_status({corner_loop(4)}, plus_z, square, 1e-12), Chart_polygon_status::VALID);
  EXPECT_EQ(corner_polygons_status({corner_loop(8)}, plus_z, crossing, 1e-12), Chart_polygon_status::SIDES_CROSS);
  EXPECT_EQ(corner_polygons_status({corner_loop(8)}, plus_z, touching, 1e-12), Chart_polygon_status::SIDES_CROSS);
  EXPECT_EQ(corner_polygons_status({corner_loop(5)}, plus_z, degenerate, 1e-12), Chart_polygon_status::ZERO_LENGTH_SIDE);
  EXPECT_STREQ(PC::internal::chart_polygon_status_name(Chart_polygon_status::VALID), "valid");
  EXPECT_STREQ(PC::internal::chart_polygon_status_name(Chart_polygon_status::NO_LOOP), "no_boundary");
  EXPECT_STREQ(PC::internal::chart_polygon_status_name(Chart_polygon_status::TOO_FEW_CORNERS), "too_few_corners");
  EXPECT_STREQ(PC::internal::chart_polygon_status_name(Chart_polygon_status::WRONG_ORIENTATION), "wrong_orientation");
  EXPECT_STREQ(PC::internal::chart_polygon_status_name(Chart_polygon_status::ZERO_LENGTH_SIDE), "zero_length_side");
  EXPECT_STREQ(PC::internal::chart_polygon_status_name(Chart_polygon_status::SIDES_CROSS), "sides_cross");
  EXPECT_STREQ(PC::internal::chart_polygon_status_name(Chart_polygon_status::HOLE_OUTSIDE), "hole_outside");
}

TEST(ChartPolygons, HolesLieInsideTheOuterLoopAndOutsideEachOther)
{
  using PC::internal::Chart_loop;
  using PC::internal::Chart_polygon_status;
  const std::size_t plus_z = 4; // +Z
  // an outer square [0, 4]^2 (points 0..3, counterclockwise) and three clockwise unit squares:
  // inside it (4..7), beside it (8..11), and inside the first hole (12..15, a quarter unit)
  const std::vector<V3> p = plane_points({{0, 0}, {4, 0}, {4, 4}, {0, 4},
                                          {1, 1}, {1, 2}, {2, 2}, {2, 1},
                                          {5, 1}, {5, 2}, {6, 2}, {6, 1},
                                          {1.25, 1.25}, {1.25, 1.5}, {1.5, 1.5}, {1.5, 1.25}});
  const auto loop_from = [](std::size_t first) {
    Chart_loop loop;
    for(std::size_t i = 0; i < 4; ++i)
    {
      loop.vertices.push_back(first + i);
      loop.corners.push_back(i);
    }
    return loop;
  };
  EXPECT_TRUE(PC::internal::corner_polygon_contains(loop_from(0), plus_z, p, p[4]));
  EXPECT_FALSE(PC::internal::corner_polygon_contains(loop_from(0), plus_z, p, p[8]));
  EXPECT_TRUE(PC::internal::corner_polygon_contains(loop_from(4), plus_z, p, p[12]));
  PC::internal::Chart_decomposition cd;
  cd.chart_label = {plus_z};
  PC::internal::Chart_loops cl;
  const auto status = [&](std::vector<std::size_t> firsts) {
    cl.loops.assign(1, {});
    for(std::size_t f : firsts)
      cl.loops[0].push_back(loop_from(f));
    return PC::internal::chart_polygon_status(cl, cd, 0, p, 1e-12);
  };
  EXPECT_EQ(status({0}), Chart_polygon_status::VALID);
  EXPECT_EQ(status({0, 4}), Chart_polygon_status::VALID);
  EXPECT_EQ(status({4, 0}), Chart_polygon_status::VALID); // the outer loop is the largest, wherever it is listed
  // simple, rightly oriented loops that do not cross, but no polygon with holes
  EXPECT_EQ(status({0, 8}), Chart_polygon_status::HOLE_OUTSIDE);
  EXPECT_EQ(status({0, 4, 12}), Chart_polygon_status::HOLE_OUTSIDE);
  EXPECT_EQ(status({0, 4, 8}), Chart_polygon_status::HOLE_OUTSIDE);
}

TEST(ChartPolygons, LoopsOfAnExactPolycubeAndArcLengthPlacement)
{
  const Mesh m = make_l_shape(3);
  const std::vector<std::size_t> labels = normal_labeling(m);
  const PC::Polycube_result r = PC::compute_exact_polycube(m, labels);
  std::vector<V3> pts;
  std::vector<PC::internal::Tri> tris;
  surface_arrays(m, pts, tris);
  const PC::internal::Chart_decomposition cd = PC::internal::compute_charts(tris, labels);
  const PC::internal::Chart_loops cl = PC::internal::chart_loops(cd, tris, pts.size());
  ASSERT_EQ(cl.loops.size(), 8u);
  std::map<std::size_t, std::size_t> corners_per_chart; // corner count -> charts
  for(std::size_t c = 0; c < cd.chart_label.size(); ++c)
  {
    ASSERT_EQ(cl.loops[c].size(), 1u); // every chart of the L is a disk
    ++corners_per_chart[cl.loops[c][0].corners.size()];
    EXPECT_TRUE(PC::internal::chart_polygon_is_valid(cl, cd, c, r.polycube_points, 1e-9 * r.bbox_diagonal)) << "chart " << c;
    // the same polygon mirrored in its plane is clockwise
    std::vector<V3> mirrored = r.polycube_points;
    const int i = PC::internal::in_plane_axes(cd.chart_label[c]).first;
    for(V3& q : mirrored)
      q[std::size_t(i)] = -q[std::size_t(i)];
    EXPECT_FALSE(PC::internal::chart_polygon_is_valid(cl, cd, c, mirrored, 1e-9 * r.bbox_diagonal)) << "chart " << c;
  }
  // the two L-shaped faces have 6 corners, the six rectangles 4
  EXPECT_EQ(corners_per_chart[6], 2u);
  EXPECT_EQ(corners_per_chart[4], 6u);
  EXPECT_EQ(PC::internal::invalid_chart_polygons(cd, tris, r.polycube_points, pts.size(), 1e-9 * r.bbox_diagonal).size(), 0u);

  // the public report of what is wrong, chart by chart: nothing here
  ASSERT_EQ(r.labels, labels);
  EXPECT_TRUE(PC::polycube_chart_defects(m, r).empty());
  // the PolyCube mirrored along x: every face of a chart of axis y or z is clockwise and all its
  // triangles inverted; the faces of axis x are only moved
  PC::Polycube_result mirrored = r;
  for(auto& q : mirrored.polycube_points)
    q[0] = -q[0];
  const std::vector<PC::Polycube_chart_defect> defects = PC::polycube_chart_defects(m, mirrored);
  std::size_t mirrored_charts = 0, mirrored_faces = 0;
  for(std::size_t c = 0; c < cd.chart_label.size(); ++c)
    mirrored_charts += PC::label_axis(cd.chart_label[c]) != 0 ? 1 : 0;
  for(std::size_t f = 0; f < labels.size(); ++f)
    mirrored_faces += PC::label_axis(labels[f]) != 0 ? 1 : 0;
  ASSERT_EQ(defects.size(), mirrored_charts);
  ASSERT_GT(mirrored_charts, 0u);
  std::size_t faces = 0;
  for(std::size_t i = 0; i < defects.size(); ++i)
  {
    const PC::Polycube_chart_defect& d = defects[i];
    if(i > 0)
      EXPECT_LT(defects[i - 1].face, d.face);
    // an independent look at the chart of d.face
    const std::size_t c = cd.face_chart[d.face];
    std::size_t chart_faces = 0, first = labels.size();
    for(std::size_t f = 0; f < labels.size(); ++f)
      if(cd.face_chart[f] == c)
      {
        ++chart_faces;
        first = std::min(first, f);
      }
    EXPECT_EQ(first, d.face);
    EXPECT_EQ(d.label, labels[d.face]);
    EXPECT_EQ(d.faces, chart_faces);
    EXPECT_EQ(d.inverted_triangles, chart_faces);
    EXPECT_EQ(d.loops, 1u);
    EXPECT_EQ(d.corners, cl.loops[c][0].corners.size());
    EXPECT_EQ(d.genus, 0u);
    EXPECT_EQ(d.polygon, "wrong_orientation");
    EXPECT_NE(PC::label_axis(d.label), 0u);
    faces += d.faces;
  }
  EXPECT_EQ(faces, mirrored_faces);

  // arc-length placement: corners stay, every other loop vertex lands on its side, in order, at
  // its arc-length parameter; checked here with distances along the side
  std::vector<V3> q = r.polycube_points;
  // scramble the boundary positions along their lines first
  for(std::size_t v = 0; v < pts.size(); ++v)
    if(cl.charts_at[v] == 2)
      for(int a = 0; a < 3; ++a)
        q[v][a] += 0.01 * double((v * 7) % 5);
  for(std::size_t c = 0; c < cd.chart_label.size(); ++c)
    PC::internal::place_loop_by_arc_length(cl.loops[c][0], pts, q);
  for(std::size_t c = 0; c < cd.chart_label.size(); ++c)
  {
    const PC::internal::Chart_loop& loop = cl.loops[c][0];
    const std::size_t k = loop.corners.size(), n = loop.vertices.size();
    for(std::size_t s = 0; s < k; ++s)
    {
      const std::size_t b = loop.corners[s], e = s + 1 < k ? loop.corners[s + 1] : loop.corners[0] + n;
      const V3 A = r.polycube_points[loop.vertices[b]], B = r.polycube_points[loop.vertices[e % n]];
      EXPECT_EQ(q[loop.vertices[b]], A);
      double input_total = 0.;
      for(std::size_t i = b; i < e; ++i)
        input_total += PC::internal::norm3(PC::internal::sub3(pts[loop.vertices[(i + 1) % n]], pts[loop.vertices[i % n]]));
      const double side = PC::internal::norm3(PC::internal::sub3(B, A));
      double input_run = 0., previous = 0.;
      for(std::size_t i = b + 1; i < e; ++i)
      {
        input_run += PC::internal::norm3(PC::internal::sub3(pts[loop.vertices[i % n]], pts[loop.vertices[(i - 1) % n]]));
        const V3& x = q[loop.vertices[i % n]];
        const double from_a = PC::internal::norm3(PC::internal::sub3(x, A)), to_b = PC::internal::norm3(PC::internal::sub3(B, x));
        EXPECT_NEAR(from_a + to_b, side, 1e-12 * r.bbox_diagonal); // on the segment
        EXPECT_NEAR(from_a / side, input_run / input_total, 1e-12);   // at its arc-length parameter
        EXPECT_GT(from_a, previous);                                   // in order
        previous = from_a;
      }
    }
  }
}

// A side whose vertices are out of order along its PolyCube edge (here two of them swapped)
// inverts the triangles along it; unfold_chart_sides() places it again by arc length, once for
// its two charts, and leaves ordered sides alone.
TEST(ChartPolygons, UnfoldingAChartSide)
{
  const Mesh m = make_l_shape(3);
  const std::vector<std::size_t> labels = normal_labeling(m);
  const PC::Polycube_result r = PC::compute_exact_polycube(m, labels);
  ASSERT_EQ(r.flipped_triangles, 0u);
  std::vector<V3> pts;
  std::vector<PC::internal::Tri> tris;
  surface_arrays(m, pts, tris);
  const PC::internal::Chart_decomposition cd = PC::internal::compute_charts(tris, labels);
  const PC::internal::Chart_loops cl = PC::internal::chart_loops(cd, tris, pts.size());
  const double tol = 1e-9 * r.bbox_diagonal;
  std::vector<V3> q = r.polycube_points;
  EXPECT_EQ(PC::internal::unfold_chart_sides(cd, tris, pts, q, tol), 0u);
  EXPECT_EQ(q, r.polycube_points);
  // the first side with two vertices between its corners: swap them
  const PC::internal::Chart_loop* loop = nullptr;
  std::size_t side = 0;
  for(std::size_t c = 0; c < cd.chart_label.size() && loop == nullptr; ++c)
  {
    const PC::internal::Chart_loop& l = cl.loops[c][0];
    for(std::size_t s = 0; s + 1 < l.corners.size() && loop == nullptr; ++s)
      if(l.corners[s + 1] - l.corners[s] >= 3)
      {
        loop = &l;
        side = s;
      }
  }
  ASSERT_NE(loop, nullptr);
  const std::size_t v1 = loop->vertices[loop->corners[side] + 1], v2 = loop->vertices[loop->corners[side] + 2];
  std::swap(q[v1], q[v2]);
  EXPECT_FALSE(PC::internal::side_is_ordered(*loop, side, q, tol));
  EXPECT_GT(PC::internal::count_flipped_triangles(tris, labels, q), 0u);
  EXPECT_EQ(PC::internal::unfold_chart_sides(cd, tris, pts, q, tol), 1u);
  EXPECT_TRUE(PC::internal::side_is_ordered(*loop, side, q, tol));
  EXPECT_EQ(PC::internal::count_flipped_triangles(tris, labels, q), 0u);
  EXPECT_EQ(PC::internal::unfold_chart_sides(cd, tris, pts, q, tol), 0u);
}

TEST(ChartPolygons, StraightBoundariesOnTheSphere)
{
  // the sphere's normal labeling has curved chart boundaries: after the exact PolyCube, the
  // straight-boundary step puts them on the PolyCube edges and keeps every element positive
  const Mesh m = make_sphere(8);
  const std::vector<std::size_t> labels = normal_labeling(m);
  const PC::Polycube_result r = PC::compute_exact_polycube(m, labels);
  std::vector<V3> pts;
  std::vector<PC::internal::Tri> tris;
  surface_arrays(m, pts, tris);
  const PC::internal::Chart_decomposition cd = PC::internal::compute_charts(tris, r.labels);
  PC::internal::Foldover_free_untangler::Settings fs;
  const PC::internal::Straight_boundaries sb =
    PC::internal::straighten_boundaries_and_untangle(r.tets, cd, tris, pts, r.labels, r.polycube_points, r.bbox_diagonal, fs);
  EXPECT_EQ(sb.valid_charts, 6u);
  EXPECT_EQ(sb.invalid_charts, 0u);
  EXPECT_EQ(sb.inverted_tetrahedra, 0u);
  EXPECT_EQ(sb.inverted_triangles, 0u);
  // every vertex between two charts is on the line where their planes meet, strictly between the
  // two corners of its side: it shares two coordinates with its corners (checked per chart pair)
  const PC::internal::Chart_loops cl = PC::internal::chart_loops(cd, tris, pts.size());
  std::size_t on_edges = 0;
  for(std::size_t c = 0; c < cd.chart_label.size(); ++c)
    for(const PC::internal::Chart_loop& loop : cl.loops[c])
      for(std::size_t s = 0; s < loop.corners.size(); ++s)
      {
        const std::size_t n = loop.vertices.size(), k = loop.corners.size();
        const std::size_t b = loop.corners[s], e = s + 1 < k ? loop.corners[s + 1] : loop.corners[0] + n;
        const V3 &A = sb.points[loop.vertices[b]], &B = sb.points[loop.vertices[e % n]];
        for(std::size_t i = b + 1; i < e; ++i)
        {
          const V3& x = sb.points[loop.vertices[i % n]];
          int equal = 0;
          for(int a = 0; a < 3; ++a)
            if(A[a] == B[a])
            {
              EXPECT_EQ(x[a], A[a]);
              ++equal;
            }
            else
            {
              EXPECT_GT(x[a], std::min(A[a], B[a]));
              EXPECT_LT(x[a], std::max(A[a], B[a]));
            }
          EXPECT_EQ(equal, 2);
          ++on_edges;
        }
      }
  EXPECT_GT(on_edges, 0u);
  EXPECT_EQ(sb.placed_vertices, std::size_t(std::count_if(cl.charts_at.begin(), cl.charts_at.end(), [](std::size_t n) { return n >= 2; })));
}

TEST(ChartPolygons, SurfaceSelfIntersection)
{
  const Mesh m = make_subdivided_cube(2);
  std::vector<V3> pts;
  std::vector<PC::internal::Tri> tris;
  surface_arrays(m, pts, tris);
  EXPECT_FALSE(PC::surface_self_intersects(pts, tris));
  // the centre vertex of the +Z face pushed through the -Z face
  std::size_t centre = pts.size();
  for(std::size_t v = 0; v < pts.size(); ++v)
    if(pts[v][0] == 0.5 && pts[v][1] == 0.5 && pts[v][2] == 1.)
      centre = v;
  ASSERT_LT(centre, pts.size());
  pts[centre][2] = -0.5;
  EXPECT_TRUE(PC::surface_self_intersects(pts, tris));
}

TEST(ChartPolygons, SmallChartMerge)
{
  const Mesh m = make_subdivided_cube(6);
  const std::vector<std::size_t> labels = normal_labeling(m);
  std::vector<V3> pts;
  std::vector<PC::internal::Tri> tris;
  surface_arrays(m, pts, tris);
  EXPECT_TRUE(PC::internal::is_valid_polycube_segmentation(tris, labels, pts.size()));
  // an island of two faces inside the +Z face, labeled +X: one neighbour only, invalid
  std::vector<std::size_t> island = labels;
  std::vector<std::size_t> top;
  for(std::size_t f = 0; f < tris.size(); ++f)
  {
    bool inner = labels[f] == 4;
    for(std::size_t v : tris[f])
      inner = inner && pts[v][0] > 0.3 && pts[v][0] < 0.7 && pts[v][1] > 0.3 && pts[v][1] < 0.7;
    if(inner)
      top.push_back(f);
  }
  ASSERT_GE(top.size(), 2u);
  for(std::size_t f : top)
    island[f] = 0;
  EXPECT_FALSE(PC::internal::is_valid_polycube_segmentation(tris, island, pts.size()));
  PC::internal::Chart_decomposition cd = PC::internal::compute_charts(tris, island);
  ASSERT_EQ(cd.chart_label.size(), 7u);
  const std::size_t island_chart = cd.face_chart[top.front()];
  // too large for the face limit: nothing happens
  std::vector<std::size_t> l = island;
  EXPECT_EQ(PC::internal::merge_small_charts(tris, l, {island_chart}, top.size() - 1, pts.size()), 0u);
  EXPECT_EQ(l, island);
  // a caller's test that refuses every labeling (e.g. one whose boundaries would not stay monotone)
  std::size_t asked = 0;
  const PC::internal::Labeling_acceptance refuse = [&asked](const std::vector<std::size_t>&) {
    ++asked;
    return false;
  };
  EXPECT_EQ(PC::internal::merge_small_charts(tris, l, {island_chart}, top.size(), pts.size(), refuse), 0u);
  EXPECT_EQ(l, island);
  EXPECT_EQ(asked, 1u); // asked only about the merge that passed the validity rules
  // merged back into the +Z chart, the only merge that leaves a valid segmentation
  EXPECT_EQ(PC::internal::merge_small_charts(tris, l, {island_chart}, top.size(), pts.size()), 1u);
  EXPECT_EQ(l, labels);
  // a face of the cube cannot be merged: every neighbour label would touch its opposite
  cd = PC::internal::compute_charts(tris, labels);
  l = labels;
  EXPECT_EQ(PC::internal::merge_small_charts(tris, l, {cd.face_chart[top.front()]}, tris.size(), pts.size()), 0u);
  EXPECT_EQ(l, labels);
}

// Benchmark on the shared meshes (not a test: run with --gtest_also_run_disabled_tests
// --gtest_filter='*SharedMeshes*'). POLYCUBE_BENCH_MESHES: space-separated stems (default: all
// of data/meshes); POLYCUBE_BENCH_LABELS: a folder with <stem>/labels.txt (e.g. polycut outputs),
// otherwise the argmax-normal labeling is used. Prints one Markdown table row per mesh.
TEST(ExactPolycube, DISABLED_SharedMeshes)
{
  const std::string dir = std::string(POLYCUBE_SHARED_DIR) + "/data/meshes/";
  std::vector<std::string> stems;
  if(const char* e = std::getenv("POLYCUBE_BENCH_MESHES"))
  {
    std::istringstream is(e);
    for(std::string s; is >> s;)
      stems.push_back(s);
  }
  else
  {
    std::ifstream manifest(dir + "manifest.tsv");
    if(!manifest)
      GTEST_SKIP() << "no " << dir << "manifest.tsv (shared data absent)";
    for(std::string line; std::getline(manifest, line);)
    {
      const std::size_t p = line.find(".off");
      if(p != std::string::npos)
      {
        const std::size_t b = line.find_last_of(" \t/", p);
        stems.push_back(line.substr(b == std::string::npos ? 0 : b + 1, p - (b == std::string::npos ? 0 : b + 1)));
      }
    }
  }
  const char* label_dir = std::getenv("POLYCUBE_BENCH_LABELS");
  std::cout << "| mesh | faces | labels | charts | tets | flipped tets before/after | flipped tris before/after | "
               "relabeled faces | merged charts | invalid chart polygons | surface self-intersects | untangling iterations | "
               "planarity | tet mesh s | deformation s | angle | area | L2 | stretch eff. |\n"
               "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for(const std::string& stem : stems)
  {
    Mesh m;
    if(!CGAL::IO::read_OFF(dir + stem + ".off", m))
    {
      std::cout << "| " << stem << " | unreadable |\n";
      continue;
    }
    std::vector<std::size_t> labels = normal_labeling(m);
    std::string source = "argmax";
    if(label_dir)
    {
      std::ifstream in(std::string(label_dir) + "/" + stem + "/labels.txt");
      std::vector<std::size_t> l;
      for(std::size_t x; in >> x;)
        l.push_back(x);
      if(l.size() == labels.size())
      {
        labels = l;
        source = "polycut";
      }
    }
    try
    {
      const PC::Polycube_result r = PC::compute_exact_polycube(m, labels);
      const PC::Surface_map_metrics mm = PC::compute_surface_map_metrics(m, r.polycube_points, r.labels);
      std::cout << "| " << stem << " | " << m.number_of_faces() << " | " << source << " | " << r.charts << " | "
                << r.tets.tetrahedra.size() << " | " << r.flipped_tetrahedra_before_untangling << " / " << r.flipped_tetrahedra
                << " | " << r.flipped_triangles_before_untangling << " / " << r.flipped_triangles << " | "
                << r.relabeled_faces << " | " << r.merged_charts << " | " << r.invalid_chart_polygons << " | "
                << (r.surface_self_intersects ? "yes" : "no") << " | " << r.untangling_moves << " | " << r.max_planarity_deviation << " | " << r.time_tet_mesh << " | " << r.time_deformation << " | "
                << mm.angle_distortion << " | " << mm.area_distortion << " | " << mm.l2_stretch << " | "
                << mm.stretch_efficiency << " |" << std::endl;
    }
    catch(const std::exception& e)
    {
      std::cout << "| " << stem << " | " << m.number_of_faces() << " | " << source << " | error: " << e.what() << " |" << std::endl;
    }
  }
}
