// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// Helpers of the deformation stage: preparation of the tetrahedral mesh (splits so that no
// tetrahedron is forced flat by the planarity constraints), charts of a labeling, quaternions.

#ifndef CGAL_POLYCUBE_INTERNAL_DEFORMATION_TET_MESH_H
#define CGAL_POLYCUBE_INTERNAL_DEFORMATION_TET_MESH_H

#include <CGAL/Polycube/internal/union_find.h>
#include <CGAL/Polycube/tetrahedralize.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <map>
#include <numeric>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

namespace CGAL {
namespace Polycube {
namespace internal {

typedef std::array<double, 3> Vec3;
typedef std::array<std::size_t, 3> Tri;
typedef std::array<std::size_t, 4> Tet;

inline std::uint64_t edge_key(std::size_t a, std::size_t b)
{
  if(a > b)
    std::swap(a, b);
  return (std::uint64_t(a) << 32) | std::uint64_t(b);
}

struct Triple_hash
{
  std::size_t operator()(const Tri& t) const
  {
    std::uint64_t h = 1469598103934665603ull;
    for(std::size_t v : t)
      h = (h ^ std::uint64_t(v)) * 1099511628211ull;
    return std::size_t(h);
  }
};

inline Tri sorted_triple(std::size_t a, std::size_t b, std::size_t c)
{
  Tri t{{a, b, c}};
  std::sort(t.begin(), t.end());
  return t;
}

// the six edges and four facets of a tetrahedron, as local indices
constexpr int tet_edges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
constexpr int tet_facets[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};

// keeps the tetrahedra of `tm` marked `alive` and the points they use (the surface points, the
// first `tm.number_of_surface_points`, all stay), in order, with `h` (PolyCube points of the same
// indexing) along; the tetrahedra are renumbered
inline void remove_dead_tetrahedra_and_unused_points(Tetrahedral_mesh& tm, std::vector<Vec3>& h,
                                                     const std::vector<char>& alive)
{
  const std::size_t ns = tm.number_of_surface_points;
  std::vector<std::size_t> new_index(h.size(), std::size_t(-1));
  for(std::size_t v = 0; v < ns; ++v)
    new_index[v] = v;
  std::vector<Tet> kept;
  for(std::size_t t = 0; t < tm.tetrahedra.size(); ++t)
    if(alive[t])
    {
      kept.push_back(tm.tetrahedra[t]);
      for(std::size_t v : tm.tetrahedra[t])
        if(v >= ns)
          new_index[v] = 0; // used
    }
  std::size_t n = ns;
  std::vector<Vec3> points, image;
  points.reserve(h.size());
  image.reserve(h.size());
  for(std::size_t v = 0; v < h.size(); ++v)
  {
    if(v >= ns)
    {
      if(new_index[v] == std::size_t(-1))
        continue;
      new_index[v] = n++;
    }
    points.push_back(tm.points[v]);
    image.push_back(h[v]);
  }
  for(Tet& T : kept)
    for(std::size_t& v : T)
      v = new_index[v];
  tm.tetrahedra.swap(kept);
  tm.points.swap(points);
  h.swap(image);
}

/// Statistics of `prepare_tetrahedral_mesh()`.
struct Tet_preparation_statistics
{
  std::size_t split_edges = 0;
  std::size_t split_tetrahedra = 0; // tetrahedra with two or more surface facets (split through their interior facets)
  std::size_t split_facets = 0;     // interior facets with three surface points split at their centroid
};

// splits every edge whose two endpoints are surface points but which is not a surface edge
// (its midpoint is inside the volume), then every interior facet whose three points are surface
// points (at its centroid), which splits the tetrahedra with two or more surface facets too.
// Orientation is kept (each new tetrahedron is an old one with one vertex replaced by a point on
// one of its edges or facets). The surface triangles are unchanged.
inline Tet_preparation_statistics prepare_tetrahedral_mesh(Tetrahedral_mesh& tm, const std::vector<Tri>& triangles)
{
  Tet_preparation_statistics stats;
  const std::size_t ns = tm.number_of_surface_points;
  std::unordered_set<std::uint64_t> surface_edges;
  surface_edges.reserve(3 * triangles.size());
  for(const Tri& t : triangles)
    for(int k = 0; k < 3; ++k)
      surface_edges.insert(edge_key(t[k], t[(k + 1) % 3]));

  for(int pass = 0; pass < 64; ++pass)
  {
    std::unordered_map<std::uint64_t, std::vector<std::size_t> > bad;
    for(std::size_t t = 0; t < tm.tetrahedra.size(); ++t)
      for(const auto& e : tet_edges)
      {
        const std::size_t a = tm.tetrahedra[t][e[0]], b = tm.tetrahedra[t][e[1]];
        if(a < ns && b < ns)
        {
          const std::uint64_t k = edge_key(a, b);
          if(surface_edges.count(k) == 0)
            bad[k].push_back(t);
        }
      }
    if(bad.empty())
      break;
    std::vector<std::uint64_t> keys;
    keys.reserve(bad.size());
    for(const auto& kv : bad)
      keys.push_back(kv.first);
    std::sort(keys.begin(), keys.end());
    std::vector<char> used(tm.tetrahedra.size(), 0);
    for(std::uint64_t k : keys)
    {
      const std::vector<std::size_t>& ts = bad[k];
      bool free = true;
      for(std::size_t t : ts)
        free = free && !used[t];
      if(!free)
        continue;
      const std::size_t a = std::size_t(k >> 32), b = std::size_t(k & 0xffffffffull);
      const std::size_t m = tm.points.size();
      Vec3 mid;
      for(int c = 0; c < 3; ++c)
        mid[c] = 0.5 * (tm.points[a][c] + tm.points[b][c]);
      tm.points.push_back(mid);
      for(std::size_t t : ts)
      {
        used[t] = 1;
        Tet t1 = tm.tetrahedra[t], t2 = tm.tetrahedra[t];
        for(int c = 0; c < 4; ++c)
        {
          if(t1[c] == a) t1[c] = m;
          if(t2[c] == b) t2[c] = m;
        }
        tm.tetrahedra[t] = t1;
        tm.tetrahedra.push_back(t2);
      }
      ++stats.split_edges;
    }
  }

  std::unordered_set<Tri, Triple_hash> surface_facets;
  surface_facets.reserve(2 * triangles.size());
  for(const Tri& t : triangles)
    surface_facets.insert(sorted_triple(t[0], t[1], t[2]));
  auto is_surface_facet = [&](const Tet& T, const int* f) {
    return T[f[0]] < ns && T[f[1]] < ns && T[f[2]] < ns &&
           surface_facets.count(sorted_triple(T[f[0]], T[f[1]], T[f[2]])) > 0;
  };
  for(const Tet& T : tm.tetrahedra)
  {
    int count = 0;
    for(const auto& f : tet_facets)
      count += is_surface_facet(T, f) ? 1 : 0;
    if(count >= 2)
      ++stats.split_tetrahedra;
  }
  // A tetrahedron with two or more surface facets has its four vertices on the surface, and so
  // interior facets with three surface points (e.g. the facet opposite a surface vertex of valence
  // 3). When those three points lie on one chart, such a facet is flat on the chart's plane in the
  // PolyCube, and one of its two tetrahedra must lie outside the chart: split at its centroid
  // instead (each of its tetrahedra into three, one vertex of the facet replaced by the centroid),
  // the new point can go inside. Then no tetrahedron has four surface vertices.
  for(int pass = 0; pass < 64; ++pass)
  {
    std::map<Tri, std::vector<std::size_t> > flat;
    for(std::size_t t = 0; t < tm.tetrahedra.size(); ++t)
    {
      const Tet& T = tm.tetrahedra[t];
      for(const auto& f : tet_facets)
        if(T[f[0]] < ns && T[f[1]] < ns && T[f[2]] < ns && !is_surface_facet(T, f))
          flat[sorted_triple(T[f[0]], T[f[1]], T[f[2]])].push_back(t);
    }
    if(flat.empty())
      break;
    std::vector<char> used(tm.tetrahedra.size(), 0);
    for(const auto& kv : flat)
    {
      bool free = true;
      for(std::size_t t : kv.second)
        free = free && !used[t];
      if(!free)
        continue;
      const Tri& F = kv.first;
      const std::size_t m = tm.points.size();
      Vec3 g{{0., 0., 0.}};
      for(std::size_t v : F)
        for(int k = 0; k < 3; ++k)
          g[k] += tm.points[v][k] / 3.;
      tm.points.push_back(g);
      for(std::size_t t : kv.second)
      {
        used[t] = 1;
        const Tet T = tm.tetrahedra[t];
        bool first = true;
        for(int i = 0; i < 4; ++i)
        {
          if(std::find(F.begin(), F.end(), T[i]) == F.end())
            continue;
          Tet s = T;
          s[i] = m;
          if(first)
            tm.tetrahedra[t] = s;
          else
            tm.tetrahedra.push_back(s);
          first = false;
        }
      }
      ++stats.split_facets;
    }
  }
  return stats;
}

// the unique edges of a tetrahedral mesh
inline std::vector<std::pair<std::size_t, std::size_t> > tetrahedral_mesh_edges(const Tetrahedral_mesh& tm)
{
  std::vector<std::uint64_t> keys;
  keys.reserve(6 * tm.tetrahedra.size());
  for(const Tet& t : tm.tetrahedra)
    for(const auto& e : tet_edges)
      keys.push_back(edge_key(t[e[0]], t[e[1]]));
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  std::vector<std::pair<std::size_t, std::size_t> > edges;
  edges.reserve(keys.size());
  for(std::uint64_t k : keys)
    edges.emplace_back(std::size_t(k >> 32), std::size_t(k & 0xffffffffull));
  return edges;
}


// the faces around each vertex of a triangle soup, in ascending order (compressed rows): the
// lookups of edges by their faces, without a hash table of the edges
struct Vertex_faces
{
  std::vector<std::size_t> offset; // the faces of v are face[offset[v]] .. face[offset[v + 1] - 1]
  std::vector<std::size_t> face;

  Vertex_faces() = default;
  // at least number_of_vertices rows (more when the triangles refer to more)
  explicit Vertex_faces(const std::vector<Tri>& tris, std::size_t number_of_vertices = 0)
  {
    std::size_t nv = number_of_vertices;
    for(const Tri& t : tris)
      for(std::size_t v : t)
        nv = std::max(nv, v + 1);
    offset.assign(nv + 1, 0);
    for(const Tri& t : tris)
      for(std::size_t v : t)
        ++offset[v + 1];
    for(std::size_t v = 0; v < nv; ++v)
      offset[v + 1] += offset[v];
    face.resize(offset[nv]);
    std::vector<std::size_t> next(offset.begin(), offset.end() - 1);
    for(std::size_t f = 0; f < tris.size(); ++f)
      for(std::size_t v : tris[f])
        face[next[v]++] = f;
  }

  // the first face (of smallest index) holding the directed edge u -> v, or -1
  std::size_t directed(const std::vector<Tri>& tris, std::size_t u, std::size_t v) const
  {
    return first_face(tris, u, [u, v](std::size_t a, std::size_t b) { return a == u && b == v; });
  }

  // the first face (of smallest index) holding the edge {u, v} in either direction, or -1
  std::size_t undirected(const std::vector<Tri>& tris, std::size_t u, std::size_t v) const
  {
    return first_face(tris, u, [u, v](std::size_t a, std::size_t b) { return (a == u && b == v) || (a == v && b == u); });
  }

private:
  // the first face around u with a directed edge a -> b for which is_edge(a, b) holds, or -1
  template <class Is_edge>
  std::size_t first_face(const std::vector<Tri>& tris, std::size_t u, const Is_edge& is_edge) const
  {
    if(u + 1 >= offset.size())
      return std::size_t(-1);
    for(std::size_t i = offset[u]; i < offset[u + 1]; ++i)
    {
      const Tri& t = tris[face[i]];
      for(int k = 0; k < 3; ++k)
        if(is_edge(t[k], t[(k + 1) % 3]))
          return face[i];
    }
    return std::size_t(-1);
  }
};

// the edge adjacency of a closed triangle soup: `twin[f][k]` is the face across the directed edge
// tris[f][k] -> tris[f][(k + 1) % 3] (the first face holding the edge in the other direction), or
// -1. Built once for the many labelings of one mesh (the functions below build it when not given).
struct Triangle_adjacency
{
  std::vector<std::array<std::size_t, 3> > twin;

  Triangle_adjacency() = default;
  explicit Triangle_adjacency(const std::vector<Tri>& tris) : twin(tris.size())
  {
    const Vertex_faces vf(tris);
    for(std::size_t f = 0; f < tris.size(); ++f)
      for(int k = 0; k < 3; ++k)
        twin[f][std::size_t(k)] = vf.directed(tris, tris[f][(k + 1) % 3], tris[f][k]);
  }
};

// charts (connected components of faces with equal labels across edges) of a triangle soup
struct Chart_decomposition
{
  std::vector<std::size_t> face_chart;     // per triangle
  std::vector<std::size_t> chart_label;    // per chart
  std::vector<std::vector<std::size_t> > chart_vertices; // sorted, unique
  std::vector<std::vector<std::size_t> > chart_neighbors; // charts sharing an edge, sorted, unique
};

inline Chart_decomposition compute_charts(const std::vector<Tri>& triangles, const std::vector<std::size_t>& labels,
                                          const Triangle_adjacency* adjacency = nullptr)
{
  Chart_decomposition cd;
  const std::size_t nf = triangles.size();
  Union_find uf(nf);
  std::vector<std::pair<std::size_t, std::size_t> > adjacent;
  if(adjacency)
  {
    // each edge once, from the face of larger index (as the first-seen face below)
    for(std::size_t f = 0; f < nf; ++f)
      for(std::size_t k = 0; k < 3; ++k)
      {
        const std::size_t g = adjacency->twin[f][k];
        if(g == std::size_t(-1) || g >= f)
          continue;
        if(labels[g] == labels[f])
          uf.unite(g, f);
        else
          adjacent.emplace_back(g, f);
      }
  }
  else
  {
    // each face against the first face holding the same edge (in either direction)
    const Vertex_faces vf(triangles);
    for(std::size_t f = 0; f < nf; ++f)
      for(int k = 0; k < 3; ++k)
      {
        const std::size_t g = vf.undirected(triangles, triangles[f][k], triangles[f][(k + 1) % 3]);
        if(g == f)
          continue;
        if(labels[g] == labels[f])
          uf.unite(g, f);
        else
          adjacent.emplace_back(g, f);
      }
  }
  std::vector<std::size_t> root_chart(nf, std::size_t(-1));
  cd.face_chart.resize(nf);
  for(std::size_t f = 0; f < nf; ++f)
  {
    const std::size_t r = uf.find(f);
    if(root_chart[r] == std::size_t(-1))
    {
      root_chart[r] = cd.chart_label.size();
      cd.chart_label.push_back(labels[f]);
    }
    cd.face_chart[f] = root_chart[r];
  }
  const std::size_t nc = cd.chart_label.size();
  cd.chart_vertices.assign(nc, {});
  cd.chart_neighbors.assign(nc, {});
  for(std::size_t f = 0; f < nf; ++f)
    for(int k = 0; k < 3; ++k)
      cd.chart_vertices[cd.face_chart[f]].push_back(triangles[f][k]);
  for(const auto& p : adjacent)
  {
    const std::size_t a = cd.face_chart[p.first], b = cd.face_chart[p.second];
    cd.chart_neighbors[a].push_back(b);
    cd.chart_neighbors[b].push_back(a);
  }
  for(std::size_t c = 0; c < nc; ++c)
  {
    auto& v = cd.chart_vertices[c];
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
    auto& n = cd.chart_neighbors[c];
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
  }
  return cd;
}

// ---- small vector / quaternion helpers (quaternion = (w, x, y, z)) ----
typedef std::array<double, 4> Quat;

inline double dot3(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline Vec3 cross3(const Vec3& a, const Vec3& b)
{
  return {{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}};
}
inline Vec3 sub3(const Vec3& a, const Vec3& b) { return {{a[0] - b[0], a[1] - b[1], a[2] - b[2]}}; }
inline double norm3(const Vec3& a) { return std::sqrt(dot3(a, a)); }
// six times the signed volume of the tetrahedron (a, b, c, d)
inline double signed_volume6(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d)
{
  return dot3(sub3(b, a), cross3(sub3(c, a), sub3(d, a)));
}

inline Quat quat_identity() { return {{1., 0., 0., 0.}}; }

inline Quat quat_mul(const Quat& a, const Quat& b)
{
  return {{a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
           a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
           a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
           a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]}};
}

inline Quat quat_normalized(Quat q)
{
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if(!(n > 0.))
    return quat_identity();
  for(double& c : q)
    c /= n;
  if(q[0] < 0.)
    for(double& c : q)
      c = -c;
  return q;
}

// the minimal rotation taking the unit vector n to the unit vector d
inline Quat quat_from_two_unit_vectors(const Vec3& n, const Vec3& d)
{
  const double c = dot3(n, d);
  if(c < -1. + 1e-12)
  {
    // half turn about any axis orthogonal to n
    Vec3 a = std::abs(n[0]) < 0.9 ? cross3(n, Vec3{{1., 0., 0.}}) : cross3(n, Vec3{{0., 1., 0.}});
    const double l = norm3(a);
    return {{0., a[0] / l, a[1] / l, a[2] / l}};
  }
  const Vec3 a = cross3(n, d);
  return quat_normalized({{1. + c, a[0], a[1], a[2]}});
}

// row-major 3x3 rotation matrix of a unit quaternion
inline std::array<double, 9> quat_to_matrix(const Quat& q)
{
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  return {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
           2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
           2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
}

} // namespace internal
} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_INTERNAL_DEFORMATION_TET_MESH_H
