// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// A chart side whose two end corners lie on the same plane group of the axis it runs along (an
// order hi == lo of polycube_plane_order.h) asks a plane to lie strictly above itself: the typical
// case is a step wall whose top and bottom border the same chart (a top that climbs from the
// lower level to the upper one somewhere else, along a slope). No choice of planes realizes it,
// and no perturbation at the side's corners helps: the chart of that group has to be split, so
// that the two corners lie on two charts (two planes), by a strip of another label across it.
//
// The same holds for a cycle of plane orders: where two orders of the cycle meet on a group, the
// corner of the one going to it and that of the one leaving it must lie on two planes
// (group_separations()), and for two sides of a chart that overlap on one plane of a neighbour
// they share (overlap_separations()).
//
// self_order_splits() proposes such strips: in the chart of the group that has both corners on one
// of its boundary loops, for each label of another axis, the cheapest path of faces (Dijkstra over
// the faces sharing an edge) from one arc of the loop between the corners to the other, away from
// the two corners. A face costs its size, exponentially less where its normal leans toward the
// label (the strip goes where the chart is tilted, along its slopes); a step back along the third
// axis, along which the strip's sides run and must be monotone, costs more (each way is tried).
// The path, widened by one or two rings of faces, gets the label. The caller decides, on the
// labeling that results, whether to keep it (split_unrealizable_charts()).
//
// (A chart with a handle cannot be cut that way: a strip across a non-separating arc has the chart
// on both sides and only the charts at its two ends besides, fewer than four neighbours.)
//
// A chart with a handle is cut at a level instead (level_splits()): the faces that a plane of the
// chart's own axis crosses become walls between the chart's faces below it and those above it,
// which become charts at two heights, as the PolyCube of a slope has a step. The level curves of a
// handle's faces cut it (a handle cycle climbs and comes down), and the walls border a chart of
// each height, not one chart on both sides.

#ifndef CGAL_POLYCUBE_INTERNAL_CHART_SPLIT_H
#define CGAL_POLYCUBE_INTERNAL_CHART_SPLIT_H

#include <CGAL/Polycube/label.h>
#include <CGAL/Polycube/turning_points.h>
#include <CGAL/Polycube/internal/chart_handles.h>
#include <CGAL/Polycube/internal/collapsed_triangles.h>
#include <CGAL/Polycube/internal/polycube_chart_polygons.h>
#include <CGAL/Polycube/internal/polycube_plane_order.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <queue>
#include <utility>
#include <vector>

namespace CGAL {
namespace Polycube {
namespace internal {

// the points of the vertices of `seg`, a segmentation of the mesh
template <class Seg>
std::vector<Vec3> segmentation_points(const Seg& seg)
{
  std::vector<Vec3> points(seg.number_of_vertices());
  for(std::size_t v = 0; v < points.size(); ++v)
    points[v] = seg.point(v);
  return points;
}

// a strip of faces across a chart, to be relabeled
struct Chart_split
{
  std::size_t chart = 0;            // the chart split (in the charts of the labeling)
  std::size_t side = 0;             // the side (in chart_sides()) whose order it answers
  std::size_t label = 0;            // the strip's label (of another axis than the chart's)
  std::vector<std::size_t> faces;   // the strip, increasing
  std::vector<std::size_t> face_labels; // per face of `faces`, its label; empty: all get `label`
  double cost = 0.;                 // the cost of its path
  // the label that face faces[i] gets
  std::size_t label_of(std::size_t i) const { return face_labels.empty() ? label : face_labels[i]; }
};

// what the strips are computed from: the charts of a labeling and the geometry of its faces
struct Chart_split_context
{
  Chart_split_context(const std::vector<Tri>& t, const std::vector<Vec3>& p, const std::vector<std::size_t>& labels)
    : tris(t), points(p), cd(compute_charts(t, labels)), cl(chart_loops(cd, t, p.size())), adjacency(t),
      vertex_faces(p.size()), normal(t.size()), size(t.size(), 0.), centroid(t.size())
  {
    for(std::size_t f = 0; f < t.size(); ++f)
    {
      for(std::size_t v : t[f])
        vertex_faces[v].push_back(f);
      const Vec3 n = cross3(sub3(p[t[f][1]], p[t[f][0]]), sub3(p[t[f][2]], p[t[f][0]]));
      const double l = norm3(n);
      normal[f] = l > 0. ? Vec3{{n[0] / l, n[1] / l, n[2] / l}} : Vec3{{0., 0., 0.}};
      size[f] = std::sqrt(0.5 * l);
      for(int d = 0; d < 3; ++d)
        centroid[f][std::size_t(d)] = (p[t[f][0]][std::size_t(d)] + p[t[f][1]][std::size_t(d)] + p[t[f][2]][std::size_t(d)]) / 3.;
    }
  }

  const std::vector<Tri>& tris;
  const std::vector<Vec3>& points;
  Chart_decomposition cd;
  Chart_loops cl;
  Triangle_adjacency adjacency;
  std::vector<std::vector<std::size_t> > vertex_faces;
  std::vector<Vec3> normal;
  std::vector<double> size;
  std::vector<Vec3> centroid;
};

// The strips across `chart`: for each label of another axis and each way along the third axis c
// (along which the strip's sides run, and must be monotone), the cheapest path of faces of the
// chart (Dijkstra over the faces sharing an edge) from a face with `touch` bit 1 to one with bit 2,
// never through a face with bit 4. A face costs its size times exp(-tilt_weight x how much its
// normal leans toward the label); a step back along c costs ten times its length. The path, widened by 1 ..
// `max_rings` rings of faces (never with bit 4), gets the label. Appended to `out`.
inline void strip_candidates(const Chart_split_context& x, std::size_t chart, const std::vector<int>& touch,
                             double tilt_weight, unsigned int max_rings, std::vector<Chart_split>& out)
{
  const std::size_t nf = x.tris.size();
  const std::size_t a = label_axis(x.cd.chart_label[chart]);
  const double inf = std::numeric_limits<double>::infinity();
  for(std::size_t l = 0; l < NUMBER_OF_LABELS; ++l)
  {
    if(label_axis(l) == a)
      continue;
    const std::size_t c = 3 - a - label_axis(l);
    const Vec3 dir = label_direction(l);
    auto cost = [&](std::size_t f) { return x.size[f] * std::exp(-tilt_weight * std::max(0., dot3(x.normal[f], dir))); };
    for(int way : {1, -1})
    {
      std::vector<double> dist(nf, inf);
      std::vector<std::size_t> pred(nf, std::size_t(-1));
      typedef std::pair<double, std::size_t> Item;
      std::priority_queue<Item, std::vector<Item>, std::greater<Item> > queue;
      for(std::size_t f = 0; f < nf; ++f)
        if(x.cd.face_chart[f] == chart && (touch[f] & 1) && !(touch[f] & 4))
        {
          dist[f] = cost(f);
          queue.emplace(dist[f], f);
        }
      std::size_t end = std::size_t(-1);
      while(!queue.empty())
      {
        const Item it = queue.top();
        queue.pop();
        const std::size_t f = it.second;
        if(it.first > dist[f])
          continue;
        if(touch[f] & 2)
        {
          end = f;
          break;
        }
        for(int k = 0; k < 3; ++k)
        {
          const std::size_t e = x.adjacency.twin[f][std::size_t(k)];
          if(e == std::size_t(-1) || x.cd.face_chart[e] != chart || (touch[e] & 4))
            continue;
          const double back = std::max(0., -double(way) * (x.centroid[e][c] - x.centroid[f][c]));
          const double d = dist[f] + cost(e) + 10. * back;
          if(d < dist[e])
          {
            dist[e] = d;
            pred[e] = f;
            queue.emplace(d, e);
          }
        }
      }
      if(end == std::size_t(-1))
        continue;
      std::vector<char> in(nf, 0);
      for(std::size_t f = end; f != std::size_t(-1); f = pred[f])
        in[f] = 1;
      for(unsigned int rings = 1; rings <= max_rings; ++rings)
      {
        std::vector<char> next = in;
        for(std::size_t f = 0; f < nf; ++f)
          if(in[f])
            for(std::size_t v : x.tris[f])
              for(std::size_t e : x.vertex_faces[v])
                if(x.cd.face_chart[e] == chart && !(touch[e] & 4))
                  next[e] = 1;
        in.swap(next);
        Chart_split split;
        split.chart = chart;
        split.label = l;
        split.cost = dist[end];
        for(std::size_t f = 0; f < nf; ++f)
          if(in[f])
            split.faces.push_back(f);
        const bool seen = std::any_of(out.begin(), out.end(), [&](const Chart_split& o) {
          return o.chart == split.chart && o.label == split.label && o.faces == split.faces;
        });
        if(!seen)
          out.push_back(split);
      }
    }
  }
}

// Labels the walls of a level split (`split.faces`, a part of `faces`, the faces of `chart`): the
// pieces of the chart left that have fewer than `min_piece` faces (sharing an edge) join the
// walls; then each wall (faces sharing an edge) gets the label of another axis than the chart's along
// which the area-weighted normals of its faces lean most, among those not opposite to the label of
// a face of another chart that it touches (shares a vertex with); with `wall_axis` < 3, only the
// labels of that axis, the one the normals lean to when both are opposite to such a label. A wall
// with no label drops the split (its faces are cleared).
inline void label_level_walls(const Chart_split_context& x, std::size_t chart, const std::vector<std::size_t>& faces,
                              Chart_split& split, std::size_t min_piece, std::size_t wall_axis = 3)
{
  const std::size_t nf = x.tris.size();
  const std::size_t a = label_axis(x.cd.chart_label[chart]);
  std::vector<char> wall(nf, 0);
  for(std::size_t f : split.faces)
    wall[f] = 1;
  auto twin = [&](std::size_t f, int k) { return x.adjacency.twin[f][std::size_t(k)]; };
  // the pieces (of the chart left, then of the walls) through edges, from `s`
  auto piece_of = [&](std::size_t s, std::vector<char>& seen) {
    std::vector<std::size_t> piece{s};
    seen[s] = 1;
    for(std::size_t i = 0; i < piece.size(); ++i)
      for(int k = 0; k < 3; ++k)
      {
        const std::size_t e = twin(piece[i], k);
        if(e != std::size_t(-1) && !seen[e] && x.cd.face_chart[e] == chart && wall[e] == wall[s])
        {
          seen[e] = 1;
          piece.push_back(e);
        }
      }
    return piece;
  };
  {
    std::vector<char> seen(nf, 0);
    std::vector<std::size_t> joining;
    for(std::size_t s : faces)
      if(!seen[s] && !wall[s])
      {
        const std::vector<std::size_t> piece = piece_of(s, seen);
        if(piece.size() < min_piece)
          joining.insert(joining.end(), piece.begin(), piece.end());
      }
    for(std::size_t f : joining)
      wall[f] = 1;
  }
  split.faces.clear();
  split.face_labels.clear();
  std::vector<std::size_t> label(nf, NUMBER_OF_LABELS);
  std::vector<char> seen(nf, 0);
  for(std::size_t s : faces)
  {
    if(seen[s] || !wall[s])
      continue;
    const std::vector<std::size_t> piece = piece_of(s, seen);
    Vec3 n{{0., 0., 0.}};
    std::array<char, NUMBER_OF_LABELS> touched{};
    for(std::size_t f : piece)
    {
      for(int d = 0; d < 3; ++d)
        n[std::size_t(d)] += x.size[f] * x.size[f] * x.normal[f][std::size_t(d)];
      for(std::size_t v : x.tris[f])
        for(std::size_t e : x.vertex_faces[v])
          if(x.cd.face_chart[e] != chart)
            touched[x.cd.chart_label[x.cd.face_chart[e]]] = 1;
    }
    std::size_t best = NUMBER_OF_LABELS;
    double best_dot = -std::numeric_limits<double>::infinity();
    for(std::size_t l = 0; l < NUMBER_OF_LABELS; ++l)
      if(label_axis(l) != a && (wall_axis > 2 || label_axis(l) == wall_axis) && !touched[opposite_label(l)] &&
         dot3(n, label_direction(l)) > best_dot)
      {
        best_dot = dot3(n, label_direction(l));
        best = l;
      }
    // a cut along `wall_axis` whose wall touches both of its labels' opposites: the one its normals
    // lean to (the labeling is then not valid, and searched from)
    if(best == NUMBER_OF_LABELS && wall_axis < 3)
      best = make_label(wall_axis, dot3(n, label_direction(make_label(wall_axis, 1))) >= 0. ? 1 : -1);
    if(best == NUMBER_OF_LABELS)
    {
      split.faces.clear();
      return;
    }
    for(std::size_t f : piece)
      label[f] = best;
  }
  for(std::size_t f : faces)
    if(wall[f])
    {
      split.faces.push_back(f);
      split.face_labels.push_back(label[f]);
    }
}

// The level splits of `chart` (of axis a): for each level t of `levels`, its wall is the chart's
// faces whose vertices lie on both sides of t (or on it), widened by 0 .. `max_rings` - 1 rings of
// chart faces, labeled by label_level_walls() (pieces of fewer than `min_piece` faces joining it).
// A wall faces from the part of the chart further along its label toward the other (the step of a
// slope), as the faces' normals lean there. Appended to `out` (not twice the same).
// With `cut_axis` < 3, another axis than a: the levels are of that axis, and the walls take its
// labels (a cut across a chart with holes, through a hole, makes pieces without holes).
inline void level_splits(const Chart_split_context& x, std::size_t chart, const std::vector<double>& levels,
                         std::vector<Chart_split>& out, unsigned int max_rings = 2, std::size_t min_piece = 10,
                         std::size_t cut_axis = 3)
{
  const std::size_t nf = x.tris.size();
  const std::size_t a = cut_axis < 3 ? cut_axis : label_axis(x.cd.chart_label[chart]);
  std::vector<std::size_t> faces;
  for(std::size_t f = 0; f < nf; ++f)
    if(x.cd.face_chart[f] == chart)
      faces.push_back(f);
  if(faces.size() < 3)
    return;
  // the faces of the chart sharing a vertex with a face of `in`, added to it
  auto widen = [&](std::vector<char>& in) {
    std::vector<char> next = in;
    for(std::size_t f : faces)
      if(in[f])
        for(std::size_t v : x.tris[f])
          for(std::size_t e : x.vertex_faces[v])
            if(x.cd.face_chart[e] == chart)
              next[e] = 1;
    in.swap(next);
  };
  for(double t : levels)
  {
    std::vector<char> in(nf, 0);
    bool any = false;
    for(std::size_t f : faces)
    {
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for(std::size_t v : x.tris[f])
      {
        lo = std::min(lo, x.points[v][a]);
        hi = std::max(hi, x.points[v][a]);
      }
      if(lo <= t && t <= hi)
        in[f] = any = 1;
    }
    if(!any)
      continue;
    for(unsigned int rings = 0; rings < std::max(1u, max_rings); ++rings)
    {
      if(rings > 0)
        widen(in);
      Chart_split split;
      split.chart = chart;
      split.label = x.cd.chart_label[chart];
      for(std::size_t f : faces)
        if(in[f])
          split.faces.push_back(f);
      label_level_walls(x, chart, faces, split, min_piece, cut_axis);
      if(split.faces.empty())
        continue;
      split.label = split.face_labels.front();
      split.cost = 0.;
      for(std::size_t f : split.faces)
        split.cost += x.size[f];
      const bool seen = std::any_of(out.begin(), out.end(), [&](const Chart_split& o) {
        return o.faces == split.faces && o.face_labels == split.face_labels;
      });
      if(!seen)
        out.push_back(split);
    }
  }
}

// the level splits (level_splits()) of the charts of `labels` that have a handle (chart_handles.h),
// at the quantiles 0.5, 0.4, 0.6, ..., 0.2, 0.8 of the heights of the chart's face centroids and of
// its shortest handle cycle's vertices
inline std::vector<Chart_split> handle_level_splits(const std::vector<Tri>& tris, const std::vector<Vec3>& points,
                                                    const std::vector<std::size_t>& labels)
{
  std::vector<Chart_split> out;
  const Chart_split_context x(tris, points, labels);
  // the quantile q of sorted values
  auto quantile = [](const std::vector<double>& v, double q) {
    return v[std::size_t(std::lround(q * double(v.size() - 1)))];
  };
  const std::vector<double> qs = {0.5, 0.4, 0.6, 0.3, 0.7, 0.2, 0.8};
  for(const Chart_handle& h : chart_handles(tris, x.cd, points, x.adjacency))
  {
    const std::size_t a = label_axis(x.cd.chart_label[h.chart]);
    std::vector<double> chart_heights, cycle_heights;
    for(std::size_t f = 0; f < tris.size(); ++f)
      if(x.cd.face_chart[f] == h.chart)
        chart_heights.push_back(x.centroid[f][a]);
    for(std::size_t v : h.cycle)
      cycle_heights.push_back(points[v][a]);
    if(chart_heights.empty() || cycle_heights.empty())
      continue;
    std::sort(chart_heights.begin(), chart_heights.end());
    std::sort(cycle_heights.begin(), cycle_heights.end());
    std::vector<double> levels;
    for(double q : qs)
    {
      levels.push_back(quantile(chart_heights, q));
      levels.push_back(quantile(cycle_heights, q));
    }
    level_splits(x, h.chart, levels, out);
  }
  return out;
}

// two corners on one plane group that the plane orders need on two (different planes)
struct Group_separation
{
  int axis = 0;
  std::size_t group = 0;
  std::size_t first = 0, last = 0; // the corners
  std::size_t side = 0;            // a side whose order needs it
  double reach = 0.;               // faces nearer to a corner than this count as at that corner
};

// The separations the plane orders of `sides` need (measured as unrealizable_labeling() does): the
// two end corners of a side whose order has hi == lo, then, for two orders of a cycle, the first
// going to a group and the second leaving it, the corner of each on that group (at most
// `max_separations` of these). The reach is the shortest of the corners' distance and the two sides' lengths.
inline std::vector<Group_separation> group_separations(const std::vector<Chart_side>& sides,
                                                       const std::array<Axis_variables, 3>& avs,
                                                       const std::vector<Vec3>& points, std::size_t max_separations)
{
  std::vector<Group_separation> out;
  auto length = [&](const Chart_side& sd) { return norm3(sub3(points[sd.first], points[sd.last])); };
  const std::array<std::vector<Plane_order>, 3> orders = plane_orders(sides, avs);
  for(int a = 0; a < 3; ++a)
    for(const Plane_order& o : orders[std::size_t(a)])
      if(o.hi == o.lo)
        out.push_back(Group_separation{a, o.hi, sides[o.side].first, sides[o.side].last, o.side, length(sides[o.side])});
  const std::size_t self_orders = out.size();
  for(int a = 0; a < 3; ++a)
  {
    const Axis_variables& av = avs[std::size_t(a)];
    const std::vector<Plane_order>& ord = orders[std::size_t(a)];
    const std::vector<std::size_t> cyclic = cyclic_plane_orders(ord, av.number_of_groups);
    for(std::size_t i : cyclic)
      for(std::size_t j : cyclic)
      {
        const Plane_order &into = ord[i], &from = ord[j];
        if(i == j || into.hi != from.lo || into.hi == into.lo || from.hi == from.lo)
          continue;
        const Chart_side &si = sides[into.side], &sj = sides[from.side];
        const std::size_t p = av.var[si.first] == into.hi ? si.first : si.last;
        const std::size_t q = av.var[sj.first] == from.lo ? sj.first : sj.last;
        if(p == q)
          continue;
        const double reach = std::min(norm3(sub3(points[p], points[q])), std::min(length(si), length(sj)));
        out.push_back(Group_separation{a, into.hi, p, q, into.side, reach});
      }
  }
  if(out.size() > self_orders + max_separations)
    out.resize(self_orders + max_separations);
  return out;
}

// The separations that two sides of a chart overlapping on one plane need (the pairs of
// coplanar_overlapping_sides()), when the two have the same neighbour: the first corners of the two
// (the neighbour's loop runs the other way along both, so the two arcs between these corners each
// hold one side) must lie on two planes of the neighbour's axis.
inline std::vector<Group_separation> overlap_separations(const std::vector<Chart_side>& sides,
                                                         const std::vector<std::pair<std::size_t, std::size_t> >& pairs,
                                                         const std::array<Axis_variables, 3>& avs,
                                                         const std::vector<Vec3>& points)
{
  std::vector<Group_separation> out;
  auto length = [&](const Chart_side& sd) { return norm3(sub3(points[sd.first], points[sd.last])); };
  for(const auto& pq : pairs)
  {
    const Chart_side &si = sides[pq.first], &sj = sides[pq.second];
    if(si.neighbor != sj.neighbor || si.first == sj.first)
      continue;
    for(int b = 0; b < 3; ++b)
    {
      const std::size_t g = avs[std::size_t(b)].chart_group[si.neighbor];
      if(g == std::size_t(-1))
        continue;
      const double reach = std::min(norm3(sub3(points[si.first], points[sj.first])), std::min(length(si), length(sj)));
      out.push_back(Group_separation{b, g, si.first, sj.first, pq.first, reach});
    }
  }
  return out;
}

// the strips (several per separation of group_separations() and overlap_separations(), cheapest
// first) described above,
// for the labeling `labels` of the surface (`tris`, `points`)
inline std::vector<Chart_split> self_order_splits(const std::vector<Tri>& tris, const std::vector<Vec3>& points,
                                                  const std::vector<std::size_t>& labels, double tilt_weight = 30.,
                                                  unsigned int max_rings = 2, std::size_t max_separations = 16)
{
  std::vector<Chart_split> out;
  const Chart_split_context x(tris, points, labels);
  std::vector<Chart_side> sides = chart_sides(x.cl, x.cd, tris, points);
  correct_side_directions(x.cl, x.cd, sides);
  const std::array<Axis_variables, 3> avs = all_axis_variables(x.cd, tris, points.size());
  std::vector<Group_separation> separations = group_separations(sides, avs, points, max_separations);
  {
    const std::vector<Group_separation> more =
      overlap_separations(sides, coplanar_overlapping_sides(sides, x.cd, avs, points), avs, points);
    separations.insert(separations.end(), more.begin(), more.end());
  }
  for(const Group_separation& sep : separations)
  {
    const Axis_variables& av = avs[std::size_t(sep.axis)];
    const std::size_t g = sep.group;
    // the chart of the group with both corners on one loop
    std::size_t chart = x.cd.chart_label.size();
    const Chart_loop* loop = nullptr;
    for(std::size_t c = 0; c < x.cd.chart_label.size() && !loop; ++c)
    {
      if(av.chart_group[c] != g)
        continue;
      for(const Chart_loop& L : x.cl.loops[c])
        if(std::find(L.vertices.begin(), L.vertices.end(), sep.first) != L.vertices.end() &&
           std::find(L.vertices.begin(), L.vertices.end(), sep.last) != L.vertices.end())
        {
          chart = c;
          loop = &L;
          break;
        }
    }
    if(!loop)
      continue;
    // the two arcs of the loop between the corners (their vertices, the corners excluded)
    const std::size_t n = loop->vertices.size();
    const std::size_t ia = std::size_t(std::find(loop->vertices.begin(), loop->vertices.end(), sep.first) - loop->vertices.begin());
    const std::size_t ib = std::size_t(std::find(loop->vertices.begin(), loop->vertices.end(), sep.last) - loop->vertices.begin());
    std::vector<int> arc(points.size(), 0); // 1, 2: on an arc; -1: a corner
    for(std::size_t k = (ia + 1) % n; k != ib; k = (k + 1) % n)
      arc[loop->vertices[k]] = 1;
    for(std::size_t k = (ib + 1) % n; k != ia; k = (k + 1) % n)
      arc[loop->vertices[k]] = 2;
    arc[sep.first] = arc[sep.last] = -1;
    // what the faces of the chart touch; a face nearer to a corner than the reach counts as at
    // that corner (a path around a corner would only cut a sliver off it)
    const double reach2 = sep.reach * sep.reach;
    std::vector<int> touch(tris.size(), 0); // bit 1: arc 1, bit 2: arc 2, bit 4: near a corner
    for(std::size_t f = 0; f < tris.size(); ++f)
      if(x.cd.face_chart[f] == chart)
        for(std::size_t v : tris[f])
        {
          touch[f] |= arc[v] == 1 ? 1 : arc[v] == 2 ? 2 : arc[v] == -1 ? 4 : 0;
          for(std::size_t corner : {sep.first, sep.last})
          {
            const Vec3 d = sub3(points[v], points[corner]);
            if(dot3(d, d) < reach2)
              touch[f] |= 4;
          }
        }
    std::vector<Chart_split> candidates;
    strip_candidates(x, chart, touch, tilt_weight, max_rings, candidates);
    for(Chart_split& c : candidates)
      c.side = sep.side;
    std::stable_sort(candidates.begin(), candidates.end(),
                     [](const Chart_split& p, const Chart_split& q) { return p.cost < q.cost; });
    for(const Chart_split& c : candidates)
      if(std::none_of(out.begin(), out.end(), [&](const Chart_split& o) { return o.label == c.label && o.faces == c.faces; }))
        out.push_back(c);
  }
  return out;
}

// Applies the level splits of the charts with a handle (handle_level_splits()), then the strips of
// self_order_splits(), to `labels`, one at a time (in that order, cheapest strips first, at most
// `max_trials` tried in all), each kept when the labeling stays valid and all-monotone (on `seg`, a
// segmentation of the mesh, updated) and its realizability score (unrealizable_labeling() with the
// overlapping sides, on the input) drops; then looks for strips again, at most `max_rounds` times. Returns the number of
// strips kept; `score` receives the final score.
template <class Seg, class NamedParameters>
std::size_t split_unrealizable_charts(Seg& seg, std::vector<std::size_t>& labels, const NamedParameters& np,
                                      std::size_t& score, unsigned int max_rounds = 8, unsigned int max_trials = 48,
                                      unsigned int max_level_trials = 64)
{
  const std::vector<Tri> tris = segmentation_triangles(seg);
  const std::vector<Vec3> points = segmentation_points(seg);
  score = unrealizable_labeling(tris, points, labels, nullptr, true).score();
  std::size_t kept = 0;
  unsigned int trials = 0, level_trials = 0;
  for(unsigned int round = 0; round < max_rounds && score > 0 && trials < max_trials; ++round)
  {
    bool split_one = false;
    std::vector<Chart_split> splits = handle_level_splits(tris, points, labels);
    {
      const std::vector<Chart_split> strips = self_order_splits(tris, points, labels);
      splits.insert(splits.end(), strips.begin(), strips.end());
    }
    for(const Chart_split& split : splits)
    {
      const bool level = !split.face_labels.empty();
      if(level ? level_trials++ >= max_level_trials : trials++ >= max_trials)
      {
        if(level)
          continue;
        break;
      }
      std::vector<std::size_t> candidate = labels;
      for(std::size_t i = 0; i < split.faces.size(); ++i)
        candidate[split.faces[i]] = split.label_of(i);
      seg.update(candidate);
      if(!seg.is_valid())
        continue;
      Monotonicity_analysis mono;
      compute_turning_points(seg, mono, np);
      if(!mono.all_monotone())
        continue;
      const std::size_t s = unrealizable_labeling(tris, points, candidate, nullptr, true).score();
      if(s < score)
      {
        labels.swap(candidate);
        score = s;
        ++kept;
        split_one = true;
        break;
      }
    }
    if(!split_one)
      break;
  }
  seg.update(labels);
  return kept;
}

// The labelings of the level splits of the charts with a handle (handle_level_splits()) that are
// valid but not all-monotone (on `seg`, a segmentation of the mesh, restored to `labels`): starts for
// the hill-climbing search, which removes their turning points locally. At most `max_starts`, fewest
// turning points first.
template <class Seg, class NamedParameters>
std::vector<std::vector<std::size_t> > level_split_starts(Seg& seg, const std::vector<std::size_t>& labels,
                                                          const NamedParameters& np, std::size_t max_starts = 3)
{
  const std::vector<Tri> tris = segmentation_triangles(seg);
  const std::vector<Vec3> points = segmentation_points(seg);
  std::vector<std::pair<std::size_t, std::vector<std::size_t> > > starts;
  for(const Chart_split& split : handle_level_splits(tris, points, labels))
  {
    std::vector<std::size_t> candidate = labels;
    for(std::size_t i = 0; i < split.faces.size(); ++i)
      candidate[split.faces[i]] = split.label_of(i);
    seg.update(candidate);
    if(!seg.is_valid())
      continue;
    Monotonicity_analysis mono;
    compute_turning_points(seg, mono, np);
    if(mono.all_monotone())
      continue;
    starts.emplace_back(mono.turning_points.size(), std::move(candidate));
  }
  seg.update(labels);
  std::stable_sort(starts.begin(), starts.end(),
                   [](const auto& p, const auto& q) { return p.first < q.first; });
  std::vector<std::vector<std::size_t> > out;
  for(std::size_t i = 0; i < starts.size() && i < max_starts; ++i)
    out.push_back(std::move(starts[i].second));
  return out;
}

} // namespace internal
} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_INTERNAL_CHART_SPLIT_H
