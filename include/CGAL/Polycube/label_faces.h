// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team

#ifndef CGAL_POLYCUBE_LABEL_FACES_H
#define CGAL_POLYCUBE_LABEL_FACES_H

#include <CGAL/Polycube/Alpha_expansion.h>
#include <CGAL/Polycube/Labeling_energy.h>
#include <CGAL/Polycube/Multilabel_energy.h>
#include <CGAL/Polycube/label.h>
#include <CGAL/Polycube/parameters.h>
#include <CGAL/Polycube/internal/labeling_feasibility.h>

#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace CGAL {
namespace Polycube {

/*!
 * \ingroup PkgPolycubeRef
 * What `label_faces()` did.
 */
struct Initial_labeling_result
{
  /// the energy (Eq. 1) of the final labeling, with the unconstrained terms (corner-split
  /// constraints are not counted).
  double energy = 0.;
  /// the energy of the pure graph-cut labeling, before any corner split.
  double graphcut_energy = 0.;
  /// the pure graph-cut labeling (one label per face index), before any corner split.
  std::vector<std::size_t> graphcut_labels;
  /// the number of re-runs with corner-split constraints.
  std::size_t corner_split_rounds = 0;
  /// the number of corners of valence greater than 3 that were split.
  std::size_t split_corners = 0;
  /// the number of corners of valence greater than 3 left in the final labeling.
  std::size_t remaining_high_valence_corners = 0;
  /// `false` if a graph cut reported a problem (see `message`).
  bool success = true;
  /// a message from the graph-cut engine when `success` is `false`.
  std::string message;
};

namespace internal {

// Cyclically ordered one-ring faces of each vertex, by face index.
template <typename TriangleMesh, typename FaceIndexMap>
std::vector<std::vector<std::size_t> > face_one_rings(const TriangleMesh& tm, FaceIndexMap fim)
{
  typedef boost::graph_traits<TriangleMesh> GT;
  std::vector<std::vector<std::size_t> > rings;
  rings.reserve(static_cast<std::size_t>(num_vertices(tm)));
  for(typename GT::vertex_descriptor v : vertices(tm))
  {
    rings.emplace_back();
    for(typename GT::face_descriptor f : faces_around_target(halfedge(v, tm), tm))
      rings.back().push_back(static_cast<std::size_t>(get(fim, f)));
  }
  return rings;
}

// Number of label changes around a cyclic one-ring: the number of charts meeting at the vertex.
inline std::size_t ring_valence(const std::vector<std::size_t>& ring, const std::vector<std::size_t>& labels)
{
  std::size_t changes = 0;
  for(std::size_t i = 0; i < ring.size(); ++i)
    if(labels[ring[i]] != labels[ring[(i + 1) % ring.size()]])
      ++changes;
  return changes;
}

// The §3.1 labeling on plain data: graph cut, then corner splitting.
inline Initial_labeling_result label_faces_impl(const Labeling_energy& E,
                                                const std::vector<std::vector<std::size_t> >& rings,
                                                std::size_t max_rounds, std::vector<std::size_t>& labels)
{
  Initial_labeling_result result;
  const std::size_t nf = E.number_of_faces();
  Multilabel_energy me = E.make_multilabel_energy();
  std::vector<std::vector<std::size_t> > neighbors = face_neighbors(E);
  {
    Alpha_expansion solver(me);
    // start from the best-fidelity labeling made feasible (much faster than a constant start);
    // a constant labeling is always feasible and is the fallback
    labels = E.normal_labeling();
    const std::vector<char> none(nf, 0);
    const auto fidelity = [&E](std::size_t f, std::size_t l) { return E.fidelity(f, l); };
    if(!make_feasible(neighbors, none, fidelity, labels))
      labels.assign(nf, 0);
    Alpha_expansion_result r = solver.solve(labels);
    if(!r.is_success())
    {
      result.success = false;
      result.message = r.message;
    }
  }
  result.graphcut_labels = labels;
  result.graphcut_energy = E.evaluate(labels);

  const double inf = std::numeric_limits<double>::infinity();
  std::vector<std::size_t> forced(nf, NUMBER_OF_LABELS); // NUMBER_OF_LABELS = free
  for(std::size_t round = 0; round < max_rounds; ++round)
  {
    std::size_t split_this_round = 0;
    for(std::size_t v = 0; v < rings.size(); ++v)
    {
      const std::vector<std::size_t>& ring = rings[v];
      if(ring_valence(ring, labels) <= 3)
        continue;
      // the most prevalent label of the one-ring, ties broken by area
      std::array<std::size_t, NUMBER_OF_LABELS> count{};
      std::array<double, NUMBER_OF_LABELS> area{};
      for(std::size_t f : ring)
      {
        ++count[labels[f]];
        area[labels[f]] += E.area(f);
      }
      std::size_t best = 0;
      for(std::size_t l = 1; l < NUMBER_OF_LABELS; ++l)
        if(count[l] > count[best] || (count[l] == count[best] && area[l] > area[best]))
          best = l;
      bool compatible = true;
      for(std::size_t f : ring)
      {
        if(forced[f] != NUMBER_OF_LABELS && forced[f] != best)
          compatible = false;
        for(std::size_t g : neighbors[f])
          if(forced[g] != NUMBER_OF_LABELS && are_opposite_labels(forced[g], best))
            compatible = false;
      }
      if(!compatible)
        continue;
      for(std::size_t f : ring)
        forced[f] = best;
      ++split_this_round;
    }
    if(split_this_round == 0)
      break;
    result.split_corners += split_this_round;
    ++result.corner_split_rounds;

    std::vector<char> fixed(nf, 0);
    for(std::size_t f = 0; f < nf; ++f)
      if(forced[f] != NUMBER_OF_LABELS)
      {
        fixed[f] = 1;
        labels[f] = forced[f];
        for(std::size_t l = 0; l < NUMBER_OF_LABELS; ++l)
          me.set_unary(f, l, l == forced[f] ? 0. : inf);
      }
    std::vector<std::size_t> start = labels;
    const auto cost = [&me](std::size_t f, std::size_t l) { return me.unary(f, l); };
    if(!make_feasible(neighbors, fixed, cost, start))
      break; // keep the last feasible labeling
    Alpha_expansion solver(me);
    Alpha_expansion_result r = solver.solve(start);
    if(!r.is_success())
    {
      result.success = false;
      result.message = r.message;
      break;
    }
    labels.swap(start);
  }
  result.remaining_high_valence_corners = 0;
  for(const auto& ring : rings)
    if(ring_valence(ring, labels) > 3)
      ++result.remaining_high_valence_corners;
  result.energy = E.evaluate(labels);
  return result;
}

} // namespace internal

/*!
 * \ingroup PkgPolycubeRef
 * computes the initial PolyCut labeling of a closed triangle mesh (paper, §3.1): the minimizer,
 * by multi-label graph cut (alpha-expansion), of the fidelity + compactness energy of Eq. 1,
 * with opposite labels forbidden on faces sharing an edge or a vertex; then, while corners of
 * valence greater than 3 remain (at most `max_corner_split_rounds` times), the labeling is
 * recomputed with each such corner's one-ring forced to its most prevalent label (ties broken by
 * area), which splits the corner.
 *
 * \tparam TriangleMesh a model of `FaceListGraph` and `HalfedgeListGraph`
 * \tparam FaceLabelMap a model of `WritablePropertyMap` with `boost::graph_traits<TriangleMesh>::%face_descriptor`
 *         as key type and an integral value type
 * \param tm a closed triangle mesh
 * \param label_map receives the label (0:+X 1:-X 2:+Y 3:-Y 4:+Z 5:-Z) of each face
 * \param np an optional sequence of \ref Polycube_namedparameters "Named Parameters": those of
 *        `Labeling_energy`'s constructor (`compactness`, `fidelity_sigma`, `compactness_sigma`,
 *        `energy_weighting`, `vertex_point_map`, `face_index_map`) and
 * \cgalNamedParamsBegin
 *   \cgalParamNBegin{max_corner_split_rounds}
 *     \cgalParamDescription{the maximal number of re-runs with corner-split constraints; `0` gives the pure graph-cut labeling}
 *     \cgalParamType{std::size_t}
 *     \cgalParamDefault{`3`}
 *   \cgalParamNEnd
 * \cgalNamedParamsEnd
 * \returns the energies and the corner-split statistics, and the pure graph-cut labeling
 * \pre `CGAL::is_triangle_mesh(tm)` and `CGAL::is_closed(tm)`
 */
template <typename TriangleMesh, typename FaceLabelMap, typename NamedParameters = parameters::Default_named_parameters>
Initial_labeling_result label_faces(const TriangleMesh& tm, FaceLabelMap label_map,
                                    const NamedParameters& np = parameters::default_values())
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  typedef boost::graph_traits<TriangleMesh> GT;

  const Labeling_energy E(tm, np);
  auto fim = CGAL::get_initialized_face_index_map(tm, np);
  const std::size_t max_rounds = choose_parameter(get_parameter(np, internal_np::max_corner_split_rounds), std::size_t(3));
  std::vector<std::size_t> labels;
  Initial_labeling_result result = internal::label_faces_impl(E, internal::face_one_rings(tm, fim), max_rounds, labels);
  for(typename GT::face_descriptor f : faces(tm))
    put(label_map, f, static_cast<typename boost::property_traits<FaceLabelMap>::value_type>(labels[get(fim, f)]));
  return result;
}

} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_LABEL_FACES_H
