// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// A last, greedy clean-up of the exact PolyCube after the untangling: the barrier energy can stop in
// a configuration where single vertices are stuck on the wrong side of their star. Each free vertex
// of an inverted element is moved toward the centroid of its neighbours along its free axes (all
// three for an interior vertex; in its plane for a chart interior vertex; along its edge for a
// chart boundary vertex; never for a corner), with a few step lengths, and a move is kept only when
// its star (the tetrahedra and surface triangles around it) then has fewer inverted elements. Each
// kept move lowers the total number of inverted elements, planarity and the chart planes are kept.
// When the steps toward the centroid leave inverted elements in its star, the vertex also tries the
// best point of each line through it along a free axis, toward the centroid, or along the gradient
// of an inverted element of its star: along a line, the orientation of every element of its star
// is affine, so the interval where the most of them are positive is found by one sweep. Last, a
// relaxation projects it in turn on the most violated of the half-spaces where the elements of its
// star are positive. When no single move helps, paired moves are tried: a vertex of an inverted
// element goes where that element is positive, the vertices of what this inverts make their best
// single moves, and, when few elements are left, what stays inverted gets a paired move in turn.
//
// When the work limit of the untangling stops the repair rounds of the exact PolyCube, a triangle
// alone in its chart at a corner can stay inverted: it cannot span the corner of its PolyCube face.
// relabel_corners_locally() relabels it as a repair round would (repair_corner_sectors()), but
// instead of a new solve snaps the vertices of the relabeled faces to the planes of their new
// charts (read on the other vertices of those charts) and runs the greedy moves again.

#ifndef CGAL_POLYCUBE_INTERNAL_DEFORMATION_LOCAL_MOVES_H
#define CGAL_POLYCUBE_INTERNAL_DEFORMATION_LOCAL_MOVES_H

#include <CGAL/Polycube/label.h>
#include <CGAL/Polycube/internal/deformation_corner_repair.h>
#include <CGAL/Polycube/internal/deformation_hard_planarity.h>
#include <CGAL/Polycube/internal/deformation_tet_mesh.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <functional>
#include <map>
#include <set>
#include <vector>

namespace CGAL {
namespace Polycube {
namespace internal {

// The t in [-reach, reach] where the most of the affine functions m0 + slope t (given as pairs
// (m0, slope)) are positive: the middle of that interval, the one nearest to 0 among equals (0 when
// reach <= 0). One sweep over the sorted breakpoints.
inline double best_parameter_on_line(const std::vector<std::pair<double, double> >& affine, double reach)
{
  if(!(reach > 0.))
    return 0.;
  // (breakpoint, +1 / -1): the function becomes positive / stops being positive there
  std::vector<std::pair<double, int> > events;
  int count = 0; // positive at t = -reach
  for(const std::pair<double, double>& f : affine)
  {
    const double m0 = f.first, slope = f.second;
    if(slope == 0.)
    {
      count += m0 > 0. ? 1 : 0;
      continue;
    }
    count += m0 - reach * slope > 0. ? 1 : 0;
    const double b = -m0 / slope;
    if(b > -reach && b < reach)
      events.emplace_back(b, slope > 0. ? 1 : -1);
  }
  std::sort(events.begin(), events.end());
  int best_count = -1;
  double lo = -reach, best_t = 0.;
  for(std::size_t k = 0; k <= events.size(); ++k)
  {
    const double hi = k < events.size() ? events[k].first : reach;
    if(hi > lo)
    {
      const double mid = 0.5 * (lo + hi);
      if(count > best_count || (count == best_count && std::abs(mid) < std::abs(best_t)))
      {
        best_count = count;
        best_t = mid;
      }
    }
    if(k < events.size())
    {
      count += events[k].second;
      lo = hi;
    }
  }
  return best_t;
}

// The greedy moves described above, on the points `h` of a tetrahedral mesh whose first
// `number_of_surface_points` points are the surface (triangles `tris`, labels `labels`). `h` is
// modified in place; the mesh and the labels are not.
class Greedy_local_untangler
{
public:
  typedef std::pair<std::size_t, bool> Element; // (index, is a tetrahedron)

  Greedy_local_untangler(const Tetrahedral_mesh& tets, const std::vector<Tri>& tris, const std::vector<std::size_t>& labels,
                         std::size_t number_of_surface_points, std::vector<Vec3>& h)
    : tets_(tets), tris_(tris), labels_(labels), ns_(number_of_surface_points), h_(h),
      vertex_tets_(h.size()), vertex_tris_(number_of_surface_points)
  {
    for(std::size_t t = 0; t < tets.tetrahedra.size(); ++t)
      for(std::size_t v : tets.tetrahedra[t])
        vertex_tets_[v].push_back(t);
    for(std::size_t f = 0; f < tris.size(); ++f)
      for(std::size_t v : tris[f])
        vertex_tris_[v].push_back(f);
  }

  // only the inverted elements with a vertex v with (*region)[v] != 0 are tried, and only such
  // vertices make single moves (nullptr: all of them); with `strict`, the paired moves also move
  // only such vertices (without it, they can move the other vertices of the elements they try), so
  // that only the stars of the region change
  void restrict_to(const std::vector<char>* region, bool strict = false)
  {
    region_ = region;
    strict_region_ = strict;
  }

  // at most `n` paired moves are tried (5000 by default)
  void set_paired_call_budget(std::size_t n) { paired_call_budget_ = n; }

  // at most `max_passes` passes of single moves over the vertices of the inverted elements;
  // returns the number of moves kept
  std::size_t single_passes(unsigned int max_passes)
  {
    std::size_t kept = 0;
    for(unsigned int pass = 0; pass < max_passes; ++pass)
    {
      std::set<std::size_t> candidates;
      auto add = [&](std::size_t v) {
        if(in_region(v))
          candidates.insert(v);
      };
      for(const Tet& T : tets_.tetrahedra)
        if(is_inverted_tetrahedron(T, h_))
          std::for_each(T.begin(), T.end(), add);
      for(std::size_t f = 0; f < tris_.size(); ++f)
        if(is_flipped_triangle(tris_[f], labels_[f], h_))
          std::for_each(tris_[f].begin(), tris_[f].end(), add);
      std::size_t moved = 0;
      for(std::size_t v : candidates)
        moved += improve(v) ? 1 : 0;
      kept += moved;
      if(moved == 0)
        break;
    }
    return kept;
  }

  // at most `rounds` rounds of paired moves over the inverted elements, nested three levels deep
  // when at most 20 elements are inverted; returns the number of paired moves kept
  std::size_t paired_rounds(unsigned int rounds)
  {
    std::size_t kept = 0;
    for(unsigned int round = 0; round < rounds; ++round)
    {
      std::vector<Element> inverted;
      for(std::size_t t = 0; t < tets_.tetrahedra.size(); ++t)
        if(touches_region(tets_.tetrahedra[t]) && is_inverted_tetrahedron(tets_.tetrahedra[t], h_))
          inverted.emplace_back(t, true);
      for(std::size_t f = 0; f < tris_.size(); ++f)
        if(touches_region(tris_[f]) && is_flipped_triangle(tris_[f], labels_[f], h_))
          inverted.emplace_back(f, false);
      // nested paired moves only when few elements are left inverted (they branch)
      const unsigned int depth = inverted.size() <= 20 ? 3u : 0u;
      std::size_t gained = 0;
      for(const Element& E : inverted)
      {
        if(!is_inverted(E))
          continue;
        Journal j;
        gained += paired_move(E, depth, j) ? 1 : 0;
      }
      kept += gained;
      if(gained == 0)
        break;
    }
    return kept;
  }

  // the best single move of v: applied when its star then has fewer inverted elements
  bool improve(std::size_t v)
  {
    const std::array<bool, 3> free = free_axes(v);
    if(!free[0] && !free[1] && !free[2])
      return false;
    const std::size_t before = inverted_in_star(v);
    if(before == 0)
      return false;
    const std::set<std::size_t> nb = neighbours(v);
    if(nb.empty())
      return false;
    Vec3 centroid{{0., 0., 0.}};
    for(std::size_t u : nb)
      for(int a = 0; a < 3; ++a)
        centroid[a] += h_[u][a] / double(nb.size());
    double reach = 0.;
    for(std::size_t u : nb)
      reach = std::max(reach, norm3(sub3(h_[u], h_[v])));
    Move best{h_[v], before};
    steps_toward(v, centroid, free, best);
    if(best.inverted > 0)
      best_points_on_lines(v, centroid, free, reach, best);
    if(best.inverted > 0)
      relaxation(v, free, reach, best);
    if(best.inverted < before)
    {
      h_[v] = best.position;
      return true;
    }
    return false;
  }

private:
  // moves made while a paired move is tried: (vertex, its position before), to undo them
  typedef std::vector<std::pair<std::size_t, Vec3> > Journal;

  // a position of a vertex and the number of inverted elements of its star there
  struct Move
  {
    Vec3 position;
    std::size_t inverted;
  };

  // the axes along which a vertex may move: a surface vertex keeps the planes of its charts
  std::array<bool, 3> free_axes(std::size_t v) const
  {
    std::array<bool, 3> free{{true, true, true}};
    if(v < ns_)
      for(std::size_t f : vertex_tris_[v])
        free[label_axis(labels_[f])] = false;
    return free;
  }

  // the unit vectors of the free axes
  static std::vector<Vec3> axis_lines(const std::array<bool, 3>& free)
  {
    std::vector<Vec3> lines;
    for(int a = 0; a < 3; ++a)
      if(free[std::size_t(a)])
      {
        Vec3 e{{0., 0., 0.}};
        e[std::size_t(a)] = 1.;
        lines.push_back(e);
      }
    return lines;
  }

  // the neighbours a vertex is moved toward: through the tetrahedra for an interior vertex, along
  // the surface for a surface vertex
  std::set<std::size_t> neighbours(std::size_t v) const
  {
    std::set<std::size_t> nb;
    if(v < ns_)
    {
      for(std::size_t f : vertex_tris_[v])
        for(std::size_t u : tris_[f])
          nb.insert(u);
    }
    else
    {
      for(std::size_t t : vertex_tets_[v])
        for(std::size_t u : tets_.tetrahedra[t])
          nb.insert(u);
    }
    nb.erase(v);
    return nb;
  }

  bool is_inverted(const Element& E) const
  {
    return E.second ? is_inverted_tetrahedron(tets_.tetrahedra[E.first], h_)
                    : is_flipped_triangle(tris_[E.first], labels_[E.first], h_);
  }

  std::size_t inverted_in_star(std::size_t v) const
  {
    std::size_t k = 0;
    for(std::size_t t : vertex_tets_[v])
      k += is_inverted_tetrahedron(tets_.tetrahedra[t], h_) ? 1 : 0;
    if(v < ns_)
      for(std::size_t f : vertex_tris_[v])
        k += is_flipped_triangle(tris_[f], labels_[f], h_) ? 1 : 0;
    return k;
  }

  // calls f(element) for each element of the star of v
  template <typename F>
  void for_each_in_star(std::size_t v, F f) const
  {
    for(std::size_t t : vertex_tets_[v])
      f(Element(t, true));
    if(v < ns_)
      for(std::size_t x : vertex_tris_[v])
        f(Element(x, false));
  }

  // the orientation of element E with its vertex v at q (floating point: along a line through v it
  // is affine; the callers check the moves with the exact predicates)
  double measure(const Element& E, std::size_t v, const Vec3& q) const
  {
    const std::size_t e = E.first;
    if(E.second)
    {
      std::array<Vec3, 4> x;
      for(int k = 0; k < 4; ++k)
        x[std::size_t(k)] = tets_.tetrahedra[e][std::size_t(k)] == v ? q : h_[tets_.tetrahedra[e][std::size_t(k)]];
      return dot3(cross3(sub3(x[1], x[0]), sub3(x[2], x[0])), sub3(x[3], x[0]));
    }
    std::array<Vec3, 3> x;
    for(int k = 0; k < 3; ++k)
      x[std::size_t(k)] = tris_[e][std::size_t(k)] == v ? q : h_[tris_[e][std::size_t(k)]];
    const int a = int(label_axis(labels_[e])), i = (a + 1) % 3, j = (a + 2) % 3;
    const double o = (x[1][i] - x[0][i]) * (x[2][j] - x[0][j]) - (x[1][j] - x[0][j]) * (x[2][i] - x[0][i]);
    return o * double(label_sign(labels_[e]));
  }

  // the gradient of measure(E, v, .) at `at` within the free axes (it is affine in that position)
  Vec3 gradient(const Element& E, std::size_t v, const Vec3& at, const std::array<bool, 3>& free) const
  {
    const double m0 = measure(E, v, at);
    Vec3 g{{0., 0., 0.}};
    for(int a = 0; a < 3; ++a)
      if(free[std::size_t(a)])
      {
        Vec3 q = at;
        q[std::size_t(a)] += 1.;
        g[std::size_t(a)] = measure(E, v, q) - m0;
      }
    return g;
  }

  // the affine functions of t of the elements of the star of v along the line h[v] + t d, and
  // `extra` times the one of E when E is given
  std::vector<std::pair<double, double> > star_on_line(std::size_t v, const Vec3& d, const Element* E = nullptr,
                                                       std::size_t extra = 0) const
  {
    const Vec3 old = h_[v], one{{old[0] + d[0], old[1] + d[1], old[2] + d[2]}};
    std::vector<std::pair<double, double> > affine;
    for_each_in_star(v, [&](const Element& x) {
      const double m0 = measure(x, v, old);
      affine.emplace_back(m0, measure(x, v, one) - m0);
    });
    if(E)
    {
      const double m0 = measure(*E, v, old);
      for(std::size_t k = 0; k < extra; ++k)
        affine.emplace_back(m0, measure(*E, v, one) - m0);
    }
    return affine;
  }

  // tries h[v] at `q`: `best` takes it when its star has fewer inverted elements there
  void try_position(std::size_t v, const Vec3& q, Move& best)
  {
    const Vec3 old = h_[v];
    h_[v] = q;
    const std::size_t after = inverted_in_star(v);
    if(after < best.inverted)
      best = Move{q, after};
    h_[v] = old;
  }

  // steps of a few lengths toward the centroid of the neighbours, within the free axes
  void steps_toward(std::size_t v, const Vec3& centroid, const std::array<bool, 3>& free, Move& best)
  {
    const Vec3 old = h_[v];
    for(double step : {1., 0.5, 0.25, 0.75, 1.5})
    {
      Vec3 q = old;
      for(int a = 0; a < 3; ++a)
        if(free[std::size_t(a)])
          q[a] = old[a] + step * (centroid[a] - old[a]);
      try_position(v, q, best);
    }
  }

  // the best point of a few lines through the vertex: each free axis, toward the centroid, and
  // the direction in which each inverted element of its star grows fastest
  void best_points_on_lines(std::size_t v, const Vec3& centroid, const std::array<bool, 3>& free, double reach,
                            Move& best)
  {
    const Vec3 old = h_[v];
    std::vector<Vec3> lines = axis_lines(free);
    auto add_line = [&lines](const Vec3& d) {
      const double length = norm3(d);
      if(length > 0.)
        lines.push_back(Vec3{{d[0] / length, d[1] / length, d[2] / length}});
    };
    Vec3 toward{{0., 0., 0.}};
    for(int a = 0; a < 3; ++a)
      if(free[std::size_t(a)])
        toward[a] = centroid[a] - old[a];
    add_line(toward);
    if(free[0] + free[1] + free[2] > 1)
      for_each_in_star(v, [&](const Element& x) {
        if(is_inverted(x))
          add_line(gradient(x, v, old, free));
      });
    // the measures of the star are affine in the position of v: m0 + t g . d along h[v] + t d
    std::vector<std::pair<double, Vec3> > affine;
    for_each_in_star(v, [&](const Element& x) { affine.emplace_back(measure(x, v, old), gradient(x, v, old, free)); });
    std::vector<std::pair<double, double> > on_line(affine.size());
    for(const Vec3& d : lines)
    {
      for(std::size_t k = 0; k < affine.size(); ++k)
        on_line[k] = std::make_pair(affine[k].first, dot3(affine[k].second, d));
      const double t = best_parameter_on_line(on_line, reach);
      if(t != 0.)
        try_position(v, Vec3{{old[0] + t * d[0], old[1] + t * d[1], old[2] + t * d[2]}}, best);
    }
  }

  // relaxation (Agmon, Motzkin and Schoenberg): from the best point so far, projected in turn on
  // the most violated half-space of the star (within the free axes), with a small margin
  void relaxation(std::size_t v, const std::array<bool, 3>& free, double reach, Move& best)
  {
    const Vec3 q0 = best.position;
    Vec3 q = q0;
    // the measure of each element of the star is affine in the position of v: m0 + g . (q - q0)
    struct Affine
    {
      double m0;
      Vec3 g;
      double length;
    };
    std::vector<Affine> affine;
    for_each_in_star(v, [&](const Element& x) {
      const Vec3 g = gradient(x, v, q0, free);
      const double length = norm3(g);
      if(length > 0.)
        affine.push_back(Affine{measure(x, v, q0), g, length});
    });
    for(int iteration = 0; iteration < 60; ++iteration)
    {
      double worst = 0., worst_value = 0.;
      Vec3 worst_gradient{{0., 0., 0.}};
      const Vec3 dq = sub3(q, q0);
      for(const Affine& e : affine)
      {
        const double m = e.m0 + dot3(e.g, dq);
        // signed distance to the half-space boundary, minus the margin
        const double gap = m / e.length - 0.01 * reach;
        if(gap < worst)
        {
          worst = gap;
          worst_gradient = e.g;
          worst_value = m;
        }
      }
      if(worst >= 0.)
        break;
      const double g2 = dot3(worst_gradient, worst_gradient);
      const double target = 0.01 * reach * std::sqrt(g2);
      for(int a = 0; a < 3; ++a)
        q[std::size_t(a)] += (target - worst_value) / g2 * worst_gradient[std::size_t(a)];
    }
    try_position(v, q, best);
  }

  // the tetrahedra and triangles around the vertices moved since `mark`
  void stars(const Journal& j, std::size_t mark, std::set<std::size_t>& star_tets, std::set<std::size_t>& star_tris) const
  {
    for(std::size_t k = mark; k < j.size(); ++k)
    {
      const std::size_t v = j[k].first;
      star_tets.insert(vertex_tets_[v].begin(), vertex_tets_[v].end());
      if(v < ns_)
        star_tris.insert(vertex_tris_[v].begin(), vertex_tris_[v].end());
    }
  }

  std::size_t inverted_in(const std::set<std::size_t>& star_tets, const std::set<std::size_t>& star_tris) const
  {
    std::size_t k = 0;
    for(std::size_t t : star_tets)
      k += is_inverted_tetrahedron(tets_.tetrahedra[t], h_) ? 1 : 0;
    for(std::size_t f : star_tris)
      k += is_flipped_triangle(tris_[f], labels_[f], h_) ? 1 : 0;
    return k;
  }

  void undo(Journal& j, std::size_t mark)
  {
    while(j.size() > mark)
    {
      h_[j.back().first] = j.back().second;
      j.pop_back();
    }
  }

  // inverted elements around the vertices moved since `mark`: before those moves and now
  std::pair<std::size_t, std::size_t> counts_since(const Journal& j, std::size_t mark)
  {
    std::set<std::size_t> star_tets, star_tris;
    stars(j, mark, star_tets, star_tris);
    const std::size_t now = inverted_in(star_tets, star_tris);
    std::vector<std::pair<std::size_t, Vec3> > current;
    for(std::size_t k = j.size(); k-- > mark;)
    {
      current.emplace_back(j[k].first, h_[j[k].first]);
      h_[j[k].first] = j[k].second;
    }
    const std::size_t before = inverted_in(star_tets, star_tris);
    for(std::size_t k = current.size(); k-- > 0;)
      h_[current[k].first] = current[k].second;
    return std::make_pair(before, now);
  }

  // A paired move for E: a vertex v of E goes to the best point of a line where E is positive (its
  // star may get other inverted elements), then each vertex of the elements inverted around v
  // makes its best single move; with depth > 0, elements left inverted get a paired move of their
  // own. The moves are kept (in `j`) when the stars they touch have fewer inverted elements
  // together; returns whether they were.
  bool paired_move(const Element& E, unsigned int depth, Journal& j)
  {
    if(++paired_calls_ > paired_call_budget_)
      return false; // a deterministic bound on the work: the nested moves branch
    std::vector<std::size_t> vertices;
    if(E.second)
      vertices.assign(tets_.tetrahedra[E.first].begin(), tets_.tetrahedra[E.first].end());
    else
      vertices.assign(tris_[E.first].begin(), tris_[E.first].end());
    for(std::size_t v : vertices)
    {
      const std::array<bool, 3> free = free_axes(v);
      if((!free[0] && !free[1] && !free[2]) || (strict_region_ && !in_region(v)))
        continue;
      const Vec3 old = h_[v];
      // the lines: the free axes and the gradient of E
      std::vector<Vec3> lines = axis_lines(free);
      const Vec3 g = gradient(E, v, old, free);
      if(norm3(g) > 0.)
        lines.push_back(Vec3{{g[0] / norm3(g), g[1] / norm3(g), g[2] / norm3(g)}});
      double reach = 0.;
      for(std::size_t u : neighbours(v))
        reach = std::max(reach, norm3(sub3(h_[u], old)));
      const std::size_t star_size = vertex_tets_[v].size() + (v < ns_ ? vertex_tris_[v].size() : 0);
      for(const Vec3& d : lines)
      {
        // the star of v, E weighted so that the point found makes it positive if a point can
        const double t = best_parameter_on_line(star_on_line(v, d, &E, star_size), reach);
        if(t == 0.)
          continue;
        const std::size_t mark = j.size();
        j.emplace_back(v, old);
        for(int a = 0; a < 3; ++a)
          h_[v][a] = old[a] + t * d[a];
        if(is_inverted(E))
        {
          undo(j, mark);
          continue;
        }
        // the vertices of what this inverts around v make their best single moves
        std::set<std::size_t> others;
        for_each_in_star(v, [&](const Element& x) {
          if(!is_inverted(x))
            return;
          if(x.second)
            others.insert(tets_.tetrahedra[x.first].begin(), tets_.tetrahedra[x.first].end());
          else
            others.insert(tris_[x.first].begin(), tris_[x.first].end());
        });
        others.erase(v);
        for(std::size_t u : others)
        {
          if(strict_region_ && !in_region(u))
            continue;
          const Vec3 keep = h_[u];
          if(improve(u))
            j.emplace_back(u, keep);
        }
        if(depth > 0)
        {
          std::set<std::size_t> star_tets, star_tris;
          stars(j, mark, star_tets, star_tris);
          for(std::size_t x : star_tets)
            if(x != E.first || !E.second)
              if(is_inverted_tetrahedron(tets_.tetrahedra[x], h_))
                paired_move(Element(x, true), depth - 1, j);
          for(std::size_t x : star_tris)
            if(x != E.first || E.second)
              if(is_flipped_triangle(tris_[x], labels_[x], h_))
                paired_move(Element(x, false), depth - 1, j);
        }
        const std::pair<std::size_t, std::size_t> c = counts_since(j, mark);
        if(c.second < c.first)
          return true;
        undo(j, mark);
      }
    }
    return false;
  }

  bool in_region(std::size_t v) const { return region_ == nullptr || (*region_)[v] != 0; }

  template <class Element_vertices>
  bool touches_region(const Element_vertices& e) const
  {
    for(std::size_t v : e)
      if(in_region(v))
        return true;
    return false;
  }

  static constexpr std::size_t max_paired_calls = 5000;

  const Tetrahedral_mesh& tets_;
  const std::vector<Tri>& tris_;
  const std::vector<std::size_t>& labels_;
  const std::size_t ns_;
  std::vector<Vec3>& h_;
  std::vector<std::vector<std::size_t> > vertex_tets_, vertex_tris_;
  std::size_t paired_calls_ = 0;
  std::size_t paired_call_budget_ = max_paired_calls;
  const std::vector<char>* region_ = nullptr;
  bool strict_region_ = false;
};

// Moves the points `h` of the tetrahedral mesh (the first `number_of_surface_points` are the
// surface, whose triangles `tris` carry `labels`) as described above, at most `max_passes` passes
// of single moves over the vertices of inverted elements, then at most four rounds of paired moves
// (nested three levels deep when at most 20 elements are inverted; 5000 paired moves tried at
// most). With `region`, only the vertices v with (*region)[v] != 0 are tried, and the inverted
// elements with such a vertex. Returns the number of moves kept (a paired move counts once).
inline std::size_t greedy_local_untangling(const Tetrahedral_mesh& tets, const std::vector<Tri>& tris,
                                           const std::vector<std::size_t>& labels, std::size_t number_of_surface_points,
                                           std::vector<Vec3>& h, unsigned int max_passes = 10,
                                           const std::vector<char>* region = nullptr)
{
  Greedy_local_untangler untangler(tets, tris, labels, number_of_surface_points, h);
  untangler.restrict_to(region);
  const std::size_t kept = untangler.single_passes(max_passes);
  return kept + untangler.paired_rounds(4);
}

// Sets the axis coordinate of each vertex of `faces` to the plane of every chart of `labels` it
// lies on, read as the mean over the chart's other vertices (those not on `faces`). Returns false
// when a chart has no such vertex (nothing is changed then).
inline bool snap_to_chart_planes(const std::vector<Tri>& tris, const std::vector<std::size_t>& labels,
                                 const std::vector<std::size_t>& faces, std::size_t number_of_surface_points,
                                 std::vector<Vec3>& h)
{
  const Chart_decomposition cd = compute_charts(tris, labels);
  std::vector<char> moving(number_of_surface_points, 0);
  for(std::size_t f : faces)
    for(std::size_t v : tris[f])
      moving[v] = 1;
  // per chart: the sum and count of the axis coordinate over its fixed vertices (each counted once)
  std::vector<std::pair<double, std::size_t> > plane(cd.chart_label.size(), std::make_pair(0., std::size_t(0)));
  std::set<std::pair<std::size_t, std::size_t> > seen; // (chart, vertex)
  for(std::size_t f = 0; f < tris.size(); ++f)
  {
    const std::size_t c = cd.face_chart[f];
    for(std::size_t v : tris[f])
      if(!moving[v] && seen.insert(std::make_pair(c, v)).second)
      {
        plane[c].first += h[v][label_axis(cd.chart_label[c])];
        ++plane[c].second;
      }
  }
  std::map<std::size_t, std::set<std::size_t> > vertex_charts;
  for(std::size_t f = 0; f < tris.size(); ++f)
    for(std::size_t v : tris[f])
      if(moving[v])
        vertex_charts[v].insert(cd.face_chart[f]);
  for(const auto& vc : vertex_charts)
    for(std::size_t c : vc.second)
      if(plane[c].second == 0)
        return false;
  for(const auto& vc : vertex_charts)
    for(std::size_t c : vc.second)
      h[vc.first][label_axis(cd.chart_label[c])] = plane[c].first / double(plane[c].second);
  return true;
}

// The local corner repair described above, at most `max_rounds` times while it lowers the number
// of inverted tetrahedra and triangles; `accept` as for repair_corner_sectors(). Returns the
// number of faces relabeled (`labels` and `h` are changed only by the rounds kept).
inline std::size_t relabel_corners_locally(const Tetrahedral_mesh& tets, const std::vector<Tri>& tris,
                                           std::vector<std::size_t>& labels, std::size_t number_of_surface_points,
                                           std::vector<Vec3>& h, const Labeling_acceptance& accept,
                                           unsigned int max_rounds = 3)
{
  std::size_t relabeled = 0;
  std::size_t inverted = count_inverted_tetrahedra(tets, h) + count_flipped_triangles(tris, labels, h);
  for(unsigned int round = 0; round < max_rounds && inverted > 0; ++round)
  {
    std::vector<std::size_t> flipped;
    for(std::size_t f = 0; f < tris.size(); ++f)
      if(is_flipped_triangle(tris[f], labels[f], h))
        flipped.push_back(f);
    if(flipped.empty())
      break;
    std::vector<std::size_t> l = labels;
    if(repair_corner_sectors(tris, l, flipped, number_of_surface_points, accept) == 0)
      break;
    std::vector<std::size_t> changed;
    for(std::size_t f = 0; f < tris.size(); ++f)
      if(l[f] != labels[f])
        changed.push_back(f);
    std::vector<Vec3> g = h;
    if(!snap_to_chart_planes(tris, l, changed, number_of_surface_points, g))
      break;
    greedy_local_untangling(tets, tris, l, number_of_surface_points, g);
    const std::size_t after = count_inverted_tetrahedra(tets, g) + count_flipped_triangles(tris, l, g);
    if(after >= inverted)
      break;
    inverted = after;
    labels.swap(l);
    h.swap(g);
    relabeled += changed.size();
  }
  return relabeled;
}

} // namespace internal
} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_INTERNAL_DEFORMATION_LOCAL_MOVES_H
