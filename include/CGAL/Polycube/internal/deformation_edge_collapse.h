// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// The tetrahedra left inverted after the greedy moves and the edge splits are mostly slivers: one
// surface vertex and three interior vertices, with a tiny negative volume, where every move of one
// vertex inverts another element of its star. Collapsing an edge (u, w) of such a tetrahedron, with
// u an interior vertex, removes it: the tetrahedra around the edge disappear, and the others of the
// star of u take w in place of u, in the input and in the PolyCube alike.
//
// The star of an interior vertex u is a ball in the input. Replacing u by w turns it into the cone
// from w over the faces of the link of u that do not contain w; when every tetrahedron of that cone
// is positive in the input, the cone is a triangulation of the same ball (w sees each face of the
// link from inside). So the input stays a valid tetrahedral mesh with the same surface triangles,
// and the map to the PolyCube keeps a common connectivity. A collapse is made when the input cone
// is positive and the PolyCube cone has fewer inverted tetrahedra than the star it replaces.

#ifndef CGAL_POLYCUBE_INTERNAL_DEFORMATION_EDGE_COLLAPSE_H
#define CGAL_POLYCUBE_INTERNAL_DEFORMATION_EDGE_COLLAPSE_H

#include <CGAL/Polycube/internal/deformation_hard_planarity.h>
#include <CGAL/Polycube/internal/deformation_tet_mesh.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <limits>
#include <vector>

namespace CGAL {
namespace Polycube {
namespace internal {

// Collapses edges of the inverted tetrahedra of `tets` (PolyCube points `h`, same indexing as
// `tets.points`), as described above, in at most `max_passes` passes over the inverted tetrahedra.
// Only interior vertices (index >= tets.number_of_surface_points) are removed; they are then
// removed from `tets.points` and `h`, and the tetrahedra are renumbered. Among the collapses that
// qualify for an inverted tetrahedron, the one with the fewest inverted tetrahedra in the PolyCube
// is made, and of those the one whose smallest input tetrahedron is the largest relative to the
// smallest of the star it replaces. Returns the number of edges collapsed.
inline std::size_t collapse_edges_of_inverted_tetrahedra(Tetrahedral_mesh& tets, std::vector<Vec3>& h,
                                                         unsigned int max_passes = 4)
{
  const std::size_t ns = tets.number_of_surface_points;
  const std::vector<Vec3>& r = tets.points;
  std::vector<char> alive(tets.tetrahedra.size(), 1);
  std::vector<std::vector<std::size_t> > vertex_tets(h.size());
  for(std::size_t t = 0; t < tets.tetrahedra.size(); ++t)
    for(std::size_t v : tets.tetrahedra[t])
      vertex_tets[v].push_back(t);
  auto contains = [](const Tet& T, std::size_t v) { return std::find(T.begin(), T.end(), v) != T.end(); };
  auto volume = [](const Tet& T, const std::vector<Vec3>& p) {
    return signed_volume6(p[T[0]], p[T[1]], p[T[2]], p[T[3]]);
  };
  std::size_t collapses = 0;
  for(unsigned int pass = 0; pass < max_passes; ++pass)
  {
    std::vector<std::size_t> inverted;
    for(std::size_t t = 0; t < tets.tetrahedra.size(); ++t)
      if(alive[t] && is_inverted_tetrahedron(tets.tetrahedra[t], h))
        inverted.push_back(t);
    std::size_t collapsed_in_pass = 0;
    for(std::size_t t : inverted)
    {
      if(!alive[t] || !is_inverted_tetrahedron(tets.tetrahedra[t], h))
        continue; // removed or repaired by an earlier collapse
      const Tet T = tets.tetrahedra[t];
      std::size_t best_after = std::size_t(-1), best_u = 0, best_w = 0;
      double best_quality = -1.;
      for(std::size_t u : T)
      {
        if(u < ns)
          continue; // surface vertices stay
        std::vector<std::size_t> star;
        for(std::size_t s : vertex_tets[u])
          if(alive[s])
            star.push_back(s);
        double smallest_before = std::numeric_limits<double>::infinity();
        std::size_t before = 0;
        for(std::size_t s : star)
        {
          smallest_before = std::min(smallest_before, volume(tets.tetrahedra[s], r));
          before += is_inverted_tetrahedron(tets.tetrahedra[s], h) ? 1 : 0;
        }
        for(std::size_t w : T)
        {
          if(w == u)
            continue;
          std::size_t after = 0;
          double smallest_after = std::numeric_limits<double>::infinity();
          bool valid = true;
          for(std::size_t s : star)
          {
            Tet C = tets.tetrahedra[s];
            if(contains(C, w))
              continue; // around the edge: removed
            std::replace(C.begin(), C.end(), u, w);
            if(is_inverted_tetrahedron(C, r))
            {
              valid = false;
              break;
            }
            smallest_after = std::min(smallest_after, volume(C, r));
            after += is_inverted_tetrahedron(C, h) ? 1 : 0;
          }
          if(!valid || after >= before)
            continue;
          const double quality = smallest_before > 0. ? smallest_after / smallest_before : 0.;
          if(after < best_after || (after == best_after && quality > best_quality))
          {
            best_after = after;
            best_quality = quality;
            best_u = u;
            best_w = w;
          }
        }
      }
      if(best_after == std::size_t(-1))
        continue;
      // apply: the tetrahedra around the edge die, the others of the star take w
      for(std::size_t s : vertex_tets[best_u])
      {
        if(!alive[s])
          continue;
        Tet& C = tets.tetrahedra[s];
        if(contains(C, best_w))
          alive[s] = 0;
        else
        {
          std::replace(C.begin(), C.end(), best_u, best_w);
          vertex_tets[best_w].push_back(s);
        }
      }
      vertex_tets[best_u].clear();
      ++collapses;
      ++collapsed_in_pass;
    }
    if(collapsed_in_pass == 0)
      break;
  }
  if(collapses == 0)
    return 0;
  remove_dead_tetrahedra_and_unused_points(tets, h, alive);
  return collapses;
}

} // namespace internal
} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_INTERNAL_DEFORMATION_EDGE_COLLAPSE_H
