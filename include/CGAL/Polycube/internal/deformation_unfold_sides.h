// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// A clean-up of the exact PolyCube after the untangling: the vertices of a chart side (the
// boundary vertices between two consecutive corners of a chart loop) lie on the PolyCube edge
// between the two corners, and must be met in order along it. When the untangling stops at a
// limit, a few of them can be left folded back past a corner or out of order, and the triangles
// on both sides of the side are then inverted together: no single vertex move (see
// deformation_local_moves.h) can repair it. Such a side is placed again on its edge by arc length
// on the input, as in the straight-boundary step. The corners, and so the chart planes, stay.

#ifndef CGAL_POLYCUBE_INTERNAL_DEFORMATION_UNFOLD_SIDES_H
#define CGAL_POLYCUBE_INTERNAL_DEFORMATION_UNFOLD_SIDES_H

#include <CGAL/Polycube/internal/deformation_tet_mesh.h>
#include <CGAL/Polycube/internal/polycube_chart_polygons.h>

#include <cstddef>
#include <vector>

namespace CGAL {
namespace Polycube {
namespace internal {

// whether the vertices of side s of `loop` (between its corners s and s + 1) are met in strictly
// increasing order along the segment between the corners, inside it; a side whose corners are
// closer than `tol` counts as ordered (nothing to place)
inline bool side_is_ordered(const Chart_loop& loop, std::size_t s, const std::vector<Vec3>& p, double tol)
{
  const std::size_t k = loop.corners.size(), n = loop.vertices.size();
  const std::size_t b = loop.corners[s], e = s + 1 < k ? loop.corners[s + 1] : loop.corners[0] + n;
  const Vec3 A = p[loop.vertices[b]], d = sub3(p[loop.vertices[e % n]], A);
  const double l2 = dot3(d, d);
  if(!(l2 > tol * tol))
    return true;
  double previous = 0.;
  for(std::size_t i = b + 1; i < e; ++i)
  {
    const double t = dot3(sub3(p[loop.vertices[i % n]], A), d) / l2;
    if(!(t > previous))
      return false;
    previous = t;
  }
  return previous < 1.;
}

// Places again by arc length (measured on `input`, the surface positions) the vertices of every
// side whose vertices are not ordered along its edge in `h` (the points of the tetrahedral mesh,
// surface first). Each side is seen from both of its charts: it is placed once. Returns the number
// of sides placed.
inline std::size_t unfold_chart_sides(const Chart_decomposition& cd, const std::vector<Tri>& tris,
                                      const std::vector<Vec3>& input, std::vector<Vec3>& h, double tol)
{
  const Chart_loops cl = chart_loops(cd, tris, input.size());
  std::size_t placed = 0;
  for(const std::vector<Chart_loop>& loops : cl.loops)
    for(const Chart_loop& loop : loops)
      for(std::size_t s = 0; s < loop.corners.size(); ++s)
        if(!side_is_ordered(loop, s, h, tol))
        {
          place_side_by_arc_length(loop, s, input, h);
          ++placed;
        }
  return placed;
}

} // namespace internal
} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_INTERNAL_DEFORMATION_UNFOLD_SIDES_H
