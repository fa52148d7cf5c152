// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team

#ifndef CGAL_POLYCUBE_INTERNAL_LABELING_FEASIBILITY_H
#define CGAL_POLYCUBE_INTERNAL_LABELING_FEASIBILITY_H

#include <CGAL/Polycube/Labeling_energy.h>
#include <CGAL/Polycube/label.h>

#include <cstddef>
#include <limits>
#include <vector>

namespace CGAL {
namespace Polycube {
namespace internal {

// Faces sharing an edge or a vertex with each face (the pairs on which opposite labels are forbidden).
inline std::vector<std::vector<std::size_t> > face_neighbors(const Labeling_energy& E)
{
  std::vector<std::vector<std::size_t> > nb(E.number_of_faces());
  for(const auto& ep : E.edge_pairs())
  {
    nb[ep.p].push_back(ep.q);
    nb[ep.q].push_back(ep.p);
  }
  for(const auto& vp : E.vertex_pairs())
  {
    nb[vp.first].push_back(vp.second);
    nb[vp.second].push_back(vp.first);
  }
  return nb;
}

// Greedy repair of a labeling so that a constrained graph cut can start from it: a free face is in
// conflict when a neighbour carries the opposite label or when its own label has an infinite cost
// (`cost(f, l)` returns +infinity for a forbidden label); it takes the label with the fewest
// conflicts, then the lowest cost. Fixed faces never change. Returns false if conflicts remain.
template <typename Cost>
bool make_feasible(const std::vector<std::vector<std::size_t> >& neighbors, const std::vector<char>& fixed,
                   const Cost& cost, std::vector<std::size_t>& labels, int max_passes = 20)
{
  const double inf = std::numeric_limits<double>::infinity();
  for(int pass = 0; pass < max_passes; ++pass)
  {
    bool conflict = false;
    for(std::size_t f = 0; f < labels.size(); ++f)
    {
      bool bad = !(cost(f, labels[f]) < inf);
      for(std::size_t g : neighbors[f])
        if(are_opposite_labels(labels[f], labels[g]))
          bad = true;
      if(!bad)
        continue;
      conflict = true;
      if(fixed[f])
        continue;
      std::size_t best = labels[f];
      std::size_t best_conflicts = (std::numeric_limits<std::size_t>::max)();
      double best_cost = inf;
      for(std::size_t l = 0; l < NUMBER_OF_LABELS; ++l)
      {
        const double c = cost(f, l);
        std::size_t n = (c < inf) ? 0 : 1000;
        for(std::size_t g : neighbors[f])
          if(are_opposite_labels(l, labels[g]))
            ++n;
        if(n < best_conflicts || (n == best_conflicts && c < best_cost))
        {
          best = l;
          best_conflicts = n;
          best_cost = c;
        }
      }
      labels[f] = best;
    }
    if(!conflict)
      return true;
  }
  return false;
}

} // namespace internal
} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_INTERNAL_LABELING_FEASIBILITY_H
