// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// The sections of report.json (ARCHITECTURE.md §4) built from the library's results.

#ifndef POLYCUT_REPORT_H
#define POLYCUT_REPORT_H

#include "json.h"

#include <CGAL/Polycube/Labeling_energy.h>
#include <CGAL/Polycube/Segmentation.h>
#include <CGAL/Polycube/axis_orientation.h>
#include <CGAL/Polycube/boundary_optimization.h>
#include <CGAL/Polycube/chart_validity.h>
#include <CGAL/Polycube/internal/collapsed_triangles.h>
#include <CGAL/Polycube/internal/polycube_plane_order.h>
#include <CGAL/Polycube/read_input_mesh.h>
#include <CGAL/Polycube/turning_points.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace polycut {

inline Json input_section(const CGAL::Polycube::Input_report& in)
{
  Json j = Json::object();
  j["path"] = in.path;
  j["vertices"] = in.vertices;
  j["faces"] = in.faces;
  j["genus"] = in.genus;
  j["components"] = in.components;
  j["bbox_diagonal"] = in.bbox_diagonal;
  j["repairs"] = Json::array(in.repairs);
  j["warnings"] = Json::array(in.warnings);
  return j;
}

// the best axis orientation of the input and whether the input was rotated to it (`mode`: input or best)
inline Json orientation_section(const CGAL::Polycube::Axis_orientation& o, const std::string& mode, bool rotated)
{
  Json j = Json::object();
  j["mode"] = mode;
  j["rotated"] = rotated;
  j["input_misalignment"] = o.input_misalignment;
  j["best_misalignment"] = o.misalignment;
  j["gain"] = o.gain();
  j["angle_deg"] = o.angle;
  Json r = Json::array();
  for(const std::array<double, 3>& row : o.rotation)
    r.push_back(Json::array(std::vector<double>(row.begin(), row.end())));
  j["best_rotation"] = r;
  return j;
}

/// the statistics of a labeling: charts, corners, turning points, validity
/// the area-weighted mean angle, in degrees, between the face normals and their label directions
inline double mean_label_angle(const CGAL::Polycube::Labeling_energy& E, const std::vector<std::size_t>& labels)
{
  double sum = 0., area = 0.;
  for(std::size_t f = 0; f < labels.size(); ++f)
  {
    const double d = CGAL::Polycube::label_sign(labels[f]) * E.normal(f)[CGAL::Polycube::label_axis(labels[f])];
    sum += E.area(f) * std::acos((std::max)(-1., (std::min)(1., d)));
    area += E.area(f);
  }
  return area > 0. ? sum / area * 180. / 3.14159265358979323846 : 0.;
}

template <typename Mesh, typename Np>
Json labeling_section(CGAL::Polycube::Segmentation<Mesh>& seg, const CGAL::Polycube::Labeling_energy& E,
                      const std::vector<std::size_t>& labels, const Np& np,
                      CGAL::Polycube::Monotonicity_analysis* mono_out = nullptr)
{
  const double energy = E.evaluate(labels);
  namespace PC = CGAL::Polycube;
  seg.update(labels);
  PC::Monotonicity_analysis mono;
  PC::compute_turning_points(seg, mono, np);
  std::vector<char> valid_charts;
  // invalid_charts: the validity rules only (consistent with "valid"); monotonicity is counted apart
  const std::size_t invalid = PC::compute_chart_validity(seg, nullptr, valid_charts);
  const std::size_t not_good = PC::compute_chart_validity(seg, &mono, valid_charts);
  const PC::Segmentation_validity& v = seg.validity();
  Json j = Json::object();
  j["charts"] = seg.number_of_charts();
  j["corners"] = seg.number_of_corners();
  j["boundaries"] = seg.number_of_boundaries();
  j["turning_points"] = mono.number_of_turning_points();
  j["non_monotone_boundaries"] = mono.number_of_non_monotone_boundaries;
  j["invalid_charts"] = invalid;
  j["charts_invalid_or_non_monotone"] = not_good;
  j["opposite_adjacencies"] = v.opposite_adjacencies;
  j["charts_with_few_neighbors"] = v.charts_with_few_neighbors;
  j["invalid_corners"] = v.invalid_corners;
  j["corner_free_loops"] = v.corner_free_loops;
  Json hist = Json::object();
  for(const auto& e : v.corner_valence_histogram)
    hist[std::to_string(e.first)] = e.second;
  j["corner_valence_histogram"] = hist;
  j["valid"] = v.valid;
  j["all_monotone"] = mono.all_monotone();
  j["energy"] = energy;
  j["fidelity_mean_angle_deg"] = mean_label_angle(E, labels);
  // faces that necessarily degenerate in the exact PolyCube (see hill_climb())
  const std::vector<std::array<std::size_t, 3> > tris = PC::internal::segmentation_triangles(seg);
  j["collapsing_triangles"] = PC::internal::collapsing_triangles(tris, labels, seg.number_of_vertices()).size();
  // what no choice of chart planes can realize, measured on the input (see compute_exact_polycube())
  std::vector<std::array<double, 3> > points(seg.number_of_vertices());
  for(std::size_t v = 0; v < points.size(); ++v)
    points[v] = seg.point(v);
  const PC::internal::Unrealizable_labeling u = PC::internal::unrealizable_labeling(tris, points, labels, nullptr, true);
  j["contradictory_chart_sides"] = u.cyclic_sides.size();
  j["charts_not_turning_as_polygons"] = u.bad_charts.size();
  j["charts_with_holes_on_outer_planes"] = u.touching_holes.size();
  j["coplanar_overlapping_sides"] = u.overlapping_sides.size(); // pairs of sides of a chart overlapping on one plane
  j["charts_with_handles"] = u.handles.size(); // genus > 0: no plane embeds them
  if(mono_out)
    *mono_out = mono;
  return j;
}

/// the `boundary_optimization` section (§3.2.2)
inline Json boundary_optimization_section(const CGAL::Polycube::Boundary_optimization_result& r)
{
  Json j = Json::object();
  j["ran"] = true;
  j["rounds"] = r.rounds;
  j["pairs_tried"] = r.pairs_tried;
  j["pairs_accepted"] = r.pairs_accepted;
  j["pairs_rolled_back"] = r.pairs_rolled_back;
  j["triplets_tried"] = r.triplets_tried;
  j["triplets_accepted"] = r.triplets_accepted;
  j["triplets_rolled_back"] = r.triplets_rolled_back;
  j["faces_changed"] = r.faces_changed;
  j["energy_before"] = r.energy_before;
  j["energy_after"] = r.energy_after;
  j["alignment_before"] = r.alignment_before;
  j["alignment_after"] = r.alignment_after;
  j["valid"] = r.valid;
  j["all_monotone"] = r.all_monotone;
  return j;
}

} // namespace polycut

#endif // POLYCUT_REPORT_H
