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
    double gg = 0., acc = 0.;
    {
      const double* sk = ms > 0 ? S[ms - 1].data() : g.data();
      for(std::size_t i = 0; i < n; ++i)
      {
        d[i] = -g[i];
        gg += g[i] * g[i];
        acc += sk[i] * d[i];
      }
    }
    if(!(gg > 0.))
      return;
    for(std::size_t k = ms; k-- > 0;)
    {
      alpha[k] = rho[k] * acc; // alpha_k = rho_k s_k.d
      const double ak = alpha[k];
      const double* yk = Y[k].data();
      const double* sp = k > 0 ? S[k - 1].data() : g.data();
      double next = 0.;
      for(std::size_t i = 0; i < n; ++i)
      {
        d[i] -= ak * yk[i];
        next += sp[i] * d[i];
      }
      acc = next;
    }
    // without curvature pairs, a first step that moves the unknowns by about 1e-3
    const double gamma = ms == 0 ? 1e-3 / std::sqrt(gg) : SY.back() / YY.back();
    {
      const double* y0 = ms > 0 ? Y[0].data() : g.data();
      acc = 0.;
      for(std::size_t i = 0; i < n; ++i)
      {
        d[i] *= gamma;
        acc += y0[i] * d[i];
      }
    }
    for(std::size_t k = 0; k < ms; ++k)
    {
      const double c = alpha[k] - rho[k] * acc; // alpha_k - rho_k y_k.d
      const double* sk = S[k].data();
      const double* yn = k + 1 < ms ? Y[k + 1].data() : g.data();
      double next = 0.;
      for(std::size_t i = 0; i < n; ++i)
      {
        d[i] += sk[i] * c;
        next += yn[i] * d[i];
      }
      acc = next;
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
    double sy = 0., yy = 0.;
    for(std::size_t i = 0; i < n; ++i)
    {
      gn[i] = full_gradient[idx[i]];
      sv[i] = xn[idx[i]] - x[idx[i]];
      yv[i] = gn[i] - g[i];
      x[idx[i]] = xn[idx[i]];
      sy += sv[i] * yv[i];
      yy += yv[i] * yv[i];
    }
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
