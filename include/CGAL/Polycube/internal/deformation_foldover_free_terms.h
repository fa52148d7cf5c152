// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// The element terms of the untangling energy of deformation_foldover_free.h: the regularized
// barrier f_eps(J) of one tetrahedron or one surface triangle and its gradient, after Garanzha,
// Kaporin, Kudryavtseva, Protais, Ray and Sokolov, "Foldover-free maps in 50 lines of code"
// (ACM TOG 40(4), 2021), written from the paper; and the spatial order in which the untangler
// stores its elements.

#ifndef CGAL_POLYCUBE_INTERNAL_DEFORMATION_FOLDOVER_FREE_TERMS_H
#define CGAL_POLYCUBE_INTERNAL_DEFORMATION_FOLDOVER_FREE_TERMS_H

#include <CGAL/Polycube/internal/deformation_tet_mesh.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <vector>

namespace CGAL {
namespace Polycube {
namespace internal {

// a tetrahedron of the untangling energy: the (local) unknown of each coordinate of each corner
// (x[3 k + a]: corner k, axis a), the inverse of its reference edge matrix (row major) and its
// weight. 32-bit unknowns keep the element at 128 bytes: the energy streams every element at each
// evaluation.
struct Foldover_free_tetrahedron
{
  std::array<std::uint32_t, 12> x{};
  std::array<double, 9> minv{};
  double weight = 0.;
};

// a surface triangle of the energy, in its chart plane (x[2 k + a]: corner k, in-plane axis a)
struct Foldover_free_triangle
{
  std::array<std::uint32_t, 6> x{};
  std::array<double, 4> minv{};
  double weight = 0.;
};

// chi(D, eps) = (D + sqrt(eps^2 + D^2)) / 2, written without cancellation for D < 0, from
// r = sqrt(eps^2 + D^2)
inline double foldover_chi(double d, double eps, double r) { return d >= 0. ? 0.5 * (d + r) : 0.5 * eps * eps / (r - d); }
inline double foldover_chi(double d, double eps) { return foldover_chi(d, eps, std::sqrt(eps * eps + d * d)); }

// d chi / dD
inline double foldover_chi_derivative(double d, double r) { return 0.5 + 0.5 * d / r; }

// J = X * Minv, X the deformed edge matrix (columns x1 - x0, x2 - x0, x3 - x0)
inline void foldover_jacobian(const Foldover_free_tetrahedron& el, const double* x, double J[3][3])
{
  double X[3][3];
  for(int a = 0; a < 3; ++a)
    for(int k = 0; k < 3; ++k)
      X[a][k] = x[el.x[std::size_t(3 * (k + 1) + a)]] - x[el.x[std::size_t(a)]];
  for(int a = 0; a < 3; ++a)
    for(int c = 0; c < 3; ++c)
      J[a][c] = X[a][0] * el.minv[0 * 3 + c] + X[a][1] * el.minv[1 * 3 + c] + X[a][2] * el.minv[2 * 3 + c];
}

inline void foldover_jacobian(const Foldover_free_triangle& el, const double* x, double J[2][2])
{
  double X[2][2];
  for(int a = 0; a < 2; ++a)
    for(int k = 0; k < 2; ++k)
      X[a][k] = x[el.x[std::size_t(2 * (k + 1) + a)]] - x[el.x[std::size_t(a)]];
  for(int a = 0; a < 2; ++a)
    for(int c = 0; c < 2; ++c)
      J[a][c] = X[a][0] * el.minv[0 * 2 + c] + X[a][1] * el.minv[1 * 2 + c];
}

inline double foldover_det(const Foldover_free_tetrahedron& el, const double* x)
{
  double J[3][3];
  foldover_jacobian(el, x, J);
  return J[0][0] * (J[1][1] * J[2][2] - J[1][2] * J[2][1]) - J[0][1] * (J[1][0] * J[2][2] - J[1][2] * J[2][0]) +
         J[0][2] * (J[1][0] * J[2][1] - J[1][1] * J[2][0]);
}

inline double foldover_det(const Foldover_free_triangle& el, const double* x)
{
  double J[2][2];
  foldover_jacobian(el, x, J);
  return J[0][0] * J[1][1] - J[0][1] * J[1][0];
}

// w * f_eps(J) of a tetrahedron, with
//   f_eps(J) = (1 - theta) * trace(J^T J) / chi(det J, eps)^(2/3) + theta * (det J^2 + 1) / chi(det J, eps);
// with `grad`, also its gradient with respect to the 4 x 3 coordinates of its corners
// (grad[3 k + a]: corner k, axis a)
inline double foldover_term(const Foldover_free_tetrahedron& el, const double* x, double eps, double theta, double* grad)
{
  double J[3][3];
  foldover_jacobian(el, x, J);
  // cofactor matrix (d det / d J)
  double C[3][3];
  C[0][0] = J[1][1] * J[2][2] - J[1][2] * J[2][1];
  C[0][1] = J[1][2] * J[2][0] - J[1][0] * J[2][2];
  C[0][2] = J[1][0] * J[2][1] - J[1][1] * J[2][0];
  C[1][0] = J[0][2] * J[2][1] - J[0][1] * J[2][2];
  C[1][1] = J[0][0] * J[2][2] - J[0][2] * J[2][0];
  C[1][2] = J[0][1] * J[2][0] - J[0][0] * J[2][1];
  C[2][0] = J[0][1] * J[1][2] - J[0][2] * J[1][1];
  C[2][1] = J[0][2] * J[1][0] - J[0][0] * J[1][2];
  C[2][2] = J[0][0] * J[1][1] - J[0][1] * J[1][0];
  const double D = J[0][0] * C[0][0] + J[0][1] * C[0][1] + J[0][2] * C[0][2];
  double tr = 0.;
  for(int a = 0; a < 3; ++a)
    for(int c = 0; c < 3; ++c)
      tr += J[a][c] * J[a][c];
  const double r = std::sqrt(eps * eps + D * D);
  const double c = foldover_chi(D, eps, r), cd = foldover_chi_derivative(D, r);
  const double c23 = std::cbrt(c * c);
  const double f = (1. - theta) * tr / c23 + theta * (D * D + 1.) / c;
  if(grad)
  {
    // dF/dJ = (1-theta) (2 J / c^(2/3) - 2/3 tr c' / c^(5/3) C) + theta (2 D / c - (D^2+1) c' / c^2) C
    const double a1 = (1. - theta) * 2. / c23;
    const double a2 = -(1. - theta) * (2. / 3.) * tr * cd / (c23 * c) + theta * (2. * D / c - (D * D + 1.) * cd / (c * c));
    double G[3][3];
    for(int a = 0; a < 3; ++a)
      for(int k = 0; k < 3; ++k)
        G[a][k] = el.weight * (a1 * J[a][k] + a2 * C[a][k]);
    // dF/dX = G * Minv^T: column k is the gradient of corner k + 1
    for(int a = 0; a < 3; ++a)
    {
      double s = 0.;
      for(int k = 0; k < 3; ++k)
      {
        const double gk = G[a][0] * el.minv[std::size_t(k * 3 + 0)] + G[a][1] * el.minv[std::size_t(k * 3 + 1)] +
                          G[a][2] * el.minv[std::size_t(k * 3 + 2)];
        grad[3 * (k + 1) + a] = gk;
        s += gk;
      }
      grad[a] = -s;
    }
  }
  return el.weight * f;
}

#if defined(__GNUC__)
#define CGAL_POLYCUBE_FOLDOVER_PAIRS 1
// two lanes of doubles (GCC and Clang vector extensions): each operation is the IEEE operation
// of each lane, so that foldover_terms() below gives the values of foldover_term() bit for bit
typedef double Foldover_pair __attribute__((vector_size(16)));

// foldover_chi() and foldover_chi_derivative() of two lanes, as the scalar functions compute them
inline void foldover_chi(const Foldover_pair& D, double eps, Foldover_pair& c, Foldover_pair& cd)
{
  typedef Foldover_pair P;
  const P E = {eps, eps};
  const P s2 = E * E + D * D;
  const P r = {std::sqrt(s2[0]), std::sqrt(s2[1])};
  const P half = {0.5, 0.5};
  const P c_pos = half * (D + r), c_neg = half * E * E / (r - D);
  c = P{D[0] >= 0. ? c_pos[0] : c_neg[0], D[1] >= 0. ? c_pos[1] : c_neg[1]};
  cd = half + half * D / r;
}

// foldover_term() of two tetrahedra at once, the same operations in the same order lane by lane
// (only cbrt is called per lane); f receives the two terms
inline void foldover_terms(const Foldover_free_tetrahedron& e0, const Foldover_free_tetrahedron& e1, const double* x,
                           double eps, double theta, double* grad0, double* grad1, double f[2])
{
  typedef Foldover_pair P;
  P J[3][3];
  {
    P X[3][3];
    for(int a = 0; a < 3; ++a)
      for(int k = 0; k < 3; ++k)
      {
        const std::size_t i = std::size_t(3 * (k + 1) + a), o = std::size_t(a);
        const P p = {x[e0.x[i]], x[e1.x[i]]}, q = {x[e0.x[o]], x[e1.x[o]]};
        X[a][k] = p - q;
      }
    for(int a = 0; a < 3; ++a)
      for(int c = 0; c < 3; ++c)
      {
        const std::size_t c0 = std::size_t(0 * 3 + c), c1 = std::size_t(1 * 3 + c), c2 = std::size_t(2 * 3 + c);
        const P m0 = {e0.minv[c0], e1.minv[c0]}, m1 = {e0.minv[c1], e1.minv[c1]}, m2 = {e0.minv[c2], e1.minv[c2]};
        J[a][c] = X[a][0] * m0 + X[a][1] * m1 + X[a][2] * m2;
      }
  }
  P C[3][3];
  C[0][0] = J[1][1] * J[2][2] - J[1][2] * J[2][1];
  C[0][1] = J[1][2] * J[2][0] - J[1][0] * J[2][2];
  C[0][2] = J[1][0] * J[2][1] - J[1][1] * J[2][0];
  C[1][0] = J[0][2] * J[2][1] - J[0][1] * J[2][2];
  C[1][1] = J[0][0] * J[2][2] - J[0][2] * J[2][0];
  C[1][2] = J[0][1] * J[2][0] - J[0][0] * J[2][1];
  C[2][0] = J[0][1] * J[1][2] - J[0][2] * J[1][1];
  C[2][1] = J[0][2] * J[1][0] - J[0][0] * J[1][2];
  C[2][2] = J[0][0] * J[1][1] - J[0][1] * J[1][0];
  const P D = J[0][0] * C[0][0] + J[0][1] * C[0][1] + J[0][2] * C[0][2];
  P tr = {0., 0.};
  for(int a = 0; a < 3; ++a)
    for(int c = 0; c < 3; ++c)
      tr += J[a][c] * J[a][c];
  P c, cd;
  foldover_chi(D, eps, c, cd);
  const P cc = c * c;
  const P c23 = {std::cbrt(cc[0]), std::cbrt(cc[1])};
  const P one = {1., 1.}, omt = {1. - theta, 1. - theta}, th = {theta, theta};
  const P fv = omt * tr / c23 + th * (D * D + one) / c;
  const P w = {e0.weight, e1.weight};
  const P wf = w * fv;
  f[0] = wf[0];
  f[1] = wf[1];
  if(!grad0)
    return;
  const P two = {2., 2.}, neg_omt = {-(1. - theta), -(1. - theta)}, two_thirds = {2. / 3., 2. / 3.};
  const P a1 = omt * two / c23;
  const P a2 = neg_omt * two_thirds * tr * cd / (c23 * c) + th * (two * D / c - (D * D + one) * cd / (c * c));
  P G[3][3];
  for(int a = 0; a < 3; ++a)
    for(int k = 0; k < 3; ++k)
      G[a][k] = w * (a1 * J[a][k] + a2 * C[a][k]);
  for(int a = 0; a < 3; ++a)
  {
    P sum = {0., 0.};
    for(int k = 0; k < 3; ++k)
    {
      const std::size_t k0 = std::size_t(k * 3 + 0), k1 = std::size_t(k * 3 + 1), k2 = std::size_t(k * 3 + 2);
      const P m0 = {e0.minv[k0], e1.minv[k0]}, m1 = {e0.minv[k1], e1.minv[k1]}, m2 = {e0.minv[k2], e1.minv[k2]};
      const P gk = G[a][0] * m0 + G[a][1] * m1 + G[a][2] * m2;
      grad0[3 * (k + 1) + a] = gk[0];
      grad1[3 * (k + 1) + a] = gk[1];
      sum += gk;
    }
    grad0[a] = -sum[0];
    grad1[a] = -sum[1];
  }
}

// foldover_term() of two triangles at once, the same operations in the same order lane by lane
inline void foldover_terms(const Foldover_free_triangle& e0, const Foldover_free_triangle& e1, const double* x,
                           double eps, double theta, double* grad0, double* grad1, double f[2])
{
  typedef Foldover_pair P;
  P J[2][2];
  {
    P X[2][2];
    for(int a = 0; a < 2; ++a)
      for(int k = 0; k < 2; ++k)
      {
        const std::size_t i = std::size_t(2 * (k + 1) + a), o = std::size_t(a);
        const P p = {x[e0.x[i]], x[e1.x[i]]}, q = {x[e0.x[o]], x[e1.x[o]]};
        X[a][k] = p - q;
      }
    for(int a = 0; a < 2; ++a)
      for(int c = 0; c < 2; ++c)
      {
        const std::size_t c0 = std::size_t(0 * 2 + c), c1 = std::size_t(1 * 2 + c);
        const P m0 = {e0.minv[c0], e1.minv[c0]}, m1 = {e0.minv[c1], e1.minv[c1]};
        J[a][c] = X[a][0] * m0 + X[a][1] * m1;
      }
  }
  const P C[2][2] = {{J[1][1], -J[1][0]}, {-J[0][1], J[0][0]}};
  const P D = J[0][0] * J[1][1] - J[0][1] * J[1][0];
  const P tr = J[0][0] * J[0][0] + J[0][1] * J[0][1] + J[1][0] * J[1][0] + J[1][1] * J[1][1];
  P c, cd;
  foldover_chi(D, eps, c, cd);
  const P one = {1., 1.}, omt = {1. - theta, 1. - theta}, th = {theta, theta};
  const P fv = omt * tr / c + th * (D * D + one) / c;
  const P w = {e0.weight, e1.weight};
  const P wf = w * fv;
  f[0] = wf[0];
  f[1] = wf[1];
  if(!grad0)
    return;
  const P two = {2., 2.}, neg_omt = {-(1. - theta), -(1. - theta)};
  const P a1 = omt * two / c;
  const P a2 = neg_omt * tr * cd / (c * c) + th * (two * D / c - (D * D + one) * cd / (c * c));
  P G[2][2];
  for(int a = 0; a < 2; ++a)
    for(int k = 0; k < 2; ++k)
      G[a][k] = w * (a1 * J[a][k] + a2 * C[a][k]);
  for(int a = 0; a < 2; ++a)
  {
    P sum = {0., 0.};
    for(int k = 0; k < 2; ++k)
    {
      const std::size_t k0 = std::size_t(k * 2 + 0), k1 = std::size_t(k * 2 + 1);
      const P m0 = {e0.minv[k0], e1.minv[k0]}, m1 = {e0.minv[k1], e1.minv[k1]};
      const P gk = G[a][0] * m0 + G[a][1] * m1;
      grad0[2 * (k + 1) + a] = gk[0];
      grad1[2 * (k + 1) + a] = gk[1];
      sum += gk;
    }
    grad0[a] = -sum[0];
    grad1[a] = -sum[1];
  }
}
#endif

// the same for a surface triangle in its chart plane, with f_eps(J) = (1 - theta) * trace(J^T J) /
// chi + theta * (det J^2 + 1) / chi (grad[2 k + a]: corner k, in-plane axis a)
inline double foldover_term(const Foldover_free_triangle& el, const double* x, double eps, double theta, double* grad)
{
  double J[2][2];
  foldover_jacobian(el, x, J);
  const double C[2][2] = {{J[1][1], -J[1][0]}, {-J[0][1], J[0][0]}};
  const double D = J[0][0] * J[1][1] - J[0][1] * J[1][0];
  const double tr = J[0][0] * J[0][0] + J[0][1] * J[0][1] + J[1][0] * J[1][0] + J[1][1] * J[1][1];
  const double r = std::sqrt(eps * eps + D * D);
  const double c = foldover_chi(D, eps, r), cd = foldover_chi_derivative(D, r);
  const double f = (1. - theta) * tr / c + theta * (D * D + 1.) / c;
  if(grad)
  {
    const double a1 = (1. - theta) * 2. / c;
    const double a2 = -(1. - theta) * tr * cd / (c * c) + theta * (2. * D / c - (D * D + 1.) * cd / (c * c));
    double G[2][2];
    for(int a = 0; a < 2; ++a)
      for(int k = 0; k < 2; ++k)
        G[a][k] = el.weight * (a1 * J[a][k] + a2 * C[a][k]);
    for(int a = 0; a < 2; ++a)
    {
      double s = 0.;
      for(int k = 0; k < 2; ++k)
      {
        const double gk = G[a][0] * el.minv[std::size_t(k * 2 + 0)] + G[a][1] * el.minv[std::size_t(k * 2 + 1)];
        grad[2 * (k + 1) + a] = gk;
        s += gk;
      }
      grad[a] = -s;
    }
  }
  return el.weight * f;
}

// the permutation that sorts the points c (e.g. element centroids) along a Morton (Z-order) curve
// of 10 bits per axis in their bounding box, ties in the given order. Elements stored in this order
// share their vertices with their neighbours in memory, which keeps the accesses of the energy and
// of its gradient local (TetGen's order is not: the tetrahedra around a point are spread over the
// whole array).
inline std::vector<std::size_t> morton_order(const std::vector<Vec3>& c)
{
  std::vector<std::size_t> order(c.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  if(c.empty())
    return order;
  Vec3 lo = c[0], hi = c[0];
  for(const Vec3& p : c)
    for(int a = 0; a < 3; ++a)
    {
      lo[a] = std::min(lo[a], p[a]);
      hi[a] = std::max(hi[a], p[a]);
    }
  auto spread = [](std::uint64_t v) { // the 10 bits of v, two zero bits after each
    v &= 0x3ff;
    v = (v | (v << 16)) & 0x30000ff;
    v = (v | (v << 8)) & 0x300f00f;
    v = (v | (v << 4)) & 0x30c30c3;
    v = (v | (v << 2)) & 0x9249249;
    return v;
  };
  std::vector<std::uint64_t> key(c.size(), 0);
  for(std::size_t i = 0; i < c.size(); ++i)
    for(int a = 0; a < 3; ++a)
    {
      const double extent = hi[a] - lo[a];
      const double t = extent > 0. ? (c[i][a] - lo[a]) / extent : 0.;
      const std::uint64_t q = std::uint64_t(std::min(1023., std::max(0., std::floor(t * 1023.))));
      key[i] |= spread(q) << a;
    }
  std::stable_sort(order.begin(), order.end(), [&key](std::size_t i, std::size_t j) { return key[i] < key[j]; });
  return order;
}

} // namespace internal
} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_INTERNAL_DEFORMATION_FOLDOVER_FREE_TERMS_H
