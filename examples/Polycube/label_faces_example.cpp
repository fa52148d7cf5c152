// Rotates a closed triangle mesh to the axes its faces look most along when that gains enough (as
// `polycut --orientation best` does), labels its faces with the PolyCut initial labeling (§3.1),
// improves it by hill climbing (§3.2) into a valid labeling with monotone boundaries, and writes
// the labels and a coloured PLY (of the rotated mesh).
//   label_faces_example [mesh.off] [compactness]
#include <CGAL/Polycube/IO/labels.h>
#include <CGAL/Polycube/axis_orientation.h>
#include <CGAL/Polycube/hill_climbing.h>
#include <CGAL/Polycube/label_faces.h>
#include <CGAL/Polycube/read_input_mesh.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <array>
#include <iostream>
#include <string>
#include <vector>

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;
namespace PC = CGAL::Polycube;

int main(int argc, char** argv)
{
  const std::string filename = argc > 1 ? argv[1] : CGAL_POLYCUBE_EXAMPLE_DATA "/elephant.off";
  const double compactness = argc > 2 ? std::stod(argv[2]) : 3.;

  Mesh mesh;
  PC::Input_report input;
  try
  {
    PC::read_input_mesh(filename, mesh, input);
  }
  catch(const PC::Input_error& e)
  {
    std::cerr << filename << ": " << e.what() << std::endl;
    return EXIT_FAILURE;
  }

  // a PolyCube is made of axis-aligned faces: a part given at an angle is rotated first
  const PC::Axis_orientation orientation = PC::best_axis_orientation(mesh);
  std::cout << "misalignment " << orientation.input_misalignment << ", " << orientation.misalignment
            << " after a rotation of " << orientation.angle << " degrees";
  if(orientation.gain() >= 0.25)
  {
    for(Mesh::Vertex_index v : vertices(mesh))
    {
      const K::Point_3& p = mesh.point(v);
      const std::array<double, 3> q = orientation.rotate({{p.x(), p.y(), p.z()}});
      mesh.point(v) = K::Point_3(q[0], q[1], q[2]);
    }
    std::cout << ": rotated";
  }
  std::cout << "\n";

  auto label = mesh.add_property_map<Mesh::Face_index, std::size_t>("f:label", 0).first;
  const PC::Initial_labeling_result r = PC::label_faces(mesh, label, PC::parameters::compactness(compactness));
  if(!r.success)
  {
    std::cerr << "graph cut failed: " << r.message << std::endl;
    return EXIT_FAILURE;
  }

  std::vector<std::size_t> labels(mesh.number_of_faces());
  std::size_t per_label[PC::NUMBER_OF_LABELS] = {0, 0, 0, 0, 0, 0};
  for(Mesh::Face_index f : faces(mesh))
  {
    labels[std::size_t(f)] = label[f];
    ++per_label[label[f]];
  }
  std::cout << filename << ": " << mesh.number_of_faces() << " faces, energy " << r.energy << ", "
            << r.split_corners << " corners split\n";
  for(std::size_t l = 0; l < PC::NUMBER_OF_LABELS; ++l)
    std::cout << "  " << PC::label_name(l) << ": " << per_label[l] << " faces\n";

  // §3.2: hill climbing on the same energy
  const PC::Labeling_energy energy(mesh, PC::parameters::compactness(compactness));
  const PC::Hill_climbing_result hc = PC::hill_climb(mesh, energy, labels);
  PC::Segmentation<Mesh> seg(mesh, labels);
  std::cout << "hill climbing: " << hc.iterations << " iterations, " << hc.stop_reason << "; "
            << seg.number_of_charts() << " charts, " << seg.number_of_corners() << " corners, "
            << (hc.valid ? "valid" : "not valid") << ", " << (hc.all_monotone ? "all-monotone" : "not all-monotone")
            << "\n";
  PC::IO::write_labels("labels.txt", labels);
  PC::IO::write_segmentation_PLY("segmentation.ply", mesh, labels);
  std::cout << "wrote labels.txt and segmentation.ply\n";
  return EXIT_SUCCESS;
}
