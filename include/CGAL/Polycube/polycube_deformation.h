// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// The volumetric deformation of PolyCut §3.2.2 (Eq. 4), after Gregson et al. 2011: per surface
// vertex the minimal rotation of its normal to its label direction, rotations diffused through
// the tetrahedral mesh, positions from the least squares of Eq. 4 over all tetrahedral edges.
//
// Tetrahedral mesh: TetGen (`-pY`, through src/tetgen_wrapper.cpp) because the PolyCube surface must
// keep the input vertices and triangles (polycube.off has the input's faces). CGAL's Mesh_3 resamples
// the surface (it meshes an implicit or polyhedral domain with its own surface points), so it cannot
// be used; CGAL's tetrahedral remeshing could improve the interior with the boundary protected, but it
// works on a Mesh_3 triangulation and the q2.0 TetGen quality bound has been enough here, so it is not
// used. The default `q2.0` matters: a plain constrained Delaunay tetrahedralization has so many
// interior edges between surface vertices (31k on a 30k-face sphere) that the splits leave slivers.

#ifndef CGAL_POLYCUBE_POLYCUBE_DEFORMATION_H
#define CGAL_POLYCUBE_POLYCUBE_DEFORMATION_H

#include <CGAL/Polycube/label.h>
#include <CGAL/Polycube/parameters.h>
#include <CGAL/Polycube/internal/deformation_parameters.h>
#include <CGAL/Polycube/internal/deformation_tet_mesh.h>
#include <CGAL/Polycube/tetrahedralize.h>

#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

namespace CGAL {
namespace Polycube {

/*!
 * \ingroup PkgPolycubeRef
 * The exception thrown when the deformation cannot be computed (bad labels, a singular system).
 */
class Deformation_error : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// \cond SKIP_IN_MANUAL
namespace internal {

// copies the surface of `tm` into arrays: points in vertex-index order, triangles in face-index order
template <class TriangleMesh, class NamedParameters>
void extract_surface(const TriangleMesh& tm, std::vector<Vec3>& points, std::vector<Tri>& triangles,
                     const NamedParameters& np)
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  typedef typename boost::graph_traits<TriangleMesh>::vertex_descriptor vertex_descriptor;
  typedef typename boost::graph_traits<TriangleMesh>::face_descriptor face_descriptor;
  auto vpm = choose_parameter(get_parameter(np, ::CGAL::internal_np::vertex_point), get_const_property_map(vertex_point, tm));
  auto vim = CGAL::get_initialized_vertex_index_map(tm, np);
  auto fim = CGAL::get_initialized_face_index_map(tm, np);
  points.assign(num_vertices(tm), Vec3{{0., 0., 0.}});
  for(vertex_descriptor v : vertices(tm))
  {
    const auto& p = get(vpm, v);
    points[get(vim, v)] = {{CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())}};
  }
  triangles.assign(num_faces(tm), Tri{{0, 0, 0}});
  for(face_descriptor f : faces(tm))
  {
    std::size_t k = 0;
    Tri t{{0, 0, 0}};
    for(vertex_descriptor v : vertices_around_face(halfedge(f, tm), tm))
    {
      if(k == 3)
        throw Deformation_error("the mesh is not a triangle mesh (a face has more than 3 vertices)");
      t[k++] = get(vim, v);
    }
    if(k != 3)
      throw Deformation_error("the mesh is not a triangle mesh (a face has fewer than 3 vertices)");
    triangles[get(fim, f)] = t;
  }
}

inline void check_labels(const std::vector<Tri>& triangles, const std::vector<std::size_t>& labels)
{
  if(labels.size() != triangles.size())
    throw Deformation_error("the labeling has " + std::to_string(labels.size()) + " labels for " +
                            std::to_string(triangles.size()) + " faces (one label per face expected)");
  for(std::size_t l : labels)
    if(l >= NUMBER_OF_LABELS)
      throw Deformation_error("invalid label " + std::to_string(l) + " (labels are 0..5: +X -X +Y -Y +Z -Z)");
}

} // namespace internal
/// \endcond

/*!
 * \ingroup PkgPolycubeRef
 * The deformation of a tetrahedral mesh towards a PolyCube (§3.2.2 of the paper, Eq. 4).
 *
 * It stores one rotation per vertex and solves, for new positions `u`, the least squares
 * \f$ \sum_{(i,j)} \| (u_j - u_i) - \frac{R_i + R_j}{2} (v_j - v_i) \|^2 \f$ over all edges of the
 * tetrahedral mesh, `v` being the rest positions, optionally with the soft planarity terms of §4
 * or with hard planarity by variable elimination. Soft planarity adds, for every surface edge and
 * every coordinate, `w` times a squared difference: along the axis of a label of an incident
 * triangle, the difference of the two end coordinates (planarity); along the other axes, the
 * Eq. 4 residual of that edge (so the surface edges weigh `1 + w` there). This keeps one matrix
 * for the three coordinates. The sparse Cholesky (`Eigen::SimplicialLDLT`) factorizations depend
 * only on the mesh and the weight, so each is computed once and reused for the three coordinates
 * and for every iteration; hard planarity needs one reduced factorization per axis.
 * Translation is fixed by a unit-weight anchor of vertex 0 at its rest position.
 */
class Polycube_deformation
{
public:
  /// 3D vector type
  typedef std::array<double, 3> Vector;
  /// unit quaternion `(w, x, y, z)`
  typedef std::array<double, 4> Quaternion;
  /// a soft relation `weight * (z[hi] - z[lo] - gap)^2` between two reduced variables of one axis
  struct Order_penalty
  {
    std::size_t hi;  ///< the variable that must be the larger
    std::size_t lo;  ///< the variable that must be the smaller
    double gap;      ///< the wanted difference
    double weight;   ///< the weight of the term
  };

  /*!
   * builds the deformation of `tets` (rest positions `tets.points`), whose first
   * `tets.number_of_surface_points` points carry the surface `triangles` labeled by `labels`.
   * \throws Deformation_error when `labels` does not match `triangles`
   */
  Polycube_deformation(const Tetrahedral_mesh& tets, const std::vector<internal::Tri>& triangles,
                       const std::vector<std::size_t>& labels)
    : rest_(tets.points), triangles_(triangles), labels_(labels), ns_(tets.number_of_surface_points)
  {
    internal::check_labels(triangles, labels);
    for(const auto& t : triangles)
      for(std::size_t v : t)
        if(v >= ns_)
          throw Deformation_error("a surface triangle refers to a non-surface point of the tetrahedral mesh");
    edges_ = internal::tetrahedral_mesh_edges(tets);
    // surface edges, with the axes of their incident labeled triangles
    std::unordered_map<std::uint64_t, std::size_t> index;
    for(std::size_t f = 0; f < triangles_.size(); ++f)
      for(int k = 0; k < 3; ++k)
      {
        const std::size_t i = triangles_[f][k], j = triangles_[f][(k + 1) % 3];
        auto ins = index.emplace(internal::edge_key(i, j), surface_edges_.size());
        if(ins.second)
          surface_edges_.push_back(Surface_edge{i, j, 0u});
        surface_edges_[ins.first->second].planar_axes |= 1u << label_axis(labels_[f]);
      }
    reset_rotations();
  }

  /// returns the number of points of the tetrahedral mesh.
  std::size_t number_of_points() const { return rest_.size(); }
  /// returns the rest positions.
  const std::vector<Vector>& rest_points() const { return rest_; }
  /// returns the unique edges of the tetrahedral mesh.
  const std::vector<std::pair<std::size_t, std::size_t> >& edges() const { return edges_; }
  /// returns the per-vertex rotations.
  const std::vector<Quaternion>& rotations() const { return rotations_; }
  /// sets every rotation to the identity.
  void reset_rotations() { rotations_.assign(rest_.size(), internal::quat_identity()); }
  /// sets the per-vertex rotations (one per point).
  void set_rotations(const std::vector<Quaternion>& r)
  {
    if(r.size() != rest_.size())
      throw Deformation_error("set_rotations: one rotation per point expected");
    rotations_ = r;
  }

  /*!
   * replaces the rest positions by `u` (one per point): each pass of §3.2.2 deforms the result of
   * the previous one, as in Gregson et al. 2011. The factorizations do not depend on the rest
   * positions and are kept.
   */
  void set_rest_points(const std::vector<Vector>& u)
  {
    if(u.size() != rest_.size())
      throw Deformation_error("set_rest_points: one position per point expected");
    rest_ = u;
  }

  /*!
   * sets the rotation of every surface vertex to the minimal rotation taking its normal on
   * the positions `u` (angle-weighted mean of the incident triangle normals) to its target
   * (the label direction inside a chart, the normalized angle-weighted mean of the incident label
   * directions on chart boundaries), then propagates the rotations to the interior points by
   * harmonic diffusion of the quaternions (uniform weights, surface rotations fixed), renormalized.
   */
  void update_rotations(const std::vector<Vector>& u)
  {
    std::vector<Vector> n(ns_, Vector{{0., 0., 0.}}), d(ns_, Vector{{0., 0., 0.}});
    for(std::size_t f = 0; f < triangles_.size(); ++f)
    {
      const internal::Tri& t = triangles_[f];
      Vector fn = internal::cross3(internal::sub3(u[t[1]], u[t[0]]), internal::sub3(u[t[2]], u[t[0]]));
      const double l = internal::norm3(fn);
      if(!(l > 0.))
        continue;
      for(double& c : fn)
        c /= l;
      const Vector ld = label_direction(labels_[f]);
      for(int k = 0; k < 3; ++k)
      {
        const Vector e1 = internal::sub3(u[t[(k + 1) % 3]], u[t[k]]), e2 = internal::sub3(u[t[(k + 2) % 3]], u[t[k]]);
        const double angle = std::atan2(internal::norm3(internal::cross3(e1, e2)), internal::dot3(e1, e2));
        for(int c = 0; c < 3; ++c)
        {
          n[t[k]][c] += angle * fn[c];
          d[t[k]][c] += angle * ld[c];
        }
      }
    }
    for(std::size_t v = 0; v < ns_; ++v)
    {
      const double ln = internal::norm3(n[v]), ld = internal::norm3(d[v]);
      if(!(ln > 0.) || !(ld > 0.))
        continue;
      for(int c = 0; c < 3; ++c)
      {
        n[v][c] /= ln;
        d[v][c] /= ld;
      }
      rotations_[v] = internal::quat_from_two_unit_vectors(n[v], d[v]);
    }
    diffuse_rotations();
  }

  /*!
   * returns the area-weighted mean of `1 - n_f . d_f` over the surface triangles, `n_f` the unit
   * normal of triangle `f` on positions `u` and `d_f` its label direction (0 on a PolyCube).
   */
  double misalignment(const std::vector<Vector>& u) const
  {
    double s = 0., a = 0.;
    for(std::size_t f = 0; f < triangles_.size(); ++f)
    {
      const internal::Tri& t = triangles_[f];
      const Vector fn = internal::cross3(internal::sub3(u[t[1]], u[t[0]]), internal::sub3(u[t[2]], u[t[0]]));
      const double l = internal::norm3(fn);
      if(!(l > 0.))
        continue;
      s += l - internal::dot3(fn, label_direction(labels_[f]));
      a += l;
    }
    return a > 0. ? s / a : 0.;
  }

  /*!
   * returns the positions minimizing Eq. 4 with the current rotations, plus `soft_weight` times
   * the soft planarity terms when `soft_weight > 0`. The factorization for a given weight is kept
   * and shared by the three coordinates.
   */
  std::vector<Vector> solve(double soft_weight = 0.)
  {
    std::vector<Vector> u(rest_.size());
    const bool soft = soft_weight > 0.;
    const Eigen::MatrixXd b = right_hand_side(soft ? soft_weight : 0.);
    std::unique_ptr<Solver>& solver = soft ? soft_ : plain_;
    if(soft && soft_weight != soft_weight_)
      soft_.reset();
    if(soft)
      soft_weight_ = soft_weight;
    if(!solver)
      solver = factorize(build_matrix(soft ? soft_weight : 0.), soft ? "Eq. 4 with soft planarity" : "Eq. 4");
    const Eigen::MatrixXd x = solver->solve(b);
    check_solution(x, "Eq. 4");
    for(std::size_t i = 0; i < u.size(); ++i)
      u[i] = {{x(Eigen::Index(i), 0), x(Eigen::Index(i), 1), x(Eigen::Index(i), 2)}};
    return u;
  }

  /*!
   * solves Eq. 4 along axis `a` with hard planarity by variable elimination: point `i` takes the
   * value of the reduced variable `var[i]` (points of one chart share one variable), plus the
   * soft `penalties` between reduced variables; the reduced variables listed in `fixed` (variable,
   * value) keep their value (they are eliminated). Returns the `m` reduced values.
   */
  Eigen::VectorXd solve_reduced(int a, const std::vector<std::size_t>& var, std::size_t m,
                                const std::vector<Order_penalty>& penalties,
                                const std::vector<std::pair<std::size_t, double> >& fixed = {})
  {
    const Eigen::MatrixXd b = right_hand_side();
    const std::size_t none = std::size_t(-1);
    std::vector<std::size_t> col(m, 0);
    std::vector<double> value(m, 0.);
    for(const auto& fv : fixed)
    {
      col[fv.first] = none;
      value[fv.first] = fv.second;
    }
    std::size_t n_free = 0;
    for(std::size_t k = 0; k < m; ++k)
      if(col[k] != none)
        col[k] = n_free++;
    std::vector<Eigen::Triplet<double> > trip;
    trip.reserve(4 * edges_.size() + 4 * penalties.size() + 1);
    Eigen::VectorXd rb = Eigen::VectorXd::Zero(Eigen::Index(n_free));
    // w (z[i] - z[j] - g)^2 with fixed ends moved to the right-hand side
    auto add_term = [&](std::size_t i, std::size_t j, double w, double g) {
      const std::size_t ci = col[i], cj = col[j];
      if(ci != none)
      {
        trip.emplace_back(ci, ci, w);
        rb(Eigen::Index(ci)) += w * g + (cj == none ? w * value[j] : 0.);
      }
      if(cj != none)
      {
        trip.emplace_back(cj, cj, w);
        rb(Eigen::Index(cj)) += -w * g + (ci == none ? w * value[i] : 0.);
      }
      if(ci != none && cj != none)
      {
        trip.emplace_back(ci, cj, -w);
        trip.emplace_back(cj, ci, -w);
      }
    };
    for(const auto& e : edges_)
    {
      const std::size_t i = var[e.first], j = var[e.second];
      if(i != j)
        add_term(i, j, 1., 0.);
    }
    for(std::size_t i = 0; i < rest_.size(); ++i)
      if(col[var[i]] != none)
        rb(Eigen::Index(col[var[i]])) += b(Eigen::Index(i), a);
    for(const Order_penalty& p : penalties)
      add_term(p.hi, p.lo, p.weight, p.gap);
    // the anchor term of vertex 0 was already added to b (right_hand_side) and goes to the matrix
    // here (a fixed variable anchors the system as well)
    if(col[var[0]] != none)
      trip.emplace_back(col[var[0]], col[var[0]], 1.);
    const Eigen::Index mm = static_cast<Eigen::Index>(n_free);
    Eigen::SparseMatrix<double> A(mm, mm);
    A.setFromTriplets(trip.begin(), trip.end());
    auto solver = factorize(A, "Eq. 4 with hard planarity");
    const Eigen::VectorXd y = solver->solve(rb);
    check_solution(y, "Eq. 4 with hard planarity");
    Eigen::VectorXd x(static_cast<Eigen::Index>(m));
    for(std::size_t k = 0; k < m; ++k)
      x(Eigen::Index(k)) = col[k] == none ? value[k] : y(Eigen::Index(col[k]));
    return x;
  }

private:
  typedef Eigen::SimplicialLDLT<Eigen::SparseMatrix<double> > Solver;

  static std::unique_ptr<Solver> factorize(const Eigen::SparseMatrix<double>& A, const char* what)
  {
    std::unique_ptr<Solver> s(new Solver);
    s->compute(A);
    if(s->info() != Eigen::Success)
      throw Deformation_error(std::string("the sparse Cholesky factorization of ") + what +
                              " failed (is the tetrahedral mesh connected?)");
    return s;
  }

  template <class M>
  static void check_solution(const M& x, const char* what)
  {
    if(!x.allFinite())
      throw Deformation_error(std::string("the solution of ") + what + " is not finite (singular system)");
  }

  // graph Laplacian of the tetrahedral edges (+ w times that of the surface edges), anchor at vertex 0
  Eigen::SparseMatrix<double> build_matrix(double w) const
  {
    const Eigen::Index n = Eigen::Index(rest_.size());
    std::vector<Eigen::Triplet<double> > trip;
    trip.reserve(4 * edges_.size() + 1 + (w > 0. ? 4 * surface_edges_.size() : 0));
    auto add_edge = [&trip](std::size_t i, std::size_t j, double we) {
      trip.emplace_back(i, i, we);
      trip.emplace_back(j, j, we);
      trip.emplace_back(i, j, -we);
      trip.emplace_back(j, i, -we);
    };
    for(const auto& e : edges_)
      add_edge(e.first, e.second, 1.);
    if(w > 0.)
      for(const Surface_edge& e : surface_edges_)
        add_edge(e.i, e.j, w);
    trip.emplace_back(0, 0, 1.);
    Eigen::SparseMatrix<double> A(n, n);
    A.setFromTriplets(trip.begin(), trip.end());
    return A;
  }

  // b_i = sum_j (R_i + R_j)/2 (v_i - v_j), plus the soft planarity targets (weight w) and the
  // anchor of vertex 0
  Eigen::MatrixXd right_hand_side(double w = 0.) const
  {
    std::vector<std::array<double, 9> > R(rotations_.size());
    for(std::size_t i = 0; i < R.size(); ++i)
      R[i] = internal::quat_to_matrix(rotations_[i]);
    Eigen::MatrixXd b = Eigen::MatrixXd::Zero(Eigen::Index(rest_.size()), 3);
    auto add = [&](std::size_t i, std::size_t j, double we, unsigned int planar) {
      const Vector d = internal::sub3(rest_[j], rest_[i]);
      for(int r = 0; r < 3; ++r)
      {
        if(planar & (1u << r))
          continue; // target difference 0
        double s = 0.;
        for(int c = 0; c < 3; ++c)
          s += 0.5 * (R[i][3 * r + c] + R[j][3 * r + c]) * d[c];
        b(Eigen::Index(i), r) -= we * s;
        b(Eigen::Index(j), r) += we * s;
      }
    };
    for(const auto& e : edges_)
      add(e.first, e.second, 1., 0u);
    if(w > 0.)
      for(const Surface_edge& e : surface_edges_)
        add(e.i, e.j, w, e.planar_axes);
    for(int c = 0; c < 3; ++c)
      b(0, c) += rest_[0][c];
    return b;
  }

  void diffuse_rotations()
  {
    const std::size_t n = rest_.size();
    if(n == ns_)
      return;
    if(!diffusion_)
    {
      std::vector<Eigen::Triplet<double> > trip;
      for(const auto& e : edges_)
      {
        const bool si = e.first < ns_, sj = e.second < ns_;
        if(!si)
          trip.emplace_back(e.first - ns_, e.first - ns_, 1.);
        if(!sj)
          trip.emplace_back(e.second - ns_, e.second - ns_, 1.);
        if(!si && !sj)
        {
          trip.emplace_back(e.first - ns_, e.second - ns_, -1.);
          trip.emplace_back(e.second - ns_, e.first - ns_, -1.);
        }
      }
      Eigen::SparseMatrix<double> A(Eigen::Index(n - ns_), Eigen::Index(n - ns_));
      A.setFromTriplets(trip.begin(), trip.end());
      diffusion_ = factorize(A, "the rotation diffusion");
    }
    Eigen::MatrixXd b = Eigen::MatrixXd::Zero(Eigen::Index(n - ns_), 4);
    for(const auto& e : edges_)
    {
      const bool si = e.first < ns_, sj = e.second < ns_;
      if(si && !sj)
        for(int c = 0; c < 4; ++c)
          b(Eigen::Index(e.second - ns_), c) += rotations_[e.first][c];
      if(sj && !si)
        for(int c = 0; c < 4; ++c)
          b(Eigen::Index(e.first - ns_), c) += rotations_[e.second][c];
    }
    const Eigen::MatrixXd x = diffusion_->solve(b);
    check_solution(x, "the rotation diffusion");
    for(std::size_t i = ns_; i < n; ++i)
      rotations_[i] = internal::quat_normalized({{x(Eigen::Index(i - ns_), 0), x(Eigen::Index(i - ns_), 1),
                                                  x(Eigen::Index(i - ns_), 2), x(Eigen::Index(i - ns_), 3)}});
  }

  std::vector<Vector> rest_;
  std::vector<internal::Tri> triangles_;
  std::vector<std::size_t> labels_;
  std::size_t ns_;
  std::vector<std::pair<std::size_t, std::size_t> > edges_;
  struct Surface_edge
  {
    std::size_t i, j;
    unsigned int planar_axes; // bit a: a triangle of this edge is labeled along axis a
  };
  std::vector<Surface_edge> surface_edges_;
  std::vector<Quaternion> rotations_;
  std::unique_ptr<Solver> plain_, diffusion_, soft_;
  double soft_weight_ = -1.;
};

/*!
 * \ingroup PkgPolycubeRef
 * The result of `compute_polycube_deformation()`.
 */
struct Polycube_deformation_result
{
  Tetrahedral_mesh tets;                             ///< the input volume (after the splits)
  std::vector<std::array<double, 3> > points;        ///< deformed positions, same size as `tets.points`
  std::size_t iterations = 0;                        ///< rotation + Eq. 4 passes done
  double initial_misalignment = 0;                   ///< area-weighted mean of `1 - n.d` on the input
  double misalignment = 0;                           ///< the same on the deformed surface
  std::size_t split_edges = 0;                       ///< interior edges with both ends on the surface split
  std::size_t split_tetrahedra = 0;                  ///< tetrahedra with 2 or more surface facets, split through their interior facets
  std::size_t split_facets = 0;                      ///< interior facets with three surface points split at their centroid (the tetrahedra with 2 or more surface facets among them)
  double time_tet_mesh = 0;   ///< seconds spent in TetGen and the tet-mesh preparation
  double time_deformation = 0; ///< seconds spent in the deformation
};

/*!
 * \ingroup PkgPolycubeRef
 * tetrahedralizes the interior of `tm` (TetGen, surface kept) and deforms it towards the
 * PolyCube of the labeling `labels` with the iterations of §3.2.2 (rotations, then Eq. 4),
 * giving the approximate PolyCube used for boundary optimization. Before the deformation, interior
 * edges whose two ends are on the surface are split at their midpoint, and interior facets whose three
 * points are on the surface at their centroid (which splits the tetrahedra with two or more surface
 * facets): no tetrahedron is then forced flat by a chart plane.
 *
 * \tparam TriangleMesh a model of `FaceListGraph`
 * \tparam NamedParameters a sequence of \ref Polycube_namedparameters "Named Parameters"
 * \param tm a closed, outward-oriented triangle mesh without self-intersections
 * \param labels one label (0..5) per face, indexed by face index
 * \param np an optional sequence of \ref Polycube_namedparameters "Named Parameters" among the ones listed below
 * \cgalNamedParamsBegin
 *   \cgalParamNBegin{tetgen_switches}
 *     \cgalParamDescription{extra TetGen quality switches, added to `pYzQ`}
 *     \cgalParamType{std::string}
 *     \cgalParamDefault{`"q2.0"`}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{number_of_deformation_iterations}
 *     \cgalParamDescription{maximal number of rotation + Eq. 4 passes; the loop also stops when the misalignment improves by less than 1%}
 *     \cgalParamType{unsigned int}
 *     \cgalParamDefault{`3`}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{vertex_point_map}
 *     \cgalParamDescription{a property map associating points to the vertices of `tm`}
 *     \cgalParamType{a model of `ReadablePropertyMap` with value type a 3D point of a CGAL kernel}
 *     \cgalParamDefault{`boost::get(CGAL::vertex_point, tm)`}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{vertex_index_map}
 *     \cgalParamDescription{a property map associating to each vertex of `tm` a unique index in `[0, num_vertices(tm))`}
 *     \cgalParamType{a model of `ReadablePropertyMap` with value type `std::size_t`}
 *     \cgalParamDefault{an automatically indexed internal map}
 *   \cgalParamNEnd
 *   \cgalParamNBegin{face_index_map}
 *     \cgalParamDescription{a property map associating to each face of `tm` a unique index in `[0, num_faces(tm))`}
 *     \cgalParamType{a model of `ReadablePropertyMap` with value type `std::size_t`}
 *     \cgalParamDefault{an automatically indexed internal map}
 *   \cgalParamNEnd
 * \cgalNamedParamsEnd
 * \throws Tetrahedralization_error when the surface self-intersects (checked with
 *         `CGAL::Polygon_mesh_processing::does_self_intersect()` by `tetrahedralize_surface()`) or TetGen fails
 * \throws Deformation_error when the labels do not match the faces or a solve fails
 */
template <class TriangleMesh, class NamedParameters = parameters::Default_named_parameters>
Polycube_deformation_result compute_polycube_deformation(const TriangleMesh& tm, const std::vector<std::size_t>& labels,
                                                         const NamedParameters& np = parameters::default_values())
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  typedef std::chrono::steady_clock Clock;
  const std::string switches = internal::tetgen_switches_of(np, internal::default_tetgen_switches());
  const unsigned int iterations = choose_parameter(get_parameter(np, internal_np::number_of_deformation_iterations), 3u);

  Polycube_deformation_result res;
  std::vector<internal::Vec3> points;
  std::vector<internal::Tri> triangles;
  internal::extract_surface(tm, points, triangles, np);
  internal::check_labels(triangles, labels);
  const auto t0 = Clock::now();
  res.tets = tetrahedralize_surface(points, triangles, switches);
  const internal::Tet_preparation_statistics st = internal::prepare_tetrahedral_mesh(res.tets, triangles);
  res.split_edges = st.split_edges;
  res.split_tetrahedra = st.split_tetrahedra;
  res.split_facets = st.split_facets;
  const auto t1 = Clock::now();
  Polycube_deformation def(res.tets, triangles, labels);
  res.points = res.tets.points;
  res.initial_misalignment = res.misalignment = def.misalignment(res.points);
  for(unsigned int k = 0; k < iterations; ++k)
  {
    def.set_rest_points(res.points);
    def.update_rotations(res.points);
    std::vector<internal::Vec3> u = def.solve(0.);
    const double m = def.misalignment(u);
    res.points.swap(u);
    ++res.iterations;
    const bool stalled = m > 0.99 * res.misalignment;
    res.misalignment = m;
    if(stalled)
      break;
  }
  const auto t2 = Clock::now();
  res.time_tet_mesh = std::chrono::duration<double>(t1 - t0).count();
  res.time_deformation = std::chrono::duration<double>(t2 - t1).count();
  return res;
}

} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_POLYCUBE_DEFORMATION_H
