// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team

#ifndef CGAL_POLYCUBE_CHART_VALIDITY_H
#define CGAL_POLYCUBE_CHART_VALIDITY_H

#include <CGAL/Polycube/Segmentation.h>
#include <CGAL/Polycube/turning_points.h>

#include <cstddef>
#include <vector>

namespace CGAL {
namespace Polycube {

/*!
 * \ingroup PkgPolycubeRef
 * computes, for every chart of `seg`, whether it satisfies the validity rules locally: at least
 * four neighbouring charts, no face of it sharing an edge or a vertex with a face of the opposite
 * label, no corner-free loop among its boundaries, valence 3 at every corner of its boundaries and,
 * when `mono` is not null, every boundary monotone.
 *
 * \param seg an up-to-date segmentation
 * \param mono the turning points of `seg`, or `nullptr` to ignore monotonicity
 * \param valid receives one flag per chart (1: valid)
 * \returns the number of charts that are not valid
 */
template <class TriangleMesh, class VertexPointMap>
std::size_t compute_chart_validity(const Segmentation<TriangleMesh, VertexPointMap>& seg,
                                   const Monotonicity_analysis* mono, std::vector<char>& valid)
{
  const std::size_t nc = seg.number_of_charts();
  valid.assign(nc, 1);
  for(std::size_t v : seg.opposite_label_vertices())
    for(std::size_t h : seg.incoming_halfedges(v))
      valid[seg.face_chart(seg.halfedge_face(h))] = 0;
  for(std::size_t c = 0; c < nc; ++c)
  {
    if(seg.chart_has_few_neighbors(c))
      valid[c] = 0;
    for(std::size_t b : seg.chart_boundaries(c))
    {
      if(seg.boundary_is_loop(b) || seg.boundary_has_opposite_labels(b) ||
         seg.vertex_valence(seg.boundary_source_corner(b)) != 3 || seg.vertex_valence(seg.boundary_target_corner(b)) != 3 ||
         (mono != nullptr && !mono->boundaries[b].is_monotone))
      {
        valid[c] = 0;
        break;
      }
    }
  }
  std::size_t invalid = 0;
  for(char v : valid)
    invalid += v ? 0 : 1;
  return invalid;
}

} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_CHART_VALIDITY_H
