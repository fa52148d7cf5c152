// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// The relabeling machinery of optimize_chart_boundaries() (boundary_optimization.h): the Eq. 5
// terms on the deformed surface, the local graph cuts of chart pairs and corner triplets, and the
// chart-graph comparison that decides whether a relabeling is kept or rolled back.

#ifndef CGAL_POLYCUBE_INTERNAL_BOUNDARY_OPTIMIZER_H
#define CGAL_POLYCUBE_INTERNAL_BOUNDARY_OPTIMIZER_H

#include <CGAL/Polycube/Alpha_expansion.h>
#include <CGAL/Polycube/Labeling_energy.h>
#include <CGAL/Polycube/Multilabel_energy.h>
#include <CGAL/Polycube/Segmentation.h>
#include <CGAL/Polycube/internal/collapsed_triangles.h>
#include <CGAL/Polycube/label.h>
#include <CGAL/Polycube/parameters.h>
#include <CGAL/Polycube/turning_points.h>

#include <CGAL/assertions.h>

#include <boost/property_map/property_map.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

namespace CGAL {
namespace Polycube {
namespace internal {

typedef std::array<double, 3> Bo_vec;

inline double bo_dot(const Bo_vec& a, const Bo_vec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// a point with x(), y(), z(), for the deformed vertex point map
struct Bo_point
{
  double c[3];
  double x() const { return c[0]; }
  double y() const { return c[1]; }
  double z() const { return c[2]; }
};

// readable property map: vertex -> its deformed position (points indexed by the vertex index map)
template <class VertexDescriptor, class VertexIndexMap>
struct Deformed_point_map
{
  typedef VertexDescriptor key_type;
  typedef Bo_point value_type;
  typedef Bo_point reference;
  typedef boost::readable_property_map_tag category;
  const std::vector<Bo_vec>* points;
  VertexIndexMap vim;
  friend Bo_point get(const Deformed_point_map& m, const VertexDescriptor& v)
  {
    const Bo_vec& p = (*m.points)[static_cast<std::size_t>(get(m.vim, v))];
    return Bo_point{{p[0], p[1], p[2]}};
  }
};

// Eq. 5: 1 - exp(-1/2 ((e.d - 1) / sigma)^2)
inline double alignment_cost(double e_dot_d, double sigma)
{
  const double x = (e_dot_d - 1.) / sigma;
  return 1. - std::exp(-0.5 * x * x);
}

// The chart graph of an analysed segmentation, for comparisons: charts, boundaries as chart pairs,
// corners as the sets of charts around them, and the verdicts.
struct Chart_graph_snapshot
{
  std::vector<std::size_t> face_chart;
  std::size_t charts = 0;
  std::vector<std::pair<std::size_t, std::size_t> > boundaries; // (left, right), sorted
  std::vector<std::vector<std::size_t> > corners;               // sorted charts per corner, sorted
  bool valid = false, all_monotone = false;
  std::size_t turning_points = 0, collapsing = 0;
};

template <class Seg>
std::vector<std::size_t> corner_charts(const Seg& seg, std::size_t v)
{
  std::vector<std::size_t> c;
  for(std::size_t h : seg.incoming_halfedges(v))
    c.push_back(seg.face_chart(seg.halfedge_face(h)));
  std::sort(c.begin(), c.end());
  c.erase(std::unique(c.begin(), c.end()), c.end());
  return c;
}

// the chart graph of `seg` with its charts renamed by `rename` (identity when empty)
template <class Seg>
void chart_graph(const Seg& seg, const std::vector<std::size_t>& rename, Chart_graph_snapshot& s)
{
  const auto R = [&rename](std::size_t c) { return rename.empty() ? c : rename[c]; };
  s.charts = seg.number_of_charts();
  s.boundaries.clear();
  for(std::size_t b = 0; b < seg.number_of_boundaries(); ++b)
  {
    const std::size_t l = R(seg.boundary_left_chart(b)), r = R(seg.boundary_right_chart(b));
    s.boundaries.emplace_back((std::min)(l, r), (std::max)(l, r));
  }
  std::sort(s.boundaries.begin(), s.boundaries.end());
  s.corners.clear();
  for(std::size_t v : seg.corners())
  {
    std::vector<std::size_t> c = corner_charts(seg, v);
    for(std::size_t& x : c)
      x = R(x);
    std::sort(c.begin(), c.end());
    s.corners.push_back(c);
  }
  std::sort(s.corners.begin(), s.corners.end());
}

// Boundary optimization on plain data.
template <class Seg, class NamedParameters>
class Boundary_optimizer
{
public:
  Boundary_optimizer(Seg& seg, const Labeling_energy& E, const std::vector<Bo_vec>& dpos, double compactness,
                     double sigma, double radius_fraction, const NamedParameters& np)
    : seg_(seg), E_(E), dpos_(dpos), sigma_(sigma), radius_fraction_(radius_fraction), np_(np)
  {
    const std::size_t nf = seg.number_of_faces(), nh = 3 * nf;
    tris_ = segmentation_triangles(seg);
    dir_.assign(nh, Bo_vec{{0., 0., 0.}});
    weight_.assign(nh, 0.);
    double total_length = 0., total_area = 0.;
    std::size_t ne = 0;
    for(std::size_t h = 0; h < nh; ++h)
    {
      const Bo_vec& p = dpos_[seg.halfedge_source(h)];
      const Bo_vec& q = dpos_[seg.halfedge_target(h)];
      Bo_vec t{{q[0] - p[0], q[1] - p[1], q[2] - p[2]}};
      const double len = std::sqrt(bo_dot(t, t));
      if(len > 0.)
        for(double& x : t)
          x /= len;
      dir_[h] = t;
      weight_[h] = len;
      if(h < seg.halfedge_opposite(h))
      {
        total_length += len;
        ++ne;
      }
    }
    for(std::size_t f = 0; f < nf; ++f)
      total_area += E.area(f);
    // the edge weights of Labeling_energy, on the deformed surface
    const double mean_length = E.weighting() == Energy_weighting::SCALE_FREE
                                 ? std::sqrt(4. / std::sqrt(3.)) * std::sqrt(total_area / SCALE_FREE_REFERENCE_FACES)
                               : ne > 0 ? total_length / double(ne)
                                        : 1.;
    for(std::size_t h = 0; h < nh; ++h)
      weight_[h] = compactness * ((E.weighting() != Energy_weighting::NONE && mean_length > 0.) ? weight_[h] / mean_length : 1.);
    local_.assign(nf, NONE);
    mark_.assign(nf, 0);
    vmark_.assign(seg.number_of_vertices(), 0);
  }

  // the oriented target direction of each boundary of seg_: its axis, signed so that the boundary
  // (walked with its left chart on the left) runs along it on the deformed surface
  void boundary_directions(std::vector<Bo_vec>& D) const
  {
    D.assign(seg_.number_of_boundaries(), Bo_vec{{0., 0., 0.}});
    for(std::size_t b = 0; b < seg_.number_of_boundaries(); ++b)
    {
      const std::size_t la = seg_.chart_label(seg_.boundary_left_chart(b));
      const std::size_t lb = seg_.chart_label(seg_.boundary_right_chart(b));
      if(are_opposite_labels(la, lb))
        continue;
      const Bo_vec da = label_direction(la), db = label_direction(lb);
      const Bo_vec axis{{da[1] * db[2] - da[2] * db[1], da[2] * db[0] - da[0] * db[2], da[0] * db[1] - da[1] * db[0]}};
      double s = 0.;
      for(std::size_t h : seg_.boundary_halfedges(b))
      {
        const Bo_vec& p = dpos_[seg_.halfedge_source(h)];
        const Bo_vec& q = dpos_[seg_.halfedge_target(h)];
        s += (q[0] - p[0]) * axis[0] + (q[1] - p[1]) * axis[1] + (q[2] - p[2]) * axis[2];
      }
      for(std::size_t k = 0; k < 3; ++k)
        D[b][k] = s < 0. ? -axis[k] : axis[k];
    }
  }

  // energy (fidelity on the deformed surface + Eq. 5 compactness) and alignment of the labeling seg_ analyses
  std::pair<double, double> evaluate() const
  {
    std::vector<Bo_vec> D;
    boundary_directions(D);
    double e = 0., align = 0., length = 0.;
    for(std::size_t f = 0; f < seg_.number_of_faces(); ++f)
      e += E_.fidelity(f, seg_.label(f));
    for(std::size_t b = 0; b < seg_.number_of_boundaries(); ++b)
      for(std::size_t h : seg_.boundary_halfedges(b))
      {
        const double c = bo_dot(dir_[h], D[b]);
        e += weight_[h] * alignment_cost(c, sigma_);
        const double len = weight_[h];
        align += len * c;
        length += len;
      }
    return std::make_pair(e, length > 0. ? align / length : 1.);
  }

  // runs at most `max_rounds` rounds on `labels`; `Result` is Boundary_optimization_result
  template <class Result>
  void run(std::vector<std::size_t>& labels, std::size_t max_rounds, Result& res)
  {
    const std::vector<std::size_t> input = labels;
    seg_.update(labels);
    snapshot(cur_);
    const std::pair<double, double> before = evaluate();
    res.energy_before = before.first;
    res.alignment_before = before.second;
    for(std::size_t round = 0; round < max_rounds; ++round)
    {
      ++res.rounds;
      std::size_t accepted = 0;
      // the chart pairs at the start of the round, followed through the renumberings
      std::vector<std::pair<std::size_t, std::size_t> > pairs;
      for(std::size_t b = 0; b < seg_.number_of_boundaries(); ++b)
        if(!seg_.boundary_has_opposite_labels(b))
          pairs.emplace_back(seg_.boundary_left_chart(b), seg_.boundary_right_chart(b));
      std::sort(pairs.begin(), pairs.end());
      pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
      to_current_.resize(seg_.number_of_charts());
      for(std::size_t c = 0; c < to_current_.size(); ++c)
        to_current_[c] = c;
      for(const auto& pr : pairs)
      {
        const int r = relabel_pair(labels, to_current_[pr.first], to_current_[pr.second]);
        if(r < 0)
          continue;
        ++res.pairs_tried;
        if(r == 1)
        {
          ++res.pairs_accepted;
          ++accepted;
        }
        else if(r == 2)
          ++res.pairs_rolled_back;
      }
      const std::vector<std::size_t> corners = seg_.corners();
      for(std::size_t v : corners)
      {
        const int r = relabel_corner(labels, v);
        if(r < 0)
          continue;
        ++res.triplets_tried;
        if(r == 1)
        {
          ++res.triplets_accepted;
          ++accepted;
        }
        else if(r == 2)
          ++res.triplets_rolled_back;
      }
      if(accepted == 0)
        break;
    }
    const std::pair<double, double> after = evaluate();
    res.energy_after = after.first;
    res.alignment_after = after.second;
    res.valid = cur_.valid;
    res.all_monotone = cur_.all_monotone;
    for(std::size_t f = 0; f < labels.size(); ++f)
      res.faces_changed += labels[f] != input[f] ? 1 : 0;
  }

private:
  static constexpr std::size_t NONE = (std::numeric_limits<std::size_t>::max)();

  void snapshot(Chart_graph_snapshot& s)
  {
    s.face_chart = seg_.face_charts();
    chart_graph(seg_, std::vector<std::size_t>(), s);
    compute_turning_points(seg_, mono_, np_);
    s.valid = seg_.is_valid();
    s.all_monotone = mono_.all_monotone();
    s.turning_points = mono_.number_of_turning_points();
    s.collapsing = collapsing_triangles(tris_, labels_of_seg(), seg_.number_of_vertices()).size();
  }

  std::vector<std::size_t> labels_of_seg() const
  {
    std::vector<std::size_t> l(seg_.number_of_faces());
    for(std::size_t f = 0; f < l.size(); ++f)
      l[f] = seg_.label(f);
    return l;
  }

  // seg_ analyses `candidate`, which differs from the current labeling only on `changed`: keeps it
  // when the chart graph is the same and validity, monotonicity and collapsing triangles are not
  // worse (returns true), otherwise restores the current labeling (returns false)
  bool accept_or_roll_back(std::vector<std::size_t>& labels, const std::vector<std::size_t>& changed,
                           const std::vector<std::size_t>& old_labels)
  {
    seg_.update(labels);
    bool same = seg_.number_of_charts() == cur_.charts;
    // new chart -> current chart, through the faces that kept their label
    std::vector<std::size_t> rename(seg_.number_of_charts(), NONE);
    for(std::size_t f : changed)
      mark_[f] = 1;
    for(std::size_t f = 0; same && f < labels.size(); ++f)
    {
      if(mark_[f])
        continue;
      std::size_t& m = rename[seg_.face_chart(f)];
      if(m == NONE)
        m = cur_.face_chart[f];
      else if(m != cur_.face_chart[f])
        same = false;
    }
    for(std::size_t f : changed)
      mark_[f] = 0;
    if(same)
    {
      std::vector<char> hit(cur_.charts, 0);
      for(std::size_t m : rename)
      {
        if(m == NONE || hit[m])
        {
          same = false;
          break;
        }
        hit[m] = 1;
      }
    }
    Chart_graph_snapshot s;
    if(same)
    {
      chart_graph(seg_, rename, s);
      same = s.boundaries == cur_.boundaries && s.corners == cur_.corners;
    }
    if(same)
    {
      compute_turning_points(seg_, mono_, np_);
      s.valid = seg_.is_valid();
      s.all_monotone = mono_.all_monotone();
      s.turning_points = mono_.number_of_turning_points();
      s.collapsing = collapsing_triangles(tris_, labels, seg_.number_of_vertices()).size();
      same = (s.valid || !cur_.valid) && (s.all_monotone || !cur_.all_monotone) &&
             s.turning_points <= cur_.turning_points && s.collapsing <= cur_.collapsing;
    }
    if(!same)
    {
      for(std::size_t f : changed)
        labels[f] = old_labels[f];
      seg_.update(labels);
      return false;
    }
    // follow the charts of the round's list through the renumbering
    std::vector<std::size_t> inverse(cur_.charts);
    for(std::size_t c = 0; c < rename.size(); ++c)
      inverse[rename[c]] = c;
    for(std::size_t& c : to_current_)
      c = inverse[c];
    s.face_chart = seg_.face_charts();
    s.charts = seg_.number_of_charts();
    chart_graph(seg_, std::vector<std::size_t>(), s);
    cur_ = std::move(s);
    return true;
  }

  // The local graph cut over `active` (faces) with the labels `labs` (2 or 3 labels); `direction(i, j, f)`
  // is the target direction of a boundary with local label i on the left and j on the right near face f.
  // Returns -1 when the solve failed, else 1 if a relabeling was kept, 2 if it was rolled back, 0 if
  // nothing changed.
  template <class Direction>
  int solve_local(std::vector<std::size_t>& labels, const std::vector<std::size_t>& active,
                  const std::vector<std::size_t>& labs, const Direction& direction)
  {
    const std::size_t n = active.size(), L = labs.size();
    const auto local_label = [&labs](std::size_t l) {
      for(std::size_t i = 0; i < labs.size(); ++i)
        if(labs[i] == l)
          return i;
      return labs.size();
    };
    for(std::size_t i = 0; i < n; ++i)
      local_[active[i]] = i;
    Multilabel_energy me(n, L);
    std::vector<double> table(L * L, 0.);
    std::vector<std::size_t> start(n);
    for(std::size_t i = 0; i < n; ++i)
    {
      const std::size_t f = active[i];
      start[i] = local_label(labels[f]);
      CGAL_assertion(start[i] < L);
      std::vector<double> u(L);
      for(std::size_t a = 0; a < L; ++a)
        u[a] = E_.fidelity(f, labs[a]);
      for(std::size_t k = 0; k < 3; ++k)
      {
        const std::size_t h = 3 * f + k, g = seg_.halfedge_face(seg_.halfedge_opposite(h));
        // cost of local labels (a on f, b on g) across halfedge h (f on its left)
        const auto cost = [&](std::size_t a, std::size_t b) {
          return a == b ? 0. : weight_[h] * alignment_cost(bo_dot(dir_[h], direction(a, b, f)), sigma_);
        };
        if(local_[g] != NONE)
        {
          if(f > g)
            continue;
          for(std::size_t a = 0; a < L; ++a)
            for(std::size_t b = 0; b < L; ++b)
              table[a * L + b] = cost(a, b);
          if(L == 3)
          {
            // make the table a metric (triangle inequality) so that every expansion move is
            // submodular: add the largest violation to every off-diagonal entry
            double k3 = 0.;
            for(std::size_t a = 0; a < L; ++a)
              for(std::size_t b = 0; b < L; ++b)
                for(std::size_t c = 0; c < L; ++c)
                  if(a != b && b != c && a != c)
                    k3 = (std::max)(k3, table[a * L + b] - table[a * L + c] - table[c * L + b]);
            if(k3 > 0.)
              for(std::size_t a = 0; a < L; ++a)
                for(std::size_t b = 0; b < L; ++b)
                  if(a != b)
                    table[a * L + b] += k3;
          }
          me.add_pair(i, local_[g], 1., me.add_pair_table(table));
        }
        else
        {
          const std::size_t b = local_label(labels[g]);
          CGAL_assertion(b < L); // the fixed neighbours of active faces are in the charts of labs
          for(std::size_t a = 0; a < L; ++a)
            u[a] += b < L ? cost(a, b) : (labs[a] == labels[g] ? 0. : weight_[h]);
        }
      }
      for(std::size_t a = 0; a < L; ++a)
        me.set_unary(i, a, u[a]);
    }
    for(std::size_t f : active)
      local_[f] = NONE;

    Alpha_expansion solver(me);
    std::vector<std::size_t> result = start;
    const Alpha_expansion_result r = solver.solve(result);
    if(!r.is_success())
      return -1;
    std::vector<std::size_t> changed;
    for(std::size_t i = 0; i < n; ++i)
      if(result[i] != start[i])
        changed.push_back(active[i]);
    if(changed.empty())
      return 0;
    const std::vector<std::size_t> old_labels = labels;
    for(std::size_t i = 0; i < n; ++i)
      labels[active[i]] = labs[result[i]];
    return accept_or_roll_back(labels, changed, old_labels) ? 1 : 2;
  }

  // marks in vmark_ the vertices of `faces` (faces of `charts`): 1, or 2 when they touch a face of
  // another chart
  template <class FaceRange>
  void mark_foreign_vertices(const std::vector<std::size_t>& charts, const FaceRange& faces,
                             std::vector<std::size_t>& touched)
  {
    const auto inside = [&](std::size_t c) { return std::find(charts.begin(), charts.end(), c) != charts.end(); };
    for(std::size_t f : faces)
      for(std::size_t k = 0; k < 3; ++k)
      {
        const std::size_t v = tris_[f][k];
        if(vmark_[v] != 0)
          continue;
        vmark_[v] = 1;
        touched.push_back(v);
        for(std::size_t h : seg_.incoming_halfedges(v))
          if(!inside(seg_.face_chart(seg_.halfedge_face(h))))
          {
            vmark_[v] = 2;
            break;
          }
      }
  }

  bool face_is_free(std::size_t f) const
  {
    return vmark_[tris_[f][0]] == 1 && vmark_[tris_[f][1]] == 1 && vmark_[tris_[f][2]] == 1;
  }

  void clear_vertex_marks(const std::vector<std::size_t>& touched)
  {
    for(std::size_t v : touched)
      vmark_[v] = 0;
  }

  // relabels charts A and B (§3.2.2): their faces active except those along their other boundaries
  int relabel_pair(std::vector<std::size_t>& labels, std::size_t A, std::size_t B)
  {
    const std::vector<std::size_t> charts{A, B};
    const std::vector<std::size_t> labs{seg_.chart_label(A), seg_.chart_label(B)};
    if(are_opposite_labels(labs[0], labs[1]))
      return -1;
    std::vector<std::size_t> touched, active;
    for(std::size_t c : charts)
      mark_foreign_vertices(charts, seg_.chart_faces(c), touched);
    for(std::size_t c : charts)
      for(std::size_t f : seg_.chart_faces(c))
        if(face_is_free(f))
          active.push_back(f);
    clear_vertex_marks(touched);
    if(active.empty())
      return -1;
    // the boundaries between A and B and their directions; with several, each face follows the
    // nearest one (breadth-first search through the two charts)
    std::vector<Bo_vec> D;
    boundary_directions(D);
    std::vector<std::size_t> shared;
    for(std::size_t b : seg_.chart_boundaries(A))
      if((seg_.boundary_left_chart(b) == A && seg_.boundary_right_chart(b) == B) ||
         (seg_.boundary_left_chart(b) == B && seg_.boundary_right_chart(b) == A))
        shared.push_back(b);
    if(shared.empty())
      return -1;
    std::vector<std::size_t> nearest_boundary;
    if(shared.size() > 1)
    {
      nearest_boundary.assign(seg_.number_of_faces(), NONE);
      std::vector<std::size_t> queue;
      for(std::size_t b : shared)
        for(std::size_t h : seg_.boundary_halfedges(b))
          for(std::size_t g : {seg_.halfedge_face(h), seg_.halfedge_face(seg_.halfedge_opposite(h))})
            if(nearest_boundary[g] == NONE)
            {
              nearest_boundary[g] = b;
              queue.push_back(g);
            }
      for(std::size_t i = 0; i < queue.size(); ++i)
        for(std::size_t k = 0; k < 3; ++k)
        {
          const std::size_t g = seg_.halfedge_face(seg_.halfedge_opposite(3 * queue[i] + k));
          const std::size_t cg = seg_.face_chart(g);
          if(nearest_boundary[g] == NONE && (cg == A || cg == B))
          {
            nearest_boundary[g] = nearest_boundary[queue[i]];
            queue.push_back(g);
          }
        }
    }
    const auto direction = [&](std::size_t a, std::size_t, std::size_t f) {
      const std::size_t b = nearest_boundary.empty() || nearest_boundary[f] == NONE ? shared[0] : nearest_boundary[f];
      const bool left = seg_.chart_label(seg_.boundary_left_chart(b)) == labs[a];
      return left ? D[b] : Bo_vec{{-D[b][0], -D[b][1], -D[b][2]}};
    };
    return solve_local(labels, active, labs, direction);
  }

  // relabels the faces of the three charts of corner v within `radius_fraction` of the shortest
  // boundary incident to v (§3.2.2)
  int relabel_corner(std::vector<std::size_t>& labels, std::size_t v)
  {
    if(!seg_.is_corner(v) || seg_.vertex_valence(v) != 3)
      return -1;
    const std::vector<std::size_t> charts = corner_charts(seg_, v);
    if(charts.size() != 3)
      return -1;
    std::vector<std::size_t> labs;
    for(std::size_t c : charts)
      labs.push_back(seg_.chart_label(c));
    for(std::size_t i = 0; i < 3; ++i)
      if(are_opposite_labels(labs[i], labs[(i + 1) % 3]))
        return -1;
    // the three boundaries at v, one per chart pair
    std::vector<Bo_vec> D;
    boundary_directions(D);
    std::array<std::size_t, 9> boundary_of;
    boundary_of.fill(NONE);
    const auto index = [&charts](std::size_t c) {
      return static_cast<std::size_t>(std::find(charts.begin(), charts.end(), c) - charts.begin());
    };
    double shortest = std::numeric_limits<double>::infinity();
    for(std::size_t c : charts)
      for(std::size_t b : seg_.chart_boundaries(c))
      {
        if(seg_.boundary_is_loop(b) || (seg_.boundary_source_corner(b) != v && seg_.boundary_target_corner(b) != v))
          continue;
        const std::size_t i = index(seg_.boundary_left_chart(b)), j = index(seg_.boundary_right_chart(b));
        if(i >= 3 || j >= 3)
          continue;
        boundary_of[i * 3 + j] = boundary_of[j * 3 + i] = b;
        double len = 0.;
        for(std::size_t h : seg_.boundary_halfedges(b))
        {
          const Bo_vec& p = dpos_[seg_.halfedge_source(h)];
          const Bo_vec& q = dpos_[seg_.halfedge_target(h)];
          len += std::sqrt((q[0] - p[0]) * (q[0] - p[0]) + (q[1] - p[1]) * (q[1] - p[1]) + (q[2] - p[2]) * (q[2] - p[2]));
        }
        shortest = (std::min)(shortest, len);
      }
    if(boundary_of[1] == NONE || boundary_of[2] == NONE || boundary_of[5] == NONE || !(shortest < std::numeric_limits<double>::infinity()))
      return -1;
    const double r2 = (radius_fraction_ * shortest) * (radius_fraction_ * shortest);
    const Bo_vec& pv = dpos_[v];
    const auto near = [&](std::size_t f) {
      Bo_vec c{{0., 0., 0.}};
      for(std::size_t k = 0; k < 3; ++k)
        for(std::size_t x = 0; x < 3; ++x)
          c[x] += dpos_[tris_[f][k]][x] / 3.;
      return (c[0] - pv[0]) * (c[0] - pv[0]) + (c[1] - pv[1]) * (c[1] - pv[1]) + (c[2] - pv[2]) * (c[2] - pv[2]) <= r2;
    };
    std::vector<std::size_t> touched, region, active;
    for(std::size_t h : seg_.incoming_halfedges(v))
    {
      const std::size_t f = seg_.halfedge_face(h);
      if(!mark_[f] && near(f))
      {
        mark_[f] = 1;
        region.push_back(f);
      }
    }
    for(std::size_t i = 0; i < region.size(); ++i)
      for(std::size_t k = 0; k < 3; ++k)
      {
        const std::size_t g = seg_.halfedge_face(seg_.halfedge_opposite(3 * region[i] + k));
        if(!mark_[g] && index(seg_.face_chart(g)) < 3 && near(g))
        {
          mark_[g] = 1;
          region.push_back(g);
        }
      }
    mark_foreign_vertices(charts, region, touched);
    for(std::size_t f : region)
    {
      mark_[f] = 0;
      if(face_is_free(f))
        active.push_back(f);
    }
    clear_vertex_marks(touched);
    if(active.empty())
      return -1;
    const auto direction = [&](std::size_t a, std::size_t b, std::size_t) {
      const std::size_t bd = boundary_of[a * 3 + b];
      const bool left = seg_.chart_label(seg_.boundary_left_chart(bd)) == labs[a];
      return left ? D[bd] : Bo_vec{{-D[bd][0], -D[bd][1], -D[bd][2]}};
    };
    return solve_local(labels, active, labs, direction);
  }

  Seg& seg_;
  const Labeling_energy& E_;
  const std::vector<Bo_vec>& dpos_;
  double sigma_, radius_fraction_;
  const NamedParameters& np_;
  std::vector<std::array<std::size_t, 3> > tris_;
  std::vector<Bo_vec> dir_;    // unit direction of each halfedge on the deformed surface
  std::vector<double> weight_; // c times the weight of the edge of each halfedge
  std::vector<std::size_t> local_, to_current_;
  std::vector<char> mark_, vmark_;
  Chart_graph_snapshot cur_;
  Monotonicity_analysis mono_;
};

} // namespace internal

} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_INTERNAL_BOUNDARY_OPTIMIZER_H
