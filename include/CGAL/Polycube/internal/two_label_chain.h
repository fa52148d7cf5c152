// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team

#ifndef CGAL_POLYCUBE_INTERNAL_TWO_LABEL_CHAIN_H
#define CGAL_POLYCUBE_INTERNAL_TWO_LABEL_CHAIN_H

#include <CGAL/assertions.h>

#include <array>
#include <cstddef>
#include <limits>
#include <vector>

namespace CGAL {
namespace Polycube {
namespace internal {

/*
 * Exact minimisation of a two-label energy on a chain or a cycle by dynamic programming:
 *
 *   E(x) = sum_i unary[i][x_i] + sum_{i in pairs} [x_i != x_{i+1}] * pairwise[i]
 *
 * where for a chain the pairs are (i, i+1), i = 0 .. n-2, and for a cycle also (n-1, 0), whose
 * cost is `pairwise[n-1]`. The pairwise terms must be non-negative (they are not required to be
 * submodular: a chain is a tree, the DP is exact for any pairwise cost).
 *
 * Chain: O(n). Cycle: the label of element 0 is fixed to 0, then to 1, and the best of the two
 * chain solutions (with the closing pair) is kept: O(2n).
 * Ties are broken deterministically: keep the previous label, then prefer label 0.
 * Buffers are reused between calls.
 */
class Two_label_chain_solver
{
public:
  // returns the minimal energy and writes the labels (0/1) into `labels[0 .. n)`.
  double solve(const std::array<double, 2>* unary, const double* pairwise, std::size_t n, bool cycle,
               unsigned char* labels)
  {
    if(n == 0)
      return 0.;
    if(!cycle || n == 1)
      return run(unary, pairwise, n, -1, 0., labels);
    const double e0 = run(unary, pairwise, n, 0, pairwise[n - 1], labels);
    best_.assign(labels, labels + n);
    const double e1 = run(unary, pairwise, n, 1, pairwise[n - 1], labels);
    if(e0 <= e1)
    {
      for(std::size_t i = 0; i < n; ++i)
        labels[i] = best_[i];
      return e0;
    }
    return e1;
  }

  // evaluates E(x) directly (for tests).
  static double energy(const std::array<double, 2>* unary, const double* pairwise, std::size_t n, bool cycle,
                       const unsigned char* labels)
  {
    double e = 0.;
    for(std::size_t i = 0; i < n; ++i)
    {
      e += unary[i][labels[i]];
      if(i + 1 < n && labels[i] != labels[i + 1])
        e += pairwise[i];
    }
    if(cycle && n > 1 && labels[n - 1] != labels[0])
      e += pairwise[n - 1];
    return e;
  }

private:
  // chain DP; `first` = -1 (free) or the forced label of element 0; `closing` is paid when the
  // last label differs from `first` (cycle).
  double run(const std::array<double, 2>* unary, const double* pairwise, std::size_t n, int first, double closing,
             unsigned char* labels)
  {
    const double inf = (std::numeric_limits<double>::max)();
    back_.resize(2 * n);
    std::array<double, 2> c = unary[0];
    if(first == 0)
      c[1] = inf;
    else if(first == 1)
      c[0] = inf;
    for(std::size_t i = 1; i < n; ++i)
    {
      CGAL_assertion(pairwise[i - 1] >= 0.);
      std::array<double, 2> d;
      for(int s = 0; s < 2; ++s)
      {
        const double stay = c[s];
        const double change = (c[1 - s] == inf) ? inf : c[1 - s] + pairwise[i - 1];
        if(stay <= change)
        {
          d[s] = stay;
          back_[2 * i + s] = static_cast<unsigned char>(s);
        }
        else
        {
          d[s] = change;
          back_[2 * i + s] = static_cast<unsigned char>(1 - s);
        }
        if(d[s] != inf)
          d[s] += unary[i][s];
      }
      c = d;
    }
    if(first >= 0)
    {
      const int other = 1 - first;
      if(c[other] != inf)
        c[other] += closing;
    }
    int s = (c[0] <= c[1]) ? 0 : 1;
    const double e = c[s];
    for(std::size_t i = n; i-- > 0;)
    {
      labels[i] = static_cast<unsigned char>(s);
      if(i > 0)
        s = back_[2 * i + s];
    }
    return e;
  }

  std::vector<unsigned char> back_, best_;
};

} // namespace internal
} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_INTERNAL_TWO_LABEL_CHAIN_H
