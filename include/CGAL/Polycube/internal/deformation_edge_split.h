// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// A tetrahedron that stays inverted after the untangling and the greedy moves often cannot be
// repaired by moving one of its vertices: each move inverts another element of that vertex's star.
// Splitting one of its interior edges (an edge that is not an edge of the surface) at a new vertex
// adds three degrees of freedom: every tetrahedron around the edge becomes two, which share the new
// vertex. In the input the new vertex is the midpoint of the edge, so the input tetrahedra stay
// positive and the surface is unchanged; in the PolyCube it is put at the best point of a few lines
// through the midpoint (the axes, and the gradients of the halves still inverted), where the most
// halves are positive. A split is kept when fewer tetrahedra around the edge are inverted.

#ifndef CGAL_POLYCUBE_INTERNAL_DEFORMATION_EDGE_SPLIT_H
#define CGAL_POLYCUBE_INTERNAL_DEFORMATION_EDGE_SPLIT_H

#include <CGAL/Polycube/internal/deformation_hard_planarity.h>
#include <CGAL/Polycube/internal/deformation_local_moves.h>
#include <CGAL/Polycube/internal/deformation_tet_mesh.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <set>
#include <utility>
#include <vector>

namespace CGAL {
namespace Polycube {
namespace internal {

// the signed volume (six times) of T with vertex `moving` at q, the others at h
inline double tetrahedron_measure(const Tet& T, std::size_t moving, const Vec3& q, const std::vector<Vec3>& h)
{
  std::array<Vec3, 4> x;
  for(int k = 0; k < 4; ++k)
    x[std::size_t(k)] = T[std::size_t(k)] == moving ? q : h[T[std::size_t(k)]];
  return dot3(cross3(sub3(x[1], x[0]), sub3(x[2], x[0])), sub3(x[3], x[0]));
}

// Splits interior edges of the inverted tetrahedra of `tets` (PolyCube points `h`, same indexing as
// `tets.points`; `tris` the surface), as described above, in at most `max_passes` passes over the
// inverted tetrahedra and at most `max_splits` splits. New points are appended to `tets.points`
// and `h`, new tetrahedra to `tets.tetrahedra`. Returns the number of edges split.
inline std::size_t split_edges_of_inverted_tetrahedra(Tetrahedral_mesh& tets, std::vector<Vec3>& h,
                                                      const std::vector<Tri>& tris, unsigned int max_passes = 3,
                                                      std::size_t max_splits = 10000)
{
  const std::size_t ns = tets.number_of_surface_points;
  std::set<std::pair<std::size_t, std::size_t> > surface_edges;
  for(const Tri& t : tris)
    for(int k = 0; k < 3; ++k)
    {
      const std::size_t a = t[std::size_t(k)], b = t[std::size_t((k + 1) % 3)];
      surface_edges.insert(std::make_pair(std::min(a, b), std::max(a, b)));
    }
  std::vector<std::vector<std::size_t> > vertex_tets(h.size());
  for(std::size_t t = 0; t < tets.tetrahedra.size(); ++t)
    for(std::size_t v : tets.tetrahedra[t])
      vertex_tets[v].push_back(t);
  auto replaced = [](Tet T, std::size_t from, std::size_t to) {
    for(std::size_t& v : T)
      if(v == from)
        v = to;
    return T;
  };
  std::size_t splits = 0;
  for(unsigned int pass = 0; pass < max_passes && splits < max_splits; ++pass)
  {
    std::vector<std::size_t> inverted;
    for(std::size_t t = 0; t < tets.tetrahedra.size(); ++t)
      if(is_inverted_tetrahedron(tets.tetrahedra[t], h))
        inverted.push_back(t);
    std::size_t split_in_pass = 0;
    for(std::size_t t : inverted)
    {
      if(splits >= max_splits)
        break;
      if(!is_inverted_tetrahedron(tets.tetrahedra[t], h))
        continue; // repaired by an earlier split
      const Tet T = tets.tetrahedra[t];
      // the best split over the six edges of T: the fewest halves inverted
      std::size_t best_after = std::size_t(-1), best_u = 0, best_w = 0;
      Vec3 best_q{{0., 0., 0.}};
      std::vector<std::size_t> best_ring;
      for(int i = 0; i < 4; ++i)
        for(int j = i + 1; j < 4; ++j)
        {
          const std::size_t u = T[std::size_t(i)], w = T[std::size_t(j)];
          if(u < ns && w < ns && surface_edges.count(std::make_pair(std::min(u, w), std::max(u, w))) != 0)
            continue;
          std::vector<std::size_t> ring;
          for(std::size_t r : vertex_tets[u])
            if(std::find(tets.tetrahedra[r].begin(), tets.tetrahedra[r].end(), w) != tets.tetrahedra[r].end())
              ring.push_back(r);
          std::size_t before = 0;
          for(std::size_t r : ring)
            before += is_inverted_tetrahedron(tets.tetrahedra[r], h) ? 1 : 0;
          // the halves, with the new vertex as index h.size() (pushed for the exact tests)
          const std::size_t m = h.size();
          std::vector<Tet> halves;
          for(std::size_t r : ring)
          {
            halves.push_back(replaced(tets.tetrahedra[r], w, m));
            halves.push_back(replaced(tets.tetrahedra[r], u, m));
          }
          const Vec3 mid{{0.5 * (h[u][0] + h[w][0]), 0.5 * (h[u][1] + h[w][1]), 0.5 * (h[u][2] + h[w][2])}};
          double reach = 0.;
          for(const Tet& half : halves)
            for(std::size_t v : half)
              if(v != m)
                reach = std::max(reach, norm3(sub3(h[v], mid)));
          h.push_back(mid);
          auto inverted_halves = [&]() {
            std::size_t k = 0;
            for(const Tet& half : halves)
              k += is_inverted_tetrahedron(half, h) ? 1 : 0;
            return k;
          };
          std::size_t after = inverted_halves();
          Vec3 q = mid;
          std::vector<Vec3> lines;
          for(int a = 0; a < 3; ++a)
          {
            Vec3 e{{0., 0., 0.}};
            e[std::size_t(a)] = 1.;
            lines.push_back(e);
          }
          for(const Tet& half : halves)
            if(is_inverted_tetrahedron(half, h))
            {
              const double m0 = tetrahedron_measure(half, m, mid, h);
              Vec3 g{{0., 0., 0.}};
              for(int a = 0; a < 3; ++a)
              {
                Vec3 p = mid;
                p[std::size_t(a)] += 1.;
                g[std::size_t(a)] = tetrahedron_measure(half, m, p, h) - m0;
              }
              const double length = norm3(g);
              if(length > 0.)
                lines.push_back(Vec3{{g[0] / length, g[1] / length, g[2] / length}});
            }
          for(const Vec3& d : lines)
          {
            const Vec3 one{{mid[0] + d[0], mid[1] + d[1], mid[2] + d[2]}};
            std::vector<std::pair<double, double> > affine;
            for(const Tet& half : halves)
            {
              const double m0 = tetrahedron_measure(half, m, mid, h);
              affine.emplace_back(m0, tetrahedron_measure(half, m, one, h) - m0);
            }
            const double s = best_parameter_on_line(affine, reach);
            for(int a = 0; a < 3; ++a)
              h.back()[std::size_t(a)] = mid[std::size_t(a)] + s * d[std::size_t(a)];
            const std::size_t k = inverted_halves();
            if(k < after)
            {
              after = k;
              q = h.back();
            }
          }
          h.pop_back();
          if(after < before && after < best_after)
          {
            best_after = after;
            best_u = u;
            best_w = w;
            best_q = q;
            best_ring = ring;
          }
        }
      if(best_after == std::size_t(-1))
        continue;
      // apply: the new point, each tetrahedron of the ring halved
      const std::size_t m = h.size();
      const std::array<double, 3>& pu = tets.points[best_u];
      const std::array<double, 3>& pw = tets.points[best_w];
      tets.points.push_back({{0.5 * (pu[0] + pw[0]), 0.5 * (pu[1] + pw[1]), 0.5 * (pu[2] + pw[2])}});
      h.push_back(best_q);
      vertex_tets.emplace_back();
      for(std::size_t r : best_ring)
      {
        const Tet original = tets.tetrahedra[r];
        const std::size_t added = tets.tetrahedra.size();
        tets.tetrahedra[r] = replaced(original, best_w, m);
        tets.tetrahedra.push_back(replaced(original, best_u, m));
        // r keeps u and loses w; the added half has w and not u; both have m and the two others
        std::vector<std::size_t>& at_w = vertex_tets[best_w];
        std::replace(at_w.begin(), at_w.end(), r, added);
        for(std::size_t v : original)
          if(v != best_u && v != best_w)
            vertex_tets[v].push_back(added);
        vertex_tets[m].push_back(r);
        vertex_tets[m].push_back(added);
      }
      ++splits;
      ++split_in_pass;
    }
    if(split_in_pass == 0)
      break;
  }
  return splits;
}

} // namespace internal
} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_INTERNAL_DEFORMATION_EDGE_SPLIT_H
