// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// A last local relabeling of the exact PolyCube around inverted surface triangles, after the greedy
// moves and the corner repair (deformation_local_moves.h).
//
// Near a chart corner, the triangles of a chart around the first vertex of one of its sides can be
// unable to lie on their side of that side: e.g. the chart on the other side of it has too few
// triangles at the corner to span its (270 degree) corner sector, one of them held thin by a vertex
// on another side. Then the side vertex next to the corner stays folded back past the corner, and a
// triangle of one of the two charts is inverted, whatever the vertex positions. Moving the side
// across that vertex repairs it: the faces of one chart around the vertex take the label of the
// chart across the side, and the vertex becomes a vertex of the other chart's interior (or the
// side moves across a single triangle).
//
// For each inverted triangle f of a chart whose PolyCube face is a valid polygon (the others need
// other planes, not a local change) and each of its vertices v on a chart boundary, the candidates are:
// the faces around v of the chart of f relabeled to each other chart at v, and the faces around v
// of each other chart relabeled to the chart of f; last, f alone relabeled to the label across one
// of its edges. A candidate is tried only when the chart graph stays the same, no vertex of the
// relabeled faces touches the opposite label, the number of collapsing triangles does not grow and
// `accept` accepts the labels. The vertices of the relabeled faces are snapped to the planes of
// their new charts and the greedy moves run again within two rings of them; the first candidate
// that lowers the number of inverted tetrahedra and triangles is kept, then the next round starts.

#ifndef CGAL_POLYCUBE_INTERNAL_DEFORMATION_FAN_RELABEL_H
#define CGAL_POLYCUBE_INTERNAL_DEFORMATION_FAN_RELABEL_H

#include <CGAL/Polycube/label.h>
#include <CGAL/Polycube/internal/collapsed_triangles.h>
#include <CGAL/Polycube/internal/deformation_corner_repair.h>
#include <CGAL/Polycube/internal/deformation_hard_planarity.h>
#include <CGAL/Polycube/internal/deformation_local_moves.h>
#include <CGAL/Polycube/internal/deformation_tet_mesh.h>

#include <algorithm>
#include <cstddef>
#include <set>
#include <utility>
#include <vector>

namespace CGAL {
namespace Polycube {
namespace internal {

// one candidate: these faces get this label
struct Fan_relabeling
{
  std::vector<std::size_t> faces;
  std::size_t label = 0;
  bool operator<(const Fan_relabeling& o) const
  {
    return label != o.label ? label < o.label : faces < o.faces;
  }
};

// the candidates around the inverted triangles `flipped` (see above), in that order, each once
inline std::vector<Fan_relabeling> fan_relabelings(const std::vector<Tri>& tris, const std::vector<std::size_t>& labels,
                                                   const std::vector<std::size_t>& flipped, std::size_t number_of_vertices)
{
  const Chart_decomposition cd = compute_charts(tris, labels);
  std::vector<std::vector<std::size_t> > vertex_faces(number_of_vertices);
  for(std::size_t f = 0; f < tris.size(); ++f)
    for(std::size_t v : tris[f])
      vertex_faces[v].push_back(f);
  const Triangle_adjacency adjacency(tris);
  std::vector<Fan_relabeling> out, singles;
  std::set<Fan_relabeling> seen;
  auto add = [&](std::vector<Fan_relabeling>& to, std::vector<std::size_t> faces, std::size_t label) {
    std::sort(faces.begin(), faces.end());
    Fan_relabeling r;
    r.faces = std::move(faces);
    r.label = label;
    if(!r.faces.empty() && seen.insert(r).second)
      to.push_back(std::move(r));
  };
  for(std::size_t f : flipped)
  {
    const std::size_t Y = cd.face_chart[f];
    for(std::size_t v : tris[f])
    {
      std::vector<std::size_t> charts;
      for(std::size_t g : vertex_faces[v])
        if(std::find(charts.begin(), charts.end(), cd.face_chart[g]) == charts.end())
          charts.push_back(cd.face_chart[g]);
      if(charts.size() < 2)
        continue;
      auto fan = [&](std::size_t chart) {
        std::vector<std::size_t> faces;
        for(std::size_t g : vertex_faces[v])
          if(cd.face_chart[g] == chart)
            faces.push_back(g);
        return faces;
      };
      for(std::size_t X : charts)
        if(X != Y)
        {
          add(out, fan(Y), cd.chart_label[X]);
          add(out, fan(X), cd.chart_label[Y]);
        }
    }
    for(std::size_t k = 0; k < 3; ++k)
    {
      const std::size_t g = adjacency.twin[f][k];
      if(g != std::size_t(-1) && labels[g] != labels[f])
        add(singles, std::vector<std::size_t>(1, f), labels[g]);
    }
  }
  out.insert(out.end(), singles.begin(), singles.end());
  return out;
}

// The local fan relabeling described above, at most `max_rounds` rounds (each keeps one candidate)
// and `max_candidates` candidates tried in all. Returns the number of faces relabeled (`labels` and
// `h` change only by the candidates kept).
inline std::size_t relabel_fans_locally(const Tetrahedral_mesh& tets, const std::vector<Tri>& tris,
                                        std::vector<std::size_t>& labels, std::size_t number_of_surface_points,
                                        std::vector<Vec3>& h, const Labeling_acceptance& accept,
                                        unsigned int max_rounds = 8, std::size_t max_candidates = 200)
{
  std::size_t relabeled = 0, tried = 0;
  const double diagonal = bbox_diagonal(h, number_of_surface_points);
  std::size_t inverted = count_inverted_tetrahedra(tets, h) + count_flipped_triangles(tris, labels, h);
  const std::pair<std::size_t, std::size_t> graph = chart_graph_size(tris, labels);
  std::vector<std::vector<std::size_t> > vertex_faces(number_of_surface_points);
  for(std::size_t f = 0; f < tris.size(); ++f)
    for(std::size_t v : tris[f])
      vertex_faces[v].push_back(f);
  std::vector<std::vector<std::size_t> > vertex_tets(h.size());
  for(std::size_t t = 0; t < tets.tetrahedra.size(); ++t)
    for(std::size_t v : tets.tetrahedra[t])
      vertex_tets[v].push_back(t);
  // the greedy moves after a candidate: only within two rings (of tetrahedra) of its faces
  std::vector<char> region(h.size(), 0);
  std::vector<std::size_t> marked;
  auto mark_region = [&](const std::vector<std::size_t>& faces) {
    for(std::size_t v : marked)
      region[v] = 0;
    marked.clear();
    for(std::size_t f : faces)
      for(std::size_t v : tris[f])
        if(!region[v])
        {
          region[v] = 1;
          marked.push_back(v);
        }
    for(int ring = 0; ring < 2; ++ring)
    {
      const std::size_t n = marked.size();
      for(std::size_t i = 0; i < n; ++i)
        for(std::size_t t : vertex_tets[marked[i]])
          for(std::size_t w : tets.tetrahedra[t])
            if(!region[w])
            {
              region[w] = 1;
              marked.push_back(w);
            }
    }
  };
  for(unsigned int round = 0; round < max_rounds && inverted > 0 && tried < max_candidates; ++round)
  {
    // the inverted triangles of charts whose PolyCube face is a valid polygon (in the others no
    // local relabeling can help: their planes cannot realize them)
    const Chart_decomposition cd = compute_charts(tris, labels);
    std::vector<char> invalid(cd.chart_label.size(), 0);
    for(std::size_t c : invalid_chart_polygons(cd, tris, h, number_of_surface_points, 1e-9 * diagonal))
      invalid[c] = 1;
    std::vector<std::size_t> flipped;
    for(std::size_t f = 0; f < tris.size(); ++f)
      if(!invalid[cd.face_chart[f]] && is_flipped_triangle(tris[f], labels[f], h))
        flipped.push_back(f);
    if(flipped.empty())
      break;
    const std::size_t collapsing = collapsing_triangles(tris, labels, number_of_surface_points).size();
    bool kept = false;
    for(const Fan_relabeling& r : fan_relabelings(tris, labels, flipped, number_of_surface_points))
    {
      if(tried >= max_candidates)
        break;
      bool opposite = false;
      for(std::size_t f : r.faces)
        for(std::size_t v : tris[f])
          for(std::size_t g : vertex_faces[v])
            opposite = opposite || (!std::binary_search(r.faces.begin(), r.faces.end(), g) &&
                                    labels[g] == opposite_label(r.label));
      if(opposite)
        continue;
      std::vector<std::size_t> l = labels;
      for(std::size_t f : r.faces)
        l[f] = r.label;
      if(chart_graph_size(tris, l) != graph ||
         collapsing_triangles(tris, l, number_of_surface_points).size() > collapsing || (accept && !accept(l)))
        continue;
      ++tried;
      std::vector<Vec3> g = h;
      if(!snap_to_chart_planes(tris, l, r.faces, number_of_surface_points, g))
        continue;
      mark_region(r.faces);
      greedy_local_untangling(tets, tris, l, number_of_surface_points, g, 10, &region);
      const std::size_t after = count_inverted_tetrahedra(tets, g) + count_flipped_triangles(tris, l, g);
      if(after < inverted)
      {
        inverted = after;
        labels.swap(l);
        h.swap(g);
        relabeled += r.faces.size();
        kept = true;
        break;
      }
    }
    if(!kept)
      break;
  }
  return relabeled;
}

} // namespace internal
} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_INTERNAL_DEFORMATION_FAN_RELABEL_H
