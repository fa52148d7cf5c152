// Labels the faces of a closed triangle mesh (graph cut §3.1, hill climbing §3.2), then computes
// the exact PolyCube of the labeling as the polycut command does (boundary optimization §3.2.2,
// exact PolyCube §4, and the same without the relabelings for realizability when these leave
// inverted elements), keeps the candidate with the fewest inverted elements and writes it.
//   polycube_of_labeling_example [mesh.off] [compactness]
// On the default mesh this takes about 40 s (2 cores); its PolyCube keeps inverted elements.
#include <CGAL/Polycube/hill_climbing.h>
#include <CGAL/Polycube/label_faces.h>
#include <CGAL/Polycube/polycube_candidates.h>
#include <CGAL/Polycube/polycube_chart_defects.h>
#include <CGAL/Polycube/read_input_mesh.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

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

  // the topological step: graph cut, then hill climbing on the same energy
  auto label = mesh.add_property_map<Mesh::Face_index, std::size_t>("f:label", 0).first;
  const PC::Initial_labeling_result r = PC::label_faces(mesh, label, PC::parameters::compactness(compactness));
  if(!r.success)
  {
    std::cerr << "graph cut failed: " << r.message << std::endl;
    return EXIT_FAILURE;
  }
  PC::Polycube_labeling labeling;
  labeling.source = "search";
  labeling.compactness = compactness;
  labeling.labels.resize(mesh.number_of_faces());
  for(Mesh::Face_index f : faces(mesh))
    labeling.labels[std::size_t(f)] = label[f];
  const PC::Labeling_energy energy(mesh, PC::parameters::compactness(compactness));
  const PC::Hill_climbing_result hc = PC::hill_climb(mesh, energy, labeling.labels);
  std::cout << filename << ": hill climbing " << hc.iterations << " iterations, " << hc.stop_reason << "\n";

  // the geometric step
  std::vector<PC::Polycube_candidate> candidates;
  try
  {
    PC::solve_polycube_labeling(mesh, labeling, candidates, PC::parameters::compactness(compactness));
  }
  catch(const std::exception& e)
  {
    std::cerr << "exact PolyCube failed: " << e.what() << std::endl;
    return EXIT_FAILURE;
  }
  for(const PC::Polycube_candidate& c : candidates)
    std::cout << "  " << c.source << (c.repair_realizability ? "" : " without relabelings for realizability") << ": "
              << c.polycube.tets.tetrahedra.size() << " tetrahedra, " << c.polycube.flipped_tetrahedra << " inverted, "
              << c.polycube.flipped_triangles << " triangles inverted, " << c.own_time() << " s\n";
  const PC::Polycube_candidate& kept = candidates[PC::fewest_inverted_candidate(candidates)];
  for(const std::string& w : kept.polycube.warnings)
    std::cout << "  warning: " << w << "\n";
  // why it is not clean, chart by chart (nothing when every chart is)
  for(const PC::Polycube_chart_defect& d : PC::polycube_chart_defects(mesh, kept.polycube))
    std::cout << "  chart of face " << d.face << " (" << PC::label_name(d.label) << ", " << d.faces << " faces, " << d.loops
              << " loops, genus " << d.genus << "): face " << d.polygon << ", " << d.inverted_triangles << " triangles inverted\n";
  if(!PC::write_polycube_off("polycube.off", mesh, kept.polycube))
  {
    std::cerr << "cannot write polycube.off" << std::endl;
    return EXIT_FAILURE;
  }
  std::cout << "wrote polycube.off (" << kept.inverted_elements() << " inverted elements)\n";
  return EXIT_SUCCESS;
}
