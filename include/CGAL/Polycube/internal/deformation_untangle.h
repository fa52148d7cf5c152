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
  // candidates: the vertices of the inverted elements, grown by one ring of neighbours each time a
  // sweep does not lower the number of inverted elements (at most 3 rings), so that vertices far
  // from the inverted elements are not moved
  std::size_t rings = 0, last_count = std::size_t(-1);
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
    std::size_t count = 0;
    for(std::size_t t = 0; t < tm.tetrahedra.size(); ++t)
      if(!(volume(t) > 0.))
      {
        ++count;
        for(std::size_t v : tm.tetrahedra[t])
          add(v);
      }
    for(std::size_t f = 0; f < tris.size(); ++f)
      if(!(signed_label_area2(tris[f], labels[f], p) > 0.))
      {
        ++count;
        for(std::size_t v : tris[f])
          add(v);
      }
    if(count >= last_count)
    {
      if(rings == 3)
        break;
      ++rings;
    }
    last_count = std::min(last_count, count);
    for(std::size_t r = 0; r < rings; ++r)
    {
      const std::size_t m = cand.size();
      for(std::size_t i = 0; i < m; ++i)
        for(std::size_t w : vn[cand[i]])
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
      std::vector<Vec3> dirs;
      // 1. Gauss-Newton on the convex piecewise quadratic sum of max(0, eps - f)^2 over the incident
      //    tetrahedron volumes and surface triangle areas f, all linear in p[v]
      {
        double lv = 0.;
        for(std::size_t w : vn[v])
          lv = std::max(lv, norm3(sub3(p[w], p0)));
        double mv = 0., ma = 0.;
        for(std::size_t t : vt[v])
          mv += std::abs(volume(t)) / double(vt[v].size());
        for(std::size_t f : vf[v])
          ma += std::abs(signed_label_area2(tris[f], labels[f], p)) / double(vf[v].size());
        const double eps_v = std::max(0.2 * mv, 1e-3 * mean_volume), eps_a = 0.2 * ma;
        Vec3 x = p0;
        for(int it = 0; it < 8 && lv > 0.; ++it)
        {
          double H[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}, g[3] = {0, 0, 0};
          bool active = false;
          auto accumulate = [&](auto f, double eps) {
            p[v] = x;
            const double f0 = f();
            if(f0 >= eps)
              return;
            active = true;
            double gr[3];
            for(int k = 0; k < 3; ++k)
            {
              p[v] = x;
              p[v][k] += lv;
              gr[k] = fixed[v][k] ? 0. : (f() - f0) / lv;
            }
            for(int r = 0; r < 3; ++r)
            {
              g[r] += gr[r] * (eps - f0);
              for(int c = 0; c < 3; ++c)
                H[r][c] += gr[r] * gr[c];
            }
          };
          for(std::size_t t : vt[v])
            accumulate([&]() { return volume(t); }, eps_v);
          for(std::size_t f : vf[v])
            accumulate([&]() { return signed_label_area2(tris[f], labels[f], p); }, eps_a);
          p[v] = p0;
          if(!active)
            break;
          const double tr = H[0][0] + H[1][1] + H[2][2];
          if(!(tr > 0.))
            break;
          for(int k = 0; k < 3; ++k)
            H[k][k] += 1e-9 * tr + (fixed[v][k] ? tr : 0.);
          // solve the 3x3 system by Cramer's rule
          const double det = H[0][0] * (H[1][1] * H[2][2] - H[1][2] * H[2][1]) -
                             H[0][1] * (H[1][0] * H[2][2] - H[1][2] * H[2][0]) +
                             H[0][2] * (H[1][0] * H[2][1] - H[1][1] * H[2][0]);
          if(!(std::abs(det) > 0.))
            break;
          Vec3 dx;
          for(int k = 0; k < 3; ++k)
          {
            double M[3][3];
            for(int r = 0; r < 3; ++r)
              for(int c = 0; c < 3; ++c)
                M[r][c] = (c == k) ? g[r] : H[r][c];
            dx[k] = (M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
                     M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0])) / det;
            if(fixed[v][k])
              dx[k] = 0.;
          }
          // keep steps local
          const double ldx = norm3(dx);
          if(ldx > lv)
            for(double& c : dx)
              c *= lv / ldx;
          for(int k = 0; k < 3; ++k)
            x[k] += dx[k];
        }
        p[v] = p0;
        dirs.push_back(sub3(x, p0));
      }
      // 2. to the centroid of the neighbours
      Vec3 c{{0., 0., 0.}};
      for(std::size_t w : vn[v])
        for(int k = 0; k < 3; ++k)
          c[k] += p[w][k] / double(vn[v].size());
      dirs.push_back(sub3(c, p0));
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
    if(sweep_moves == 0 && rings == 3)
      break;
  }
  return moves;
}

} // namespace internal
} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_INTERNAL_DEFORMATION_UNTANGLE_H
