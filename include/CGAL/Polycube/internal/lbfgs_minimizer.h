// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// L-BFGS (two-loop recursion, memory 10) with a backtracking Armijo line search, for the
// untangling of deformation_foldover_free.h. Every sum is taken in a fixed order (that of the
// unknowns), so that the iterates do not depend on the machine's threads.

#ifndef CGAL_POLYCUBE_INTERNAL_LBFGS_MINIMIZER_H
#define CGAL_POLYCUBE_INTERNAL_LBFGS_MINIMIZER_H

#include <cmath>
#include <cstddef>
#include <deque>
#include <utility>
#include <vector>

namespace CGAL {
namespace Polycube {
namespace internal {

// The passes of the two-loop recursion. Each returns its dot product, summed in the order of the
// unknowns. They are kept out of line: inlined into lbfgs_minimize(), GCC 12 keeps the accumulators
// in memory, which puts a store and a load into each chain of dependent additions (about 1.6 times
// the time of a pass).
#if defined(__GNUC__)
#define CGAL_POLYCUBE_OUT_OF_LINE __attribute__((noinline))
#else
#define CGAL_POLYCUBE_OUT_OF_LINE
#endif

// a[0] + a[1] + ... + a[n - 1], in this order
CGAL_POLYCUBE_OUT_OF_LINE inline double sum_in_order(const double* a, std::size_t n)
{
  double s = 0.;
  for(std::size_t i = 0; i < n; ++i)
    s += a[i];
  return s;
}

// d = -g; returns (g.g, s.d)
CGAL_POLYCUBE_OUT_OF_LINE inline std::pair<double, double> lbfgs_negate_dot(double* d, const double* g, const double* s, std::size_t n)
{
  double gg = 0., acc = 0.;
  for(std::size_t i = 0; i < n; ++i)
  {
    d[i] = -g[i];
    gg += g[i] * g[i];
    acc += s[i] * d[i];
  }
  return std::make_pair(gg, acc);
}

// d -= a * y; returns s.d
CGAL_POLYCUBE_OUT_OF_LINE inline double lbfgs_subtract_dot(double* d, double a, const double* y, const double* s, std::size_t n)
{
  double acc = 0.;
  for(std::size_t i = 0; i < n; ++i)
  {
    d[i] -= a * y[i];
    acc += s[i] * d[i];
  }
  return acc;
}

// d *= gamma; returns y.d
CGAL_POLYCUBE_OUT_OF_LINE inline double lbfgs_scale_dot(double* d, double gamma, const double* y, std::size_t n)
{
  double acc = 0.;
  for(std::size_t i = 0; i < n; ++i)
  {
    d[i] *= gamma;
    acc += y[i] * d[i];
  }
  return acc;
}

// d += s * c; returns y.d
CGAL_POLYCUBE_OUT_OF_LINE inline double lbfgs_add_dot(double* d, const double* s, double c, const double* y, std::size_t n)
{
  double acc = 0.;
  for(std::size_t i = 0; i < n; ++i)
  {
    d[i] += s[i] * c;
    acc += y[i] * d[i];
  }
  return acc;
}

// x = xn over idx, with the new gradient gn, s = xn - x and y = gn - g; returns (s.y, y.y)
CGAL_POLYCUBE_OUT_OF_LINE inline std::pair<double, double> lbfgs_accept(std::vector<double>& x, const std::vector<double>& xn,
                                              const std::vector<std::size_t>& idx, const std::vector<double>& full_gradient,
                                              const std::vector<double>& g, std::vector<double>& gn, std::vector<double>& s,
                                              std::vector<double>& y)
{
  double sy = 0., yy = 0.;
  for(std::size_t i = 0; i < idx.size(); ++i)
  {
    gn[i] = full_gradient[idx[i]];
    s[i] = xn[idx[i]] - x[idx[i]];
    y[i] = gn[i] - g[i];
    x[idx[i]] = xn[idx[i]];
    sy += s[i] * y[i];
    yy += y[i] * y[i];
  }
  return std::make_pair(sy, yy);
}

// Minimizes energy(x) over the unknowns x[idx[i]] (the others stay), from x, for at most
// max_iterations iterations. energy(y, &gradient) returns the energy at y and writes its gradient
// over all unknowns (gradient has the size of x); stop(it) is asked after each iteration whether
// to stop (e.g. at a work or time limit). It also stops when an iteration decreases the energy
// by less than 1e-10 of its value, or when the line search fails (x then stays at the last iterate).
template <class Energy, class Stop>
void lbfgs_minimize(std::vector<double>& x, const std::vector<std::size_t>& idx, std::vector<double>& full_gradient,
                    unsigned int max_iterations, Energy&& energy, Stop&& stop)
{
  const std::size_t n = idx.size(), m = 10;
  if(n == 0)
    return;
  // the curvature pairs, oldest first, with 1 / (s.y) and (s.y, y.y) of each; the vectors of a
  // pair that leaves the memory are reused for the next one
  std::deque<std::vector<double> > S, Y;
  std::deque<double> rho, SY, YY;
  std::vector<double> g(n), gn(n), d(n), alpha(m), xn = x, sv, yv;
  double e = energy(x, &full_gradient);
  for(std::size_t i = 0; i < n; ++i)
    g[i] = full_gradient[idx[i]];
  for(unsigned int it = 0; it < max_iterations; ++it)
  {
    // d = -H g by the two-loop recursion. Each update of d shares its pass with the dot product
    // that follows it (every dot product summed in the order of the unknowns): the dot products
    // are chains of dependent additions, the updates ride along.
    const std::size_t ms = S.size();
    const std::pair<double, double> first = lbfgs_negate_dot(d.data(), g.data(), ms > 0 ? S[ms - 1].data() : g.data(), n);
    const double gg = first.first;
    double acc = first.second;
    if(!(gg > 0.))
      return;
    for(std::size_t k = ms; k-- > 0;)
    {
      alpha[k] = rho[k] * acc; // alpha_k = rho_k s_k.d
      acc = lbfgs_subtract_dot(d.data(), alpha[k], Y[k].data(), k > 0 ? S[k - 1].data() : g.data(), n);
    }
    // without curvature pairs, a first step that moves the unknowns by about 1e-3
    const double gamma = ms == 0 ? 1e-3 / std::sqrt(gg) : SY.back() / YY.back();
    acc = lbfgs_scale_dot(d.data(), gamma, ms > 0 ? Y[0].data() : g.data(), n);
    for(std::size_t k = 0; k < ms; ++k)
    {
      const double c = alpha[k] - rho[k] * acc; // alpha_k - rho_k y_k.d
      acc = lbfgs_add_dot(d.data(), S[k].data(), c, k + 1 < ms ? Y[k + 1].data() : g.data(), n);
    }
    double gd = acc; // g.d
    if(!(gd < 0.))
    {
      // not a descent direction: restart from the gradient
      S.clear();
      Y.clear();
      rho.clear();
      SY.clear();
      YY.clear();
      for(std::size_t i = 0; i < n; ++i)
        d[i] = -g[i] * 1e-3 / std::sqrt(gg);
      gd = -1e-3 * std::sqrt(gg);
    }
    double step = 1., en = 0.;
    bool ok = false;
    for(int ls = 0; ls < 40; ++ls)
    {
      for(std::size_t i = 0; i < n; ++i)
        xn[idx[i]] = x[idx[i]] + step * d[i];
      en = energy(xn, &full_gradient);
      if(std::isfinite(en) && en <= e + 1e-4 * step * gd)
      {
        ok = true;
        break;
      }
      step *= 0.5;
    }
    if(!ok)
    {
      for(std::size_t i = 0; i < n; ++i)
        xn[idx[i]] = x[idx[i]];
      return;
    }
    sv.resize(n);
    yv.resize(n);
    const std::pair<double, double> curvature = lbfgs_accept(x, xn, idx, full_gradient, g, gn, sv, yv);
    const double sy = curvature.first, yy = curvature.second;
    const double decrease = e - en;
    g.swap(gn);
    e = en;
    if(sy > 1e-300)
    {
      SY.push_back(sy);
      YY.push_back(yy);
      S.push_back(std::move(sv));
      Y.push_back(std::move(yv));
      rho.push_back(1. / sy);
      sv.clear();
      yv.clear();
      if(S.size() > m)
      {
        sv = std::move(S.front());
        yv = std::move(Y.front());
        S.pop_front();
        Y.pop_front();
        rho.pop_front();
        SY.pop_front();
        YY.pop_front();
      }
    }
    if(decrease <= 1e-10 * std::abs(e))
      return;
    if(stop(it))
      return;
  }
}

} // namespace internal
} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_INTERNAL_LBFGS_MINIMIZER_H
