// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// Untangling of the exact PolyCube with the chart planes kept: minimization of a regularized
// barrier energy over the reduced variables of the hard-planarity step (one unknown per chart
// plane group and axis, one per free coordinate), following the untangling scheme of Garanzha,
// Kaporin, Kudryavtseva, Protais, Ray and Sokolov, "Foldover-free maps in 50 lines of code"
// (ACM TOG 40(4), 2021), written from the paper.
//
// Every tetrahedron t and every surface triangle f contributes w * f_eps(J), where J is the
// Jacobian of the map from the input element to the PolyCube element (for a triangle, of its
// projection on its chart plane, oriented by the label sign) and, in dimension d,
//
//   f_eps(J) = (1 - theta) * trace(J^T J) / chi(det J, eps)^(2/d) + theta * (det J^2 + 1) / chi(det J, eps)
//   chi(D, eps) = (D + sqrt(eps^2 + D^2)) / 2.
//
// chi is positive for every D, so the energy is finite on tangled configurations; as eps goes to
// zero it becomes a barrier that keeps det J > 0. Each outer iteration minimizes E_eps with L-BFGS,
// then decreases eps by the rule of the paper, until every element is positive and the energy
// stalls. Elements whose shape is fixed flat by the chart planes (all their points share one
// unknown of an axis, or of one of the two in-plane axes for a triangle) cannot be untangled: they
// are left out of the energy and counted.
//
// The element terms are in deformation_foldover_free_terms.h and the minimization in
// lbfgs_minimizer.h. The elements are stored along a Morton curve, which keeps the memory accesses
// local, but the energy and every gradient entry are summed in their logical order (that of the
// input), so that the result depends neither on the stored order nor on the number of threads.

#ifndef CGAL_POLYCUBE_INTERNAL_DEFORMATION_FOLDOVER_FREE_H
#define CGAL_POLYCUBE_INTERNAL_DEFORMATION_FOLDOVER_FREE_H

#include <CGAL/Polycube/label.h>
#include <CGAL/Polycube/internal/deformation_foldover_free_terms.h>
#include <CGAL/Polycube/internal/deformation_tet_mesh.h>
#include <CGAL/Polycube/internal/lbfgs_minimizer.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <limits>
#include <numeric>
#include <ostream>
#include <stdexcept>
#include <vector>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#endif

namespace CGAL {
namespace Polycube {
namespace internal {

// the unknowns: coordinate a of point v is x[offset[a] + var[a][v]]
struct Reduced_coordinates
{
  std::array<std::vector<std::size_t>, 3> var;
  std::array<std::size_t, 3> offset{{0, 0, 0}};
  std::array<std::size_t, 3> planes{{0, 0, 0}}; // unknowns offset[a] .. offset[a] + planes[a] - 1 are chart planes
  std::size_t size = 0;

  std::size_t index(std::size_t v, int a) const { return offset[a] + var[a][v]; }

  // the unknowns at the points p (p planar chart by chart); `fixed` receives, per unknown, whether
  // it belongs to a point v with fixed_point[v] nonzero (fixed_point may be shorter than p)
  std::vector<double> unknowns(const std::vector<Vec3>& p, const std::vector<char>& fixed_point,
                               std::vector<char>& fixed) const
  {
    std::vector<double> x(size, 0.);
    fixed.assign(size, 0);
    for(std::size_t v = 0; v < p.size(); ++v)
      for(int a = 0; a < 3; ++a)
      {
        x[index(v, a)] = p[v][a];
        if(v < fixed_point.size() && fixed_point[v])
          fixed[index(v, a)] = 1;
      }
    return x;
  }

  // the points of the unknowns x
  void points(const std::vector<double>& x, std::vector<Vec3>& p) const
  {
    for(std::size_t v = 0; v < p.size(); ++v)
      for(int a = 0; a < 3; ++a)
        p[v][a] = x[index(v, a)];
  }
};

struct Foldover_free_statistics
{
  std::size_t outer_iterations = 0;
  std::size_t evaluations = 0;        // energy + gradient evaluations
  std::size_t fixed_flat_tetrahedra = 0;
  std::size_t fixed_flat_triangles = 0;
  std::size_t inverted_left = 0;      // elements of the energy with det J <= 0 at the end (floating point)
  double final_eps = 0.;
  double min_det = 0.;
  bool time_cap_reached = false;      // stopped by max_seconds (wall clock)
  double work = 0.;                    // element evaluations done (elements times evaluations)
  bool work_cap_reached = false;       // stopped by max_work
};

// f(begin, end) over the blocks of `grain` of [0, n): in parallel (TBB, when linked) when n is over
// `serial_below`, else in one call
template <class F>
void for_each_block(std::size_t n, std::size_t grain, std::size_t serial_below, const F& f)
{
#ifdef CGAL_LINKED_WITH_TBB
  if(n > serial_below)
  {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain),
                      [&f](const tbb::blocked_range<std::size_t>& r) { f(r.begin(), r.end()); });
    return;
  }
#else
  (void)grain;
  (void)serial_below;
#endif
  f(std::size_t(0), n);
}

// f() and g(), at the same time (TBB, when linked) when `parallel`
template <class F, class G>
void both(const F& f, const G& g, bool parallel)
{
#ifdef CGAL_LINKED_WITH_TBB
  if(parallel)
  {
    tbb::parallel_invoke(f, g);
    return;
  }
#else
  (void)parallel;
#endif
  f();
  g();
}

class Foldover_free_untangler
{
public:
  struct Settings
  {
    double theta = 0.5;               // weight of the volume term
    double triangle_weight = 1.;      // weight of the surface triangles against the tetrahedra
    unsigned int max_outer_iterations = 200;
    unsigned int max_inner_iterations = 50;  // iterations of the minimization per outer iteration
    unsigned int stall_iterations = 4; // at a small eps, stop after this many outer iterations without fewer inverted elements
    double max_seconds = 60.;         // wall-clock safety limit (results then depend on the machine)
    double max_work = 1.2e8;          // element evaluations (a deterministic limit)
    bool fixed_planes = true;         // keep the chart planes where they are (with free planes the
                                      // energy at large eps favours shrinking the whole PolyCube)
    double initial_eps = 0.;          // 0: from the smallest det J
    unsigned int rings = 3;           // with fixed planes, only the unknowns within this many rings of the
                                      // elements with det J < local_threshold move (0: all of them)
    double local_threshold = 0.05;
    double min_sigma = 0.7;           // smallest relative decrease used in the eps update (the paper
                                      // uses 0.1; 0.7 reaches the same result on bunny about 10x sooner)
    const std::vector<char>* fixed_unknowns = nullptr; // per unknown, nonzero: it never moves (e.g. the
                                      // coordinates of the chart boundaries placed by arc length)
    std::ostream* log = nullptr;      // progress per outer iteration, when set
  };

  Foldover_free_untangler(const Tetrahedral_mesh& tm, const std::vector<Tri>& tris, const std::vector<std::size_t>& labels,
                          const Reduced_coordinates& rc, const Settings& s)
    : rc_(rc), s_(s)
  {
    if(rc_.size >= std::size_t(std::numeric_limits<std::uint32_t>::max()) ||
       tm.points.size() >= std::size_t(std::numeric_limits<std::uint32_t>::max()))
      throw std::length_error("the untangling has too many unknowns for 32-bit indices");
    const std::vector<Vec3>& r = tm.points;
    double total_volume = 0., total_area = 0.;
    // the elements in the order of the input (their logical order: the sums of the energy and
    // of each gradient entry follow it), with their reference centroids
    std::vector<Foldover_free_tetrahedron> tets;
    std::vector<std::array<std::uint32_t, 4> > tet_vertices;
    std::vector<Vec3> tet_centroids;
    for(const Tet& T : tm.tetrahedra)
    {
      if(fixed_flat_tetrahedron(T))
      {
        ++stats_.fixed_flat_tetrahedra;
        continue;
      }
      const Vec3 e1 = sub3(r[T[1]], r[T[0]]), e2 = sub3(r[T[2]], r[T[0]]), e3 = sub3(r[T[3]], r[T[0]]);
      const double det = dot3(e1, cross3(e2, e3));
      if(!(det > 0.))
        continue; // a degenerate input element has no reference shape (TetGen does not produce them)
      // inverse of the 3x3 matrix with columns e1, e2, e3: rows are the cross products / det
      Foldover_free_tetrahedron el;
      const Vec3 r0 = cross3(e2, e3), r1 = cross3(e3, e1), r2 = cross3(e1, e2);
      for(int c = 0; c < 3; ++c)
      {
        el.minv[std::size_t(0 * 3 + c)] = r0[c] / det;
        el.minv[std::size_t(1 * 3 + c)] = r1[c] / det;
        el.minv[std::size_t(2 * 3 + c)] = r2[c] / det;
      }
      el.weight = det / 6.;
      total_volume += el.weight;
      for(int k = 0; k < 4; ++k)
        for(int a = 0; a < 3; ++a)
          el.x[std::size_t(3 * k + a)] = std::uint32_t(rc_.index(T[std::size_t(k)], a));
      tets.push_back(el);
      tet_vertices.push_back({{std::uint32_t(T[0]), std::uint32_t(T[1]), std::uint32_t(T[2]), std::uint32_t(T[3])}});
      Vec3 g{{0., 0., 0.}};
      for(int k = 0; k < 4; ++k)
        for(int a = 0; a < 3; ++a)
          g[a] += 0.25 * r[T[std::size_t(k)]][a];
      tet_centroids.push_back(g);
    }
    std::vector<Foldover_free_triangle> triangles;
    std::vector<std::array<std::uint32_t, 3> > tri_vertices;
    std::vector<std::size_t> tri_faces;
    std::vector<Vec3> tri_centroids;
    for(std::size_t f = 0; f < tris.size(); ++f)
    {
      const Tri& t = tris[f];
      const int a = int(label_axis(labels[f]));
      // in-plane coordinates, swapped for a negative label so that a correct triangle is positive
      int i = (a + 1) % 3, j = (a + 2) % 3;
      if(label_sign(labels[f]) < 0)
        std::swap(i, j);
      if(fixed_flat_triangle(t, i, j))
      {
        ++stats_.fixed_flat_triangles;
        continue;
      }
      // reference: the input triangle in an orthonormal frame of its plane, counterclockwise
      // around its outward normal
      const Vec3 e1 = sub3(r[t[1]], r[t[0]]), e2 = sub3(r[t[2]], r[t[0]]);
      const Vec3 n = cross3(e1, e2);
      const double l1 = norm3(e1), an = norm3(n);
      if(!(l1 > 0.) || !(an > 0.))
        continue;
      const Vec3 u = {{e1[0] / l1, e1[1] / l1, e1[2] / l1}};
      const Vec3 nn = {{n[0] / an, n[1] / an, n[2] / an}};
      const Vec3 w = cross3(nn, u);
      // reference edge matrix [[l1, dot(e2,u)], [0, dot(e2,w)]] (columns are the edges)
      const double m00 = l1, m01 = dot3(e2, u), m10 = 0., m11 = dot3(e2, w);
      const double det = m00 * m11 - m01 * m10;
      Foldover_free_triangle el;
      el.minv[0] = m11 / det;
      el.minv[1] = -m01 / det;
      el.minv[2] = -m10 / det;
      el.minv[3] = m00 / det;
      el.weight = det / 2.;
      total_area += el.weight;
      for(int k = 0; k < 3; ++k)
      {
        el.x[std::size_t(2 * k + 0)] = std::uint32_t(rc_.index(t[std::size_t(k)], i));
        el.x[std::size_t(2 * k + 1)] = std::uint32_t(rc_.index(t[std::size_t(k)], j));
      }
      triangles.push_back(el);
      tri_vertices.push_back({{std::uint32_t(t[0]), std::uint32_t(t[1]), std::uint32_t(t[2])}});
      tri_faces.push_back(f);
      Vec3 g{{0., 0., 0.}};
      for(int k = 0; k < 3; ++k)
        for(int c = 0; c < 3; ++c)
          g[c] += r[t[std::size_t(k)]][c] / 3.;
      tri_centroids.push_back(g);
    }
    for(Foldover_free_tetrahedron& el : tets)
      el.weight /= total_volume > 0. ? total_volume : 1.;
    for(Foldover_free_triangle& el : triangles)
      el.weight *= s_.triangle_weight / (total_area > 0. ? total_area : 1.);
    // stored along a Morton curve; tet_logical_[k] is the stored index of the k-th tetrahedron
    // in the logical order
    const std::vector<std::size_t> to = morton_order(tet_centroids), fo = morton_order(tri_centroids);
    tet_logical_.assign(to.size(), 0);
    for(std::size_t m = 0; m < to.size(); ++m)
    {
      tets_.push_back(tets[to[m]]);
      tet_vertices_.push_back(tet_vertices[to[m]]);
      tet_rank_.push_back(to[m]);
      tet_logical_[to[m]] = m;
    }
    tri_logical_.assign(fo.size(), 0);
    for(std::size_t m = 0; m < fo.size(); ++m)
    {
      tris_.push_back(triangles[fo[m]]);
      tri_vertices_.push_back(tri_vertices[fo[m]]);
      tri_faces_.push_back(tri_faces[fo[m]]);
      tri_rank_.push_back(fo[m]);
      tri_logical_[fo[m]] = m;
    }
    if(12 * tets_.size() + 6 * tris_.size() >= std::size_t(std::numeric_limits<std::uint32_t>::max()))
      throw std::length_error("the untangling has too many elements for 32-bit indices");
    // the elements refer to local copies of the unknowns, numbered in the order they first appear
    // in the stored elements: an element's unknowns then lie near those of its neighbours in memory
    const std::uint32_t unset = std::numeric_limits<std::uint32_t>::max();
    std::vector<std::uint32_t> local(rc_.size, unset);
    auto localize = [&](std::uint32_t& u) {
      if(local[u] == unset)
      {
        local[u] = std::uint32_t(global_of_.size());
        global_of_.push_back(u);
      }
      u = local[u];
    };
    for(Foldover_free_tetrahedron& el : tets_)
      for(std::uint32_t& u : el.x)
        localize(u);
    for(Foldover_free_triangle& el : tris_)
      for(std::uint32_t& u : el.x)
        localize(u);
  }

  const Foldover_free_statistics& statistics() const { return stats_; }

  // smallest det J over the elements of the energy
  double min_det(const std::vector<double>& x) const
  {
    const std::vector<double> d = dets(x);
    double m = std::numeric_limits<double>::infinity();
    for(std::size_t k : tet_logical_)
      m = std::min(m, d[k]);
    for(std::size_t k : tri_logical_)
      m = std::min(m, d[tets_.size() + k]);
    return m;
  }

  // runs the untangling; x holds the reduced coordinates and is modified in place
  void run(std::vector<double>& x)
  {
    typedef std::chrono::steady_clock Clock;
    const auto start = Clock::now();
    std::vector<double> g(x.size());
    double dmin = min_det(x);
    // a first eps of the order of the typical det J (1 for an undistorted map), larger when
    // elements are badly inverted
    double eps = s_.initial_eps;
    if(!(eps > 0.))
    {
      const double mu = 0.1;
      eps = dmin < mu ? 2. * std::sqrt(mu * (mu - dmin)) : 1e-3 * dmin;
    }
    std::size_t best_bad = std::size_t(-1), stalled = 0;
    for(unsigned int outer = 0; outer < s_.max_outer_iterations; ++outer)
    {
      select_active(x);
      const double e_before = energy(x, eps, nullptr);
      minimize(x, eps, g, start);
      ++stats_.outer_iterations;
      const double e_after = energy(x, eps, nullptr);
      dmin = min_det(x);
      const double decrease = e_before > 0. ? 1. - e_after / e_before : 0.;
      if(s_.log)
      {
        const std::size_t bad = count_inverted(x);
        *s_.log << "untangling: outer " << outer << " (" << active_tets_.size() << " tets, " << active_tris_.size() << " tris)" << ", eps " << eps << ", energy " << e_before << " -> " << e_after
                << ", min det " << dmin << ", inverted " << bad << ", evaluations " << stats_.evaluations << ", "
                << std::chrono::duration<double>(Clock::now() - start).count() << " s" << std::endl;
      }
      if(std::chrono::duration<double>(Clock::now() - start).count() > s_.max_seconds)
      {
        stats_.time_cap_reached = true;
        break;
      }
      if(stats_.work > s_.max_work)
      {
        stats_.work_cap_reached = true;
        break;
      }
      if(dmin > 0. && decrease < 1e-4)
        break;
      // elements that cannot be untangled (e.g. a single triangle that would have to span a
      // 270 degree corner of its chart) keep det J slightly below 0 as eps vanishes: stop when
      // the number of inverted elements has not decreased for `stall_iterations` iterations at a
      // small eps
      const std::size_t bad = count_inverted(x);
      if(bad < best_bad)
      {
        best_bad = bad;
        stalled = 0;
      }
      else if(eps < 1e-3 && ++stalled >= s_.stall_iterations)
        break;
      const double sigma = std::max(decrease, s_.min_sigma);
      const double mu = (1. - sigma) * foldover_chi(dmin, eps);
      if(dmin < mu)
        eps = 2. * std::sqrt(mu * (mu - dmin));
      else
        eps = 1e-12;
      eps = std::max(eps, 1e-12);
    }
    stats_.final_eps = eps;
    stats_.min_det = dmin;
    stats_.inverted_left = count_inverted(x);
  }

  // elements of the energy with det J <= 0
  std::size_t count_inverted(const std::vector<double>& x) const
  {
    std::size_t bad = 0;
    for(double d : dets(x))
      bad += d > 0. ? 0 : 1;
    return bad;
  }

  // the surface triangles (indices into the triangles given to the constructor) with det J <= 0,
  // in the order of their indices
  std::vector<std::size_t> inverted_triangles(const std::vector<double>& x) const
  {
    std::vector<std::size_t> r;
    const std::vector<double> xl = local_unknowns(x);
    for(std::size_t k : tri_logical_)
      if(!(foldover_det(tris_[k], xl.data()) > 0.))
        r.push_back(tri_faces_[k]);
    return r;
  }

private:
  // the values of the unknowns the elements refer to (global_of_)
  std::vector<double> local_unknowns(const std::vector<double>& x) const
  {
    std::vector<double> xl(global_of_.size());
    for(std::size_t l = 0; l < xl.size(); ++l)
      xl[l] = x[global_of_[l]];
    return xl;
  }

  // det J of every element of the energy, in stored order (the tetrahedra, then the triangles)
  std::vector<double> dets(const std::vector<double>& x) const
  {
    const std::size_t nt = tets_.size(), n = nt + tris_.size();
    std::vector<double> d(n);
    const std::vector<double> xl = local_unknowns(x);
    auto compute = [&](std::size_t begin, std::size_t end) {
      for(std::size_t i = begin; i < end; ++i)
        d[i] = i < nt ? foldover_det(tets_[i], xl.data()) : foldover_det(tris_[i - nt], xl.data());
    };
    for_each_block(n, 4096, 4096, compute);
    return d;
  }

  // the unknowns that move in the next minimization and the elements that depend on them
  void select_active(const std::vector<double>& x)
  {
    select_active_elements(x);
    // the sums below depend only on the active elements and the movable unknowns
    if(selected_ && active_tets_ == selected_tets_ && active_tris_ == selected_tris_ && movable_ == selected_movable_)
      return;
    selected_ = true;
    selected_tets_ = active_tets_;
    selected_tris_ = active_tris_;
    selected_movable_ = movable_;
    // The energy is the sum of the element terms in the logical order (the tetrahedra, then the
    // triangles, each in the order given to the constructor), and the gradient of each movable
    // unknown the sum of its entries in the per-element buffer, in the same order: a fixed order,
    // so that the result depends neither on the threads nor on the stored order. term_pos_ is the
    // position of each active element in that order.
    const std::size_t nt = active_tets_.size(), nf = active_tris_.size();
    const std::size_t none = std::size_t(-1);
    std::vector<std::size_t> by_rank; // the active elements (their positions) in the logical order
    by_rank.reserve(nt + nf);
    {
      std::vector<std::size_t> position(tets_.size(), none);
      for(std::size_t i = 0; i < nt; ++i)
        position[active_tets_[i]] = i;
      for(std::size_t m : tet_logical_)
        if(position[m] != none)
          by_rank.push_back(position[m]);
      position.assign(tris_.size(), none);
      for(std::size_t i = 0; i < nf; ++i)
        position[active_tris_[i]] = nt + i;
      for(std::size_t m : tri_logical_)
        if(position[m] != none)
          by_rank.push_back(position[m]);
    }
    term_pos_.resize(nt + nf);
    for(std::size_t p = 0; p < by_rank.size(); ++p)
      term_pos_[by_rank[p]] = p;
    // every (unknown, buffer entry) pair, in the order of the sums
    auto each_entry = [&](auto&& f) {
      for(std::size_t i : by_rank)
      {
        if(i < nt)
        {
          const Foldover_free_tetrahedron& el = tets_[active_tets_[i]];
          for(std::size_t e = 0; e < 12; ++e)
            f(global_of_[el.x[e]], 12 * i + e);
        }
        else
        {
          const Foldover_free_triangle& el = tris_[active_tris_[i - nt]];
          for(std::size_t e = 0; e < 6; ++e)
            f(global_of_[el.x[e]], 12 * nt + 6 * (i - nt) + e);
        }
      }
    };
    // the unknowns are gathered in the order of their first buffer entry, which follows the
    // stored (Morton) order: the buffer is read almost sequentially
    std::vector<std::size_t> count(rc_.size, 0);
    gather_unknowns_.clear();
    auto visit = [&](std::uint32_t l) {
      const std::uint32_t u = global_of_[l];
      if(movable_[u] && count[u]++ == 0)
        gather_unknowns_.push_back(u);
    };
    for(std::size_t i = 0; i < nt; ++i)
      for(std::uint32_t l : tets_[active_tets_[i]].x)
        visit(l);
    for(std::size_t i = 0; i < nf; ++i)
      for(std::uint32_t l : tris_[active_tris_[i]].x)
        visit(l);
    std::vector<std::size_t> fill(rc_.size, 0);
    gather_offsets_.assign(gather_unknowns_.size() + 1, 0);
    for(std::size_t q = 0; q < gather_unknowns_.size(); ++q)
    {
      fill[gather_unknowns_[q]] = gather_offsets_[q];
      gather_offsets_[q + 1] = gather_offsets_[q] + count[gather_unknowns_[q]];
    }
    gather_entries_.resize(gather_offsets_.back());
    each_entry([&](std::size_t u, std::size_t e) {
      if(movable_[u])
        gather_entries_[fill[u]++] = std::uint32_t(e);
    });
  }

  void select_active_elements(const std::vector<double>& x)
  {
    movable_.assign(rc_.size, 1);
    if(s_.fixed_planes)
      for(int a = 0; a < 3; ++a)
        std::fill(movable_.begin() + std::ptrdiff_t(rc_.offset[a]), movable_.begin() + std::ptrdiff_t(rc_.offset[a] + rc_.planes[a]), 0);
    else
      for(int a = 0; a < 3; ++a)
      {
        // the lowest and the highest plane of each axis stay, which fixes the scale
        if(rc_.planes[a] == 0)
          continue;
        std::size_t lo = rc_.offset[a], hi = rc_.offset[a];
        for(std::size_t i = rc_.offset[a]; i < rc_.offset[a] + rc_.planes[a]; ++i)
        {
          lo = x[i] < x[lo] ? i : lo;
          hi = x[i] > x[hi] ? i : hi;
        }
        movable_[lo] = movable_[hi] = 0;
      }
    if(s_.fixed_unknowns)
      for(std::size_t i = 0; i < rc_.size && i < s_.fixed_unknowns->size(); ++i)
        if((*s_.fixed_unknowns)[i])
          movable_[i] = 0;
    active_tets_.clear();
    active_tris_.clear();
    if(!s_.fixed_planes || s_.rings == 0)
    {
      for(std::size_t i = 0; i < tets_.size(); ++i)
        active_tets_.push_back(i);
      for(std::size_t i = 0; i < tris_.size(); ++i)
        active_tris_.push_back(i);
      return;
    }
    if(vertex_elements_.empty())
    {
      std::size_t nv = 0;
      for(const auto& tv : tet_vertices_)
        for(std::uint32_t v : tv)
          nv = std::max(nv, std::size_t(v) + 1);
      vertex_elements_.assign(nv, {});
      for(std::size_t i = 0; i < tets_.size(); ++i)
        for(std::uint32_t v : tet_vertices_[i])
          vertex_elements_[v].push_back(i);
    }
    const std::size_t nv = vertex_elements_.size();
    std::vector<char> in(nv, 0);
    std::vector<std::size_t> front;
    auto add = [&](std::size_t v) {
      if(v < nv && !in[v])
      {
        in[v] = 1;
        front.push_back(v);
      }
    };
    const std::vector<double> d = dets(x);
    for(std::size_t i = 0; i < tets_.size(); ++i)
      if(d[i] < s_.local_threshold)
        for(std::uint32_t v : tet_vertices_[i])
          add(v);
    for(std::size_t i = 0; i < tris_.size(); ++i)
      if(d[tets_.size() + i] < s_.local_threshold)
        for(std::uint32_t v : tri_vertices_[i])
          add(v);
    for(unsigned int r = 0; r < s_.rings; ++r)
    {
      std::vector<std::size_t> cur;
      cur.swap(front);
      for(std::size_t v : cur)
        for(std::size_t t : vertex_elements_[v])
          for(std::uint32_t w : tet_vertices_[t])
            add(w);
    }
    // unknowns of the vertices outside the region stay where they are
    std::vector<char> keep(rc_.size, 1);
    for(std::size_t v = 0; v < nv; ++v)
      if(in[v])
        for(int a = 0; a < 3; ++a)
          keep[rc_.index(v, a)] = 0;
    for(std::size_t i = 0; i < rc_.size; ++i)
      if(keep[i])
        movable_[i] = 0;
    auto depends = [&](const auto& el) {
      for(std::uint32_t u : el.x)
        if(movable_[global_of_[u]])
          return true;
      return false;
    };
    for(std::size_t i = 0; i < tets_.size(); ++i)
      if(depends(tets_[i]))
        active_tets_.push_back(i);
    for(std::size_t i = 0; i < tris_.size(); ++i)
      if(depends(tris_[i]))
        active_tris_.push_back(i);
  }

  // whether the chart planes force the element flat whatever the unknowns: its determinant, as a
  // polynomial in the unknowns, vanishes identically. Tested at random values of the unknowns
  // (a nonzero polynomial vanishes there with probability 0), twice.
  bool fixed_flat_tetrahedron(const Tet& T) const
  {
    for(int trial = 0; trial < 2; ++trial)
    {
      double X[3][3];
      double scale = 1.;
      for(int k = 0; k < 3; ++k)
      {
        double l = 0.;
        for(int a = 0; a < 3; ++a)
        {
          X[a][k] = probe(rc_.index(T[std::size_t(k + 1)], a), trial) - probe(rc_.index(T[0], a), trial);
          l += X[a][k] * X[a][k];
        }
        scale *= std::sqrt(l);
      }
      const double det = X[0][0] * (X[1][1] * X[2][2] - X[1][2] * X[2][1]) - X[0][1] * (X[1][0] * X[2][2] - X[1][2] * X[2][0]) +
                         X[0][2] * (X[1][0] * X[2][1] - X[1][1] * X[2][0]);
      if(std::abs(det) > 1e-9 * scale)
        return false;
    }
    return true;
  }

  bool fixed_flat_triangle(const Tri& t, int i, int j) const
  {
    for(int trial = 0; trial < 2; ++trial)
    {
      double X[2][2];
      double scale = 1.;
      for(int k = 0; k < 2; ++k)
      {
        X[0][k] = probe(rc_.index(t[std::size_t(k + 1)], i), trial) - probe(rc_.index(t[0], i), trial);
        X[1][k] = probe(rc_.index(t[std::size_t(k + 1)], j), trial) - probe(rc_.index(t[0], j), trial);
        scale *= std::sqrt(X[0][k] * X[0][k] + X[1][k] * X[1][k]);
      }
      if(std::abs(X[0][0] * X[1][1] - X[0][1] * X[1][0]) > 1e-9 * scale)
        return false;
    }
    return true;
  }

  // a fixed pseudo-random value in [0, 1) for unknown i (splitmix64 of i and the trial)
  static double probe(std::size_t i, int trial)
  {
    std::uint64_t z = std::uint64_t(i) * 2 + std::uint64_t(trial) + 0x9E3779B97F4A7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return double(z >> 11) * (1. / 9007199254740992.);
  }
  // E_eps(x), and its gradient in g when g is not null. The element terms are computed in parallel
  // (TBB, when linked) into per-element buffers, in stored order, then summed and gathered in the
  // logical order (select_active()), so the result does not depend on the number of threads.
  double energy(const std::vector<double>& x, double eps, std::vector<double>* g)
  {
    ++stats_.evaluations;
    const std::size_t nt = active_tets_.size(), nf = active_tris_.size(), n = nt + nf;
    stats_.work += double(n);
    const double theta = s_.theta;
    xl_.resize(global_of_.size());
    for_each_block(xl_.size(), 8192, 16384, [&](std::size_t begin, std::size_t end) {
      for(std::size_t l = begin; l < end; ++l)
        xl_[l] = x[global_of_[l]];
    });
    const double* xd = xl_.data();
    term_.resize(n);
    if(g)
      grad_.resize(12 * nt + 6 * nf);
    auto compute = [&](std::size_t begin, std::size_t end) {
      std::size_t i = begin;
#ifdef CGAL_POLYCUBE_FOLDOVER_PAIRS
      // the elements two at a time (the same values)
      for(const std::size_t pairs_end = std::min(end, nt); i + 1 < pairs_end; i += 2)
      {
        double f[2];
        foldover_terms(tets_[active_tets_[i]], tets_[active_tets_[i + 1]], xd, eps, theta,
                       g ? grad_.data() + 12 * i : nullptr, g ? grad_.data() + 12 * (i + 1) : nullptr, f);
        term_[term_pos_[i]] = f[0];
        term_[term_pos_[i + 1]] = f[1];
      }
      if(i < nt && i + 1 < end) // the last tetrahedron of the range alone
      {
        term_[term_pos_[i]] = foldover_term(tets_[active_tets_[i]], xd, eps, theta, g ? grad_.data() + 12 * i : nullptr);
        ++i;
      }
      for(; i + 1 < end; i += 2)
      {
        double f[2];
        const std::size_t j = i - nt;
        foldover_terms(tris_[active_tris_[j]], tris_[active_tris_[j + 1]], xd, eps, theta,
                       g ? grad_.data() + 12 * nt + 6 * j : nullptr, g ? grad_.data() + 12 * nt + 6 * (j + 1) : nullptr, f);
        term_[term_pos_[i]] = f[0];
        term_[term_pos_[i + 1]] = f[1];
      }
#endif
      for(; i < end; ++i)
      {
        if(i < nt)
          term_[term_pos_[i]] = foldover_term(tets_[active_tets_[i]], xd, eps, theta, g ? grad_.data() + 12 * i : nullptr);
        else
          term_[term_pos_[i]] =
            foldover_term(tris_[active_tris_[i - nt]], xd, eps, theta, g ? grad_.data() + 12 * nt + 6 * (i - nt) : nullptr);
      }
    };
    for_each_block(n, 1024, 4096, compute);
    if(!g)
      return sum_in_order(term_.data(), n);
    // an unknown without entry (it does not move) has a zero gradient
    for_each_block(g->size(), 16384, 32768,
                   [g](std::size_t begin, std::size_t end) { std::fill(g->begin() + std::ptrdiff_t(begin), g->begin() + std::ptrdiff_t(end), 0.); });
    const double* gb = grad_.data();
    const std::uint32_t* ge = gather_entries_.data();
    auto gather = [&](std::size_t begin, std::size_t end) {
      std::size_t q = begin;
      // four unknowns at a time: four independent chains of additions (each still summed in
      // its own order), which the processor overlaps
      for(; q + 4 <= end; q += 4)
      {
        const std::size_t* o = gather_offsets_.data() + q;
        const std::size_t l0 = o[1] - o[0], l1 = o[2] - o[1], l2 = o[3] - o[2], l3 = o[4] - o[3];
        const std::size_t common = std::min(std::min(l0, l1), std::min(l2, l3));
        double s0 = 0., s1 = 0., s2 = 0., s3 = 0.;
        for(std::size_t t = 0; t < common; ++t)
        {
          s0 += gb[ge[o[0] + t]];
          s1 += gb[ge[o[1] + t]];
          s2 += gb[ge[o[2] + t]];
          s3 += gb[ge[o[3] + t]];
        }
        for(std::size_t t = common; t < l0; ++t)
          s0 += gb[ge[o[0] + t]];
        for(std::size_t t = common; t < l1; ++t)
          s1 += gb[ge[o[1] + t]];
        for(std::size_t t = common; t < l2; ++t)
          s2 += gb[ge[o[2] + t]];
        for(std::size_t t = common; t < l3; ++t)
          s3 += gb[ge[o[3] + t]];
        (*g)[gather_unknowns_[q]] = s0;
        (*g)[gather_unknowns_[q + 1]] = s1;
        (*g)[gather_unknowns_[q + 2]] = s2;
        (*g)[gather_unknowns_[q + 3]] = s3;
      }
      for(; q < end; ++q)
      {
        double sum = 0.;
        for(std::size_t i = gather_offsets_[q]; i < gather_offsets_[q + 1]; ++i)
          sum += gb[ge[i]];
        (*g)[gather_unknowns_[q]] = sum;
      }
    };
    // in parallel when the elements are (the number of unknowns does not decide), beside the sum
    // of the terms (one chain of additions)
    double e = 0.;
    const bool parallel = n > 4096;
    both([&] { e = sum_in_order(term_.data(), n); },
         [&] { for_each_block(gather_unknowns_.size(), 4096, parallel ? 0 : std::size_t(-1), gather); }, parallel);
    return e;
  }

  // L-BFGS (lbfgs_minimizer.h) over the movable unknowns only, within the work and time limits
  template <class TimePoint>
  void minimize(std::vector<double>& x, double eps, std::vector<double>& full_gradient, const TimePoint& start)
  {
    typedef std::chrono::steady_clock Clock;
    std::vector<std::size_t> idx;
    for(std::size_t i = 0; i < x.size(); ++i)
      if(movable_[i])
        idx.push_back(i);
    lbfgs_minimize(
      x, idx, full_gradient, s_.max_inner_iterations,
      [&](const std::vector<double>& y, std::vector<double>* gradient) { return energy(y, eps, gradient); },
      [&](unsigned int it) {
        return stats_.work > s_.max_work ||
               ((it & 15) == 15 && std::chrono::duration<double>(Clock::now() - start).count() > s_.max_seconds);
      });
  }

  const Reduced_coordinates& rc_;
  Settings s_;
  // the elements of the energy, stored in Morton order (deformation_foldover_free_terms.h), with
  // their points, their index in the logical order (rank) and the stored index of each logical one
  std::vector<Foldover_free_tetrahedron> tets_;
  std::vector<Foldover_free_triangle> tris_;
  std::vector<std::array<std::uint32_t, 4> > tet_vertices_;
  std::vector<std::array<std::uint32_t, 3> > tri_vertices_;
  std::vector<std::size_t> tri_faces_;              // surface triangle index of each triangle
  std::vector<std::uint32_t> global_of_;            // the unknown of each local index of the elements
  std::vector<double> xl_;                          // the local copy of the unknowns in energy()
  std::vector<std::size_t> tet_rank_, tri_rank_, tet_logical_, tri_logical_;
  std::vector<std::size_t> active_tets_, active_tris_; // stored indices, ascending
  std::vector<std::size_t> term_pos_;               // per active element, its position in the sums
  bool selected_ = false;                           // the sums were set up for these:
  std::vector<std::size_t> selected_tets_, selected_tris_;
  std::vector<char> selected_movable_;
  std::vector<char> movable_;
  std::vector<double> term_, grad_; // per active element: its energy term and its corner gradients
  std::vector<std::uint32_t> gather_unknowns_;      // the unknowns with entries, in gathering order
  std::vector<std::size_t> gather_offsets_;         // per gathered unknown, its entries of grad_ (CSR)
  std::vector<std::uint32_t> gather_entries_;
  std::vector<std::vector<std::size_t> > vertex_elements_;
  Foldover_free_statistics stats_;
};

} // namespace internal
} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_INTERNAL_DEFORMATION_FOLDOVER_FREE_H
