// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// The last repairs of an exact PolyCube (exact_polycube.h) whose untangling left inverted
// elements, in this order, each run while some are left:
//  1. greedy moves of single vertices toward the centroid of their neighbours, kept when their star
//     has fewer inverted elements; chart sides folded back past a corner placed again by arc length
//     first, when that ends better (deformation_local_moves.h, deformation_unfold_sides.h);
//  2. triangles alone in their chart at a corner relabeled (deformation_local_moves.h);
//  3. the faces of one chart around a boundary vertex of an inverted triangle relabeled to the
//     chart across it (deformation_fan_relabel.h);
//  4. charts with inverted triangles embedded again in their PolyCube face, the volume untangled
//     with the surface fixed (deformation_chart_embedding.h);
//  5. interior edges of inverted tetrahedra split (deformation_edge_split.h), then edges collapsed
//     (deformation_edge_collapse.h), then cavities of a few interior vertices filled again by a
//     cone (deformation_cavity_refill.h), then flips (deformation_tet_flips.h), each followed by the
//     greedy moves.
// Steps 2 and 3 change the labels (each relabeling accepted by `no_new_defects`); steps 5 change
// the tetrahedral mesh (the input stays a valid mesh of the same surface).

#ifndef CGAL_POLYCUBE_INTERNAL_DEFORMATION_LAST_REPAIRS_H
#define CGAL_POLYCUBE_INTERNAL_DEFORMATION_LAST_REPAIRS_H

#include <CGAL/Polycube/internal/deformation_cavity_refill.h>
#include <CGAL/Polycube/internal/deformation_chart_embedding.h>
#include <CGAL/Polycube/internal/deformation_corner_repair.h>
#include <CGAL/Polycube/internal/deformation_edge_collapse.h>
#include <CGAL/Polycube/internal/deformation_edge_split.h>
#include <CGAL/Polycube/internal/deformation_fan_relabel.h>
#include <CGAL/Polycube/internal/deformation_foldover_free.h>
#include <CGAL/Polycube/internal/deformation_local_moves.h>
#include <CGAL/Polycube/internal/deformation_tet_flips.h>
#include <CGAL/Polycube/internal/deformation_tet_mesh.h>
#include <CGAL/Polycube/internal/deformation_unfold_sides.h>

#include <chrono>
#include <cstddef>
#include <iostream>
#include <vector>

namespace CGAL {
namespace Polycube {
namespace internal {

// what the last repairs did (the fields of Polycube_result of the same names)
struct Last_repairs
{
  std::size_t local_moves = 0;
  std::size_t unfolded_sides = 0;
  std::size_t locally_relabeled_faces = 0;
  std::size_t fan_relabeled_faces = 0;
  std::size_t reembedded_charts = 0;
  std::size_t refined_edges = 0;
  std::size_t collapsed_edges = 0;
  std::size_t refilled_cavities = 0;
  std::size_t tetrahedron_flips = 0;
};

// The repairs above on the exact PolyCube `h` of `tets` (input surface `points`, `tris`, `labels`;
// `diag` the diagonal of the input's bounding box). The relabelings run when `n_repairs > 0` (the number of corner
// repairs of relabel_corners_locally()); the charts are embedded again when `reembed_charts`, with
// the untangler's settings returned by `reembedding_settings()` at that time.
template <class ReembeddingSettings>
Last_repairs repair_last_inverted_elements(Tetrahedral_mesh& tets, const std::vector<Tri>& tris,
                                           const std::vector<Vec3>& points, std::vector<std::size_t>& labels,
                                           std::vector<Vec3>& h, double diag, unsigned int n_repairs,
                                           const Labeling_acceptance& no_new_defects, bool reembed_charts,
                                           const ReembeddingSettings& reembedding_settings, bool verbose)
{
  Last_repairs c;
  // a side whose vertices are folded back past a corner (or out of order along its edge) inverts
  // the triangles on both of its sides together: placed again by arc length, then the greedy
  // moves; kept when that ends with fewer inverted elements than the greedy moves alone
  std::vector<Vec3> g = h;
  c.local_moves = greedy_local_untangling(tets, tris, labels, points.size(), h);
  const std::size_t unfolded =
    unfold_chart_sides(compute_charts(tris, labels), tris, points, g, 1e-9 * diag);
  if(unfolded > 0)
  {
    const std::size_t moves = greedy_local_untangling(tets, tris, labels, points.size(), g);
    const std::size_t with = count_inverted_tetrahedra(tets, g) +
                             count_flipped_triangles(tris, labels, g);
    const std::size_t without = count_inverted_tetrahedra(tets, h) +
                                count_flipped_triangles(tris, labels, h);
    if(verbose)
      std::cerr << "polycube: " << unfolded << " chart sides placed again by arc length and " << moves
                << " greedy local moves: " << with << " inverted elements, against " << without << " with "
                << c.local_moves << " greedy local moves alone" << std::endl;
    if(with < without)
    {
      h.swap(g);
      c.unfolded_sides = unfolded;
      c.local_moves = moves;
    }
  }
  else if(verbose)
    std::cerr << "polycube: " << c.local_moves << " greedy local moves" << std::endl;
  // triangles alone in their chart at a corner that stay inverted (the repair rounds were cut
  // short): relabeled, their vertices snapped to their new chart planes, greedy moves again
  if(n_repairs > 0)
  {
    c.locally_relabeled_faces =
      relabel_corners_locally(tets, tris, labels, points.size(), h, no_new_defects, n_repairs);
    if(verbose && c.locally_relabeled_faces > 0)
      std::cerr << "polycube: " << c.locally_relabeled_faces << " faces relabeled at corners after the untangling: "
                << count_inverted_tetrahedra(tets, h) + count_flipped_triangles(tris, labels, h)
                << " inverted elements" << std::endl;
  }
  // triangles still inverted next to a chart boundary: the faces of one chart around one of
  // their boundary vertices relabeled to the chart across it (the side moves across the vertex),
  // snapped to their new planes, greedy moves again; kept when fewer elements are inverted
  if(n_repairs > 0 && count_flipped_triangles(tris, labels, h) > 0)
  {
    const auto t_fans = std::chrono::steady_clock::now();
    c.fan_relabeled_faces =
      relabel_fans_locally(tets, tris, labels, points.size(), h, no_new_defects);
    if(verbose)
      std::cerr << "polycube: " << c.fan_relabeled_faces << " faces relabeled around boundary vertices of inverted triangles: "
                << count_inverted_tetrahedra(tets, h) + count_flipped_triangles(tris, labels, h)
                << " inverted elements, " << std::chrono::duration<double>(std::chrono::steady_clock::now() - t_fans).count() << " s" << std::endl;
  }
  // charts with inverted triangles embedded again in their PolyCube face (mean value weights),
  // the volume untangled with the surface fixed, then the greedy moves; kept when that ends with
  // fewer inverted elements (its untangling has a quarter of the untangling work of its own)
  if(count_flipped_triangles(tris, labels, h) > 0 && reembed_charts)
  {
    const Foldover_free_untangler::Settings fs = reembedding_settings();
    Chart_reembedding re =
      reembed_inverted_charts(tets, compute_charts(tris, labels), tris, points, labels, h, diag, fs);
    if(verbose && re.charts == 0)
      std::cerr << "polycube: no chart embedded again (" << re.inverted_charts << " charts with inverted triangles, "
                << re.invalid_charts << " of them with an invalid PolyCube face)" << std::endl;
    if(re.charts > 0)
    {
      const std::size_t moves = greedy_local_untangling(tets, tris, labels, points.size(), re.points);
      const std::size_t with = count_inverted_tetrahedra(tets, re.points) +
                               count_flipped_triangles(tris, labels, re.points);
      const std::size_t without = count_inverted_tetrahedra(tets, h) +
                                  count_flipped_triangles(tris, labels, h);
      if(verbose)
        std::cerr << "polycube: " << re.charts << " charts embedded again (" << re.moved_vertices
                  << " surface vertices), the volume untangled and " << moves << " greedy local moves: " << with
                  << " inverted elements, against " << without << std::endl;
      if(with < without)
      {
        h.swap(re.points);
        c.reembedded_charts = re.charts;
        c.local_moves += moves;
      }
    }
  }
  // tetrahedra still inverted: interior edges around them split at a new free vertex, then the
  // greedy moves again
  for(unsigned int pass = 0; pass < 4 && count_inverted_tetrahedra(tets, h) > 0; ++pass)
  {
    const std::size_t split = split_edges_of_inverted_tetrahedra(tets, h, tris, 1);
    if(split == 0)
      break;
    c.refined_edges += split;
    c.local_moves += greedy_local_untangling(tets, tris, labels, points.size(), h);
  }
  if(c.refined_edges > 0)
  {
    if(verbose)
      std::cerr << "polycube: " << c.refined_edges << " edges of inverted tetrahedra split: "
                << count_inverted_tetrahedra(tets, h) << " tetrahedra inverted" << std::endl;
  }
  // tetrahedra still inverted: edges from one of their interior vertices collapsed, when the
  // input stays positive and fewer tetrahedra of the star are inverted, then the greedy moves again
  for(unsigned int pass = 0; pass < 4 && count_inverted_tetrahedra(tets, h) > 0; ++pass)
  {
    const std::size_t collapsed = collapse_edges_of_inverted_tetrahedra(tets, h, 1);
    if(collapsed == 0)
      break;
    c.collapsed_edges += collapsed;
    c.local_moves += greedy_local_untangling(tets, tris, labels, points.size(), h);
  }
  if(verbose && c.collapsed_edges > 0)
    std::cerr << "polycube: " << c.collapsed_edges << " edges of inverted tetrahedra collapsed: "
              << count_inverted_tetrahedra(tets, h) << " tetrahedra inverted" << std::endl;
  // tetrahedra still inverted: a few interior vertices around them removed together, and their
  // cavity filled again by a cone from one new vertex (when it sees the cavity's boundary from
  // inside in the input), then the greedy moves again
  if(count_inverted_tetrahedra(tets, h) > 0)
  {
    c.refilled_cavities = refill_cavities_of_inverted_tetrahedra(tets, h);
    if(c.refilled_cavities > 0)
    {
      c.local_moves += greedy_local_untangling(tets, tris, labels, points.size(), h);
      if(verbose)
        std::cerr << "polycube: " << c.refilled_cavities << " cavities of inverted tetrahedra filled again: "
                  << count_inverted_tetrahedra(tets, h) << " tetrahedra inverted" << std::endl;
    }
  }
  // tetrahedra still inverted with every vertex kept (a surface triangle on its chart plane and an
  // interior vertex a hair outside it): flipped away, in the input and in the PolyCube, when the
  // new tetrahedra are positive in the input; then the greedy moves again
  if(count_inverted_tetrahedra(tets, h) > 0)
  {
    c.tetrahedron_flips = flip_inverted_tetrahedra(tets, h, tris, labels);
    if(c.tetrahedron_flips > 0)
    {
      c.local_moves += greedy_local_untangling(tets, tris, labels, points.size(), h);
      if(verbose)
        std::cerr << "polycube: " << c.tetrahedron_flips << " flips of inverted tetrahedra: "
                  << count_inverted_tetrahedra(tets, h) << " tetrahedra inverted" << std::endl;
    }
  }
  return c;
}

} // namespace internal
} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_INTERNAL_DEFORMATION_LAST_REPAIRS_H
