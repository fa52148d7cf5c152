// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// Charts whose label points away from their normal, flipped to the opposite label of their axis:
// typically charts near the PolyCube faces that are not valid polygons. A chart labeled -Y whose
// faces look along +Y (a piece of a thin feature that the chart splits and the search left behind)
// has to be turned over by the deformation; a -X wall whose faces look along +Z sits between its
// neighbours as a +X wall would, and which of the two its PolyCube face can realize is decided by
// the loops around it, not by its faces' normals.
//
// Pieces of charts whose faces look against their label, relabeled with a wall of another axis
// between them and the rest of their chart: a chart that wraps around the rim of a hole, or
// around a thin wall, ends with faces looking against its label, which its PolyCube face has to
// fold back onto its plane (the hole then collapses onto a line).

#ifndef CGAL_POLYCUBE_CHART_LABEL_FLIP_H
#define CGAL_POLYCUBE_CHART_LABEL_FLIP_H

#include <CGAL/Polycube/label.h>
#include <CGAL/Polycube/Segmentation.h>
#include <CGAL/Polycube/turning_points.h>
#include <CGAL/Polycube/internal/chart_split.h>
#include <CGAL/Polycube/internal/deformation_tet_mesh.h>
#include <CGAL/Polycube/internal/polycube_plane_order.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

namespace CGAL {
namespace Polycube {
namespace internal {

// makes `l` the `current` labeling when it is not less realizable (its score, as
// unrealizable_labeling() with the overlapping sides measures it, not above `score`, then updated)
inline bool keep_if_not_less_realizable(const std::vector<Tri>& tris, const std::vector<Vec3>& points,
                                        std::vector<std::size_t>& l, std::vector<std::size_t>& current,
                                        std::size_t& score)
{
  const std::size_t s = unrealizable_labeling(tris, points, l, nullptr, true).score();
  if(s > score)
    return false;
  score = s;
  current = std::move(l);
  return true;
}

} // namespace internal

/*!
 * \ingroup PkgPolycubeRef
 * The result of `flip_misaligned_charts()`.
 */
struct Chart_flip_result
{
  bool found = false;                     ///< at least one chart was flipped
  std::vector<std::size_t> labels;        ///< the labeling with the flipped charts (empty if not `found`)
  std::size_t misaligned_charts = 0;      ///< the charts considered whose normal is misaligned with their label
  std::vector<std::size_t> flipped_faces; ///< for each chart flipped, its smallest face index
  std::vector<double> alignments;         ///< for each chart flipped, its alignment before the flip (see `flip_misaligned_charts()`)
  std::size_t unrealizable_score = 0;     ///< the realizability score of `labels` (as `Level_split_result::unrealizable_score`)
};

/*!
 * \ingroup PkgPolycubeRef
 * flips the label of the misaligned charts of `labels` near the faces `chart_faces` to the
 * opposite label of the same axis, where that keeps the labeling valid, all-monotone and not less
 * realizable.
 *
 * The charts considered are those containing a face of `chart_faces` and the charts sharing an
 * edge with them. The alignment of a chart is the dot product of its label's direction with the
 * area-weighted mean of its faces' unit normals on `tm`, divided by that mean's length (1: every
 * face looks along the label; 0: the faces look across it; -1: against it). The charts whose
 * alignment is below `max_alignment` are taken one after the other, the least aligned first; each
 * is flipped when the result has no opposite labels on faces sharing an edge or a vertex, no other
 * rule of `Segmentation_validity` violated, every boundary monotone, and a realizability score
 * (`internal::unrealizable_labeling()` with the overlapping sides) not above the current one.
 *
 * A flip changes neither the chart graph nor the axis of any boundary (no chart with the label or
 * its opposite shares an edge with the chart), so corners and turning points stay where they are:
 * what it changes is which side of each neighbour's plane the chart lies on, and thus the order of
 * the planes and the orientation of the loops (§4 of the paper). This is not in the paper; the
 * caller judges the result, e.g. by its exact PolyCube.
 *
 * \tparam TriangleMesh a model of `FaceListGraph`
 * \tparam NamedParameters a sequence of named parameters, those of `compute_turning_points()`
 * \pre `labels.size() == num_faces(tm)`, every face of `chart_faces` a face index of `tm`,
 *      `-1 <= max_alignment <= 1`
 */
template <typename TriangleMesh, typename NamedParameters = parameters::Default_named_parameters>
Chart_flip_result flip_misaligned_charts(const TriangleMesh& tm, const std::vector<std::size_t>& labels,
                                         const std::vector<std::size_t>& chart_faces,
                                         const NamedParameters& np = parameters::default_values(),
                                         double max_alignment = 0.3)
{
  CGAL_precondition(labels.size() == num_faces(tm));
  CGAL_precondition(-1. <= max_alignment && max_alignment <= 1.);
  Chart_flip_result result;
  Segmentation<TriangleMesh> seg(tm);
  const std::vector<internal::Tri> tris = internal::segmentation_triangles(seg);
  const std::vector<internal::Vec3> points = internal::segmentation_points(seg);
  const internal::Chart_decomposition cd = internal::compute_charts(tris, labels);
  const std::size_t nc = cd.chart_label.size();

  // the charts near `chart_faces`, their smallest face and their area-weighted mean normal
  std::vector<char> near(nc, 0);
  for(std::size_t f : chart_faces)
  {
    CGAL_precondition(f < tris.size());
    const std::size_t c = cd.face_chart[f];
    near[c] = 1;
    for(std::size_t n : cd.chart_neighbors[c])
      near[n] = 1;
  }
  std::vector<std::size_t> first_face(nc, tris.size());
  std::vector<internal::Vec3> normal_sum(nc, internal::Vec3{{0., 0., 0.}});
  for(std::size_t f = 0; f < tris.size(); ++f)
  {
    const std::size_t c = cd.face_chart[f];
    first_face[c] = std::min(first_face[c], f);
    const internal::Vec3 n = internal::cross3(internal::sub3(points[tris[f][1]], points[tris[f][0]]),
                                              internal::sub3(points[tris[f][2]], points[tris[f][0]]));
    for(std::size_t d = 0; d < 3; ++d)
      normal_sum[c][d] += n[d]; // twice the area times the unit normal
  }
  std::vector<std::pair<double, std::size_t> > misaligned; // (alignment, chart)
  for(std::size_t c = 0; c < nc; ++c)
  {
    const double l = internal::norm3(normal_sum[c]);
    if(!near[c] || l <= 0.)
      continue;
    const std::size_t d = cd.chart_label[c];
    const double alignment = normal_sum[c][label_axis(d)] * label_sign(d) / l;
    if(alignment < max_alignment)
      misaligned.emplace_back(alignment, c);
  }
  std::sort(misaligned.begin(), misaligned.end());
  result.misaligned_charts = misaligned.size();
  if(misaligned.empty())
    return result;

  const auto valid_monotone = [&](const std::vector<std::size_t>& l) {
    seg.update(l);
    if(!seg.validity().valid)
      return false;
    Monotonicity_analysis mono;
    compute_turning_points(seg, mono, np);
    return mono.turning_points.empty();
  };
  std::vector<std::size_t> current = labels;
  std::size_t score = internal::unrealizable_labeling(tris, points, current, nullptr, true).score();
  for(const std::pair<double, std::size_t>& m : misaligned)
  {
    const std::size_t c = m.second;
    std::vector<std::size_t> l = current;
    const std::size_t flipped = opposite_label(cd.chart_label[c]);
    for(std::size_t f = 0; f < tris.size(); ++f)
      if(cd.face_chart[f] == c)
        l[f] = flipped;
    if(!valid_monotone(l) || !internal::keep_if_not_less_realizable(tris, points, l, current, score))
      continue;
    result.flipped_faces.push_back(first_face[c]);
    result.alignments.push_back(m.first);
  }
  if(!result.flipped_faces.empty())
  {
    result.found = true;
    result.labels = std::move(current);
    result.unrealizable_score = score;
  }
  return result;
}

/*!
 * \ingroup PkgPolycubeRef
 * The result of `relabel_misaligned_pieces()`.
 */
struct Piece_relabel_result
{
  bool found = false;                      ///< at least one piece was relabeled
  std::vector<std::size_t> labels;         ///< the labeling with the relabeled pieces (empty if not `found`)
  std::size_t misaligned_pieces = 0;       ///< the pieces found (see `relabel_misaligned_pieces()`)
  std::vector<std::size_t> relabeled_faces; ///< for each piece relabeled, its smallest face index
  std::vector<std::size_t> piece_sizes;    ///< for each piece relabeled, its number of faces
  std::vector<std::size_t> wall_sizes;     ///< for each piece relabeled, the faces of its wall (0: no wall was needed)
  std::vector<std::size_t> piece_labels;   ///< for each piece relabeled, its new label
  std::vector<double> alignments;          ///< for each piece relabeled, its alignment before (as for a chart in `flip_misaligned_charts()`)
  std::size_t turning_points = 0;          ///< the turning points of `labels` (`compute_turning_points()`)
  std::size_t unrealizable_score = 0;      ///< the realizability score of `labels` (as `Chart_flip_result::unrealizable_score`)
};

/*!
 * \ingroup PkgPolycubeRef
 * relabels the pieces of the charts of `labels` near the faces `chart_faces` whose faces look
 * against their chart's label, where that keeps the labeling valid and not less realizable.
 *
 * The charts considered are those of `flip_misaligned_charts()`: the charts containing a face of
 * `chart_faces` and the charts sharing an edge with them. A *piece* is a set of at least
 * `min_piece_faces` faces of one chart, connected through edges, each with the dot product of its
 * unit normal on `tm` and its label's direction below `max_alignment`, and not the whole chart
 * (that is a chart flip). Its alignment is that of its area-weighted mean normal. The pieces are
 * taken one after the other, the least aligned first. A piece gets the label closest to its mean
 * normal; when that is the opposite label of its chart, the faces of the chart sharing a vertex with
 * the piece become a wall between them, each face getting the label closest to its normal among the
 * four of the other two axes. The result is kept when it has no opposite labels on faces sharing
 * an edge or a vertex, no other rule of `Segmentation_validity` violated, and a realizability score
 * (`internal::unrealizable_labeling()` with the overlapping sides) not above the current one.
 * Unlike a chart flip, it changes the chart graph and can make boundaries non-monotone (counted in
 * `Piece_relabel_result::turning_points`).
 *
 * This is not in the paper; the caller judges the result, e.g. by its exact PolyCube.
 *
 * \tparam TriangleMesh a model of `FaceListGraph`
 * \tparam NamedParameters a sequence of named parameters, those of `compute_turning_points()`
 * \pre `labels.size() == num_faces(tm)`, every face of `chart_faces` a face index of `tm`,
 *      `-1 <= max_alignment <= 1`, `min_piece_faces >= 1`
 */
template <typename TriangleMesh, typename NamedParameters = parameters::Default_named_parameters>
Piece_relabel_result relabel_misaligned_pieces(const TriangleMesh& tm, const std::vector<std::size_t>& labels,
                                               const std::vector<std::size_t>& chart_faces,
                                               const NamedParameters& np = parameters::default_values(),
                                               double max_alignment = -0.3, std::size_t min_piece_faces = 3)
{
  CGAL_precondition(labels.size() == num_faces(tm));
  CGAL_precondition(-1. <= max_alignment && max_alignment <= 1.);
  CGAL_precondition(min_piece_faces >= 1);
  Piece_relabel_result result;
  Segmentation<TriangleMesh> seg(tm);
  const std::vector<internal::Tri> tris = internal::segmentation_triangles(seg);
  const std::vector<internal::Vec3> points = internal::segmentation_points(seg);
  const internal::Chart_decomposition cd = internal::compute_charts(tris, labels);
  const internal::Triangle_adjacency adjacency(tris);
  const std::size_t nf = tris.size(), nc = cd.chart_label.size();

  std::vector<char> near(nc, 0);
  for(std::size_t f : chart_faces)
  {
    CGAL_precondition(f < nf);
    const std::size_t c = cd.face_chart[f];
    near[c] = 1;
    for(std::size_t n : cd.chart_neighbors[c])
      near[n] = 1;
  }
  // per face: twice its area times its unit normal, and its alignment with its label
  std::vector<internal::Vec3> area_normal(nf);
  std::vector<double> alignment(nf, 1.);
  std::vector<std::size_t> chart_size(nc, 0);
  std::vector<std::vector<std::size_t> > vertex_faces(points.size());
  for(std::size_t f = 0; f < nf; ++f)
  {
    ++chart_size[cd.face_chart[f]];
    for(std::size_t v : tris[f])
      vertex_faces[v].push_back(f);
    area_normal[f] = internal::cross3(internal::sub3(points[tris[f][1]], points[tris[f][0]]),
                                      internal::sub3(points[tris[f][2]], points[tris[f][0]]));
    const double l = internal::norm3(area_normal[f]);
    if(l > 0.)
      alignment[f] = area_normal[f][label_axis(labels[f])] * label_sign(labels[f]) / l;
  }

  // the pieces: the misaligned faces of the charts near `chart_faces`, connected through edges
  // within their chart (the twins of a face are the faces across its edges)
  struct Piece
  {
    double alignment;
    std::vector<std::size_t> faces; // increasing
    internal::Vec3 normal;          // the sum of area_normal
  };
  std::vector<Piece> pieces;
  std::vector<char> seen(nf, 0);
  for(std::size_t f = 0; f < nf; ++f)
  {
    if(seen[f] || !near[cd.face_chart[f]] || alignment[f] >= max_alignment)
      continue;
    Piece p{0., {}, internal::Vec3{{0., 0., 0.}}};
    std::vector<std::size_t> stack(1, f);
    seen[f] = 1;
    while(!stack.empty())
    {
      const std::size_t g = stack.back();
      stack.pop_back();
      p.faces.push_back(g);
      for(int k = 0; k < 3; ++k)
      {
        const std::size_t h = adjacency.twin[g][std::size_t(k)];
        if(h < nf && !seen[h] && cd.face_chart[h] == cd.face_chart[f] && alignment[h] < max_alignment)
        {
          seen[h] = 1;
          stack.push_back(h);
        }
      }
    }
    if(p.faces.size() < min_piece_faces || p.faces.size() == chart_size[cd.face_chart[f]])
      continue;
    std::sort(p.faces.begin(), p.faces.end());
    for(std::size_t g : p.faces)
      for(std::size_t d = 0; d < 3; ++d)
        p.normal[d] += area_normal[g][d];
    const double l = internal::norm3(p.normal);
    if(l <= 0.)
      continue;
    p.alignment = p.normal[label_axis(labels[f])] * label_sign(labels[f]) / l;
    pieces.push_back(std::move(p));
  }
  std::sort(pieces.begin(), pieces.end(), [](const Piece& a, const Piece& b) {
    return a.alignment < b.alignment || (a.alignment == b.alignment && a.faces.front() < b.faces.front());
  });
  result.misaligned_pieces = pieces.size();
  if(pieces.empty())
    return result;

  // the label among `allowed` (a bit per label) closest to the direction `n`
  const auto closest_label = [](const internal::Vec3& n, unsigned int allowed) {
    std::size_t best = NUMBER_OF_LABELS;
    double best_dot = -std::numeric_limits<double>::infinity();
    for(std::size_t l = 0; l < NUMBER_OF_LABELS; ++l)
    {
      const double dot = n[label_axis(l)] * label_sign(l);
      if((allowed >> l) & 1u && dot > best_dot)
      {
        best = l;
        best_dot = dot;
      }
    }
    return best;
  };
  std::vector<std::size_t> current = labels;
  std::size_t score = internal::unrealizable_labeling(tris, points, current, nullptr, true).score();
  for(const Piece& p : pieces)
  {
    const std::size_t chart_label = labels[p.faces.front()];
    const std::size_t c = cd.face_chart[p.faces.front()];
    if(current[p.faces.front()] != chart_label) // relabeled as part of a wall
      continue;
    std::vector<std::size_t> l = current;
    const std::size_t piece_label = closest_label(p.normal, (1u << NUMBER_OF_LABELS) - 1u);
    for(std::size_t g : p.faces)
      l[g] = piece_label;
    std::size_t wall = 0;
    if(piece_label == opposite_label(chart_label))
    {
      const unsigned int other_axes = ((1u << NUMBER_OF_LABELS) - 1u) & ~(3u << (2 * label_axis(chart_label)));
      for(std::size_t g : p.faces)
        for(std::size_t v : tris[g])
          for(std::size_t h : vertex_faces[v])
            if(cd.face_chart[h] == c && l[h] == chart_label)
            {
              l[h] = closest_label(area_normal[h], other_axes);
              ++wall;
            }
    }
    seg.update(l);
    if(!seg.validity().valid || !internal::keep_if_not_less_realizable(tris, points, l, current, score))
      continue;
    result.relabeled_faces.push_back(p.faces.front());
    result.piece_sizes.push_back(p.faces.size());
    result.wall_sizes.push_back(wall);
    result.piece_labels.push_back(piece_label);
    result.alignments.push_back(p.alignment);
  }
  if(!result.relabeled_faces.empty())
  {
    seg.update(current);
    Monotonicity_analysis mono;
    compute_turning_points(seg, mono, np);
    result.found = true;
    result.turning_points = mono.turning_points.size();
    result.labels = std::move(current);
    result.unrealizable_score = score;
  }
  return result;
}

} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_CHART_LABEL_FLIP_H
