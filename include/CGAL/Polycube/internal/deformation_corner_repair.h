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

#include <cstddef>
#include <cstdint>
#include <set>
#include <unordered_map>
#include <utility>
#include <vector>

namespace CGAL {
namespace Polycube {
namespace internal {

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
                                         const std::vector<std::size_t>& faces, std::size_t number_of_vertices)
{
  std::unordered_map<std::uint64_t, std::size_t> edge_face; // directed edge -> face
  std::vector<std::vector<std::size_t> > vertex_faces(number_of_vertices);
  for(std::size_t f = 0; f < tris.size(); ++f)
    for(int k = 0; k < 3; ++k)
    {
      edge_face.emplace((std::uint64_t(tris[f][k]) << 32) | std::uint64_t(tris[f][(k + 1) % 3]), f);
      vertex_faces[tris[f][k]].push_back(f);
    }
  auto across = [&](std::size_t a, std::size_t b) { // the face holding b -> a
    const auto it = edge_face.find((std::uint64_t(b) << 32) | std::uint64_t(a));
    return it == edge_face.end() ? std::size_t(-1) : it->second;
  };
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
  std::size_t changed = 0;
  for(std::size_t f : lonely)
  {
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
      if(chart_graph_size(tris, labels) == graph && collapsing_triangles(tris, labels, number_of_vertices).size() <= collapsing)
      {
        ++changed;
        break;
      }
      labels[f] = A;
    }
  }
  return changed;
}

} // namespace internal
} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_INTERNAL_DEFORMATION_CORNER_REPAIR_H
