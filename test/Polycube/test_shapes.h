// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// Synthetic closed manifold test meshes shared by the Polycube tests: subdivided cube and boxes,
// polycubes made of unit voxels (L shape, staircase, box with a square through-hole), a rotated
// box, a sphere, and the "normal labeling" (argmax of the face normal).

#ifndef CGAL_POLYCUBE_TEST_SHAPES_H
#define CGAL_POLYCUBE_TEST_SHAPES_H

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <map>
#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

namespace Polycube_test {

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef K::Point_3 Point;
typedef K::Vector_3 Vector;
typedef CGAL::Surface_mesh<Point> Mesh;
typedef Mesh::Face_index Face;
typedef Mesh::Vertex_index Vertex;

typedef std::array<int, 3> Voxel;

// Surface of a union of unit voxels (voxel (i,j,k) = [i,i+1]x[j,j+1]x[k,k+1] times `size`), each
// voxel face split into a `subdivisions` x `subdivisions` grid of squares, each square cut into two
// triangles along the same diagonal. Shared lattice points are merged, so the surface is closed;
// it is manifold as long as no two voxels touch only along an edge or at a vertex.
// Outward orientation.
inline Mesh make_voxel_polycube(const std::vector<Voxel>& voxels, int subdivisions, double size = 1.)
{
  const int m = subdivisions;
  std::set<Voxel> filled(voxels.begin(), voxels.end());
  Mesh mesh;
  std::map<Voxel, Vertex> lattice;
  auto vertex_at = [&](const Voxel& p) {
    auto it = lattice.find(p);
    if(it != lattice.end())
      return it->second;
    const double s = size / double(m);
    Vertex v = mesh.add_vertex(Point(p[0] * s, p[1] * s, p[2] * s));
    lattice.emplace(p, v);
    return v;
  };
  for(const Voxel& vx : filled)
  {
    for(int axis = 0; axis < 3; ++axis)
    {
      for(int sign = -1; sign <= 1; sign += 2)
      {
        Voxel nb = vx;
        nb[axis] += sign;
        if(filled.count(nb))
          continue;
        // e1 x e2 = outward normal
        int e1 = (axis + 1) % 3, e2 = (axis + 2) % 3;
        if(sign < 0)
          std::swap(e1, e2);
        Voxel base{{vx[0] * m, vx[1] * m, vx[2] * m}};
        if(sign > 0)
          base[axis] += m;
        for(int p = 0; p < m; ++p)
        {
          for(int q = 0; q < m; ++q)
          {
            auto corner = [&](int dp, int dq) {
              Voxel c = base;
              c[e1] += p + dp;
              c[e2] += q + dq;
              return vertex_at(c);
            };
            const Vertex a = corner(0, 0), b = corner(1, 0), c = corner(1, 1), d = corner(0, 1);
            if(mesh.add_face(a, b, c) == Mesh::null_face() || mesh.add_face(a, c, d) == Mesh::null_face())
              throw std::runtime_error("make_voxel_polycube: non-manifold voxel configuration");
          }
        }
      }
    }
  }
  return mesh;
}

// a box of nx x ny x nz unit voxels
inline Mesh make_box(int nx, int ny, int nz, int subdivisions, double size = 1.)
{
  std::vector<Voxel> v;
  for(int i = 0; i < nx; ++i)
    for(int j = 0; j < ny; ++j)
      for(int k = 0; k < nz; ++k)
        v.push_back({{i, j, k}});
  return make_voxel_polycube(v, subdivisions, size);
}

// the unit cube [0,1]^3, each side an n x n grid (2 n^2 triangles per side, 12 n^2 in all)
inline Mesh make_subdivided_cube(int n) { return make_voxel_polycube({{{0, 0, 0}}}, n); }

// L shape in the XZ plane, one voxel deep in Y: voxels (0,0,0), (1,0,0), (0,0,1).
// 8 charts, 12 corners, 18 boundaries.
inline Mesh make_l_shape(int subdivisions)
{
  return make_voxel_polycube({{{0, 0, 0}}, {{1, 0, 0}}, {{0, 0, 1}}}, subdivisions);
}

// staircase with `steps` steps in the XZ plane (column i has steps - i voxels), one voxel deep in Y.
// Its profile has 2 * steps + 2 vertices: 2 * steps + 4 charts, 4 * (steps + 1) corners and
// 6 * (steps + 1) boundaries.
inline Mesh make_stepped(int steps, int subdivisions)
{
  std::vector<Voxel> v;
  for(int i = 0; i < steps; ++i)
    for(int k = 0; k < steps - i; ++k)
      v.push_back({{i, 0, k}});
  return make_voxel_polycube(v, subdivisions);
}

// a 3 x 3 x 1 voxel slab with the centre voxel removed: genus 1 "torus-like" polycube.
// 10 charts (4 outer walls, 4 hole walls, top and bottom annuli), 16 corners, 24 boundaries.
inline Mesh make_box_with_hole(int subdivisions)
{
  std::vector<Voxel> v;
  for(int i = 0; i < 3; ++i)
    for(int j = 0; j < 3; ++j)
      if(i != 1 || j != 1)
        v.push_back({{i, j, 0}});
  return make_voxel_polycube(v, subdivisions);
}

// rotates every vertex of `mesh` by `angle_degrees` about the unit axis `axis` through `center`
inline void rotate(Mesh& mesh, double angle_degrees, Vector axis, const Point& center)
{
  axis = axis / std::sqrt(axis.squared_length());
  const double a = angle_degrees * 3.14159265358979323846 / 180., c = std::cos(a), s = std::sin(a);
  for(Vertex v : mesh.vertices())
  {
    const Vector p = mesh.point(v) - center;
    // Rodrigues
    const Vector r = p * c + CGAL::cross_product(axis, p) * s + axis * ((axis * p) * (1. - c));
    mesh.point(v) = center + r;
  }
}

// a 3 x 2 x 1 box rotated by `angle_degrees` about the axis (1, 2, 3)
inline Mesh make_rotated_box(double angle_degrees, int subdivisions)
{
  Mesh m = make_box(3, 2, 1, subdivisions);
  rotate(m, angle_degrees, Vector(1, 2, 3), Point(1.5, 1., 0.5));
  return m;
}

// unit sphere: the subdivided cube centred at the origin, each vertex projected to the sphere
inline Mesh make_sphere(int n)
{
  Mesh m = make_subdivided_cube(n);
  for(Vertex v : m.vertices())
  {
    const Vector p = m.point(v) - Point(0.5, 0.5, 0.5);
    m.point(v) = CGAL::ORIGIN + p / std::sqrt(p.squared_length());
  }
  return m;
}

// the (non-unit) normal of face f
inline Vector face_normal(const Mesh& m, Face f)
{
  auto h = m.halfedge(f);
  const Point& a = m.point(m.source(h));
  const Point& b = m.point(m.target(h));
  const Point& c = m.point(m.target(m.next(h)));
  return CGAL::cross_product(b - a, c - a);
}

inline Point face_centroid(const Mesh& m, Face f)
{
  auto h = m.halfedge(f);
  return CGAL::centroid(m.point(m.source(h)), m.point(m.target(h)), m.point(m.target(m.next(h))));
}

// the label (0:+X 1:-X 2:+Y 3:-Y 4:+Z 5:-Z) of the dominant coordinate of n (ties: lowest axis)
inline std::size_t dominant_label(const Vector& n)
{
  std::size_t axis = 0;
  for(std::size_t i = 1; i < 3; ++i)
    if(std::abs(n[int(i)]) > std::abs(n[int(axis)]))
      axis = i;
  return 2 * axis + (n[int(axis)] >= 0 ? 0 : 1);
}

// the "normal labeling": argmax of the face normal, indexed by face index
inline std::vector<std::size_t> normal_labeling(const Mesh& m)
{
  std::vector<std::size_t> labels(m.number_of_faces(), 0);
  for(Face f : m.faces())
    labels[std::size_t(f)] = dominant_label(face_normal(m, f));
  return labels;
}

} // namespace Polycube_test

#endif // CGAL_POLYCUBE_TEST_SHAPES_H
