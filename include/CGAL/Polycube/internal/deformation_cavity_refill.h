// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// The last inverted tetrahedra of an exact PolyCube often have one interior vertex whose star has
// no point that sees its whole link from inside (an empty kernel): no move of that vertex helps,
// nor the split or the collapse of one of its edges. A few interior vertices S next to each other
// are then removed together, and the union of their stars (the cavity) is filled again by the cone
// from one new vertex over the cavity's boundary.
//
// The boundary of the cavity is made of the faces opposite the vertex of S of the tetrahedra with
// exactly one vertex in S (the other faces of the cavity's tetrahedra all hold a vertex of S). It
// must be one closed surface of genus 0 (every edge in two faces, Euler characteristic 2). The new
// vertex goes, in the input and in the PolyCube separately, to the point farthest inside the
// planes of the boundary faces (the Chebyshev centre of the kernel: a small linear program, solved
// exactly). When that point sees every face from inside in the input, the cone is a triangulation
// of the same ball: the input stays a valid tetrahedral mesh with the same surface triangles, and
// the input and the PolyCube keep a common connectivity (the volume map). A cavity is re-filled
// when the input cone is positive and the PolyCube cone has fewer inverted tetrahedra than the
// cavity.
//
// When no set of interior vertices does it, S may also hold surface vertices: the cavity is then
// the union of the stars of S, its boundary the faces of one of its tetrahedra only, and the
// surface triangles around the surface vertices of S are among them. The surface is unchanged; the
// cone's vertex is a new interior point when S has no interior vertex.

#ifndef CGAL_POLYCUBE_INTERNAL_DEFORMATION_CAVITY_REFILL_H
#define CGAL_POLYCUBE_INTERNAL_DEFORMATION_CAVITY_REFILL_H

#include <CGAL/Polycube/internal/deformation_hard_planarity.h>
#include <CGAL/Polycube/internal/deformation_tet_mesh.h>

#include <CGAL/Gmpzf.h>
#include <CGAL/QP_functions.h>
#include <CGAL/QP_models.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <map>
#include <set>
#include <utility>
#include <vector>

namespace CGAL {
namespace Polycube {
namespace internal {

// the cavity of a set S of interior vertices: its tetrahedra and its boundary faces (each with the
// orientation of its tetrahedron, completed by the new vertex at `slot`)
struct Cavity
{
  std::vector<std::size_t> tetrahedra;
  std::vector<Tet> cone;              // the tetrahedra of the cone, the new vertex written as `apex`
  static constexpr std::size_t apex = std::size_t(-1);
};

// the point of the kernel of the cone's faces (positions `p`, the apex free) farthest from their
// planes; returns false when the kernel is empty (or degenerate)
inline bool cone_chebyshev_centre(const std::vector<Tet>& cone, const std::vector<Vec3>& p, Vec3& centre)
{
  // the centre of the boundary vertices, and their radius, set the scale of the program
  Vec3 m{{0., 0., 0.}};
  std::size_t n = 0;
  for(const Tet& T : cone)
    for(std::size_t v : T)
      if(v != Cavity::apex)
      {
        for(int a = 0; a < 3; ++a)
          m[std::size_t(a)] += p[v][std::size_t(a)];
        ++n;
      }
  if(n == 0)
    return false;
  for(double& x : m)
    x /= double(n);
  double radius = 0.;
  for(const Tet& T : cone)
    for(std::size_t v : T)
      if(v != Cavity::apex)
        radius = std::max(radius, norm3(sub3(p[v], m)));
  if(!(radius > 0.))
    return false;
  // the six-fold volume of a cone tetrahedron is affine in the apex m + radius * d: g . d + c, both
  // divided by the area term |g| so that the heights are distances (in units of the radius)
  typedef CGAL::Quadratic_program<double> Program;
  Program lp(CGAL::LARGER, false, 0., false, 0.);
  for(int q = 0; q < 3; ++q)
  {
    lp.set_l(q, true, -1.);
    lp.set_u(q, true, 1.);
  }
  lp.set_u(3, true, 1.);
  lp.set_c(3, -1.); // maximize the smallest height t
  int row = 0;
  for(const Tet& T : cone)
  {
    std::array<Vec3, 4> x;
    std::size_t slot = 0;
    for(std::size_t k = 0; k < 4; ++k)
    {
      if(T[k] == Cavity::apex)
      {
        slot = k;
        x[k] = m;
      }
      else
        x[k] = p[T[k]];
    }
    const double c = signed_volume6(x[0], x[1], x[2], x[3]);
    Vec3 g;
    for(int a = 0; a < 3; ++a)
    {
      std::array<Vec3, 4> y = x;
      y[slot][std::size_t(a)] += radius;
      g[std::size_t(a)] = signed_volume6(y[0], y[1], y[2], y[3]) - c;
    }
    const double gn = norm3(g);
    if(!(gn > 0.))
      return false; // a degenerate boundary face: no apex makes it positive
    for(int q = 0; q < 3; ++q)
      lp.set_a(q, row, g[std::size_t(q)] / gn);
    lp.set_a(3, row, -1.);
    lp.set_b(row, -c / gn);
    ++row;
  }
  const CGAL::Quadratic_program_solution<CGAL::Gmpzf> sol = CGAL::solve_linear_program(lp, CGAL::Gmpzf());
  if(!sol.is_optimal())
    return false;
  std::vector<double> u;
  for(auto it = sol.variable_values_begin(); it != sol.variable_values_end(); ++it)
    u.push_back(CGAL::to_double(*it));
  if(u.size() < 4 || !(u[3] > 0.))
    return false;
  for(int a = 0; a < 3; ++a)
    centre[std::size_t(a)] = m[std::size_t(a)] + radius * u[std::size_t(a)];
  return true;
}

// The cavity of the set S of interior vertices (`vertex_tets` lists the live tetrahedra around each
// vertex); returns false when its boundary is not one closed surface of genus 0.
inline bool make_cavity(const std::vector<std::size_t>& S, const std::vector<Tet>& tetrahedra,
                        const std::vector<std::vector<std::size_t> >& vertex_tets, Cavity& cavity)
{
  cavity.tetrahedra.clear();
  cavity.cone.clear();
  auto in_s = [&](std::size_t v) { return std::find(S.begin(), S.end(), v) != S.end(); };
  std::set<std::size_t> tets;
  for(std::size_t s : S)
    tets.insert(vertex_tets[s].begin(), vertex_tets[s].end());
  cavity.tetrahedra.assign(tets.begin(), tets.end());
  std::map<std::pair<std::size_t, std::size_t>, int> directed_edges;
  std::set<Tri> faces;
  std::set<std::size_t> vertices;
  for(std::size_t t : cavity.tetrahedra)
  {
    const Tet& T = tetrahedra[t];
    std::size_t count = 0, slot = 0;
    for(std::size_t k = 0; k < 4; ++k)
      if(in_s(T[k]))
      {
        ++count;
        slot = k;
      }
    if(count != 1)
      continue;
    Tet C = T;
    C[slot] = Cavity::apex;
    cavity.cone.push_back(C);
    // the face opposite the slot, oriented seen from the slot: an even permutation puts the slot
    // first, (slot, b, c, d), and the face is (b, c, d)
    static const std::size_t order[4][3] = {{1, 2, 3}, {2, 0, 3}, {0, 1, 3}, {2, 1, 0}};
    const std::size_t b = T[order[slot][0]], c = T[order[slot][1]], d = T[order[slot][2]];
    if(!faces.insert(sorted_triple(b, c, d)).second)
      return false; // the same face twice: the cavity touches itself
    for(const auto& e : {std::make_pair(b, c), std::make_pair(c, d), std::make_pair(d, b)})
      if(++directed_edges[e] > 1)
        return false;
    vertices.insert(b);
    vertices.insert(c);
    vertices.insert(d);
  }
  for(const auto& e : directed_edges)
    if(directed_edges.count(std::make_pair(e.first.second, e.first.first)) == 0)
      return false;
  const long euler = long(vertices.size()) - long(directed_edges.size() / 2) + long(faces.size());
  return euler == 2 && !faces.empty();
}

// The cavity of the tetrahedra `set` (indices into `tetrahedra`): its boundary faces are the faces
// of one tetrahedron of the set only (the surface triangles of the mesh among them), each with the
// orientation of its tetrahedron, completed by the apex; returns false when the boundary is not one
// closed surface of genus 0 with a single fan of faces around each vertex. Used for the stars of
// sets that hold surface vertices, which stay on the boundary.
inline bool make_cavity_of_tetrahedra(const std::vector<std::size_t>& set, const std::vector<Tet>& tetrahedra,
                                      Cavity& cavity)
{
  static const std::size_t order[4][3] = {{1, 2, 3}, {2, 0, 3}, {0, 1, 3}, {2, 1, 0}};
  cavity.tetrahedra = set;
  cavity.cone.clear();
  std::map<Tri, int> uses;
  for(std::size_t t : set)
    for(std::size_t k = 0; k < 4; ++k)
    {
      const Tet& T = tetrahedra[t];
      ++uses[sorted_triple(T[order[k][0]], T[order[k][1]], T[order[k][2]])];
    }
  std::map<std::pair<std::size_t, std::size_t>, int> directed_edges;
  // around each boundary vertex, the next vertex of its fan after each one
  std::map<std::size_t, std::map<std::size_t, std::size_t> > fans;
  std::size_t faces = 0;
  for(std::size_t t : set)
  {
    const Tet& T = tetrahedra[t];
    for(std::size_t k = 0; k < 4; ++k)
    {
      const std::size_t b = T[order[k][0]], c = T[order[k][1]], d = T[order[k][2]];
      if(uses[sorted_triple(b, c, d)] != 1)
        continue;
      Tet C = T;
      C[k] = Cavity::apex;
      cavity.cone.push_back(C);
      ++faces;
      for(const auto& e : {std::make_pair(b, c), std::make_pair(c, d), std::make_pair(d, b)})
        if(++directed_edges[e] > 1)
          return false;
      if(!fans[b].emplace(c, d).second || !fans[c].emplace(d, b).second || !fans[d].emplace(b, c).second)
        return false;
    }
  }
  for(const auto& e : directed_edges)
    if(directed_edges.count(std::make_pair(e.first.second, e.first.first)) == 0)
      return false;
  for(const auto& f : fans)
  {
    // one cycle through all the faces around the vertex
    std::size_t v = f.second.begin()->first, steps = 0;
    do
    {
      const auto next = f.second.find(v);
      if(next == f.second.end())
        return false;
      v = next->second;
      ++steps;
    } while(v != f.second.begin()->first && steps <= f.second.size());
    if(steps != f.second.size())
      return false;
  }
  const long euler = long(fans.size()) - long(directed_edges.size() / 2) + long(faces);
  return euler == 2 && faces > 0;
}

// The sets of interior vertices tried after the pairs and the triangles around the interior vertex
// u (`neighbours(v)`: the interior neighbours of v, sorted): the paths u, w, x with w a neighbour
// of u and x a neighbour of w that is neither u nor a neighbour of u (the link of u and w can hold
// a point that only its own star can move), then u with its neighbours within one step, then within
// two, each while it has at most `max_ring_set` vertices. Each set is sorted.
template <class Neighbours>
std::vector<std::vector<std::size_t> > larger_cavity_sets(std::size_t u, const Neighbours& neighbours,
                                                          std::size_t max_ring_set)
{
  std::vector<std::vector<std::size_t> > out;
  const std::vector<std::size_t> nu = neighbours(u);
  for(std::size_t w : nu)
    for(std::size_t x : neighbours(w))
      if(x != u && !std::binary_search(nu.begin(), nu.end(), x))
      {
        std::vector<std::size_t> S{u, w, x};
        std::sort(S.begin(), S.end());
        out.push_back(S);
      }
  std::vector<std::size_t> S(1, u);
  for(int ring = 0; ring < 2; ++ring)
  {
    std::set<std::size_t> grown(S.begin(), S.end());
    for(std::size_t v : S)
      for(std::size_t w : neighbours(v))
        grown.insert(w);
    if(grown.size() == S.size() || grown.size() > max_ring_set)
      break;
    S.assign(grown.begin(), grown.end());
    out.push_back(S);
  }
  return out;
}

// Re-fills, as described above, cavities around the inverted tetrahedra of `tets` (PolyCube points
// `h`, same indexing as `tets.points`), in at most `max_passes` passes. For each inverted
// tetrahedron the sets S tried are each of its interior vertices u, alone and with each interior
// neighbour of u; while none leaves the cavity without inverted tetrahedra, u with two such
// neighbours that are neighbours of each other, then u with a neighbour w and a neighbour of w
// (a path), then u with its interior neighbours within one and two steps (at most `max_ring_set`
// vertices); at most `max_programs` linear programs per tetrahedron. While none of these does, the
// sets S with surface vertices (whose stars hold surface triangles): each surface vertex of the
// tetrahedron alone, then each vertex of the tetrahedron with each of its neighbours when one of
// the two is a surface vertex (at most `max_programs` programs more). The surface vertices of S
// stay on the boundary of their cavity (its surface triangles stay). The set whose cone has the
// fewest inverted tetrahedra is taken, the smaller set on ties. The interior vertices of S but one
// are removed from `tets.points` and `h` (the tetrahedra renumbered), the remaining one becomes the
// new vertex; a set without interior vertices adds the new vertex at the end of `tets.points` and
// `h`. Returns the number of cavities re-filled.
inline std::size_t refill_cavities_of_inverted_tetrahedra(Tetrahedral_mesh& tets, std::vector<Vec3>& h,
                                                          unsigned int max_passes = 4, std::size_t max_programs = 400,
                                                          std::size_t max_ring_set = 12)
{
  const std::size_t ns = tets.number_of_surface_points;
  std::vector<char> alive(tets.tetrahedra.size(), 1);
  std::vector<std::vector<std::size_t> > vertex_tets(h.size());
  for(std::size_t t = 0; t < tets.tetrahedra.size(); ++t)
    for(std::size_t v : tets.tetrahedra[t])
      vertex_tets[v].push_back(t);
  // the neighbours of u: the interior ones, or all
  auto neighbours_of = [&](std::size_t u, bool interior_only) {
    std::set<std::size_t> out;
    for(std::size_t t : vertex_tets[u])
      for(std::size_t w : tets.tetrahedra[t])
        if(w != u && (w >= ns || !interior_only))
          out.insert(w);
    return std::vector<std::size_t>(out.begin(), out.end());
  };
  auto neighbours = [&](std::size_t u) { return neighbours_of(u, true); };
  // the outcome of re-filling the cavity of one set S: it depends only on the connectivity and on
  // the positions, which change only when a cavity is re-filled, so it is computed once per set
  // between two re-fillings (the inverted tetrahedra of a cluster share their vertices, hence their
  // sets) and the memo is cleared at each re-filling
  struct Cavity_trial
  {
    bool has_cavity = false; // a closed genus-0 boundary: two linear programs are counted
    bool improves = false;   // both kernels non-empty, the input cone positive, fewer inverted tetrahedra
    std::size_t after = 0;   // inverted tetrahedra of the PolyCube cone
    Cavity cavity;
    Vec3 input{{0., 0., 0.}}, image{{0., 0., 0.}};
  };
  std::map<std::vector<std::size_t>, Cavity_trial> trials;
  auto try_cavity = [&](const std::vector<std::size_t>& S, bool with_surface) {
    Cavity_trial trial;
    if(with_surface)
    {
      std::set<std::size_t> star;
      for(std::size_t s : S)
        star.insert(vertex_tets[s].begin(), vertex_tets[s].end());
      if(!make_cavity_of_tetrahedra(std::vector<std::size_t>(star.begin(), star.end()), tets.tetrahedra, trial.cavity))
        return trial;
    }
    else if(!make_cavity(S, tets.tetrahedra, vertex_tets, trial.cavity))
      return trial;
    trial.has_cavity = true;
    std::size_t before = 0;
    for(std::size_t c : trial.cavity.tetrahedra)
      before += is_inverted_tetrahedron(tets.tetrahedra[c], h) ? 1 : 0;
    if(!cone_chebyshev_centre(trial.cavity.cone, h, trial.image) ||
       !cone_chebyshev_centre(trial.cavity.cone, tets.points, trial.input))
      return trial;
    // exact checks of the cones at the rounded centres: the input must stay positive
    for(const Tet& C : trial.cavity.cone)
    {
      std::array<Vec3, 4> x, y;
      for(std::size_t k = 0; k < 4; ++k)
      {
        x[k] = C[k] == Cavity::apex ? trial.input : tets.points[C[k]];
        y[k] = C[k] == Cavity::apex ? trial.image : h[C[k]];
      }
      const std::vector<Vec3> xv(x.begin(), x.end()), yv(y.begin(), y.end());
      const Tet local{{0, 1, 2, 3}};
      if(is_inverted_tetrahedron(local, xv))
        return trial;
      trial.after += is_inverted_tetrahedron(local, yv) ? 1 : 0;
    }
    trial.improves = trial.after < before;
    return trial;
  };
  std::size_t refilled = 0;
  // the points of the cavities filled in the last pass: after the first pass, only the inverted
  // tetrahedra near them are tried again (the sets tried elsewhere have not changed)
  std::vector<char> touched(h.size(), 1);
  for(unsigned int pass = 0; pass < max_passes; ++pass)
  {
    std::vector<std::size_t> inverted;
    for(std::size_t t = 0; t < tets.tetrahedra.size(); ++t)
      if(alive[t] && is_inverted_tetrahedron(tets.tetrahedra[t], h))
      {
        bool near = false;
        for(std::size_t v : tets.tetrahedra[t])
        {
          near = near || touched[v];
          if(v >= ns)
            for(std::size_t w : neighbours(v))
              near = near || touched[w];
        }
        if(near)
          inverted.push_back(t);
      }
    std::fill(touched.begin(), touched.end(), 0);
    std::size_t refilled_in_pass = 0;
    for(std::size_t t : inverted)
    {
      if(!alive[t] || !is_inverted_tetrahedron(tets.tetrahedra[t], h))
        continue; // removed or repaired by an earlier cavity
      // the candidate sets, smallest first
      std::vector<std::vector<std::size_t> > sets;
      for(std::size_t u : tets.tetrahedra[t])
        if(u >= ns)
          sets.push_back({u});
      const std::size_t singles = sets.size();
      for(std::size_t i = 0; i < singles; ++i)
        for(std::size_t w : neighbours(sets[i][0]))
          sets.push_back({sets[i][0], w});
      std::size_t best_after = std::size_t(-1);
      std::vector<std::size_t> best_set;
      Cavity best_cavity;
      Vec3 best_input{{0., 0., 0.}}, best_image{{0., 0., 0.}};
      std::size_t programs = 0, surface_programs = 0;
      std::set<std::vector<std::size_t> > seen;
      auto try_set = [&](std::vector<std::size_t> S) {
        std::sort(S.begin(), S.end());
        const bool with_surface = S.front() < ns;
        std::size_t& used = with_surface ? surface_programs : programs;
        if(!seen.insert(S).second || used >= max_programs)
          return;
        auto memo = trials.find(S);
        if(memo == trials.end())
          memo = trials.emplace(S, try_cavity(S, with_surface)).first;
        const Cavity_trial& trial = memo->second;
        if(!trial.has_cavity)
          return;
        used += 2;
        if(!trial.improves)
          return;
        if(trial.after < best_after || (trial.after == best_after && S.size() < best_set.size()))
        {
          best_after = trial.after;
          best_set = S;
          best_cavity = trial.cavity;
          best_input = trial.input;
          best_image = trial.image;
        }
      };
      for(const auto& S : sets)
        try_set(S);
      if(best_after != 0)
      {
        // triples: u with two interior neighbours of u that are neighbours of each other
        for(std::size_t i = 0; i < singles && best_after != 0; ++i)
        {
          const std::size_t u = sets[i][0];
          const std::vector<std::size_t> nu = neighbours(u);
          for(std::size_t w : nu)
          {
            const std::vector<std::size_t> nw = neighbours(w);
            for(std::size_t x : nw)
              if(x != u && x > w && std::binary_search(nu.begin(), nu.end(), x))
                try_set({u, w, x});
          }
        }
      }
      // then, while no set leaves the cavity without inverted tetrahedra, the larger sets
      for(std::size_t i = 0; i < singles && best_after != 0; ++i)
        for(const std::vector<std::size_t>& S : larger_cavity_sets(sets[i][0], neighbours, max_ring_set))
        {
          if(best_after == 0)
            break;
          try_set(S);
        }
      // then, while none does, the sets with surface vertices
      for(std::size_t u : tets.tetrahedra[t])
        if(u < ns && best_after != 0)
          try_set({u});
      for(std::size_t u : tets.tetrahedra[t])
        for(std::size_t w : neighbours_of(u, false))
        {
          if(best_after == 0)
            break;
          if(u < ns || w < ns)
            try_set({u, w});
        }
      if(best_after == std::size_t(-1))
        continue;
      // apply: the cavity's tetrahedra die, the cone's are added with the first interior vertex of
      // S as the new vertex (a new point when S has none); the others of S are no longer used and
      // are removed at the end
      const auto first_interior = std::find_if(best_set.begin(), best_set.end(), [ns](std::size_t v) { return v >= ns; });
      std::size_t apex = 0;
      if(first_interior != best_set.end())
        apex = *first_interior;
      else
      {
        apex = h.size();
        tets.points.emplace_back();
        h.emplace_back();
        vertex_tets.emplace_back();
        touched.push_back(0);
      }
      for(std::size_t c : best_cavity.tetrahedra)
      {
        alive[c] = 0;
        for(std::size_t v : tets.tetrahedra[c])
        {
          std::vector<std::size_t>& vt = vertex_tets[v];
          vt.erase(std::remove(vt.begin(), vt.end(), c), vt.end());
        }
      }
      tets.points[apex] = best_input;
      h[apex] = best_image;
      for(Tet C : best_cavity.cone)
      {
        std::replace(C.begin(), C.end(), Cavity::apex, apex);
        for(std::size_t v : C)
          touched[v] = 1;
        const std::size_t id = tets.tetrahedra.size();
        tets.tetrahedra.push_back(C);
        alive.push_back(1);
        for(std::size_t v : C)
          vertex_tets[v].push_back(id);
      }
      trials.clear();
      ++refilled;
      ++refilled_in_pass;
    }
    if(refilled_in_pass == 0)
      break;
  }
  if(refilled > 0)
    remove_dead_tetrahedra_and_unused_points(tets, h, alive);
  return refilled;
}

} // namespace internal
} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_INTERNAL_DEFORMATION_CAVITY_REFILL_H
