// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team

#ifndef CGAL_POLYCUBE_LABEL_H
#define CGAL_POLYCUBE_LABEL_H

#include <array>
#include <cstddef>
#include <cstdint>

namespace CGAL {
namespace Polycube {

/*!
 * \ingroup PkgPolycubeRef
 * The six signed axis directions a face can be labeled with, in the convention shared with
 * Evocube, robustPolycube and the LIHPC data sets: the axis of label `l` is `l / 2`, its sign is
 * `+` when `l` is even, and the opposite label is `l ^ 1`.
 */
enum Label : std::uint8_t
{
  POSITIVE_X = 0, ///< +X
  NEGATIVE_X = 1, ///< -X
  POSITIVE_Y = 2, ///< +Y
  NEGATIVE_Y = 3, ///< -Y
  POSITIVE_Z = 4, ///< +Z
  NEGATIVE_Z = 5  ///< -Z
};

/// \ingroup PkgPolycubeRef
/// the number of labels, 6.
constexpr std::size_t NUMBER_OF_LABELS = 6;

/// \ingroup PkgPolycubeRef
/// returns the axis (0 = X, 1 = Y, 2 = Z) of label `l`.
constexpr std::size_t label_axis(std::size_t l) { return l / 2; }

/// \ingroup PkgPolycubeRef
/// returns `+1` for a positive label and `-1` for a negative one.
constexpr int label_sign(std::size_t l) { return (l % 2 == 0) ? 1 : -1; }

/// \ingroup PkgPolycubeRef
/// returns the label of the same axis and opposite sign.
constexpr std::size_t opposite_label(std::size_t l) { return l ^ std::size_t(1); }

/// \ingroup PkgPolycubeRef
/// returns `true` if `a` and `b` are the two signs of the same axis.
constexpr bool are_opposite_labels(std::size_t a, std::size_t b) { return (a ^ b) == 1; }

/// \ingroup PkgPolycubeRef
/// returns the label whose axis is `axis` (0, 1, 2) and whose sign is that of `sign` (`sign >= 0` gives the positive label).
constexpr std::size_t make_label(std::size_t axis, int sign) { return 2 * axis + (sign >= 0 ? 0 : 1); }

/// \ingroup PkgPolycubeRef
/// returns the unit direction of label `l` as three doubles.
inline std::array<double, 3> label_direction(std::size_t l)
{
  std::array<double, 3> d{{0., 0., 0.}};
  d[label_axis(l)] = double(label_sign(l));
  return d;
}

/// \ingroup PkgPolycubeRef
/// returns the name of label `l` ("+X", "-X", ..., "-Z").
inline const char* label_name(std::size_t l)
{
  static const char* names[] = {"+X", "-X", "+Y", "-Y", "+Z", "-Z"};
  return l < NUMBER_OF_LABELS ? names[l] : "invalid";
}

/// \ingroup PkgPolycubeRef
/// returns the colour of label `l` used in figures and PLY outputs (as in the PolyCut paper:
/// X blue, Y red, Z grey, the negative side darker), as RGB bytes.
inline std::array<unsigned char, 3> label_color(std::size_t l)
{
  static const unsigned char colors[6][3] = {{60, 110, 230}, {25, 50, 140},   // +X, -X
                                             {230, 60, 60},  {140, 25, 25},   // +Y, -Y
                                             {200, 200, 200}, {110, 110, 110}}; // +Z, -Z
  std::array<unsigned char, 3> c{{0, 0, 0}};
  if(l < NUMBER_OF_LABELS)
    c = {{colors[l][0], colors[l][1], colors[l][2]}};
  return c;
}

} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_LABEL_H
