// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// The charts that keep inverted triangles after the untangling are embedded again in their PolyCube
// face, as in §4 of the paper ("we first map each chart boundary to its corresponding PolyCube edge
// using arc-length parameterization. We then use ... mean-value coordinates to position the
// interior chart vertices"). The interior vertices of a chart are placed at the convex combination
// of their neighbours with Floater's mean value weights, measured on the input surface: with a
// convex face (a rectangle) and ordered sides the result has no inverted triangle, unless an
// interior edge joins two vertices of one side (Floater 2003); with a concave face it may have some. The boundary is kept where it is, or its sides out of order
// along their PolyCube edges are placed again by arc length, or all of its sides are. On a concave
// face the mean value embedding can fold: the chart's triangles are then untangled in their plane,
// the boundary fixed (the two-dimensional problem of Garanzha et al.), from the mean value
// embedding or from where the interior vertices were. A chart takes the variant with the fewest
// inverted triangles in it, when fewer than before, then the fewest in its neighbours. The charts
// embedded again are then fixed, and the other charts (in their planes) and the volume untangled
// around them.

#ifndef CGAL_POLYCUBE_INTERNAL_DEFORMATION_CHART_EMBEDDING_H
#define CGAL_POLYCUBE_INTERNAL_DEFORMATION_CHART_EMBEDDING_H

#include <CGAL/Polycube/internal/deformation_foldover_free.h>
#include <CGAL/Polycube/internal/deformation_hard_planarity.h>
#include <CGAL/Polycube/internal/deformation_unfold_sides.h>
#include <CGAL/Polycube/internal/polycube_chart_polygons.h>

#include <Eigen/Sparse>
#include <Eigen/SparseLU>

#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

namespace CGAL {
namespace Polycube {
namespace internal {

// the mean value weight of the directed edge from vertex `from` of a triangle to one of its other
// vertices, for the angle `angle` at `from`: tan(angle / 2) / length; 1 when the input triangle is
// degenerate there
inline double mean_value_weight(double angle, double length)
{
  const double w = std::tan(0.5 * angle) / length;
  return std::isfinite(w) && w > 0. ? w : 1.;
}

// places the interior vertices (on chart c only) of the triangles `faces` of chart c, in the plane
// of the chart, at the mean value combination of their neighbours (weights from `ref`), the
// boundary vertices staying where they are in p. Returns false (p unchanged) when the solve fails.
inline bool embed_chart_interior(const std::vector<std::size_t>& faces, const std::vector<Tri>& tris,
                                 const std::vector<std::size_t>& charts_at, std::size_t label,
                                 const std::vector<Vec3>& ref, std::vector<Vec3>& p)
{
  std::vector<std::size_t> local;
  std::vector<std::size_t> index_of;
  auto index = [&](std::size_t v) -> std::size_t {
    if(charts_at[v] != 1)
      return std::size_t(-1);
    if(index_of.size() <= v)
      index_of.resize(v + 1, std::size_t(-1));
    if(index_of[v] == std::size_t(-1))
    {
      index_of[v] = local.size();
      local.push_back(v);
    }
    return index_of[v];
  };
  for(std::size_t f : faces)
    for(std::size_t v : tris[f])
      index(v);
  if(local.empty())
    return true;
  const std::pair<int, int> ij = in_plane_axes(label);
  const Eigen::Index n = Eigen::Index(local.size());
  std::vector<Eigen::Triplet<double> > entries;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n, 2);
  for(std::size_t f : faces)
    for(int k = 0; k < 3; ++k)
    {
      const std::size_t a = tris[f][k], b = tris[f][(k + 1) % 3], c = tris[f][(k + 2) % 3];
      const std::size_t ia = index(a);
      if(ia == std::size_t(-1))
        continue;
      const Vec3 ab = sub3(ref[b], ref[a]), ac = sub3(ref[c], ref[a]);
      const double angle = std::atan2(norm3(cross3(ab, ac)), dot3(ab, ac));
      for(std::size_t o : {b, c})
      {
        const double w = mean_value_weight(angle, norm3(o == b ? ab : ac));
        entries.emplace_back(Eigen::Index(ia), Eigen::Index(ia), w);
        const std::size_t io = index(o);
        if(io != std::size_t(-1))
          entries.emplace_back(Eigen::Index(ia), Eigen::Index(io), -w);
        else
        {
          rhs(Eigen::Index(ia), 0) += w * p[o][ij.first];
          rhs(Eigen::Index(ia), 1) += w * p[o][ij.second];
        }
      }
    }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(entries.begin(), entries.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double> > lu;
  lu.compute(A);
  if(lu.info() != Eigen::Success)
    return false;
  const Eigen::MatrixXd x = lu.solve(rhs);
  if(lu.info() != Eigen::Success || !x.allFinite())
    return false;
  for(Eigen::Index i = 0; i < n; ++i)
  {
    p[local[std::size_t(i)]][ij.first] = x(i, 0);
    p[local[std::size_t(i)]][ij.second] = x(i, 1);
  }
  return true;
}

// untangles the triangles `faces` of one chart (label `label`) in its plane, the vertices on other
// charts too (the boundary) fixed: the two-dimensional problem of Garanzha et al. (a simple
// polygon with a fixed boundary), which the mean value embedding does not solve on a concave
// face. The reference shapes are the input triangles `ref`; only the in-plane coordinates of the
// interior vertices of the chart move in p.
inline Foldover_free_statistics untangle_chart_in_plane(const std::vector<std::size_t>& faces, const std::vector<Tri>& tris,
                                                        const std::vector<std::size_t>& charts_at, std::size_t label,
                                                        const std::vector<Vec3>& ref, std::vector<Vec3>& p,
                                                        const Foldover_free_untangler::Settings& settings)
{
  // the chart's vertices, numbered locally; one unknown per coordinate
  std::vector<std::size_t> local, index_of(p.size(), std::size_t(-1));
  std::vector<Tri> chart_tris;
  chart_tris.reserve(faces.size());
  for(std::size_t f : faces)
  {
    Tri t = tris[f];
    for(std::size_t& v : t)
    {
      if(index_of[v] == std::size_t(-1))
      {
        index_of[v] = local.size();
        local.push_back(v);
      }
      v = index_of[v];
    }
    chart_tris.push_back(t);
  }
  const std::size_t n = local.size();
  Tetrahedral_mesh reference;
  reference.points.resize(n);
  reference.number_of_surface_points = n;
  std::vector<Vec3> q(n);
  for(std::size_t i = 0; i < n; ++i)
  {
    reference.points[i] = ref[local[i]];
    q[i] = p[local[i]];
  }
  Reduced_coordinates rc;
  for(int a = 0; a < 3; ++a)
  {
    rc.var[std::size_t(a)].resize(n);
    for(std::size_t i = 0; i < n; ++i)
      rc.var[std::size_t(a)][i] = i;
    rc.offset[std::size_t(a)] = std::size_t(a) * n;
  }
  rc.size = 3 * n;
  const std::pair<int, int> ij = in_plane_axes(label);
  std::vector<double> x(rc.size);
  std::vector<char> fixed(rc.size, 1);
  for(std::size_t i = 0; i < n; ++i)
    for(int a = 0; a < 3; ++a)
    {
      x[rc.index(i, a)] = q[i][a];
      if(charts_at[local[i]] == 1 && (a == ij.first || a == ij.second))
        fixed[rc.index(i, a)] = 0;
    }
  Foldover_free_untangler::Settings s = settings;
  s.fixed_planes = true;
  s.rings = 0;
  s.fixed_unknowns = &fixed;
  s.log = nullptr;
  const std::vector<std::size_t> chart_labels(chart_tris.size(), label);
  Foldover_free_untangler untangler(reference, chart_tris, chart_labels, rc, s);
  untangler.run(x);
  rc.points(x, q);
  for(std::size_t i = 0; i < n; ++i)
    p[local[i]] = q[i];
  return untangler.statistics();
}

struct Chart_reembedding
{
  std::vector<Vec3> points;
  std::size_t inverted_charts = 0; // charts with inverted triangles (first pass)
  std::size_t invalid_charts = 0;  // of these, those whose PolyCube face is not a valid polygon
  std::size_t charts = 0;         // charts embedded again
  std::size_t moved_vertices = 0; // surface vertices moved by the embeddings (before the untangling)
  Foldover_free_statistics untangling;
};

// `h` is an exact PolyCube configuration of the tetrahedral mesh whose first `input.size()` points
// are the surface. The charts with inverted triangles whose PolyCube face is a valid polygon are
// embedded again when a variant leaves fewer in the chart (two passes: a placed side can invert
// triangles of a neighbour, which the second pass may embed again), then the embedded charts are
// fixed and the other charts (in their planes) and the volume are untangled with `settings`.
// `charts` is 0 (and the points are h) when no chart was embedded again.
inline Chart_reembedding reembed_inverted_charts(const Tetrahedral_mesh& tets, const Chart_decomposition& cd,
                                                 const std::vector<Tri>& tris, const std::vector<Vec3>& input,
                                                 const std::vector<std::size_t>& labels, const std::vector<Vec3>& h,
                                                 double diag, const Foldover_free_untangler::Settings& settings)
{
  Chart_reembedding re;
  re.points = h;
  std::vector<Vec3>& p = re.points;
  const Chart_loops cl = chart_loops(cd, tris, input.size());
  const std::size_t nc = cd.chart_label.size();
  std::vector<std::vector<std::size_t> > chart_faces(nc);
  for(std::size_t f = 0; f < tris.size(); ++f)
    chart_faces[cd.face_chart[f]].push_back(f);
  auto flipped_in = [&](std::size_t c, const std::vector<Vec3>& q) {
    std::size_t k = 0;
    for(std::size_t f : chart_faces[c])
      k += is_flipped_triangle(tris[f], labels[f], q) ? 1 : 0;
    return k;
  };
  // a new boundary of c changes only the triangles of c and of its neighbours
  auto flipped_around = [&](std::size_t c, const std::vector<Vec3>& q) {
    std::size_t k = flipped_in(c, q);
    for(std::size_t d : cd.chart_neighbors[c])
      k += flipped_in(d, q);
    return k;
  };
  // the surface vertices of the charts embedded again: fixed in the untangling
  std::vector<char> embedded(input.size(), 0);
  for(int pass = 0; pass < 2; ++pass)
  {
    bool changed = false;
    for(std::size_t c = 0; c < nc; ++c)
    {
      const std::size_t before = flipped_in(c, p);
      if(before == 0)
        continue;
      re.inverted_charts += pass == 0 ? 1 : 0;
      if(!chart_polygon_is_valid(cl, cd, c, p, 1e-9 * diag))
      {
        re.invalid_charts += pass == 0 ? 1 : 0;
        continue;
      }
      // the boundary kept, its sides out of order placed by arc length, or all of it: the variant
      // with the fewest inverted triangles in c (fewer than before), then the fewest in its
      // neighbours (the untangling below then works on these); a vertex of a chart embedded before
      // must stay
      std::pair<std::size_t, std::size_t> best(0, 0);
      std::vector<Vec3> best_points;
      for(int variant = 0; variant < 3; ++variant)
      {
        std::vector<Vec3> q = p;
        for(const Chart_loop& loop : cl.loops[c])
          for(std::size_t s = 0; variant > 0 && s < loop.corners.size(); ++s)
            if(variant == 2 || !side_is_ordered(loop, s, q, 1e-9 * diag))
              place_side_by_arc_length(loop, s, input, q);
        if(variant == 1 && q == p)
          continue;
        bool kept = true;
        for(const Chart_loop& loop : cl.loops[c])
          for(std::size_t v : loop.vertices)
            kept = kept && (!embedded[v] || q[v] == p[v]);
        if(!kept)
          continue;
        // the interior where it is, or at its mean value embedding; untangled in the plane when
        // triangles of c are inverted
        for(int interior = 0; interior < 2; ++interior)
        {
          std::vector<Vec3> r = q;
          if(interior == 1 && !embed_chart_interior(chart_faces[c], tris, cl.charts_at, cd.chart_label[c], input, r))
            continue;
          if(flipped_in(c, r) > 0)
            untangle_chart_in_plane(chart_faces[c], tris, cl.charts_at, cd.chart_label[c], input, r, settings);
          // fewer inverted triangles in c than before, then the fewest around
          const std::size_t in = flipped_in(c, r);
          if(in >= before)
            continue;
          const std::pair<std::size_t, std::size_t> k(in, flipped_around(c, r));
          if(best_points.empty() || k < best)
          {
            best = k;
            best_points.swap(r);
          }
        }
      }
      if(best_points.empty())
        continue;
      p.swap(best_points);
      for(std::size_t v : cd.chart_vertices[c])
        embedded[v] = 1;
      changed = true;
      ++re.charts;
    }
    if(!changed)
      break;
  }
  if(re.charts == 0)
    return re;
  for(std::size_t v = 0; v < input.size(); ++v)
    re.moved_vertices += p[v] != h[v] ? 1 : 0;
  // the rest follows: the embedded charts fixed, the other charts (in their planes) and the volume
  // untangled
  const std::array<Axis_variables, 3> avs = all_axis_variables(cd, tris, h.size());
  const Reduced_coordinates rc = reduced_coordinates(avs);
  std::vector<char> fixed;
  std::vector<double> x = rc.unknowns(p, embedded, fixed);
  Foldover_free_untangler::Settings s = settings;
  s.fixed_planes = true;
  s.fixed_unknowns = &fixed;
  Foldover_free_untangler untangler(tets, tris, labels, rc, s);
  untangler.run(x);
  rc.points(x, p);
  re.untangling = untangler.statistics();
  return re;
}

} // namespace internal
} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_INTERNAL_DEFORMATION_CHART_EMBEDDING_H
