// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// Untangling of a deformed tetrahedral mesh with chart planes kept: greedy local moves of the
// vertices around inverted elements, each move restricted to the coordinates that no chart fixes
// and accepted only if it raises the smallest volume of the incident tetrahedra without inverting
// an incident surface triangle.

#ifndef CGAL_POLYCUBE_INTERNAL_DEFORMATION_UNTANGLE_H
#define CGAL_POLYCUBE_INTERNAL_DEFORMATION_UNTANGLE_H

#include <CGAL/Polycube/label.h>
#include <CGAL/Polycube/internal/deformation_tet_mesh.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <limits>
#include <vector>

namespace CGAL {
namespace Polycube {
namespace internal {

inline double signed_volume6(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d)
{
  return dot3(sub3(b, a), cross3(sub3(c, a), sub3(d, a)));
}

// twice the signed area of the projection of t along the axis of label l, times the label sign
inline double signed_label_area2(const Tri& t, std::size_t l, const std::vector<Vec3>& p)
{
  const int a = int(label_axis(l)), i = (a + 1) % 3, j = (a + 2) % 3;
  const double x1 = p[t[1]][i] - p[t[0]][i], y1 = p[t[1]][j] - p[t[0]][j];
  const double x2 = p[t[2]][i] - p[t[0]][i], y2 = p[t[2]][j] - p[t[0]][j];
  return double(label_sign(l)) * (x1 * y2 - y1 * x2);
}

// returns the number of accepted moves; p is modified in place
inline std::size_t untangle(const Tetrahedral_mesh& tm, const std::vector<Tri>& tris, const std::vector<std::size_t>& labels,
                            const std::vector<std::array<bool, 3> >& fixed, std::vector<Vec3>& p, unsigned int max_sweeps)
{
  const std::size_t n = p.size();
  // vertex -> tetrahedra, vertex -> surface triangles, vertex -> neighbours
  std::vector<std::vector<std::size_t> > vt(n), vf(n), vn(n);
  for(std::size_t t = 0; t < tm.tetrahedra.size(); ++t)
    for(std::size_t v : tm.tetrahedra[t])
      vt[v].push_back(t);
  for(std::size_t f = 0; f < tris.size(); ++f)
    for(std::size_t v : tris[f])
      vf[v].push_back(f);
  for(const auto& e : tetrahedral_mesh_edges(tm))
  {
    vn[e.first].push_back(e.second);
    vn[e.second].push_back(e.first);
  }
  auto volume = [&](std::size_t t) {
    const Tet& T = tm.tetrahedra[t];
    return signed_volume6(p[T[0]], p[T[1]], p[T[2]], p[T[3]]);
  };
  // quality of v: number of incident inverted surface triangles, of incident inverted tetrahedra,
  // smallest incident volume (compared in this order)
  auto quality = [&](std::size_t v, double& minvol, std::size_t& badtris, std::size_t& badtets) {
    minvol = std::numeric_limits<double>::infinity();
    badtets = 0;
    for(std::size_t t : vt[v])
    {
      const double vol = volume(t);
      minvol = std::min(minvol, vol);
      if(!(vol > 0.))
        ++badtets;
    }
    badtris = 0;
    for(std::size_t f : vf[v])
      if(!(signed_label_area2(tris[f], labels[f], p) > 0.))
        ++badtris;
  };
  double mean_volume = 0.;
  for(std::size_t t = 0; t < tm.tetrahedra.size(); ++t)
    mean_volume += std::abs(volume(t));
  mean_volume /= double(std::max<std::size_t>(1, tm.tetrahedra.size()));

  std::size_t moves = 0;
  std::vector<char> mark(n, 0);
  for(unsigned int sweep = 0; sweep < max_sweeps; ++sweep)
  {
    std::vector<std::size_t> cand;
    std::fill(mark.begin(), mark.end(), 0);
    auto add = [&](std::size_t v) {
      if(!mark[v])
      {
        mark[v] = 1;
        cand.push_back(v);
      }
    };
    for(std::size_t t = 0; t < tm.tetrahedra.size(); ++t)
      if(!(volume(t) > 0.))
        for(std::size_t v : tm.tetrahedra[t])
        {
          add(v);
          for(std::size_t w : vn[v])
            add(w);
        }
    for(std::size_t f = 0; f < tris.size(); ++f)
      if(!(signed_label_area2(tris[f], labels[f], p) > 0.))
        for(std::size_t v : tris[f])
        {
          add(v);
          for(std::size_t w : vn[v])
            add(w);
        }
    if(cand.empty())
      break;
    std::size_t sweep_moves = 0;
    for(std::size_t v : cand)
    {
      if(fixed[v][0] && fixed[v][1] && fixed[v][2])
        continue;
      double q0;
      std::size_t b0, c0;
      quality(v, q0, b0, c0);
      const Vec3 p0 = p[v];
      // candidate directions: to the centroid of the neighbours, and along the volume gradient of the worst tetrahedron
      Vec3 c{{0., 0., 0.}};
      for(std::size_t w : vn[v])
        for(int k = 0; k < 3; ++k)
          c[k] += p[w][k] / double(vn[v].size());
      std::vector<Vec3> dirs;
      dirs.push_back(sub3(c, p0));
      std::size_t worst = vt[v].empty() ? 0 : vt[v][0];
      for(std::size_t t : vt[v])
        if(volume(t) < volume(worst))
          worst = t;
      if(!vt[v].empty())
      {
        const Tet& T = tm.tetrahedra[worst];
        int i = 0;
        while(T[i] != v)
          ++i;
        // the volume is linear in p_i, its gradient is +-(B - A) x (C - A): the sign from one evaluation
        const Vec3& A = p[T[tet_facets[i][0]]];
        const Vec3& B = p[T[tet_facets[i][1]]];
        const Vec3& C = p[T[tet_facets[i][2]]];
        Vec3 g = cross3(sub3(B, A), sub3(C, A));
        Vec3 probe = p0;
        for(int k = 0; k < 3; ++k)
          probe[k] += g[k];
        const double before = volume(worst);
        p[v] = probe;
        const double after = volume(worst);
        p[v] = p0;
        if(after < before)
          for(double& x : g)
            x = -x;
        for(int k = 0; k < 3; ++k)
          if(fixed[v][k])
            g[k] = 0.;
        const double gg = dot3(g, g);
        if(gg > 0.)
        {
          const double target = 0.5 * mean_volume;
          const double s = (target - before) / gg;
          dirs.push_back(Vec3{{s * g[0], s * g[1], s * g[2]}});
        }
      }
      bool accepted = false;
      for(const Vec3& d0 : dirs)
      {
        Vec3 d = d0;
        for(int k = 0; k < 3; ++k)
          if(fixed[v][k])
            d[k] = 0.;
        for(double step = 1.; step > 1. / 64 && !accepted; step *= 0.5)
        {
          for(int k = 0; k < 3; ++k)
            p[v][k] = p0[k] + step * d[k];
          double q1;
          std::size_t b1, c1;
          quality(v, q1, b1, c1);
          if(b1 < b0 || (b1 == b0 && (c1 < c0 || (c1 == c0 && q1 > q0))))
            accepted = true;
          else
            p[v] = p0;
        }
        if(accepted)
          break;
      }
      if(accepted)
        ++sweep_moves;
    }
    moves += sweep_moves;
    if(sweep_moves == 0)
      break;
  }
  return moves;
}

} // namespace internal
} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_INTERNAL_DEFORMATION_UNTANGLE_H
