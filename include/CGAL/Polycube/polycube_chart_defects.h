// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// Why an exact PolyCube is not clean, chart by chart: for each chart of its labeling that has a
// handle, a PolyCube face that is not a valid polygon, or inverted triangles, what is wrong with it.
// This reads a `Polycube_result`; it changes nothing.

#ifndef CGAL_POLYCUBE_POLYCUBE_CHART_DEFECTS_H
#define CGAL_POLYCUBE_POLYCUBE_CHART_DEFECTS_H

#include <CGAL/Polycube/exact_polycube.h>
#include <CGAL/Polycube/polycube_deformation.h>
#include <CGAL/Polycube/internal/chart_handles.h>
#include <CGAL/Polycube/internal/deformation_hard_planarity.h>
#include <CGAL/Polycube/internal/polycube_chart_polygons.h>

#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

namespace CGAL {
namespace Polycube {

/*!
 * \ingroup PkgPolycubeRef
 * One chart of an exact PolyCube that keeps it from being clean, and why (see
 * `polycube_chart_defects()`).
 */
struct Polycube_chart_defect
{
  std::size_t face = 0;               ///< the smallest index of a face of the chart (e.g. to find it in polycut's segmentation.ply)
  std::size_t label = 0;              ///< its label
  std::size_t faces = 0;              ///< its number of faces
  std::size_t loops = 0;              ///< its boundary loops (1: a disk; 0: a whole closed component)
  std::size_t corners = 0;            ///< the corners on its loops
  std::size_t genus = 0;              ///< its genus as a surface with boundary: > 0 means a handle, which no plane embeds
  /// its PolyCube face, the polygons of its loops through their corners: `"valid"`, `"no_boundary"`,
  /// `"too_few_corners"` (a loop with fewer than four), `"wrong_orientation"` (the outer loop not
  /// counterclockwise around the label, or a hole not clockwise), `"zero_length_side"`, `"sides_cross"` or
  /// `"hole_outside"` (a hole not inside the outer loop, or inside another hole)
  std::string polygon;
  std::size_t inverted_triangles = 0; ///< its triangles whose PolyCube normal does not point along the label
};

/*!
 * \ingroup PkgPolycubeRef
 * lists the charts of `result.labels` that keep the exact PolyCube `result` of `tm` from being
 * clean: those with a handle, those whose PolyCube face (through the corners at their positions in
 * `result.polycube_points`) is not a valid polygon, and those with inverted triangles, in the order
 * of their smallest face index. Inverted tetrahedra are not attributed to charts; a result with
 * inverted tetrahedra and an empty list has every chart valid (see
 * `Polycube_result::surface_self_intersects`).
 *
 * \tparam TriangleMesh a model of `FaceListGraph`, the mesh given to `compute_exact_polycube()`
 * \tparam NamedParameters a sequence of named parameters
 *
 * \param tm the input mesh
 * \param result its exact PolyCube
 * \param np optional named parameters among:
 * \cgalNamedParamsBegin
 *   \cgalParamNBegin{vertex_point_map}
 *     \cgalParamDescription{a property map associating points to the vertices of `tm`, as given to `compute_exact_polycube()`}
 *     \cgalParamDefault{`boost::get(CGAL::vertex_point, tm)`}
 *   \cgalParamNEnd
 * \cgalNamedParamsEnd
 *
 * \pre `result.labels` has one label per face of `tm` and `result.polycube_points` a point per vertex
 */
template <class TriangleMesh, class NamedParameters = parameters::Default_named_parameters>
std::vector<Polycube_chart_defect> polycube_chart_defects(const TriangleMesh& tm, const Polycube_result& result,
                                                          const NamedParameters& np = parameters::default_values())
{
  std::vector<internal::Vec3> points;
  std::vector<internal::Tri> tris;
  internal::extract_surface(tm, points, tris, np);
  CGAL_precondition(result.labels.size() == tris.size());
  CGAL_precondition(result.polycube_points.size() >= points.size());
  const internal::Triangle_adjacency adjacency(tris);
  const internal::Chart_decomposition cd = internal::compute_charts(tris, result.labels, &adjacency);
  const internal::Chart_loops cl = internal::chart_loops(cd, tris, points.size(), &adjacency);
  const std::size_t n = cd.chart_label.size();
  std::vector<Polycube_chart_defect> d(n);
  std::vector<char> listed(n, 0);
  for(std::size_t f = tris.size(); f-- > 0;)
  {
    Polycube_chart_defect& c = d[cd.face_chart[f]];
    c.face = f;
    ++c.faces;
    if(internal::is_flipped_triangle(tris[f], result.labels[f], result.polycube_points))
    {
      ++c.inverted_triangles;
      listed[cd.face_chart[f]] = 1;
    }
  }
  for(const internal::Chart_handle& h : internal::chart_handles(tris, cd, points, adjacency))
  {
    d[h.chart].genus = h.genus;
    listed[h.chart] = 1;
  }
  const double tol = 1e-9 * result.bbox_diagonal;
  for(std::size_t c = 0; c < n; ++c)
  {
    d[c].label = cd.chart_label[c];
    d[c].loops = cl.loops[c].size();
    for(const internal::Chart_loop& loop : cl.loops[c])
      d[c].corners += loop.corners.size();
    const internal::Chart_polygon_status s = internal::chart_polygon_status(cl, cd, c, result.polycube_points, tol);
    d[c].polygon = internal::chart_polygon_status_name(s);
    if(s != internal::Chart_polygon_status::VALID)
      listed[c] = 1;
  }
  std::vector<Polycube_chart_defect> out;
  for(std::size_t c = 0; c < n; ++c)
    if(listed[c])
      out.push_back(d[c]);
  std::sort(out.begin(), out.end(), [](const Polycube_chart_defect& a, const Polycube_chart_defect& b) { return a.face < b.face; });
  return out;
}

} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_POLYCUBE_CHART_DEFECTS_H
