// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// The last step of the exact PolyCube (§4 of the paper): "we first map each chart boundary to its
// corresponding PolyCube edge using arc-length parameterization", then the chart interiors and the
// volume are placed with the boundaries kept. Here the boundary vertices of every chart whose
// PolyCube face (the polygon through its corners) is a valid polygon are placed on the segments
// between their corners by arc length on the input, and fixed; the untangling of
// deformation_foldover_free.h then moves the chart interiors (in their planes) and the interior of
// the volume. The caller keeps the result unless it has more inverted elements.

#ifndef CGAL_POLYCUBE_INTERNAL_DEFORMATION_STRAIGHT_BOUNDARIES_H
#define CGAL_POLYCUBE_INTERNAL_DEFORMATION_STRAIGHT_BOUNDARIES_H

#include <CGAL/Polycube/internal/deformation_foldover_free.h>
#include <CGAL/Polycube/internal/deformation_hard_planarity.h>
#include <CGAL/Polycube/internal/polycube_chart_polygons.h>

#include <cstddef>
#include <ostream>
#include <vector>

namespace CGAL {
namespace Polycube {
namespace internal {

struct Straight_boundaries
{
  std::vector<Vec3> points;
  std::size_t valid_charts = 0;       // charts whose PolyCube face is a valid polygon
  std::size_t invalid_charts = 0;     // the others: their boundaries are left free
  std::size_t placed_vertices = 0;    // boundary vertices placed by arc length and fixed
  std::size_t released_vertices = 0;  // of these, freed to slide along their edge near inverted elements
  std::size_t inverted_tetrahedra = 0; // after the untangling (exact predicate)
  std::size_t inverted_triangles = 0;
  Foldover_free_statistics untangling;
};

// `h` is an exact PolyCube configuration (every chart planar) of the tetrahedral mesh, whose first
// `input.size()` points are the surface
inline Straight_boundaries straighten_boundaries_and_untangle(const Tetrahedral_mesh& tets, const Chart_decomposition& cd,
                                                              const std::vector<Tri>& tris, const std::vector<Vec3>& input,
                                                              const std::vector<std::size_t>& labels,
                                                              const std::vector<Vec3>& h, double diag,
                                                              const Foldover_free_untangler::Settings& settings)
{
  Straight_boundaries sb;
  sb.points = h;
  const Chart_loops cl = chart_loops(cd, tris, input.size());
  std::vector<char> fixed_point(h.size(), 0);
  for(std::size_t c = 0; c < cd.chart_label.size(); ++c)
  {
    if(!chart_polygon_is_valid(cl, cd, c, h, 1e-9 * diag))
    {
      ++sb.invalid_charts;
      continue;
    }
    ++sb.valid_charts;
    for(const Chart_loop& loop : cl.loops[c])
    {
      place_loop_by_arc_length(loop, input, sb.points);
      for(std::size_t v : loop.vertices)
        fixed_point[v] = 1;
    }
  }
  // a triangle whose three vertices are all on the boundaries cannot move: when it ends inverted
  // (e.g. a triangle spanning a 270 degree corner, or squeezed by the arc-length placement), its
  // vertices that are not corners stay free to slide along their PolyCube edge
  // (or nearly degenerate: less than 1 % of the mean area ratio of the map)
  double input_area = 0., polycube_area = 0.;
  std::vector<double> ratio(tris.size(), 0.);
  for(std::size_t f = 0; f < tris.size(); ++f)
  {
    const Tri& t = tris[f];
    const double a = 0.5 * norm3(cross3(sub3(input[t[1]], input[t[0]]), sub3(input[t[2]], input[t[0]])));
    const std::pair<int, int> ij = in_plane_axes(labels[f]);
    const Vec3 &p0 = sb.points[t[0]], &p1 = sb.points[t[1]], &p2 = sb.points[t[2]];
    const double b = 0.5 * ((p1[ij.first] - p0[ij.first]) * (p2[ij.second] - p0[ij.second]) -
                            (p1[ij.second] - p0[ij.second]) * (p2[ij.first] - p0[ij.first]));
    input_area += a;
    polycube_area += std::abs(b);
    ratio[f] = a > 0. ? b / a : 0.;
  }
  const double mean_ratio = input_area > 0. ? polycube_area / input_area : 1.;
  for(std::size_t f = 0; f < tris.size(); ++f)
  {
    const Tri& t = tris[f];
    if(fixed_point[t[0]] && fixed_point[t[1]] && fixed_point[t[2]] &&
       (is_flipped_triangle(t, labels[f], sb.points) || ratio[f] < 0.01 * mean_ratio))
      for(std::size_t v : t)
        if(cl.charts_at[v] < 3)
          fixed_point[v] = 0;
  }
  for(char f : fixed_point)
    sb.placed_vertices += f ? 1 : 0;
  const std::array<Axis_variables, 3> avs = all_axis_variables(cd, tris, h.size());
  const Reduced_coordinates rc = reduced_coordinates(avs);
  std::vector<char> fixed;
  std::vector<double> x = rc.unknowns(sb.points, fixed_point, fixed);
  Foldover_free_untangler::Settings s = settings;
  s.fixed_planes = true;
  s.fixed_unknowns = &fixed;
  {
    Foldover_free_untangler untangler(tets, tris, labels, rc, s);
    untangler.run(x);
    rc.points(x, sb.points);
    // an interior vertex next to a concave corner may have no valid position between fixed
    // boundary vertices: the boundary vertices within two rings of what is still inverted slide
    // along their PolyCube edges (the planes, and so the edges, stay) and the untangling runs again
    if(!untangler.statistics().work_cap_reached && !untangler.statistics().time_cap_reached)
    {
      std::vector<char> near(h.size(), 0);
      for(const Tet& T : tets.tetrahedra)
        if(!(signed_volume6(sb.points[T[0]], sb.points[T[1]], sb.points[T[2]], sb.points[T[3]]) > 0.))
          for(std::size_t v : T)
            near[v] = 1;
      for(std::size_t f = 0; f < tris.size(); ++f)
        if(is_flipped_triangle(tris[f], labels[f], sb.points))
          for(std::size_t v : tris[f])
            near[v] = 1;
      for(int ring = 0; ring < 2; ++ring)
      {
        std::vector<char> grown = near;
        for(const Tet& T : tets.tetrahedra)
          if(near[T[0]] || near[T[1]] || near[T[2]] || near[T[3]])
            for(std::size_t v : T)
              grown[v] = 1;
        near.swap(grown);
      }
      std::size_t released = 0;
      for(std::size_t v = 0; v < input.size(); ++v)
        if(near[v] && fixed_point[v] && cl.charts_at[v] < 3)
        {
          fixed_point[v] = 0;
          for(int a = 0; a < 3; ++a)
            fixed[rc.index(v, a)] = 0;
          ++released;
        }
      if(released > 0)
      {
        untangler.run(x);
        rc.points(x, sb.points);
        sb.released_vertices = released;
      }
    }
    sb.untangling = untangler.statistics();
  }
  sb.inverted_tetrahedra = count_inverted_tetrahedra(tets, sb.points);
  sb.inverted_triangles = count_flipped_triangles(tris, labels, sb.points);
  return sb;
}

} // namespace internal
} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_INTERNAL_DEFORMATION_STRAIGHT_BOUNDARIES_H
