// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// Some inverted tetrahedra of an exact PolyCube keep every vertex: a surface triangle on its chart
// plane with one interior vertex a hair outside it, where no position of that vertex, nor the
// removal of a few interior vertices, helps (dancing_children). The connectivity of the
// tetrahedral mesh is ours to choose as long as its surface triangles stay the input's, so such a
// tetrahedron can be removed by a flip, which keeps the vertices and changes the tetrahedra of a
// small region, in the input and in the PolyCube alike:
//
// - the 2-3 flip of an interior facet (x, y, z) shared by the tetrahedra (x, y, z, d) and
//   (z, y, x, e): the three tetrahedra around the new edge (d, e);
// - the removal of an interior edge (u, w) whose ring of tetrahedra has k vertices p_1 .. p_k (in
//   the order of the ring): for a triangulation of the polygon p_1 .. p_k, the two tetrahedra from
//   u and from w over each of its k - 2 triangles (3-2 flip for k = 3, 4-4 for k = 4, ...).
//
// A flip replaces a region of the input (the two tetrahedra of the facet, the ring of the edge) by
// new tetrahedra with the same boundary. When every new tetrahedron is positive in the input, they
// triangulate the same region: the input stays a valid tetrahedral mesh with the same surface
// triangles, and the input and the PolyCube keep a common connectivity (the volume map). A flip is
// made when its new tetrahedra are positive in the input and fewer of them are inverted in the
// PolyCube than of the tetrahedra they replace.

#ifndef CGAL_POLYCUBE_INTERNAL_DEFORMATION_TET_FLIPS_H
#define CGAL_POLYCUBE_INTERNAL_DEFORMATION_TET_FLIPS_H

#include <CGAL/Polycube/internal/deformation_hard_planarity.h>
#include <CGAL/Polycube/internal/deformation_local_moves.h>
#include <CGAL/Polycube/internal/deformation_tet_mesh.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <limits>
#include <vector>

namespace CGAL {
namespace Polycube {
namespace internal {

// The triangulations of the convex polygon 0 .. k-1, as triples of polygon indices (increasing
// within each triple), each triangulation k - 2 triples.
inline void polygon_triangulations(std::size_t first, std::size_t last,
                                   std::vector<std::vector<std::array<std::size_t, 3> > >& out)
{
  // the triangulations of the sub-polygon first .. last (indices in order)
  out.clear();
  if(last - first < 2)
  {
    out.emplace_back();
    return;
  }
  for(std::size_t m = first + 1; m < last; ++m)
  {
    std::vector<std::vector<std::array<std::size_t, 3> > > left, right;
    polygon_triangulations(first, m, left);
    polygon_triangulations(m, last, right);
    for(const auto& l : left)
      for(const auto& r : right)
      {
        std::vector<std::array<std::size_t, 3> > t = l;
        t.insert(t.end(), r.begin(), r.end());
        t.push_back({{first, m, last}});
        out.push_back(t);
      }
  }
}

// A flip found for an inverted tetrahedron: the tetrahedra it removes and those it adds.
struct Tet_flip
{
  std::vector<std::size_t> removed;
  std::vector<Tet> added;
  std::size_t inverted_after = std::size_t(-1);
  double smallest_input_volume = -1.;
};

// The flips of the inverted tetrahedra of a tetrahedral mesh (see the top of this file). `r` are
// the input points (`tets.points`), `h` the PolyCube points, with the same indexing.
class Tet_flipper
{
public:
  Tet_flipper(Tetrahedral_mesh& tets, std::vector<Vec3>& h, std::size_t max_ring = 8)
    : tets_(tets), h_(h), max_ring_(max_ring), alive_(tets.tetrahedra.size(), 1), vertex_tets_(h.size())
  {
    for(std::size_t t = 0; t < tets.tetrahedra.size(); ++t)
      for(std::size_t v : tets.tetrahedra[t])
        vertex_tets_[v].push_back(t);
    triangulations_.resize(max_ring_ + 1);
    for(std::size_t k = 3; k <= max_ring_; ++k)
      polygon_triangulations(0, k - 1, triangulations_[k]);
  }

  // the flips of the facets and edges of tetrahedron t whose new tetrahedra are positive in the
  // input
  std::vector<Tet_flip> flips_of(std::size_t t) const
  {
    std::vector<Tet_flip> out;
    const Tet T = tets_.tetrahedra[t];
    for(const auto& f : tet_facets)
    {
      Tet_flip flip = facet_flip(t, T[std::size_t(f[0])], T[std::size_t(f[1])], T[std::size_t(f[2])]);
      if(flip.inverted_after != std::size_t(-1))
        out.push_back(std::move(flip));
    }
    for(const auto& e : tet_edges)
    {
      std::vector<Tet_flip> flips = edge_removals(T[std::size_t(e[0])], T[std::size_t(e[1])]);
      for(Tet_flip& f : flips)
        out.push_back(std::move(f));
    }
    return out;
  }

  // the inverted tetrahedra a flip removes, less those it adds
  long gain(const Tet_flip& f) const { return long(inverted_among(f.removed)) - long(f.inverted_after); }

  // the best flip of tetrahedron t that leaves fewer inverted tetrahedra (the fewest in the
  // PolyCube, then the largest smallest input tetrahedron); `inverted_after` is -1 when none does
  Tet_flip best_flip(std::size_t t) const
  {
    Tet_flip best;
    long best_gain = 0;
    for(Tet_flip& f : flips_of(t))
    {
      const long g = gain(f);
      if(g > best_gain || (g == best_gain && g > 0 && f.smallest_input_volume > best.smallest_input_volume))
      {
        best_gain = g;
        best = std::move(f);
      }
    }
    return best;
  }

  // two flips that together leave fewer inverted tetrahedra around inverted tetrahedron t: a first
  // flip of a tetrahedron sharing a vertex with t that leaves no more inverted tetrahedra, then the
  // best flip of an inverted tetrahedron around its new tetrahedra; at most `max_first` first flips
  // are tried. Returns whether the two were made.
  bool flip_pair(std::size_t t, std::size_t max_first = 2000)
  {
    const std::vector<std::size_t> around = tetrahedra_around(t);
    std::vector<std::vector<std::size_t> > seen;
    std::size_t tried = 0;
    for(std::size_t s : around)
      for(Tet_flip& first : flips_of(s))
      {
        const long g1 = gain(first);
        if(g1 < 0)
          continue;
        std::vector<std::size_t> key = first.removed;
        std::sort(key.begin(), key.end());
        for(const Tet& T : first.added)
          key.insert(key.end(), T.begin(), T.end());
        if(std::find(seen.begin(), seen.end(), key) != seen.end())
          continue;
        seen.push_back(key);
        if(++tried > max_first)
          return false;
        const std::size_t base = tets_.tetrahedra.size();
        apply(first);
        // the inverted tetrahedra sharing a vertex with the new ones
        std::vector<std::size_t> candidates;
        for(std::size_t id = base; id < tets_.tetrahedra.size(); ++id)
          for(std::size_t v : tets_.tetrahedra[id])
            for(std::size_t c : vertex_tets_[v])
              if(alive_[c] && is_inverted_tetrahedron(tets_.tetrahedra[c], h_))
                candidates.push_back(c);
        std::sort(candidates.begin(), candidates.end());
        candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
        for(std::size_t c : candidates)
        {
          const Tet_flip second = best_flip(c);
          if(second.inverted_after != std::size_t(-1) && g1 + gain(second) > 0)
          {
            apply(second);
            return true;
          }
        }
        undo(first);
      }
    return false;
  }

  // a flip of a tetrahedron sharing a vertex with inverted tetrahedron t that leaves no more
  // inverted tetrahedra, followed by the greedy moves of the vertices of its tetrahedra and their
  // neighbours (the surface triangles `tris` with `labels`, `vertex_tris` those around each surface
  // vertex), kept when the region then has fewer inverted elements; at most `max_first` flips are
  // tried, the moves after each with at most `paired_call_budget` paired moves. Returns whether one
  // was kept (the points `h` moved then).
  bool flip_with_moves(std::size_t t, const std::vector<Tri>& tris, const std::vector<std::size_t>& labels,
                       const std::vector<std::vector<std::size_t> >& vertex_tris, std::size_t max_first = 32,
                       std::size_t paired_call_budget = 500)
  {
    const std::size_t ns = tets_.number_of_surface_points;
    const std::vector<std::size_t> around = tetrahedra_around(t);
    std::size_t tried = 0;
    std::vector<char> region(h_.size(), 0);
    for(std::size_t s : around)
      for(Tet_flip& first : flips_of(s))
      {
        if(gain(first) < 0)
          continue;
        if(++tried > max_first || searches_left_ == 0)
          return false;
        --searches_left_;
        // the region: the vertices of the flip and their neighbours; the flip keeps the vertices,
        // and the stars of the region (all the tetrahedra that change) are counted before and after
        std::vector<std::size_t> vertices;
        for(const Tet& T : first.added)
          for(std::size_t v : T)
            for(std::size_t s2 : vertex_tets_[v])
              if(alive_[s2])
                vertices.insert(vertices.end(), tets_.tetrahedra[s2].begin(), tets_.tetrahedra[s2].end());
        std::sort(vertices.begin(), vertices.end());
        vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
        for(std::size_t v : vertices)
          region[v] = 1;
        auto count_region = [&](const Tetrahedral_mesh& local, const std::vector<Tri>& local_tris,
                                const std::vector<std::size_t>& local_labels, const std::vector<Vec3>& p) {
          return count_inverted_tetrahedra(local, p) + count_flipped_triangles(local_tris, local_labels, p);
        };
        auto local_mesh = [&](Tetrahedral_mesh& local) {
          local.tetrahedra.clear();
          local.number_of_surface_points = ns;
          std::vector<std::size_t> ids;
          for(std::size_t v : vertices)
            for(std::size_t s2 : vertex_tets_[v])
              if(alive_[s2])
                ids.push_back(s2);
          std::sort(ids.begin(), ids.end());
          ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
          for(std::size_t s2 : ids)
            local.tetrahedra.push_back(tets_.tetrahedra[s2]);
        };
        std::vector<Tri> local_tris;
        std::vector<std::size_t> local_labels, faces;
        for(std::size_t v : vertices)
          if(v < ns)
            faces.insert(faces.end(), vertex_tris[v].begin(), vertex_tris[v].end());
        std::sort(faces.begin(), faces.end());
        faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
        for(std::size_t f : faces)
        {
          local_tris.push_back(tris[f]);
          local_labels.push_back(labels[f]);
        }
        Tetrahedral_mesh before_mesh, after_mesh;
        local_mesh(before_mesh);
        const std::size_t before = count_region(before_mesh, local_tris, local_labels, h_);
        apply(first);
        local_mesh(after_mesh);
        std::vector<Vec3> g = h_;
        {
          // only the region moves (strictly: `after_mesh` holds the whole stars of the region only)
          Greedy_local_untangler untangler(after_mesh, local_tris, local_labels, ns, g);
          untangler.restrict_to(&region, true);
          untangler.set_paired_call_budget(paired_call_budget);
          untangler.single_passes(10);
          untangler.paired_rounds(4);
        }
        const std::size_t after = count_region(after_mesh, local_tris, local_labels, g);
        for(std::size_t v : vertices)
          region[v] = 0;
        if(after < before)
        {
          h_.swap(g);
          return true;
        }
        undo(first);
      }
    return false;
  }

  void apply(const Tet_flip& f)
  {
    for(std::size_t s : f.removed)
      alive_[s] = 0;
    for(const Tet& T : f.added)
    {
      const std::size_t id = tets_.tetrahedra.size();
      tets_.tetrahedra.push_back(T);
      alive_.push_back(1);
      for(std::size_t v : T)
        vertex_tets_[v].push_back(id);
    }
  }

  // undoes f, the last flip applied
  void undo(const Tet_flip& f)
  {
    for(std::size_t i = 0; i < f.added.size(); ++i)
    {
      for(std::size_t v : tets_.tetrahedra.back())
        vertex_tets_[v].pop_back();
      tets_.tetrahedra.pop_back();
      alive_.pop_back();
    }
    for(std::size_t s : f.removed)
      alive_[s] = 1;
  }

  bool alive(std::size_t t) const { return alive_[t] != 0; }

  // at most n flips followed by greedy moves in all (flip_with_moves())
  void set_search_budget(std::size_t n) { searches_left_ = n; }

  // drops the removed tetrahedra from `tets` (the points stay)
  void compact()
  {
    std::vector<Tet> kept;
    kept.reserve(tets_.tetrahedra.size());
    for(std::size_t t = 0; t < tets_.tetrahedra.size(); ++t)
      if(alive_[t])
        kept.push_back(tets_.tetrahedra[t]);
    tets_.tetrahedra.swap(kept);
    alive_.assign(tets_.tetrahedra.size(), 1);
    for(auto& vt : vertex_tets_)
      vt.clear();
    for(std::size_t t = 0; t < tets_.tetrahedra.size(); ++t)
      for(std::size_t v : tets_.tetrahedra[t])
        vertex_tets_[v].push_back(t);
  }

private:
  // the alive tetrahedra sharing a vertex with tetrahedron t (t too), in index order
  std::vector<std::size_t> tetrahedra_around(std::size_t t) const
  {
    std::vector<std::size_t> around;
    for(std::size_t v : tets_.tetrahedra[t])
      for(std::size_t s : vertex_tets_[v])
        if(alive_[s])
          around.push_back(s);
    std::sort(around.begin(), around.end());
    around.erase(std::unique(around.begin(), around.end()), around.end());
    return around;
  }

  static bool contains(const Tet& T, std::size_t v) { return std::find(T.begin(), T.end(), v) != T.end(); }

  // the alive tetrahedra holding the vertices a and b
  std::vector<std::size_t> tetrahedra_of_edge(std::size_t a, std::size_t b) const
  {
    std::vector<std::size_t> out;
    for(std::size_t s : vertex_tets_[a])
      if(alive_[s] && contains(tets_.tetrahedra[s], b))
        out.push_back(s);
    return out;
  }

  bool has_edge(std::size_t a, std::size_t b) const
  {
    for(std::size_t s : vertex_tets_[a])
      if(alive_[s] && contains(tets_.tetrahedra[s], b))
        return true;
    return false;
  }

  // fills in the counts of a flip; false when a new tetrahedron is not positive in the input
  bool evaluate(Tet_flip& f) const
  {
    std::size_t after = 0;
    double smallest = std::numeric_limits<double>::infinity();
    for(const Tet& T : f.added)
    {
      if(is_inverted_tetrahedron(T, tets_.points))
        return false;
      smallest = std::min(smallest, signed_volume6(tets_.points[T[0]], tets_.points[T[1]], tets_.points[T[2]],
                                                   tets_.points[T[3]]));
      after += is_inverted_tetrahedron(T, h_) ? 1 : 0;
    }
    f.inverted_after = after;
    f.smallest_input_volume = smallest;
    return true;
  }

  std::size_t inverted_among(const std::vector<std::size_t>& ts) const
  {
    std::size_t n = 0;
    for(std::size_t s : ts)
      n += is_inverted_tetrahedron(tets_.tetrahedra[s], h_) ? 1 : 0;
    return n;
  }

  // the 2-3 flip of facet (x, y, z) of tetrahedron t, when the facet is interior
  Tet_flip facet_flip(std::size_t t, std::size_t x, std::size_t y, std::size_t z) const
  {
    Tet_flip f;
    const Tet& T = tets_.tetrahedra[t];
    std::size_t other = std::size_t(-1);
    for(std::size_t s : tetrahedra_of_edge(x, y))
      if(s != t && contains(tets_.tetrahedra[s], z))
        other = s;
    if(other == std::size_t(-1))
      return f; // a surface facet
    std::size_t d = 0, e = 0;
    for(std::size_t v : T)
      if(v != x && v != y && v != z)
        d = v;
    for(std::size_t v : tets_.tetrahedra[other])
      if(v != x && v != y && v != z)
        e = v;
    if(has_edge(d, e))
      return f;
    // each new tetrahedron is t with one vertex of the facet replaced by e (the same orientation
    // when e lies beyond the facet, which the input check confirms)
    for(std::size_t v : {x, y, z})
    {
      Tet C = T;
      std::replace(C.begin(), C.end(), v, e);
      f.added.push_back(C);
    }
    f.removed = {t, other};
    evaluate(f);
    return f;
  }

  // the removals of the interior edge (u, w), one for each triangulation of its ring
  std::vector<Tet_flip> edge_removals(std::size_t u, std::size_t w) const
  {
    std::vector<Tet_flip> out;
    const std::vector<std::size_t> ring_tets = tetrahedra_of_edge(u, w);
    if(ring_tets.size() < 3 || ring_tets.size() > max_ring_)
      return out;
    // each tetrahedron of the ring, written (u, w, p, q) by an even permutation, gives the ring
    // edge p -> q
    std::vector<std::pair<std::size_t, std::size_t> > ring_edges;
    for(std::size_t s : ring_tets)
    {
      Tet T = tets_.tetrahedra[s];
      // bring u to slot 0 and w to slot 1 by transpositions, each paired with one of the others
      // (two transpositions keep the orientation)
      auto swap_slots = [&T](std::size_t i, std::size_t j) { std::swap(T[i], T[j]); };
      std::size_t iu = std::size_t(std::find(T.begin(), T.end(), u) - T.begin());
      if(iu != 0)
      {
        swap_slots(0, iu);
        swap_slots(2, 3);
      }
      std::size_t iw = std::size_t(std::find(T.begin(), T.end(), w) - T.begin());
      if(iw != 1)
      {
        swap_slots(1, iw);
        swap_slots(2, 3);
      }
      ring_edges.emplace_back(T[2], T[3]);
    }
    // the ring as one cycle p_1 .. p_k
    std::vector<std::size_t> ring{ring_edges[0].first};
    std::size_t current = ring_edges[0].second;
    while(current != ring.front())
    {
      if(ring.size() > ring_edges.size())
        return out;
      ring.push_back(current);
      std::size_t next = std::size_t(-1);
      for(const auto& pq : ring_edges)
        if(pq.first == current)
          next = pq.second;
      if(next == std::size_t(-1))
        return out; // not closed: a surface edge
      current = next;
    }
    if(ring.size() != ring_edges.size())
      return out;
    const std::size_t k = ring.size();
    for(const auto& triangulation : triangulations_[k])
    {
      Tet_flip f;
      f.removed = ring_tets;
      bool ok = true;
      for(const auto& tri : triangulation)
      {
        const std::size_t a = ring[tri[0]], b = ring[tri[1]], c = ring[tri[2]];
        // a diagonal of the polygon (not a ring edge) must not be an edge of the mesh already
        for(const auto& ij : {std::make_pair(0, 1), std::make_pair(1, 2), std::make_pair(0, 2)})
        {
          const std::size_t gap = tri[std::size_t(ij.second)] - tri[std::size_t(ij.first)];
          if(gap != 1 && gap != k - 1 && has_edge(ring[tri[std::size_t(ij.first)]], ring[tri[std::size_t(ij.second)]]))
            ok = false;
        }
        // (u, w, p, q) positive with p -> q along the ring: (p_a, p_b, p_c, w) and
        // (p_a, p_c, p_b, u) for a triangle in ring order
        f.added.push_back({{a, b, c, w}});
        f.added.push_back({{a, c, b, u}});
      }
      if(ok && evaluate(f))
        out.push_back(std::move(f));
    }
    return out;
  }

  Tetrahedral_mesh& tets_;
  std::vector<Vec3>& h_;
  std::size_t max_ring_;
  std::vector<char> alive_;
  std::vector<std::vector<std::size_t> > vertex_tets_;
  std::size_t searches_left_ = std::size_t(-1);
  std::vector<std::vector<std::vector<std::array<std::size_t, 3> > > > triangulations_;
};

// Flips inverted tetrahedra of `tets` (PolyCube points `h`, same indexing as `tets.points`; the
// surface triangles `tris` with `labels`) away as described above, in at most `max_passes` passes
// over the inverted tetrahedra; edges with rings of at most `max_ring` tetrahedra are tried for
// removal. For each inverted tetrahedron, the best of its own flips that leaves fewer inverted
// tetrahedra; else two flips around it that together do; else, when at most
// `max_inverted_for_searches` tetrahedra are inverted at the start of the pass, a flip around it
// followed by greedy moves of the vertices around the flip (the points `h` move then; at most
// `max_searches` such flips are tried in all). Returns the number of flips made.
inline std::size_t flip_inverted_tetrahedra(Tetrahedral_mesh& tets, std::vector<Vec3>& h, const std::vector<Tri>& tris,
                                            const std::vector<std::size_t>& labels, unsigned int max_passes = 4,
                                            std::size_t max_ring = 8, std::size_t max_inverted_for_searches = 8,
                                            std::size_t max_searches = 32)
{
  std::vector<std::vector<std::size_t> > vertex_tris(tets.number_of_surface_points);
  for(std::size_t f = 0; f < tris.size(); ++f)
    for(std::size_t v : tris[f])
      vertex_tris[v].push_back(f);
  Tet_flipper flipper(tets, h, max_ring);
  flipper.set_search_budget(max_searches);
  std::size_t flips = 0;
  for(unsigned int pass = 0; pass < max_passes; ++pass)
  {
    std::vector<std::size_t> inverted;
    for(std::size_t t = 0; t < tets.tetrahedra.size(); ++t)
      if(flipper.alive(t) && is_inverted_tetrahedron(tets.tetrahedra[t], h))
        inverted.push_back(t);
    std::size_t in_pass = 0;
    for(std::size_t t : inverted)
    {
      if(!flipper.alive(t) || !is_inverted_tetrahedron(tets.tetrahedra[t], h))
        continue; // removed by an earlier flip, or repaired by its moves
      const Tet_flip f = flipper.best_flip(t);
      if(f.inverted_after != std::size_t(-1))
      {
        flipper.apply(f);
        ++in_pass;
      }
      else if(flipper.flip_pair(t))
        in_pass += 2;
      else if(inverted.size() <= max_inverted_for_searches && flipper.flip_with_moves(t, tris, labels, vertex_tris))
        ++in_pass; // (the last few slivers only: the moves cost)
    }
    flips += in_pass;
    if(in_pass == 0)
      break;
  }
  flipper.compact();
  return flips;
}

} // namespace internal
} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_INTERNAL_DEFORMATION_TET_FLIPS_H
