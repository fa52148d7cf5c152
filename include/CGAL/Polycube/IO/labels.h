// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team

#ifndef CGAL_POLYCUBE_IO_LABELS_H
#define CGAL_POLYCUBE_IO_LABELS_H

#include <CGAL/Polycube/label.h>

#include <CGAL/boost/graph/named_params_helper.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace CGAL {
namespace Polycube {
namespace IO {

/*!
 * \ingroup PkgPolycubeRef
 * writes a labels file: plain text, one label (0..5) per line, in the order of `labels`
 * (face index order). This is the format read by Evocube, robustPolycube and fastbndpolycube.
 * \returns `false` if the file could not be written
 */
inline bool write_labels(const std::string& filename, const std::vector<std::size_t>& labels)
{
  std::ofstream os(filename);
  if(!os)
    return false;
  for(std::size_t l : labels)
    os << l << '\n';
  return bool(os);
}

/*!
 * \ingroup PkgPolycubeRef
 * reads a labels file written by `write_labels()` (or by a peer program): whitespace-separated
 * integers in 0..5. When `expected_count` is not zero, the file must hold exactly that many labels.
 * \returns `false`, with a message in `error`, if the file is missing, holds anything else than
 *          labels in 0..5, or holds the wrong number of them
 */
inline bool read_labels(const std::string& filename, std::vector<std::size_t>& labels, std::string& error,
                        std::size_t expected_count = 0)
{
  labels.clear();
  std::ifstream is(filename);
  if(!is)
  {
    error = "cannot open labels file '" + filename + "'";
    return false;
  }
  std::string token;
  while(is >> token)
  {
    if(token.size() != 1 || token[0] < '0' || token[0] > '5')
    {
      error = "labels file '" + filename + "': entry " + std::to_string(labels.size()) + " is '" + token +
              "', expected a label in 0..5";
      return false;
    }
    labels.push_back(std::size_t(token[0] - '0'));
    if(expected_count != 0 && labels.size() > expected_count)
      break;
  }
  if(expected_count != 0 && labels.size() != expected_count)
  {
    error = "labels file '" + filename + "' has " +
            (labels.size() > expected_count ? "more than " + std::to_string(expected_count)
                                            : std::to_string(labels.size())) +
            " labels, the mesh has " + std::to_string(expected_count) + " faces";
    return false;
  }
  return true;
}

/*!
 * \ingroup PkgPolycubeRef
 * writes `tm` as an ASCII PLY file whose faces carry the colour of their label (`label_color()`)
 * and the label itself as a `label` face property.
 *
 * \tparam TriangleMesh a model of `FaceListGraph`
 * \param filename the PLY file to write
 * \param tm the mesh
 * \param labels one label per face, in face index order
 * \returns `false` if the file could not be written
 */
template <typename TriangleMesh>
bool write_segmentation_PLY(const std::string& filename, const TriangleMesh& tm, const std::vector<std::size_t>& labels)
{
  typedef boost::graph_traits<TriangleMesh> GT;
  auto vpm = get(CGAL::vertex_point, tm);
  auto vim = CGAL::get_initialized_vertex_index_map(tm);
  auto fim = CGAL::get_initialized_face_index_map(tm);
  std::ofstream os(filename);
  if(!os)
    return false;
  os << "ply\nformat ascii 1.0\ncomment CGAL Polycube segmentation: colour = label (X blue, Y red, Z grey; - darker)\n"
     << "element vertex " << num_vertices(tm) << "\nproperty double x\nproperty double y\nproperty double z\n"
     << "element face " << num_faces(tm) << "\nproperty list uchar int vertex_indices\n"
     << "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar label\nend_header\n";
  os.precision(17);
  std::vector<typename GT::vertex_descriptor> vs(num_vertices(tm));
  for(typename GT::vertex_descriptor v : vertices(tm))
    vs[get(vim, v)] = v;
  for(typename GT::vertex_descriptor v : vs)
  {
    const auto& p = get(vpm, v);
    os << CGAL::to_double(p.x()) << ' ' << CGAL::to_double(p.y()) << ' ' << CGAL::to_double(p.z()) << '\n';
  }
  std::vector<typename GT::face_descriptor> fs(num_faces(tm));
  for(typename GT::face_descriptor f : faces(tm))
    fs[get(fim, f)] = f;
  for(std::size_t i = 0; i < fs.size(); ++i)
  {
    const auto h = halfedge(fs[i], tm);
    const std::size_t l = i < labels.size() ? labels[i] : NUMBER_OF_LABELS;
    const auto c = label_color(l);
    os << "3 " << get(vim, source(h, tm)) << ' ' << get(vim, target(h, tm)) << ' ' << get(vim, target(next(h, tm), tm))
       << ' ' << int(c[0]) << ' ' << int(c[1]) << ' ' << int(c[2]) << ' ' << l << '\n';
  }
  return bool(os);
}

} // namespace IO
} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_IO_LABELS_H
