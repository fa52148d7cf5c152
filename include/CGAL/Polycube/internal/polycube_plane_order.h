// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// The order of the chart planes that a labeling requires for its PolyCube faces to be valid
// polygons (§4 of the paper). Each side of a chart loop, between two consecutive corners, is
// shared with one neighbouring chart of another axis b and runs along the third axis c. Whether
// the edge between the two charts is convex or concave, and the orientation of the loop (the chart
// on its left), fix the direction of that run: the plane of axis c through its last corner must
// lie beyond the plane through its first corner. These difference constraints are feasible iff
// their graph has no cycle; when they are, the plane offsets closest to given ones that satisfy
// them are computed (Hildreth's dual coordinate ascent). When they are not, the charts on the
// cycles cannot be realized with these labels. Nor can a chart of genus > 0 (chart_handles.h):
// unrealizable_labeling() counts those too.

#ifndef CGAL_POLYCUBE_INTERNAL_POLYCUBE_PLANE_ORDER_H
#define CGAL_POLYCUBE_INTERNAL_POLYCUBE_PLANE_ORDER_H

#include <CGAL/Polycube/label.h>
#include <CGAL/Polycube/internal/chart_handles.h>
#include <CGAL/Polycube/internal/deformation_tet_mesh.h>
#include <CGAL/Polycube/internal/polycube_chart_polygons.h>
#include <CGAL/Polycube/internal/union_find.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <tuple>
#include <unordered_map>
#include <utility>
#include <vector>

namespace CGAL {
namespace Polycube {
namespace internal {

// reduced variables of axis a: charts of axis a sharing a vertex form one group (one unknown);
// every other point has its own unknown
struct Axis_variables
{
  std::vector<std::size_t> var;          // per point
  std::size_t number_of_groups = 0;      // groups are variables 0 .. number_of_groups - 1
  std::size_t number_of_variables = 0;
  std::vector<std::size_t> chart_group;  // per chart of axis a, else -1
  std::vector<std::vector<std::size_t> > group_vertices;
  bool merged_opposite_labels = false;
};

inline Axis_variables make_axis_variables(int a, const Chart_decomposition& cd, const std::vector<Tri>& tris,
                                          std::size_t number_of_points)
{
  Axis_variables av;
  const std::size_t nc = cd.chart_label.size();
  Union_find uf(nc);
  std::vector<std::size_t> vertex_chart(number_of_points, std::size_t(-1));
  for(std::size_t f = 0; f < tris.size(); ++f)
  {
    const std::size_t c = cd.face_chart[f];
    if(int(label_axis(cd.chart_label[c])) != a)
      continue;
    for(std::size_t v : tris[f])
    {
      if(vertex_chart[v] == std::size_t(-1))
        vertex_chart[v] = c;
      else
        uf.unite(vertex_chart[v], c);
    }
  }
  av.chart_group.assign(nc, std::size_t(-1));
  std::vector<std::size_t> root_group(nc, std::size_t(-1)), group_label;
  for(std::size_t c = 0; c < nc; ++c)
  {
    if(int(label_axis(cd.chart_label[c])) != a)
      continue;
    const std::size_t r = uf.find(c);
    if(root_group[r] == std::size_t(-1))
    {
      root_group[r] = av.number_of_groups++;
      group_label.push_back(cd.chart_label[c]);
    }
    av.chart_group[c] = root_group[r];
    if(group_label[root_group[r]] != cd.chart_label[c])
      av.merged_opposite_labels = true;
  }
  av.var.assign(number_of_points, 0);
  av.group_vertices.assign(av.number_of_groups, {});
  std::size_t next = av.number_of_groups;
  for(std::size_t v = 0; v < number_of_points; ++v)
  {
    if(vertex_chart[v] != std::size_t(-1))
    {
      av.var[v] = root_group[uf.find(vertex_chart[v])];
      av.group_vertices[av.var[v]].push_back(v);
    }
    else
      av.var[v] = next++;
  }
  av.number_of_variables = next;
  return av;
}

// the plane groups of the three axes
inline std::array<Axis_variables, 3> all_axis_variables(const Chart_decomposition& cd, const std::vector<Tri>& tris,
                                                        std::size_t number_of_points)
{
  std::array<Axis_variables, 3> avs;
  for(int a = 0; a < 3; ++a)
    avs[std::size_t(a)] = make_axis_variables(a, cd, tris, number_of_points);
  return avs;
}

// one side of a chart loop: the chart boundary between two consecutive corners
struct Chart_side
{
  std::size_t chart = 0, neighbor = 0;
  std::size_t first = 0, last = 0; // the corner vertices at its ends, in the loop's direction
  int axis = -1;                   // the axis it runs along in the PolyCube (-1: the neighbour has the chart's axis)
  int direction = 0;               // +1 / -1: the run from `first` to `last` along `axis` the labeling requires
  double convexity = 0.;           // < 0: the edge between the chart and its neighbour is convex (measured on the reference points)
  std::size_t edges = 0;           // mesh edges on the side
};

// the unit vector of `axis` times `sign`
inline Vec3 axis_vector(int axis, int sign)
{
  Vec3 v{{0., 0., 0.}};
  v[std::size_t(axis)] = double(sign);
  return v;
}

// the sides of every chart loop, their neighbour, axis, convexity (on `ref`: the input or a
// deformed model) and required direction. The convexity of a side sums, over its mesh edges, the
// signed heights of the opposite vertices of the two incident triangles over the plane of the
// other chart (measured along that chart's label): both are negative on a convex edge.
inline std::vector<Chart_side> chart_sides(const Chart_loops& cl, const Chart_decomposition& cd, const std::vector<Tri>& tris,
                                           const std::vector<Vec3>& ref, const Triangle_adjacency* adjacency = nullptr)
{
  // directed edge -> face; only the edges between two charts are looked up, so with the adjacency
  // only those are stored, and without it the faces around the vertices are searched
  std::unordered_map<std::uint64_t, std::size_t> edge_face;
  Vertex_faces incidence;
  if(adjacency)
  {
    for(std::size_t f = 0; f < tris.size(); ++f)
      for(std::size_t k = 0; k < 3; ++k)
      {
        const std::size_t g = adjacency->twin[f][k];
        if(g != std::size_t(-1) && cd.face_chart[g] != cd.face_chart[f])
          edge_face.emplace((std::uint64_t(tris[f][k]) << 32) | std::uint64_t(tris[f][(k + 1) % 3]), f);
      }
  }
  else
    incidence = Vertex_faces(tris);
  auto face_of = [&](std::size_t u, std::size_t v) {
    if(!adjacency)
      return incidence.directed(tris, u, v);
    const auto it = edge_face.find((std::uint64_t(u) << 32) | std::uint64_t(v));
    return it == edge_face.end() ? std::size_t(-1) : it->second;
  };
  auto opposite = [&tris](std::size_t f, std::size_t u, std::size_t v) {
    for(std::size_t w : tris[f])
      if(w != u && w != v)
        return w;
    return u;
  };
  std::vector<Chart_side> sides;
  for(std::size_t c = 0; c < cl.loops.size(); ++c)
    for(const Chart_loop& loop : cl.loops[c])
    {
      const std::size_t k = loop.corners.size(), n = loop.vertices.size();
      for(std::size_t s = 0; s < k; ++s)
      {
        const std::size_t b = loop.corners[s], e = s + 1 < k ? loop.corners[s + 1] : loop.corners[0] + n;
        Chart_side side;
        side.chart = c;
        side.first = loop.vertices[b];
        side.last = loop.vertices[e % n];
        const std::size_t g0 = face_of(loop.vertices[(b + 1) % n], loop.vertices[b]);
        if(g0 == std::size_t(-1))
          continue;
        side.neighbor = cd.face_chart[g0];
        const std::size_t la = cd.chart_label[c], lb = cd.chart_label[side.neighbor];
        const int a = int(label_axis(la)), bx = int(label_axis(lb));
        if(a != bx)
        {
          side.axis = 3 - a - bx;
          for(std::size_t i = b; i < e; ++i)
          {
            const std::size_t u = loop.vertices[i % n], v = loop.vertices[(i + 1) % n];
            const std::size_t f = face_of(u, v), g = face_of(v, u);
            if(f == std::size_t(-1) || g == std::size_t(-1))
              continue;
            ++side.edges;
            const double mb = 0.5 * (ref[u][bx] + ref[v][bx]), ma = 0.5 * (ref[u][a] + ref[v][a]);
            side.convexity += label_sign(lb) * (ref[opposite(f, u, v)][bx] - mb) + label_sign(la) * (ref[opposite(g, v, u)][a] - ma);
          }
          // the chart lies on its left: left = n x d, so d = left x n, with left = -/+ the
          // neighbour's label on a convex / concave edge
          const Vec3 normal = axis_vector(a, label_sign(la));
          const Vec3 left = axis_vector(bx, side.convexity < 0. ? -label_sign(lb) : label_sign(lb));
          const Vec3 d = cross3(left, normal);
          side.direction = d[std::size_t(side.axis)] > 0. ? 1 : -1;
        }
        sides.push_back(side);
      }
    }
  return sides;
}

// the number of quarter turns (counterclockwise around the chart's label) of the loop made of
// sides[first .. first + k), with their directions
inline int loop_quarter_turns(const std::vector<Chart_side>& sides, std::size_t first, std::size_t k, std::size_t label)
{
  const Vec3 n = axis_vector(int(label_axis(label)), label_sign(label));
  int turns = 0;
  for(std::size_t s = 0; s < k; ++s)
  {
    const Chart_side& a = sides[first + s];
    const Chart_side& b = sides[first + (s + 1) % k];
    if(a.axis < 0 || b.axis < 0)
      return 0;
    const double t = dot3(cross3(axis_vector(a.axis, a.direction), axis_vector(b.axis, b.direction)), n);
    turns += t > 0. ? 1 : (t < 0. ? -1 : 0);
  }
  return turns;
}

// A chart is a polygon whose outer loop turns four quarter turns counterclockwise, and each hole
// four clockwise. Where the measured convexities give other counts, sides (with the same side seen
// from the neighbouring chart) are taken the other way, one at a time: each time, among those that
// lower the total miscount of the loops they lie on, the one whose convexity is the least certain
// (the smallest mean height per edge). A chart with one loop needs +4; on a chart with several,
// each loop needs +4 or -4. Returns the number of sides turned (`sides` as from chart_sides()).
inline std::size_t correct_side_directions(const Chart_loops& cl, const Chart_decomposition& cd, std::vector<Chart_side>& sides)
{
  struct Loop_range
  {
    std::size_t first, size, label;
    bool single;
  };
  std::vector<Loop_range> loops;
  std::vector<std::size_t> loop_of(sides.size(), 0);
  std::size_t first = 0;
  for(std::size_t c = 0; c < cl.loops.size(); ++c)
    for(const Chart_loop& loop : cl.loops[c])
    {
      const std::size_t k = loop.corners.size();
      if(first + k > sides.size())
        return 0; // sides missing (an open mesh)
      for(std::size_t s = first; s < first + k; ++s)
        loop_of[s] = loops.size();
      loops.push_back(Loop_range{first, k, cd.chart_label[c], cl.loops[c].size() == 1});
      first += k;
    }
  auto miscount = [&](std::size_t i) {
    const Loop_range& r = loops[i];
    const int t = loop_quarter_turns(sides, r.first, r.size, r.label);
    return r.single ? std::abs(t - 4) : std::abs(std::abs(t) - 4);
  };
  // the same side seen from the neighbour: same corners, the other way
  std::map<std::tuple<std::size_t, std::size_t, std::size_t, std::size_t>, std::size_t> index;
  for(std::size_t s = 0; s < sides.size(); ++s)
    index.emplace(std::make_tuple(sides[s].chart, sides[s].neighbor, sides[s].first, sides[s].last), s);
  std::vector<std::size_t> twin(sides.size(), std::size_t(-1));
  for(std::size_t s = 0; s < sides.size(); ++s)
  {
    const auto it = index.find(std::make_tuple(sides[s].neighbor, sides[s].chart, sides[s].last, sides[s].first));
    if(it != index.end())
      twin[s] = it->second;
  }
  std::size_t turned = 0;
  for(std::size_t round = 0; round < sides.size(); ++round)
  {
    std::size_t best = sides.size();
    double best_certainty = std::numeric_limits<double>::infinity();
    for(std::size_t i = 0; i < loops.size(); ++i)
    {
      if(miscount(i) == 0)
        continue;
      for(std::size_t s = loops[i].first; s < loops[i].first + loops[i].size; ++s)
      {
        if(sides[s].axis < 0)
          continue;
        const std::size_t t = twin[s];
        const std::size_t other = t == std::size_t(-1) || loop_of[t] == i ? loops.size() : loop_of[t];
        const int before = miscount(i) + (other < loops.size() ? miscount(other) : 0);
        sides[s].direction = -sides[s].direction;
        if(t != std::size_t(-1))
          sides[t].direction = -sides[t].direction;
        const int after = miscount(i) + (other < loops.size() ? miscount(other) : 0);
        sides[s].direction = -sides[s].direction;
        if(t != std::size_t(-1))
          sides[t].direction = -sides[t].direction;
        const double certainty = std::abs(sides[s].convexity) / double(std::max<std::size_t>(1, sides[s].edges));
        if(after < before && certainty < best_certainty)
        {
          best = s;
          best_certainty = certainty;
        }
      }
    }
    if(best == sides.size())
      break;
    sides[best].direction = -sides[best].direction;
    if(twin[best] != std::size_t(-1))
      sides[twin[best]].direction = -sides[twin[best]].direction;
    ++turned;
  }
  return turned;
}

// a required order of two plane groups of one axis: z[hi] - z[lo] >= gap
struct Plane_order
{
  std::size_t hi, lo;
  std::size_t side;  // index in the sides
  double gap = 0.;   // the least distance, set by the caller
};

// per axis, the orders required by the sides (groups as in `var` / `number_of_groups` of each
// axis); a side whose end corners lie on the same plane group gives an order with hi == lo,
// which no offsets satisfy
template <class AxisVariables>
std::array<std::vector<Plane_order>, 3> plane_orders(const std::vector<Chart_side>& sides, const std::array<AxisVariables, 3>& avs)
{
  std::array<std::vector<Plane_order>, 3> orders;
  for(std::size_t i = 0; i < sides.size(); ++i)
  {
    const Chart_side& s = sides[i];
    if(s.axis < 0)
      continue;
    const AxisVariables& av = avs[std::size_t(s.axis)];
    const std::size_t gp = av.var[s.first], gq = av.var[s.last];
    if(gp >= av.number_of_groups || gq >= av.number_of_groups)
      continue; // a corner without a chart of that axis (not of valence 3)
    orders[std::size_t(s.axis)].push_back(s.direction > 0 ? Plane_order{gq, gp, i, 0.} : Plane_order{gp, gq, i, 0.});
  }
  return orders;
}

// the orders that lie on a cycle of their graph (lo -> hi) over `number_of_groups` nodes: no
// offsets satisfy them together. Strongly connected components (iterative Tarjan).
inline std::vector<std::size_t> cyclic_plane_orders(const std::vector<Plane_order>& orders, std::size_t number_of_groups)
{
  std::vector<std::vector<std::size_t> > out(number_of_groups);
  for(const Plane_order& o : orders)
    out[o.lo].push_back(o.hi);
  const std::size_t none = std::size_t(-1);
  std::vector<std::size_t> index(number_of_groups, none), low(number_of_groups, 0), comp(number_of_groups, none);
  std::vector<char> on_stack(number_of_groups, 0);
  std::vector<std::size_t> stack;
  std::vector<std::pair<std::size_t, std::size_t> > call; // (node, next out-edge)
  std::size_t counter = 0, ncomp = 0;
  for(std::size_t r = 0; r < number_of_groups; ++r)
  {
    if(index[r] != none)
      continue;
    call.emplace_back(r, 0);
    while(!call.empty())
    {
      const std::size_t v = call.back().first;
      if(call.back().second == 0 && index[v] == none)
      {
        index[v] = low[v] = counter++;
        stack.push_back(v);
        on_stack[v] = 1;
      }
      if(call.back().second < out[v].size())
      {
        const std::size_t w = out[v][call.back().second++];
        if(index[w] == none)
          call.emplace_back(w, 0);
        else if(on_stack[w])
          low[v] = std::min(low[v], index[w]);
        continue;
      }
      if(low[v] == index[v])
      {
        for(;;)
        {
          const std::size_t w = stack.back();
          stack.pop_back();
          on_stack[w] = 0;
          comp[w] = ncomp;
          if(w == v)
            break;
        }
        ++ncomp;
      }
      call.pop_back();
      if(!call.empty())
        low[call.back().first] = std::min(low[call.back().first], low[v]);
    }
  }
  std::vector<std::size_t> size(ncomp, 0);
  for(std::size_t v = 0; v < number_of_groups; ++v)
    ++size[comp[v]];
  std::vector<std::size_t> cyclic;
  for(std::size_t k = 0; k < orders.size(); ++k)
    if(orders[k].hi == orders[k].lo || (comp[orders[k].hi] == comp[orders[k].lo] && size[comp[orders[k].hi]] > 1))
      cyclic.push_back(k);
  return cyclic;
}

// the offsets z closest to z0 (weighted least squares, weights w > 0) with z[hi] - z[lo] >= gap
// for every order (its own gap) (Hildreth's method: cyclic projections on the constraints with dual variables,
// which converges to the exact projection when the orders have no cycle). Returns the largest
// violation left (<= tol when converged).
inline double project_plane_offsets(std::vector<double>& z, const std::vector<double>& w, const std::vector<Plane_order>& orders,
                                    double tol, std::size_t max_sweeps = 20000)
{
  std::vector<double> lambda(orders.size(), 0.);
  double worst = 0.;
  for(std::size_t sweep = 0; sweep < max_sweeps; ++sweep)
  {
    worst = 0.;
    double moved = 0.;
    for(std::size_t k = 0; k < orders.size(); ++k)
    {
      const Plane_order& o = orders[k];
      if(o.hi == o.lo)
        continue;
      const double r = o.gap - (z[o.hi] - z[o.lo]);
      worst = std::max(worst, r);
      const double step = std::max(-lambda[k], r / (1. / w[o.hi] + 1. / w[o.lo]));
      lambda[k] += step;
      z[o.hi] += step / w[o.hi];
      z[o.lo] -= step / w[o.lo];
      moved = std::max(moved, std::abs(step) * (1. / w[o.hi] + 1. / w[o.lo]));
    }
    if(worst <= tol && moved <= tol)
      break;
  }
  return worst;
}

// the loop of largest corner-polygon area on `points` among the loops of a chart of label l: its
// outer loop (the others are holes)
inline std::size_t outer_loop(const std::vector<Chart_loop>& loops, std::size_t l, const std::vector<Vec3>& points)
{
  std::size_t outer = 0;
  for(std::size_t i = 1; i < loops.size(); ++i)
    if(std::abs(corner_polygon_area2(loops[i], l, points)) > std::abs(corner_polygon_area2(loops[outer], l, points)))
      outer = i;
  return outer;
}

// the lowest and highest plane groups of axis a met by the vertices of `loop`, ordered by the mean
// coordinate on `points` of the loop's vertices on each group, as (mean, group); false when the
// loop meets no group of axis a
inline bool loop_extreme_groups(const Chart_loop& loop, const Axis_variables& av, int a, const std::vector<Vec3>& points,
                                std::pair<double, std::size_t>& lo, std::pair<double, std::size_t>& hi)
{
  std::map<std::size_t, std::pair<double, std::size_t> > mean;
  for(std::size_t v : loop.vertices)
    if(av.var[v] < av.number_of_groups)
    {
      std::pair<double, std::size_t>& m = mean[av.var[v]];
      m.first += points[v][std::size_t(a)];
      ++m.second;
    }
  if(mean.empty())
    return false;
  lo = std::make_pair(std::numeric_limits<double>::max(), std::size_t(0));
  hi = std::make_pair(-std::numeric_limits<double>::max(), std::size_t(0));
  for(const auto& g : mean)
  {
    const double z = g.second.first / double(g.second.second);
    if(z < lo.first)
      lo = std::make_pair(z, g.first);
    if(z > hi.first)
      hi = std::make_pair(z, g.first);
  }
  return true;
}

// a chart with a hole that meets the lowest or the highest plane of its outer loop along an
// in-plane axis (the planes ordered as on the input): a hole lies strictly inside its outer loop in
// a PolyCube face, so no chart planes realize such a chart. It happens when a wall of the hole and
// a side of the outer loop are charts of one axis that touch, directly or through other charts of
// that axis, and so share a plane.
struct Touching_hole
{
  std::size_t chart = 0;
  int axis = 0;           // the in-plane axis
  std::size_t group = 0;  // the plane group of that axis shared by the hole and the outer loop's extreme
};

// the charts with a touching hole (one entry per chart, the first axis and group found), measured
// on `points`
inline std::vector<Touching_hole> holes_on_outer_planes(const Chart_loops& cl, const Chart_decomposition& cd,
                                                        const std::array<Axis_variables, 3>& avs,
                                                        const std::vector<Vec3>& points)
{
  std::vector<Touching_hole> found;
  for(std::size_t c = 0; c < cl.loops.size(); ++c)
  {
    const std::vector<Chart_loop>& loops = cl.loops[c];
    if(loops.size() < 2)
      continue;
    const std::size_t outer = outer_loop(loops, cd.chart_label[c], points);
    bool touching = false;
    for(int a = 0; a < 3 && !touching; ++a)
    {
      const Axis_variables& av = avs[std::size_t(a)];
      std::pair<double, std::size_t> lo, hi;
      if(a == int(label_axis(cd.chart_label[c])) || !loop_extreme_groups(loops[outer], av, a, points, lo, hi))
        continue;
      for(std::size_t h = 0; h < loops.size() && !touching; ++h)
        if(h != outer)
          for(std::size_t v : loops[h].vertices)
            if(av.var[v] == lo.second || av.var[v] == hi.second)
            {
              found.push_back(Touching_hole{c, a, av.var[v]});
              touching = true;
              break;
            }
    }
  }
  return found;
}

// the vertices where two or more charts of plane group g of axis a meet: where the group could be
// separated into planes of its own
inline std::vector<std::size_t> plane_group_junctions(const Chart_decomposition& cd, const Axis_variables& av, std::size_t g,
                                                      std::size_t number_of_points)
{
  std::vector<std::size_t> charts_at(number_of_points, 0), junctions;
  for(std::size_t c = 0; c < cd.chart_label.size(); ++c)
    if(av.chart_group[c] == g)
      for(std::size_t v : cd.chart_vertices[c])
        if(++charts_at[v] == 2)
          junctions.push_back(v);
  std::sort(junctions.begin(), junctions.end());
  return junctions;
}

// Two sides of one chart whose neighbours are charts of one plane group (of the same axis b) lie on
// one line of the chart's PolyCube face: the line where the chart's plane meets that plane. Where
// their runs along the third axis overlap, the face touches itself along a segment, so no chart
// planes realize it: the two neighbours must lie on two planes, at two heights. It happens when a
// chart wraps around another (a ramp, a spiral) that borders it twice at different heights. On
// `points` (the input), a pair counts when the overlap covers at least `min_fraction` of the
// shorter run: a slight overlap, the deformation removes. Returns the pairs (indices in `sides`,
// first < second).
inline std::vector<std::pair<std::size_t, std::size_t> >
coplanar_overlapping_sides(const std::vector<Chart_side>& sides, const Chart_decomposition& cd,
                           const std::array<Axis_variables, 3>& avs, const std::vector<Vec3>& points,
                           double min_fraction = 0.75)
{
  // the sides of each chart, by the axis and plane group of their neighbour
  std::map<std::tuple<std::size_t, int, std::size_t>, std::vector<std::size_t> > on_plane;
  for(std::size_t s = 0; s < sides.size(); ++s)
  {
    const Chart_side& sd = sides[s];
    if(sd.axis < 0)
      continue;
    const int b = int(label_axis(cd.chart_label[sd.neighbor]));
    on_plane[std::make_tuple(sd.chart, b, avs[std::size_t(b)].chart_group[sd.neighbor])].push_back(s);
  }
  std::vector<std::pair<std::size_t, std::size_t> > pairs;
  for(const auto& e : on_plane)
  {
    const std::vector<std::size_t>& ss = e.second;
    for(std::size_t i = 0; i < ss.size(); ++i)
      for(std::size_t j = i + 1; j < ss.size(); ++j)
      {
        const Chart_side &p = sides[ss[i]], &q = sides[ss[j]];
        const std::size_t r = std::size_t(p.axis);
        const double p0 = std::min(points[p.first][r], points[p.last][r]), p1 = std::max(points[p.first][r], points[p.last][r]);
        const double q0 = std::min(points[q.first][r], points[q.last][r]), q1 = std::max(points[q.first][r], points[q.last][r]);
        const double shorter = std::min(p1 - p0, q1 - q0);
        if(shorter > 0. && std::min(p1, q1) - std::max(p0, q0) >= min_fraction * shorter)
          pairs.emplace_back(std::min(ss[i], ss[j]), std::max(ss[i], ss[j]));
      }
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

// What makes a labeling unrealizable as a PolyCube, measured on the geometry `points` (the input):
// the sides whose plane order lies on a cycle of orders, the charts whose loops do not turn
// as a polygon's (one loop +4 quarter turns, each other one -4, after correct_side_directions()),
// the charts with a handle, the charts with a hole on a plane of their outer loop's extremes, and
// the pairs of sides of a chart that overlap on one plane (coplanar_overlapping_sides()).
struct Unrealizable_labeling
{
  std::vector<Chart_side> sides;          // all sides, directions corrected
  std::vector<std::size_t> cyclic_sides;  // indices in `sides`
  std::vector<std::size_t> bad_charts;    // charts whose loops miscount
  std::vector<Chart_handle> handles;      // charts of genus > 0 (chart_handles.h)
  std::vector<Touching_hole> touching_holes; // charts with a hole on an extreme plane of their outer loop
  std::vector<std::size_t> touching_hole_sides;     // their sides (indices in `sides`) along the shared plane group, on the hole and on the outer loop
  std::vector<std::size_t> touching_hole_junctions; // where the charts of their shared plane groups meet (plane_group_junctions())
  std::vector<std::pair<std::size_t, std::size_t> > overlapping_sides; // pairs of sides of a chart overlapping on one plane (indices in `sides`)
  std::vector<std::size_t> chart_faces;   // per chart, its number of faces
  std::vector<std::size_t> face_chart;    // per face, its chart (the charts of `sides`)
  std::size_t size() const
  {
    return cyclic_sides.size() + bad_charts.size() + handles.size() + touching_holes.size() + overlapping_sides.size();
  }
  // how far from realizable: a chart that does not turn as a polygon, has a handle or a touching
  // hole weighs four sides; a pair of overlapping sides two (it is met again from the neighbour,
  // which wraps around the chart in the same way)
  std::size_t score() const
  {
    return cyclic_sides.size() + 4 * (bad_charts.size() + handles.size() + touching_holes.size()) +
           2 * overlapping_sides.size();
  }
  // the sides of the overlapping pairs, sorted, unique
  std::vector<std::size_t> overlapping_side_indices() const
  {
    std::vector<std::size_t> s;
    for(const auto& p : overlapping_sides)
    {
      s.push_back(p.first);
      s.push_back(p.second);
    }
    std::sort(s.begin(), s.end());
    s.erase(std::unique(s.begin(), s.end()), s.end());
    return s;
  }
  // the charts whose sides are all suspect (they miscount or have a touching hole)
  std::vector<std::size_t> charts_to_rework() const
  {
    std::vector<std::size_t> c = bad_charts;
    for(const Touching_hole& t : touching_holes)
      c.push_back(t.chart);
    std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end()), c.end());
    return c;
  }
};

// The overlapping sides are measured only `with_overlapping_sides`: the hill-climbing search and
// the chart splits after it use them, the relabelings of the exact stage do not (counted there, they
// took other paths and made fertility's PolyCube unclean).
inline Unrealizable_labeling unrealizable_labeling(const std::vector<Tri>& tris, const std::vector<Vec3>& points,
                                                   const std::vector<std::size_t>& labels,
                                                   const Triangle_adjacency* adjacency = nullptr,
                                                   bool with_overlapping_sides = false)
{
  Unrealizable_labeling u;
  const Chart_decomposition cd = compute_charts(tris, labels, adjacency);
  const Chart_loops cl = chart_loops(cd, tris, points.size(), adjacency);
  u.sides = chart_sides(cl, cd, tris, points, adjacency);
  correct_side_directions(cl, cd, u.sides);
  const std::array<Axis_variables, 3> avs = all_axis_variables(cd, tris, points.size());
  const std::array<std::vector<Plane_order>, 3> orders = plane_orders(u.sides, avs);
  for(int a = 0; a < 3; ++a)
    for(std::size_t k : cyclic_plane_orders(orders[std::size_t(a)], avs[std::size_t(a)].number_of_groups))
      u.cyclic_sides.push_back(orders[std::size_t(a)][k].side);
  std::sort(u.cyclic_sides.begin(), u.cyclic_sides.end());
  u.cyclic_sides.erase(std::unique(u.cyclic_sides.begin(), u.cyclic_sides.end()), u.cyclic_sides.end());
  std::size_t first = 0;
  for(std::size_t c = 0; c < cl.loops.size(); ++c)
  {
    int total = 0;
    for(const Chart_loop& loop : cl.loops[c])
    {
      const std::size_t k = loop.corners.size();
      if(first + k > u.sides.size())
        break;
      total += loop_quarter_turns(u.sides, first, k, cd.chart_label[c]);
      first += k;
    }
    if(total != 4 - 4 * int(cl.loops[c].size()) + 4)
      u.bad_charts.push_back(c);
  }
  u.touching_holes = holes_on_outer_planes(cl, cd, avs, points);
  for(const Touching_hole& t : u.touching_holes)
  {
    for(std::size_t s = 0; s < u.sides.size(); ++s)
      if(u.sides[s].chart == t.chart && avs[std::size_t(t.axis)].chart_group[u.sides[s].neighbor] == t.group)
        u.touching_hole_sides.push_back(s);
    const std::vector<std::size_t> j = plane_group_junctions(cd, avs[std::size_t(t.axis)], t.group, points.size());
    u.touching_hole_junctions.insert(u.touching_hole_junctions.end(), j.begin(), j.end());
  }
  std::sort(u.touching_hole_junctions.begin(), u.touching_hole_junctions.end());
  u.touching_hole_junctions.erase(std::unique(u.touching_hole_junctions.begin(), u.touching_hole_junctions.end()),
                                  u.touching_hole_junctions.end());
  if(with_overlapping_sides)
    u.overlapping_sides = coplanar_overlapping_sides(u.sides, cd, avs, points);
  if(adjacency)
    u.handles = chart_handles(tris, cd, points, *adjacency);
  else
    u.handles = chart_handles(tris, cd, points, Triangle_adjacency(tris));
  u.chart_faces.assign(cd.chart_label.size(), 0);
  for(std::size_t c : cd.face_chart)
    ++u.chart_faces[c];
  u.face_chart = cd.face_chart;
  return u;
}

} // namespace internal
} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_INTERNAL_POLYCUBE_PLANE_ORDER_H
