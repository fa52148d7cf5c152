// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team

#ifndef CGAL_POLYCUBE_SEGMENTATION_H
#define CGAL_POLYCUBE_SEGMENTATION_H

#include <CGAL/Polycube/label.h>
#include <CGAL/Polycube/internal/segmentation_topology.h>

#include <CGAL/assertions.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/boost/graph/properties.h>

#include <boost/graph/graph_traits.hpp>
#include <boost/property_map/property_map.hpp>

#include <algorithm>
#include <array>
#include <cstddef>
#include <limits>
#include <map>
#include <ostream>
#include <utility>
#include <vector>

namespace CGAL {
namespace Polycube {

/*!
 * \ingroup PkgPolycubeRef
 * A read-only view on a contiguous range of indices (faces, halfedges, charts, ...) stored by a
 * `Segmentation`. It stays valid until the next call to `Segmentation::update()`.
 */
class Index_range
{
public:
  /// creates an empty range.
  Index_range() : b_(nullptr), e_(nullptr) {}
  /// creates the range `[b, e)`.
  Index_range(const std::size_t* b, const std::size_t* e) : b_(b), e_(e) {}
  /// returns a pointer to the first index.
  const std::size_t* begin() const { return b_; }
  /// returns a pointer past the last index.
  const std::size_t* end() const { return e_; }
  /// returns the number of indices.
  std::size_t size() const { return static_cast<std::size_t>(e_ - b_); }
  /// returns `true` if the range holds no index.
  bool empty() const { return b_ == e_; }
  /// returns the `i`-th index.
  std::size_t operator[](std::size_t i) const { return b_[i]; }
  /// returns the first index.
  std::size_t front() const { return *b_; }
  /// returns the last index.
  std::size_t back() const { return *(e_ - 1); }

private:
  const std::size_t* b_;
  const std::size_t* e_;
};

/*!
 * \ingroup PkgPolycubeRef
 * The validity verdict of a labeling, with one counter per rule of the PolyCube validity
 * criteria (paper §1, Eppstein and Mumford 2010, as made exact in ARCHITECTURE.md §5).
 * A labeling is valid when all counters are zero.
 */
struct Segmentation_validity
{
  /// `true` when no rule is violated.
  bool valid = true;
  /// number of unordered pairs of distinct faces that share an edge or a vertex and carry opposite labels.
  std::size_t opposite_adjacencies = 0;
  /// the subset of `opposite_adjacencies` made of faces that share an edge.
  std::size_t opposite_edge_adjacencies = 0;
  /// number of charts with fewer than 4 distinct edge-adjacent charts.
  std::size_t charts_with_few_neighbors = 0;
  /// number of corners (vertices where 3 or more chart sectors meet) whose valence is not 3.
  std::size_t invalid_corners = 0;
  /// number of chart boundaries that are closed loops without any corner.
  std::size_t corner_free_loops = 0;
  /// maps each corner valence (3, 4, ...) to the number of corners with that valence.
  std::map<std::size_t, std::size_t> corner_valence_histogram;
};

/// \ingroup PkgPolycubeRef
/// writes a one-line summary of `v` to `os`.
inline std::ostream& operator<<(std::ostream& os, const Segmentation_validity& v)
{
  os << (v.valid ? "valid" : "invalid") << ": opposite_adjacencies=" << v.opposite_adjacencies
     << " (edge " << v.opposite_edge_adjacencies << ") charts_with_few_neighbors=" << v.charts_with_few_neighbors
     << " invalid_corners=" << v.invalid_corners << " corner_free_loops=" << v.corner_free_loops << " valences={";
  bool first = true;
  for(const auto& e : v.corner_valence_histogram)
  {
    os << (first ? "" : ", ") << e.first << ":" << e.second;
    first = false;
  }
  return os << "}";
}

/*!
 * \ingroup PkgPolycubeRef
 * analyses the segmentation of a closed triangle mesh induced by a face labeling: charts, chart
 * adjacency, boundaries, corners, per-chart boundary loops and the validity verdict.
 *
 * The constructor caches an index-based copy of the connectivity once (face vertex triplets,
 * opposite halfedges, vertex one-rings, face areas); `update()` then recomputes the whole analysis
 * in time linear in the mesh size (plus `O(B log B)` for the `B` boundaries), reusing its buffers,
 * so that it can be called at every step of a local search.
 *
 * <b>Indices.</b> Faces and vertices are numbered by the face and vertex index maps of the mesh
 * (`0 .. n-1`; for `Surface_mesh`, call `collect_garbage()` first). Halfedge `h = 3*f + k` is the
 * `k`-th halfedge of face `f` starting from `halfedge(f, tm)`; face `f` lies on its left.
 * `halfedge(h)` gives the corresponding mesh halfedge.
 *
 * <b>Definitions.</b> A chart is a maximal set of faces with the same label connected through
 * edges; charts are numbered in increasing order of their smallest face index. Around a vertex, a sector is a maximal run of consecutive faces (in the one-ring) of the
 * same chart; the valence of a vertex is its number of sectors (1 inside a chart, 2 on a
 * boundary). A corner is a vertex of valence 3 or more; a vertex where the same chart appears twice
 * around counts both sectors. A boundary is a maximal chain of mesh edges separating the same two
 * charts, ordered from corner to corner, or a closed corner-free loop. Each boundary is stored once,
 * as halfedges whose face belongs to its <em>left</em> chart (the one with the smaller chart index);
 * the <em>right</em> chart is on the other side. Following a boundary walks its left chart
 * counterclockwise (seen from outside the surface).
 *
 * \tparam TriangleMesh a model of `FaceListGraph` and `HalfedgeListGraph` (`CGAL::Surface_mesh` is the reference model)
 * \tparam VertexPointMap a model of `ReadablePropertyMap` from vertices to points with `x()`, `y()`, `z()`
 *
 * \pre `tm` is a closed, vertex-manifold triangle mesh.
 */
template <class TriangleMesh,
          class VertexPointMap = typename boost::property_map<TriangleMesh, CGAL::vertex_point_t>::const_type>
class Segmentation
{
public:
  /// \name Types
  /// @{
  typedef TriangleMesh Triangle_mesh;       ///< the mesh type
  typedef VertexPointMap Vertex_point_map;  ///< the vertex point map type
  typedef typename boost::graph_traits<TriangleMesh>::face_descriptor face_descriptor;         ///< face descriptor
  typedef typename boost::graph_traits<TriangleMesh>::vertex_descriptor vertex_descriptor;     ///< vertex descriptor
  typedef typename boost::graph_traits<TriangleMesh>::halfedge_descriptor halfedge_descriptor; ///< halfedge descriptor
  /// @}

  /// the value returned for "no such element".
  static constexpr std::size_t NONE = (std::numeric_limits<std::size_t>::max)();

  /// \name Construction and update
  /// @{

  /*!
   * caches the connectivity and geometry of `tm`; only the mesh accessors may be used until the
   * first call to `update()`.
   * \param tm the mesh; it must outlive this object and its connectivity must not change.
   * \param vpm the vertex point map of `tm`.
   */
  Segmentation(const TriangleMesh& tm, Vertex_point_map vpm) : tm_(&tm), vpm_(vpm) { build(); }

  /*!
   * caches the connectivity and geometry of `tm`, with the vertex point map `get(CGAL::vertex_point, tm)`.
   */
  explicit Segmentation(const TriangleMesh& tm) : tm_(&tm), vpm_(get(CGAL::vertex_point, tm)) { build(); }

  /*!
   * caches the connectivity of `tm` and analyses the labeling given by `labels`.
   * \tparam FaceLabelMap a model of `ReadablePropertyMap` with `face_descriptor` as key and an integer type (0..5) as value
   */
  template <class FaceLabelMap>
  Segmentation(const TriangleMesh& tm, const FaceLabelMap& labels, Vertex_point_map vpm) : tm_(&tm), vpm_(vpm)
  {
    build();
    update(labels);
  }

  /*!
   * caches the connectivity of `tm` (with the vertex point map `get(CGAL::vertex_point, tm)`) and
   * analyses the labeling given by `labels`, a face property map or a `std::vector<std::size_t>`
   * indexed by face index.
   */
  template <class FaceLabelMap>
  Segmentation(const TriangleMesh& tm, const FaceLabelMap& labels) : tm_(&tm), vpm_(get(CGAL::vertex_point, tm))
  {
    build();
    update(labels);
  }

  /*!
   * recomputes the analysis for the labeling `labels`, where `labels[i]` is the label (0..5, see
   * `Label`) of the face of index `i`.
   * \pre `labels.size() == number_of_faces()` and every label is smaller than 6.
   */
  void update(const std::vector<std::size_t>& labels)
  {
    CGAL_precondition_msg(labels.size() == topo_.nf, "one label per face is needed");
    labels_.resize(labels.size());
    for(std::size_t f = 0; f < topo_.nf; ++f)
    {
      CGAL_precondition_msg(labels[f] < NUMBER_OF_LABELS, "labels must be in 0..5");
      labels_[f] = static_cast<unsigned char>(labels[f]);
    }
    analyse();
  }

  /*!
   * recomputes the analysis for the labeling read from the face property map `labels`.
   * \tparam FaceLabelMap a model of `ReadablePropertyMap` with `face_descriptor` as key and an integer type (0..5) as value
   */
  template <class FaceLabelMap>
  void update(const FaceLabelMap& labels)
  {
    labels_.resize(topo_.nf);
    for(std::size_t f = 0; f < topo_.nf; ++f)
    {
      const std::size_t l = static_cast<std::size_t>(get(labels, faces_[f]));
      CGAL_precondition_msg(l < NUMBER_OF_LABELS, "labels must be in 0..5");
      labels_[f] = static_cast<unsigned char>(l);
    }
    analyse();
  }

  /// re-reads the vertex positions (after the mesh geometry changed; the connectivity must be the same).
  void update_geometry()
  {
    for(std::size_t v = 0; v < topo_.nv; ++v)
    {
      const auto& p = get(vpm_, vertices_[v]);
      topo_.points[v] = {{CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())}};
    }
    topo_.compute_geometry();
    for(std::size_t c = 0; c < chart_label_.size(); ++c)
    {
      chart_area_[c] = 0.;
      for(std::size_t f : chart_faces(c))
        chart_area_[c] += topo_.face_areas[f];
    }
  }
  /// @}

  /// \name Mesh (cached, index based)
  /// @{

  /// returns the mesh.
  const TriangleMesh& mesh() const { return *tm_; }
  /// returns the number of faces.
  std::size_t number_of_faces() const { return topo_.nf; }
  /// returns the number of vertices.
  std::size_t number_of_vertices() const { return topo_.nv; }
  /// returns the number of halfedges (`3 * number_of_faces()`).
  std::size_t number_of_halfedges() const { return 3 * topo_.nf; }
  /// returns the face of index `f`.
  face_descriptor face(std::size_t f) const { return faces_[f]; }
  /// returns the vertex of index `v`.
  vertex_descriptor vertex(std::size_t v) const { return vertices_[v]; }
  /// returns the mesh halfedge of index `h`.
  halfedge_descriptor halfedge(std::size_t h) const { return halfedges_[h]; }
  /// returns the index of the face on the left of halfedge `h`.
  std::size_t halfedge_face(std::size_t h) const { return topo_.face(h); }
  /// returns the index of the source vertex of halfedge `h`.
  std::size_t halfedge_source(std::size_t h) const { return topo_.source(h); }
  /// returns the index of the target vertex of halfedge `h`.
  std::size_t halfedge_target(std::size_t h) const { return topo_.target(h); }
  /// returns the index of the opposite halfedge of `h`.
  std::size_t halfedge_opposite(std::size_t h) const { return topo_.opposite(h); }
  /// returns the index of the next halfedge of `h` in its face.
  std::size_t halfedge_next(std::size_t h) const { return topo_.next(h); }
  /// returns the position of vertex `v` (as doubles, read at construction or by `update_geometry()`).
  const std::array<double, 3>& point(std::size_t v) const { return topo_.points[v]; }
  /// returns the area of face `f`.
  double face_area(std::size_t f) const { return topo_.face_areas[f]; }
  /// returns the mean edge length of the mesh.
  double mean_edge_length() const { return topo_.mean_edge_length; }
  /// returns the halfedges whose target is `v`, in cyclic order around `v`.
  Index_range incoming_halfedges(std::size_t v) const
  {
    return Index_range(topo_.ring_halfedges.data() + topo_.ring_offsets[v],
                       topo_.ring_halfedges.data() + topo_.ring_offsets[v + 1]);
  }
  /// @}

  /// \name Labels and charts
  /// @{

  /// returns the label of face `f` in the last analysed labeling.
  std::size_t label(std::size_t f) const { return labels_[f]; }
  /// returns the number of charts.
  std::size_t number_of_charts() const { return chart_label_.size(); }
  /// returns the chart of face `f`.
  std::size_t face_chart(std::size_t f) const { return face_chart_[f]; }
  /// returns the chart of every face, indexed by face index.
  const std::vector<std::size_t>& face_charts() const { return face_chart_; }
  /// returns the label of chart `c`.
  std::size_t chart_label(std::size_t c) const { return chart_label_[c]; }
  /// returns the area of chart `c`.
  double chart_area(std::size_t c) const { return chart_area_[c]; }
  /// returns the faces of chart `c`.
  Index_range chart_faces(std::size_t c) const { return range(chart_faces_, chart_face_offsets_, c); }
  /// returns the number of faces of chart `c`.
  std::size_t chart_number_of_faces(std::size_t c) const { return chart_face_offsets_[c + 1] - chart_face_offsets_[c]; }
  /// returns the distinct charts sharing at least one edge with chart `c`, sorted.
  Index_range chart_neighbors(std::size_t c) const { return range(chart_neighbors_, chart_neighbor_offsets_, c); }
  /// returns the boundaries of chart `c` (as left or right chart), sorted by boundary index.
  Index_range chart_boundaries(std::size_t c) const { return range(chart_boundaries_, chart_boundary_offsets_, c); }
  /// returns the number of boundaries (sides) of chart `c`.
  std::size_t chart_number_of_boundaries(std::size_t c) const { return chart_boundaries(c).size(); }
  /// returns the boundary loops of chart `c` (indices for `loop_halfedges()`): 1 for a disk, 2 for an annulus, ...
  Index_range chart_loops(std::size_t c) const { return range(chart_loops_, chart_loop_offsets_, c); }
  /// returns the number of boundary loops of chart `c` (0 when `c` covers the whole surface).
  std::size_t chart_number_of_boundary_loops(std::size_t c) const { return chart_loops(c).size(); }
  /// @}

  /// \name Chart boundary loops
  /// @{

  /// returns the number of chart boundary loops (over all charts).
  std::size_t number_of_loops() const { return loop_chart_.size(); }
  /// returns the chart whose boundary loop `l` is.
  std::size_t loop_chart(std::size_t l) const { return loop_chart_[l]; }
  /// returns the halfedges of loop `l` in order; their faces belong to `loop_chart(l)`, which lies on their left.
  Index_range loop_halfedges(std::size_t l) const { return range(loop_halfedges_, loop_offsets_, l); }
  /// @}

  /// \name Boundaries
  /// @{

  /// returns the number of boundaries (chains between corners and corner-free loops).
  std::size_t number_of_boundaries() const { return boundary_left_.size(); }
  /// returns the ordered halfedges of boundary `b`; the target of each is the source of the next.
  Index_range boundary_halfedges(std::size_t b) const { return range(boundary_halfedges_, boundary_offsets_, b); }
  /// returns the position of the first halfedge of boundary `b` in the concatenation of all boundaries' halfedges.
  std::size_t boundary_offset(std::size_t b) const { return boundary_offsets_[b]; }
  /// returns the left chart of boundary `b` (the chart of its halfedges' faces).
  std::size_t boundary_left_chart(std::size_t b) const { return boundary_left_[b]; }
  /// returns the right chart of boundary `b`.
  std::size_t boundary_right_chart(std::size_t b) const { return boundary_right_[b]; }
  /// returns `true` if boundary `b` is a closed loop without corner.
  bool boundary_is_loop(std::size_t b) const { return boundary_is_loop_[b] != 0; }
  /// returns the corner at which boundary `b` starts, or `NONE` for a corner-free loop.
  std::size_t boundary_source_corner(std::size_t b) const
  {
    return boundary_is_loop(b) ? NONE : topo_.source(boundary_halfedges_[boundary_offsets_[b]]);
  }
  /// returns the corner at which boundary `b` ends, or `NONE` for a corner-free loop.
  std::size_t boundary_target_corner(std::size_t b) const
  {
    return boundary_is_loop(b) ? NONE : topo_.target(boundary_halfedges_[boundary_offsets_[b + 1] - 1]);
  }
  /// returns `true` if the two charts of boundary `b` have opposite labels.
  bool boundary_has_opposite_labels(std::size_t b) const
  {
    return are_opposite_labels(chart_label_[boundary_left_[b]], chart_label_[boundary_right_[b]]);
  }
  /// returns the boundary containing halfedge `h` or its opposite, or `NONE` if `h` is inside a chart.
  std::size_t halfedge_boundary(std::size_t h) const { return halfedge_boundary_[h]; }
  /// returns `true` if the two faces of halfedge `h` belong to different charts.
  bool is_boundary_halfedge(std::size_t h) const
  {
    return face_chart_[topo_.face(h)] != face_chart_[topo_.adjacent_face[h]];
  }
  /// @}

  /// \name Corners and validity
  /// @{

  /// returns the number of chart sectors around vertex `v` (1 inside a chart, 2 on a boundary, 3 or more at a corner).
  std::size_t vertex_valence(std::size_t v) const { return valence_[v]; }
  /// returns `true` if `v` is a corner.
  bool is_corner(std::size_t v) const { return valence_[v] >= 3; }
  /// returns the corners (vertex indices), in increasing order.
  const std::vector<std::size_t>& corners() const { return corners_; }
  /// returns the number of corners.
  std::size_t number_of_corners() const { return corners_.size(); }
  /// returns the vertices around which two faces carry opposite labels, in increasing order.
  const std::vector<std::size_t>& opposite_label_vertices() const { return opposite_vertices_; }
  /// returns `true` if chart `c` has fewer than 4 distinct neighbouring charts.
  bool chart_has_few_neighbors(std::size_t c) const { return chart_neighbors(c).size() < 4; }
  /// returns the validity verdict of the last analysed labeling.
  const Segmentation_validity& validity() const { return validity_; }
  /// returns `true` if the last analysed labeling is valid.
  bool is_valid() const { return validity_.valid; }
  /// @}

private:
  static Index_range range(const std::vector<std::size_t>& data, const std::vector<std::size_t>& offsets, std::size_t i)
  {
    return Index_range(data.data() + offsets[i], data.data() + offsets[i + 1]);
  }

  void build()
  {
    internal::build_index_topology(topo_, *tm_, vpm_, CGAL::get_initialized_face_index_map(*tm_),
                                   CGAL::get_initialized_vertex_index_map(*tm_), faces_, vertices_, halfedges_);
  }

  std::size_t hchart(std::size_t h) const { return face_chart_[topo_.face(h)]; }

  // the next halfedge along the boundary of the chart of face(h) (same chart on the left), leaving
  // target(h); filled for every boundary halfedge by the vertex pass of analyse()
  std::size_t next_on_chart_boundary(std::size_t h) const { return next_boundary_[h]; }

  void analyse()
  {
    const std::size_t nf = topo_.nf, nv = topo_.nv, nh = 3 * nf;

    // --- charts: flood fill through edges of equal label
    face_chart_.assign(nf, NONE);
    chart_label_.clear();
    chart_area_.clear();
    for(std::size_t seed = 0; seed < nf; ++seed)
    {
      if(face_chart_[seed] != NONE)
        continue;
      const std::size_t c = chart_label_.size();
      const unsigned char l = labels_[seed];
      chart_label_.push_back(l);
      double area = 0.;
      stack_.clear();
      stack_.push_back(seed);
      face_chart_[seed] = c;
      while(!stack_.empty())
      {
        const std::size_t f = stack_.back();
        stack_.pop_back();
        area += topo_.face_areas[f];
        for(std::size_t k = 0; k < 3; ++k)
        {
          const std::size_t g = topo_.adjacent_face[3 * f + k];
          if(face_chart_[g] == NONE && labels_[g] == l)
          {
            face_chart_[g] = c;
            stack_.push_back(g);
          }
        }
      }
      chart_area_.push_back(area);
    }
    const std::size_t nc = chart_label_.size();
    counting_sort(face_chart_, nc, chart_face_offsets_, chart_faces_);

    // --- vertices: sectors, corners, opposite labels in one-rings
    validity_ = Segmentation_validity();
    valence_.resize(nv);
    next_boundary_.resize(nh);
    corners_.clear();
    opposite_vertices_.clear();
    std::size_t vertex_opposite_pairs = 0; // edge pairs are counted at both ends
    for(std::size_t v = 0; v < nv; ++v)
    {
      const std::size_t* b = topo_.ring_faces.data() + topo_.ring_offsets[v];
      const std::size_t n = topo_.ring_offsets[v + 1] - topo_.ring_offsets[v];
      std::size_t changes = 0;
      std::array<std::size_t, NUMBER_OF_LABELS> count{{0, 0, 0, 0, 0, 0}};
      unsigned char previous = labels_[b[n - 1]];
      for(std::size_t i = 0; i < n; ++i)
      {
        const unsigned char l = labels_[b[i]];
        ++count[l];
        changes += (l != previous) ? 1 : 0;
        previous = l;
      }
      valence_[v] = changes == 0 ? 1 : changes;
      if(changes > 0)
      {
        // Around v, incoming halfedge h_i lies in face f_i and its opposite in f_{i-1}: it is on a
        // chart boundary iff the labels of f_{i-1} and f_i differ. The sector starting at such an
        // i ends at the first j >= i with label(f_j) != label(f_{j+1}), and the boundary of the
        // chart continues with next(h_j), which leaves v between f_j and f_{j+1}.
        const std::size_t* hr = topo_.ring_halfedges.data() + topo_.ring_offsets[v];
        std::size_t i0 = 0;
        while(labels_[b[i0]] == labels_[b[i0 == 0 ? n - 1 : i0 - 1]])
          ++i0;
        std::size_t sector_start = i0;
        for(std::size_t k = 0; k < n; ++k)
        {
          const std::size_t i = (i0 + k) % n, j = (i + 1 == n) ? 0 : i + 1;
          if(labels_[b[i]] != labels_[b[j]])
          {
            next_boundary_[hr[sector_start]] = topo_.next(hr[i]);
            sector_start = j;
          }
        }
      }
      if(changes >= 3)
        corners_.push_back(v);
      const std::size_t pairs = count[0] * count[1] + count[2] * count[3] + count[4] * count[5];
      if(pairs > 0)
      {
        opposite_vertices_.push_back(v);
        vertex_opposite_pairs += pairs;
      }
    }

    // --- boundaries: chains from corner to corner, then corner-free loops
    halfedge_boundary_.assign(nh, NONE);
    boundary_halfedges_.clear();
    boundary_offsets_.assign(1, 0);
    boundary_left_.clear();
    boundary_right_.clear();
    boundary_is_loop_.clear();
    for(std::size_t v : corners_)
    {
      for(std::size_t hi : incoming_halfedges(v))
      {
        const std::size_t g = topo_.next(hi); // leaves v
        if(halfedge_boundary_[g] == NONE && is_canonical_boundary(g))
          trace_boundary(g, false);
      }
    }
    for(std::size_t h = 0; h < nh; ++h)
      if(halfedge_boundary_[h] == NONE && is_canonical_boundary(h))
        trace_boundary(h, true);
    const std::size_t nb = boundary_left_.size();

    // --- per-chart boundary loops
    loop_mark_.assign(nh, 0);
    loop_halfedges_.clear();
    loop_offsets_.assign(1, 0);
    loop_chart_.clear();
    for(std::size_t h = 0; h < nh; ++h)
    {
      if(loop_mark_[h] || !is_boundary_halfedge(h))
        continue;
      std::size_t g = h;
      do
      {
        CGAL_assertion(!loop_mark_[g]);
        loop_mark_[g] = 1;
        loop_halfedges_.push_back(g);
        g = next_on_chart_boundary(g);
      } while(g != h);
      loop_chart_.push_back(hchart(h));
      loop_offsets_.push_back(loop_halfedges_.size());
    }
    counting_sort(loop_chart_, nc, chart_loop_offsets_, chart_loops_);

    // --- chart -> boundaries and neighbours
    chart_boundary_offsets_.assign(nc + 1, 0);
    for(std::size_t b = 0; b < nb; ++b)
    {
      ++chart_boundary_offsets_[boundary_left_[b] + 1];
      ++chart_boundary_offsets_[boundary_right_[b] + 1];
    }
    for(std::size_t c = 0; c < nc; ++c)
      chart_boundary_offsets_[c + 1] += chart_boundary_offsets_[c];
    chart_boundaries_.resize(2 * nb);
    cursor_.assign(chart_boundary_offsets_.begin(), chart_boundary_offsets_.end() - 1);
    for(std::size_t b = 0; b < nb; ++b)
    {
      chart_boundaries_[cursor_[boundary_left_[b]]++] = b;
      chart_boundaries_[cursor_[boundary_right_[b]]++] = b;
    }
    chart_neighbors_.clear();
    chart_neighbor_offsets_.assign(1, 0);
    for(std::size_t c = 0; c < nc; ++c)
    {
      const std::size_t first = chart_neighbors_.size();
      for(std::size_t b : chart_boundaries(c))
        chart_neighbors_.push_back(boundary_left_[b] == c ? boundary_right_[b] : boundary_left_[b]);
      std::sort(chart_neighbors_.begin() + first, chart_neighbors_.end());
      chart_neighbors_.erase(std::unique(chart_neighbors_.begin() + first, chart_neighbors_.end()), chart_neighbors_.end());
      chart_neighbor_offsets_.push_back(chart_neighbors_.size());
    }

    // --- validity
    std::size_t edge_opposite = 0;
    if(vertex_opposite_pairs > 0)
      for(std::size_t h = 0; h < nh; ++h)
        if(are_opposite_labels(labels_[topo_.face(h)], labels_[topo_.adjacent_face[h]]) && h < topo_.opposite(h))
          ++edge_opposite;
    validity_.opposite_edge_adjacencies = edge_opposite;
    // a pair sharing an edge shares two vertices: it was counted twice in vertex_opposite_pairs
    validity_.opposite_adjacencies = vertex_opposite_pairs - edge_opposite;
    for(std::size_t c = 0; c < nc; ++c)
      if(chart_has_few_neighbors(c))
        ++validity_.charts_with_few_neighbors;
    for(std::size_t v : corners_)
    {
      ++validity_.corner_valence_histogram[valence_[v]];
      if(valence_[v] != 3)
        ++validity_.invalid_corners;
    }
    for(std::size_t b = 0; b < nb; ++b)
      if(boundary_is_loop_[b])
        ++validity_.corner_free_loops;
    validity_.valid = validity_.opposite_adjacencies == 0 && validity_.charts_with_few_neighbors == 0 &&
                      validity_.invalid_corners == 0 && validity_.corner_free_loops == 0;
  }

  // a boundary halfedge is stored in the orientation whose face is in the smaller chart
  bool is_canonical_boundary(std::size_t h) const { return hchart(h) < face_chart_[topo_.adjacent_face[h]]; }

  void trace_boundary(std::size_t h, bool loop)
  {
    const std::size_t b = boundary_left_.size();
    const std::size_t left = hchart(h), right = hchart(topo_.opposite(h));
    std::size_t g = h;
    for(;;)
    {
      CGAL_assertion(halfedge_boundary_[g] == NONE);
      CGAL_assertion(hchart(g) == left && hchart(topo_.opposite(g)) == right);
      halfedge_boundary_[g] = b;
      halfedge_boundary_[topo_.opposite(g)] = b;
      boundary_halfedges_.push_back(g);
      CGAL_assertion(!loop || valence_[topo_.target(g)] == 2);
      if(!loop && valence_[topo_.target(g)] >= 3)
        break;
      g = next_on_chart_boundary(g);
      if(loop && g == h)
        break;
    }
    boundary_left_.push_back(left);
    boundary_right_.push_back(right);
    boundary_is_loop_.push_back(loop ? 1 : 0);
    boundary_offsets_.push_back(boundary_halfedges_.size());
  }

  // groups the indices 0..keys.size()-1 by key (stable), CSR layout
  void counting_sort(const std::vector<std::size_t>& keys, std::size_t n, std::vector<std::size_t>& offsets,
                     std::vector<std::size_t>& data)
  {
    offsets.assign(n + 1, 0);
    for(std::size_t k : keys)
      ++offsets[k + 1];
    for(std::size_t i = 0; i < n; ++i)
      offsets[i + 1] += offsets[i];
    data.resize(keys.size());
    cursor_.assign(offsets.begin(), offsets.end() - 1);
    for(std::size_t i = 0; i < keys.size(); ++i)
      data[cursor_[keys[i]]++] = i;
  }

  const TriangleMesh* tm_;
  Vertex_point_map vpm_;
  internal::Index_topology topo_;
  std::vector<face_descriptor> faces_;
  std::vector<vertex_descriptor> vertices_;
  std::vector<halfedge_descriptor> halfedges_;

  std::vector<unsigned char> labels_;
  std::vector<std::size_t> face_chart_, chart_label_, chart_face_offsets_, chart_faces_;
  std::vector<double> chart_area_;
  std::vector<std::size_t> valence_, corners_, opposite_vertices_;
  std::vector<std::size_t> halfedge_boundary_, boundary_halfedges_, boundary_offsets_, boundary_left_, boundary_right_;
  std::vector<unsigned char> boundary_is_loop_, loop_mark_;
  std::vector<std::size_t> loop_halfedges_, loop_offsets_, loop_chart_, chart_loop_offsets_, chart_loops_;
  std::vector<std::size_t> chart_boundary_offsets_, chart_boundaries_, chart_neighbor_offsets_, chart_neighbors_;
  std::vector<std::size_t> next_boundary_, stack_, cursor_;
  Segmentation_validity validity_;
};

} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_SEGMENTATION_H
