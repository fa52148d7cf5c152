// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team

#ifndef CGAL_POLYCUBE_TETRAHEDRALIZE_H
#define CGAL_POLYCUBE_TETRAHEDRALIZE_H

// This header only declares the functions: they are compiled in the `Polycube_tetgen` library
// (src/tetgen_wrapper.cpp), the one translation unit that includes tetgen.h. Link
// `CGAL_Polycube::Polycube_tetgen` to use them. TetGen is AGPL-3.0-or-later.

#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace CGAL {
namespace Polycube {

/*!
 * \ingroup PkgPolycubeRef
 * A tetrahedral mesh stored as plain arrays. The first `number_of_surface_points` points are
 * the vertices of the input surface, in input order.
 */
struct Tetrahedral_mesh
{
  std::vector<std::array<double, 3> > points;            ///< vertex positions
  std::vector<std::array<std::size_t, 4> > tetrahedra;   ///< positively oriented tetrahedra
  std::size_t number_of_surface_points = 0;              ///< the input surface vertices come first
};

/*!
 * \ingroup PkgPolycubeRef
 * The exception thrown when TetGen fails (for example on a self-intersecting surface).
 */
class Tetrahedralization_error : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/*!
 * \ingroup PkgPolycubeRef
 * tetrahedralizes the interior of a closed, outward-oriented triangle surface with TetGen,
 * keeping the surface exactly (TetGen switches `p` and `Y`: no point is inserted on the surface),
 * so that the boundary of the result is the input surface with the same vertices and triangles.
 *
 * \param points the surface vertices
 * \param triangles the surface triangles (indices into `points`)
 * \param quality_switches extra TetGen switches, for example `"q1.5"` for a radius-edge bound
 *        or `"a0.01"` for a volume bound; `""` gives a constrained Delaunay tetrahedralization
 * \throws Tetrahedralization_error when the triangles do not form a manifold surface, when it
 *         self-intersects (checked before calling TetGen, which crashes on such input), or with
 *         TetGen's reason when TetGen fails
 */
Tetrahedral_mesh tetrahedralize_surface(const std::vector<std::array<double, 3> >& points,
                                        const std::vector<std::array<std::size_t, 3> >& triangles,
                                        const std::string& quality_switches = "");

/*!
 * \ingroup PkgPolycubeRef
 * returns whether the closed triangle surface self-intersects (two triangles that are not neighbours
 * intersect, or a triangle is degenerate), with `CGAL::Polygon_mesh_processing::does_self_intersect()`
 * and exact predicates.
 * \throws Tetrahedralization_error when the triangles do not form a manifold, consistently oriented surface
 */
bool surface_self_intersects(const std::vector<std::array<double, 3> >& points,
                             const std::vector<std::array<std::size_t, 3> >& triangles);

/*!
 * \ingroup PkgPolycubeRef
 * writes `tets` in the Medit `.mesh` format (1-based indices); returns `false` if the file cannot be written.
 * `points`, when not empty, replaces the positions of `tets` (to write a deformed copy with the same tetrahedra).
 */
bool write_medit(const std::string& filename, const Tetrahedral_mesh& tets,
                 const std::vector<std::array<double, 3> >& points = {});

} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_TETRAHEDRALIZE_H
