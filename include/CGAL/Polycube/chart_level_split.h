// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// Charts split at a level of their axis, chosen by the caller: typically the charts whose PolyCube
// face is not a valid polygon (a strip over a knot that passes over itself, whose projection
// crosses itself) or that have a handle. The walls between the parts below and above the level
// become charts of another axis (steps); the search of hill_climb() then removes what the split
// leaves invalid or not monotone.

#ifndef CGAL_POLYCUBE_CHART_LEVEL_SPLIT_H
#define CGAL_POLYCUBE_CHART_LEVEL_SPLIT_H

#include <CGAL/Polycube/hill_climbing.h>
#include <CGAL/Polycube/Labeling_energy.h>
#include <CGAL/Polycube/Segmentation.h>
#include <CGAL/Polycube/turning_points.h>
#include <CGAL/Polycube/internal/chart_split.h>
#include <CGAL/Polycube/internal/polycube_plane_order.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Polycube {

/*!
 * \ingroup PkgPolycubeRef
 * The result of `split_charts_at_levels()`.
 */
struct Level_split_result
{
  bool found = false;                 ///< a valid, all-monotone labeling other than the input was found
  std::vector<std::size_t> labels;    ///< that labeling (empty if not `found`)
  std::size_t charts = 0;             ///< the charts split (those of the faces given)
  double quantile = 0.;               ///< the quantile of the charts' face heights it was split at
  bool hole_cut = false;              ///< it was a cut through the holes of charts with several loops (`quantile` is then 0)
  std::size_t rings = 0;              ///< the rings of faces its walls were widened by
  bool searched = false;              ///< it was searched from (the split alone was not valid and all-monotone)
  std::size_t splits_tried = 0;       ///< split labelings made
  std::size_t searches = 0;           ///< searches run from them
  std::size_t unrealizable_score = 0; ///< its realizability score (as `Hill_climbing_result::unrealizable_score`, the overlapping sides counted)
};

/*!
 * \ingroup PkgPolycubeRef
 * splits the charts of `labels` that contain a face of `chart_faces` at a level of their axis and
 * returns the most realizable valid, all-monotone labeling found.
 *
 * For each quantile q of 0.5, 0.4, 0.6, 0.3, 0.7 and each width (0 or 1 ring of faces), every such chart
 * of axis a is split at the level t, the quantile q of the heights (coordinate a) of its face centroids:
 * its faces whose vertices lie on both sides of t (or on it) become walls between its faces below
 * t and above t, which become charts at two heights (as the PolyCube of a slope has a step). Each wall
 * (faces sharing an edge) takes the label of another axis than a along which its faces' area-weighted
 * normals lean most, among those not opposite to a chart it touches; the pieces of the chart left
 * with fewer than 10 faces join the walls. A chart with several boundary loops (a face with holes,
 * such as where a tunnel passes through it, whose holes can land outside it in the PolyCube) is also
 * cut through the centre of each of its inner loops, at a level of each of its two other axes b in
 * turn, the walls labeled along b: its pieces then have no hole (each width too). These cuts are
 * made only when no level split gives a labeling, and have their own `max_searches`. A split
 * labeling that is valid and all-monotone is a
 * result as it is; from the others (fewest defects and turning points first, at most
 * `max_searches`), the search of `hill_climb()` is run (`energy`, `np`), whose valid, all-monotone
 * result is one when it differs from `labels`. The result with the lowest realizability score (then
 * the lowest energy) is returned.
 *
 * This is not in the paper. A chart whose PolyCube face crosses itself, such as a strip along the
 * top of a knot that passes over itself, is realized once the parts at two heights are two charts;
 * the realizability score does not see it, so the caller judges the result (e.g. by its exact PolyCube).
 *
 * \tparam TriangleMesh a model of `FaceListGraph`, the mesh of `energy`
 * \tparam NamedParameters a sequence of named parameters, those of `hill_climb()`
 * \pre `labels.size() == energy.number_of_faces()`, every face of `chart_faces` a face index of `tm`
 */
template <typename TriangleMesh, typename NamedParameters = parameters::Default_named_parameters>
Level_split_result split_charts_at_levels(const TriangleMesh& tm, const Labeling_energy& energy,
                                          const std::vector<std::size_t>& labels,
                                          const std::vector<std::size_t>& chart_faces,
                                          const NamedParameters& np = parameters::default_values(),
                                          std::size_t max_searches = 3)
{
  using parameters::choose_parameter;
  using parameters::get_parameter;
  CGAL_precondition(labels.size() == energy.number_of_faces());
  Level_split_result result;
  Segmentation<TriangleMesh> seg(tm);
  const std::vector<internal::Tri> tris = internal::segmentation_triangles(seg);
  const std::vector<internal::Vec3> points = internal::segmentation_points(seg);
  const internal::Chart_split_context x(tris, points, labels);
  std::vector<std::size_t> charts;
  for(std::size_t f : chart_faces)
  {
    CGAL_precondition(f < tris.size());
    charts.push_back(x.cd.face_chart[f]);
  }
  std::sort(charts.begin(), charts.end());
  charts.erase(std::unique(charts.begin(), charts.end()), charts.end());
  result.charts = charts.size();
  if(charts.empty())
    return result;
  // the face heights of each chart, sorted
  std::vector<std::vector<double> > heights(charts.size());
  for(std::size_t f = 0; f < tris.size(); ++f)
  {
    const std::size_t k = std::size_t(std::lower_bound(charts.begin(), charts.end(), x.cd.face_chart[f]) - charts.begin());
    if(k < charts.size() && charts[k] == x.cd.face_chart[f])
      heights[k].push_back(x.centroid[f][label_axis(x.cd.chart_label[charts[k]])]);
  }
  for(std::vector<double>& h : heights)
    std::sort(h.begin(), h.end());

  struct Split
  {
    std::vector<std::size_t> labels;
    double quantile;
    bool hole_cut;
    std::size_t rings, defects;
  };
  std::vector<Split> splits;
  // a split labeling made, with its defects, unless made before
  const auto add_split = [&](std::vector<std::size_t>&& l, double q, bool hole_cut, std::size_t rings) {
    if(std::any_of(splits.begin(), splits.end(), [&](const Split& s) { return s.labels == l; }))
      return;
    seg.update(l);
    const Segmentation_validity& va = seg.validity();
    Monotonicity_analysis mono;
    compute_turning_points(seg, mono, np);
    splits.push_back(Split{std::move(l), q, hole_cut, rings,
                           va.opposite_adjacencies + va.charts_with_few_neighbors + va.invalid_corners +
                             va.corner_free_loops + mono.turning_points.size()});
  };
  // the split `out[rings]` (or the widest made) applied to `l`
  const auto apply = [](const std::vector<internal::Chart_split>& out, std::size_t rings, std::vector<std::size_t>& l) {
    if(out.empty())
      return false;
    const internal::Chart_split& sp = out[std::min(rings, out.size() - 1)];
    for(std::size_t i = 0; i < sp.faces.size(); ++i)
      l[sp.faces[i]] = sp.label_of(i);
    return true;
  };
  for(double q : {0.5, 0.4, 0.6, 0.3, 0.7})
    for(std::size_t rings = 0; rings < 2; ++rings)
    {
      std::vector<std::size_t> l = labels;
      bool any = false;
      for(std::size_t k = 0; k < charts.size(); ++k)
      {
        const std::vector<double>& h = heights[k];
        std::vector<internal::Chart_split> out;
        internal::level_splits(x, charts[k], {h[std::size_t(std::lround(q * double(h.size() - 1)))]}, out, 2);
        any = apply(out, rings, l) || any;
      }
      if(any)
        add_split(std::move(l), q, false, rings);
    }
  double best_energy = std::numeric_limits<double>::infinity();
  std::size_t best_score = std::size_t(-1);
  const auto consider = [&](const std::vector<std::size_t>& l, const Split& s, bool searched) {
    if(l == labels)
      return;
    const std::size_t score = internal::unrealizable_labeling(tris, points, l, nullptr, true).score();
    const double e = energy.evaluate(l);
    if(score < best_score || (score == best_score && e < best_energy))
    {
      best_score = score;
      best_energy = e;
      result.found = true;
      result.labels = l;
      result.quantile = s.quantile;
      result.hole_cut = s.hole_cut;
      result.rings = s.rings;
      result.searched = searched;
      result.unrealizable_score = score;
    }
  };
  const bool absorb_slivers = choose_parameter(get_parameter(np, internal_np::absorb_sliver_charts), true);
  // the splits from `first` on, the fewest defects first: kept as they are when valid and
  // all-monotone, else searched from (at most `max_searches` searches from them)
  const auto evaluate = [&](std::size_t first) {
    const std::size_t searches_before = result.searches;
    result.splits_tried = splits.size();
    std::stable_sort(splits.begin() + std::ptrdiff_t(first), splits.end(),
                     [](const Split& p, const Split& q) { return p.defects < q.defects; });
    for(std::size_t i = first; i < splits.size(); ++i)
    {
      const Split& s = splits[i];
      if(s.defects == 0)
      {
        consider(s.labels, s, false);
        continue;
      }
      if(result.searches - searches_before >= max_searches)
        continue;
      ++result.searches;
      std::vector<std::size_t> l = s.labels;
      const Hill_climbing_result r = internal::hill_climb_search(tm, energy, l, np, absorb_slivers);
      if(r.valid && r.all_monotone)
        consider(l, s, true);
    }
  };
  evaluate(0);
  if(result.found)
    return result;
  // when no level gives one, the cuts through the holes (the inner loops are all but the widest in
  // the chart's plane), with a budget of searches of their own
  const std::size_t first_cut = splits.size();
  for(std::size_t offset = 1; offset < 3; ++offset)
    for(std::size_t rings = 0; rings < 2; ++rings)
    {
      std::vector<std::size_t> l = labels;
      bool any = false;
      for(std::size_t chart : charts)
      {
        const std::vector<internal::Chart_loop>& loops = x.cl.loops[chart];
        if(loops.size() < 2)
          continue;
        const std::size_t a = label_axis(x.cd.chart_label[chart]), b = (a + offset) % 3;
        std::vector<double> extent(loops.size(), 0.), centre(loops.size(), 0.);
        for(std::size_t i = 0; i < loops.size(); ++i)
        {
          std::array<double, 3> lo, hi;
          lo.fill(std::numeric_limits<double>::infinity());
          hi.fill(-std::numeric_limits<double>::infinity());
          for(std::size_t v : loops[i].vertices)
            for(std::size_t d = 0; d < 3; ++d)
            {
              lo[d] = std::min(lo[d], points[v][d]);
              hi[d] = std::max(hi[d], points[v][d]);
            }
          for(std::size_t d = 0; d < 3; ++d)
            if(d != a)
              extent[i] += hi[d] - lo[d];
          centre[i] = 0.5 * (lo[b] + hi[b]);
        }
        const std::size_t outer = std::size_t(std::max_element(extent.begin(), extent.end()) - extent.begin());
        for(std::size_t i = 0; i < loops.size(); ++i)
          if(i != outer)
          {
            std::vector<internal::Chart_split> out;
            internal::level_splits(x, chart, {centre[i]}, out, 2, 10, b);
            any = apply(out, rings, l) || any;
          }
      }
      if(any)
        add_split(std::move(l), 0., true, rings);
    }
  evaluate(first_cut);
  return result;
}

} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_CHART_LEVEL_SPLIT_H
