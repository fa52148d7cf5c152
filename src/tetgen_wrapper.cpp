// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// The only translation unit that includes tetgen.h (compiled with TETLIBRARY so that TetGen
// throws instead of calling exit()).

#include <CGAL/Polycube/tetrahedralize.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <tetgen.h>

#include <fstream>
#include <iomanip>
#include <limits>
#include <vector>

namespace CGAL {
namespace Polycube {

namespace {

const char* tetgen_error_message(int code)
{
  switch(code)
  {
  case 1: return "TetGen ran out of memory";
  case 2: return "TetGen internal error";
  case 3: return "the surface self-intersects (TetGen found intersecting facets)";
  case 4: return "the surface has a very small input feature (TetGen: input too close to degenerate)";
  case 5: return "the surface has two very close input facets (TetGen)";
  case 10: return "TetGen found an input error (duplicated or invalid facets)";
  default: return "TetGen failed";
  }
}

} // namespace

bool surface_self_intersects(const std::vector<std::array<double, 3> >& points,
                             const std::vector<std::array<std::size_t, 3> >& triangles)
{
  typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
  std::vector<K::Point_3> pts;
  pts.reserve(points.size());
  for(const auto& p : points)
    pts.emplace_back(p[0], p[1], p[2]);
  std::vector<std::array<std::size_t, 3> > tris = triangles;
  if(!CGAL::Polygon_mesh_processing::is_polygon_soup_a_polygon_mesh(tris))
    throw Tetrahedralization_error("the triangles do not form a manifold, consistently oriented surface");
  CGAL::Surface_mesh<K::Point_3> sm;
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(pts, tris, sm);
  return CGAL::Polygon_mesh_processing::does_self_intersect(sm);
}

Tetrahedral_mesh tetrahedralize_surface(const std::vector<std::array<double, 3> >& points,
                                        const std::vector<std::array<std::size_t, 3> >& triangles,
                                        const std::string& quality_switches)
{
  if(points.size() < 4 || triangles.size() < 4)
    throw Tetrahedralization_error("tetrahedralization needs a closed surface with at least 4 points and 4 triangles");
  if(points.size() > std::size_t(std::numeric_limits<int>::max() / 3) ||
     triangles.size() > std::size_t(std::numeric_limits<int>::max() / 3))
    throw Tetrahedralization_error("surface too large for TetGen (int indices)");
  for(const auto& t : triangles)
    for(std::size_t i : t)
      if(i >= points.size())
        throw Tetrahedralization_error("triangle refers to a vertex index out of range");

  // TetGen 1.5 crashes (segmentation fault in its cleanup) on self-intersecting surfaces instead of
  // reporting them: check first, with CGAL's exact predicates.
  if(surface_self_intersects(points, triangles))
    throw Tetrahedralization_error("the surface self-intersects: the interior cannot be tetrahedralized "
                                   "(repair the input, e.g. with CGAL::Polygon_mesh_processing::autorefine)");

  tetgenio in, out;
  in.firstnumber = 0;
  in.numberofpoints = static_cast<int>(points.size());
  in.pointlist = new REAL[3 * points.size()];
  for(std::size_t i = 0; i < points.size(); ++i)
    for(int k = 0; k < 3; ++k)
      in.pointlist[3 * i + k] = points[i][k];
  in.numberoffacets = static_cast<int>(triangles.size());
  in.facetlist = new tetgenio::facet[triangles.size()];
  for(std::size_t i = 0; i < triangles.size(); ++i)
  {
    tetgenio::facet& f = in.facetlist[i];
    tetgenio::init(&f);
    f.numberofpolygons = 1;
    f.polygonlist = new tetgenio::polygon[1];
    tetgenio::init(&f.polygonlist[0]);
    f.polygonlist[0].numberofvertices = 3;
    f.polygonlist[0].vertexlist = new int[3];
    for(int k = 0; k < 3; ++k)
      f.polygonlist[0].vertexlist[k] = static_cast<int>(triangles[i][k]);
  }

  // p: piecewise linear complex, Y: no Steiner point on the boundary, z: zero-based, Q: quiet
  std::string switches = "pYzQ" + quality_switches;
  std::vector<char> sw(switches.begin(), switches.end());
  sw.push_back('\0');
  try
  {
    tetrahedralize(sw.data(), &in, &out);
  }
  catch(int code)
  {
    throw Tetrahedralization_error(tetgen_error_message(code));
  }
  catch(...)
  {
    throw Tetrahedralization_error("TetGen failed with an unknown error");
  }

  Tetrahedral_mesh result;
  result.number_of_surface_points = points.size();
  result.points.resize(static_cast<std::size_t>(out.numberofpoints));
  for(std::size_t i = 0; i < result.points.size(); ++i)
    for(int k = 0; k < 3; ++k)
      result.points[i][k] = out.pointlist[3 * i + k];
  if(result.points.size() < points.size())
    throw Tetrahedralization_error("TetGen removed input points (duplicated vertices?)");
  for(std::size_t i = 0; i < points.size(); ++i)
    if(result.points[i] != points[i])
      throw Tetrahedralization_error("TetGen moved or reordered input points");
  result.tetrahedra.resize(static_cast<std::size_t>(out.numberoftetrahedra));
  for(std::size_t t = 0; t < result.tetrahedra.size(); ++t)
  {
    for(int k = 0; k < 4; ++k)
      result.tetrahedra[t][k] = static_cast<std::size_t>(out.tetrahedronlist[t * out.numberofcorners + k]);
    // orient positively: (b-a).((c-a)x(d-a)) > 0
    const auto& a = result.points[result.tetrahedra[t][0]];
    const auto& b = result.points[result.tetrahedra[t][1]];
    const auto& c = result.points[result.tetrahedra[t][2]];
    const auto& d = result.points[result.tetrahedra[t][3]];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]},
                 w[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
    const double det = u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) + u[2] * (v[0] * w[1] - v[1] * w[0]);
    if(det < 0)
      std::swap(result.tetrahedra[t][0], result.tetrahedra[t][1]);
  }
  return result;
}

bool write_medit(const std::string& filename, const Tetrahedral_mesh& tets,
                 const std::vector<std::array<double, 3> >& points)
{
  const std::vector<std::array<double, 3> >& P = points.empty() ? tets.points : points;
  if(P.size() != tets.points.size())
    return false;
  std::ofstream os(filename);
  if(!os)
    return false;
  os << std::setprecision(17);
  os << "MeshVersionFormatted 2\nDimension 3\nVertices\n" << P.size() << "\n";
  for(const auto& p : P)
    os << p[0] << ' ' << p[1] << ' ' << p[2] << " 0\n";
  os << "Tetrahedra\n" << tets.tetrahedra.size() << "\n";
  for(const auto& t : tets.tetrahedra)
    os << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << ' ' << t[3] + 1 << " 1\n";
  os << "End\n";
  return bool(os);
}

} // namespace Polycube
} // namespace CGAL
