// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// The sections of report.json (ARCHITECTURE.md §4) built from the library's results.

#ifndef POLYCUT_REPORT_H
#define POLYCUT_REPORT_H

#include "json.h"

#include <CGAL/Polycube/read_input_mesh.h>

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

} // namespace polycut

#endif // POLYCUT_REPORT_H
