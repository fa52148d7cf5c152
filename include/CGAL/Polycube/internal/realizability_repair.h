// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// Greedy relabelings that make a labeling realizable by chart planes (polycube_plane_order.h):
// around each side whose plane order lies on a cycle, or each chart whose loops do not turn as a
// polygon's, a small chart (at most 1/40 of the faces) is absorbed by its neighbour, one ring of
// faces is moved across the side, or the side is flipped (the faces of both charts along it take
// the label of the third charts at its two corners). A move is kept when the number of
// unrealizable sides and charts drops; the result is a labeling the caller accepts, reached either
// by accepted moves only or by a path that passes through refused labelings.

#ifndef CGAL_POLYCUBE_INTERNAL_REALIZABILITY_REPAIR_H
#define CGAL_POLYCUBE_INTERNAL_REALIZABILITY_REPAIR_H

#include <CGAL/Polycube/internal/deformation_corner_repair.h>
#include <CGAL/Polycube/internal/polycube_plane_order.h>

#include <algorithm>
#include <cstddef>
#include <set>
#include <vector>

namespace CGAL {
namespace Polycube {
namespace internal {

// One greedy path of moves, each lowering the score, from `labels` (relabeled in place). With
// `accept_each_move`, every move must satisfy `accept`; otherwise the path goes through labelings
// `accept` refuses (e.g. a move that leaves a chart with three neighbours, which the next move
// completes), and `labels` ends as the accepted labeling of lowest score met on it (the start when
// none is better). Returns the moves up to that labeling and its score through `score`.
inline std::size_t realizability_path(const std::vector<Tri>& tris, const std::vector<Vec3>& points,
                                      const std::vector<std::vector<std::size_t> >& vertex_faces,
                                      const Triangle_adjacency& adjacency, std::vector<std::size_t>& labels,
                                      const Labeling_acceptance& accept, bool accept_each_move, std::size_t max_moves,
                                      std::size_t& score)
{
  const std::size_t none = std::size_t(-1);
  Unrealizable_labeling u = unrealizable_labeling(tris, points, labels, &adjacency);
  std::vector<std::size_t> best_labels;
  std::size_t best_moves = 0, best_score = u.score();
  std::size_t moves = 0;
  while(moves < max_moves && u.size() > 0)
  {
    const Chart_decomposition cd = compute_charts(tris, labels, &adjacency);
    // the sides to work on: those on a cycle of orders and those of the charts that miscount,
    // around the smallest charts first
    std::vector<std::size_t> bad = u.cyclic_sides;
    for(std::size_t c : u.charts_to_rework())
      for(std::size_t s = 0; s < u.sides.size(); ++s)
        if(u.sides[s].chart == c)
          bad.push_back(s);
    auto smaller = [&](std::size_t s) { return std::min(u.chart_faces[u.sides[s].chart], u.chart_faces[u.sides[s].neighbor]); };
    std::stable_sort(bad.begin(), bad.end(), [&](std::size_t a, std::size_t b) { return smaller(a) < smaller(b); });
    bool kept = false;
    // the sides of one pair of charts give the same candidates (and each side is listed from both
    // of its charts): each candidate is scored once per labeling
    std::set<std::vector<std::size_t> > tried;
    for(std::size_t s : bad)
    {
      const Chart_side& sd = u.sides[s];
      const std::size_t A = sd.chart, N = sd.neighbor, lA = cd.chart_label[A], lN = cd.chart_label[N];
      std::vector<std::vector<std::size_t> > faces;
      std::vector<std::size_t> to;
      auto chart_faces = [&](std::size_t c) {
        std::vector<std::size_t> r;
        for(std::size_t f = 0; f < tris.size(); ++f)
          if(cd.face_chart[f] == c)
            r.push_back(f);
        return r;
      };
      if(u.chart_faces[A] <= tris.size() / 40)
      {
        faces.push_back(chart_faces(A));
        to.push_back(lN);
      }
      if(u.chart_faces[N] <= tris.size() / 40)
      {
        faces.push_back(chart_faces(N));
        to.push_back(lA);
      }
      // the faces of A and of N with a vertex on a face of the other
      std::vector<std::size_t> ring_a, ring_n;
      for(std::size_t f = 0; f < tris.size(); ++f)
      {
        const std::size_t c = cd.face_chart[f];
        if(c != A && c != N)
          continue;
        const std::size_t other = c == A ? N : A;
        bool touches = false;
        for(std::size_t v : tris[f])
          for(std::size_t g : vertex_faces[v])
            touches = touches || cd.face_chart[g] == other;
        if(touches)
          (c == A ? ring_a : ring_n).push_back(f);
      }
      // flip: both rings take the label of the third charts at the two corners (one label)
      auto third = [&](std::size_t corner) {
        for(std::size_t g : vertex_faces[corner])
          if(cd.face_chart[g] != A && cd.face_chart[g] != N)
            return cd.face_chart[g];
        return none;
      };
      const std::size_t M = third(sd.first), O = third(sd.last);
      if(M != none && O != none && cd.chart_label[M] == cd.chart_label[O])
      {
        std::vector<std::size_t> strip = ring_a;
        strip.insert(strip.end(), ring_n.begin(), ring_n.end());
        faces.push_back(strip);
        to.push_back(cd.chart_label[M]);
      }
      faces.push_back(ring_a);
      to.push_back(lN);
      faces.push_back(ring_n);
      to.push_back(lA);
      for(std::size_t k = 0; k < faces.size() && !kept; ++k)
      {
        if(faces[k].empty())
          continue;
        std::vector<std::size_t> key = faces[k];
        std::sort(key.begin(), key.end());
        key.push_back(to[k]);
        if(!tried.insert(std::move(key)).second)
          continue;
        std::vector<std::size_t> candidate = labels;
        for(std::size_t f : faces[k])
          candidate[f] = to[k];
        // the score first: the caller's acceptance (e.g. a validity analysis) is the dearer test
        Unrealizable_labeling v = unrealizable_labeling(tris, points, candidate, &adjacency);
        if(v.score() < u.score() && (!accept_each_move || !accept || accept(candidate)))
        {
          labels.swap(candidate);
          u = std::move(v);
          kept = true;
        }
      }
      if(kept)
        break;
    }
    if(!kept)
      break;
    ++moves;
    if(!accept_each_move && u.score() < best_score && (!accept || accept(labels)))
    {
      best_labels = labels;
      best_moves = moves;
      best_score = u.score();
    }
  }
  if(accept_each_move)
  {
    score = u.score();
    return moves;
  }
  if(best_moves > 0)
    labels.swap(best_labels);
  else
    labels.clear(); // no accepted labeling better than the start
  score = best_score;
  return best_moves;
}

// Returns the number of moves kept; `labels` is relabeled in place. `points` are the input
// positions, `accept` decides whether a labeling may be kept (e.g. valid). Two greedy paths are
// walked: one where every move is accepted, and one that may pass through refused labelings (a
// single move can break what the next one restores); the accepted labeling of lowest score wins.
inline std::size_t repair_unrealizable_labeling(const std::vector<Tri>& tris, const std::vector<Vec3>& points,
                                                std::vector<std::size_t>& labels, const Labeling_acceptance& accept,
                                                std::size_t max_moves = 32)
{
  std::vector<std::vector<std::size_t> > vertex_faces(points.size());
  for(std::size_t f = 0; f < tris.size(); ++f)
    for(std::size_t v : tris[f])
      vertex_faces[v].push_back(f);
  const Triangle_adjacency adjacency(tris);
  std::vector<std::size_t> each = labels;
  std::size_t each_score = 0;
  const std::size_t each_moves =
    realizability_path(tris, points, vertex_faces, adjacency, each, accept, true, max_moves, each_score);
  if(!accept || each_score == 0)
  {
    labels.swap(each);
    return each_moves;
  }
  std::vector<std::size_t> through = labels;
  std::size_t through_score = 0;
  const std::size_t through_moves =
    realizability_path(tris, points, vertex_faces, adjacency, through, accept, false, max_moves, through_score);
  if(through_moves > 0 && through_score < each_score)
  {
    labels.swap(through);
    return through_moves;
  }
  labels.swap(each);
  return each_moves;
}

} // namespace internal
} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_INTERNAL_REALIZABILITY_REPAIR_H
