// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// Distortion of the surface map input -> PolyCube (ARCHITECTURE.md §5): angle and area distortion
// (Tarini et al. 2004), L2 stretch (Sander et al. 2001) and stretch efficiency on the inverse map
// PolyCube -> input, flipped triangles.

#ifndef CGAL_POLYCUBE_SURFACE_METRICS_H
#define CGAL_POLYCUBE_SURFACE_METRICS_H

#include <CGAL/Polycube/label.h>

#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace CGAL {
namespace Polycube {

/*!
 * \ingroup PkgPolycubeRef
 * The distortion of a surface map input → PolyCube with the same faces, as defined in
 * ARCHITECTURE.md §5. Per triangle `T` of area `A(T)` on the input, `J_T` is the 2×2 Jacobian of
 * the linear map of `T` onto its image, in orthonormal frames of the two triangles, with singular
 * values σ1 ≥ σ2, after the PolyCube is scaled uniformly to the total area of the input.
 * Flipped triangles (det J ≤ 0) are counted in `flipped_triangles` and left out of the four means.
 * Triangles that are not flipped but whose image is nearly degenerate (det J = σ1σ2 below 1e-8:
 * their area shrinks more than 10^8 times) are counted in `nearly_degenerate_triangles`; they stay
 * in the means, which they dominate.
 */
struct Surface_map_metrics
{
  double angle_distortion = 1;    ///< Σ A(T)·½(σ1/σ2 + σ2/σ1) / Σ A(T); optimum 1 (Tarini 2004)
  double area_distortion = 1;     ///< Σ A(T)·½(σ1σ2 + 1/(σ1σ2)) / Σ A(T); optimum 1 (Tarini 2004)
  double l2_stretch = 1;          ///< L2 stretch of the map PolyCube → input (Sander 2001, normalized; ≥ 1, optimum 1)
  double stretch_efficiency = 1;  ///< 1 / l2_stretch², in (0, 1], optimum 1 (the paper's Table 1)
  std::size_t flipped_triangles = 0; ///< triangles with det J ≤ 0 (degenerate images included)
  std::size_t degenerate_input_triangles = 0; ///< zero-area input triangles, left out
  std::size_t nearly_degenerate_triangles = 0; ///< triangles not flipped with det J < 1e-8 (kept in the means)
  double input_area = 0;          ///< total area of the input
  double polycube_area = 0;       ///< total area of the PolyCube (before scaling)
};

/// \cond SKIP_IN_MANUAL
namespace internal {

typedef std::array<double, 3> Metric_vec;

// orthonormal 2D coordinates of triangle (a, b, c) in its own plane: a -> (0,0), b -> (|ab|, 0)
inline bool local_frame_coordinates(const Metric_vec& a, const Metric_vec& b, const Metric_vec& c,
                                    double& bx, double& cx, double& cy)
{
  const Metric_vec e1{{b[0] - a[0], b[1] - a[1], b[2] - a[2]}}, e2{{c[0] - a[0], c[1] - a[1], c[2] - a[2]}};
  const double l1 = std::sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
  if(!(l1 > 0.))
    return false;
  const Metric_vec n{{e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]}};
  const double ln = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  bx = l1;
  cx = (e1[0] * e2[0] + e1[1] * e2[1] + e1[2] * e2[2]) / l1;
  cy = ln / l1; // >= 0 in the triangle's own frame
  return ln > 0.;
}

struct Triangle_jacobian
{
  double frob2_half; // (σ1² + σ2²) / 2
  double det;        // σ1 σ2 (>= 0 here; the sign of the map is decided separately)
  double input_area, image_area;
  bool valid_input, valid_image;
};

inline Triangle_jacobian triangle_jacobian(const Metric_vec& p0, const Metric_vec& p1, const Metric_vec& p2,
                                           const Metric_vec& q0, const Metric_vec& q1, const Metric_vec& q2)
{
  Triangle_jacobian r{0., 0., 0., 0., false, false};
  double pbx = 0, pcx = 0, pcy = 0, qbx = 0, qcx = 0, qcy = 0;
  r.valid_input = local_frame_coordinates(p0, p1, p2, pbx, pcx, pcy);
  r.valid_image = local_frame_coordinates(q0, q1, q2, qbx, qcx, qcy);
  r.input_area = r.valid_input ? 0.5 * pbx * pcy : 0.;
  r.image_area = r.valid_image ? 0.5 * qbx * qcy : 0.;
  if(!r.valid_input || !r.valid_image)
    return r;
  // J = Q P^{-1}, P = [[pbx, pcx], [0, pcy]], Q = [[qbx, qcx], [0, qcy]]
  const double j00 = qbx / pbx, j01 = (qcx - j00 * pcx) / pcy, j10 = 0., j11 = qcy / pcy;
  r.frob2_half = 0.5 * (j00 * j00 + j01 * j01 + j10 * j10 + j11 * j11);
  r.det = j00 * j11 - j01 * j10;
  return r;
}

template <class TriangleMesh, class Orientation_test>
Surface_map_metrics surface_map_metrics_impl(const TriangleMesh& input, const std::vector<std::array<double, 3> >& q,
                                             const Orientation_test& is_flipped)
{
  typedef typename boost::graph_traits<TriangleMesh>::vertex_descriptor vertex_descriptor;
  typedef typename boost::graph_traits<TriangleMesh>::face_descriptor face_descriptor;
  auto vpm = get_const_property_map(vertex_point, input);
  auto vim = CGAL::get_initialized_vertex_index_map(input, CGAL::parameters::default_values());
  auto fim = CGAL::get_initialized_face_index_map(input, CGAL::parameters::default_values());
  if(q.size() < num_vertices(input))
    throw std::invalid_argument("compute_surface_map_metrics: " + std::to_string(q.size()) +
                                " PolyCube positions for " + std::to_string(num_vertices(input)) + " vertices");
  struct Face_data
  {
    Triangle_jacobian j;
    bool flipped;
  };
  std::vector<Face_data> data;
  data.reserve(num_faces(input));
  Surface_map_metrics m;
  for(face_descriptor f : faces(input))
  {
    std::array<std::size_t, 3> idx{{0, 0, 0}};
    std::array<Metric_vec, 3> p;
    std::size_t k = 0;
    for(vertex_descriptor v : vertices_around_face(halfedge(f, input), input))
    {
      if(k == 3)
        throw std::invalid_argument("compute_surface_map_metrics: the input is not a triangle mesh");
      const auto& pt = get(vpm, v);
      p[k] = {{CGAL::to_double(pt.x()), CGAL::to_double(pt.y()), CGAL::to_double(pt.z())}};
      idx[k++] = get(vim, v);
    }
    if(k != 3)
      throw std::invalid_argument("compute_surface_map_metrics: the input is not a triangle mesh");
    Face_data d;
    d.j = triangle_jacobian(p[0], p[1], p[2], q[idx[0]], q[idx[1]], q[idx[2]]);
    d.flipped = d.j.valid_input && (!d.j.valid_image || is_flipped(std::size_t(get(fim, f)), p, q[idx[0]], q[idx[1]], q[idx[2]]));
    m.input_area += d.j.input_area;
    m.polycube_area += d.j.image_area;
    if(!d.j.valid_input)
      ++m.degenerate_input_triangles;
    if(d.flipped)
      ++m.flipped_triangles;
    data.push_back(d);
  }
  if(!(m.input_area > 0.) || !(m.polycube_area > 0.))
    throw std::invalid_argument("compute_surface_map_metrics: zero total area");
  const double s2 = m.input_area / m.polycube_area; // squared uniform scale of the PolyCube
  double w = 0., ang = 0., area = 0., l2 = 0.;
  for(const Face_data& d : data)
  {
    if(!d.j.valid_input || d.flipped)
      continue;
    const double A = d.j.input_area, det = d.j.det * s2, f2 = d.j.frob2_half * s2;
    if(det < 1e-8)
      ++m.nearly_degenerate_triangles;
    ang += A * f2 / det;                  // ½(σ1/σ2 + σ2/σ1) = ½(σ1² + σ2²)/(σ1σ2)
    area += A * 0.5 * (det + 1. / det);   // ½(σ1σ2 + 1/(σ1σ2))
    l2 += A * f2 / (det * det);           // ½(1/σ1² + 1/σ2²) = ½(σ1² + σ2²)/(σ1σ2)²
    w += A;
  }
  if(w > 0.)
  {
    m.angle_distortion = ang / w;
    m.area_distortion = area / w;
    // with the PolyCube scaled to the input's area, sqrt(A_polycube / A_input) = 1
    m.l2_stretch = std::sqrt(l2 / w);
    m.stretch_efficiency = 1. / (m.l2_stretch * m.l2_stretch);
  }
  else
  {
    const double inf = std::numeric_limits<double>::infinity();
    m.angle_distortion = m.area_distortion = m.l2_stretch = inf;
    m.stretch_efficiency = 0.;
  }
  return m;
}

} // namespace internal
/// \endcond

/*!
 * \ingroup PkgPolycubeRef
 * computes the distortion of the map taking each vertex of `input` to its PolyCube position,
 * triangle by triangle (ARCHITECTURE.md §5). A triangle counts as flipped when its image is
 * degenerate or its image normal makes an angle of more than 90° with the input normal (without
 * labels this is the orientation reference; prefer the overload with labels for PolyCubes).
 *
 * \tparam TriangleMesh a model of `FaceListGraph` with an internal vertex point map
 * \param input the input surface (triangles only)
 * \param polycube_vertex_positions one position per vertex, indexed by vertex index (extra entries, e.g. interior points, are ignored)
 * \throws std::invalid_argument when the sizes do not match or an area is zero
 */
template <class TriangleMesh>
Surface_map_metrics compute_surface_map_metrics(const TriangleMesh& input,
                                                const std::vector<std::array<double, 3> >& polycube_vertex_positions)
{
  return internal::surface_map_metrics_impl(
    input, polycube_vertex_positions,
    [](std::size_t, const std::array<internal::Metric_vec, 3>& p, const internal::Metric_vec& q0,
       const internal::Metric_vec& q1, const internal::Metric_vec& q2) {
      typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
      // sign of n_q . n_p: orientation of the image against the point a - n_p (a rounded construction)
      const K::Vector_3 np = CGAL::cross_product(K::Vector_3(p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]),
                                                 K::Vector_3(p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]));
      const K::Point_3 a(q0[0], q0[1], q0[2]), b(q1[0], q1[1], q1[2]), c(q2[0], q2[1], q2[2]);
      return CGAL::orientation(a, b, c, a - np) != CGAL::NEGATIVE;
    });
}

/*!
 * \ingroup PkgPolycubeRef
 * computes the distortion of the map taking each vertex of `input` to its PolyCube position, a
 * triangle counting as flipped when its PolyCube normal does not point along its label direction
 * (exact 2D orientation of its projection along the label axis): det J ≤ 0 with J measured in
 * frames oriented by the label.
 *
 * \tparam TriangleMesh a model of `FaceListGraph` with an internal vertex point map
 * \param input the input surface (triangles only)
 * \param polycube_vertex_positions one position per vertex, indexed by vertex index
 * \param labels one label (0..5) per face, indexed by face index
 * \throws std::invalid_argument when the sizes do not match or an area is zero
 */
template <class TriangleMesh>
Surface_map_metrics compute_surface_map_metrics(const TriangleMesh& input,
                                                const std::vector<std::array<double, 3> >& polycube_vertex_positions,
                                                const std::vector<std::size_t>& labels)
{
  if(labels.size() != num_faces(input))
    throw std::invalid_argument("compute_surface_map_metrics: one label per face expected");
  return internal::surface_map_metrics_impl(
    input, polycube_vertex_positions,
    [&labels](std::size_t f, const std::array<internal::Metric_vec, 3>&, const internal::Metric_vec& q0,
              const internal::Metric_vec& q1, const internal::Metric_vec& q2) {
      typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
      const std::size_t l = labels[f];
      const int a = int(label_axis(l)), i = (a + 1) % 3, j = (a + 2) % 3;
      const CGAL::Orientation o = CGAL::orientation(K::Point_2(q0[i], q0[j]), K::Point_2(q1[i], q1[j]), K::Point_2(q2[i], q2[j]));
      return int(o) * label_sign(l) <= 0;
    });
}

} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_SURFACE_METRICS_H
