// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// Tests of the plane orders required by the chart sides (internal/polycube_plane_order.h), of
// their enforcement after hard planarity (internal/deformation_hard_planarity.h), and of the exact
// PolyCube's reuse of the tetrahedral mesh of an approximate PolyCube. Part of the test_polycube
// executable.

#include "test_shapes.h"

#include <CGAL/Polycube/chart_label_flip.h>
#include <CGAL/Polycube/chart_level_split.h>
#include <CGAL/Polycube/exact_polycube.h>
#include <CGAL/Polycube/label_faces.h>
#include <CGAL/Polycube/polycube_chart_defects.h>
#include <CGAL/Polycube/read_input_mesh.h>
#include <CGAL/Polycube/Segmentation.h>
#include <CGAL/Polycube/internal/chart_split.h>
#include <CGAL/Polycube/internal/polycube_plane_order.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace PC = CGAL::Polycube;
using namespace Polycube_test;

namespace {

typedef std::array<double, 3> V3;

struct Surface
{
  std::vector<V3> pts;
  std::vector<PC::internal::Tri> tris;
  std::vector<std::size_t> labels;
  PC::internal::Chart_decomposition cd;
  PC::internal::Chart_loops cl;
  std::array<PC::internal::Axis_variables, 3> av;
};

// whether `labels` is a valid, all-monotone labeling of m (Segmentation::is_valid() and
// compute_turning_points())
::testing::AssertionResult valid_and_all_monotone(const Mesh& m, const std::vector<std::size_t>& labels)
{
  PC::Segmentation<Mesh> seg(m);
  seg.update(labels);
  if(!seg.is_valid())
    return ::testing::AssertionFailure() << "the labeling is not valid";
  PC::Monotonicity_analysis mono;
  PC::compute_turning_points(seg, mono);
  if(!mono.all_monotone())
    return ::testing::AssertionFailure() << mono.turning_points.size() << " turning points";
  return ::testing::AssertionSuccess();
}

Surface polycube_surface(const Mesh& m)
{
  Surface s;
  PC::internal::extract_surface(m, s.pts, s.tris, CGAL::parameters::default_values());
  s.labels = normal_labeling(m);
  s.cd = PC::internal::compute_charts(s.tris, s.labels);
  s.cl = PC::internal::chart_loops(s.cd, s.tris, s.pts.size());
  s.av = PC::internal::all_axis_variables(s.cd, s.tris, s.pts.size());
  return s;
}

// the centroid of face f
V3 centroid(const Surface& s, std::size_t f)
{
  V3 c{{0., 0., 0.}};
  for(std::size_t v : s.tris[f])
    for(int d = 0; d < 3; ++d)
      c[std::size_t(d)] += s.pts[v][std::size_t(d)] / 3.;
  return c;
}

} // namespace

// On exact polycubes, the direction each side gets from its convexity is the direction it has,
// every outer loop makes four quarter turns counterclockwise (a hole four clockwise), the L shape
// has concave sides, and the orders have no cycle and hold for the input planes.
TEST(PlaneOrder, SidesOfExactPolycubes)
{
  for(const Mesh& m : {make_l_shape(3), make_stepped(3, 2), make_box_with_hole(2)})
  {
    const Surface s = polycube_surface(m);
    const std::vector<PC::internal::Chart_side> sides = PC::internal::chart_sides(s.cl, s.cd, s.tris, s.pts);
    std::size_t concave = 0, i = 0;
    for(std::size_t c = 0; c < s.cl.loops.size(); ++c)
    {
      int total = 0;
      for(const PC::internal::Chart_loop& loop : s.cl.loops[c])
      {
        const std::size_t k = loop.corners.size();
        ASSERT_GE(k, 4u);
        const int turns = PC::internal::loop_quarter_turns(sides, i, k, s.cd.chart_label[c]);
        EXPECT_TRUE(turns == 4 || turns == -4) << "chart " << c << ": " << turns;
        total += turns;
        i += k;
      }
      // one outer loop, the others holes
      EXPECT_EQ(total, 4 - 4 * int(s.cl.loops[c].size() - 1)) << "chart " << c;
    }
    ASSERT_EQ(i, sides.size());
    for(const PC::internal::Chart_side& sd : sides)
    {
      ASSERT_GE(sd.axis, 0);
      const double run = s.pts[sd.last][sd.axis] - s.pts[sd.first][sd.axis];
      EXPECT_GT(run * sd.direction, 0.);
      concave += sd.convexity > 0. ? 1 : 0;
    }
    EXPECT_GT(concave, 0u);
    const auto orders = PC::internal::plane_orders(sides, s.av);
    for(int a = 0; a < 3; ++a)
    {
      EXPECT_FALSE(orders[std::size_t(a)].empty());
      EXPECT_TRUE(PC::internal::cyclic_plane_orders(orders[std::size_t(a)], s.av[std::size_t(a)].number_of_groups).empty());
      for(const PC::internal::Plane_order& o : orders[std::size_t(a)])
        EXPECT_GT(s.pts[s.av[std::size_t(a)].group_vertices[o.hi].front()][a],
                  s.pts[s.av[std::size_t(a)].group_vertices[o.lo].front()][a]);
    }
  }
}

// a side taken the wrong way (with its twin, seen from the neighbour) and an uncertain convexity
// is turned back by the quarter-turn correction; correct sides are left alone
// the hole of an annular chart stays inside its outer loop: on the 3 x 3 slab with a hole, the top
// and bottom annuli each give, along x and along y, the hole's lowest plane above the outer loop's
// and its highest below, with the input distance (1) as gap; the exact PolyCube keeps them
TEST(PlaneOrder, HolesStayInsideTheirOuterLoops)
{
  const Mesh m = make_box_with_hole(2);
  const Surface s = polycube_surface(m);
  const std::array<std::vector<PC::internal::Order_pair>, 3> holes =
    PC::internal::hole_order_pairs(s.cd, s.tris, s.pts, s.av);
  std::size_t annuli = 0;
  for(const auto& loops : s.cl.loops)
    annuli += loops.size() == 2 ? 1 : 0;
  EXPECT_EQ(annuli, 2u);
  EXPECT_EQ(holes[0].size(), 4u);
  EXPECT_EQ(holes[1].size(), 4u);
  EXPECT_TRUE(holes[2].empty()); // the annuli are the z charts
  const PC::Polycube_result r = PC::compute_exact_polycube(m, s.labels);
  ASSERT_EQ(r.flipped_tetrahedra + r.flipped_triangles, 0u);
  for(int a = 0; a < 2; ++a)
    for(const PC::internal::Order_pair& o : holes[std::size_t(a)])
    {
      EXPECT_DOUBLE_EQ(o.gap, 1.);
      const std::size_t hi = s.av[std::size_t(a)].group_vertices[o.hi].front();
      const std::size_t lo = s.av[std::size_t(a)].group_vertices[o.lo].front();
      EXPECT_EQ(s.pts[hi][std::size_t(a)] - s.pts[lo][std::size_t(a)], 1.); // as on the input
      EXPECT_GT(r.polycube_points[hi][std::size_t(a)], r.polycube_points[lo][std::size_t(a)]);
    }
}

TEST(PlaneOrder, QuarterTurnCorrection)
{
  const Surface s = polycube_surface(make_l_shape(3));
  const std::vector<PC::internal::Chart_side> exact = PC::internal::chart_sides(s.cl, s.cd, s.tris, s.pts);
  std::vector<PC::internal::Chart_side> sides = exact;
  EXPECT_EQ(PC::internal::correct_side_directions(s.cl, s.cd, sides), 0u);
  // a side between two rectangles: turning it changes the count of both loops (4 -> 0)
  std::vector<std::size_t> loop_size;
  for(const auto& loops : s.cl.loops)
    for(const PC::internal::Chart_loop& loop : loops)
      loop_size.insert(loop_size.end(), loop.corners.size(), loop.corners.size());
  ASSERT_EQ(loop_size.size(), sides.size());
  std::size_t wrong = sides.size(), twin = sides.size();
  for(std::size_t w = 0; w < sides.size() && wrong == sides.size(); ++w)
    for(std::size_t t = 0; t < sides.size(); ++t)
      if(sides[t].chart == sides[w].neighbor && sides[t].neighbor == sides[w].chart && sides[t].first == sides[w].last &&
         sides[t].last == sides[w].first && loop_size[w] == 4 && loop_size[t] == 4)
      {
        wrong = w;
        twin = t;
      }
  ASSERT_LT(wrong, sides.size());
  for(std::size_t t : {wrong, twin})
  {
    sides[t].direction = -sides[t].direction;
    sides[t].convexity = -sides[t].convexity * 1e-9;
  }
  EXPECT_EQ(PC::internal::correct_side_directions(s.cl, s.cd, sides), 1u);
  for(std::size_t t = 0; t < sides.size(); ++t)
    EXPECT_EQ(sides[t].direction, exact[t].direction) << t;
}

// the exact polycubes are realizable; the walls of the box's hole relabeled into one +X chart (a
// tube, whose two loops turn the same way) are not
TEST(PlaneOrder, UnrealizableLabelings)
{
  for(const Mesh& m : {make_l_shape(3), make_stepped(3, 2), make_box_with_hole(2)})
  {
    const Surface s = polycube_surface(m);
    EXPECT_EQ(PC::internal::unrealizable_labeling(s.tris, s.pts, s.labels).size(), 0u);
  }
  Surface s = polycube_surface(make_box_with_hole(2));
  V3 lo = s.pts.front(), hi = s.pts.front();
  for(const V3& p : s.pts)
    for(int d = 0; d < 3; ++d)
    {
      lo[d] = std::min(lo[d], p[d]);
      hi[d] = std::max(hi[d], p[d]);
    }
  std::size_t walls = 0;
  for(std::size_t f = 0; f < s.tris.size(); ++f)
  {
    const V3 c = centroid(s, f);
    bool inside = PC::label_axis(s.labels[f]) != 2;
    for(int d = 0; d < 3; ++d)
      inside = inside && c[d] > lo[d] + 1e-9 && c[d] < hi[d] - 1e-9;
    if(inside)
    {
      s.labels[f] = 0; // +X
      ++walls;
    }
  }
  ASSERT_GT(walls, 0u);
  const PC::internal::Unrealizable_labeling u = PC::internal::unrealizable_labeling(s.tris, s.pts, s.labels);
  EXPECT_FALSE(u.bad_charts.empty());
}

// A hole that touches a plane on which its outer loop reaches its extreme: the slab with a hole, its
// bottom strip between the hole's +x wall (normal -X, at x = 2) and the outer +x wall (+X, x = 3)
// labeled -X. The strip joins the hole's wall chart and touches the outer wall, so that the two
// walls are one plane group of x; the top annulus's hole then reaches the plane of its outer loop's
// highest x. (The strip and the cut bottom do not turn as polygons either.)
TEST(PlaneOrder, HoleOnThePlaneOfItsOuterLoop)
{
  Surface s = polycube_surface(make_box_with_hole(2));
  EXPECT_TRUE(PC::internal::holes_on_outer_planes(s.cl, s.cd, s.av, s.pts).empty());
  std::size_t strip = 0;
  for(std::size_t f = 0; f < s.tris.size(); ++f)
  {
    const V3 c = centroid(s, f);
    if(s.labels[f] == 5 && c[0] > 2. && c[0] < 3. && c[1] > 1. && c[1] < 2.)
    {
      s.labels[f] = 1; // -X
      ++strip;
    }
  }
  ASSERT_EQ(strip, 8u); // 2 x 2 quads of the subdivided unit square
  const PC::internal::Unrealizable_labeling u = PC::internal::unrealizable_labeling(s.tris, s.pts, s.labels);
  ASSERT_EQ(u.touching_holes.size(), 1u);
  const PC::internal::Chart_decomposition cd = PC::internal::compute_charts(s.tris, s.labels);
  const PC::internal::Chart_loops cl = PC::internal::chart_loops(cd, s.tris, s.pts.size());
  const std::size_t c = u.touching_holes[0].chart;
  EXPECT_EQ(u.touching_holes[0].axis, 0);
  EXPECT_EQ(cd.chart_label[c], 4u); // the top annulus, +Z
  EXPECT_EQ(cl.loops[c].size(), 2u);
  EXPECT_EQ(u.score(), u.cyclic_sides.size() + 4 * (u.bad_charts.size() + u.handles.size() + 1) + 2 * u.overlapping_sides.size());
  // the hole's side on x = 2 and the outer loop's on x = 3 are on one plane, y in [1, 2] within
  // [0, 3]: a pair of overlapping sides too, which only the measure of the chart splits counts
  EXPECT_TRUE(u.overlapping_sides.empty());
  const PC::internal::Unrealizable_labeling uo = PC::internal::unrealizable_labeling(s.tris, s.pts, s.labels, nullptr, true);
  ASSERT_EQ(uo.overlapping_sides.size(), 1u);
  EXPECT_EQ(uo.score(), u.score() + 2);
  {
    const PC::internal::Chart_side &p = uo.sides[uo.overlapping_sides[0].first], &q = uo.sides[uo.overlapping_sides[0].second];
    EXPECT_EQ(p.chart, q.chart);
    EXPECT_EQ(std::set<double>({s.pts[p.first][0], s.pts[q.first][0]}), (std::set<double>{2., 3.}));
  }
  const std::vector<std::size_t> rework = u.charts_to_rework();
  EXPECT_TRUE(std::find(rework.begin(), rework.end(), c) != rework.end());
  EXPECT_TRUE(std::find(u.bad_charts.begin(), u.bad_charts.end(), c) == u.bad_charts.end()); // it turns as a polygon
  // its sides along the shared plane: one on the outer loop (x = 3), one on the hole (x = 2)
  std::set<double> side_x;
  for(std::size_t k : u.touching_hole_sides)
  {
    EXPECT_EQ(u.sides[k].chart, c);
    side_x.insert(s.pts[u.sides[k].first][0]);
    EXPECT_EQ(s.pts[u.sides[k].first][0], s.pts[u.sides[k].last][0]);
  }
  EXPECT_EQ(side_x, (std::set<double>{2., 3.}));
  // the two walls share a plane group of x: its vertices lie on x = 2 and on x = 3
  const std::array<PC::internal::Axis_variables, 3> av = PC::internal::all_axis_variables(cd, s.tris, s.pts.size());
  std::set<double> xs;
  for(std::size_t v : cl.loops[c][0].vertices)
    for(std::size_t w : cl.loops[c][1].vertices)
      if(av[0].var[v] == av[0].var[w] && av[0].var[v] < av[0].number_of_groups)
      {
        xs.insert(s.pts[v][0]);
        xs.insert(s.pts[w][0]);
      }
  EXPECT_EQ(xs, (std::set<double>{2., 3.}));
  // the shared group is the plane of the outer +x wall
  std::size_t on_outer_wall = 0;
  for(const auto& loop : cl.loops[c])
    for(std::size_t v : loop.vertices)
      if(s.pts[v][0] == 3.)
      {
        EXPECT_EQ(av[0].var[v], u.touching_holes[0].group);
        ++on_outer_wall;
      }
  EXPECT_GT(on_outer_wall, 0u);
  // where the strip meets the outer wall, the other chart of the group: the bottom vertices on
  // x = 3 with 1 <= y <= 2 (three at two subdivisions), where the search perturbs the labeling
  ASSERT_EQ(u.touching_hole_junctions.size(), 3u);
  for(std::size_t v : u.touching_hole_junctions)
  {
    EXPECT_EQ(s.pts[v][2], 0.);
    EXPECT_EQ(s.pts[v][0], 3.);
    EXPECT_GE(s.pts[v][1], 1.);
    EXPECT_LE(s.pts[v][1], 2.);
  }
}

// Two sides of a +X chart whose neighbours are +Z charts of one plane group lie on one line of its
// PolyCube face: when their runs along y overlap (most of the shorter one), no planes realize it.
// Sides on two plane groups, or overlapping a little, are fine. Two sides with the same neighbour
// ask for a separation of that neighbour's plane group between their first corners.
TEST(PlaneOrder, SidesOverlappingOnOnePlane)
{
  using PC::internal::Chart_side;
  PC::internal::Chart_decomposition cd;
  cd.chart_label = {0, 4, 4, 2}; // +X, +Z, +Z, +Y
  std::array<PC::internal::Axis_variables, 3> av;
  const std::size_t none = std::size_t(-1);
  av[0].chart_group = {0, none, none, none};
  av[1].chart_group = {none, none, none, 0};
  av[2].chart_group = {none, 0, 0, none}; // the two +Z charts touch: one plane
  // on the +X chart at x = 0: a side along the top of its lower part (z = 1, y in [0, 2]) and one
  // along the top of its upper part (z = 2), y from 1.5 to 0.5: above the first
  std::vector<V3> pts = {{{0., 0., 1.}}, {{0., 2., 1.}}, {{0., 1.5, 2.}}, {{0., 0.5, 2.}}, {{0., 0., 0.}}};
  const auto side = [](std::size_t neighbor, std::size_t first, std::size_t last, int axis) {
    Chart_side sd;
    sd.chart = 0;
    sd.neighbor = neighbor;
    sd.first = first;
    sd.last = last;
    sd.axis = axis;
    return sd;
  };
  std::vector<Chart_side> sides = {side(1, 0, 1, 1), side(2, 2, 3, 1), side(3, 1, 4, 2)};
  typedef std::vector<std::pair<std::size_t, std::size_t> > Pairs;
  EXPECT_EQ(PC::internal::coplanar_overlapping_sides(sides, cd, av, pts), (Pairs{{0, 1}}));
  // on two planes: fine
  av[2].chart_group = {none, 0, 1, none};
  EXPECT_TRUE(PC::internal::coplanar_overlapping_sides(sides, cd, av, pts).empty());
  av[2].chart_group = {none, 0, 0, none};
  // the upper side from y = 3 to 1.5: a third of it over the lower one, which the deformation removes
  pts[2] = V3{{0., 3., 2.}};
  pts[3] = V3{{0., 1.5, 2.}};
  EXPECT_TRUE(PC::internal::coplanar_overlapping_sides(sides, cd, av, pts).empty());
  EXPECT_EQ(PC::internal::coplanar_overlapping_sides(sides, cd, av, pts, 0.3), (Pairs{{0, 1}}));
  pts[2] = V3{{0., 1.5, 2.}};
  pts[3] = V3{{0., 0.5, 2.}};
  // two sides with one +Z neighbour: its plane group separated between their first corners
  sides[1].neighbor = 1;
  const Pairs pairs = PC::internal::coplanar_overlapping_sides(sides, cd, av, pts);
  ASSERT_EQ(pairs, (Pairs{{0, 1}}));
  const std::vector<PC::internal::Group_separation> sep = PC::internal::overlap_separations(sides, pairs, av, pts);
  ASSERT_EQ(sep.size(), 1u);
  EXPECT_EQ(sep[0].axis, 2);
  EXPECT_EQ(sep[0].group, 0u);
  EXPECT_EQ(sep[0].first, 0u);
  EXPECT_EQ(sep[0].last, 2u);
  EXPECT_DOUBLE_EQ(sep[0].reach, 1.); // the shorter side
  // with two neighbours, no chart holds both corners: nothing to separate
  sides[1].neighbor = 2;
  EXPECT_TRUE(PC::internal::overlap_separations(sides, pairs, av, pts).empty());
  // the pairs weigh two in the realizability score
  PC::internal::Unrealizable_labeling u;
  u.overlapping_sides = pairs;
  EXPECT_EQ(u.score(), 2u);
  EXPECT_EQ(u.size(), 1u);
  EXPECT_EQ(u.overlapping_side_indices(), (std::vector<std::size_t>{0, 1}));
}

// A step wall whose top and bottom border one chart: on cuboid_torus_with_step, the top is one +Y
// chart that climbs from its lower level (y = 0.9) to its upper one (y = 1.2) along gentle ramps
// around the hole, and meets the +X wall at x = 1 (z in [2, 3]) on both sides of it. The wall's
// side on the outer face z = 3 then runs from the upper level to the lower one: its two end
// corners lie on the same y plane group, an order no planes satisfy. The split cuts the top along
// its tilted faces, so that the two corners lie on two +Y charts.
TEST(ChartSplit, AStepWallWhoseTopAndBottomBorderOneChart)
{
  const std::string path = std::string(POLYCUBE_SHARED_DIR) + "/data/meshes/cuboid_torus_with_step_remeshed.off";
  if(!std::filesystem::exists(path))
    GTEST_SKIP() << path << " is absent (the shared data folder is not next to the project)";
  Mesh m;
  PC::Input_report rep;
  PC::read_input_mesh(path, m, rep);
  Surface s = polycube_surface(m);
  // the normal labeling has a side whose end corners lie on one plane group of y
  std::vector<PC::internal::Chart_side> sides = PC::internal::chart_sides(s.cl, s.cd, s.tris, s.pts);
  std::size_t self_orders = 0;
  for(const PC::internal::Chart_side& sd : sides)
    if(sd.axis == 1 && s.av[1].var[sd.first] < s.av[1].number_of_groups && s.av[1].var[sd.first] == s.av[1].var[sd.last])
      ++self_orders;
  ASSERT_GT(self_orders, 0u);
  const std::size_t score_before = PC::internal::unrealizable_labeling(s.tris, s.pts, s.labels).score();
  ASSERT_GT(score_before, 0u);

  const std::vector<PC::internal::Chart_split> splits = PC::internal::self_order_splits(s.tris, s.pts, s.labels);
  ASSERT_FALSE(splits.empty());
  const PC::internal::Chart_split& sp = splits.front();
  EXPECT_EQ(PC::label_axis(s.cd.chart_label[sp.chart]), 1u);
  EXPECT_NE(PC::label_axis(sp.label), 1u);
  ASSERT_FALSE(sp.faces.empty());
  for(std::size_t f : sp.faces)
    EXPECT_EQ(s.cd.face_chart[f], sp.chart);
  // with the strip relabeled, the side's two corners are on two charts of y, each one the only chart
  // of y at its corner (found from the faces around it, independently of the plane groups)
  std::vector<std::size_t> split_labels = s.labels;
  for(std::size_t f : sp.faces)
    split_labels[f] = sp.label;
  const PC::internal::Chart_decomposition cd = PC::internal::compute_charts(s.tris, split_labels);
  auto y_chart_at = [&](std::size_t v) {
    std::set<std::size_t> charts;
    for(std::size_t f = 0; f < s.tris.size(); ++f)
      if(std::find(s.tris[f].begin(), s.tris[f].end(), v) != s.tris[f].end() && PC::label_axis(split_labels[f]) == 1)
        charts.insert(cd.face_chart[f]);
    EXPECT_EQ(charts.size(), 1u);
    return charts.empty() ? std::size_t(-1) : *charts.begin();
  };
  const PC::internal::Chart_side& sd = sides[sp.side];
  EXPECT_NE(y_chart_at(sd.first), y_chart_at(sd.last));

  // the driver keeps it: valid, all-monotone and realizable, only faces of the split chart changed
  PC::Segmentation<Mesh> seg(m);
  std::vector<std::size_t> labels = s.labels;
  std::size_t score = 0;
  EXPECT_GE(PC::internal::split_unrealizable_charts(seg, labels, CGAL::parameters::default_values(), score), 1u);
  EXPECT_EQ(score, 0u);
  EXPECT_EQ(PC::internal::unrealizable_labeling(s.tris, s.pts, labels).score(), 0u);
  EXPECT_TRUE(seg.is_valid());
  PC::Monotonicity_analysis mono;
  PC::compute_turning_points(seg, mono);
  EXPECT_TRUE(mono.all_monotone());
  for(std::size_t f = 0; f < labels.size(); ++f)
    if(labels[f] != s.labels[f])
      EXPECT_EQ(s.cd.face_chart[f], sp.chart);

  // and its exact PolyCube has no inverted element
  const PC::Polycube_result r = PC::compute_exact_polycube(m, labels);
  EXPECT_EQ(r.flipped_tetrahedra, 0u);
  EXPECT_EQ(r.flipped_triangles, 0u);
  EXPECT_EQ(r.invalid_chart_polygons, 0u);
}

// The corners that the plane orders need on two planes: the two ends of a side whose corners share a
// group, then, around a cycle of two orders, the corner of each order on the group between them.
TEST(ChartSplit, GroupSeparationsOfSelfOrdersAndCycles)
{
  // points 0..5 on the x axis; groups of x: points 0, 3, 4, 5 on group 0, points 1, 2 on group 1
  std::vector<V3> pts;
  for(int i = 0; i < 6; ++i)
    pts.push_back(V3{{double(i), 0., 0.}});
  std::array<PC::internal::Axis_variables, 3> av;
  av[0].number_of_groups = 2;
  av[0].number_of_variables = 2;
  av[0].var = {0, 1, 1, 0, 0, 0};
  for(int a = 1; a < 3; ++a)
  {
    av[std::size_t(a)].var.assign(6, 0);
    av[std::size_t(a)].number_of_groups = 1;
    av[std::size_t(a)].number_of_variables = 1;
  }
  auto side = [](std::size_t first, std::size_t last) {
    PC::internal::Chart_side sd;
    sd.first = first;
    sd.last = last;
    sd.axis = 0;
    sd.direction = 1;
    return sd;
  };
  // side 0: group 1 above group 0; side 1: group 0 above group 1 (a cycle); side 2: group 0 above itself
  const std::vector<PC::internal::Chart_side> sides{side(0, 1), side(2, 3), side(4, 5)};
  const std::vector<PC::internal::Group_separation> seps = PC::internal::group_separations(sides, av, pts, 16);
  ASSERT_EQ(seps.size(), 3u);
  EXPECT_EQ(seps[0].group, 0u); // the self order first
  EXPECT_EQ(seps[0].first, 4u);
  EXPECT_EQ(seps[0].last, 5u);
  EXPECT_EQ(seps[0].side, 2u);
  EXPECT_DOUBLE_EQ(seps[0].reach, 1.);
  std::set<std::array<std::size_t, 3> > cycle; // (group, corner, corner)
  for(std::size_t k = 1; k < seps.size(); ++k)
  {
    EXPECT_EQ(seps[k].axis, 0);
    EXPECT_DOUBLE_EQ(seps[k].reach, 1.); // the sides' length (the corners are 1 or 3 apart)
    cycle.insert({{seps[k].group, std::min(seps[k].first, seps[k].last), std::max(seps[k].first, seps[k].last)}});
  }
  // on group 1, the top of side 0 (point 1) and the bottom of side 1 (point 2); on group 0, the top
  // of side 1 (point 3) and the bottom of side 0 (point 0)
  const std::set<std::array<std::size_t, 3> > expected{{{1, 1, 2}}, {{0, 0, 3}}};
  EXPECT_EQ(cycle, expected);
  EXPECT_EQ(PC::internal::group_separations(sides, av, pts, 1).size(), 2u); // at most one from the cycle
}

TEST(PlaneOrder, Cycles)
{
  typedef PC::internal::Plane_order O;
  // 0 < 1 < 2, 3 < 4 < 3 (a cycle), 5 < 5 (a side squeezed onto one plane)
  const std::vector<O> orders{O{1, 0, 0, 0.}, O{2, 1, 1, 0.}, O{4, 3, 2, 0.}, O{3, 4, 3, 0.}, O{5, 5, 4, 0.},
                              O{3, 2, 5, 0.}};
  const std::vector<std::size_t> cyclic = PC::internal::cyclic_plane_orders(orders, 6);
  EXPECT_EQ(cyclic, (std::vector<std::size_t>{2, 3, 4}));
  EXPECT_TRUE(PC::internal::cyclic_plane_orders({O{1, 0, 0, 0.}, O{2, 0, 1, 0.}, O{2, 1, 2, 0.}}, 3).empty());
}

// the projection is the weighted closest point: its KKT conditions hold
TEST(PlaneOrder, ProjectionOfPlaneOffsets)
{
  typedef PC::internal::Plane_order O;
  {
    std::vector<double> z{0., 0.};
    EXPECT_LE(PC::internal::project_plane_offsets(z, {1., 3.}, {O{1, 0, 0, 1.}}, 1e-12), 1e-12);
    EXPECT_NEAR(z[0], -0.75, 1e-9); // the lighter plane moves three times as far
    EXPECT_NEAR(z[1], 0.25, 1e-9);
  }
  // a chain 0 < 1 < 2 < 3 with gaps 1 from offsets in the wrong order, plus one order that holds
  const std::vector<double> z0{3., 2., 1., 0.}, w{1., 2., 1., 4.};
  const std::vector<O> orders{O{1, 0, 0, 1.}, O{2, 1, 1, 1.}, O{3, 2, 2, 1.}, O{3, 0, 3, 0.5}};
  std::vector<double> z = z0;
  EXPECT_LE(PC::internal::project_plane_offsets(z, w, orders, 1e-12), 1e-9);
  // stationarity w (z - z0) = sum of lambda_k (e_hi - e_lo) with lambda >= 0 and complementarity:
  // along the chain, with every order active, lambda follows from the first three nodes
  for(const O& o : orders)
    EXPECT_GE(z[o.hi] - z[o.lo], o.gap - 1e-9);
  const double l0 = -w[0] * (z[0] - z0[0]);         // node 0: w0 (z0 - z00) = -l0 - l3, l3 = 0 (inactive)
  const double l1 = l0 - w[1] * (z[1] - z0[1]);      // node 1: w1 (z1 - z01) = l0 - l1
  const double l2 = l1 - w[2] * (z[2] - z0[2]);      // node 2: w2 (z2 - z02) = l1 - l2
  EXPECT_GE(l0, -1e-9);
  EXPECT_GE(l1, -1e-9);
  EXPECT_GE(l2, -1e-9);
  EXPECT_NEAR(w[3] * (z[3] - z0[3]), l2, 1e-6);      // node 3: w3 (z3 - z03) = l2
  EXPECT_NEAR(z[0], -1., 1e-6);                       // all three chain orders active: z = (-1, 0, 1, 2)
  EXPECT_NEAR(z[3], 2., 1e-6);
  EXPECT_GT(z[3] - z[0], 0.5 + 1e-3); // the fourth order is inactive
}

// an exact PolyCube (the input itself) with its tetrahedral mesh, plane groups and a deformation at
// rest (identity rotations), for the tests of the enforcement of plane orders
struct Enforcement_setup
{
  const Surface s;
  const double diag;
  PC::Tetrahedral_mesh tets;
  std::array<PC::internal::Axis_variables, 3> av;
  std::unique_ptr<PC::Polycube_deformation> def;
  explicit Enforcement_setup(const Mesh& m)
    : s(polycube_surface(m)), diag(PC::internal::bbox_diagonal(s.pts, s.pts.size())),
      tets(PC::tetrahedralize_surface(s.pts, s.tris, "q2.0"))
  {
    PC::internal::prepare_tetrahedral_mesh(tets, s.tris);
    av = PC::internal::all_axis_variables(s.cd, s.tris, tets.points.size());
    def = std::make_unique<PC::Polycube_deformation>(tets, s.tris, s.labels);
    def->set_rest_points(tets.points);
    def->reset_rotations();
  }
};

// the planes of an exact L shape put out of order are put back in order by the enforcement,
// which makes every chart polygon valid again
TEST(PlaneOrder, EnforcementRepairsPlanesOutOfOrder)
{
  const Enforcement_setup e(make_l_shape(3));
  const Surface& s = e.s;
  const double diag = e.diag;
  const PC::Tetrahedral_mesh& tets = e.tets;
  const std::array<PC::internal::Axis_variables, 3>& av = e.av;
  PC::Polycube_deformation& def = *e.def;
  ASSERT_TRUE(PC::internal::invalid_chart_polygons(s.cd, s.tris, tets.points, s.pts.size(), 1e-9 * diag).empty());
  // swap the two extreme planes of axis 0
  const PC::internal::Axis_variables& a0 = av[0];
  std::size_t lo = 0, hi = 0;
  std::vector<double> plane(a0.number_of_groups);
  for(std::size_t g = 0; g < a0.number_of_groups; ++g)
  {
    plane[g] = tets.points[a0.group_vertices[g].front()][0];
    lo = plane[g] < plane[lo] ? g : lo;
    hi = plane[g] > plane[hi] ? g : hi;
  }
  std::vector<V3> h = tets.points;
  for(std::size_t v = 0; v < h.size(); ++v)
    if(a0.var[v] == lo)
      h[v][0] = plane[hi];
    else if(a0.var[v] == hi)
      h[v][0] = plane[lo];
  const std::size_t invalid = PC::internal::invalid_chart_polygons(s.cd, s.tris, h, s.pts.size(), 1e-9 * diag).size();
  ASSERT_GT(invalid, 0u);
  std::size_t contradictory = 0;
  const std::size_t enforced =
    PC::internal::enforce_side_orders(def, s.cd, s.tris, s.pts.size(), av, {&s.pts}, diag, h, contradictory);
  EXPECT_GT(enforced, 0u);
  EXPECT_EQ(contradictory, 0u);
  EXPECT_TRUE(PC::internal::invalid_chart_polygons(s.cd, s.tris, h, s.pts.size(), 1e-9 * diag).empty());
  EXPECT_LT(PC::internal::max_chart_spread(s.cd, h), 1e-9 * diag);
  // with nothing to repair, nothing is enforced
  std::vector<V3> exact = tets.points;
  EXPECT_EQ(PC::internal::enforce_side_orders(def, s.cd, s.tris, s.pts.size(), av, {&s.pts}, diag, exact, contradictory), 0u);
  EXPECT_EQ(exact, tets.points);
}

// the hole of the box with a hole, its four walls moved beyond the outer +X wall, lies outside the
// top and bottom annuli: the side orders alone do not bring it back (the hole's walls keep their
// own order), the hole orders enforced with them do, and every chart polygon is valid again
TEST(PlaneOrder, EnforcementBringsHolesBackInside)
{
  const Enforcement_setup e(make_box_with_hole(2));
  const double tol = 1e-9 * e.diag;
  ASSERT_FALSE(PC::internal::has_hole_outside(e.s.cd, e.s.tris, e.tets.points, e.s.pts.size(), tol));
  // the hole is x in [1, 2] on the input; its walls go to x = 3.5 and 4 (the box ends at x = 3)
  std::vector<V3> h = e.tets.points;
  for(std::size_t v = 0; v < h.size(); ++v)
    if(v < e.s.pts.size() && e.s.pts[v][0] > 0.5 && e.s.pts[v][0] < 2.5 && e.s.pts[v][1] > 0.5 && e.s.pts[v][1] < 2.5)
      h[v][0] = 3.5 + 0.5 * (e.s.pts[v][0] - 1.);
  ASSERT_TRUE(PC::internal::has_hole_outside(e.s.cd, e.s.tris, h, e.s.pts.size(), tol));
  const std::vector<std::size_t> invalid = PC::internal::invalid_chart_polygons(e.s.cd, e.s.tris, h, e.s.pts.size(), tol);
  EXPECT_EQ(invalid.size(), 2u); // the two annuli
  std::size_t contradictory = 0;
  std::vector<V3> sides_only = h;
  EXPECT_EQ(PC::internal::enforce_side_orders(*e.def, e.s.cd, e.s.tris, e.s.pts.size(), e.av, {&e.s.pts}, e.diag, sides_only, contradictory), 0u);
  EXPECT_EQ(sides_only, h);
  const std::array<std::vector<PC::internal::Order_pair>, 3> holes = PC::internal::hole_order_pairs(e.s.cd, e.s.tris, e.s.pts, e.av);
  EXPECT_GT(PC::internal::enforce_side_orders(*e.def, e.s.cd, e.s.tris, e.s.pts.size(), e.av, {&e.s.pts}, e.diag, h, contradictory, true, &holes),
            0u);
  EXPECT_EQ(contradictory, 0u);
  EXPECT_FALSE(PC::internal::has_hole_outside(e.s.cd, e.s.tris, h, e.s.pts.size(), tol));
  EXPECT_TRUE(PC::internal::invalid_chart_polygons(e.s.cd, e.s.tris, h, e.s.pts.size(), tol).empty());
  EXPECT_LT(PC::internal::max_chart_spread(e.s.cd, h), tol);
  // the hole's walls are back between the outer walls (wherever those went), at least 0.1 % of
  // the diagonal inside
  double lo = h[0][0], hi = h[0][0];
  for(std::size_t v = 0; v < e.s.pts.size(); ++v)
  {
    lo = std::min(lo, h[v][0]);
    hi = std::max(hi, h[v][0]);
  }
  for(std::size_t v = 0; v < e.s.pts.size(); ++v)
    if(e.s.pts[v][0] > 0.5 && e.s.pts[v][0] < 2.5 && e.s.pts[v][1] > 0.5 && e.s.pts[v][1] < 2.5)
    {
      EXPECT_GT(h[v][0], lo + 1e-3 * e.diag - 1e-9);
      EXPECT_LT(h[v][0], hi - 1e-3 * e.diag + 1e-9);
    }
}

// the tetrahedral mesh of compute_polycube_deformation() is reused: same PolyCube as with a TetGen
// run of its own; the approximate PolyCube of another mesh is refused
TEST(ExactPolycube, ReusesTheTetrahedralMeshOfAnApproximatePolycube)
{
  const Mesh m = make_l_shape(3);
  const std::vector<std::size_t> labels = normal_labeling(m);
  const PC::Polycube_deformation_result d = PC::compute_polycube_deformation(m, labels);
  const PC::Polycube_result own = PC::compute_exact_polycube(m, labels);
  const PC::Polycube_result reused = PC::compute_exact_polycube(m, labels, PC::parameters::approximate_polycube(&d));
  EXPECT_EQ(reused.tets.tetrahedra, own.tets.tetrahedra);
  EXPECT_EQ(reused.split_edges, own.split_edges);
  EXPECT_EQ(reused.polycube_points, own.polycube_points);
  EXPECT_EQ(reused.flipped_tetrahedra, 0u);
  const Mesh other = make_l_shape(2);
  EXPECT_THROW(PC::compute_exact_polycube(other, normal_labeling(other), PC::parameters::approximate_polycube(&d)),
               PC::Deformation_error);
}

// the labeling checks of the exact PolyCube read the labels through the caller's face index map
TEST(ExactPolycube, LabelingChecksUseTheFaceIndexMapOfTheCaller)
{
  Mesh m = make_l_shape(2);
  const std::vector<std::size_t> labels = normal_labeling(m); // default face order
  const std::size_t nf = num_faces(m);
  auto fim = m.add_property_map<Mesh::Face_index, std::size_t>("f:reversed", 0).first;
  std::vector<std::size_t> reversed(nf);
  for(Mesh::Face_index f : faces(m))
  {
    fim[f] = nf - 1 - std::size_t(f);
    reversed[fim[f]] = labels[std::size_t(f)];
  }
  PC::Segmentation<Mesh> seg(m);
  const PC::internal::Segmentation_face_order order(seg, fim);
  seg.update(order.labels(reversed));
  PC::Segmentation<Mesh> ref(m, labels);
  EXPECT_EQ(seg.number_of_charts(), ref.number_of_charts());
  EXPECT_TRUE(seg.is_valid());
  for(std::size_t f = 0; f < nf; ++f)
    EXPECT_EQ(seg.label(f), ref.label(f));
  const PC::Polycube_result r = PC::compute_exact_polycube(m, reversed, CGAL::parameters::face_index_map(fim));
  EXPECT_EQ(r.flipped_tetrahedra, 0u);
  EXPECT_EQ(r.flipped_triangles, 0u);
  EXPECT_EQ(r.labels, reversed);
}

// with nothing to repair, the realizability moves change nothing
TEST(ExactPolycube, RealizabilityRepairLeavesRealizableLabelingsAlone)
{
  const Mesh m = make_stepped(3, 2);
  const std::vector<std::size_t> labels = normal_labeling(m);
  const PC::Polycube_result own = PC::compute_exact_polycube(m, labels);
  const PC::Polycube_result r = PC::compute_exact_polycube(m, labels, PC::parameters::repair_unrealizable_labeling(true));
  EXPECT_EQ(r.realizability_moves, 0u);
  EXPECT_EQ(r.labels, labels);
  EXPECT_EQ(r.polycube_points, own.polycube_points);
}

// ---------------------------------------------------------------------------------------------
// charts with handles (chart_handles.h)

namespace {

namespace I = CGAL::Polycube::internal;

// a torus around Z (radii R, r), n x m quads cut in two triangles, outward oriented
void make_torus(std::size_t n, std::size_t m, double R, double r, std::vector<I::Vec3>& points, std::vector<I::Tri>& tris)
{
  const double pi = std::acos(-1.);
  points.clear();
  tris.clear();
  for(std::size_t i = 0; i < n; ++i)
    for(std::size_t j = 0; j < m; ++j)
    {
      const double u = 2. * pi * double(i) / double(n), v = 2. * pi * double(j) / double(m);
      points.push_back({{(R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v)}});
    }
  const auto id = [&](std::size_t i, std::size_t j) { return (i % n) * m + (j % m); };
  for(std::size_t i = 0; i < n; ++i)
    for(std::size_t j = 0; j < m; ++j)
    {
      tris.push_back({{id(i, j), id(i + 1, j), id(i + 1, j + 1)}});
      tris.push_back({{id(i, j), id(i + 1, j + 1), id(i, j + 1)}});
    }
}

// whether the closed vertex sequence `cycle` follows edges of `tris`, and whether cutting the
// surface along it leaves the faces connected (a non-separating cycle)
void check_non_separating_cycle(const std::vector<I::Tri>& tris, const std::vector<std::size_t>& cycle)
{
  std::set<std::pair<std::size_t, std::size_t> > edges, cut;
  for(const I::Tri& t : tris)
    for(int k = 0; k < 3; ++k)
      edges.insert(std::minmax(t[std::size_t(k)], t[std::size_t((k + 1) % 3)]));
  ASSERT_GE(cycle.size(), 3u);
  for(std::size_t i = 0; i < cycle.size(); ++i)
  {
    const auto e = std::minmax(cycle[i], cycle[(i + 1) % cycle.size()]);
    ASSERT_TRUE(edges.count(e)) << "cycle edge " << i << " is not a mesh edge";
    cut.insert(e);
  }
  EXPECT_EQ(std::set<std::size_t>(cycle.begin(), cycle.end()).size(), cycle.size()) << "a simple cycle";
  const I::Triangle_adjacency adj(tris);
  std::vector<char> seen(tris.size(), 0);
  std::vector<std::size_t> stack{0};
  seen[0] = 1;
  std::size_t reached = 1;
  while(!stack.empty())
  {
    const std::size_t f = stack.back();
    stack.pop_back();
    for(std::size_t k = 0; k < 3; ++k)
    {
      const std::size_t g = adj.twin[f][k];
      if(g == std::size_t(-1) || seen[g] || cut.count(std::minmax(tris[f][k], tris[f][(k + 1) % 3])))
        continue;
      seen[g] = 1;
      ++reached;
      stack.push_back(g);
    }
  }
  EXPECT_EQ(reached, tris.size()) << "the cycle separates the surface";
}

} // namespace

TEST(ChartHandles, GenusAndShortestHandleCycleOfATorusChart)
{
  std::vector<I::Vec3> points;
  std::vector<I::Tri> tris;
  const double pi = std::acos(-1.), R = 2., r = 0.5;
  const std::size_t n = 48, m = 16;
  make_torus(n, m, R, r, points, tris);
  const I::Triangle_adjacency adj(tris);

  // one label everywhere: one closed chart of genus 1; its shortest cycle goes around the tube
  // (a polygon of m edges of the circle of radius r), not around the hole
  std::vector<std::size_t> labels(tris.size(), 0);
  I::Chart_decomposition cd = I::compute_charts(tris, labels, &adj);
  std::vector<I::Chart_handle> h = I::chart_handles(tris, cd, points, adj);
  ASSERT_EQ(h.size(), 1u);
  EXPECT_EQ(h[0].chart, 0u);
  EXPECT_EQ(h[0].genus, 1u);
  const double meridian = 2. * double(m) * r * std::sin(pi / double(m));
  EXPECT_NEAR(h[0].length, meridian, 1e-9) << "the shortest generator is a meridian";
  check_non_separating_cycle(tris, h[0].cycle);
  double length = 0.;
  for(std::size_t i = 0; i < h[0].cycle.size(); ++i)
    length += I::norm3(I::sub3(points[h[0].cycle[i]], points[h[0].cycle[(i + 1) % h[0].cycle.size()]]));
  EXPECT_NEAR(length, h[0].length, 1e-9);

  // a disk of another label cut out of it (b = 1): still genus 1
  for(std::size_t f = 0; f < 8; ++f)
    labels[f] = 2;
  cd = I::compute_charts(tris, labels, &adj);
  h = I::chart_handles(tris, cd, points, adj);
  ASSERT_EQ(h.size(), 1u);
  EXPECT_EQ(cd.chart_label[h[0].chart], 0u);
  EXPECT_EQ(h[0].genus, 1u);
  check_non_separating_cycle(tris, h[0].cycle);

  // a band of another label around the tube (the handle cut): two charts of genus 0, an annulus
  // and a cylinder
  labels.assign(tris.size(), 0);
  for(std::size_t f = 0; f < tris.size(); ++f)
    if(f / (2 * m) < 4) // the quads of the first 4 rings around the tube
      labels[f] = 2;
  cd = I::compute_charts(tris, labels, &adj);
  EXPECT_EQ(cd.chart_label.size(), 2u);
  EXPECT_TRUE(I::chart_handles(tris, cd, points, adj).empty());

  // the normal labeling (axis Z): annuli and cylinders, no handle
  for(std::size_t f = 0; f < tris.size(); ++f)
  {
    const I::Vec3 nrm = I::cross3(I::sub3(points[tris[f][1]], points[tris[f][0]]), I::sub3(points[tris[f][2]], points[tris[f][0]]));
    std::size_t a = 0;
    for(std::size_t k = 1; k < 3; ++k)
      if(std::abs(nrm[k]) > std::abs(nrm[a]))
        a = k;
    labels[f] = 2 * a + (nrm[a] > 0. ? 0 : 1);
  }
  cd = I::compute_charts(tris, labels, &adj);
  EXPECT_GT(cd.chart_label.size(), 6u);
  EXPECT_TRUE(I::chart_handles(tris, cd, points, adj).empty());
  // with a second component of genus 0 (an octahedron far away) labeled alike: the surface has
  // V - E + F = 2, as a sphere, but the torus chart still has its handle
  {
    std::vector<I::Vec3> p2 = points;
    std::vector<I::Tri> t2 = tris;
    const std::size_t o = p2.size();
    for(const I::Vec3& q : std::vector<I::Vec3>{{{10, 0, 0}}, {{8, 0, 0}}, {{9, 1, 0}}, {{9, -1, 0}}, {{9, 0, 1}}, {{9, 0, -1}}})
      p2.push_back(q);
    // +x, -x, +y, -y, +z, -z around the centre (9, 0, 0), outward
    for(const I::Tri& t : std::vector<I::Tri>{{{0, 2, 4}}, {{2, 1, 4}}, {{1, 3, 4}}, {{3, 0, 4}},
                                               {{2, 0, 5}}, {{1, 2, 5}}, {{3, 1, 5}}, {{0, 3, 5}}})
      t2.push_back({{o + t[0], o + t[1], o + t[2]}});
    const I::Triangle_adjacency adj2(t2);
    const I::Chart_decomposition cd2 = I::compute_charts(t2, std::vector<std::size_t>(t2.size(), 0), &adj2);
    ASSERT_EQ(cd2.chart_label.size(), 2u);
    const std::vector<I::Chart_handle> h2 = I::chart_handles(t2, cd2, p2, adj2);
    ASSERT_EQ(h2.size(), 1u);
    EXPECT_EQ(h2[0].chart, cd2.face_chart[0]);
  }
  // the realizability measure counts the handles (one label everywhere: one handle)
  EXPECT_EQ(I::unrealizable_labeling(tris, points, labels, &adj).handles.size(), 0u);
  const std::vector<std::size_t> one(tris.size(), 0);
  const I::Unrealizable_labeling u = I::unrealizable_labeling(tris, points, one, &adj);
  EXPECT_EQ(u.handles.size(), 1u);
  EXPECT_GE(u.score(), 4u);
}

TEST(ChartHandles, AChartTouchingItselfAtVerticesHasNoHandle)
{
  // a grid of unit squares (two triangles each) with the squares of `other` labeled 2, the others 0
  const auto grid_charts = [](std::size_t nx, std::size_t ny, const std::set<std::pair<std::size_t, std::size_t> >& other,
                              std::size_t expected_charts) {
    std::vector<I::Vec3> points;
    for(std::size_t j = 0; j <= ny; ++j)
      for(std::size_t i = 0; i <= nx; ++i)
        points.push_back({{double(i), double(j), 0.}});
    std::vector<I::Tri> tris;
    std::vector<std::size_t> labels;
    for(std::size_t j = 0; j < ny; ++j)
      for(std::size_t i = 0; i < nx; ++i)
      {
        const std::size_t a = j * (nx + 1) + i;
        tris.push_back({{a, a + 1, a + nx + 2}});
        tris.push_back({{a, a + nx + 2, a + nx + 1}});
        labels.insert(labels.end(), 2, other.count({i, j}) ? 2 : 0);
      }
    const I::Triangle_adjacency adj(tris);
    const I::Chart_decomposition cd = I::compute_charts(tris, labels, &adj);
    EXPECT_EQ(cd.chart_label.size(), expected_charts);
    return I::chart_handles(tris, cd, points, adj).size();
  };
  // the ring around the centre of a 3 x 3 grid: an annulus
  EXPECT_EQ(grid_charts(3, 3, {{1, 1}}, 2), 0u);
  // a 5 x 3 grid without the squares (1,1), (0,2), (3,1), (4,2): one chart, a disk that touches
  // itself at the vertices (1,2) and (4,2) (two fans of its faces around each). Counting such a
  // vertex once would give chi = -1 with one boundary loop: a handle that is not there.
  EXPECT_EQ(grid_charts(5, 3, {{1, 1}, {0, 2}, {3, 1}, {4, 2}}, 5), 0u);
}

// A level split on a known answer: the staircase of two steps with its step wall (+X, at x = 1)
// labeled +Z, so that one +Z chart spans both treads. Split at the height between them, its wall is
// the step wall again, labeled +X as its normals say, and the labeling is the normal one. (Each
// tread has 8 faces: pieces of the chart left join the walls below 4 faces here.)
TEST(ChartSplit, LevelSplitOfAChartOverAStep)
{
  const Mesh m = make_stepped(2, 2);
  const Surface s = polycube_surface(m);
  std::vector<std::size_t> labels = s.labels;
  std::vector<std::size_t> step;
  for(std::size_t f = 0; f < labels.size(); ++f)
  {
    const V3 c = centroid(s, f);
    if(s.labels[f] == 0 && std::abs(c[0] - 1.) < 1e-9 && c[2] > 1.)
    {
      step.push_back(f);
      labels[f] = 4;
    }
  }
  ASSERT_FALSE(step.empty());
  const I::Chart_split_context x(s.tris, s.pts, labels);
  const std::size_t chart = x.cd.face_chart[step.front()];
  ASSERT_EQ(x.cd.chart_label[chart], 4u);

  std::vector<I::Chart_split> splits;
  I::level_splits(x, chart, {1.5}, splits, 2, 4);
  ASSERT_EQ(splits.size(), 2u) << "one wall, then the wall widened by a ring";
  EXPECT_EQ(splits[0].faces, step);
  ASSERT_EQ(splits[0].face_labels.size(), step.size());
  std::vector<std::size_t> split_labels = labels;
  for(std::size_t i = 0; i < splits[0].faces.size(); ++i)
  {
    EXPECT_EQ(splits[0].label_of(i), 0u) << "the wall faces +X";
    split_labels[splits[0].faces[i]] = splits[0].label_of(i);
  }
  EXPECT_EQ(split_labels, s.labels);
  // widened, it takes the tread faces next to it, and is labeled +X still
  EXPECT_GT(splits[1].faces.size(), step.size());
  for(std::size_t i = 0; i < splits[1].faces.size(); ++i)
  {
    EXPECT_EQ(splits[1].label_of(i), 0u);
    EXPECT_EQ(x.cd.face_chart[splits[1].faces[i]], chart);
  }
  // a level below every face of the chart crosses none: no split
  splits.clear();
  I::level_splits(x, chart, {-1.}, splits, 2, 4);
  EXPECT_TRUE(splits.empty());
}

// The level splits of a chart with a handle can cut its handle: a torus lying in the plane z = 0,
// all of it labeled +X but for a disk. The first split, at the median of x (0), cuts the tube twice:
// charts of genus 0. Levels with 1.5 < |x| < 2.5 cut a cap off the ring (a contractible curve) and
// leave the handle: the shortest handle cycle, a meridian, lies there.
TEST(ChartSplit, LevelSplitsCutAHandle)
{
  std::vector<I::Vec3> points;
  std::vector<I::Tri> tris;
  make_torus(48, 16, 2., 0.5, points, tris);
  std::vector<std::size_t> labels(tris.size(), 0);
  for(std::size_t f = 0; f < 8; ++f)
    labels[f] = 2;
  const I::Triangle_adjacency adj(tris);
  ASSERT_EQ(I::chart_handles(tris, I::compute_charts(tris, labels, &adj), points, adj).size(), 1u);
  const std::vector<I::Chart_split> splits = I::handle_level_splits(tris, points, labels);
  ASSERT_FALSE(splits.empty());
  std::size_t cut = 0;
  for(std::size_t k = 0; k < splits.size(); ++k)
  {
    const I::Chart_split& sp = splits[k];
    std::vector<std::size_t> l = labels;
    ASSERT_EQ(sp.face_labels.size(), sp.faces.size());
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for(std::size_t i = 0; i < sp.faces.size(); ++i)
    {
      EXPECT_EQ(labels[sp.faces[i]], 0u) << "only the chart's faces";
      EXPECT_NE(PC::label_axis(sp.label_of(i)), 0u) << "walls of another axis";
      l[sp.faces[i]] = sp.label_of(i);
      for(std::size_t v : tris[sp.faces[i]])
      {
        lo = std::min(lo, points[v][0]);
        hi = std::max(hi, points[v][0]);
      }
    }
    const bool no_handle = I::chart_handles(tris, I::compute_charts(tris, l, &adj), points, adj).empty();
    if(k == 0)
    {
      EXPECT_LT(lo, 0.);
      EXPECT_GT(hi, 0.);
      EXPECT_TRUE(no_handle) << "the split at x = 0 cuts the tube twice";
    }
    if(lo > -1.5 && hi < 1.5)
      EXPECT_TRUE(no_handle) << "a level with |x| < 1.5 cuts the tube twice";
    cut += no_handle ? 1 : 0;
  }
  EXPECT_LT(cut, splits.size()) << "the levels of the meridian cut caps off";
}

// split_charts_at_levels() on the staircase of two steps with half of its step wall (y < 0.5)
// labeled +Z: one +Z chart over both treads, and the other half of the wall, a +X chart whose top and
// bottom border it, asks it to lie above itself. The labeling returned is valid and all-monotone,
// changes only that chart's faces, has two +Z charts, and its exact PolyCube is clean.
TEST(ChartSplit, SplitChartsAtLevelsOfAStep)
{
  const Mesh m = make_stepped(2, 4);
  const Surface s = polycube_surface(m);
  std::vector<std::size_t> labels = s.labels;
  for(std::size_t f = 0; f < labels.size(); ++f)
  {
    const V3 c = centroid(s, f);
    if(s.labels[f] == 0 && std::abs(c[0] - 1.) < 1e-9 && c[2] > 1. && c[1] < 0.5)
      labels[f] = 4;
  }
  const PC::internal::Chart_decomposition cd = PC::internal::compute_charts(s.tris, labels);
  std::size_t top = 0;
  for(std::size_t f = 0; f < labels.size(); ++f)
    if(labels[f] == 4)
      top = f;
  const PC::Labeling_energy E(m, PC::parameters::compactness(3.));
  const PC::Level_split_result r = PC::split_charts_at_levels(m, E, labels, {top});
  EXPECT_EQ(r.charts, 1u);
  ASSERT_TRUE(r.found);
  EXPECT_GT(r.splits_tried, 0u);
  ASSERT_EQ(r.labels.size(), labels.size());
  for(std::size_t f = 0; f < labels.size(); ++f)
    if(r.labels[f] != labels[f])
      EXPECT_EQ(cd.face_chart[f], cd.face_chart[top]) << "face " << f;
  EXPECT_TRUE(valid_and_all_monotone(m, r.labels));
  const PC::internal::Chart_decomposition split = PC::internal::compute_charts(s.tris, r.labels);
  EXPECT_EQ(std::count(split.chart_label.begin(), split.chart_label.end(), 4u), 2);
  const PC::Polycube_result pc = PC::compute_exact_polycube(m, r.labels);
  EXPECT_EQ(pc.flipped_tetrahedra, 0u);
  EXPECT_EQ(pc.flipped_triangles, 0u);
  EXPECT_EQ(pc.invalid_chart_polygons, 0u);
  // the unsplit labeling is not realizable (a self order), the split one is
  EXPECT_GT(PC::internal::unrealizable_labeling(s.tris, s.pts, labels).score(), 0u);
  EXPECT_EQ(r.unrealizable_score, 0u);
  EXPECT_EQ(PC::internal::unrealizable_labeling(s.tris, s.pts, r.labels, nullptr, true).score(), 0u);
  // no chart given: nothing to split
  EXPECT_FALSE(PC::split_charts_at_levels(m, E, labels, {}).found);
}

// split_charts_at_levels() on the top annulus of the slab with a hole: the chart is flat, so no level
// of its own axis splits it (its whole face would be a wall, and every other label is opposite to a
// chart it touches); it is cut through its hole instead, at a level of x or y, the walls labeled
// along that axis. The labeling returned is valid and all-monotone, changes only that chart's faces,
// and the top's faces form charts without holes.
TEST(ChartSplit, CutThroughTheHoleOfAnAnnulus)
{
  const Mesh m = make_box_with_hole(4);
  const Surface s = polycube_surface(m);
  const PC::internal::Chart_decomposition cd = PC::internal::compute_charts(s.tris, s.labels);
  std::size_t top = s.labels.size();
  for(std::size_t f = 0; f < s.labels.size() && top == s.labels.size(); ++f)
    if(s.labels[f] == 4)
      top = f;
  ASSERT_LT(top, s.labels.size());
  const PC::internal::Chart_loops before = PC::internal::chart_loops(cd, s.tris, s.pts.size());
  ASSERT_EQ(before.loops[cd.face_chart[top]].size(), 2u) << "the top is an annulus";
  const PC::Labeling_energy E(m, PC::parameters::compactness(3.));
  const PC::Level_split_result r = PC::split_charts_at_levels(m, E, s.labels, {top});
  ASSERT_TRUE(r.found);
  EXPECT_TRUE(r.hole_cut);
  ASSERT_EQ(r.labels.size(), s.labels.size());
  for(std::size_t f = 0; f < s.labels.size(); ++f)
    if(r.labels[f] != s.labels[f])
    {
      EXPECT_EQ(cd.face_chart[f], cd.face_chart[top]) << "face " << f;
      EXPECT_TRUE(r.labels[f] < 4) << "a wall of x or y";
    }
  EXPECT_TRUE(valid_and_all_monotone(m, r.labels));
  const PC::internal::Chart_decomposition split = PC::internal::compute_charts(s.tris, r.labels);
  const PC::internal::Chart_loops after = PC::internal::chart_loops(split, s.tris, s.pts.size());
  std::set<std::size_t> top_charts;
  for(std::size_t f = 0; f < s.labels.size(); ++f)
    if(cd.face_chart[f] == cd.face_chart[top] && r.labels[f] == 4)
      top_charts.insert(split.face_chart[f]);
  EXPECT_GE(top_charts.size(), 2u);
  for(std::size_t c : top_charts)
    EXPECT_EQ(after.loops[c].size(), 1u) << "chart " << c;
  // the bottom annulus is not touched: it was not given
  for(std::size_t f = 0; f < s.labels.size(); ++f)
    if(s.labels[f] == 5)
      EXPECT_EQ(r.labels[f], 5u);
}

// in_volume_knot_remeshed: the +Z and -Z strips along the top and the bottom of the knot pass over
// themselves, so their PolyCube faces cross themselves (sides_cross). Split at a level of z, each
// becomes charts at two heights: the exact PolyCube of the labeling returned is clean.
TEST(ChartSplit, SplitChartsAtLevelsOnTheKnot)
{
  const std::string path = std::string(POLYCUBE_SHARED_DIR) + "/data/meshes/in_volume_knot_remeshed.off";
  if(!std::filesystem::exists(path))
    GTEST_SKIP() << path << " is absent (the shared data folder is not next to the project)";
  Mesh m;
  PC::Input_report rep;
  PC::read_input_mesh(path, m, rep);
  auto lm = m.add_property_map<Mesh::Face_index, std::size_t>("f:knot_label", 0).first;
  ASSERT_TRUE(PC::label_faces(m, lm, PC::parameters::compactness(3.)).success);
  std::vector<std::size_t> labels(m.number_of_faces());
  for(Mesh::Face_index f : faces(m))
    labels[std::size_t(f)] = lm[f];
  const PC::Labeling_energy E(m, PC::parameters::compactness(3.));
  const PC::Hill_climbing_result hc = PC::hill_climb(m, E, labels);
  ASSERT_TRUE(hc.valid && hc.all_monotone) << hc.stop_reason;
  const PC::Polycube_result pc = PC::compute_exact_polycube(m, labels);
  std::vector<std::size_t> crossing;
  for(const PC::Polycube_chart_defect& d : PC::polycube_chart_defects(m, pc))
    if(d.polygon == "sides_cross")
      crossing.push_back(d.face);
  std::cerr << "knot: " << pc.flipped_tetrahedra << " / " << pc.flipped_triangles << " inverted, "
            << crossing.size() << " faces crossing themselves" << std::endl;
  ASSERT_GE(crossing.size(), 1u);
  EXPECT_GT(pc.flipped_tetrahedra + pc.flipped_triangles, 0u);
  const PC::Level_split_result r = PC::split_charts_at_levels(m, E, pc.labels, crossing);
  ASSERT_TRUE(r.found);
  const PC::Polycube_result split = PC::compute_exact_polycube(m, r.labels);
  std::cerr << "knot split at the quantile " << r.quantile << ": " << split.flipped_tetrahedra << " / "
            << split.flipped_triangles << " inverted" << std::endl;
  EXPECT_EQ(split.invalid_chart_polygons, 0u);
  EXPECT_EQ(split.flipped_tetrahedra, 0u);
  EXPECT_EQ(split.flipped_triangles, 0u);
}

// flip_misaligned_charts() on the subdivided cube whose top chart is labeled -Z, against its
// normal: from a face of that chart, the chart is flipped back to +Z and the labeling is the normal
// one again (alignment -1 before the flip). The faces' charts and their neighbours only are
// considered: from a face of the bottom chart (whose neighbours are the four sides), nothing is
// misaligned; with a threshold of -1, nothing is.
TEST(ChartFlip, FlipsTheChartLabeledAgainstItsNormal)
{
  const Mesh m = make_subdivided_cube(3);
  const Surface s = polycube_surface(m);
  std::vector<std::size_t> labels = s.labels;
  std::size_t top = labels.size(), bottom = labels.size();
  for(std::size_t f = 0; f < labels.size(); ++f)
  {
    if(labels[f] == 4)
    {
      labels[f] = 5;
      top = std::min(top, f);
    }
    else if(labels[f] == 5)
      bottom = std::min(bottom, f);
  }
  ASSERT_LT(top, labels.size());
  ASSERT_LT(bottom, labels.size());
  PC::Segmentation<Mesh> seg(m);
  seg.update(labels);
  ASSERT_TRUE(seg.is_valid()) << "the top labeled -Z is a valid labeling (no opposite labels meet)";
  const std::size_t wrong_score = PC::internal::unrealizable_labeling(s.tris, s.pts, labels, nullptr, true).score();
  std::cerr << "cube with its top labeled -Z: realizability score " << wrong_score << std::endl;
  EXPECT_GT(wrong_score, 0u);

  const PC::Chart_flip_result r = PC::flip_misaligned_charts(m, labels, {top});
  EXPECT_EQ(r.misaligned_charts, 1u);
  ASSERT_TRUE(r.found);
  EXPECT_EQ(r.labels, s.labels);
  ASSERT_EQ(r.flipped_faces.size(), 1u);
  EXPECT_EQ(r.flipped_faces[0], top);
  ASSERT_EQ(r.alignments.size(), 1u);
  EXPECT_NEAR(r.alignments[0], -1., 1e-12);
  EXPECT_EQ(r.unrealizable_score, 0u);

  const PC::Chart_flip_result far = PC::flip_misaligned_charts(m, labels, {bottom});
  EXPECT_EQ(far.misaligned_charts, 0u);
  EXPECT_FALSE(far.found);
  EXPECT_TRUE(far.labels.empty());
  EXPECT_FALSE(PC::flip_misaligned_charts(m, labels, {top}, CGAL::parameters::default_values(), -1.).found);
  EXPECT_FALSE(PC::flip_misaligned_charts(m, labels, {}).found);
}

// A flip that makes the labeling less realizable is not made: on the rotated box, every chart is
// within 30 degrees of its label, so with a threshold of 1 all of them are misaligned, and flipping
// any one puts its face on the wrong side of its neighbours' planes.
TEST(ChartFlip, KeepsTheChartsWhoseFlipIsLessRealizable)
{
  const Mesh m = make_rotated_box(20., 2);
  const std::vector<std::size_t> labels = normal_labeling(m);
  PC::Segmentation<Mesh> seg(m);
  seg.update(labels);
  ASSERT_TRUE(seg.is_valid());
  ASSERT_EQ(seg.number_of_charts(), 6u);
  const PC::Chart_flip_result r = PC::flip_misaligned_charts(m, labels, {0}, CGAL::parameters::default_values(), 1.);
  EXPECT_EQ(r.misaligned_charts, 5u) << "the chart of face 0 and its four neighbours";
  EXPECT_FALSE(r.found);
  EXPECT_TRUE(r.flipped_faces.empty());
}

// relabel_misaligned_pieces() on the box with a hole whose outer +X chart wraps over the top into
// the hole: the top band between the outer +X wall and the hole, and the hole's wall that looks
// along -X, are labeled +X (the situation of grayloc's hole, whose PolyCube collapses onto a
// line: 2 faces not valid polygons, inverted elements). From a face of that chart, the hole's
// wall is a misaligned piece (alignment -1): it gets -X back, and the band's faces touching it
// become a wall of +Z between the two (without it, -X and +X faces meet). The result is checked
// with an independent Segmentation, and its exact PolyCube is clean. Nothing is found from a chart not next to the piece,
// with a threshold of -1, or with more faces asked for than the piece has.
TEST(PieceRelabel, RelabelsTheHoleWallOfAChartWrappingIntoTheHole)
{
  const int n = 2;
  const Mesh m = make_box_with_hole(n);
  std::vector<std::size_t> labels = normal_labeling(m);
  std::vector<std::size_t> piece, band;
  std::size_t far = labels.size();
  for(Face f : m.faces())
  {
    const std::size_t i = std::size_t(f);
    const Point c = face_centroid(m, f);
    if(labels[i] == 1 && std::abs(c.x() - 2.) < 1e-9) // the hole's wall looking along -X
      piece.push_back(i);
    else if(labels[i] == 4 && c.x() > 2. && c.y() > 1. && c.y() < 2.) // the top between it and the outer +X wall
      band.push_back(i);
    else if(labels[i] == 0 && std::abs(c.x() - 1.) < 1e-9 && far == labels.size()) // the hole's wall looking along +X
      far = i;
  }
  ASSERT_EQ(piece.size(), std::size_t(2 * n * n));
  ASSERT_EQ(band.size(), std::size_t(2 * n * n));
  ASSERT_LT(far, labels.size());
  for(std::size_t f : piece)
    labels[f] = 0;
  for(std::size_t f : band)
    labels[f] = 0;
  std::size_t outer = labels.size(); // a face of the outer +X wall
  for(Face f : m.faces())
    if(labels[std::size_t(f)] == 0 && face_centroid(m, f).x() > 3. - 1e-9)
      outer = std::min(outer, std::size_t(f));
  ASSERT_LT(outer, labels.size());

  const PC::Piece_relabel_result r = PC::relabel_misaligned_pieces(m, labels, {outer});
  EXPECT_EQ(r.misaligned_pieces, 1u);
  ASSERT_TRUE(r.found);
  ASSERT_EQ(r.relabeled_faces.size(), 1u);
  EXPECT_EQ(r.relabeled_faces[0], piece.front());
  EXPECT_EQ(r.piece_sizes[0], piece.size());
  EXPECT_EQ(r.piece_labels[0], 1u);
  EXPECT_NEAR(r.alignments[0], -1., 1e-12);
  for(std::size_t f : piece)
    EXPECT_EQ(r.labels[f], 1u) << "face " << f;
  std::size_t wall = 0;
  for(std::size_t f : band)
  {
    EXPECT_TRUE(r.labels[f] == 0u || r.labels[f] == 4u) << "face " << f << ": " << r.labels[f];
    wall += r.labels[f] == 4u;
  }
  EXPECT_EQ(r.wall_sizes[0], wall);
  EXPECT_GT(wall, 0u);
  EXPECT_LT(wall, band.size()) << "only the band's faces touching the piece";
  std::size_t changed = 0;
  for(std::size_t f = 0; f < labels.size(); ++f)
    changed += r.labels[f] != labels[f];
  EXPECT_EQ(changed, piece.size() + wall);
  PC::Segmentation<Mesh> seg(m);
  seg.update(r.labels);
  EXPECT_TRUE(seg.is_valid());
  PC::Monotonicity_analysis mono;
  PC::compute_turning_points(seg, mono);
  EXPECT_EQ(r.turning_points, mono.turning_points.size());
  std::vector<std::size_t> no_wall = labels;
  for(std::size_t f : piece)
    no_wall[f] = 1;
  seg.update(no_wall);
  EXPECT_FALSE(seg.is_valid()) << "without the wall, -X and +X faces meet";
  const PC::Polycube_result before = PC::compute_exact_polycube(m, labels);
  const PC::Polycube_result after = PC::compute_exact_polycube(m, r.labels);
  std::cerr << "box with a hole, its +X chart wrapping into the hole: " << before.flipped_tetrahedra << " / "
            << before.flipped_triangles << " inverted, " << before.invalid_chart_polygons << " invalid faces; its piece relabeled: "
            << after.flipped_tetrahedra << " / " << after.flipped_triangles << " inverted, "
            << after.invalid_chart_polygons << " invalid faces, " << r.turning_points << " turning points" << std::endl;
  EXPECT_GT(before.invalid_chart_polygons, 0u);
  EXPECT_GT(before.flipped_tetrahedra + before.flipped_triangles, 0u);
  EXPECT_EQ(after.invalid_chart_polygons, 0u);
  EXPECT_EQ(after.flipped_tetrahedra, 0u);
  EXPECT_EQ(after.flipped_triangles, 0u);

  EXPECT_EQ(PC::relabel_misaligned_pieces(m, labels, {far}).misaligned_pieces, 0u);
  EXPECT_FALSE(PC::relabel_misaligned_pieces(m, labels, {far}).found);
  EXPECT_FALSE(PC::relabel_misaligned_pieces(m, labels, {outer}, CGAL::parameters::default_values(), -1.).found);
  EXPECT_EQ(PC::relabel_misaligned_pieces(m, labels, {outer}, CGAL::parameters::default_values(), -0.3,
                                          piece.size() + 1)
              .misaligned_pieces,
            0u);
}

namespace {

// the edge lookups of a triangle soup by a map of the edges (an independent path): the first face
// holding each directed edge
struct Edge_map_reference
{
  std::map<std::pair<std::size_t, std::size_t>, std::size_t> directed;
  explicit Edge_map_reference(const std::vector<I::Tri>& tris)
  {
    for(std::size_t f = 0; f < tris.size(); ++f)
      for(std::size_t k = 0; k < 3; ++k)
        directed.emplace(std::make_pair(tris[f][k], tris[f][(k + 1) % 3]), f);
  }
  std::size_t face(std::size_t u, std::size_t v) const
  {
    const auto it = directed.find(std::make_pair(u, v));
    return it == directed.end() ? std::size_t(-1) : it->second;
  }
};

// the charts of a soup by a map of the undirected edges: each face is joined to the first face
// holding the same edge when their labels agree, and neighbours when they do not
void reference_charts(const std::vector<I::Tri>& tris, const std::vector<std::size_t>& labels,
                      std::vector<std::size_t>& face_chart, std::vector<std::set<std::size_t> >& neighbors)
{
  std::map<std::pair<std::size_t, std::size_t>, std::size_t> first;
  std::vector<std::size_t> parent(tris.size());
  for(std::size_t f = 0; f < tris.size(); ++f)
    parent[f] = f;
  auto root = [&parent](std::size_t f) {
    while(parent[f] != f)
      f = parent[f];
    return f;
  };
  std::vector<std::pair<std::size_t, std::size_t> > across;
  for(std::size_t f = 0; f < tris.size(); ++f)
    for(std::size_t k = 0; k < 3; ++k)
    {
      const auto e = std::minmax(tris[f][k], tris[f][(k + 1) % 3]);
      const auto ins = first.emplace(e, f);
      const std::size_t g = ins.first->second;
      if(ins.second || g == f)
        continue;
      if(labels[g] == labels[f])
        parent[root(f)] = root(g);
      else
        across.emplace_back(g, f);
    }
  // charts numbered in the order of their first face
  std::map<std::size_t, std::size_t> number;
  face_chart.assign(tris.size(), 0);
  for(std::size_t f = 0; f < tris.size(); ++f)
    face_chart[f] = number.emplace(root(f), number.size()).first->second;
  neighbors.assign(number.size(), {});
  for(const auto& p : across)
  {
    neighbors[face_chart[p.first]].insert(face_chart[p.second]);
    neighbors[face_chart[p.second]].insert(face_chart[p.first]);
  }
}

} // namespace

TEST(TriangleAdjacency, MatchesAnEdgeMapOnClosedAndNonManifoldSoups)
{
  std::vector<I::Vec3> points;
  std::vector<I::Tri> closed;
  make_torus(24, 8, 2., 0.5, points, closed);
  // the torus with copies of some faces (edges held twice in one direction), reversed copies,
  // a face with a repeated vertex and a face on new vertices only
  std::vector<I::Tri> soup = closed;
  for(std::size_t f = 0; f < closed.size(); f += 17)
    soup.push_back(closed[f]);
  for(std::size_t f = 5; f < closed.size(); f += 23)
    soup.push_back({{closed[f][0], closed[f][2], closed[f][1]}});
  soup.push_back({{closed[3][0], closed[3][1], closed[3][0]}});
  const std::size_t nv = points.size();
  soup.push_back({{nv + 2, nv, nv + 1}});
  for(const std::vector<I::Tri>* tris : {&closed, &soup})
  {
    const Edge_map_reference ref(*tris);
    const I::Triangle_adjacency adj(*tris);
    const I::Vertex_faces vf(*tris);
    ASSERT_EQ(adj.twin.size(), tris->size());
    std::size_t unmatched = 0;
    for(std::size_t f = 0; f < tris->size(); ++f)
      for(std::size_t k = 0; k < 3; ++k)
      {
        const std::size_t u = (*tris)[f][k], v = (*tris)[f][(k + 1) % 3];
        EXPECT_EQ(adj.twin[f][k], ref.face(v, u)) << "face " << f << " edge " << k;
        EXPECT_EQ(vf.directed(*tris, u, v), ref.face(u, v));
        const std::size_t either = std::min(ref.face(u, v), ref.face(v, u));
        EXPECT_EQ(vf.undirected(*tris, u, v), either);
        unmatched += adj.twin[f][k] == std::size_t(-1) ? 1 : 0;
      }
    EXPECT_EQ(vf.directed(*tris, nv + 5, 0), std::size_t(-1)) << "a vertex without faces";
    if(tris == &closed)
      EXPECT_EQ(unmatched, 0u);
    else
      EXPECT_GT(unmatched, 0u) << "the reversed copies and the isolated face have unmatched edges";

    // the charts of a labeling in bands, with and without the adjacency (closed surface only)
    std::vector<std::size_t> labels(tris->size());
    for(std::size_t f = 0; f < tris->size(); ++f)
      labels[f] = (f / 29 + f % 3) % 6;
    const I::Chart_decomposition cd = I::compute_charts(*tris, labels);
    std::vector<std::size_t> face_chart;
    std::vector<std::set<std::size_t> > neighbors;
    reference_charts(*tris, labels, face_chart, neighbors);
    EXPECT_EQ(cd.face_chart, face_chart);
    ASSERT_EQ(cd.chart_neighbors.size(), neighbors.size());
    for(std::size_t c = 0; c < neighbors.size(); ++c)
      EXPECT_EQ(cd.chart_neighbors[c], std::vector<std::size_t>(neighbors[c].begin(), neighbors[c].end()));
    if(tris == &closed)
    {
      const I::Chart_decomposition with = I::compute_charts(*tris, labels, &adj);
      EXPECT_EQ(with.face_chart, cd.face_chart);
      EXPECT_EQ(with.chart_label, cd.chart_label);
      EXPECT_EQ(with.chart_vertices, cd.chart_vertices);
      EXPECT_EQ(with.chart_neighbors, cd.chart_neighbors);
    }
  }
}
