// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// The boundary loops of the charts of a labeling and the PolyCube faces they define (§4 of the
// paper): once hard planarity has placed the chart planes, each corner (a vertex where three or
// more charts meet) is the intersection of the planes of its charts, each chart boundary is the
// segment between its two end corners, and each chart is the planar polygon bounded by its loops.
// The functions here extract the loops, test whether the polygons are simple and positively
// oriented, and place the boundary vertices on their segments by arc length.

#ifndef CGAL_POLYCUBE_INTERNAL_POLYCUBE_CHART_POLYGONS_H
#define CGAL_POLYCUBE_INTERNAL_POLYCUBE_CHART_POLYGONS_H

#include <CGAL/Polycube/label.h>
#include <CGAL/Polycube/internal/deformation_tet_mesh.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

namespace CGAL {
namespace Polycube {
namespace internal {

// one closed boundary loop of a chart, traversed with the chart on the left (the direction of the
// chart's triangles, counterclockwise around the outward normal)
struct Chart_loop
{
  std::vector<std::size_t> vertices; // surface vertices in order (the loop closes back to the first)
  std::vector<std::size_t> corners;  // positions in `vertices` of the corners, increasing
};

struct Chart_loops
{
  std::vector<std::vector<Chart_loop> > loops; // per chart
  std::vector<std::size_t> charts_at;          // per surface vertex: the number of charts it belongs to
};

// the in-plane coordinates (i, j) of a chart of label l, ordered so that a chart seen from
// outside along its label is counterclockwise (as in the untangler)
inline std::pair<int, int> in_plane_axes(std::size_t l)
{
  const int a = int(label_axis(l));
  int i = (a + 1) % 3, j = (a + 2) % 3;
  if(label_sign(l) < 0)
    std::swap(i, j);
  return std::make_pair(i, j);
}

inline Chart_loops chart_loops(const Chart_decomposition& cd, const std::vector<Tri>& tris, std::size_t number_of_vertices,
                               const Triangle_adjacency* adjacency = nullptr)
{
  Chart_loops cl;
  const std::size_t nc = cd.chart_label.size();
  cl.loops.assign(nc, {});
  cl.charts_at.assign(number_of_vertices, 0);
  for(const auto& cv : cd.chart_vertices)
    for(std::size_t v : cv)
      ++cl.charts_at[v];
  const Triangle_adjacency own = adjacency ? Triangle_adjacency() : Triangle_adjacency(tris);
  const Triangle_adjacency& adj = adjacency ? *adjacency : own;
  // per chart, the boundary half-edges u -> v (chart on the left), by source vertex
  std::vector<std::vector<std::pair<std::size_t, std::size_t> > > half_edges(nc);
  for(std::size_t f = 0; f < tris.size(); ++f)
    for(std::size_t k = 0; k < 3; ++k)
    {
      const std::size_t u = tris[f][k], v = tris[f][(k + 1) % 3], g = adj.twin[f][k];
      if(g != std::size_t(-1) && cd.face_chart[g] != cd.face_chart[f])
        half_edges[cd.face_chart[f]].emplace_back(u, v);
    }
  for(std::size_t c = 0; c < nc; ++c)
  {
    std::vector<std::pair<std::size_t, std::size_t> >& he = half_edges[c];
    std::sort(he.begin(), he.end());
    std::vector<char> used(he.size(), 0);
    for(std::size_t s = 0; s < he.size(); ++s)
    {
      if(used[s])
        continue;
      Chart_loop loop;
      std::size_t k = s;
      while(!used[k])
      {
        used[k] = 1;
        loop.vertices.push_back(he[k].first);
        // the next half-edge leaves the target; at a vertex where the chart touches itself, take
        // the first unused one
        const std::size_t v = he[k].second;
        auto it = std::lower_bound(he.begin(), he.end(), std::make_pair(v, std::size_t(0)));
        std::size_t next = he.size();
        for(; it != he.end() && it->first == v; ++it)
          if(!used[std::size_t(it - he.begin())])
          {
            next = std::size_t(it - he.begin());
            break;
          }
        if(next == he.size())
          break;
        k = next;
      }
      for(std::size_t i = 0; i < loop.vertices.size(); ++i)
        if(cl.charts_at[loop.vertices[i]] >= 3)
          loop.corners.push_back(i);
      cl.loops[c].push_back(loop);
    }
  }
  return cl;
}

// twice the signed area of the polygon through the corners of `loop`, in the in-plane
// coordinates of label l (positive for a counterclockwise outer loop)
inline double corner_polygon_area2(const Chart_loop& loop, std::size_t l, const std::vector<Vec3>& p)
{
  const std::pair<int, int> ij = in_plane_axes(l);
  double a = 0.;
  const std::size_t k = loop.corners.size();
  for(std::size_t s = 0; s < k; ++s)
  {
    const Vec3& x = p[loop.vertices[loop.corners[s]]];
    const Vec3& y = p[loop.vertices[loop.corners[(s + 1) % k]]];
    a += x[ij.first] * y[ij.second] - x[ij.second] * y[ij.first];
  }
  return a;
}

// whether q lies inside the polygon through the corners of `loop`, in the in-plane coordinates of
// label l (crossing parity of a ray along the first in-plane axis; q on no side)
inline bool corner_polygon_contains(const Chart_loop& loop, std::size_t l, const std::vector<Vec3>& p, const Vec3& q)
{
  const std::pair<int, int> ij = in_plane_axes(l);
  const double qx = q[ij.first], qy = q[ij.second];
  bool inside = false;
  const std::size_t k = loop.corners.size();
  for(std::size_t s = 0; s < k; ++s)
  {
    const Vec3& x = p[loop.vertices[loop.corners[s]]];
    const Vec3& y = p[loop.vertices[loop.corners[(s + 1) % k]]];
    const double xx = x[ij.first], xy = x[ij.second], yx = y[ij.first], yy = y[ij.second];
    if((xy > qy) != (yy > qy) && qx < xx + (qy - xy) * (yx - xx) / (yy - xy))
      inside = !inside;
  }
  return inside;
}

// What makes the PolyCube face of a chart (the polygons of its loops through their corners) not a
// valid polygon; the first that applies, in this order.
enum class Chart_polygon_status
{
  VALID,
  NO_LOOP,           // the chart has no boundary (it is a whole closed component)
  TOO_FEW_CORNERS,   // a loop with fewer than four corners
  WRONG_ORIENTATION, // the outer loop (largest area) not counterclockwise, or a hole not clockwise
  ZERO_LENGTH_SIDE,  // two consecutive corners at the same point
  SIDES_CROSS,       // two sides cross or overlap (also: consecutive sides folding back)
  HOLE_OUTSIDE       // a hole not inside the outer loop, or inside another hole
};

// a short name of the status (report.json of polycut)
inline const char* chart_polygon_status_name(Chart_polygon_status s)
{
  static const char* names[] = {"valid", "no_boundary", "too_few_corners", "wrong_orientation", "zero_length_side", "sides_cross",
                                "hole_outside"};
  return names[static_cast<int>(s)];
}

// whether the polygons of the loops of one chart (through their corners) are simple, do not
// cross each other and have no zero-length side (VALID, ZERO_LENGTH_SIDE or SIDES_CROSS); `tol`
// is the length below which a side counts as zero
inline Chart_polygon_status corner_polygons_status(const std::vector<Chart_loop>& loops, std::size_t l, const std::vector<Vec3>& p,
                                                   double tol)
{
  typedef std::array<double, 2> P2;
  const std::pair<int, int> ij = in_plane_axes(l);
  std::vector<std::pair<P2, P2> > sides;
  std::vector<std::pair<std::size_t, std::size_t> > id; // (loop, side)
  for(std::size_t li = 0; li < loops.size(); ++li)
  {
    const Chart_loop& loop = loops[li];
    const std::size_t k = loop.corners.size();
    for(std::size_t s = 0; s < k; ++s)
    {
      const Vec3& x = p[loop.vertices[loop.corners[s]]];
      const Vec3& y = p[loop.vertices[loop.corners[(s + 1) % k]]];
      const P2 a{{x[ij.first], x[ij.second]}}, b{{y[ij.first], y[ij.second]}};
      if(std::hypot(b[0] - a[0], b[1] - a[1]) <= tol)
        return Chart_polygon_status::ZERO_LENGTH_SIDE;
      sides.emplace_back(a, b);
      id.emplace_back(li, s);
    }
  }
  auto orient = [](const P2& a, const P2& b, const P2& c) {
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
  };
  auto on_segment = [&](const P2& a, const P2& b, const P2& c) { // c on [a, b], collinear assumed
    return std::min(a[0], b[0]) - tol <= c[0] && c[0] <= std::max(a[0], b[0]) + tol && std::min(a[1], b[1]) - tol <= c[1] &&
           c[1] <= std::max(a[1], b[1]) + tol;
  };
  for(std::size_t s = 0; s < sides.size(); ++s)
    for(std::size_t t = s + 1; t < sides.size(); ++t)
    {
      const bool same_loop = id[s].first == id[t].first;
      const std::size_t k = loops[id[s].first].corners.size();
      const bool consecutive = same_loop && (id[t].second == id[s].second + 1 || (id[s].second == 0 && id[t].second == k - 1));
      const P2 &a = sides[s].first, &b = sides[s].second, &c = sides[t].first, &d = sides[t].second;
      const double o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
      const double scale = tol * (std::hypot(b[0] - a[0], b[1] - a[1]) + std::hypot(d[0] - c[0], d[1] - c[1]));
      auto zero = [scale](double o) { return std::abs(o) <= scale; };
      if(consecutive)
      {
        // sharing one end: they may only overlap if collinear and folding back
        const P2& shared_other_s = (id[t].second == id[s].second + 1) ? a : b;
        const P2& shared_other_t = (id[t].second == id[s].second + 1) ? d : c;
        const P2& shared = (id[t].second == id[s].second + 1) ? b : a;
        if(zero(orient(shared_other_s, shared, shared_other_t)))
        {
          const double dx1 = shared[0] - shared_other_s[0], dy1 = shared[1] - shared_other_s[1];
          const double dx2 = shared_other_t[0] - shared[0], dy2 = shared_other_t[1] - shared[1];
          if(dx1 * dx2 + dy1 * dy2 < 0.)
            return Chart_polygon_status::SIDES_CROSS;
        }
        if(k == 2)
          return Chart_polygon_status::SIDES_CROSS; // a two-sided polygon has no area
        continue;
      }
      if(((o1 > 0. && o2 < 0.) || (o1 < 0. && o2 > 0.)) && ((o3 > 0. && o4 < 0.) || (o3 < 0. && o4 > 0.)) && !zero(o1) &&
         !zero(o2) && !zero(o3) && !zero(o4))
        return Chart_polygon_status::SIDES_CROSS;
      if((zero(o1) && on_segment(a, b, c)) || (zero(o2) && on_segment(a, b, d)) || (zero(o3) && on_segment(c, d, a)) ||
         (zero(o4) && on_segment(c, d, b)))
        return Chart_polygon_status::SIDES_CROSS;
    }
  return Chart_polygon_status::VALID;
}

inline bool corner_polygons_are_simple(const std::vector<Chart_loop>& loops, std::size_t l, const std::vector<Vec3>& p,
                                       double tol)
{
  return corner_polygons_status(loops, l, p, tol) == Chart_polygon_status::VALID;
}

// the status of the PolyCube face of chart c: valid when its loops through the corners are simple,
// the outer one (largest area) counterclockwise, the others (holes) clockwise, inside the outer one
// and not inside each other
inline Chart_polygon_status chart_polygon_status(const Chart_loops& cl, const Chart_decomposition& cd, std::size_t c,
                                                 const std::vector<Vec3>& p, double tol)
{
  const std::vector<Chart_loop>& loops = cl.loops[c];
  if(loops.empty())
    return Chart_polygon_status::NO_LOOP;
  for(const Chart_loop& loop : loops)
    if(loop.corners.size() < 4)
      return Chart_polygon_status::TOO_FEW_CORNERS; // a PolyCube face has at least four corners on each loop
  std::size_t outer = 0;
  std::vector<double> area(loops.size());
  for(std::size_t i = 0; i < loops.size(); ++i)
  {
    area[i] = corner_polygon_area2(loops[i], cd.chart_label[c], p);
    if(std::abs(area[i]) > std::abs(area[outer]))
      outer = i;
  }
  for(std::size_t i = 0; i < loops.size(); ++i)
    if(i == outer ? !(area[i] > 0.) : !(area[i] < 0.))
      return Chart_polygon_status::WRONG_ORIENTATION;
  const Chart_polygon_status s = corner_polygons_status(loops, cd.chart_label[c], p, tol);
  if(s != Chart_polygon_status::VALID)
    return s;
  // the loops neither cross nor touch: one corner of each hole tells where the hole lies
  for(std::size_t i = 0; i < loops.size(); ++i)
  {
    if(i == outer)
      continue;
    const Vec3& q = p[loops[i].vertices[loops[i].corners[0]]];
    for(std::size_t j = 0; j < loops.size(); ++j)
      if(j != i && corner_polygon_contains(loops[j], cd.chart_label[c], p, q) != (j == outer))
        return Chart_polygon_status::HOLE_OUTSIDE;
  }
  return Chart_polygon_status::VALID;
}

// whether the PolyCube face of chart c is a valid polygon (chart_polygon_status())
inline bool chart_polygon_is_valid(const Chart_loops& cl, const Chart_decomposition& cd, std::size_t c,
                                   const std::vector<Vec3>& p, double tol)
{
  return chart_polygon_status(cl, cd, c, p, tol) == Chart_polygon_status::VALID;
}

// the charts whose PolyCube face, through the corners at their positions in p, is not a valid
// polygon (see chart_polygon_is_valid)
inline std::vector<std::size_t> invalid_chart_polygons(const Chart_decomposition& cd, const std::vector<Tri>& tris,
                                                       const std::vector<Vec3>& p, std::size_t number_of_surface_points,
                                                       double tol)
{
  const Chart_loops cl = chart_loops(cd, tris, number_of_surface_points);
  std::vector<std::size_t> invalid;
  for(std::size_t c = 0; c < cd.chart_label.size(); ++c)
    if(!chart_polygon_is_valid(cl, cd, c, p, tol))
      invalid.push_back(c);
  return invalid;
}

// whether the PolyCube face of some chart, through the corners at their positions in p, has a hole
// outside its outer loop or inside another hole (Chart_polygon_status::HOLE_OUTSIDE)
inline bool has_hole_outside(const Chart_decomposition& cd, const std::vector<Tri>& tris, const std::vector<Vec3>& p,
                             std::size_t number_of_surface_points, double tol)
{
  const Chart_loops cl = chart_loops(cd, tris, number_of_surface_points);
  for(std::size_t c = 0; c < cd.chart_label.size(); ++c)
    if(cl.loops[c].size() > 1 && chart_polygon_status(cl, cd, c, p, tol) == Chart_polygon_status::HOLE_OUTSIDE)
      return true;
  return false;
}

// places the vertices of side s of `loop` (between its corners s and s + 1) on the segment between
// the positions of its corners in p, by arc length of the side measured in `ref`; the corners keep
// their positions. Returns the number of vertices placed.
inline std::size_t place_side_by_arc_length(const Chart_loop& loop, std::size_t s, const std::vector<Vec3>& ref,
                                            std::vector<Vec3>& p)
{
  const std::size_t k = loop.corners.size(), n = loop.vertices.size();
  const std::size_t b = loop.corners[s], e = s + 1 < k ? loop.corners[s + 1] : loop.corners[0] + n;
  double total = 0.;
  for(std::size_t i = b; i < e; ++i)
    total += norm3(sub3(ref[loop.vertices[(i + 1) % n]], ref[loop.vertices[i % n]]));
  const Vec3 A = p[loop.vertices[b]], B = p[loop.vertices[e % n]];
  double run = 0.;
  for(std::size_t i = b + 1; i < e; ++i)
  {
    run += norm3(sub3(ref[loop.vertices[i % n]], ref[loop.vertices[(i - 1) % n]]));
    const double t = total > 0. ? run / total : double(i - b) / double(e - b);
    Vec3& x = p[loop.vertices[i % n]];
    for(int a = 0; a < 3; ++a)
      x[a] = A[a] + t * (B[a] - A[a]);
  }
  return e - b - 1;
}

// places the vertices of every side of `loop` by arc length (place_side_by_arc_length()). A loop
// without corners is left as it is. Returns the number of vertices placed.
inline std::size_t place_loop_by_arc_length(const Chart_loop& loop, const std::vector<Vec3>& ref, std::vector<Vec3>& p)
{
  std::size_t placed = 0;
  for(std::size_t s = 0; s < loop.corners.size(); ++s)
    placed += place_side_by_arc_length(loop, s, ref, p);
  return placed;
}

} // namespace internal
} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_INTERNAL_POLYCUBE_CHART_POLYGONS_H
