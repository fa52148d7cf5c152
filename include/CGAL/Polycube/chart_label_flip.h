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
#include <utility>
#include <vector>

namespace CGAL {
namespace Polycube {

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
    if(!valid_monotone(l))
      continue;
    const std::size_t s = internal::unrealizable_labeling(tris, points, l, nullptr, true).score();
    if(s > score)
      continue;
    score = s;
    current = std::move(l);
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

} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_CHART_LABEL_FLIP_H
