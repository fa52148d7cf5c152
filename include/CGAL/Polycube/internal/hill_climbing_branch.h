// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// The state shared by the six branches of the hill climbing (frozen charts, geometry) and the
// state of one branch (labels, accumulated perturbations, graph-cut solver, analysis).

#ifndef CGAL_POLYCUBE_INTERNAL_HILL_CLIMBING_BRANCH_H
#define CGAL_POLYCUBE_INTERNAL_HILL_CLIMBING_BRANCH_H

#include <CGAL/Polycube/Alpha_expansion.h>
#include <CGAL/Polycube/Labeling_energy.h>
#include <CGAL/Polycube/Multilabel_energy.h>
#include <CGAL/Polycube/internal/labeling_feasibility.h>
#include <CGAL/Polycube/internal/polycube_plane_order.h>
#include <CGAL/Polycube/label.h>
#include <CGAL/Polycube/chart_validity.h>
#include <CGAL/Polycube/turning_points.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

namespace CGAL {
namespace Polycube {
namespace internal {

// Something the search must remove, and where.
struct Hill_climbing_defect
{
  // UNREALIZABLE_CORNER: a corner at the end of a chart side that no choice of chart planes can
  // realize (polycube_plane_order.h), only looked for in valid, all-monotone labelings
  // CHART_HANDLE: a point of a handle cycle of a chart of genus > 0 (chart_handles.h), likewise only
  // looked for in valid, all-monotone labelings
  enum Kind { TURNING_POINT, HIGH_VALENCE_CORNER, CORNER_FREE_LOOP, SMALL_CHART, MISSING_LABEL, UNREALIZABLE_CORNER,
              CHART_HANDLE };
  Kind kind;
  std::array<double, 3> position; // unused for SMALL_CHART and MISSING_LABEL
  std::size_t chart;              // SMALL_CHART: the chart whose label is penalized; MISSING_LABEL: the label;
                                  // CHART_HANDLE: the label of the chart
};

template <typename Seg>
struct Hill_climbing_branch;

struct Hill_climbing_shared
{
  explicit Hill_climbing_shared(const Labeling_energy& e)
    : E(e), neighbors(face_neighbors(e)), frozen(e.number_of_faces(), 0),
      forbidden(e.number_of_faces(), 0), normal_labels(e.normal_labeling())
  {}

  template <typename Seg>
  void init_geometry(const Seg& seg, double radius_fraction)
  {
    const std::size_t nf = E.number_of_faces();
    centroids.assign(nf, {{0., 0., 0.}});
    std::array<double, 3> lo{{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
                              std::numeric_limits<double>::max()}};
    std::array<double, 3> hi{{-lo[0], -lo[1], -lo[2]}};
    for(std::size_t f = 0; f < nf; ++f)
    {
      for(int k = 0; k < 3; ++k)
      {
        const auto& p = seg.point(seg.halfedge_target(3 * f + k));
        for(int d = 0; d < 3; ++d)
        {
          centroids[f][d] += p[d] / 3.;
          lo[d] = (std::min)(lo[d], p[d]);
          hi[d] = (std::max)(hi[d], p[d]);
        }
      }
    }
    const double diag = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                  (hi[2] - lo[2]) * (hi[2] - lo[2]));
    radius = radius_fraction * diag;
    window = 1.5 * radius;
    sliver_faces = (std::max)(std::size_t(10), nf / 2000);
    total_area = 0.;
    for(std::size_t f = 0; f < nf; ++f)
      total_area += E.area(f);
  }

  // the geometry of the realizability check (polycube_plane_order.h), on the input points
  template <typename Seg>
  void init_realizability(const Seg& seg)
  {
    check_realizability = true;
    triangles.assign(seg.number_of_faces(), Tri{{0, 0, 0}});
    for(std::size_t f = 0; f < triangles.size(); ++f)
      for(std::size_t k = 0; k < 3; ++k)
        triangles[f][k] = seg.halfedge_target(3 * f + k);
    points.resize(seg.number_of_vertices());
    for(std::size_t v = 0; v < points.size(); ++v)
    {
      const auto& p = seg.point(v);
      points[v] = Vec3{{p[0], p[1], p[2]}};
    }
    adjacency = Triangle_adjacency(triangles);
    never_freeze.assign(E.number_of_faces(), 0);
    vertex_faces.assign(points.size(), {});
    for(std::size_t f = 0; f < triangles.size(); ++f)
      for(std::size_t v : triangles[f])
        vertex_faces[v].push_back(f);
  }

  // the faces of `faces` are no longer frozen and are never frozen again; the labels forbidden
  // next to frozen charts are recomputed. Returns the number of faces unfrozen.
  std::size_t unfreeze(const std::vector<std::size_t>& faces)
  {
    std::size_t n = 0;
    for(std::size_t f : faces)
    {
      never_freeze[f] = 1;
      if(frozen[f])
      {
        frozen[f] = 0;
        --number_of_frozen_faces;
        ++n;
      }
    }
    if(n == 0)
      return 0;
    std::fill(forbidden.begin(), forbidden.end(), std::uint8_t(0));
    for(std::size_t f = 0; f < frozen.size(); ++f)
      if(frozen[f])
        for(std::size_t g : neighbors[f])
          if(!frozen[g])
            forbidden[g] |= static_cast<std::uint8_t>((1u << frozen_labels[f]) | (1u << opposite_label(frozen_labels[f])));
    return n;
  }

  double squared_distance(std::size_t f, const std::array<double, 3>& p) const
  {
    const auto& c = centroids[f];
    return (c[0] - p[0]) * (c[0] - p[0]) + (c[1] - p[1]) * (c[1] - p[1]) + (c[2] - p[2]) * (c[2] - p[2]);
  }

  // cost of label l on face f in a branch with perturbation `bias` (null: none)
  double cost(std::size_t f, std::size_t l, const double* bias) const
  {
    if(forbidden[f] & (1u << l))
      return std::numeric_limits<double>::infinity();
    return E.fidelity(f, l) + (bias ? bias[f * NUMBER_OF_LABELS + l] : 0.);
  }

  // a good chart of `br` can be frozen when none of its faces is frozen or forbidden its label, and
  // no face outside it that shares an edge or a vertex with it carries its label
  template <typename Branch>
  bool can_freeze(const Branch& br, std::size_t c) const
  {
    const std::size_t L = br.seg.chart_label(c);
    for(std::size_t f : br.seg.chart_faces(c))
    {
      if(frozen[f] || (forbidden[f] & (1u << L)) || (!never_freeze.empty() && never_freeze[f]))
        return false;
      for(std::size_t g : neighbors[f])
        if(br.labels[g] == L && br.seg.face_chart(g) != c)
          return false;
    }
    return true;
  }

  // Freezes the good charts of one branch (the one with the most freezable charts, then the lowest
  // index): that branch stays feasible by construction, and the others are made feasible around
  // the new frozen charts, or take its labeling (see `after_freeze()`). Returns the number of charts
  // frozen; `freeze_source` is the branch they come from.
  template <typename Branch>
  std::size_t freeze_good_charts(std::vector<std::unique_ptr<Branch> >& branches)
  {
    newly_frozen.clear();
    freeze_source = branches.size();
    std::size_t best_count = 0;
    std::vector<std::vector<std::size_t> > candidates(branches.size());
    for(std::size_t b = 0; b < branches.size(); ++b)
    {
      const Branch& br = *branches[b];
      branches[b]->frozen_here = 0;
      for(std::size_t c = 0; c < br.seg.number_of_charts(); ++c)
        if(br.good_chart[c] && can_freeze(br, c))
          candidates[b].push_back(c);
      if(candidates[b].size() > best_count)
      {
        best_count = candidates[b].size();
        freeze_source = b;
      }
    }
    if(best_count == 0)
      return 0;
    Branch& br = *branches[freeze_source];
    for(std::size_t c : candidates[freeze_source])
    {
      const std::size_t L = br.seg.chart_label(c);
      for(std::size_t f : br.seg.chart_faces(c))
      {
        frozen[f] = 1;
        frozen_label_of(f) = L;
        newly_frozen.push_back(f);
        ++number_of_frozen_faces;
      }
      for(std::size_t f : br.seg.chart_faces(c))
        for(std::size_t g : neighbors[f])
          if(!frozen[g])
            forbidden[g] |= static_cast<std::uint8_t>((1u << L) | (1u << opposite_label(L)));
    }
    br.frozen_here = best_count;
    return best_count;
  }

  std::size_t& frozen_label_of(std::size_t f)
  {
    if(frozen_labels.size() != frozen.size())
      frozen_labels.assign(frozen.size(), 0);
    return frozen_labels[f];
  }

  template <typename Branch>
  Branch* best_branch(std::vector<std::unique_ptr<Branch> >& branches) const
  {
    Branch* best = branches.front().get();
    double best_energy = E.evaluate(best->labels);
    for(auto& br : branches)
    {
      if(br->score > best->score)
        continue;
      const double e = E.evaluate(br->labels);
      if(br->score < best->score || e < best_energy)
      {
        best = br.get();
        best_energy = e;
      }
    }
    return best;
  }


  const Labeling_energy& E;
  std::vector<std::vector<std::size_t> > neighbors;
  std::vector<std::array<double, 3> > centroids;
  std::vector<char> frozen;
  std::vector<std::size_t> frozen_labels;
  std::vector<std::uint8_t> forbidden; // bit l: label l forbidden (next to a frozen chart)
  std::vector<std::size_t> normal_labels; // the label closest to each face normal
  std::vector<std::size_t> newly_frozen;
  std::size_t number_of_frozen_faces = 0;
  std::size_t freeze_source = 0;
  double radius = 0., window = 0., total_area = 0., delta = 0.01;
  // slivers: charts of at most `sliver_faces` faces and 0.05 % of the area (absorbed when `absorb_slivers`)
  std::size_t sliver_faces = 10;
  bool absorb_slivers = true;
  std::size_t max_cycles = 4;
  // realizability (init_realizability())
  bool check_realizability = false;
  bool realizability_active = false; // the realizability defects are used (after the first valid, all-monotone labeling)
  std::vector<Tri> triangles;
  std::vector<Vec3> points;
  Triangle_adjacency adjacency;
  std::vector<char> never_freeze; // faces unfrozen for realizability
  std::vector<std::vector<std::size_t> > vertex_faces;
};

template <typename Seg>
struct Hill_climbing_branch
{
  Hill_climbing_branch(const typename Seg::Triangle_mesh& tm, const Hill_climbing_shared& shared, std::size_t dir,
                       const std::vector<std::size_t>& start)
    : direction(dir), labels(start), bias(start.size() * NUMBER_OF_LABELS, 0.),
      energy(new Multilabel_energy(shared.E.make_multilabel_energy())), solver(new Alpha_expansion(*energy)),
      seg(tm), step(shared.delta)
  {}

  // valid and all-monotone (the paper's goal)
  bool is_valid_monotone() const { return seg.is_valid() && mono.all_monotone(); }
  // and realizable, when the search checks it
  bool is_done() const { return is_valid_monotone() && (unrealizable == 0 || unrealizable == std::size_t(-1)); }

  template <typename NP>
  void analyse(const Hill_climbing_shared& shared, const NP& np)
  {
    seg.update(labels);
    compute_turning_points(seg, mono, np);
    const std::size_t nc = seg.number_of_charts();
    chart_split = nc > previous_charts && previous_charts != 0;
    previous_charts = nc;

    compute_chart_validity(seg, &mono, good_chart);
    has_turning_point.assign(nc, 0);
    for(std::size_t b = 0; b < seg.number_of_boundaries(); ++b)
      if(!mono.boundaries[b].is_monotone)
        has_turning_point[seg.boundary_left_chart(b)] = has_turning_point[seg.boundary_right_chart(b)] = 1;

    defects.clear();
    for(const Turning_point& tp : mono.turning_points)
      defects.push_back(Hill_climbing_defect{Hill_climbing_defect::TURNING_POINT, tp.position, tp.left_chart});
    for(std::size_t v : seg.corners())
      if(seg.vertex_valence(v) > 3)
        defects.push_back(Hill_climbing_defect{Hill_climbing_defect::HIGH_VALENCE_CORNER, seg.point(v), 0});
    for(std::size_t b = 0; b < seg.number_of_boundaries(); ++b)
      if(seg.boundary_is_loop(b))
      {
        const auto hs = seg.boundary_halfedges(b);
        const std::size_t n = hs.size();
        for(std::size_t k : {std::size_t(0), n / 2})
          defects.push_back(Hill_climbing_defect{Hill_climbing_defect::CORNER_FREE_LOOP,
                                                 seg.point(seg.halfedge_target(*(hs.begin() + k))),
                                                 seg.boundary_left_chart(b)});
      }
    std::array<std::size_t, NUMBER_OF_LABELS> charts_of_label{};
    for(std::size_t c = 0; c < nc; ++c)
      ++charts_of_label[seg.chart_label(c)];
    for(std::size_t c = 0; c < nc; ++c)
    {
      if(charts_of_label[seg.chart_label(c)] == 1)
        continue; // absorbing it would make its label disappear
      const bool few = seg.chart_has_few_neighbors(c);
      bool has_loop = false;
      for(std::size_t b : seg.chart_boundaries(c))
        has_loop = has_loop || seg.boundary_is_loop(b);
      // a chart with fewer than four neighbours that no turning point or loop will resolve:
      // penalize its label so that it is absorbed by its neighbours
      // (never a large chart: absorbing it would collapse the labeling)
      const bool tiny = seg.chart_area(c) < 0.005 * shared.total_area;
      const bool small = seg.chart_area(c) < 0.02 * shared.total_area;
      // a sliver (a few faces): valid by the rules, but its PolyCube face is usually squeezed
      // between its neighbours' planes; it is not frozen and is absorbed like a small chart
      const bool sliver = shared.absorb_slivers && seg.chart_faces(c).size() <= shared.sliver_faces &&
                          seg.chart_area(c) < 0.0005 * shared.total_area;
      if(sliver)
        good_chart[c] = 0;
      if(sliver || (few && (tiny || (small && !has_turning_point[c] && !has_loop))))
      {
        bool all_frozen = true;
        for(std::size_t f : seg.chart_faces(c))
          if(!shared.frozen[f])
            all_frozen = false;
        if(!all_frozen)
          defects.push_back(Hill_climbing_defect{Hill_climbing_defect::SMALL_CHART, {{0., 0., 0.}}, c});
      }
    }

    // how far from a valid, all-monotone labeling: defects, invalid charts, and (heavily) labels
    // that do not appear at all (a closed surface needs all six)
    std::array<bool, NUMBER_OF_LABELS> used{};
    for(std::size_t c = 0; c < nc; ++c)
      used[seg.chart_label(c)] = true;
    // a missing label (a closed surface needs all six): grow it where the normals point its way
    for(std::size_t l = 0; l < NUMBER_OF_LABELS; ++l)
    {
      if(used[l])
        missing_steps[l] = 0;
      else
        defects.push_back(Hill_climbing_defect{Hill_climbing_defect::MISSING_LABEL, {{0., 0., 0.}}, l});
    }
    // a valid, all-monotone labeling that no choice of chart planes realizes: the corners of its
    // contradictory sides and of its charts that do not turn as polygons are defects, and the
    // charts of those sides and at those corners are not good (not frozen)
    unrealizable = std::size_t(-1);
    unrealizable_charts.clear();
    const std::size_t defects_before_realizability = defects.size();
    std::size_t charts_made_not_good = 0;
    if(shared.check_realizability && seg.is_valid() && mono.all_monotone())
    {
      const Unrealizable_labeling u = unrealizable_labeling(shared.triangles, shared.points, labels, &shared.adjacency, true);
      unrealizable = u.score();
      if(unrealizable > 0 && shared.realizability_active)
      {
        std::vector<std::size_t> seg_chart(u.chart_faces.size(), 0);
        for(std::size_t f = 0; f < labels.size(); ++f)
          seg_chart[u.face_chart[f]] = seg.face_chart(f);
        std::vector<std::size_t> corners;
        const auto add_side = [&](const Chart_side& sd) {
          corners.push_back(sd.first);
          corners.push_back(sd.last);
          unrealizable_charts.push_back(seg_chart[sd.chart]);
          unrealizable_charts.push_back(seg_chart[sd.neighbor]);
        };
        for(std::size_t s : u.cyclic_sides)
          add_side(u.sides[s]);
        for(std::size_t s : u.overlapping_side_indices())
          add_side(u.sides[s]);
        for(std::size_t c : u.bad_charts)
          for(const Chart_side& sd : u.sides)
            if(sd.chart == c)
              add_side(sd);
        // a hole on a plane of its outer loop's extremes: where the charts that make that plane
        // one meet (the corner defects below, and their charts not frozen), and its chart
        // and its sides along that plane, on the hole and on the outer loop
        corners.insert(corners.end(), u.touching_hole_junctions.begin(), u.touching_hole_junctions.end());
        for(std::size_t s : u.touching_hole_sides)
          add_side(u.sides[s]);
        std::sort(corners.begin(), corners.end());
        corners.erase(std::unique(corners.begin(), corners.end()), corners.end());
        // a chart with a handle: points along its handle cycle, about one perturbation radius apart
        for(const Chart_handle& h : u.handles)
        {
          const std::size_t c = seg_chart[h.chart];
          unrealizable_charts.push_back(c);
          double run = std::numeric_limits<double>::infinity();
          for(std::size_t i = 0; i < h.cycle.size(); ++i)
          {
            if(i > 0)
              run += norm3(sub3(shared.points[h.cycle[i]], shared.points[h.cycle[i - 1]]));
            if(run >= shared.radius)
            {
              defects.push_back(
                Hill_climbing_defect{Hill_climbing_defect::CHART_HANDLE, shared.points[h.cycle[i]], seg.chart_label(c)});
              run = 0.;
            }
          }
        }
        // the charts at those corners too: the plane groups whose order is contradictory
        for(std::size_t v : corners)
        {
          defects.push_back(Hill_climbing_defect{Hill_climbing_defect::UNREALIZABLE_CORNER, seg.point(v), 0});
          for(std::size_t f : shared.vertex_faces[v])
            unrealizable_charts.push_back(seg.face_chart(f));
        }
        std::sort(unrealizable_charts.begin(), unrealizable_charts.end());
        unrealizable_charts.erase(std::unique(unrealizable_charts.begin(), unrealizable_charts.end()), unrealizable_charts.end());
        // a small chart among them (under 2 % of the area, not the only one of its label) is
        // penalized like a chart with few neighbours, so that the search may absorb it
        std::vector<char> penalized(nc, 0);
        for(const Hill_climbing_defect& d : defects)
          if(d.kind == Hill_climbing_defect::SMALL_CHART)
            penalized[d.chart] = 1;
        for(std::size_t c : unrealizable_charts)
        {
          charts_made_not_good += good_chart[c] ? 1 : 0;
          good_chart[c] = 0;
          if(!penalized[c] && seg.chart_area(c) < 0.02 * shared.total_area && charts_of_label[seg.chart_label(c)] > 1)
            defects.push_back(Hill_climbing_defect{Hill_climbing_defect::SMALL_CHART, {{0., 0., 0.}}, c});
        }
      }
    }

    score = defects.size();
    for(std::size_t c = 0; c < nc; ++c)
      score += good_chart[c] ? 0 : 1;
    realizability_penalty = defects.size() - defects_before_realizability + charts_made_not_good;
    for(bool u : used)
      score += u ? 0 : 100;
  }

  // adds this iteration's perturbation around every defect
  void perturb(const Hill_climbing_shared& shared)
  {
    const std::size_t nf = labels.size();
    const double r2 = shared.radius * shared.radius;
    const std::size_t axis = direction / 2;
    const bool more = (direction % 2) == 1; // X_more: prefer X = penalize the four other labels
    dirty.assign(nf, 0);
    for(const Hill_climbing_defect& d : defects)
    {
      if(d.kind == Hill_climbing_defect::MISSING_LABEL)
      {
        // on the faces whose normal is closest to the label; the bias doubles at each iteration
        // the label stays missing
        const std::size_t L = d.chart;
        const double inc = step * double(std::size_t(1) << (std::min)(missing_steps[L], std::size_t(12)));
        ++missing_steps[L];
        for(std::size_t f = 0; f < nf; ++f)
          if(!shared.frozen[f] && shared.normal_labels[f] == L)
          {
            for(std::size_t l = 0; l < NUMBER_OF_LABELS; ++l)
              if(l != L)
                bias[f * NUMBER_OF_LABELS + l] += inc * shared.E.fidelity_weight(f);
            dirty[f] = 1;
          }
        continue;
      }
      if(d.kind == Hill_climbing_defect::SMALL_CHART)
      {
        const std::size_t L = seg.chart_label(d.chart);
        for(std::size_t f : seg.chart_faces(d.chart))
          if(!shared.frozen[f])
          {
            bias[f * NUMBER_OF_LABELS + L] += step * shared.E.fidelity_weight(f);
            dirty[f] = 1;
          }
        continue;
      }
      for(std::size_t f = 0; f < nf; ++f)
      {
        if(shared.frozen[f] || shared.squared_distance(f, d.position) > r2)
          continue;
        const double inc = step * shared.E.fidelity_weight(f);
        for(std::size_t l = 0; l < NUMBER_OF_LABELS; ++l)
          if((label_axis(l) == axis) != more)
            bias[f * NUMBER_OF_LABELS + l] += inc;
        dirty[f] = 1;
      }
    }
    for(std::size_t f = 0; f < nf; ++f)
      if(dirty[f])
        refresh_unary(shared, f);
  }

  void refresh_unary(const Hill_climbing_shared& shared, std::size_t f)
  {
    for(std::size_t l = 0; l < NUMBER_OF_LABELS; ++l)
      energy->set_unary(f, l, shared.cost(f, l, bias.data()));
  }

  // graph cut over the faces in `active`, from the current (feasible) labels
  void solve_active(const Hill_climbing_shared& shared)
  {
    if(active.empty())
      return;
    Alpha_expansion_options options;
    options.find_feasible_start = false;
    options.max_cycles = shared.max_cycles;
    solver->solve(labels, active, options);
  }

  // relabels the non-frozen faces within the window of a defect
  void relabel(const Hill_climbing_shared& shared)
  {
    const std::size_t nf = labels.size();
    const double w2 = shared.window * shared.window;
    active.clear();
    for(std::size_t f = 0; f < nf; ++f)
    {
      if(shared.frozen[f])
        continue;
      bool in = false;
      for(std::size_t k = 0; !in && k < defects.size(); ++k)
        in = defects[k].kind == Hill_climbing_defect::SMALL_CHART ||
                 defects[k].kind == Hill_climbing_defect::MISSING_LABEL
               ? dirty[f] != 0
                                                                   : shared.squared_distance(f, defects[k].position) <= w2;
      if(in)
        active.push_back(f);
    }
    previous_labels = labels;
    solve_active(shared);
    const bool changed = labels != previous_labels;
    if(changed)
    {
      step = shared.delta;
      stalled = false;
    }
    else
    {
      step = (std::min)(1.25 * step, 3. * shared.delta);
      stalled = true;
    }
  }

  // applies the charts frozen this iteration (in any branch) to this branch
  template <typename NP>
  void after_freeze(Hill_climbing_shared& shared, const Hill_climbing_branch* source, const NP& np)
  {
    if(shared.newly_frozen.empty() && !needs_analysis)
      return;
    needs_analysis = false;
    std::vector<char> touched(labels.size(), 0);
    for(std::size_t f : shared.newly_frozen)
    {
      labels[f] = shared.frozen_labels[f];
      touched[f] = 1;
      for(std::size_t g : shared.neighbors[f])
        touched[g] = 1;
    }
    for(std::size_t f = 0; f < labels.size(); ++f)
      if(touched[f])
        refresh_unary(shared, f);
    const double* b = bias.data();
    const auto cost = [&shared, b](std::size_t f, std::size_t l) { return shared.cost(f, l, b); };
    const std::vector<std::size_t> before = labels;
    if(!make_feasible(shared.neighbors, shared.frozen, cost, labels) && source != nullptr && source != this)
      labels = source->labels; // feasible with every frozen chart by construction
    else
    {
      // the greedy repair leaves fragments: relabel by graph cut a few rings around what it changed
      std::vector<char> in(labels.size(), 0);
      active.clear();
      for(std::size_t f = 0; f < labels.size(); ++f)
        if(labels[f] != before[f] && !shared.frozen[f])
        {
          in[f] = 1;
          active.push_back(f);
        }
      for(std::size_t ring = 0, first = 0; ring < 4; ++ring)
      {
        const std::size_t last = active.size();
        for(std::size_t i = first; i < last; ++i)
          for(std::size_t g : shared.neighbors[active[i]])
            if(!in[g] && !shared.frozen[g])
            {
              in[g] = 1;
              active.push_back(g);
            }
        first = last;
      }
      solve_active(shared);
    }
    analyse(shared, np);
  }

  void restart_from(const Hill_climbing_branch& src, const Hill_climbing_shared& shared)
  {
    labels = src.labels;
    bias = src.bias;
    missing_steps = src.missing_steps;
    step = shared.delta;
    stalled = false;
    needs_analysis = true;
    for(std::size_t f = 0; f < labels.size(); ++f)
      refresh_unary(shared, f);
  }

  // merges each chart with fewer than four neighbours into the neighbour it shares the longest
  // boundary with, when no opposite label results; keeps a merge only if it lowers the number of
  // defects. Returns the number of merged charts.
  template <typename NP>
  std::size_t merge_small_charts(const Hill_climbing_shared& shared, const NP& np)
  {
    std::size_t merged = 0;
    for(int round = 0; round < 8; ++round)
    {
      bool any = false;
      for(std::size_t c = 0; c < seg.number_of_charts(); ++c)
      {
        if(!seg.chart_has_few_neighbors(c) || seg.chart_area(c) > 0.02 * shared.total_area)
          continue;
        std::array<double, NUMBER_OF_LABELS> shared_length{};
        for(std::size_t b : seg.chart_boundaries(c))
        {
          const std::size_t other = seg.boundary_left_chart(b) == c ? seg.boundary_right_chart(b) : seg.boundary_left_chart(b);
          shared_length[seg.chart_label(other)] += double(seg.boundary_halfedges(b).size());
        }
        const std::size_t own = seg.chart_label(c);
        std::vector<std::size_t> order;
        for(std::size_t l = 0; l < NUMBER_OF_LABELS; ++l)
          if(l != own && shared_length[l] > 0.)
            order.push_back(l);
        std::sort(order.begin(), order.end(),
                  [&](std::size_t a, std::size_t b) { return shared_length[a] > shared_length[b]; });
        const std::size_t before = paper_score() + seg.validity().opposite_adjacencies;
        const std::vector<std::size_t> saved = labels;
        bool done = false;
        for(std::size_t L : order)
        {
          std::vector<std::size_t> faces(seg.chart_faces(c).begin(), seg.chart_faces(c).end());
          bool ok = true;
          for(std::size_t f : faces)
            for(std::size_t g : shared.neighbors[f])
              if(are_opposite_labels(labels[g], L) && seg.face_chart(g) != c)
                ok = false;
          if(!ok)
            continue;
          for(std::size_t f : faces)
            labels[f] = L;
          analyse(shared, np);
          if(paper_score() + seg.validity().opposite_adjacencies < before)
          {
            ++merged;
            any = done = true;
            break;
          }
          labels = saved;
          analyse(shared, np);
        }
        if(done)
          break; // chart indices changed: restart the scan
      }
      if(!any)
        break;
    }
    return merged;
  }

  std::size_t direction;
  std::vector<std::size_t> labels, previous_labels, active;
  std::vector<double> bias;
  std::unique_ptr<Multilabel_energy> energy;
  std::unique_ptr<Alpha_expansion> solver;
  Seg seg;
  Monotonicity_analysis mono;
  std::vector<Hill_climbing_defect> defects;
  std::vector<char> good_chart, has_turning_point, dirty;
  double step;
  bool stalled = false, chart_split = false, needs_analysis = false;
  std::size_t previous_charts = 0, frozen_here = 0, score = 0;
  // the realizability score of a valid, all-monotone labeling (contradictory sides + 4 x charts not
  // turning as polygons, 0: realizable), -1 when not checked; the charts involved
  std::size_t unrealizable = std::size_t(-1);
  std::vector<std::size_t> unrealizable_charts;
  // the part of `score` due to realizability (its defects and the charts it made not good): the
  // search's decisions that the paper makes (merges, the fallback to the start) ignore it, so that
  // the first valid, all-monotone labeling is the one the paper's search reaches
  std::size_t realizability_penalty = 0;
  std::size_t paper_score() const { return score - realizability_penalty; }
  std::array<std::size_t, NUMBER_OF_LABELS> missing_steps{}; // iterations each label has been missing
};

} // namespace internal
} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_INTERNAL_HILL_CLIMBING_BRANCH_H
