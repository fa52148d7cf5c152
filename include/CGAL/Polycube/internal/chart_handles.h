// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// Charts with handles. A chart (a connected set of faces with one label) becomes one face of the
// PolyCube: a planar polygon, possibly with holes, so the chart must have genus 0. The validity
// rules of the paper (§1, Eppstein and Mumford) do not say so: they are stated for genus-0 inputs,
// where every chart has genus 0. On an input of higher genus a chart can have a handle, e.g. a
// thin ring that the compactness term labels alike all around; no deformation embeds such a chart
// in a plane (its PolyCube face cannot be untangled: its in-plane triangles keep folding).
//
// The genus of a chart is counted on the chart as a surface with boundary, a vertex where the
// chart touches itself counted once per fan of chart faces around it:
//   genus = (2 - chi - b) / 2,  chi = V - E + F,  b the number of boundary loops.
// For a chart with genus > 0, a short handle cycle is computed as in Erickson and Whittlesey
// ("Greedy optimal homotopy and homology generators", SODA 2005), with every boundary loop capped
// by a virtual face: a shortest-path tree T from a root, a maximum spanning tree of the dual
// graph on the edges not in T (weighted by the length of their loop through T), and the shortest
// loop of the 2g edges in neither tree.

#ifndef CGAL_POLYCUBE_INTERNAL_CHART_HANDLES_H
#define CGAL_POLYCUBE_INTERNAL_CHART_HANDLES_H

#include <CGAL/Polycube/internal/deformation_tet_mesh.h>
#include <CGAL/Polycube/internal/union_find.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <queue>
#include <utility>
#include <vector>

namespace CGAL {
namespace Polycube {
namespace internal {

// a chart of genus > 0, with one of its shortest handle cycles
struct Chart_handle
{
  std::size_t chart = 0;
  std::size_t genus = 0;
  std::vector<std::size_t> cycle; // surface vertices of a closed non-separating cycle (closes back to the first)
  double length = 0.;             // its length on the input
};

namespace chart_handles_detail {

// the chart as a surface with boundary: its vertices are the fans of its faces around the surface
// vertices (corners (f, k) of its faces joined across its interior edges)
struct Chart_surface
{
  std::vector<std::size_t> faces;
  std::vector<std::size_t> corner_vertex;             // per corner 3 * i + k of faces[i]: its local vertex
  std::vector<std::size_t> vertex_point;               // per local vertex: the surface vertex
  std::vector<std::pair<std::size_t, std::size_t> > edges; // local vertices
  std::vector<std::pair<std::size_t, std::size_t> > edge_faces; // per edge: its two faces (local indices;
                                                       // a virtual face F + loop for a boundary edge)
  std::size_t loops = 0;
};

inline Chart_surface chart_surface(const std::vector<Tri>& tris, const Chart_decomposition& cd, std::size_t c,
                                   const std::vector<std::size_t>& faces, const Triangle_adjacency& adjacency,
                                   std::vector<std::size_t>& local_face)
{
  Chart_surface s;
  s.faces = faces;
  const std::size_t F = faces.size();
  for(std::size_t i = 0; i < F; ++i)
    local_face[faces[i]] = i;
  Union_find corners(3 * F);
  const auto corner_of = [&](std::size_t g, std::size_t v) {
    for(std::size_t k = 0; k < 3; ++k)
      if(tris[g][k] == v)
        return 3 * local_face[g] + k;
    return std::size_t(-1);
  };
  for(std::size_t i = 0; i < F; ++i)
    for(std::size_t k = 0; k < 3; ++k)
    {
      const std::size_t g = adjacency.twin[faces[i]][k];
      if(g == std::size_t(-1) || cd.face_chart[g] != c)
        continue;
      const std::size_t a = tris[faces[i]][k], b = tris[faces[i]][(k + 1) % 3];
      const std::size_t ca = corner_of(g, a), cb = corner_of(g, b);
      if(ca != std::size_t(-1))
        corners.unite(3 * i + k, ca);
      if(cb != std::size_t(-1))
        corners.unite(3 * i + (k + 1) % 3, cb);
    }
  s.corner_vertex.assign(3 * F, std::size_t(-1));
  std::vector<std::size_t> root_vertex(3 * F, std::size_t(-1));
  for(std::size_t q = 0; q < 3 * F; ++q)
  {
    const std::size_t r = corners.find(q);
    if(root_vertex[r] == std::size_t(-1))
    {
      root_vertex[r] = s.vertex_point.size();
      s.vertex_point.push_back(tris[faces[q / 3]][q % 3]);
    }
    s.corner_vertex[q] = root_vertex[r];
  }
  // edges: an interior edge once (from the face of smaller local index), a boundary edge once
  std::vector<std::size_t> boundary_edges;
  for(std::size_t i = 0; i < F; ++i)
    for(std::size_t k = 0; k < 3; ++k)
    {
      const std::size_t g = adjacency.twin[faces[i]][k];
      const bool interior = g != std::size_t(-1) && cd.face_chart[g] == c;
      if(interior && local_face[g] < i)
        continue;
      s.edges.emplace_back(s.corner_vertex[3 * i + k], s.corner_vertex[3 * i + (k + 1) % 3]);
      if(interior)
        s.edge_faces.emplace_back(i, local_face[g]);
      else
      {
        s.edge_faces.emplace_back(i, std::size_t(-1));
        boundary_edges.push_back(s.edges.size() - 1);
      }
    }
  // boundary loops: the components of the boundary edges (every boundary vertex of the unpinched
  // chart has two of them)
  Union_find loops(s.vertex_point.size());
  for(std::size_t e : boundary_edges)
    loops.unite(s.edges[e].first, s.edges[e].second);
  std::vector<std::size_t> loop_of(s.vertex_point.size(), std::size_t(-1));
  for(std::size_t e : boundary_edges)
  {
    const std::size_t r = loops.find(s.edges[e].first);
    if(loop_of[r] == std::size_t(-1))
      loop_of[r] = s.loops++;
    s.edge_faces[e].second = F + loop_of[r];
  }
  return s;
}

} // namespace chart_handles_detail

// the genus of every chart, and for each chart of genus > 0 a shortest handle cycle (from up to
// `roots` roots); `points` are the input positions (lengths)
inline std::vector<Chart_handle> chart_handles(const std::vector<Tri>& tris, const Chart_decomposition& cd,
                                               const std::vector<Vec3>& points, const Triangle_adjacency& adjacency,
                                               std::size_t roots = 3)
{
  using namespace chart_handles_detail;
  std::vector<Chart_handle> handles;
  {
    // a subsurface of a sphere has genus 0: nothing to look for when every component of the
    // surface has genus 0 (V - E + F = 2 per component, E = 3F / 2 on a closed surface)
    Union_find components(points.size());
    std::vector<char> used(points.size(), 0);
    for(const Tri& t : tris)
      for(std::size_t k = 0; k < 3; ++k)
      {
        used[t[k]] = 1;
        components.unite(t[k], t[(k + 1) % 3]);
      }
    long V = 0, C = 0;
    for(std::size_t v = 0; v < points.size(); ++v)
      if(used[v])
      {
        ++V;
        C += components.find(v) == v ? 1 : 0;
      }
    bool closed = true;
    for(const auto& tw : adjacency.twin)
      for(std::size_t g : tw)
        closed = closed && g != std::size_t(-1);
    if(closed && 2 * V - long(tris.size()) == 4 * C)
      return handles;
  }
  const std::size_t nc = cd.chart_label.size();
  std::vector<std::vector<std::size_t> > chart_faces(nc);
  for(std::size_t f = 0; f < tris.size(); ++f)
    chart_faces[cd.face_chart[f]].push_back(f);
  std::vector<std::size_t> local_face(tris.size(), std::size_t(-1));
  for(std::size_t c = 0; c < nc; ++c)
  {
    const std::size_t F = chart_faces[c].size();
    // chi = V - E + F and the boundary loops; only charts that can have a handle are traced
    if(F < 4)
      continue;
    const Chart_surface s = chart_surface(tris, cd, c, chart_faces[c], adjacency, local_face);
    const long chi = long(s.vertex_point.size()) - long(s.edges.size()) + long(F);
    const long twice_genus = 2 - chi - long(s.loops);
    if(twice_genus < 2)
      continue;
    Chart_handle h;
    h.chart = c;
    h.genus = std::size_t(twice_genus / 2);
    h.length = std::numeric_limits<double>::infinity();
    const std::size_t V = s.vertex_point.size(), E = s.edges.size();
    std::vector<std::vector<std::pair<std::size_t, std::size_t> > > incident(V); // (edge, other end)
    std::vector<double> length(E);
    for(std::size_t e = 0; e < E; ++e)
    {
      incident[s.edges[e].first].emplace_back(e, s.edges[e].second);
      incident[s.edges[e].second].emplace_back(e, s.edges[e].first);
      length[e] = norm3(sub3(points[s.vertex_point[s.edges[e].first]], points[s.vertex_point[s.edges[e].second]]));
    }
    std::vector<double> far(V, std::numeric_limits<double>::infinity()); // distance to the roots so far
    std::size_t root = 0;
    for(std::size_t round = 0; round < roots; ++round)
    {
      // shortest-path tree from root
      std::vector<double> dist(V, std::numeric_limits<double>::infinity());
      std::vector<std::size_t> parent_edge(V, std::size_t(-1));
      typedef std::pair<double, std::size_t> Item;
      std::priority_queue<Item, std::vector<Item>, std::greater<Item> > queue;
      dist[root] = 0.;
      queue.emplace(0., root);
      while(!queue.empty())
      {
        const Item it = queue.top();
        queue.pop();
        if(it.first > dist[it.second])
          continue;
        for(const auto& ie : incident[it.second])
        {
          const double d = it.first + length[ie.first];
          if(d < dist[ie.second])
          {
            dist[ie.second] = d;
            parent_edge[ie.second] = ie.first;
            queue.emplace(d, ie.second);
          }
        }
      }
      std::vector<char> in_tree(E, 0);
      for(std::size_t v = 0; v < V; ++v)
        if(parent_edge[v] != std::size_t(-1))
          in_tree[parent_edge[v]] = 1;
      // the dual tree: a maximum spanning tree, by the length of their loops, of the other edges
      std::vector<std::size_t> others;
      std::vector<double> loop_length(E, 0.);
      for(std::size_t e = 0; e < E; ++e)
        if(!in_tree[e])
        {
          others.push_back(e);
          loop_length[e] = dist[s.edges[e].first] + dist[s.edges[e].second] + length[e];
        }
      std::sort(others.begin(), others.end(), [&](std::size_t a, std::size_t b) {
        return loop_length[a] > loop_length[b] || (loop_length[a] == loop_length[b] && a < b);
      });
      Union_find dual(F + s.loops);
      std::size_t best = std::size_t(-1);
      for(std::size_t e : others)
      {
        const std::size_t a = dual.find(s.edge_faces[e].first), b = dual.find(s.edge_faces[e].second);
        if(a != b)
          dual.unite(a, b);
        else if(best == std::size_t(-1) || loop_length[e] < loop_length[best])
          best = e; // neither tree: a generator
      }
      if(best != std::size_t(-1) && loop_length[best] < h.length)
      {
        // the loop: root -> first end, the edge, second end -> root, without the common part
        std::vector<std::size_t> a_path, b_path;
        for(std::size_t v = s.edges[best].first;; v = s.edges[parent_edge[v]].first == v ? s.edges[parent_edge[v]].second
                                                                                              : s.edges[parent_edge[v]].first)
        {
          a_path.push_back(v);
          if(parent_edge[v] == std::size_t(-1))
            break;
        }
        for(std::size_t v = s.edges[best].second;; v = s.edges[parent_edge[v]].first == v ? s.edges[parent_edge[v]].second
                                                                                               : s.edges[parent_edge[v]].first)
        {
          b_path.push_back(v);
          if(parent_edge[v] == std::size_t(-1))
            break;
        }
        while(a_path.size() > 1 && b_path.size() > 1 && a_path[a_path.size() - 2] == b_path[b_path.size() - 2])
        {
          a_path.pop_back();
          b_path.pop_back();
        }
        h.cycle.clear();
        for(std::size_t v : a_path)
          h.cycle.push_back(s.vertex_point[v]);
        for(std::size_t i = b_path.size() - 1; i-- > 0;) // b_path.back() is the common vertex, already in
          h.cycle.push_back(s.vertex_point[b_path[i]]);
        h.length = loop_length[best] - 2. * dist[a_path.back()];
      }
      // the next root: the vertex farthest from the roots so far
      std::size_t next = root;
      for(std::size_t v = 0; v < V; ++v)
      {
        far[v] = (std::min)(far[v], dist[v]);
        if(std::isfinite(far[v]) && far[v] > far[next])
          next = v;
      }
      if(next == root)
        break;
      root = next;
    }
    handles.push_back(std::move(h));
  }
  return handles;
}

} // namespace internal
} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_INTERNAL_CHART_HANDLES_H
