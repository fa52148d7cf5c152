// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// The face order of a `Segmentation` (the mesh's own face indices) against the face index map of a
// caller: labels indexed by the caller's map are reordered for the segmentation and back, and a
// property map gives each face its segmentation index (for the energies that the analyses of a
// segmentation are combined with).

#ifndef CGAL_POLYCUBE_INTERNAL_SEGMENTATION_FACE_ORDER_H
#define CGAL_POLYCUBE_INTERNAL_SEGMENTATION_FACE_ORDER_H

#include <boost/property_map/property_map.hpp>

#include <cstddef>
#include <vector>

namespace CGAL {
namespace Polycube {
namespace internal {

// the faces of a Segmentation (indexed by the mesh's default face indices) in the order of another
// face index map: labels indexed by that map are reordered for the segmentation
struct Segmentation_face_order
{
  template <class Seg, class FaceIndexMap>
  Segmentation_face_order(const Seg& seg, const FaceIndexMap& fim) : index(seg.number_of_faces())
  {
    for(std::size_t i = 0; i < index.size(); ++i)
      index[i] = static_cast<std::size_t>(get(fim, seg.face(i)));
  }

  // `l` indexed by the other map, reordered for the segmentation
  const std::vector<std::size_t>& labels(const std::vector<std::size_t>& l) const
  {
    reordered.resize(index.size());
    for(std::size_t i = 0; i < index.size(); ++i)
      reordered[i] = l[index[i]];
    return reordered;
  }

  // `l` in the segmentation's order, written back into `out`, indexed by the other map
  void unorder(const std::vector<std::size_t>& l, std::vector<std::size_t>& out) const
  {
    for(std::size_t i = 0; i < index.size(); ++i)
      out[index[i]] = l[i];
  }

  std::vector<std::size_t> index;
  mutable std::vector<std::size_t> reordered;
};

// a readable face index map giving each face its index in a Segmentation, from the caller's face
// index map and the inverse of `Segmentation_face_order::index`
template <class FaceDescriptor, class FaceIndexMap>
struct Segmentation_face_index_map
{
  typedef FaceDescriptor key_type;
  typedef std::size_t value_type;
  typedef std::size_t reference;
  typedef boost::readable_property_map_tag category;
  const std::vector<std::size_t>* segmentation_index; // indexed by the caller's map
  FaceIndexMap fim;
  friend std::size_t get(const Segmentation_face_index_map& m, const FaceDescriptor& f)
  {
    return (*m.segmentation_index)[static_cast<std::size_t>(get(m.fim, f))];
  }
};

} // namespace internal
} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_INTERNAL_SEGMENTATION_FACE_ORDER_H
