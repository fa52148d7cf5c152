// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team

#ifndef CGAL_POLYCUBE_READ_INPUT_MESH_H
#define CGAL_POLYCUBE_READ_INPUT_MESH_H

#include <CGAL/Polycube/internal/union_find.h>
#include <CGAL/Polycube/internal/input_prescan.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Kernel_traits.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/IO/OBJ.h>
#include <CGAL/IO/OFF.h>
#include <CGAL/IO/PLY.h>
#include <CGAL/IO/STL.h>
#include <CGAL/Polygon_mesh_processing/manifoldness.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/shape_predicates.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Bbox_3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <map>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>
#include <sys/stat.h>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

namespace CGAL {
namespace Polycube {

/*!
 * \ingroup PkgPolycubeRef
 * What `read_input_mesh()`, `make_input_mesh()` and `check_input_mesh()` found out about an input
 * surface: its size after repairs, its topology, and the repairs and warnings, one sentence each.
 */
struct Input_report
{
  std::string path;                   ///< the file read (empty for in-memory input)
  std::string format;                 ///< "OFF", "OBJ", "PLY", "STL", or empty for in-memory input
  std::size_t vertices = 0;           ///< number of vertices after repairs
  std::size_t faces = 0;              ///< number of triangles after repairs
  std::size_t input_vertices = 0;     ///< number of points as read (before repairs)
  std::size_t input_faces = 0;        ///< number of polygons as read (before repairs)
  std::size_t components = 0;         ///< number of connected components (1 on success)
  int genus = 0;                      ///< genus, from the Euler characteristic of the closed connected surface
  double bbox_diagonal = 0;           ///< length of the diagonal of the axis-aligned bounding box
  double volume = 0;                  ///< enclosed volume (positive: the surface is oriented outward)
  std::vector<std::string> repairs;   ///< repairs applied, e.g. "triangulated 6 polygons into 12 triangles"
  std::vector<std::string> warnings;  ///< e.g. "mesh self-intersects (first pair: faces 3 and 17)"
};

/*!
 * \ingroup PkgPolycubeRef
 * The exception thrown for an input that cannot be used. `what()` is one line that starts with
 * the problem and says where it is (counts, first offending face or vertex index); `kind()` tells
 * the problem to a program.
 */
class Input_error : public std::runtime_error
{
public:
  /// the kinds of problems
  enum Kind
  {
    OTHER = 0,              ///< anything else (e.g. an exception from a CGAL reader)
    CANNOT_OPEN,            ///< missing or unreadable file
    EMPTY,                  ///< no vertex or no face
    UNSUPPORTED_FORMAT,     ///< unknown file extension
    MALFORMED,              ///< the file is not valid in its format
    TRUNCATED,              ///< the file ends before the elements its header announces
    HEADER_COUNTS,          ///< the header claims more elements than the file can hold
    INDEX_OUT_OF_RANGE,     ///< a face refers to a vertex that does not exist
    NON_FINITE,             ///< a coordinate is NaN or infinite
    BAD_FACE,               ///< a face with fewer than 3 distinct vertices that cannot be dropped
    NOT_TRIANGULATED,       ///< `check_input_mesh()` only: a face is not a triangle
    NOT_CLOSED,             ///< boundary edges
    NON_MANIFOLD_EDGE,      ///< an edge shared by more than two faces
    NON_MANIFOLD_VERTEX,    ///< the faces around a vertex form several fans
    NOT_ORIENTABLE,         ///< no consistent orientation exists
    DEGENERATE_FACES,       ///< zero-area faces that cannot be removed
    SEVERAL_COMPONENTS,     ///< more than one connected component
    TOO_COARSE,             ///< fewer than 12 triangles
    ZERO_VOLUME,            ///< the closed surface encloses no volume
    INWARD_ORIENTED         ///< `check_input_mesh()` only: negative signed volume
  };

  using std::runtime_error::runtime_error;

  /// builds an error of kind `k` with message `what`.
  Input_error(Kind k, const std::string& what) : std::runtime_error(what), m_kind(k) {}

  /// returns the kind of problem.
  Kind kind() const { return m_kind; }

private:
  Kind m_kind = OTHER;
};

/// \cond SKIP_IN_MANUAL
namespace internal {

typedef CGAL::Exact_predicates_inexact_constructions_kernel Input_kernel;
typedef Input_kernel::Point_3 Input_point;
typedef std::vector<std::size_t> Input_polygon;

[[noreturn]] inline void input_fail(Input_error::Kind k, const std::string& msg) { throw Input_error(k, msg); }

inline std::string plural(std::size_t n, const char* one, const char* many)
{
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

template <class T>
auto collect_garbage_if_any(T& tm, int) -> decltype(tm.collect_garbage(), void()) { tm.collect_garbage(); }
template <class T>
void collect_garbage_if_any(T&, long) {}

template <class T>
auto coordinate(const T& p, int i, int) -> decltype(CGAL::to_double(p.x())) { return i == 0 ? CGAL::to_double(p.x()) : (i == 1 ? CGAL::to_double(p.y()) : CGAL::to_double(p.z())); }
template <class T>
double coordinate(const T& p, int i, long) { return static_cast<double>(p[i]); }

inline std::pair<std::size_t, std::size_t> undirected_edge(std::size_t a, std::size_t b)
{
  return a < b ? std::make_pair(a, b) : std::make_pair(b, a);
}

struct Pair_hash
{
  std::size_t operator()(const std::pair<std::size_t, std::size_t>& p) const
  {
    return std::hash<std::size_t>()(p.first * 0x9E3779B97F4A7C15ull ^ p.second);
  }
};


// For each undirected edge, the (polygon, position) pairs using it.
struct Edge_use { std::size_t poly, pos; };
typedef std::unordered_map<std::pair<std::size_t, std::size_t>, std::vector<Edge_use>, Pair_hash> Edge_table;

inline Edge_table make_edge_table(const std::vector<Input_polygon>& polys)
{
  Edge_table table;
  table.reserve(2 * polys.size());
  for(std::size_t f = 0; f < polys.size(); ++f)
    for(std::size_t j = 0, n = polys[f].size(); j < n; ++j)
      table[undirected_edge(polys[f][j], polys[f][(j + 1) % n])].push_back(Edge_use{f, j});
  return table;
}

// Checks that every edge has exactly two faces; `orig` maps a polygon to its input face index.
inline void check_closed_edge_manifold(const Edge_table& table,
                                       const std::vector<std::size_t>& orig, const std::string& context)
{
  std::size_t boundary = 0, nm = 0;
  const std::pair<const std::pair<std::size_t, std::size_t>, std::vector<Edge_use> >* first_b = nullptr;
  const std::pair<const std::pair<std::size_t, std::size_t>, std::vector<Edge_use> >* first_nm = nullptr;
  std::size_t first_b_face = std::size_t(-1), first_nm_face = std::size_t(-1);
  for(const auto& e : table)
  {
    std::size_t fmin = std::size_t(-1);
    for(const Edge_use& u : e.second) fmin = (std::min)(fmin, orig[u.poly]);
    if(e.second.size() == 1) { ++boundary; if(fmin < first_b_face) { first_b_face = fmin; first_b = &e; } }
    else if(e.second.size() > 2) { ++nm; if(fmin < first_nm_face) { first_nm_face = fmin; first_nm = &e; } }
  }
  if(nm > 0)
  {
    std::ostringstream os;
    os << "non-manifold edge: " << plural(nm, "edge is", "edges are") << " shared by more than two faces (first: edge "
       << first_nm->first.first << "-" << first_nm->first.second << " shared by "
       << first_nm->second.size() << " faces:";
    std::vector<std::size_t> fs;
    for(const Edge_use& u : first_nm->second) fs.push_back(orig[u.poly]);
    std::sort(fs.begin(), fs.end());
    for(std::size_t i = 0; i < fs.size() && i < 6; ++i) os << " " << fs[i];
    os << ")" << context;
    input_fail(Input_error::NON_MANIFOLD_EDGE, os.str());
  }
  if(boundary > 0)
  {
    std::ostringstream os;
    os << "surface is not closed: " << plural(boundary, "boundary edge", "boundary edges") << " (first: edge "
       << first_b->first.first << "-" << first_b->first.second << " of face " << first_b_face << ")" << context;
    input_fail(Input_error::NOT_CLOSED, os.str());
  }
}

// Checks that the faces around each vertex form a single fan (the soup is closed and edge-manifold).
inline void check_vertex_manifold(const std::vector<Input_polygon>& polys, const Edge_table& table,
                                  std::size_t nb_points, const std::string& context)
{
  // one node per polygon corner
  std::vector<std::size_t> corner_base(polys.size() + 1, 0);
  for(std::size_t f = 0; f < polys.size(); ++f) corner_base[f + 1] = corner_base[f] + polys[f].size();
  Union_find uf(corner_base.back());
  for(const auto& e : table)
  {
    if(e.second.size() != 2) continue;
    const Edge_use& u = e.second[0];
    const Edge_use& w = e.second[1];
    const std::size_t nu = polys[u.poly].size(), nw = polys[w.poly].size();
    // corners of u at positions pos (vertex a) and pos+1 (vertex b); find the same vertices in w
    for(std::size_t k = 0; k < 2; ++k)
    {
      const std::size_t cu = (u.pos + k) % nu;
      const std::size_t v = polys[u.poly][cu];
      const std::size_t cw = (polys[w.poly][w.pos] == v) ? w.pos : (w.pos + 1) % nw;
      uf.unite(corner_base[u.poly] + cu, corner_base[w.poly] + cw);
    }
  }
  std::vector<std::size_t> root(nb_points, std::size_t(-1));
  for(std::size_t f = 0; f < polys.size(); ++f)
    for(std::size_t j = 0; j < polys[f].size(); ++j)
    {
      const std::size_t v = polys[f][j];
      const std::size_t r = uf.find(corner_base[f] + j);
      if(root[v] == std::size_t(-1)) root[v] = r;
      else if(root[v] != r)
      {
        // count the distinct roots of v (rarely needed: only for the message)
        std::vector<std::size_t> rs;
        for(std::size_t g = 0; g < polys.size(); ++g)
          for(std::size_t i = 0; i < polys[g].size(); ++i)
            if(polys[g][i] == v) rs.push_back(uf.find(corner_base[g] + i));
        std::sort(rs.begin(), rs.end());
        const std::size_t nb = std::size_t(std::unique(rs.begin(), rs.end()) - rs.begin());
        input_fail(Input_error::NON_MANIFOLD_VERTEX,
                   "non-manifold vertex: the faces around vertex " + std::to_string(v) + " form "
                   + std::to_string(nb) + " separate fans (first seen at face " + std::to_string(f) + ")"
                   + context);
      }
    }
}

// Makes the orientation of each connected set of polygons consistent; returns the number of flipped
// polygons and the first one (input index). Throws if no consistent orientation exists.
inline std::size_t orient_consistently(std::vector<Input_polygon>& polys, const Edge_table& table,
                                       const std::vector<std::size_t>& orig, std::size_t& first_flipped,
                                       std::vector<std::size_t>& component, std::size_t& nb_components)
{
  const std::size_t n = polys.size();
  std::vector<int> flip(n, -1);
  component.assign(n, std::size_t(-1));
  nb_components = 0;
  std::size_t total = 0;
  first_flipped = std::size_t(-1);
  std::vector<std::size_t> stack, members;
  for(std::size_t s = 0; s < n; ++s)
  {
    if(flip[s] != -1) continue;
    members.clear();
    flip[s] = 0;
    component[s] = nb_components;
    stack.push_back(s);
    while(!stack.empty())
    {
      const std::size_t f = stack.back();
      stack.pop_back();
      members.push_back(f);
      const std::size_t m = polys[f].size();
      for(std::size_t j = 0; j < m; ++j)
      {
        const std::size_t a = polys[f][j], b = polys[f][(j + 1) % m];
        const auto it = table.find(undirected_edge(a, b));
        for(const Edge_use& u : it->second)
        {
          if(u.poly == f) continue;
          // same direction in both polygons -> they need opposite flips
          const bool same_dir = (polys[u.poly][u.pos] == a);
          const int wanted = same_dir ? 1 - flip[f] : flip[f];
          if(flip[u.poly] == -1)
          {
            flip[u.poly] = wanted;
            component[u.poly] = nb_components;
            stack.push_back(u.poly);
          }
          else if(flip[u.poly] != wanted)
            input_fail(Input_error::NOT_ORIENTABLE,
                       "surface is not orientable: faces " + std::to_string(orig[f]) + " and "
                       + std::to_string(orig[u.poly]) + " cannot be oriented consistently across edge "
                       + std::to_string(a) + "-" + std::to_string(b));
        }
      }
    }
    std::size_t flipped = 0;
    for(std::size_t f : members) flipped += std::size_t(flip[f]);
    if(2 * flipped > members.size()) // keep the majority orientation
    {
      for(std::size_t f : members) flip[f] = 1 - flip[f];
      flipped = members.size() - flipped;
    }
    total += flipped;
    ++nb_components;
  }
  for(std::size_t f = 0; f < n; ++f)
    if(flip[f] == 1)
    {
      std::reverse(polys[f].begin(), polys[f].end());
      first_flipped = (std::min)(first_flipped, orig[f]);
    }
  return total;
}

inline double signed_volume(const std::vector<Input_point>& pts, const std::vector<Input_polygon>& polys,
                            const Input_point& ref)
{
  double v = 0;
  for(const Input_polygon& p : polys)
    for(std::size_t j = 1; j + 1 < p.size(); ++j)
    {
      const Input_kernel::Vector_3 a = pts[p[0]] - ref, b = pts[p[j]] - ref, c = pts[p[j + 1]] - ref;
      v += CGAL::scalar_product(a, CGAL::cross_product(b, c));
    }
  return v / 6.;
}

// returns true if all points lie in one plane (or on a line, or are equal)
inline bool all_coplanar(const std::vector<Input_point>& pts)
{
  if(pts.size() < 4) return true;
  std::size_t i1 = std::size_t(-1), i2 = std::size_t(-1);
  for(std::size_t i = 1; i < pts.size(); ++i)
    if(pts[i] != pts[0]) { i1 = i; break; }
  if(i1 == std::size_t(-1)) return true;
  for(std::size_t i = i1 + 1; i < pts.size(); ++i)
    if(!CGAL::collinear(pts[0], pts[i1], pts[i])) { i2 = i; break; }
  if(i2 == std::size_t(-1)) return true;
  for(const Input_point& p : pts)
    if(!CGAL::coplanar(pts[0], pts[i1], pts[i2], p)) return false;
  return true;
}

// removes the points that no polygon uses; returns how many were removed
inline std::size_t remove_unreferenced_points(std::vector<Input_point>& pts, std::vector<Input_polygon>& polys)
{
  std::vector<std::size_t> new_index(pts.size(), std::size_t(-1));
  for(const Input_polygon& p : polys)
    for(std::size_t v : p) new_index[v] = 0;
  std::size_t next = 0;
  std::vector<Input_point> kept;
  kept.reserve(pts.size());
  for(std::size_t i = 0; i < pts.size(); ++i)
    if(new_index[i] == 0) { new_index[i] = next++; kept.push_back(pts[i]); }
  const std::size_t removed = pts.size() - kept.size();
  if(removed == 0) return 0;
  for(Input_polygon& p : polys)
    for(std::size_t& v : p) v = new_index[v];
  pts.swap(kept);
  return removed;
}

// triangulates one polygon (> 3 vertices), triangles in the polygon's orientation
inline void triangulate_polygon(const std::vector<Input_point>& pts, const Input_polygon& poly,
                                std::vector<Input_polygon>& out)
{
  const std::size_t n = poly.size();
  std::vector<CGAL::Triple<int, int, int> > tris;
  if(n <= 100) // larger polygons: fan (hole filling is cubic in n)
  {
    std::vector<Input_point> polyline;
    for(std::size_t v : poly) polyline.push_back(pts[v]);
    try
    {
      CGAL::Polygon_mesh_processing::triangulate_hole_polyline(polyline, std::back_inserter(tris));
    }
    catch(...) { tris.clear(); }
  }
  if(tris.size() != n - 2)
  {
    tris.clear();
    for(std::size_t j = 1; j + 1 < n; ++j) tris.push_back(CGAL::make_triple(0, int(j), int(j + 1)));
  }
  for(const auto& t : tris)
  {
    // a triangle of a polygon triangulation without Steiner points follows the polygon's
    // orientation when its corners are in increasing order
    std::array<int, 3> c = {{t.first, t.second, t.third}};
    std::sort(c.begin(), c.end());
    out.push_back(Input_polygon{poly[std::size_t(c[0])], poly[std::size_t(c[1])], poly[std::size_t(c[2])]});
  }
}

struct Stop_at_first_pair {};
template <class FD>
struct First_pair_output
{
  std::pair<FD, FD>* result;
  First_pair_output& operator*() { return *this; }
  First_pair_output& operator++() { return *this; }
  First_pair_output operator++(int) { return *this; }
  First_pair_output& operator=(const std::pair<FD, FD>& p) { *result = p; throw Stop_at_first_pair(); }
};

template <class TriangleMesh>
typename boost::property_map<TriangleMesh, CGAL::vertex_point_t>::const_type const_vpm(const TriangleMesh& tm)
{
  return get(CGAL::vertex_point, tm);
}

} // namespace internal
/// \endcond

/*!
 * \ingroup PkgPolycubeRef
 * checks, without repairing anything, that `tm` is a surface the Polycube pipeline accepts, and
 * fills `report` (`vertices`, `faces`, `components`, `genus`, `bbox_diagonal`, `volume`; a
 * self-intersection is added to `report.warnings`).
 *
 * The surface must be a non-empty triangle mesh with finite coordinates, closed, manifold (no
 * non-manifold vertex), without degenerate (zero-area) faces, made of one connected component of at
 * least 12 triangles, oriented outward (positive enclosed volume).
 *
 * \tparam TriangleMesh a model of `FaceListGraph` and `HalfedgeListGraph` with an internal point
 *         property map; `CGAL::Surface_mesh` is the reference model.
 *
 * \throws Input_error with a one-line message naming the first problem found and where it is.
 */
template <class TriangleMesh>
void check_input_mesh(const TriangleMesh& tm, Input_report& report)
{
  namespace PMP = CGAL::Polygon_mesh_processing;
  typedef boost::graph_traits<TriangleMesh> GT;
  typedef typename GT::face_descriptor face_descriptor;
  typedef typename GT::halfedge_descriptor halfedge_descriptor;
  typedef typename GT::vertex_descriptor vertex_descriptor;

  const auto vpm = internal::const_vpm(tm);
  const auto fim = CGAL::get_initialized_face_index_map(tm);
  const auto vim = CGAL::get_initialized_vertex_index_map(tm);

  const std::size_t nv = std::size_t(std::distance(vertices(tm).begin(), vertices(tm).end()));
  const std::size_t nf = std::size_t(std::distance(faces(tm).begin(), faces(tm).end()));
  report.vertices = nv;
  report.faces = nf;
  if(nf == 0 || nv == 0)
    internal::input_fail(Input_error::EMPTY, "empty mesh: " + internal::plural(nv, "vertex", "vertices")
                                             + " and " + internal::plural(nf, "face", "faces"));

  for(face_descriptor f : faces(tm))
  {
    const std::size_t d = std::size_t(CGAL::halfedges_around_face(halfedge(f, tm), tm).size());
    if(d != 3)
      internal::input_fail(Input_error::NOT_TRIANGULATED,
                           "mesh is not triangulated: face " + std::to_string(get(fim, f)) + " has "
                           + std::to_string(d) + " vertices");
  }

  CGAL::Bbox_3 bb;
  for(vertex_descriptor v : vertices(tm))
  {
    const auto& p = get(vpm, v);
    for(int i = 0; i < 3; ++i)
    {
      const double c = CGAL::to_double(p[i]);
      if(!std::isfinite(c))
        internal::input_fail(Input_error::NON_FINITE,
                             std::string("non-finite coordinate: vertex ") + std::to_string(get(vim, v))
                             + " has a " + (std::isnan(c) ? "NaN" : "infinite") + " coordinate");
    }
    bb += p.bbox();
  }
  report.bbox_diagonal = std::sqrt(CGAL::square(bb.xmax() - bb.xmin()) + CGAL::square(bb.ymax() - bb.ymin())
                                   + CGAL::square(bb.zmax() - bb.zmin()));

  std::size_t nb_border = 0;
  halfedge_descriptor first_border = GT::null_halfedge();
  for(halfedge_descriptor h : halfedges(tm))
    if(is_border(h, tm))
    {
      if(nb_border++ == 0) first_border = h;
    }
  if(nb_border > 0)
    internal::input_fail(Input_error::NOT_CLOSED,
                         "surface is not closed: " + internal::plural(nb_border, "boundary edge", "boundary edges")
                         + " (first: edge " + std::to_string(get(vim, source(first_border, tm))) + "-"
                         + std::to_string(get(vim, target(first_border, tm))) + " of face "
                         + std::to_string(get(fim, face(opposite(first_border, tm), tm))) + ")");

  std::vector<halfedge_descriptor> nm;
  PMP::non_manifold_vertices(tm, std::back_inserter(nm));
  if(!nm.empty())
    internal::input_fail(Input_error::NON_MANIFOLD_VERTEX,
                         "non-manifold vertex: " + internal::plural(nm.size(), "vertex has", "vertices have")
                         + " several fans of faces (first: vertex " + std::to_string(get(vim, target(nm.front(), tm)))
                         + ")");

  std::size_t nb_degenerate = 0, first_degenerate = std::size_t(-1);
  for(face_descriptor f : faces(tm))
    if(PMP::is_degenerate_triangle_face(f, tm))
    {
      ++nb_degenerate;
      first_degenerate = (std::min)(first_degenerate, std::size_t(get(fim, f)));
    }
  if(nb_degenerate > 0)
    internal::input_fail(Input_error::DEGENERATE_FACES,
                         "degenerate faces: " + internal::plural(nb_degenerate, "face has", "faces have")
                         + " zero area (first: face " + std::to_string(first_degenerate) + ")");

  // connected components (through edges)
  std::vector<std::size_t> comp(num_faces(tm), std::size_t(-1));
  std::vector<std::size_t> sizes;
  std::vector<face_descriptor> stack;
  for(face_descriptor s : faces(tm))
  {
    if(comp[get(fim, s)] != std::size_t(-1)) continue;
    const std::size_t c = sizes.size();
    sizes.push_back(0);
    comp[get(fim, s)] = c;
    stack.push_back(s);
    while(!stack.empty())
    {
      face_descriptor f = stack.back();
      stack.pop_back();
      ++sizes[c];
      for(halfedge_descriptor h : CGAL::halfedges_around_face(halfedge(f, tm), tm))
      {
        face_descriptor g = face(opposite(h, tm), tm);
        if(g != GT::null_face() && comp[get(fim, g)] == std::size_t(-1))
        {
          comp[get(fim, g)] = c;
          stack.push_back(g);
        }
      }
    }
  }
  report.components = sizes.size();

  // self-intersection: first pair only
  std::string intersection;
  {
    std::pair<face_descriptor, face_descriptor> first_pair;
    bool found = false;
    try
    {
      PMP::self_intersections(tm, internal::First_pair_output<face_descriptor>{&first_pair});
    }
    catch(const internal::Stop_at_first_pair&) { found = true; }
    if(found)
    {
      std::size_t a = get(fim, first_pair.first), b = get(fim, first_pair.second);
      if(a > b) std::swap(a, b);
      intersection = "first pair: faces " + std::to_string(a) + " and " + std::to_string(b);
    }
  }

  if(sizes.size() > 1)
  {
    std::ostringstream os;
    os << "several components: the mesh has " << sizes.size() << " connected components (";
    for(std::size_t i = 0; i < sizes.size() && i < 8; ++i) os << (i ? ", " : "") << sizes[i];
    if(sizes.size() > 8) os << ", ...";
    os << " faces); one closed connected surface is needed";
    if(!intersection.empty()) os << "; the surface also self-intersects (" << intersection << ")";
    internal::input_fail(Input_error::SEVERAL_COMPONENTS, os.str());
  }

  if(nf < 12)
    internal::input_fail(Input_error::TOO_COARSE,
                         "mesh too coarse: " + internal::plural(nf, "triangle", "triangles")
                         + ", at least 12 are needed to carry six charts (refine it first)");

  const double volume = CGAL::to_double(PMP::volume(tm));
  report.volume = volume;
  const double d3 = report.bbox_diagonal * report.bbox_diagonal * report.bbox_diagonal;
  if(!(std::abs(volume) > 1e-12 * d3))
  {
    std::ostringstream os;
    os << "zero volume: the closed surface encloses a volume of " << volume << " (bounding-box diagonal "
       << report.bbox_diagonal << ")";
    internal::input_fail(Input_error::ZERO_VOLUME, os.str());
  }
  if(volume < 0)
  {
    std::ostringstream os;
    os << "inward oriented: the signed volume is " << volume << " (faces must be oriented outward)";
    internal::input_fail(Input_error::INWARD_ORIENTED, os.str());
  }

  const long long chi = (long long)(nv) - (long long)(nf) * 3 / 2 + (long long)(nf);
  report.genus = int((2 - chi) / 2);

  if(!intersection.empty())
  {
    const std::string w = "mesh self-intersects (" + intersection + ")";
    if(std::find(report.warnings.begin(), report.warnings.end(), w) == report.warnings.end())
      report.warnings.push_back(w);
  }
}

/*!
 * \ingroup PkgPolycubeRef
 * builds `tm` from a polygon soup, repairing what has a standard repair and refusing the rest.
 *
 * Repairs, each recorded as one sentence in `report.repairs`:
 * - points with exactly equal coordinates are welded into one vertex;
 * - consecutive repeated vertices in a polygon are merged; a polygon left with fewer than three
 *   distinct vertices, or with a repeated vertex, is dropped;
 * - vertices used by no polygon are removed;
 * - orientation is made consistent (the majority orientation of each component is kept), then
 *   all faces are reversed if the enclosed volume is negative, so that normals point outward;
 * - polygons with more than three vertices are triangulated;
 * - exactly degenerate (zero-area) triangles are dropped when the rest stays closed and manifold,
 *   otherwise removed by edge flips and collapses (`CGAL::Polygon_mesh_processing::remove_degenerate_faces()`)
 *   when that succeeds.
 *
 * Everything else (empty soup, NaN or infinite coordinates, out-of-range indices, boundary edges,
 * non-manifold edges or vertices, non-orientable surfaces, several components, fewer than 12
 * triangles, zero volume) throws `Input_error`. A self-intersecting surface is accepted with a
 * warning in `report.warnings`. Finally `check_input_mesh()` is run on `tm`.
 *
 * <b>Face order.</b> The faces of `tm` are in the order of the input polygons: the triangles of a
 * triangulated polygon take its place (consecutively), dropped polygons are removed, and faces
 * modified by a degenerate-face repair keep their place. This is the order of a labels file (one
 * label per face of `tm`). Vertices are in the order of the first occurrence of each welded point,
 * unreferenced points removed. `tm` has no garbage (indices are contiguous).
 *
 * \tparam Point a point type with `x()`, `y()`, `z()` or `operator[]` (e.g. a CGAL `Point_3`, `std::array<double, 3>`)
 * \tparam Polygon a random-access range of integer indices into `points`
 * \tparam TriangleMesh a model of `MutableFaceGraph` with an internal point property map; `CGAL::Surface_mesh` is the reference model.
 *
 * \throws Input_error with a one-line message naming the problem and where it is (input face and
 *         vertex indices refer to `points` and `polygons` as passed).
 */
template <class Point, class Polygon, class TriangleMesh>
void make_input_mesh(std::vector<Point> points, std::vector<Polygon> polygons, TriangleMesh& tm,
                     Input_report& report)
{
  namespace PMP = CGAL::Polygon_mesh_processing;
  using internal::Input_point;
  using internal::Input_polygon;
  using internal::input_fail;
  using internal::plural;

  report.input_vertices = points.size();
  report.input_faces = polygons.size();
  if(points.empty() || polygons.empty())
    input_fail(Input_error::EMPTY, "empty mesh: " + plural(points.size(), "vertex", "vertices") + " and "
                                   + plural(polygons.size(), "face", "faces"));

  // points, finite
  std::vector<Input_point> pts;
  pts.reserve(points.size());
  for(std::size_t i = 0; i < points.size(); ++i)
  {
    double c[3];
    for(int k = 0; k < 3; ++k)
    {
      c[k] = internal::coordinate(points[i], k, 0);
      if(!std::isfinite(c[k]))
        input_fail(Input_error::NON_FINITE, std::string("non-finite coordinate: vertex ") + std::to_string(i)
                                            + " has a " + (std::isnan(c[k]) ? "NaN" : "infinite") + " coordinate");
    }
    pts.emplace_back(c[0], c[1], c[2]);
  }
  std::vector<Point>().swap(points);

  // polygons, indices in range
  std::vector<Input_polygon> polys;
  polys.reserve(polygons.size());
  for(std::size_t f = 0; f < polygons.size(); ++f)
  {
    Input_polygon p;
    p.reserve(polygons[f].size());
    for(const auto& idx : polygons[f])
    {
      typedef typename std::decay<decltype(idx)>::type Index;
      if constexpr(std::is_signed<Index>::value)
        if(idx < 0)
          input_fail(Input_error::INDEX_OUT_OF_RANGE, "negative vertex index: face " + std::to_string(f)
                                                      + " refers to vertex " + std::to_string((long long)(idx)));
      if(static_cast<unsigned long long>(idx) >= pts.size())
        input_fail(Input_error::INDEX_OUT_OF_RANGE,
                   "vertex index out of range: face " + std::to_string(f) + " refers to vertex "
                   + std::to_string((unsigned long long)(idx)) + ", but there are only "
                   + plural(pts.size(), "vertex", "vertices"));
      p.push_back(std::size_t(idx));
    }
    if(p.size() < 3)
      input_fail(Input_error::BAD_FACE, "bad face: face " + std::to_string(f) + " has "
                                        + plural(p.size(), "vertex", "vertices") + " (at least 3 needed)");
    polys.push_back(std::move(p));
  }
  std::vector<Polygon>().swap(polygons);

  // weld exactly equal points
  {
    std::map<std::array<double, 3>, std::size_t> first;
    std::vector<std::size_t> remap(pts.size());
    std::vector<Input_point> welded;
    for(std::size_t i = 0; i < pts.size(); ++i)
    {
      const std::array<double, 3> key = {{pts[i].x(), pts[i].y(), pts[i].z()}};
      auto ins = first.insert(std::make_pair(key, welded.size()));
      if(ins.second) welded.push_back(pts[i]);
      remap[i] = ins.first->second;
    }
    const std::size_t nb_welded = pts.size() - welded.size();
    if(nb_welded > 0)
    {
      for(Input_polygon& p : polys)
        for(std::size_t& v : p) v = remap[v];
      pts.swap(welded);
      report.repairs.push_back("welded " + plural(nb_welded, "duplicate vertex", "duplicate vertices")
                               + " (" + std::to_string(pts.size() + nb_welded) + " points into "
                               + std::to_string(pts.size()) + " vertices)");
    }
  }

  // repeated indices
  std::vector<std::size_t> orig; // input face index of each polygon
  orig.reserve(polys.size());
  {
    std::vector<Input_polygon> kept;
    kept.reserve(polys.size());
    std::size_t nb_merged = 0, nb_dropped = 0, first_dropped = 0, first_merged = 0;
    for(std::size_t f = 0; f < polys.size(); ++f)
    {
      Input_polygon& p = polys[f];
      Input_polygon q;
      for(std::size_t j = 0; j < p.size(); ++j)
        if(p[j] != p[(j + 1) % p.size()]) q.push_back(p[j]);
      Input_polygon sorted = q;
      std::sort(sorted.begin(), sorted.end());
      const bool repeated = std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end();
      if(q.size() < 3 || repeated)
      {
        if(nb_dropped++ == 0) first_dropped = f;
        continue;
      }
      if(q.size() != p.size() && nb_merged++ == 0) first_merged = f;
      kept.push_back(std::move(q));
      orig.push_back(f);
    }
    if(nb_merged > 0)
      report.repairs.push_back("merged repeated consecutive vertices in " + plural(nb_merged, "face", "faces")
                               + " (first: face " + std::to_string(first_merged) + ")");
    if(nb_dropped > 0)
      report.repairs.push_back("dropped " + plural(nb_dropped, "face", "faces")
                               + " with a repeated vertex index (first: face " + std::to_string(first_dropped) + ")");
    if(kept.empty())
      input_fail(Input_error::BAD_FACE, "bad faces: all " + plural(polys.size(), "face uses", "faces use")
                                        + " a vertex twice (first: face " + std::to_string(first_dropped) + ")");
    polys.swap(kept);
  }
  const std::string drop_context =
    (report.repairs.empty() || report.repairs.back().compare(0, 8, "dropped ") != 0)
      ? std::string() : " (after " + report.repairs.back() + ")";

  if(std::size_t nb = internal::remove_unreferenced_points(pts, polys))
    report.repairs.push_back("removed " + plural(nb, "unreferenced vertex", "unreferenced vertices"));

  // topology on the polygons
  internal::Edge_table table = internal::make_edge_table(polys);
  {
    // a closed flat surface (e.g. a two-sided "pillow") is reported as such, before its
    // non-manifold edges
    bool has_boundary = false;
    for(const auto& e : table)
      if(e.second.size() == 1) { has_boundary = true; break; }
    if(!has_boundary && internal::all_coplanar(pts))
      input_fail(Input_error::ZERO_VOLUME, "zero volume: the surface is closed but all "
                                           + plural(pts.size(), "vertex lies", "vertices lie") + " in one plane");
  }
  internal::check_closed_edge_manifold(table, orig, drop_context);
  internal::check_vertex_manifold(polys, table, pts.size(), drop_context);
  std::vector<std::size_t> component;
  std::size_t nb_components = 0, first_flipped = 0;
  const std::size_t nb_flipped =
    internal::orient_consistently(polys, table, orig, first_flipped, component, nb_components);
  if(nb_flipped > 0)
    report.repairs.push_back("reoriented " + plural(nb_flipped, "face", "faces")
                             + " to make the orientation consistent (first: face " + std::to_string(first_flipped) + ")");

  // outward orientation (per component)
  {
    CGAL::Bbox_3 bb = CGAL::bbox_3(pts.begin(), pts.end());
    const Input_point ref((bb.xmin() + bb.xmax()) / 2, (bb.ymin() + bb.ymax()) / 2, (bb.zmin() + bb.zmax()) / 2);
    std::vector<std::vector<Input_polygon> > per(nb_components);
    if(nb_components == 1)
      per[0] = polys;
    else
      for(std::size_t f = 0; f < polys.size(); ++f) per[component[f]].push_back(polys[f]);
    std::size_t reversed = 0;
    std::vector<bool> reverse_comp(nb_components, false);
    for(std::size_t c = 0; c < nb_components; ++c)
      if(internal::signed_volume(pts, per[c], ref) < 0)
      {
        reverse_comp[c] = true;
        reversed += per[c].size();
      }
    if(reversed > 0)
    {
      for(std::size_t f = 0; f < polys.size(); ++f)
        if(reverse_comp[component[f]]) std::reverse(polys[f].begin(), polys[f].end());
      report.repairs.push_back("reoriented " + std::string(reversed == polys.size() ? "all " : "")
                               + plural(reversed, "face", "faces") + " outward");
    }
  }

  // triangulation, in place
  std::vector<Input_polygon> tris;
  std::vector<std::size_t> tri_orig;
  tris.reserve(polys.size());
  {
    std::size_t nb_poly = 0, nb_new = 0;
    for(std::size_t f = 0; f < polys.size(); ++f)
    {
      if(polys[f].size() == 3)
      {
        tris.push_back(polys[f]);
        tri_orig.push_back(orig[f]);
        continue;
      }
      const std::size_t before = tris.size();
      internal::triangulate_polygon(pts, polys[f], tris);
      ++nb_poly;
      nb_new += tris.size() - before;
      tri_orig.resize(tris.size(), orig[f]);
    }
    if(nb_poly > 0)
    {
      report.repairs.push_back("triangulated " + plural(nb_poly, "polygon", "polygons") + " into "
                               + plural(nb_new, "triangle", "triangles"));
      internal::Edge_table t2 = internal::make_edge_table(tris);
      internal::check_closed_edge_manifold(t2, tri_orig, " after triangulating the polygons");
      internal::check_vertex_manifold(tris, t2, pts.size(), " after triangulating the polygons");
    }
  }
  std::vector<Input_polygon>().swap(polys);

  // exactly degenerate triangles
  {
    std::vector<bool> degenerate(tris.size(), false);
    std::size_t nb_deg = 0, first_deg = std::size_t(-1);
    for(std::size_t t = 0; t < tris.size(); ++t)
      if(CGAL::collinear(pts[tris[t][0]], pts[tris[t][1]], pts[tris[t][2]]))
      {
        degenerate[t] = true;
        ++nb_deg;
        first_deg = (std::min)(first_deg, tri_orig[t]);
      }
    if(nb_deg > 0)
    {
      const std::string what = plural(nb_deg, "degenerate (zero-area) face", "degenerate (zero-area) faces")
                               + " (first: face " + std::to_string(first_deg) + ")";
      // 1. drop them if the rest stays closed and manifold
      std::vector<Input_polygon> rest;
      std::vector<std::size_t> rest_orig;
      for(std::size_t t = 0; t < tris.size(); ++t)
        if(!degenerate[t]) { rest.push_back(tris[t]); rest_orig.push_back(tri_orig[t]); }
      bool dropped = false;
      if(!rest.empty())
      {
        try
        {
          internal::Edge_table t3 = internal::make_edge_table(rest);
          internal::check_closed_edge_manifold(t3, rest_orig, "");
          std::vector<Input_point> pts2 = pts;
          std::vector<Input_polygon> rest2 = rest;
          internal::remove_unreferenced_points(pts2, rest2);
          internal::Edge_table t4 = internal::make_edge_table(rest2);
          internal::check_vertex_manifold(rest2, t4, pts2.size(), "");
          dropped = true;
        }
        catch(const Input_error&) {}
      }
      if(dropped)
      {
        tris.swap(rest);
        tri_orig.swap(rest_orig);
        report.repairs.push_back("dropped " + what);
        if(std::size_t nb = internal::remove_unreferenced_points(pts, tris))
          report.repairs.push_back("removed " + plural(nb, "unreferenced vertex", "unreferenced vertices"));
      }
      else
      {
        // 2. flips and collapses (CGAL), in a scratch mesh; faces keep their slots
        const std::size_t nb_tris_before = tris.size();
        typedef CGAL::Surface_mesh<Input_point> Scratch;
        Scratch sm;
        bool repaired = false;
        try
        {
          PMP::polygon_soup_to_polygon_mesh(pts, tris, sm);
          if(sm.number_of_faces() == tris.size())
          {
            PMP::remove_degenerate_faces(sm);
            bool ok = !sm.is_empty() && CGAL::is_closed(sm) && CGAL::is_triangle_mesh(sm);
            for(Scratch::Face_index f : sm.faces())
              if(ok && PMP::is_degenerate_triangle_face(f, sm)) ok = false;
            if(ok)
            {
              // extract in slot order (Surface_mesh::collect_garbage would reorder)
              std::vector<std::size_t> vnew(sm.num_vertices(), std::size_t(-1));
              std::vector<Input_point> pts2;
              for(Scratch::Vertex_index v : sm.vertices())
              {
                vnew[v.idx()] = pts2.size();
                pts2.push_back(sm.point(v));
              }
              std::vector<Input_polygon> tris2;
              std::vector<std::size_t> orig2;
              for(Scratch::Face_index f : sm.faces())
              {
                Input_polygon t;
                for(Scratch::Vertex_index v : CGAL::vertices_around_face(sm.halfedge(f), sm)) t.push_back(vnew[v.idx()]);
                tris2.push_back(t);
                orig2.push_back(f.idx() < tri_orig.size() ? tri_orig[f.idx()] : tri_orig.back());
              }
              pts.swap(pts2);
              tris.swap(tris2);
              tri_orig.swap(orig2);
              repaired = true;
            }
          }
        }
        catch(const Input_error&) { throw; }
        catch(...) { repaired = false; }
        if(!repaired)
          input_fail(Input_error::DEGENERATE_FACES,
                     "degenerate faces: " + what + " cannot be removed while keeping the surface closed and manifold");
        report.repairs.push_back("removed " + what + " by edge flips/collapses (" + std::to_string(nb_tris_before)
                               + " faces before, " + std::to_string(tris.size()) + " after)");
      }
    }
  }

  // build the mesh
  // (the soup is closed, edge- and vertex-manifold and consistently oriented here, which is what
  // PMP::is_polygon_soup_a_polygon_mesh() would check, more slowly)
  CGAL::clear(tm);
  {
    typedef typename boost::property_traits<
      typename boost::property_map<TriangleMesh, CGAL::vertex_point_t>::type>::value_type Mesh_point;
    std::vector<Mesh_point> mpts;
    mpts.reserve(pts.size());
    for(const Input_point& p : pts) mpts.push_back(Mesh_point(p.x(), p.y(), p.z()));
    PMP::polygon_soup_to_polygon_mesh(mpts, tris, tm);
  }
  if(std::size_t(std::distance(faces(tm).begin(), faces(tm).end())) != tris.size())
    input_fail(Input_error::OTHER, "cannot build the mesh: " + std::to_string(tris.size()) + " triangles given, "
                                   + std::to_string(std::distance(faces(tm).begin(), faces(tm).end())) + " built");
  internal::collect_garbage_if_any(tm, 0);
  check_input_mesh(tm, report);
}

/*!
 * \ingroup PkgPolycubeRef
 * reads a surface mesh from an OFF, OBJ, PLY or STL file (chosen by the extension, case
 * insensitive), then validates and repairs it as `make_input_mesh()` does.
 *
 * Before a CGAL reader is called, the header is checked against the file size (OFF and PLY
 * element counts, binary STL triangle count), so that no reader allocates memory from an
 * untrusted count; exceptions thrown by CGAL readers are turned into `Input_error`. The face order
 * of `tm` is the file's face order, as documented in `make_input_mesh()`.
 *
 * \tparam TriangleMesh a model of `MutableFaceGraph` with an internal point property map; `CGAL::Surface_mesh` is the reference model.
 *
 * \param path the file to read
 * \param tm the output mesh (cleared first)
 * \param report filled with `path`, `format`, counts, topology, repairs and warnings
 *
 * \throws Input_error with a one-line message that starts with the problem, says where it is,
 *         and ends with the file path in parentheses.
 */
template <class TriangleMesh>
void read_input_mesh(const std::string& path, TriangleMesh& tm, Input_report& report)
{
  using internal::input_fail;
  report = Input_report();
  report.path = path;
  const std::string where = " (" + path + ")";

  std::string ext;
  {
    const std::string::size_type slash = path.find_last_of("/\\");
    const std::string::size_type dot = path.find_last_of('.');
    if(dot != std::string::npos && (slash == std::string::npos || dot > slash)) ext = path.substr(dot + 1);
    for(char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  }
  if(ext != "off" && ext != "obj" && ext != "ply" && ext != "stl")
    input_fail(Input_error::UNSUPPORTED_FORMAT,
               "unsupported file format '" + (ext.empty() ? std::string("(no extension)") : "." + ext)
               + "': supported formats are .off .obj .ply .stl" + where);
  for(char& c : ext) c = char(std::toupper(static_cast<unsigned char>(c)));
  report.format = ext;

  struct stat st;
  if(::stat(path.c_str(), &st) != 0)
    input_fail(Input_error::CANNOT_OPEN, "cannot open file: it does not exist" + where);
  if(!S_ISREG(st.st_mode))
    input_fail(Input_error::CANNOT_OPEN, "cannot open file: not a regular file" + where);
  {
    std::ifstream probe(path, std::ios::binary);
    if(!probe) input_fail(Input_error::CANNOT_OPEN, "cannot open file: permission denied or unreadable" + where);
  }
  const unsigned long long size = static_cast<unsigned long long>(st.st_size);
  if(size == 0) input_fail(Input_error::EMPTY, "empty file: 0 bytes" + where);

  internal::Input_problem problem;
  internal::Off_header off_header;
  if(ext == "OFF")
  {
    problem = internal::prescan_off(path, size, off_header);
    // ASCII OFF: a line-based pass (O(1) memory) finds bad numbers, bad indices and per-face
    // vertex counts larger than the line before the CGAL reader sizes anything from them
    if(!problem) problem = internal::diagnose_off(path);
  }
  else if(ext == "PLY") problem = internal::prescan_ply(path, size);
  else if(ext == "STL") problem = internal::prescan_stl(path, size);
  if(problem) input_fail(Input_error::Kind(problem.kind), problem.message + where);

  std::vector<internal::Input_point> points;
  std::vector<std::vector<std::size_t> > polygons;
  bool ok = false;
  std::string exception_text;
  try
  {
    const auto np = CGAL::parameters::verbose(false);
    if(ext == "OFF") ok = CGAL::IO::read_OFF(path, points, polygons, np);
    else if(ext == "OBJ") ok = CGAL::IO::read_OBJ(path, points, polygons, np);
    else if(ext == "PLY") ok = CGAL::IO::read_PLY(path, points, polygons, np);
    else ok = CGAL::IO::read_STL(path, points, polygons, np);
  }
  catch(const std::exception& e) { ok = false; exception_text = e.what(); }
  catch(...) { ok = false; exception_text = "unknown exception"; }

  if(ok && ext == "OFF" && !off_header.binary
     && (points.size() != off_header.vertices || polygons.size() != off_header.faces))
    ok = false;
  if(!ok)
  {
    std::string first_line = internal::read_file_prefix(path, 200);
    first_line = first_line.substr(0, first_line.find('\n'));
    std::string msg = "malformed " + ext + " file: the CGAL reader could not parse it";
    if(!exception_text.empty())
    {
      std::string e = exception_text;
      std::replace(e.begin(), e.end(), '\n', ' ');
      msg += " (" + internal::printable_prefix(e, 120) + ")";
    }
    if(ext != "STL") msg += "; first line: '" + internal::printable_prefix(first_line) + "'";
    input_fail(exception_text.empty() ? Input_error::MALFORMED : Input_error::OTHER, msg + where);
  }

  try
  {
    make_input_mesh(std::move(points), std::move(polygons), tm, report);
  }
  catch(const Input_error& e)
  {
    throw Input_error(e.kind(), std::string(e.what()) + where);
  }
  catch(const std::exception& e)
  {
    throw Input_error(Input_error::OTHER, std::string("cannot process the mesh: ") + e.what() + where);
  }
}

} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_READ_INPUT_MESH_H
