// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team

#ifndef CGAL_POLYCUBE_INTERNAL_SEGMENTATION_TOPOLOGY_H
#define CGAL_POLYCUBE_INTERNAL_SEGMENTATION_TOPOLOGY_H

#include <CGAL/assertions.h>
#include <CGAL/number_utils.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>

#include <boost/graph/graph_traits.hpp>
#include <boost/property_map/property_map.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace CGAL {
namespace Polycube {

namespace internal {

/*
 * Index-based copy of the connectivity of a closed triangle mesh, built once.
 *
 * Halfedge `h = 3 * f + k` is the `k`-th halfedge of face `f`; it goes from
 * `face_vertices[h]` to `face_vertices[next(h)]`, and face `f` lies on its left.
 * `ring_halfedges[ring_offsets[v] .. ring_offsets[v + 1])` lists the halfedges whose target is
 * `v` in cyclic order around `v` (two consecutive ones belong to faces sharing an edge).
 */
struct Index_topology
{
  static constexpr std::size_t NONE = (std::numeric_limits<std::size_t>::max)();

  std::size_t nf = 0, nv = 0;
  std::vector<std::size_t> face_vertices; // 3 nf
  std::vector<std::size_t> opposite_;     // 3 nf
  std::vector<std::size_t> ring_offsets;  // nv + 1
  std::vector<std::size_t> ring_halfedges;
  std::vector<std::size_t> ring_faces;     // face of each ring halfedge
  std::vector<std::size_t> adjacent_face;  // 3 nf: face of the opposite halfedge
  std::vector<std::array<double, 3> > points;
  std::vector<double> face_areas;
  double mean_edge_length = 0.;

  static std::size_t next(std::size_t h) { return (h % 3 == 2) ? h - 2 : h + 1; }
  static std::size_t prev(std::size_t h) { return (h % 3 == 0) ? h + 2 : h - 1; }
  static std::size_t face(std::size_t h) { return h / 3; }
  std::size_t opposite(std::size_t h) const { return opposite_[h]; }
  std::size_t source(std::size_t h) const { return face_vertices[h]; }
  std::size_t target(std::size_t h) const { return face_vertices[next(h)]; }
  std::size_t number_of_halfedges() const { return 3 * nf; }

  void compute_geometry()
  {
    face_areas.resize(nf);
    for(std::size_t f = 0; f < nf; ++f)
    {
      const std::array<double, 3>& a = points[face_vertices[3 * f]];
      const std::array<double, 3>& b = points[face_vertices[3 * f + 1]];
      const std::array<double, 3>& c = points[face_vertices[3 * f + 2]];
      const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
      const double w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
      const double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
      face_areas[f] = 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    }
    double sum = 0.;
    std::size_t count = 0;
    for(std::size_t h = 0; h < 3 * nf; ++h)
    {
      if(h > opposite_[h])
        continue;
      const std::array<double, 3>& a = points[source(h)];
      const std::array<double, 3>& b = points[target(h)];
      sum += std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
      ++count;
    }
    mean_edge_length = count > 0 ? sum / double(count) : 0.;
  }
};

// Builds everything from the mesh. `faces` and `vertices` receive the descriptors in index order,
// `halfedges` the mesh halfedge of each index halfedge.
template <class TriangleMesh, class VertexPointMap, class FaceIndexMap, class VertexIndexMap>
void build_index_topology(Index_topology& topo, const TriangleMesh& tm, VertexPointMap vpm, FaceIndexMap fim,
                          VertexIndexMap vim,
                          std::vector<typename boost::graph_traits<TriangleMesh>::face_descriptor>& faces_out,
                          std::vector<typename boost::graph_traits<TriangleMesh>::vertex_descriptor>& vertices_out,
                          std::vector<typename boost::graph_traits<TriangleMesh>::halfedge_descriptor>& halfedges_out)
{
  typedef boost::graph_traits<TriangleMesh> GT;
  typedef typename GT::face_descriptor face_descriptor;
  typedef typename GT::vertex_descriptor vertex_descriptor;
  typedef typename GT::halfedge_descriptor halfedge_descriptor;

  topo.nf = 0;
  for(face_descriptor f : faces(tm)) { (void)f; ++topo.nf; }
  topo.nv = 0;
  for(vertex_descriptor v : vertices(tm)) { (void)v; ++topo.nv; }

  faces_out.assign(topo.nf, GT::null_face());
  vertices_out.assign(topo.nv, GT::null_vertex());
  for(face_descriptor f : faces(tm))
  {
    const std::size_t i = static_cast<std::size_t>(get(fim, f));
    CGAL_precondition_msg(i < topo.nf && faces_out[i] == GT::null_face(),
                          "face indices must be 0 .. number_of_faces - 1 (call collect_garbage() first)");
    faces_out[i] = f;
  }
  topo.points.resize(topo.nv);
  for(vertex_descriptor v : vertices(tm))
  {
    const std::size_t i = static_cast<std::size_t>(get(vim, v));
    CGAL_precondition_msg(i < topo.nv && vertices_out[i] == GT::null_vertex(),
                          "vertex indices must be 0 .. number_of_vertices - 1 (call collect_garbage() first)");
    vertices_out[i] = v;
    const auto& p = get(vpm, v);
    topo.points[i] = {{CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())}};
  }

  topo.face_vertices.resize(3 * topo.nf);
  halfedges_out.resize(3 * topo.nf);
  for(std::size_t f = 0; f < topo.nf; ++f)
  {
    halfedge_descriptor h = halfedge(faces_out[f], tm);
    for(std::size_t k = 0; k < 3; ++k)
    {
      halfedges_out[3 * f + k] = h;
      topo.face_vertices[3 * f + k] = static_cast<std::size_t>(get(vim, source(h, tm)));
      h = next(h, tm);
    }
    CGAL_precondition_msg(h == halfedges_out[3 * f], "the mesh must be a triangle mesh");
  }

  topo.opposite_.assign(3 * topo.nf, Index_topology::NONE);
  for(std::size_t h = 0; h < 3 * topo.nf; ++h)
  {
    const halfedge_descriptor oh = opposite(halfedges_out[h], tm);
    CGAL_precondition_msg(!is_border(oh, tm), "the mesh must be closed");
    const std::size_t of = static_cast<std::size_t>(get(fim, face(oh, tm)));
    std::size_t found = Index_topology::NONE;
    for(std::size_t k = 0; k < 3; ++k)
      if(halfedges_out[3 * of + k] == oh)
        found = 3 * of + k;
    CGAL_assertion(found != Index_topology::NONE);
    topo.opposite_[h] = found;
  }

  // one-rings: incoming halfedges, in cyclic order
  topo.ring_offsets.assign(topo.nv + 1, 0);
  std::vector<std::size_t> start(topo.nv, Index_topology::NONE);
  for(std::size_t h = 0; h < 3 * topo.nf; ++h)
  {
    const std::size_t v = topo.target(h);
    ++topo.ring_offsets[v + 1];
    if(start[v] == Index_topology::NONE)
      start[v] = h;
  }
  for(std::size_t v = 0; v < topo.nv; ++v)
    topo.ring_offsets[v + 1] += topo.ring_offsets[v];
  topo.ring_halfedges.resize(3 * topo.nf);
  for(std::size_t v = 0; v < topo.nv; ++v)
  {
    const std::size_t degree = topo.ring_offsets[v + 1] - topo.ring_offsets[v];
    CGAL_precondition_msg(degree > 0, "the mesh must not have isolated vertices");
    std::size_t h = start[v], k = 0;
    do
    {
      CGAL_precondition_msg(k < degree, "the mesh must be vertex-manifold");
      topo.ring_halfedges[topo.ring_offsets[v] + k] = h;
      ++k;
      h = topo.opposite_[topo.next(h)];
    } while(h != start[v]);
    CGAL_precondition_msg(k == degree, "the mesh must be vertex-manifold");
  }
  topo.ring_faces.resize(3 * topo.nf);
  topo.adjacent_face.resize(3 * topo.nf);
  for(std::size_t h = 0; h < 3 * topo.nf; ++h)
  {
    topo.ring_faces[h] = Index_topology::face(topo.ring_halfedges[h]);
    topo.adjacent_face[h] = Index_topology::face(topo.opposite_[h]);
  }
  topo.compute_geometry();
}

} // namespace internal
} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_INTERNAL_SEGMENTATION_TOPOLOGY_H
