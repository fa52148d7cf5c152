// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// The orientation of the input in which its faces look most along the axes. A PolyCube is made of
// axis-aligned faces, so the labeling (and everything after it) depends on the orientation of the
// input: a wrench whose handle runs at 26 degrees from the X axis gets charts that cut across its
// handle. The paper names it as a limitation (§5, "our outputs depend on the initial orientation
// of the input model and it would be worthwhile to explore computing optimal orientations
// automatically"). This is not in the paper: the misalignment measured is the area-weighted mean
// of the L1 norm of the unit normals (1 when every face is axis-aligned, sqrt(3) at most), the
// measure of axis alignment of the L1 PolyCube methods (Huang et al. 2014).

#ifndef CGAL_POLYCUBE_AXIS_ORIENTATION_H
#define CGAL_POLYCUBE_AXIS_ORIENTATION_H

#include <CGAL/Polycube/parameters.h>

#include <CGAL/assertions.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

namespace CGAL {
namespace Polycube {

/*!
 * \ingroup PkgPolycubeRef
 * A rotation of the input and the axis misalignment of the input's faces before and after it (see
 * `best_axis_orientation()`).
 */
struct Axis_orientation
{
  /// the rotation, row by row: a point `p` goes to `rotation * p` (about the origin)
  std::array<std::array<double, 3>, 3> rotation{{{{1., 0., 0.}}, {{0., 1., 0.}}, {{0., 0., 1.}}}};
  double input_misalignment = 1.; ///< the misalignment of the input's faces (1: every face axis-aligned; at most sqrt(3))
  double misalignment = 1.;       ///< the misalignment of the rotated faces
  double angle = 0.;              ///< the angle of the rotation, in degrees (0 to 62.8)

  /// the relative decrease of the misalignment above its minimum 1: (`input_misalignment` -
  /// `misalignment`) / (`input_misalignment` - 1), 0 when the input is axis-aligned
  double gain() const
  {
    return input_misalignment > 1. ? (input_misalignment - misalignment) / (input_misalignment - 1.) : 0.;
  }
  /// `rotation * p`
  std::array<double, 3> rotate(const std::array<double, 3>& p) const
  {
    std::array<double, 3> q{{0., 0., 0.}};
    for(std::size_t i = 0; i < 3; ++i)
      q[i] = rotation[i][0] * p[0] + rotation[i][1] * p[1] + rotation[i][2] * p[2];
    return q;
  }
  /// the inverse rotation of `p`: `transpose(rotation) * p`
  std::array<double, 3> rotate_back(const std::array<double, 3>& p) const
  {
    std::array<double, 3> q{{0., 0., 0.}};
    for(std::size_t i = 0; i < 3; ++i)
      q[i] = rotation[0][i] * p[0] + rotation[1][i] * p[1] + rotation[2][i] * p[2];
    return q;
  }
};

/// \cond SKIP_IN_MANUAL
namespace internal {

typedef std::array<std::array<double, 3>, 3> Rotation3;

inline Rotation3 multiply(const Rotation3& a, const Rotation3& b)
{
  Rotation3 c{};
  for(std::size_t i = 0; i < 3; ++i)
    for(std::size_t j = 0; j < 3; ++j)
      c[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
  return c;
}

// the rotation of Rodrigues vector r = tan(theta / 2) * axis
inline Rotation3 rodrigues_rotation(const std::array<double, 3>& r)
{
  const double rr = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
  const double s = 1. / (1. + rr);
  Rotation3 m{};
  for(std::size_t i = 0; i < 3; ++i)
    for(std::size_t j = 0; j < 3; ++j)
      m[i][j] = s * ((i == j ? 1. - rr : 0.) + 2. * r[i] * r[j]);
  m[0][1] -= s * 2. * r[2];
  m[1][0] += s * 2. * r[2];
  m[0][2] += s * 2. * r[1];
  m[2][0] -= s * 2. * r[1];
  m[1][2] -= s * 2. * r[0];
  m[2][1] += s * 2. * r[0];
  return m;
}

// the rotation by `angle` radians about axis `axis` (0, 1, 2)
inline Rotation3 axis_rotation(std::size_t axis, double angle)
{
  std::array<double, 3> r{{0., 0., 0.}};
  r[axis] = std::tan(angle / 2.);
  return rodrigues_rotation(r);
}

// sum of |R m|_1 over the area-weighted normals m
inline double l1_misalignment(const std::vector<std::array<double, 3> >& m, const Rotation3& r)
{
  double e = 0.;
  for(const std::array<double, 3>& n : m)
    e += std::abs(r[0][0] * n[0] + r[0][1] * n[1] + r[0][2] * n[2]) +
         std::abs(r[1][0] * n[0] + r[1][1] * n[1] + r[1][2] * n[2]) +
         std::abs(r[2][0] * n[0] + r[2][1] * n[1] + r[2][2] * n[2]);
  return e;
}

// coordinate descent from r: small rotations about each axis, the step halved when none improves
inline std::pair<double, Rotation3> refine_orientation(const std::vector<std::array<double, 3> >& m, Rotation3 r,
                                                       double e, double step, double min_step)
{
  while(step >= min_step)
  {
    bool improved = false;
    for(std::size_t axis = 0; axis < 3; ++axis)
      for(double sign : {1., -1.})
      {
        const Rotation3 t = multiply(axis_rotation(axis, sign * step), r);
        const double et = l1_misalignment(m, t);
        if(et < e)
        {
          e = et;
          r = t;
          improved = true;
        }
      }
    if(!improved)
      step /= 2.;
  }
  return std::make_pair(e, r);
}

// of the 24 rotations P * r (P a rotation permuting the axes and their signs), the one of smallest
// angle (largest trace): all have the same misalignment
inline Rotation3 smallest_equivalent_rotation(const Rotation3& r)
{
  Rotation3 best = r;
  double best_trace = -4.;
  const std::array<std::array<std::size_t, 3>, 6> perms{
    {{{0, 1, 2}}, {{0, 2, 1}}, {{1, 0, 2}}, {{1, 2, 0}}, {{2, 0, 1}}, {{2, 1, 0}}}};
  for(const std::array<std::size_t, 3>& p : perms)
    for(int signs = 0; signs < 8; ++signs)
    {
      Rotation3 q{};
      for(std::size_t i = 0; i < 3; ++i)
      {
        const double s = (signs >> i) & 1 ? -1. : 1.;
        for(std::size_t j = 0; j < 3; ++j)
          q[i][j] = s * r[p[i]][j];
      }
      const double det = q[0][0] * (q[1][1] * q[2][2] - q[1][2] * q[2][1]) -
                         q[0][1] * (q[1][0] * q[2][2] - q[1][2] * q[2][0]) +
                         q[0][2] * (q[1][0] * q[2][1] - q[1][1] * q[2][0]);
      const double trace = q[0][0] + q[1][1] + q[2][2];
      if(det > 0. && trace > best_trace)
      {
        best_trace = trace;
        best = q;
      }
    }
  return best;
}

} // namespace internal
/// \endcond

/*!
 * \ingroup PkgPolycubeRef
 * computes the rotation of `tm` about the origin in which its faces look most along the axes: the
 * rotation `R` that minimizes the misalignment, the area-weighted mean over the faces of
 * `|R n|_1 = |(R n)_x| + |(R n)_y| + |(R n)_z|` for the unit normal `n` of each face (1 when every
 * face is axis-aligned).
 *
 * The misalignment is invariant under the 24 rotations that permute the axes, so the rotations
 * searched are those of a fundamental region: Rodrigues vectors `tan(θ/2)·axis` on a regular grid
 * of 9 × 9 × 9 points over the cube `[-tan(π/8), tan(π/8)]³` (about 6 degrees apart), each of the
 * 4 best of them (and the identity) refined by coordinate descent over rotations about the axes
 * (steps of 3 degrees halved down to 1e-9 radians). Of the 24 equivalent rotations, the one of
 * smallest angle is returned. The search is deterministic; it costs a few thousand evaluations of
 * the misalignment, each one pass over the faces (about 0.25 s for 25,000 faces).
 *
 * This is not in the paper (§5 names the dependence on the input orientation as a limitation); see
 * `Axis_orientation::gain()` to decide whether a rotation is worth applying.
 *
 * \tparam TriangleMesh a model of `FaceListGraph`
 * \tparam NamedParameters a sequence of \ref Polycube_namedparameters "Named Parameters"
 *
 * \cgalNamedParamsBegin
 *   \cgalParamNBegin{vertex_point_map}
 *     \cgalParamDescription{a property map associating points to the vertices of `tm`}
 *     \cgalParamDefault{`boost::get(CGAL::vertex_point, tm)`}
 *   \cgalParamNEnd
 * \cgalNamedParamsEnd
 * \pre `CGAL::is_triangle_mesh(tm)`
 */
template <typename TriangleMesh, typename NamedParameters = parameters::Default_named_parameters>
Axis_orientation best_axis_orientation(const TriangleMesh& tm, const NamedParameters& np = parameters::default_values())
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  typedef boost::graph_traits<TriangleMesh> GT;
  CGAL_precondition_msg(CGAL::is_triangle_mesh(tm), "the mesh must be a triangle mesh");
  auto vpm = choose_parameter(get_parameter(np, CGAL::internal_np::vertex_point),
                              get_const_property_map(CGAL::vertex_point, tm));

  // the area-weighted unit normals (twice the area), scaled so that their lengths sum to 1
  std::vector<std::array<double, 3> > m;
  m.reserve(static_cast<std::size_t>(num_faces(tm)));
  double total = 0.;
  for(typename GT::face_descriptor f : faces(tm))
  {
    const typename GT::halfedge_descriptor h = halfedge(f, tm);
    const auto& pa = get(vpm, source(h, tm));
    const auto& pb = get(vpm, target(h, tm));
    const auto& pc = get(vpm, target(next(h, tm), tm));
    const std::array<double, 3> a{{CGAL::to_double(pa.x()), CGAL::to_double(pa.y()), CGAL::to_double(pa.z())}};
    const std::array<double, 3> b{{CGAL::to_double(pb.x()), CGAL::to_double(pb.y()), CGAL::to_double(pb.z())}};
    const std::array<double, 3> c{{CGAL::to_double(pc.x()), CGAL::to_double(pc.y()), CGAL::to_double(pc.z())}};
    const std::array<double, 3> u{{b[0] - a[0], b[1] - a[1], b[2] - a[2]}}, v{{c[0] - a[0], c[1] - a[1], c[2] - a[2]}};
    const std::array<double, 3> n{{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]}};
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if(len > 0.)
    {
      m.push_back(n);
      total += len;
    }
  }
  Axis_orientation result;
  if(total <= 0.)
    return result;
  for(std::array<double, 3>& n : m)
    for(double& x : n)
      x /= total;

  const internal::Rotation3 identity = result.rotation;
  result.input_misalignment = result.misalignment = internal::l1_misalignment(m, identity);

  // the grid of the fundamental region, its best samples first
  const std::size_t steps = 9, seeds = 4;
  const double h = std::tan(CGAL_PI / 8.);
  std::vector<std::pair<double, internal::Rotation3> > samples;
  samples.reserve(steps * steps * steps);
  for(std::size_t i = 0; i < steps; ++i)
    for(std::size_t j = 0; j < steps; ++j)
      for(std::size_t k = 0; k < steps; ++k)
      {
        const double t = 2. * h / double(steps - 1);
        const internal::Rotation3 r =
          internal::rodrigues_rotation({{-h + t * double(i), -h + t * double(j), -h + t * double(k)}});
        samples.emplace_back(internal::l1_misalignment(m, r), r);
      }
  std::stable_sort(samples.begin(), samples.end(),
                   [](const std::pair<double, internal::Rotation3>& x, const std::pair<double, internal::Rotation3>& y) {
                     return x.first < y.first;
                   });
  samples.resize(std::min(seeds, samples.size()));
  samples.emplace_back(result.input_misalignment, identity);

  const double first_step = 3. * CGAL_PI / 180., min_step = 1e-9;
  std::pair<double, internal::Rotation3> best(result.input_misalignment, identity);
  for(const std::pair<double, internal::Rotation3>& s : samples)
  {
    const std::pair<double, internal::Rotation3> r = internal::refine_orientation(m, s.second, s.first, first_step, min_step);
    if(r.first < best.first)
      best = r;
  }
  result.rotation = internal::smallest_equivalent_rotation(best.second);
  result.misalignment = internal::l1_misalignment(m, result.rotation);
  const double c = (result.rotation[0][0] + result.rotation[1][1] + result.rotation[2][2] - 1.) / 2.;
  result.angle = std::acos(std::max(-1., std::min(1., c))) * 180. / CGAL_PI;
  return result;
}

} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_AXIS_ORIENTATION_H
