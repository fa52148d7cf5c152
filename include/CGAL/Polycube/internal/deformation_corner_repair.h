// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// Repair of the labeling at chart corners for the exact PolyCube: a face that is alone in its chart
// around a corner cannot span a 270 degree corner of that chart, so when it stays inverted after
// the untangling it is relabeled to a neighbouring chart, the chart graph kept.

#ifndef CGAL_POLYCUBE_INTERNAL_DEFORMATION_CORNER_REPAIR_H
#define CGAL_POLYCUBE_INTERNAL_DEFORMATION_CORNER_REPAIR_H

#include <CGAL/Polycube/label.h>
#include <CGAL/Polycube/internal/collapsed_triangles.h>
#include <CGAL/Polycube/internal/deformation_tet_mesh.h>
#include <CGAL/Polycube/internal/polycube_chart_polygons.h>
#include <CGAL/Polycube/internal/union_find.h>

#include <cstddef>
#include <algorithm>
#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <unordered_map>
#include <utility>
#include <vector>

namespace CGAL {
namespace Polycube {
namespace internal {

// an extra test of a repaired labeling by the caller (e.g. that its boundaries stay monotone)
typedef std::function<bool(const std::vector<std::size_t>&)> Labeling_acceptance;

// the number of charts and of chart adjacencies (a summary of the chart graph)
inline std::pair<std::size_t, std::size_t> chart_graph_size(const std::vector<Tri>& tris, const std::vector<std::size_t>& labels)
{
  const Chart_decomposition cd = compute_charts(tris, labels);
  std::size_t adjacencies = 0;
  for(const auto& n : cd.chart_neighbors)
    adjacencies += n.size();
  return std::make_pair(cd.chart_label.size(), adjacencies);
}

// relabels each face f of `faces` that is the only face of its chart around a corner p (the faces
// across its two edges at p have other labels) to one of these two labels, when no face around
// the vertices of f has the opposite label and the chart graph and the number of collapsing
// triangles do not grow. Returns the number of faces relabeled.
inline std::size_t repair_corner_sectors(const std::vector<Tri>& tris, std::vector<std::size_t>& labels,
                                         const std::vector<std::size_t>& faces, std::size_t number_of_vertices,
                                         const Labeling_acceptance& accept = Labeling_acceptance())
{
  std::vector<std::vector<std::size_t> > vertex_faces(number_of_vertices);
  for(std::size_t f = 0; f < tris.size(); ++f)
    for(int k = 0; k < 3; ++k)
      vertex_faces[tris[f][k]].push_back(f);
  const Vertex_faces incidence(tris);
  auto across = [&](std::size_t a, std::size_t b) { return incidence.directed(tris, b, a); }; // the face holding b -> a
  const Chart_decomposition cd = compute_charts(tris, labels);
  const std::pair<std::size_t, std::size_t> graph = chart_graph_size(tris, labels);
  const std::size_t collapsing = collapsing_triangles(tris, labels, number_of_vertices).size();
  // the faces alone in their chart around a corner of a given face
  std::set<std::size_t> lonely;
  for(std::size_t f : faces)
    for(std::size_t p : tris[f])
    {
      std::set<std::size_t> charts;
      for(std::size_t g : vertex_faces[p])
        charts.insert(cd.face_chart[g]);
      if(charts.size() < 3)
        continue;
      for(std::size_t g : vertex_faces[p])
      {
        int k = 0;
        while(tris[g][std::size_t(k)] != p)
          ++k;
        const std::size_t q = tris[g][std::size_t((k + 1) % 3)], w = tris[g][std::size_t((k + 2) % 3)];
        const std::size_t g1 = across(p, q), g2 = across(w, p);
        if(g1 != std::size_t(-1) && g2 != std::size_t(-1) && labels[g1] != labels[g] && labels[g2] != labels[g])
          lonely.insert(g);
      }
    }
  // the inverted faces first: relabeling the face that cannot span its corner is the direct repair;
  // a lonely neighbour at the same corner is tried only when no face there was relabeled yet
  std::vector<std::size_t> order;
  const std::set<std::size_t> inverted(faces.begin(), faces.end());
  for(std::size_t f : lonely)
    if(inverted.count(f) != 0)
      order.push_back(f);
  for(std::size_t f : lonely)
    if(inverted.count(f) == 0)
      order.push_back(f);
  std::set<std::size_t> repaired_corners;
  std::size_t changed = 0;
  for(std::size_t f : order)
  {
    bool corner_repaired = false;
    for(std::size_t p : tris[f])
      corner_repaired = corner_repaired || repaired_corners.count(p) != 0;
    if(corner_repaired && inverted.count(f) == 0)
      continue;
    const std::size_t A = labels[f];
    std::set<std::size_t> candidates;
    for(int k = 0; k < 3; ++k)
    {
      const std::size_t g = across(tris[f][std::size_t(k)], tris[f][std::size_t((k + 1) % 3)]);
      if(g != std::size_t(-1) && labels[g] != A)
        candidates.insert(labels[g]);
    }
    for(std::size_t candidate : candidates)
    {
      bool opposite = false;
      for(std::size_t v : tris[f])
        for(std::size_t g : vertex_faces[v])
          opposite = opposite || (g != f && labels[g] == opposite_label(candidate));
      if(opposite)
        continue;
      labels[f] = candidate;
      if(chart_graph_size(tris, labels) == graph && collapsing_triangles(tris, labels, number_of_vertices).size() <= collapsing &&
         (!accept || accept(labels)))
      {
        ++changed;
        for(std::size_t p : tris[f])
          repaired_corners.insert(p);
        break;
      }
      labels[f] = A;
    }
  }
  return changed;
}

// whether the charts of `labels` satisfy the validity rules of a PolyCube segmentation that the
// exact PolyCube needs: every chart has at least four neighbours, every vertex where three or more
// charts meet has exactly three, no two charts of opposite labels share a vertex, and every
// boundary loop of a chart has a corner
inline bool is_valid_polycube_segmentation(const std::vector<Tri>& tris, const std::vector<std::size_t>& labels,
                                           std::size_t number_of_vertices)
{
  const Chart_decomposition cd = compute_charts(tris, labels);
  for(const auto& n : cd.chart_neighbors)
    if(n.size() < 4)
      return false;
  std::vector<std::vector<std::size_t> > vertex_charts(number_of_vertices);
  for(std::size_t c = 0; c < cd.chart_vertices.size(); ++c)
    for(std::size_t v : cd.chart_vertices[c])
      vertex_charts[v].push_back(c);
  for(const auto& vc : vertex_charts)
  {
    if(vc.size() > 3)
      return false;
    for(std::size_t i = 0; i < vc.size(); ++i)
      for(std::size_t j = i + 1; j < vc.size(); ++j)
        if(are_opposite_labels(cd.chart_label[vc[i]], cd.chart_label[vc[j]]))
          return false;
  }
  const Chart_loops cl = chart_loops(cd, tris, number_of_vertices);
  for(const auto& loops : cl.loops)
    for(const Chart_loop& loop : loops)
      if(loop.corners.empty())
        return false;
  return true;
}

// the face adjacency of a triangle soup, for repeated validity checks of labelings
struct Soup_adjacency
{
  std::vector<std::pair<std::size_t, std::size_t> > edge_pairs; // faces sharing an edge
  std::vector<std::size_t> vertex_offsets, vertex_faces;          // faces around each vertex (CSR)

  Soup_adjacency(const std::vector<Tri>& tris, std::size_t number_of_vertices)
  {
    Vertex_faces incidence(tris, number_of_vertices);
    for(std::size_t f = 0; f < tris.size(); ++f)
      for(std::size_t k = 0; k < 3; ++k)
      {
        const std::size_t g = incidence.directed(tris, tris[f][(k + 1) % 3], tris[f][k]); // as Triangle_adjacency
        if(g != std::size_t(-1) && f < g)
          edge_pairs.emplace_back(f, g);
      }
    vertex_offsets = std::move(incidence.offset);
    vertex_faces = std::move(incidence.face);
  }

  // the first three rules of is_valid_polycube_segmentation (neighbour counts, corner valences,
  // opposite labels at a vertex), without the loop rule, on arrays
  bool is_valid_without_loops(const std::vector<std::size_t>& labels) const
  {
    const std::size_t nf = labels.size();
    Union_find uf(nf);
    for(const auto& e : edge_pairs)
      if(labels[e.first] == labels[e.second])
        uf.unite(e.first, e.second);
    std::vector<std::size_t> chart(nf);
    for(std::size_t f = 0; f < nf; ++f)
      chart[f] = uf.find(f);
    std::vector<std::pair<std::size_t, std::size_t> > adjacent;
    for(const auto& e : edge_pairs)
    {
      const std::size_t a = chart[e.first], b = chart[e.second];
      if(a != b)
      {
        adjacent.emplace_back(a, b);
        adjacent.emplace_back(b, a);
      }
    }
    std::sort(adjacent.begin(), adjacent.end());
    adjacent.erase(std::unique(adjacent.begin(), adjacent.end()), adjacent.end());
    std::vector<std::size_t> neighbours(nf, 0);
    std::vector<char> is_root(nf, 0);
    for(std::size_t f = 0; f < nf; ++f)
      is_root[chart[f]] = 1;
    for(const auto& a : adjacent)
      ++neighbours[a.first];
    for(std::size_t c = 0; c < nf; ++c)
      if(is_root[c] && neighbours[c] < 4)
        return false;
    std::vector<std::size_t> around;
    for(std::size_t v = 0; v + 1 < vertex_offsets.size(); ++v)
    {
      around.clear();
      for(std::size_t i = vertex_offsets[v]; i < vertex_offsets[v + 1]; ++i)
      {
        const std::size_t f = vertex_faces[i];
        if(std::find(around.begin(), around.end(), chart[f]) == around.end())
        {
          for(std::size_t c : around)
            if(are_opposite_labels(labels[c], labels[f]))
              return false;
          around.push_back(chart[f]);
        }
      }
      if(around.size() > 3)
        return false;
    }
    return true;
  }
};

// merges each chart of `charts` (indices in compute_charts(tris, labels)) that has at most
// `max_faces` faces into the neighbour it shares the longest boundary with (or the next ones),
// when the segmentation stays valid (is_valid_polycube_segmentation) and `accept` (when given)
// accepts the result. Such charts come out of
// hill climbing as valid, but their PolyCube face cannot be embedded (its polygon is inverted or
// self-intersecting). Returns the number of charts merged.
inline std::size_t merge_small_charts(const std::vector<Tri>& tris, std::vector<std::size_t>& labels,
                                      const std::vector<std::size_t>& charts, std::size_t max_faces,
                                      std::size_t number_of_vertices,
                                      const Labeling_acceptance& accept = Labeling_acceptance())
{
  const Chart_decomposition cd = compute_charts(tris, labels);
  const Soup_adjacency adjacency(tris, number_of_vertices);
  std::vector<std::vector<std::size_t> > chart_faces(cd.chart_label.size());
  for(std::size_t f = 0; f < tris.size(); ++f)
    chart_faces[cd.face_chart[f]].push_back(f);
  std::vector<std::map<std::size_t, std::size_t> > shared(cd.chart_label.size()); // label -> shared edges
  for(const auto& e : adjacency.edge_pairs)
  {
    const std::size_t a = cd.face_chart[e.first], b = cd.face_chart[e.second];
    if(a != b)
    {
      ++shared[a][cd.chart_label[b]];
      ++shared[b][cd.chart_label[a]];
    }
  }
  std::size_t merged = 0;
  for(std::size_t c : charts)
  {
    if(c >= chart_faces.size() || chart_faces[c].size() > max_faces)
      continue;
    // the labels around, by shared boundary length (edge count), larger first, then by label
    // (counted on the input labeling: merges of neighbours do not change the order)
    std::vector<std::pair<std::size_t, std::size_t> > order; // (-count, label)
    for(const auto& e : shared[c])
      order.emplace_back(std::size_t(0) - e.second, e.first);
    std::sort(order.begin(), order.end());
    const std::size_t own = labels[chart_faces[c].front()];
    for(const auto& o : order)
    {
      for(std::size_t f : chart_faces[c])
        labels[f] = o.second;
      if(adjacency.is_valid_without_loops(labels) && is_valid_polycube_segmentation(tris, labels, number_of_vertices) &&
         (!accept || accept(labels)))
      {
        ++merged;
        break;
      }
      for(std::size_t f : chart_faces[c])
        labels[f] = own;
    }
  }
  return merged;
}

} // namespace internal
} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_INTERNAL_DEFORMATION_CORNER_REPAIR_H
