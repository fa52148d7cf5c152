// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Tests of CGAL/Polycube/read_input_mesh.h: every malformed file of POLYCUBE_SHARED_DIR/data/bad,
// generated meshes (cube, sphere, torus), round trips through OFF/OBJ/PLY/STL, real meshes.

#include <CGAL/Polycube/read_input_mesh.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/generators.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Subdivision_method_3/subdivision_methods_3.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace fs = std::filesystem;
namespace PC = CGAL::Polycube;
typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef K::Point_3 Point;
typedef CGAL::Surface_mesh<Point> Mesh;
typedef std::vector<std::size_t> Poly;

namespace {

const std::string shared_dir = POLYCUBE_SHARED_DIR;
const std::string bad_dir = shared_dir + "/data/bad";
const std::string meshes_dir = shared_dir + "/data/meshes";

bool has_repair(const PC::Input_report& r, const std::string& what)
{
  for(const std::string& s : r.repairs)
    if(s.find(what) != std::string::npos) return true;
  return false;
}

std::string joined(const std::vector<std::string>& v)
{
  std::string s;
  for(const std::string& x : v) s += "[" + x + "] ";
  return s;
}

// expected outcome of one file of data/bad (README.md table)
struct Expected
{
  bool success;
  PC::Input_error::Kind kind;   // when !success
  std::vector<std::string> text; // substrings of what() (error) or of one repair/warning (success)
};

std::map<std::string, Expected> bad_table()
{
  typedef PC::Input_error E;
  return {
    {"empty.off", {false, E::EMPTY, {"empty file"}}},
    {"garbage.off", {false, E::MALFORMED, {"not an OFF file", "'this'"}}},
    {"truncated.off", {false, E::HEADER_COUNTS, {"8 vertices and 12 faces"}}},
    {"index_out_of_range.off", {false, E::INDEX_OUT_OF_RANGE, {"face 11", "vertex 99", "8 vertices"}}},
    {"negative_index.off", {false, E::INDEX_OUT_OF_RANGE, {"negative vertex index", "face 11", "-1"}}},
    {"nan_coordinate.off", {false, E::NON_FINITE, {"vertex 3", "NaN"}}},
    {"inf_coordinate.off", {false, E::NON_FINITE, {"vertex 5", "infinite"}}},
    {"open_mesh.off", {false, E::NOT_CLOSED, {"not closed", "4 boundary edges"}}},
    {"nonmanifold_edge.off", {false, E::NON_MANIFOLD_EDGE, {"edge 0-1", "3 faces: 0 5 12"}}},
    {"nonmanifold_vertex.off", {false, E::NON_MANIFOLD_VERTEX, {"vertex 0", "2 separate fans"}}},
    {"repeated_index_face.off", {true, E::OTHER, {"dropped 1 face with a repeated vertex index (first: face 12)"}}},
    {"zero_area_faces.off", {true, E::OTHER, {"removed 1 degenerate (zero-area) face (first: face 13) by edge flips/collapses (14 faces before, 14 after)"}}},
    {"two_components.off", {false, E::SEVERAL_COMPONENTS, {"2 connected components (12, 12 faces)"}}},
    {"quads_cube.off", {true, E::OTHER, {"triangulated 6 polygons into 12 triangles"}}},
    {"inconsistent_orientation.off", {true, E::OTHER, {"reoriented 1 face to make the orientation consistent (first: face 4)"}}},
    {"inward_oriented.off", {true, E::OTHER, {"reoriented all 12 faces outward"}}},
    {"unwelded_soup.off", {true, E::OTHER, {"welded 28 duplicate vertices"}}},
    {"huge_counts.off", {false, E::HEADER_COUNTS, {"1000000000000 vertices"}}},
    {"huge_counts2.off", {false, E::HEADER_COUNTS, {"4000000000 vertices"}}},
    {"single_triangle.off", {false, E::NOT_CLOSED, {"3 boundary edges"}}},
    {"tetrahedron.off", {false, E::TOO_COARSE, {"4 triangles", "at least 12"}}},
    {"zero_volume_pillow.off", {false, E::ZERO_VOLUME, {"zero volume"}}},
    {"self_intersecting.off", {false, E::SEVERAL_COMPONENTS, {"2 connected components", "self-intersects"}}},
    {"binary_garbage.stl", {false, E::HEADER_COUNTS, {"binary STL header claims", "triangles", "88 bytes"}}},
    {"not_a_ply.ply", {false, E::MALFORMED, {"no 'face' element"}}},
    {"wrong_extension.xyz", {false, E::UNSUPPORTED_FORMAT, {".off .obj .ply .stl"}}},
  };
}

void expect_one_line(const std::string& s)
{
  EXPECT_EQ(s.find('\n'), std::string::npos) << s;
  EXPECT_FALSE(s.empty());
}

// ---- generated meshes -----------------------------------------------------------------

Mesh make_cube()
{
  Mesh m;
  CGAL::make_hexahedron(Point(0, 0, 0), Point(1, 0, 0), Point(1, 1, 0), Point(0, 1, 0),
                        Point(0, 1, 1), Point(0, 0, 1), Point(1, 0, 1), Point(1, 1, 1), m);
  CGAL::Polygon_mesh_processing::triangulate_faces(m);
  return m;
}

Mesh make_sphere(int levels)
{
  Mesh m;
  CGAL::make_icosahedron(m, Point(0, 0, 0), 1.0);
  CGAL::Subdivision_method_3::Loop_subdivision(m, CGAL::parameters::number_of_iterations(levels));
  return m;
}

void mesh_to_soup(const Mesh& m, std::vector<Point>& pts, std::vector<Poly>& polys)
{
  pts.clear();
  polys.clear();
  for(Mesh::Vertex_index v : m.vertices()) pts.push_back(m.point(v));
  for(Mesh::Face_index f : m.faces())
  {
    Poly p;
    for(Mesh::Vertex_index v : CGAL::vertices_around_face(m.halfedge(f), m)) p.push_back(v.idx());
    polys.push_back(p);
  }
}

// torus as a quad grid (R major, r minor radius); outward orientation
void make_torus_soup(double R, double r, int n, int m, std::vector<Point>& pts, std::vector<Poly>& quads)
{
  const double pi = std::acos(-1.);
  pts.clear();
  quads.clear();
  for(int i = 0; i < n; ++i)
    for(int j = 0; j < m; ++j)
    {
      const double u = 2 * pi * i / n, v = 2 * pi * j / m;
      pts.emplace_back((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v));
    }
  auto id = [&](int i, int j) { return std::size_t(((i + n) % n) * m + (j + m) % m); };
  for(int i = 0; i < n; ++i)
    for(int j = 0; j < m; ++j)
      quads.push_back(Poly{id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
}

std::string temp_dir()
{
  fs::path d = fs::temp_directory_path() / ("polycube_test_input_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d.string();
}

} // namespace

// ---------------------------------------------------------------------------------------------
// data/bad

TEST(InputBadFiles, EveryFileHasItsReadmeOutcome)
{
  if(!fs::is_directory(bad_dir)) GTEST_SKIP() << "no " << bad_dir << " (set POLYCUBE_SHARED_DIR)";
  const auto table = bad_table();
  std::size_t checked = 0;
  for(const auto& entry : fs::directory_iterator(bad_dir))
  {
    const std::string name = entry.path().filename().string();
    if(name == "README.md") continue;
    SCOPED_TRACE(name);
    const auto it = table.find(name);
    ASSERT_NE(it, table.end()) << "new file in data/bad without an expected outcome in this test: " << name;
    const Expected& ex = it->second;
    Mesh m;
    PC::Input_report report;
    if(ex.success)
    {
      ASSERT_NO_THROW(PC::read_input_mesh(entry.path().string(), m, report));
      std::cout << "    " << name << " -> repairs: " << joined(report.repairs) << " warnings: " << joined(report.warnings) << "\n";
      for(const std::string& t : ex.text) EXPECT_TRUE(has_repair(report, t)) << "repairs: " << joined(report.repairs);
      // zero_area_faces.off: the cap (0 1 8) is removed by flipping edge 0-1, which splits face 0 5 1 at 8
      const bool t_junction = (name == "zero_area_faces.off");
      EXPECT_EQ(report.faces, t_junction ? 14u : 12u);
      EXPECT_EQ(report.vertices, t_junction ? 9u : 8u);
      EXPECT_TRUE(report.warnings.empty()) << joined(report.warnings);
      EXPECT_EQ(report.components, 1u);
      EXPECT_EQ(report.genus, 0);
      EXPECT_GT(report.volume, 0.);
      EXPECT_NEAR(report.volume, 1.0, 1e-12);
      EXPECT_NEAR(report.bbox_diagonal, std::sqrt(3.), 1e-12);
      EXPECT_TRUE(CGAL::is_closed(m));
      EXPECT_TRUE(CGAL::Polygon_mesh_processing::is_outward_oriented(m));
      EXPECT_EQ(m.number_of_faces(), m.num_faces()) << "garbage left";
      EXPECT_NO_THROW(PC::check_input_mesh(m, report));
    }
    else
    {
      try
      {
        PC::read_input_mesh(entry.path().string(), m, report);
        ADD_FAILURE() << "no error";
      }
      catch(const PC::Input_error& e)
      {
        const std::string w = e.what();
        std::cout << "    " << name << " -> " << w << "\n";
        expect_one_line(w);
        EXPECT_EQ(int(e.kind()), int(ex.kind)) << w;
        for(const std::string& t : ex.text) EXPECT_NE(w.find(t), std::string::npos) << "missing '" << t << "' in: " << w;
        EXPECT_NE(w.find(name), std::string::npos) << "the message should name the file: " << w;
      }
    }
    ++checked;
  }
  EXPECT_EQ(checked, table.size()) << "a file of the table is missing from " << bad_dir;
}

TEST(InputBadFiles, RepairsKeepInputFaceOrder)
{
  if(!fs::is_directory(bad_dir)) GTEST_SKIP() << "no " << bad_dir << " (set POLYCUBE_SHARED_DIR)";
  // repeated_index_face.off: faces 0..11 of the file are kept, in order, face 12 dropped
  {
    Mesh m;
    PC::Input_report r;
    PC::read_input_mesh(bad_dir + "/repeated_index_face.off", m, r);
    std::vector<Point> pts;
    std::vector<Poly> polys;
    ASSERT_TRUE(CGAL::IO::read_OFF(bad_dir + "/repeated_index_face.off", pts, polys));
    ASSERT_EQ(m.number_of_faces(), 12u);
    for(Mesh::Face_index f : m.faces())
    {
      std::vector<std::size_t> got;
      for(Mesh::Vertex_index v : CGAL::vertices_around_face(m.halfedge(f), m)) got.push_back(v.idx());
      // same cyclic sequence
      const Poly& want = polys[f.idx()];
      auto at = std::find(got.begin(), got.end(), want[0]);
      ASSERT_NE(at, got.end());
      std::rotate(got.begin(), at, got.end());
      EXPECT_EQ(got, want) << "face " << f.idx();
    }
  }
  // quads_cube.off: triangles 2k and 2k+1 replace quad k
  {
    Mesh m;
    PC::Input_report r;
    PC::read_input_mesh(bad_dir + "/quads_cube.off", m, r);
    std::vector<Point> pts;
    std::vector<Poly> polys;
    ASSERT_TRUE(CGAL::IO::read_OFF(bad_dir + "/quads_cube.off", pts, polys));
    ASSERT_EQ(m.number_of_faces(), 12u);
    for(Mesh::Face_index f : m.faces())
    {
      const Poly& quad = polys[f.idx() / 2];
      for(Mesh::Vertex_index v : CGAL::vertices_around_face(m.halfedge(f), m))
        EXPECT_NE(std::find(quad.begin(), quad.end(), v.idx()), quad.end()) << "face " << f.idx();
    }
  }
}

// ---------------------------------------------------------------------------------------------
// generated meshes

TEST(InputGenerated, CubeSphereTorus)
{
  {
    Mesh cube = make_cube();
    PC::Input_report r;
    ASSERT_NO_THROW(PC::check_input_mesh(cube, r));
    EXPECT_EQ(r.faces, 12u);
    EXPECT_EQ(r.genus, 0);
    EXPECT_EQ(r.components, 1u);
    EXPECT_TRUE(r.warnings.empty()) << joined(r.warnings);
  }
  {
    Mesh sphere = make_sphere(2);
    std::vector<Point> pts;
    std::vector<Poly> polys;
    mesh_to_soup(sphere, pts, polys);
    Mesh m;
    PC::Input_report r;
    ASSERT_NO_THROW(PC::make_input_mesh(pts, polys, m, r));
    EXPECT_EQ(r.faces, 320u);
    EXPECT_EQ(r.vertices, 162u);
    EXPECT_EQ(r.genus, 0);
    EXPECT_EQ(r.components, 1u);
    EXPECT_TRUE(r.repairs.empty()) << joined(r.repairs);
    EXPECT_TRUE(r.warnings.empty()) << joined(r.warnings);
    EXPECT_GT(r.bbox_diagonal, 2.);
    EXPECT_LT(r.bbox_diagonal, 2 * std::sqrt(3.));
  }
  {
    std::vector<Point> pts;
    std::vector<Poly> quads;
    make_torus_soup(2., 0.7, 24, 12, pts, quads);
    Mesh m;
    PC::Input_report r;
    ASSERT_NO_THROW(PC::make_input_mesh(pts, quads, m, r));
    EXPECT_EQ(r.genus, 1);
    EXPECT_EQ(r.components, 1u);
    EXPECT_EQ(r.faces, 2u * 24 * 12);
    EXPECT_EQ(r.vertices, 24u * 12);
    EXPECT_TRUE(has_repair(r, "triangulated 288 polygons into 576 triangles")) << joined(r.repairs);
    EXPECT_FALSE(has_repair(r, "reoriented")) << joined(r.repairs);
    EXPECT_TRUE(r.warnings.empty()) << joined(r.warnings);
    EXPECT_TRUE(CGAL::Polygon_mesh_processing::is_outward_oriented(m));
    // reversed input: reoriented outward
    for(Poly& q : quads) std::reverse(q.begin(), q.end());
    Mesh m2;
    PC::Input_report r2;
    ASSERT_NO_THROW(PC::make_input_mesh(pts, quads, m2, r2));
    EXPECT_TRUE(has_repair(r2, "reoriented all 576 faces outward") || has_repair(r2, "reoriented all 288 faces outward"))
      << joined(r2.repairs);
    EXPECT_GT(r2.volume, 0.);
  }
}

TEST(InputGenerated, SelfIntersectingTorusIsAWarning)
{
  std::vector<Point> pts;
  std::vector<Poly> quads;
  make_torus_soup(0.5, 1.0, 24, 16, pts, quads); // r > R: the surface passes through itself
  Mesh m;
  PC::Input_report r;
  ASSERT_NO_THROW(PC::make_input_mesh(pts, quads, m, r));
  ASSERT_EQ(r.warnings.size(), 1u) << joined(r.warnings);
  EXPECT_NE(r.warnings[0].find("mesh self-intersects (first pair: faces "), std::string::npos) << r.warnings[0];
}

TEST(InputGenerated, InMemoryErrors)
{
  typedef PC::Input_error E;
  auto kind_of = [](std::vector<Point> pts, auto polys) -> int {
    Mesh m;
    PC::Input_report r;
    try { PC::make_input_mesh(pts, polys, m, r); }
    catch(const E& e) { expect_one_line(e.what()); return int(e.kind()); }
    return -1;
  };
  std::vector<Point> cpts;
  std::vector<Poly> cpolys;
  mesh_to_soup(make_cube(), cpts, cpolys);

  EXPECT_EQ(kind_of({}, std::vector<Poly>()), int(E::EMPTY));
  {
    auto p = cpts;
    p[2] = Point(std::nan(""), 0, 0);
    EXPECT_EQ(kind_of(p, cpolys), int(E::NON_FINITE));
    p[2] = Point(0, HUGE_VAL, 0);
    EXPECT_EQ(kind_of(p, cpolys), int(E::NON_FINITE));
  }
  {
    std::vector<std::vector<int> > ip;
    for(const Poly& q : cpolys) ip.push_back(std::vector<int>(q.begin(), q.end()));
    EXPECT_EQ(kind_of(cpts, ip), -1); // signed indices accepted
    ip[3][1] = -4;
    EXPECT_EQ(kind_of(cpts, ip), int(E::INDEX_OUT_OF_RANGE));
    ip[3][1] = 8;
    EXPECT_EQ(kind_of(cpts, ip), int(E::INDEX_OUT_OF_RANGE));
  }
  {
    auto q = cpolys;
    q.pop_back();
    EXPECT_EQ(kind_of(cpts, q), int(E::NOT_CLOSED));
    q = cpolys;
    q.push_back(Poly{0, 1});
    EXPECT_EQ(kind_of(cpts, q), int(E::BAD_FACE));
  }
  {
    // Klein bottle: quad grid with a flip in the identification -> not orientable
    const int n = 8, mm = 6;
    std::vector<Point> pts;
    CGAL::Random rnd(7);
    for(int i = 0; i < n * mm; ++i) pts.emplace_back(rnd.get_double(), rnd.get_double(), rnd.get_double());
    auto id = [&](int i, int j) {
      if(i == n) { i = 0; j = mm - 1 - j; }
      return std::size_t(i * mm + (j + mm) % mm);
    };
    std::vector<Poly> q;
    for(int i = 0; i < n; ++i)
      for(int j = 0; j < mm; ++j) q.push_back(Poly{id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
    EXPECT_EQ(kind_of(pts, q), int(E::NOT_ORIENTABLE));
  }
  {
    // two spheres
    std::vector<Point> p1, p2;
    std::vector<Poly> q1, q2;
    mesh_to_soup(make_sphere(1), p1, q1);
    mesh_to_soup(make_sphere(1), p2, q2);
    for(Poly& q : q2) { for(std::size_t& v : q) v += p1.size(); q1.push_back(q); }
    for(const Point& p : p2) p1.push_back(p + K::Vector_3(3, 0, 0));
    Mesh m;
    PC::Input_report r;
    try { PC::make_input_mesh(p1, q1, m, r); ADD_FAILURE() << "no error"; }
    catch(const E& e)
    {
      EXPECT_EQ(int(e.kind()), int(E::SEVERAL_COMPONENTS));
      EXPECT_NE(std::string(e.what()).find("2 connected components (80, 80 faces)"), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).find("self-intersects"), std::string::npos) << e.what();
    }
  }
  {
    // check_input_mesh does not repair: inward cube is an error
    Mesh cube = make_cube();
    CGAL::Polygon_mesh_processing::reverse_face_orientations(cube);
    PC::Input_report r;
    try { PC::check_input_mesh(cube, r); ADD_FAILURE() << "no error"; }
    catch(const E& e) { EXPECT_EQ(int(e.kind()), int(E::INWARD_ORIENTED)) << e.what(); }
  }
}

// ---------------------------------------------------------------------------------------------
// files written here

TEST(InputFiles, RoundTripAllFormats)
{
  const std::string dir = temp_dir();
  Mesh sphere = make_sphere(2);
  for(const std::string ext : {"off", "obj", "ply", "stl", "OFF"})
  {
    SCOPED_TRACE(ext);
    const std::string f = dir + "/sphere." + ext;
    ASSERT_TRUE(CGAL::IO::write_polygon_mesh(f, sphere, CGAL::parameters::stream_precision(17)));
    Mesh m;
    PC::Input_report r;
    ASSERT_NO_THROW(PC::read_input_mesh(f, m, r));
    EXPECT_EQ(r.faces, sphere.number_of_faces());
    EXPECT_EQ(r.vertices, sphere.number_of_vertices());
    EXPECT_EQ(r.genus, 0);
    EXPECT_EQ(r.components, 1u);
    EXPECT_TRUE(r.warnings.empty()) << joined(r.warnings);
    EXPECT_NEAR(r.volume, CGAL::to_double(CGAL::Polygon_mesh_processing::volume(sphere)), 1e-5);
    // STL stores one copy of each point per triangle; the others store the mesh as it is
    if(ext != "stl") EXPECT_TRUE(r.repairs.empty()) << joined(r.repairs);
  }
  fs::remove_all(dir);
}

TEST(InputFiles, HostileHeadersWrittenHere)
{
  const std::string dir = temp_dir();
  typedef PC::Input_error E;
  auto kind_of = [](const std::string& f) -> int {
    Mesh m;
    PC::Input_report r;
    try { PC::read_input_mesh(f, m, r); }
    catch(const E& e) { expect_one_line(e.what()); return int(e.kind()); }
    return -1;
  };
  {
    std::ofstream o(dir + "/huge.ply");
    o << "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\n"
         "property float z\nelement face 4000000000\nproperty list uchar int vertex_indices\nend_header\n";
  }
  EXPECT_EQ(kind_of(dir + "/huge.ply"), int(E::HEADER_COUNTS));
  {
    std::ofstream o(dir + "/short.stl", std::ios::binary);
    std::string h(80, ' ');
    o.write(h.data(), 80);
    const unsigned char n[4] = {3, 0, 0, 0}; // 3 triangles claimed, 1 written
    o.write(reinterpret_cast<const char*>(n), 4);
    std::string t(50, '\0');
    o.write(t.data(), 50);
  }
  EXPECT_EQ(kind_of(dir + "/short.stl"), int(E::HEADER_COUNTS));
  {
    std::ofstream o(dir + "/bad.obj");
    o << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n";
  }
  const int k = kind_of(dir + "/bad.obj");
  EXPECT_TRUE(k == int(E::MALFORMED) || k == int(E::INDEX_OUT_OF_RANGE) || k == int(E::OTHER)) << k;
  {
    // a face line announcing 4e9 vertices: refused by the line scan, before any reader sizes a list
    std::ofstream o(dir + "/bigface.off");
    o << "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4000000000 0 1 2\n";
  }
  EXPECT_EQ(kind_of(dir + "/bigface.off"), int(E::MALFORMED));
  {
    std::ofstream o(dir + "/biglist.ply");
    o << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
         "element face 1\nproperty list int int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n2000000000 0 1 2\n";
  }
  EXPECT_EQ(kind_of(dir + "/biglist.ply"), int(E::HEADER_COUNTS));
  {
    std::ofstream o(dir + "/biglist_bin.ply", std::ios::binary);
    o << "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
         "property float z\nelement face 1\nproperty list int int vertex_indices\nend_header\n";
    const float xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    o.write(reinterpret_cast<const char*>(xyz), sizeof(xyz));
    const unsigned char count[4] = {0x00, 0x94, 0x35, 0x77}; // 2000000000, little endian
    o.write(reinterpret_cast<const char*>(count), 4);
    const std::int32_t idx[3] = {0, 1, 2};
    o.write(reinterpret_cast<const char*>(idx), sizeof(idx));
  }
  EXPECT_EQ(kind_of(dir + "/biglist_bin.ply"), int(E::HEADER_COUNTS));
  {
    std::ofstream o(dir + "/binary.off", std::ios::binary);
    o << "OFF BINARY\n";
    const unsigned char junk[12] = {0x7f, 0xff, 0xff, 0xff, 0x7f, 0xff, 0xff, 0xff, 0, 0, 0, 0};
    o.write(reinterpret_cast<const char*>(junk), 12);
  }
  EXPECT_EQ(kind_of(dir + "/binary.off"), int(E::UNSUPPORTED_FORMAT));
  {
    std::ofstream o(dir + "/nan.stl", std::ios::binary);
    std::string h(80, ' ');
    o.write(h.data(), 80);
    const std::uint32_t n = 1;
    o.write(reinterpret_cast<const char*>(&n), 4);
    const float t[12] = {0, 0, 1, std::nanf(""), 0, 0, 1, 0, 0, 0, 1, 0};
    o.write(reinterpret_cast<const char*>(t), sizeof(t));
    o.write("\0\0", 2);
  }
  EXPECT_EQ(kind_of(dir + "/nan.stl"), int(E::NON_FINITE));
  {
    // a closed PLY (the quads cube as a PLY) is read and triangulated
    std::ofstream o(dir + "/quads.ply");
    o << "ply\nformat ascii 1.0\nelement vertex 8\nproperty double x\nproperty double y\nproperty double z\n"
         "element face 6\nproperty list uchar int vertex_indices\nend_header\n"
         "0 0 0\n0 0 1\n0 1 0\n0 1 1\n1 0 0\n1 0 1\n1 1 0\n1 1 1\n"
         "4 0 1 3 2\n4 4 6 7 5\n4 0 4 5 1\n4 2 3 7 6\n4 0 2 6 4\n4 1 5 7 3\n";
  }
  EXPECT_EQ(kind_of(dir + "/quads.ply"), -1);
  EXPECT_EQ(kind_of(dir + "/does_not_exist.off"), int(E::CANNOT_OPEN));
  fs::create_directories(dir + "/a_directory.off");
  EXPECT_EQ(kind_of(dir + "/a_directory.off"), int(E::CANNOT_OPEN));
  EXPECT_EQ(kind_of(dir + "/noextension"), int(E::UNSUPPORTED_FORMAT));
  fs::remove_all(dir);
}

TEST(InputFiles, MutatedFilesGiveAMeshOrAnInputError)
{
  // deterministic mutations (byte changes, truncations, inserted numbers) of a valid cube in each
  // format: every read must end with a mesh or an Input_error, never another exception or a crash
  const std::string dir = temp_dir();
  Mesh cube = make_cube();
  std::vector<std::string> bases;
  for(const std::string ext : {"off", "obj", "ply", "stl"})
  {
    const std::string f = dir + "/base." + ext;
    ASSERT_TRUE(CGAL::IO::write_polygon_mesh(f, cube, CGAL::parameters::stream_precision(17)));
    bases.push_back(f);
  }
  const std::string binary_ply = dir + "/base_binary.ply";
  ASSERT_TRUE(CGAL::IO::write_PLY(binary_ply, cube, CGAL::parameters::use_binary_mode(true)));
  bases.push_back(binary_ply);
  const std::vector<std::string> inserts = {"4294967295", "-1", "nan", "1e400", "99999999999999999999", "\n", "#", "3"};
  CGAL::Random rnd(12345);
  std::size_t ok = 0, refused = 0;
  for(const std::string& base : bases)
  {
    std::ifstream in(base, std::ios::binary);
    const std::string original((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ASSERT_FALSE(original.empty());
    const std::string ext = base.substr(base.find_last_of('.'));
    for(int i = 0; i < 60; ++i)
    {
      std::string d = original;
      switch(rnd.get_int(0, 3))
      {
        case 0: for(int k = rnd.get_int(1, 6); k > 0; --k) d[std::size_t(rnd.get_int(0, int(d.size())))] = char(rnd.get_int(0, 256)); break;
        case 1: d.resize(std::size_t(rnd.get_int(0, int(d.size())))); break;
        default: d.insert(std::size_t(rnd.get_int(0, int(d.size()))), inserts[std::size_t(rnd.get_int(0, int(inserts.size())))]);
      }
      const std::string f = dir + "/mutated" + ext;
      {
        std::ofstream o(f, std::ios::binary);
        o << d;
      }
      Mesh m;
      PC::Input_report r;
      try
      {
        PC::read_input_mesh(f, m, r);
        ++ok;
        EXPECT_TRUE(CGAL::is_closed(m));
        EXPECT_GE(m.number_of_faces(), 12u);
      }
      catch(const PC::Input_error& e) { ++refused; expect_one_line(e.what()); }
      catch(const std::exception& e) { ADD_FAILURE() << base << " mutation " << i << ": " << e.what(); }
    }
  }
  EXPECT_GT(refused, 0u);
  fs::remove_all(dir);
}

// ---------------------------------------------------------------------------------------------
// real meshes

TEST(InputRealMeshes, GenusOfSharedMeshes)
{
  if(!fs::is_directory(meshes_dir)) GTEST_SKIP() << "no " << meshes_dir << " (set POLYCUBE_SHARED_DIR)";
  // genus from data/meshes/MANIFEST.md
  const std::vector<std::pair<std::string, int> > cases = {
    {"bunny.off", 0}, {"torus.off", 1}, {"double_torus.off", 2}, {"couplingdown.off", 9},
    {"fertility.off", 4}, {"kitten.off", 1}, {"kiss.off", 3}, {"rolling_stage.off", 7}, {"eight.off", 2}};
  std::size_t found = 0;
  for(const auto& c : cases)
  {
    SCOPED_TRACE(c.first);
    if(!fs::exists(meshes_dir + "/" + c.first)) continue;
    ++found;
    Mesh m;
    PC::Input_report r;
    ASSERT_NO_THROW(PC::read_input_mesh(meshes_dir + "/" + c.first, m, r));
    EXPECT_EQ(r.genus, c.second);
    EXPECT_EQ(r.components, 1u);
    EXPECT_TRUE(r.repairs.empty()) << joined(r.repairs);
    EXPECT_TRUE(r.warnings.empty()) << joined(r.warnings);
    EXPECT_EQ(r.faces, m.number_of_faces());
    EXPECT_GT(r.bbox_diagonal, 0.);
  }
  EXPECT_GE(found, 3u) << "most of the listed meshes are missing from " << meshes_dir;
}
