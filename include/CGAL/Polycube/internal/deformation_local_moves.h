// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// A last, greedy clean-up of the exact PolyCube after the untangling: the barrier energy can stop in
// a configuration where single vertices are stuck on the wrong side of their star. Each free vertex
// of an inverted element is moved toward the centroid of its neighbours along its free axes (all
// three for an interior vertex; in its plane for a chart interior vertex; along its edge for a
// chart boundary vertex; never for a corner), with a few step lengths, and a move is kept only when
// its star (the tetrahedra and surface triangles around it) then has fewer inverted elements. Each
// kept move lowers the total number of inverted elements, planarity and the chart planes are kept.

#ifndef CGAL_POLYCUBE_INTERNAL_DEFORMATION_LOCAL_MOVES_H
#define CGAL_POLYCUBE_INTERNAL_DEFORMATION_LOCAL_MOVES_H

#include <CGAL/Polycube/label.h>
#include <CGAL/Polycube/internal/deformation_hard_planarity.h>
#include <CGAL/Polycube/internal/deformation_tet_mesh.h>

#include <array>
#include <cstddef>
#include <set>
#include <vector>

namespace CGAL {
namespace Polycube {
namespace internal {

// Moves the points `h` of the tetrahedral mesh (the first `number_of_surface_points` are the
// surface, whose triangles `tris` carry `labels`) as described above, at most `max_passes` passes
// over the vertices of inverted elements. Returns the number of moves kept.
inline std::size_t greedy_local_untangling(const Tetrahedral_mesh& tets, const std::vector<Tri>& tris,
                                           const std::vector<std::size_t>& labels, std::size_t number_of_surface_points,
                                           std::vector<Vec3>& h, unsigned int max_passes = 10)
{
  const std::size_t n = h.size(), ns = number_of_surface_points;
  std::vector<std::vector<std::size_t> > vertex_tets(n), vertex_tris(ns);
  for(std::size_t t = 0; t < tets.tetrahedra.size(); ++t)
    for(std::size_t v : tets.tetrahedra[t])
      vertex_tets[v].push_back(t);
  for(std::size_t f = 0; f < tris.size(); ++f)
    for(std::size_t v : tris[f])
      vertex_tris[v].push_back(f);
  // the axes along which a vertex may move: a surface vertex keeps the planes of its charts
  auto free_axes = [&](std::size_t v) {
    std::array<bool, 3> free{{true, true, true}};
    if(v < ns)
      for(std::size_t f : vertex_tris[v])
        free[label_axis(labels[f])] = false;
    return free;
  };
  // the neighbours a vertex is moved toward: through the tetrahedra for an interior vertex, along
  // the surface for a surface vertex
  auto neighbours = [&](std::size_t v) {
    std::set<std::size_t> nb;
    if(v < ns)
    {
      for(std::size_t f : vertex_tris[v])
        for(std::size_t u : tris[f])
          nb.insert(u);
    }
    else
    {
      for(std::size_t t : vertex_tets[v])
        for(std::size_t u : tets.tetrahedra[t])
          nb.insert(u);
    }
    nb.erase(v);
    return nb;
  };
  auto inverted_in_star = [&](std::size_t v) {
    std::size_t k = 0;
    for(std::size_t t : vertex_tets[v])
      k += is_inverted_tetrahedron(tets.tetrahedra[t], h) ? 1 : 0;
    if(v < ns)
      for(std::size_t f : vertex_tris[v])
        k += is_flipped_triangle(tris[f], labels[f], h) ? 1 : 0;
    return k;
  };
  std::size_t kept = 0;
  for(unsigned int pass = 0; pass < max_passes; ++pass)
  {
    std::set<std::size_t> candidates;
    for(const Tet& T : tets.tetrahedra)
      if(is_inverted_tetrahedron(T, h))
        candidates.insert(T.begin(), T.end());
    for(std::size_t f = 0; f < tris.size(); ++f)
      if(is_flipped_triangle(tris[f], labels[f], h))
        candidates.insert(tris[f].begin(), tris[f].end());
    std::size_t moved = 0;
    for(std::size_t v : candidates)
    {
      const std::array<bool, 3> free = free_axes(v);
      if(!free[0] && !free[1] && !free[2])
        continue;
      const std::size_t before = inverted_in_star(v);
      if(before == 0)
        continue;
      const std::set<std::size_t> nb = neighbours(v);
      if(nb.empty())
        continue;
      Vec3 centroid{{0., 0., 0.}};
      for(std::size_t u : nb)
        for(int a = 0; a < 3; ++a)
          centroid[a] += h[u][a] / double(nb.size());
      const Vec3 old = h[v];
      std::size_t best = before;
      double best_step = 0.;
      for(double step : {1., 0.5, 0.25, 0.75, 1.5})
      {
        for(int a = 0; a < 3; ++a)
          if(free[std::size_t(a)])
            h[v][a] = old[a] + step * (centroid[a] - old[a]);
        const std::size_t after = inverted_in_star(v);
        if(after < best)
        {
          best = after;
          best_step = step;
        }
        h[v] = old;
      }
      if(best_step != 0.)
      {
        for(int a = 0; a < 3; ++a)
          if(free[std::size_t(a)])
            h[v][a] = old[a] + best_step * (centroid[a] - old[a]);
        ++moved;
      }
    }
    kept += moved;
    if(moved == 0)
      break;
  }
  return kept;
}

} // namespace internal
} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_INTERNAL_DEFORMATION_LOCAL_MOVES_H
