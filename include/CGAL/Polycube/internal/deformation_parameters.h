// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// Named parameters of the deformation stage (polycube_deformation.h, exact_polycube.h), in the
// same pattern as parameters.h.

#ifndef CGAL_POLYCUBE_INTERNAL_DEFORMATION_PARAMETERS_H
#define CGAL_POLYCUBE_INTERNAL_DEFORMATION_PARAMETERS_H

#include <CGAL/Polycube/parameters.h>

#include <functional>
#include <string>

namespace CGAL {
namespace Polycube {

/// \cond SKIP_IN_MANUAL
namespace internal_np {
enum tetgen_switches_t { tetgen_switches };
enum number_of_deformation_iterations_t { number_of_deformation_iterations };
enum number_of_planarity_iterations_t { number_of_planarity_iterations };
enum soft_planarity_weight_t { soft_planarity_weight };
enum number_of_untangling_iterations_t { number_of_untangling_iterations };
enum number_of_untangling_inner_iterations_t { number_of_untangling_inner_iterations };
enum untangling_stall_iterations_t { untangling_stall_iterations };
enum number_of_corner_repairs_t { number_of_corner_repairs };
enum untangling_time_limit_t { untangling_time_limit };
enum untangling_work_limit_t { untangling_work_limit };
enum enforce_side_orders_t { enforce_side_orders };
enum approximate_polycube_t { approximate_polycube };
enum repair_unrealizable_labeling_t { repair_unrealizable_labeling };
} // namespace internal_np

namespace parameters {

CGAL_POLYCUBE_ADD_NAMED_PARAMETER(tetgen_switches_t, tetgen_switches)
CGAL_POLYCUBE_ADD_NAMED_PARAMETER(number_of_deformation_iterations_t, number_of_deformation_iterations)
CGAL_POLYCUBE_ADD_NAMED_PARAMETER(number_of_planarity_iterations_t, number_of_planarity_iterations)
CGAL_POLYCUBE_ADD_NAMED_PARAMETER(soft_planarity_weight_t, soft_planarity_weight)
CGAL_POLYCUBE_ADD_NAMED_PARAMETER(number_of_untangling_iterations_t, number_of_untangling_iterations)
CGAL_POLYCUBE_ADD_NAMED_PARAMETER(number_of_untangling_inner_iterations_t, number_of_untangling_inner_iterations)
CGAL_POLYCUBE_ADD_NAMED_PARAMETER(untangling_stall_iterations_t, untangling_stall_iterations)
CGAL_POLYCUBE_ADD_NAMED_PARAMETER(number_of_corner_repairs_t, number_of_corner_repairs)
CGAL_POLYCUBE_ADD_NAMED_PARAMETER(untangling_time_limit_t, untangling_time_limit)
CGAL_POLYCUBE_ADD_NAMED_PARAMETER(untangling_work_limit_t, untangling_work_limit)
CGAL_POLYCUBE_ADD_NAMED_PARAMETER(enforce_side_orders_t, enforce_side_orders)
CGAL_POLYCUBE_ADD_NAMED_PARAMETER(approximate_polycube_t, approximate_polycube)
CGAL_POLYCUBE_ADD_NAMED_PARAMETER(repair_unrealizable_labeling_t, repair_unrealizable_labeling)

} // namespace parameters

namespace internal {
// the default of the named parameter `tetgen_switches` (a radius-edge bound of 2)
inline const char* default_tetgen_switches() { return "q2.0"; }

// the value of `tetgen_switches` as a string, whether it was given as a std::string or a string
// literal (which the named parameters hold as a reference to a char array)
inline std::string tetgen_switches_string(const std::string& s) { return s; }
inline std::string tetgen_switches_string(const char* s) { return std::string(s); }
template <class T>
std::string tetgen_switches_string(const std::reference_wrapper<T>& r)
{
  return tetgen_switches_string(r.get());
}

// the `tetgen_switches` of `np`, `fallback` when it has none
template <class NamedParameters>
std::string tetgen_switches_of(const NamedParameters& np, const std::string& fallback)
{
  return tetgen_switches_string(
    parameters::choose_parameter(parameters::get_parameter(np, internal_np::tetgen_switches), fallback));
}
} // namespace internal
/// \endcond

} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_INTERNAL_DEFORMATION_PARAMETERS_H
