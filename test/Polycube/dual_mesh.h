// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// A tiny OFF reader building the dual graph of a triangle mesh (faces sharing an edge / only a
// vertex), without CGAL: shared by test_graph_cut.cpp and bench/bench_graph_cut.cpp, which build
// graph-cut problems on real meshes independently of the package's own mesh code.

#ifndef POLYCUBE_TEST_DUAL_MESH_H
#define POLYCUBE_TEST_DUAL_MESH_H

#include <CGAL/Polycube/label.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace Polycube_test {

// ---- tiny OFF reader + dual graph (faces sharing an edge / only a vertex)
struct Dual_mesh
{
  std::vector<std::array<double, 3> > normals; // unit face normals
  std::vector<std::array<std::size_t, 2> > edge_pairs, vertex_pairs;
  std::vector<double> edge_dot; // n_p . n_q on edge pairs
};

inline bool read_dual_mesh(const std::string& file, Dual_mesh& dm)
{
  std::ifstream in(file);
  if(!in)
    return false;
  std::string head;
  in >> head;
  if(head != "OFF")
    return false;
  std::size_t nv, nf, ne;
  in >> nv >> nf >> ne;
  std::vector<std::array<double, 3> > pts(nv);
  for(auto& p : pts)
    in >> p[0] >> p[1] >> p[2];
  std::vector<std::array<std::size_t, 3> > tris(nf);
  for(auto& t : tris)
  {
    std::size_t k;
    in >> k >> t[0] >> t[1] >> t[2];
    if(k != 3)
      return false;
  }
  if(!in)
    return false;
  dm.normals.resize(nf);
  for(std::size_t f = 0; f < nf; ++f)
  {
    const auto &a = pts[tris[f][0]], &b = pts[tris[f][1]], &c = pts[tris[f][2]];
    double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if(len == 0.)
      len = 1.;
    dm.normals[f] = {{n[0] / len, n[1] / len, n[2] / len}};
  }
  std::map<std::pair<std::size_t, std::size_t>, std::vector<std::size_t> > edge_faces;
  std::vector<std::vector<std::size_t> > vertex_faces(nv);
  for(std::size_t f = 0; f < nf; ++f)
    for(int i = 0; i < 3; ++i)
    {
      std::size_t a = tris[f][i], b = tris[f][(i + 1) % 3];
      edge_faces[{std::min(a, b), std::max(a, b)}].push_back(f);
      vertex_faces[a].push_back(f);
    }
  std::set<std::pair<std::size_t, std::size_t> > edge_set;
  for(const auto& ef : edge_faces)
    if(ef.second.size() == 2)
    {
      std::size_t p = std::min(ef.second[0], ef.second[1]), q = std::max(ef.second[0], ef.second[1]);
      edge_set.insert({p, q});
    }
  for(const auto& pq : edge_set)
  {
    dm.edge_pairs.push_back({{pq.first, pq.second}});
    const auto &a = dm.normals[pq.first], &b = dm.normals[pq.second];
    dm.edge_dot.push_back(a[0] * b[0] + a[1] * b[1] + a[2] * b[2]);
  }
  std::set<std::pair<std::size_t, std::size_t> > vset;
  for(const auto& vf : vertex_faces)
    for(std::size_t i = 0; i < vf.size(); ++i)
      for(std::size_t j = i + 1; j < vf.size(); ++j)
      {
        std::pair<std::size_t, std::size_t> pq(std::min(vf[i], vf[j]), std::max(vf[i], vf[j]));
        if(!edge_set.count(pq))
          vset.insert(pq);
      }
  for(const auto& pq : vset)
    dm.vertex_pairs.push_back({{pq.first, pq.second}});
  return true;
}

inline double fidelity(const std::array<double, 3>& n, std::size_t l)
{
  const std::array<double, 3> d = CGAL::Polycube::label_direction(l);
  const double x = (n[0] * d[0] + n[1] * d[1] + n[2] * d[2] - 1.) / 0.2;
  return 1. - std::exp(-0.5 * x * x);
}

} // namespace Polycube_test

#endif // POLYCUBE_TEST_DUAL_MESH_H
