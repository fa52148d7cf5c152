// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team

#ifndef CGAL_POLYCUBE_LABELING_ENERGY_H
#define CGAL_POLYCUBE_LABELING_ENERGY_H

#include <CGAL/Polycube/Multilabel_energy.h>
#include <CGAL/Polycube/label.h>
#include <CGAL/Polycube/parameters.h>

#include <CGAL/assertions.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace CGAL {
namespace Polycube {

/*!
 * \ingroup PkgPolycubeRef
 * The PolyCut labeling energy of a closed triangle mesh (paper, Eq. 1 to 3), on plain arrays
 * indexed by face index:
 * \f$E(S) = \sum_t w_t F_t(s_t) + c \sum_{pq} w_{pq} C_{pq}(s_p, s_q)\f$, with
 * \f$F_t(s) = 1 - e^{-\frac12((n_t\cdot s - 1)/\sigma_F)^2}\f$ and
 * \f$C_{pq} = e^{-\frac12((n_p\cdot n_q - 1)/\sigma_C)^2}\f$ paid when the labels of the
 * edge-adjacent faces `p` and `q` differ. The weights \f$w\f$ are 1 (`Energy_weighting::NONE`) or
 * the face area over the mean face area and the edge length over the mean edge length
 * (`Energy_weighting::AREA_LENGTH`), or the same with the means of a uniform mesh of
 * `SCALE_FREE_REFERENCE_FACES` faces of the same total area (`Energy_weighting::SCALE_FREE`). Opposite labels on two faces sharing an edge or a vertex are
 * forbidden (infinite cost).
 *
 * The class keeps the geometric terms so that later stages (hill climbing, boundary
 * optimization) can build perturbed or restricted energies without touching the mesh again.
 */
class Labeling_energy
{
public:
  /// a pair of faces sharing an edge.
  struct Edge_pair
  {
    std::size_t p;      ///< the face of smaller index
    std::size_t q;      ///< the face of larger index
    double compactness; ///< \f$c \cdot w_{pq} C_{pq}\f$, paid when the labels differ
    double length;      ///< the length of the shared edge
  };

  /// the fidelity \f$F(s)\f$ of a face of unit normal `n` for label `l`.
  static double fidelity(const std::array<double, 3>& n, std::size_t l, double sigma)
  {
    const double d = label_sign(l) * n[label_axis(l)];
    const double x = (d - 1.) / sigma;
    return 1. - std::exp(-0.5 * x * x);
  }

  /// the compactness \f$C_{pq}\f$ of two faces of unit normals `np` and `nq`.
  static double compactness_cost(const std::array<double, 3>& np, const std::array<double, 3>& nq, double sigma)
  {
    const double d = np[0] * nq[0] + np[1] * nq[1] + np[2] * nq[2];
    const double x = (d - 1.) / sigma;
    return std::exp(-0.5 * x * x);
  }

  /// the number of faces.
  std::size_t number_of_faces() const { return normals_.size(); }
  /// the unit normal of face `f`.
  const std::array<double, 3>& normal(std::size_t f) const { return normals_[f]; }
  /// the area of face `f`.
  double area(std::size_t f) const { return areas_[f]; }
  /// the weight \f$w_t\f$ of the fidelity term of face `f` (1, or its area over the mean face area).
  double fidelity_weight(std::size_t f) const { return face_weights_[f]; }
  /// the weighted fidelity \f$w_t F_t(l)\f$ of face `f` for label `l`.
  double fidelity(std::size_t f, std::size_t l) const { return fidelity_[f * NUMBER_OF_LABELS + l]; }
  /// the pairs of faces sharing an edge, with their weighted compactness costs.
  const std::vector<Edge_pair>& edge_pairs() const { return edge_pairs_; }
  /// the pairs of faces sharing a vertex but no edge (opposite labels forbidden, no cost).
  const std::vector<std::pair<std::size_t, std::size_t> >& vertex_pairs() const { return vertex_pairs_; }
  /// the compactness factor `c`.
  double compactness() const { return compactness_; }
  /// the weighting of the terms.
  Energy_weighting weighting() const { return weighting_; }
  /// the fidelity \f$\sigma\f$.
  double fidelity_sigma() const { return fidelity_sigma_; }
  /// the compactness \f$\sigma\f$.
  double compactness_sigma() const { return compactness_sigma_; }

  /*!
   * returns the energy of `labels` (one label per face index) computed directly from the
   * terms, or `+infinity` if two faces sharing an edge or a vertex have opposite labels.
   */
  double evaluate(const std::vector<std::size_t>& labels) const
  {
    CGAL_precondition(labels.size() == number_of_faces());
    double e = 0.;
    for(std::size_t f = 0; f < labels.size(); ++f)
      e += fidelity(f, labels[f]);
    for(const Edge_pair& ep : edge_pairs_)
    {
      if(are_opposite_labels(labels[ep.p], labels[ep.q]))
        return std::numeric_limits<double>::infinity();
      if(labels[ep.p] != labels[ep.q])
        e += ep.compactness;
    }
    for(const auto& vp : vertex_pairs_)
      if(are_opposite_labels(labels[vp.first], labels[vp.second]))
        return std::numeric_limits<double>::infinity();
    return e;
  }

  /*!
   * returns the label of each face whose direction is closest to its normal (the minimizer of
   * the fidelity alone; ties go to the smaller label).
   */
  std::vector<std::size_t> normal_labeling() const
  {
    std::vector<std::size_t> labels(number_of_faces(), 0);
    for(std::size_t f = 0; f < labels.size(); ++f)
    {
      std::size_t best = 0;
      for(std::size_t l = 1; l < NUMBER_OF_LABELS; ++l)
        if(label_sign(l) * normals_[f][label_axis(l)] > label_sign(best) * normals_[f][label_axis(best)])
          best = l;
      labels[f] = best;
    }
    return labels;
  }

  /*!
   * fills a `Multilabel_energy` with this energy: node = face index, 6 labels, one pair per
   * edge-adjacent face pair (Potts cost with opposite labels forbidden) and one per
   * vertex-adjacent face pair (opposite labels forbidden, no cost). Pair `i < edge_pairs().size()`
   * is edge pair `i`.
   */
  Multilabel_energy make_multilabel_energy() const
  {
    const std::size_t L = NUMBER_OF_LABELS;
    const double inf = std::numeric_limits<double>::infinity();
    Multilabel_energy me(number_of_faces(), L);
    for(std::size_t f = 0; f < number_of_faces(); ++f)
      for(std::size_t l = 0; l < L; ++l)
        me.set_unary(f, l, fidelity(f, l));
    std::vector<double> potts(L * L, 1.), forbid(L * L, 0.);
    for(std::size_t a = 0; a < L; ++a)
    {
      potts[a * L + a] = 0.;
      potts[a * L + opposite_label(a)] = inf;
      forbid[a * L + opposite_label(a)] = inf;
    }
    const std::size_t potts_table = me.add_pair_table(potts);
    const std::size_t forbid_table = me.add_pair_table(forbid);
    for(const Edge_pair& ep : edge_pairs_)
      me.add_pair(ep.p, ep.q, ep.compactness, potts_table);
    for(const auto& vp : vertex_pairs_)
      me.add_pair(vp.first, vp.second, 0., forbid_table);
    return me;
  }

  /*!
   * computes the terms for the closed triangle mesh `tm`.
   *
   * \tparam TriangleMesh a model of `FaceListGraph` and `HalfedgeListGraph`
   * \param tm a closed triangle mesh
   * \param np an optional sequence of \ref Polycube_namedparameters "Named Parameters" among the ones listed below
   * \cgalNamedParamsBegin
   *   \cgalParamNBegin{compactness}
   *     \cgalParamDescription{the factor `c` of Eq. 1}
   *     \cgalParamType{double}
   *     \cgalParamDefault{`3`}
   *   \cgalParamNEnd
   *   \cgalParamNBegin{fidelity_sigma}
   *     \cgalParamDescription{\f$\sigma\f$ of the fidelity term (Eq. 2)}
   *     \cgalParamType{double}
   *     \cgalParamDefault{`0.2`}
   *   \cgalParamNEnd
   *   \cgalParamNBegin{compactness_sigma}
   *     \cgalParamDescription{\f$\sigma\f$ of the compactness term (Eq. 3)}
   *     \cgalParamType{double}
   *     \cgalParamDefault{`0.25`}
   *   \cgalParamNEnd
   *   \cgalParamNBegin{energy_weighting}
   *     \cgalParamDescription{how the terms are weighted}
   *     \cgalParamType{`CGAL::Polycube::Energy_weighting`}
   *     \cgalParamDefault{`Energy_weighting::AREA_LENGTH`}
   *   \cgalParamNEnd
   *   \cgalParamNBegin{vertex_point_map}
   *     \cgalParamDescription{a property map associating points to the vertices of `tm`}
   *     \cgalParamDefault{`boost::get(CGAL::vertex_point, tm)`}
   *   \cgalParamNEnd
   *   \cgalParamNBegin{face_index_map}
   *     \cgalParamDescription{a property map associating to each face of `tm` a unique index between `0` and `num_faces(tm) - 1`}
   *     \cgalParamDefault{an automatically indexed internal map}
   *   \cgalParamNEnd
   * \cgalNamedParamsEnd
   * \pre `CGAL::is_triangle_mesh(tm)` and `CGAL::is_closed(tm)`
   */
  template <typename TriangleMesh, typename NamedParameters = parameters::Default_named_parameters>
  explicit Labeling_energy(const TriangleMesh& tm, const NamedParameters& np = parameters::default_values())
  {
    using parameters::choose_parameter;
    using parameters::get_parameter;
    typedef boost::graph_traits<TriangleMesh> GT;

    CGAL_precondition_msg(CGAL::is_triangle_mesh(tm), "the mesh must be a triangle mesh");
    CGAL_precondition_msg(CGAL::is_closed(tm), "the mesh must be closed");

    compactness_ = choose_parameter(get_parameter(np, internal_np::compactness), 3.);
    fidelity_sigma_ = choose_parameter(get_parameter(np, internal_np::fidelity_sigma), 0.2);
    compactness_sigma_ = choose_parameter(get_parameter(np, internal_np::compactness_sigma), 0.25);
    weighting_ = choose_parameter(get_parameter(np, internal_np::energy_weighting), Energy_weighting::AREA_LENGTH);
    CGAL_precondition(compactness_ >= 0. && fidelity_sigma_ > 0. && compactness_sigma_ > 0.);

    auto vpm = choose_parameter(get_parameter(np, CGAL::internal_np::vertex_point),
                                get_const_property_map(CGAL::vertex_point, tm));
    auto fim = CGAL::get_initialized_face_index_map(tm, np);

    const std::size_t nf = static_cast<std::size_t>(num_faces(tm));
    normals_.assign(nf, {{0., 0., 0.}});
    areas_.assign(nf, 0.);
    auto coords = [&](typename GT::vertex_descriptor v) {
      const auto& p = get(vpm, v);
      return std::array<double, 3>{{CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())}};
    };
    double total_area = 0.;
    for(typename GT::face_descriptor f : faces(tm))
    {
      const typename GT::halfedge_descriptor h = halfedge(f, tm);
      const auto a = coords(source(h, tm)), b = coords(target(h, tm)), c = coords(target(next(h, tm), tm));
      const std::array<double, 3> u{{b[0] - a[0], b[1] - a[1], b[2] - a[2]}}, v{{c[0] - a[0], c[1] - a[1], c[2] - a[2]}};
      std::array<double, 3> n{{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]}};
      const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      const std::size_t fi = static_cast<std::size_t>(get(fim, f));
      if(len > 0.)
        for(double& x : n)
          x /= len;
      normals_[fi] = n;
      areas_[fi] = 0.5 * len;
      total_area += 0.5 * len;
    }
    // SCALE_FREE: the mean face area and edge length of a uniform mesh of the same total area with
    // SCALE_FREE_REFERENCE_FACES faces (equilateral triangles: |e| = sqrt(4 a / sqrt(3)) ~ 1.52 sqrt(a))
    const double mean_area = weighting_ == Energy_weighting::SCALE_FREE ? total_area / SCALE_FREE_REFERENCE_FACES
                             : nf > 0                                   ? total_area / double(nf)
                                                                        : 1.;

    fidelity_.assign(nf * NUMBER_OF_LABELS, 0.);
    face_weights_.assign(nf, 1.);
    for(std::size_t f = 0; f < nf; ++f)
    {
      const double w = (weighting_ != Energy_weighting::NONE && mean_area > 0.) ? areas_[f] / mean_area : 1.;
      face_weights_[f] = w;
      for(std::size_t l = 0; l < NUMBER_OF_LABELS; ++l)
        fidelity_[f * NUMBER_OF_LABELS + l] = w * fidelity(normals_[f], l, fidelity_sigma_);
    }

    edge_pairs_.clear();
    edge_pairs_.reserve(static_cast<std::size_t>(num_edges(tm)));
    double total_length = 0.;
    for(typename GT::edge_descriptor e : edges(tm))
    {
      const typename GT::halfedge_descriptor h = halfedge(e, tm);
      const auto a = coords(source(h, tm)), b = coords(target(h, tm));
      const double len = std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
      const std::size_t p = static_cast<std::size_t>(get(fim, face(h, tm)));
      const std::size_t q = static_cast<std::size_t>(get(fim, face(opposite(h, tm), tm)));
      edge_pairs_.push_back(Edge_pair{(std::min)(p, q), (std::max)(p, q), 0., len});
      total_length += len;
    }
    const double mean_length = weighting_ == Energy_weighting::SCALE_FREE
                                 ? std::sqrt(4. / std::sqrt(3.)) * std::sqrt(total_area / SCALE_FREE_REFERENCE_FACES)
                               : edge_pairs_.empty() ? 1.
                                                     : total_length / double(edge_pairs_.size());
    for(Edge_pair& ep : edge_pairs_)
    {
      const double w = (weighting_ != Energy_weighting::NONE && mean_length > 0.) ? ep.length / mean_length : 1.;
      ep.compactness = compactness_ * w * compactness_cost(normals_[ep.p], normals_[ep.q], compactness_sigma_);
    }

    // faces sharing a vertex and no edge: non-consecutive faces of each one-ring
    vertex_pairs_.clear();
    std::vector<std::size_t> ring;
    for(typename GT::vertex_descriptor v : vertices(tm))
    {
      ring.clear();
      for(typename GT::face_descriptor f : faces_around_target(halfedge(v, tm), tm))
        ring.push_back(static_cast<std::size_t>(get(fim, f)));
      const std::size_t k = ring.size();
      for(std::size_t i = 0; i < k; ++i)
        for(std::size_t j = i + 2; j < k; ++j)
        {
          if(i == 0 && j == k - 1)
            continue; // consecutive around the ring: they share an edge
          const std::size_t p = (std::min)(ring[i], ring[j]), q = (std::max)(ring[i], ring[j]);
          if(p != q)
            vertex_pairs_.emplace_back(p, q);
        }
    }
    // two faces can share two vertices without sharing an edge only in unusual meshes: keep pairs unique
    std::sort(vertex_pairs_.begin(), vertex_pairs_.end());
    vertex_pairs_.erase(std::unique(vertex_pairs_.begin(), vertex_pairs_.end()), vertex_pairs_.end());
    std::vector<std::pair<std::size_t, std::size_t> > edge_keys;
    edge_keys.reserve(edge_pairs_.size());
    for(const Edge_pair& ep : edge_pairs_)
      edge_keys.emplace_back(ep.p, ep.q);
    std::sort(edge_keys.begin(), edge_keys.end());
    vertex_pairs_.erase(std::remove_if(vertex_pairs_.begin(), vertex_pairs_.end(),
                                       [&](const std::pair<std::size_t, std::size_t>& vp) {
                                         return std::binary_search(edge_keys.begin(), edge_keys.end(), vp);
                                       }),
                        vertex_pairs_.end());
  }

private:
  std::vector<std::array<double, 3> > normals_;
  std::vector<double> areas_;
  std::vector<double> fidelity_;
  std::vector<double> face_weights_;
  std::vector<Edge_pair> edge_pairs_;
  std::vector<std::pair<std::size_t, std::size_t> > vertex_pairs_;
  double compactness_ = 3., fidelity_sigma_ = 0.2, compactness_sigma_ = 0.25;
  Energy_weighting weighting_ = Energy_weighting::AREA_LENGTH;
};

} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_LABELING_ENERGY_H
