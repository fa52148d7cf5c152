// Uses an installed CGAL Polycube: labels a box and tetrahedralizes it.
#include <CGAL/Polycube/label_faces.h>
#include <CGAL/Polycube/tetrahedralize.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/generators.h>

#include <iostream>

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;

int main()
{
  Mesh box;
  CGAL::make_hexahedron(K::Point_3(0, 0, 0), K::Point_3(2, 0, 0), K::Point_3(2, 1, 0), K::Point_3(0, 1, 0),
                        K::Point_3(0, 1, 1), K::Point_3(0, 0, 1), K::Point_3(2, 0, 1), K::Point_3(2, 1, 1), box);
  CGAL::Polygon_mesh_processing::triangulate_faces(box);
  auto label = box.add_property_map<Mesh::Face_index, std::size_t>("f:label", 0).first;
  const auto r = CGAL::Polycube::label_faces(box, label);

  std::vector<std::array<double, 3> > points;
  for(auto v : vertices(box))
    points.push_back({box.point(v).x(), box.point(v).y(), box.point(v).z()});
  std::vector<std::array<std::size_t, 3> > triangles;
  for(auto f : faces(box))
  {
    std::array<std::size_t, 3> t;
    int i = 0;
    for(auto v : vertices_around_face(halfedge(f, box), box))
      t[i++] = std::size_t(v);
    triangles.push_back(t);
  }
  const auto tets = CGAL::Polycube::tetrahedralize_surface(points, triangles);
  std::cout << "box: energy " << r.energy << ", " << tets.tetrahedra.size() << " tetrahedra" << std::endl;
  return r.success && !tets.tetrahedra.empty() ? 0 : 1;
}
