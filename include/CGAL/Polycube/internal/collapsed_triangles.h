// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// Triangles that necessarily collapse in the exact PolyCube of a labeling, and a clean-up that
// relabels them away while keeping validity and monotonicity.
//
// In the exact PolyCube (§4), the vertices of the charts of axis b are given one coordinate b per
// plane group: the charts of axis b that share a vertex are united (exactly as
// `make_axis_variables()` of exact_polycube.h does), and a vertex of a face of a chart of group G
// gets the coordinate of G. A triangle of label axis a whose three vertices all lie on the same
// group of an axis b != a therefore has its coordinates a (its own chart) and b shared by its three
// vertices: it is degenerate (collinear) whatever the deformation does.

#ifndef CGAL_POLYCUBE_INTERNAL_COLLAPSED_TRIANGLES_H
#define CGAL_POLYCUBE_INTERNAL_COLLAPSED_TRIANGLES_H

#include <CGAL/Polycube/chart_validity.h>
#include <CGAL/Polycube/internal/union_find.h>
#include <CGAL/Polycube/label.h>
#include <CGAL/Polycube/turning_points.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <vector>

namespace CGAL {
namespace Polycube {
namespace internal {

// A face that collapses, the axis b of the plane group its three vertices lie on, and the label of
// (the charts of) that group.
struct Collapsing_triangle
{
  std::size_t face;
  std::size_t axis;
  std::size_t group_label;
};

// The collapsing triangles of `labels` on the triangles `tris` (vertex indices < number_of_vertices),
// in increasing face order (a face is listed once, for its smallest collapsing axis).
inline std::vector<Collapsing_triangle> collapsing_triangles(const std::vector<std::array<std::size_t, 3> >& tris,
                                                             const std::vector<std::size_t>& labels,
                                                             std::size_t number_of_vertices)
{
  const std::size_t nf = tris.size();
  const std::size_t none = std::size_t(-1);
  std::vector<Collapsing_triangle> out;
  std::vector<char> listed(nf, 0);
  std::vector<std::size_t> root_label(number_of_vertices, none);
  for(std::size_t b = 0; b < 3; ++b)
  {
    // plane groups of axis b: the vertices of the faces of axis b, united face by face (two charts
    // of axis b sharing a vertex end in one group, as in make_axis_variables())
    Union_find uf(number_of_vertices);
    std::vector<char> on(number_of_vertices, 0);
    for(std::size_t f = 0; f < nf; ++f)
    {
      if(label_axis(labels[f]) != b)
        continue;
      for(std::size_t v : tris[f])
        on[v] = 1;
      uf.unite(tris[f][0], tris[f][1]);
      uf.unite(tris[f][0], tris[f][2]);
    }
    std::fill(root_label.begin(), root_label.end(), none);
    for(std::size_t f = 0; f < nf; ++f)
      if(label_axis(labels[f]) == b)
      {
        const std::size_t r = uf.find(tris[f][0]);
        if(root_label[r] == none)
          root_label[r] = labels[f];
      }
    for(std::size_t f = 0; f < nf; ++f)
    {
      if(listed[f] || label_axis(labels[f]) == b)
        continue;
      const std::array<std::size_t, 3>& t = tris[f];
      if(!on[t[0]] || !on[t[1]] || !on[t[2]])
        continue;
      const std::size_t r = uf.find(t[0]);
      if(uf.find(t[1]) != r || uf.find(t[2]) != r)
        continue;
      listed[f] = 1;
      out.push_back(Collapsing_triangle{f, b, root_label[r]});
    }
  }
  std::sort(out.begin(), out.end(),
            [](const Collapsing_triangle& x, const Collapsing_triangle& y) { return x.face < y.face; });
  return out;
}

// The face vertex triples of an analysed segmentation (faces in index order).
template <typename Seg>
std::vector<std::array<std::size_t, 3> > segmentation_triangles(const Seg& seg)
{
  std::vector<std::array<std::size_t, 3> > tris(seg.number_of_faces());
  for(std::size_t f = 0; f < tris.size(); ++f)
    for(std::size_t k = 0; k < 3; ++k)
      tris[f][k] = seg.halfedge_target(3 * f + k);
  return tris;
}

// What `remove_collapsing_triangles()` did.
struct Collapse_cleanup_result
{
  std::size_t before = 0;          // collapsing triangles at the start
  std::size_t after = 0;           // collapsing triangles left
  std::size_t relabeled_faces = 0; // faces whose label changed
  std::size_t rounds = 0;          // rounds run
};

// Relabels collapsing triangles away: each collapsing face takes the label of the plane group its
// vertices lie on, alone or, when that is refused, with its edge-neighbours of its own label, then
// with the edge-adjacent faces that collapse onto the same group, then with its whole chart (at most
// 32 faces); a change is kept only if it lowers the number of collapsing triangles, adds no
// opposite labels around a vertex and does not make the labeling less valid or less monotone than it
// was (validity and all-monotone verdicts kept, no more invalid-chart, corner or non-monotone-boundary
// defects). Repeated until no collapsing triangle is left or a round changes nothing. `seg` is
// re-analysed on `labels` at the end.
template <typename Seg, typename NP>
Collapse_cleanup_result remove_collapsing_triangles(Seg& seg, std::vector<std::size_t>& labels, const NP& np,
                                                    std::size_t max_rounds = 10)
{
  Collapse_cleanup_result res;
  const std::vector<std::array<std::size_t, 3> > tris = segmentation_triangles(seg);
  const std::size_t nv = seg.number_of_vertices(), nf = tris.size();
  std::vector<Collapsing_triangle> list = collapsing_triangles(tris, labels, nv);
  res.before = res.after = list.size();
  if(list.empty())
  {
    seg.update(labels);
    return res;
  }

  // faces around each vertex
  std::vector<std::vector<std::size_t> > vertex_faces(nv);
  for(std::size_t f = 0; f < nf; ++f)
    for(std::size_t v : tris[f])
      vertex_faces[v].push_back(f);

  // faces sharing an edge
  std::vector<std::array<std::size_t, 3> > edge_neighbors(nf);
  for(std::size_t f = 0; f < nf; ++f)
    for(std::size_t k = 0; k < 3; ++k)
    {
      const std::size_t u = tris[f][k], w = tris[f][(k + 1) % 3];
      edge_neighbors[f][k] = f;
      for(std::size_t g : vertex_faces[u])
        if(g != f && std::find(tris[g].begin(), tris[g].end(), w) != tris[g].end())
          edge_neighbors[f][k] = g;
    }

  struct State
  {
    bool valid, monotone;
    std::size_t defects;
  };
  Monotonicity_analysis mono;
  std::vector<char> good;
  const auto evaluate = [&]() {
    seg.update(labels);
    compute_turning_points(seg, mono, np);
    const Segmentation_validity& v = seg.validity();
    const std::size_t not_good = compute_chart_validity(seg, &mono, good);
    return State{seg.is_valid(), mono.all_monotone(),
                 v.opposite_adjacencies + v.charts_with_few_neighbors + v.invalid_corners + v.corner_free_loops +
                   mono.number_of_non_monotone_boundaries + not_good};
  };
  State current = evaluate();
  const auto no_opposite = [&](std::size_t f, std::size_t L) {
    for(std::size_t v : tris[f])
      for(std::size_t g : vertex_faces[v])
        if(are_opposite_labels(labels[g], L))
          return false;
    return true;
  };
  // tries to give `faces` the label L; keeps the change if it is an improvement
  const auto attempt = [&](const std::vector<std::size_t>& faces, std::size_t L) {
    std::vector<std::size_t> saved;
    for(std::size_t f : faces)
      saved.push_back(labels[f]);
    for(std::size_t f : faces)
      labels[f] = L;
    for(std::size_t f : faces)
      if(!no_opposite(f, L))
      {
        for(std::size_t i = 0; i < faces.size(); ++i)
          labels[faces[i]] = saved[i];
        return false;
      }
    const std::size_t count = collapsing_triangles(tris, labels, nv).size();
    if(count < res.after)
    {
      const State s = evaluate();
      if((s.valid || !current.valid) && (s.monotone || !current.monotone) && s.defects <= current.defects)
      {
        current = s;
        res.after = count;
        for(std::size_t i = 0; i < faces.size(); ++i)
          if(saved[i] != L)
            ++res.relabeled_faces;
        return true;
      }
    }
    for(std::size_t i = 0; i < faces.size(); ++i)
      labels[faces[i]] = saved[i];
    return false;
  };

  const std::size_t max_chart_faces = 32;
  std::vector<std::size_t> is_collapsing;
  for(std::size_t round = 0; round < max_rounds && !list.empty(); ++round)
  {
    ++res.rounds;
    bool progress = false;
    for(const Collapsing_triangle& ct : list)
    {
      const std::size_t f = ct.face;
      const std::size_t a = label_axis(labels[f]);
      if(a == ct.axis || labels[f] == ct.group_label)
        continue; // changed by an earlier move of this round
      if(attempt({f}, ct.group_label))
      {
        progress = true;
        continue;
      }
      // the face with its edge-neighbours of its own label
      std::vector<std::size_t> group{f};
      for(std::size_t g : edge_neighbors[f])
        if(g != f && labels[g] == labels[f])
          group.push_back(g);
      if(group.size() > 1 && attempt(group, ct.group_label))
      {
        progress = true;
        continue;
      }
      // the face with the edge-adjacent faces that collapse onto the same group (any label)
      is_collapsing.assign(nf, std::size_t(-1));
      for(const Collapsing_triangle& c : collapsing_triangles(tris, labels, nv))
        is_collapsing[c.face] = c.group_label;
      std::vector<std::size_t> cluster{f};
      for(std::size_t i = 0; i < cluster.size() && cluster.size() < 16; ++i)
        for(std::size_t g : edge_neighbors[cluster[i]])
          if(is_collapsing[g] == ct.group_label && std::find(cluster.begin(), cluster.end(), g) == cluster.end())
            cluster.push_back(g);
      if(cluster.size() > 1 && attempt(cluster, ct.group_label))
      {
        progress = true;
        continue;
      }
      // the whole chart of the face, when it is small
      std::vector<std::size_t> chart{f};
      for(std::size_t i = 0; i < chart.size() && chart.size() <= max_chart_faces; ++i)
        for(std::size_t g : edge_neighbors[chart[i]])
          if(labels[g] == labels[f] && std::find(chart.begin(), chart.end(), g) == chart.end())
            chart.push_back(g);
      if(chart.size() > group.size() && chart.size() <= max_chart_faces && attempt(chart, ct.group_label))
        progress = true;
    }
    list = collapsing_triangles(tris, labels, nv);
    if(!progress)
      break;
  }
  res.after = list.size();
  seg.update(labels);
  return res;
}

} // namespace internal
} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_INTERNAL_COLLAPSED_TRIANGLES_H
