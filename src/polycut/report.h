// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// The sections of report.json (ARCHITECTURE.md §4) built from the library's results.

#ifndef POLYCUT_REPORT_H
#define POLYCUT_REPORT_H

#include "json.h"

#include <CGAL/Polycube/Segmentation.h>
#include <CGAL/Polycube/chart_validity.h>
#include <CGAL/Polycube/read_input_mesh.h>
#include <CGAL/Polycube/turning_points.h>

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

/// the statistics of a labeling: charts, corners, turning points, validity
template <typename Mesh, typename Np>
Json labeling_section(CGAL::Polycube::Segmentation<Mesh>& seg, const std::vector<std::size_t>& labels, double energy,
                      const Np& np, CGAL::Polycube::Monotonicity_analysis* mono_out = nullptr)
{
  namespace PC = CGAL::Polycube;
  seg.update(labels);
  PC::Monotonicity_analysis mono;
  PC::compute_turning_points(seg, mono, np);
  std::vector<char> valid_charts;
  const std::size_t invalid = PC::compute_chart_validity(seg, &mono, valid_charts);
  const PC::Segmentation_validity& v = seg.validity();
  Json j = Json::object();
  j["charts"] = seg.number_of_charts();
  j["corners"] = seg.number_of_corners();
  j["boundaries"] = seg.number_of_boundaries();
  j["turning_points"] = mono.number_of_turning_points();
  j["non_monotone_boundaries"] = mono.number_of_non_monotone_boundaries;
  j["invalid_charts"] = invalid;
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
  if(mono_out)
    *mono_out = mono;
  return j;
}

} // namespace polycut

#endif // POLYCUT_REPORT_H
