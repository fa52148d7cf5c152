// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team

#ifndef CGAL_POLYCUBE_PARAMETERS_H
#define CGAL_POLYCUBE_PARAMETERS_H

#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/named_params_helper.h>

namespace CGAL {
namespace Polycube {

/// \cond SKIP_IN_MANUAL
namespace internal_np {
enum compactness_t { compactness };
enum fidelity_sigma_t { fidelity_sigma };
enum compactness_sigma_t { compactness_sigma };
enum energy_weighting_t { energy_weighting };
enum max_corner_split_rounds_t { max_corner_split_rounds };
enum turning_point_unary_sigma_t { turning_point_unary_sigma };
enum turning_point_pairwise_sigma_t { turning_point_pairwise_sigma };
enum perturbation_delta_t { perturbation_delta };
enum perturbation_radius_t { perturbation_radius };
enum hill_climbing_mode_t { hill_climbing_mode };
enum max_hill_climbing_iterations_t { max_hill_climbing_iterations };
enum time_limit_t { time_limit };
enum number_of_threads_t { number_of_threads };
} // namespace internal_np
/// \endcond

/*!
 * \ingroup PkgPolycubeRef
 * How the terms of the labeling energy (Eq. 1 of the paper) are weighted.
 */
enum class Energy_weighting
{
  NONE,       ///< Eq. 1 as printed: plain sums over faces and edges.
  AREA_LENGTH, ///< each fidelity term times A_t / mean A, each compactness term times |e| / mean |e|.
  SCALE_FREE   ///< each fidelity term times A_t / (A / N), each compactness term times |e| / (1.52 sqrt(A / N)),
               ///< where A is the total area and N = `SCALE_FREE_REFERENCE_FACES`: the weights of
               ///< `AREA_LENGTH` on a uniform mesh of N faces, whatever the actual resolution.
};

/// \ingroup PkgPolycubeRef
/// the face count at which `Energy_weighting::SCALE_FREE` equals `Energy_weighting::AREA_LENGTH` on a
/// uniform mesh (the paper's models have 27k to 72k faces).
constexpr double SCALE_FREE_REFERENCE_FACES = 50000.;

namespace parameters {

/// \cond SKIP_IN_MANUAL
// declares the named parameter FNAME (tag TAG_T of CGAL::Polycube::internal_np), alone or appended
// to an existing pack
#define CGAL_POLYCUBE_ADD_NAMED_PARAMETER(TAG_T, FNAME)                                             \
  template <typename K>                                                                             \
  CGAL::Named_function_parameters<K, ::CGAL::Polycube::internal_np::TAG_T> FNAME(const K& k)        \
  {                                                                                                 \
    return CGAL::Named_function_parameters<K, ::CGAL::Polycube::internal_np::TAG_T>(k);             \
  }                                                                                                 \
  template <typename K, typename T, typename Tag, typename Base>                                    \
  CGAL::Named_function_parameters<K, ::CGAL::Polycube::internal_np::TAG_T,                          \
                                  CGAL::Named_function_parameters<T, Tag, Base> >                   \
  FNAME(const K& k, const CGAL::Named_function_parameters<T, Tag, Base>& np)                        \
  {                                                                                                 \
    return CGAL::Named_function_parameters<K, ::CGAL::Polycube::internal_np::TAG_T,                 \
                                           CGAL::Named_function_parameters<T, Tag, Base> >(k, np); \
  }

CGAL_POLYCUBE_ADD_NAMED_PARAMETER(compactness_t, compactness)
CGAL_POLYCUBE_ADD_NAMED_PARAMETER(fidelity_sigma_t, fidelity_sigma)
CGAL_POLYCUBE_ADD_NAMED_PARAMETER(compactness_sigma_t, compactness_sigma)
CGAL_POLYCUBE_ADD_NAMED_PARAMETER(energy_weighting_t, energy_weighting)
CGAL_POLYCUBE_ADD_NAMED_PARAMETER(max_corner_split_rounds_t, max_corner_split_rounds)
CGAL_POLYCUBE_ADD_NAMED_PARAMETER(turning_point_unary_sigma_t, turning_point_unary_sigma)
CGAL_POLYCUBE_ADD_NAMED_PARAMETER(turning_point_pairwise_sigma_t, turning_point_pairwise_sigma)
CGAL_POLYCUBE_ADD_NAMED_PARAMETER(perturbation_delta_t, perturbation_delta)
CGAL_POLYCUBE_ADD_NAMED_PARAMETER(perturbation_radius_t, perturbation_radius)
CGAL_POLYCUBE_ADD_NAMED_PARAMETER(hill_climbing_mode_t, hill_climbing_mode)
CGAL_POLYCUBE_ADD_NAMED_PARAMETER(max_hill_climbing_iterations_t, max_hill_climbing_iterations)
CGAL_POLYCUBE_ADD_NAMED_PARAMETER(time_limit_t, time_limit)
CGAL_POLYCUBE_ADD_NAMED_PARAMETER(number_of_threads_t, number_of_threads)
// CGAL_POLYCUBE_ADD_NAMED_PARAMETER stays defined: the package's other headers declare their own
// parameters with it (internal/deformation_parameters.h, hill_climbing.h).

// Re-export CGAL's own: inside CGAL::Polycube, `parameters::` means this namespace.
using CGAL::parameters::Default_named_parameters;
using CGAL::parameters::default_values;
using CGAL::parameters::choose_parameter;
using CGAL::parameters::get_parameter;
using CGAL::parameters::is_default_parameter;
using CGAL::parameters::geom_traits;
using CGAL::parameters::vertex_point_map;
using CGAL::parameters::face_index_map;
using CGAL::parameters::vertex_index_map;
using CGAL::parameters::verbose;
/// \endcond

} // namespace parameters
} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_PARAMETERS_H
