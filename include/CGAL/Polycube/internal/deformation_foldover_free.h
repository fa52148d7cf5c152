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

#ifndef CGAL_POLYCUBE_INTERNAL_DEFORMATION_FOLDOVER_FREE_H
#define CGAL_POLYCUBE_INTERNAL_DEFORMATION_FOLDOVER_FREE_H

#include <CGAL/Polycube/label.h>
#include <CGAL/Polycube/internal/deformation_tet_mesh.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <limits>
#include <ostream>
#include <vector>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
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
    const std::vector<Vec3>& r = tm.points;
    double total_volume = 0., total_area = 0.;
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
      Element el;
      el.v = {{T[0], T[1], T[2], T[3]}};
      const Vec3 r0 = cross3(e2, e3), r1 = cross3(e3, e1), r2 = cross3(e1, e2);
      for(int c = 0; c < 3; ++c)
      {
        el.minv[0 * 3 + c] = r0[c] / det;
        el.minv[1 * 3 + c] = r1[c] / det;
        el.minv[2 * 3 + c] = r2[c] / det;
      }
      el.weight = det / 6.;
      total_volume += el.weight;
      for(int k = 0; k < 4; ++k)
        for(int a = 0; a < 3; ++a)
          el.x[k][a] = rc_.index(T[std::size_t(k)], a);
      tets_.push_back(el);
    }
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
      Element el;
      el.v = {{t[0], t[1], t[2], 0}};
      el.face = f;
      el.minv[0] = m11 / det;
      el.minv[1] = -m01 / det;
      el.minv[2] = -m10 / det;
      el.minv[3] = m00 / det;
      el.weight = det / 2.;
      total_area += el.weight;
      for(int k = 0; k < 3; ++k)
      {
        el.x[k][0] = rc_.index(t[std::size_t(k)], i);
        el.x[k][1] = rc_.index(t[std::size_t(k)], j);
      }
      tris_.push_back(el);
    }
    for(Element& el : tets_)
      el.weight /= total_volume > 0. ? total_volume : 1.;
    for(Element& el : tris_)
      el.weight *= s_.triangle_weight / (total_area > 0. ? total_area : 1.);
  }

  const Foldover_free_statistics& statistics() const { return stats_; }

  // smallest det J over the elements of the energy
  double min_det(const std::vector<double>& x) const
  {
    double m = std::numeric_limits<double>::infinity();
    for(const Element& el : tets_)
      m = std::min(m, det3(el, x));
    for(const Element& el : tris_)
      m = std::min(m, det2(el, x));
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
      const double mu = (1. - sigma) * chi(dmin, eps);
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
    for(const Element& el : tets_)
      bad += det3(el, x) > 0. ? 0 : 1;
    for(const Element& el : tris_)
      bad += det2(el, x) > 0. ? 0 : 1;
    return bad;
  }

  // the surface triangles (indices into the triangles given to the constructor) with det J <= 0
  std::vector<std::size_t> inverted_triangles(const std::vector<double>& x) const
  {
    std::vector<std::size_t> r;
    for(const Element& el : tris_)
      if(!(det2(el, x) > 0.))
        r.push_back(el.face);
    return r;
  }

private:
  struct Element
  {
    std::array<std::size_t, 4> v{{0, 0, 0, 0}};
    std::array<std::array<std::size_t, 3>, 4> x{};  // unknown of each coordinate of each corner
    std::array<double, 9> minv{};                   // inverse of the reference edge matrix (row major)
    double weight = 0.;
    std::size_t face = 0;                           // surface triangle index (triangles only)
  };

  // the unknowns that move in the next minimization and the elements that depend on them
  void select_active(const std::vector<double>& x)
  {
    select_active_elements(x);
    // the gradient of each movable unknown gathers the buffer entries of the active elements that
    // touch it, in element order (a fixed order: the sum does not depend on the threads)
    const std::size_t nt = active_tets_.size(), nf = active_tris_.size();
    gather_offsets_.assign(rc_.size + 1, 0);
    auto each_entry = [&](auto&& f) {
      for(std::size_t i = 0; i < nt; ++i)
        for(int k = 0; k < 4; ++k)
          for(int a = 0; a < 3; ++a)
            f(tets_[active_tets_[i]].x[std::size_t(k)][std::size_t(a)], 12 * i + 3 * std::size_t(k) + std::size_t(a));
      for(std::size_t i = 0; i < nf; ++i)
        for(int k = 0; k < 3; ++k)
          for(int a = 0; a < 2; ++a)
            f(tris_[active_tris_[i]].x[std::size_t(k)][std::size_t(a)], 12 * nt + 6 * i + 2 * std::size_t(k) + std::size_t(a));
    };
    each_entry([&](std::size_t u, std::size_t) {
      if(movable_[u])
        ++gather_offsets_[u + 1];
    });
    for(std::size_t u = 0; u < rc_.size; ++u)
      gather_offsets_[u + 1] += gather_offsets_[u];
    gather_entries_.resize(gather_offsets_.back());
    std::vector<std::size_t> fill(gather_offsets_.begin(), gather_offsets_.end() - 1);
    each_entry([&](std::size_t u, std::size_t e) {
      if(movable_[u])
        gather_entries_[fill[u]++] = e;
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
      for(const Element& el : tets_)
        for(std::size_t v : el.v)
          nv = std::max(nv, v + 1);
      vertex_elements_.assign(nv, {});
      for(std::size_t i = 0; i < tets_.size(); ++i)
        for(std::size_t v : tets_[i].v)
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
    for(const Element& el : tets_)
      if(det3(el, x) < s_.local_threshold)
        for(std::size_t v : el.v)
          add(v);
    for(const Element& el : tris_)
      if(det2(el, x) < s_.local_threshold)
        for(int k = 0; k < 3; ++k)
          add(el.v[std::size_t(k)]);
    for(unsigned int r = 0; r < s_.rings; ++r)
    {
      std::vector<std::size_t> cur;
      cur.swap(front);
      for(std::size_t v : cur)
        for(std::size_t t : vertex_elements_[v])
          for(std::size_t w : tets_[t].v)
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
    auto depends = [&](const Element& el, int corners, int dims) {
      for(int k = 0; k < corners; ++k)
        for(int a = 0; a < dims; ++a)
          if(movable_[el.x[std::size_t(k)][std::size_t(a)]])
            return true;
      return false;
    };
    for(std::size_t i = 0; i < tets_.size(); ++i)
      if(depends(tets_[i], 4, 3))
        active_tets_.push_back(i);
    for(std::size_t i = 0; i < tris_.size(); ++i)
      if(depends(tris_[i], 3, 2))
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
  // written without cancellation for d < 0
  static double chi(double d, double eps)
  {
    const double r = std::sqrt(eps * eps + d * d);
    return d >= 0. ? 0.5 * (d + r) : 0.5 * eps * eps / (r - d);
  }
  static double chi_derivative(double d, double eps) { return 0.5 + 0.5 * d / std::sqrt(eps * eps + d * d); }

  // J = X * Minv, X the deformed edge matrix (columns x1 - x0, x2 - x0, x3 - x0)
  static void jacobian3(const Element& el, const std::vector<double>& x, double J[3][3])
  {
    double X[3][3];
    for(int a = 0; a < 3; ++a)
      for(int k = 0; k < 3; ++k)
        X[a][k] = x[el.x[std::size_t(k + 1)][a]] - x[el.x[0][a]];
    for(int a = 0; a < 3; ++a)
      for(int c = 0; c < 3; ++c)
        J[a][c] = X[a][0] * el.minv[0 * 3 + c] + X[a][1] * el.minv[1 * 3 + c] + X[a][2] * el.minv[2 * 3 + c];
  }

  static void jacobian2(const Element& el, const std::vector<double>& x, double J[2][2])
  {
    double X[2][2];
    for(int a = 0; a < 2; ++a)
      for(int k = 0; k < 2; ++k)
        X[a][k] = x[el.x[std::size_t(k + 1)][a]] - x[el.x[0][a]];
    for(int a = 0; a < 2; ++a)
      for(int c = 0; c < 2; ++c)
        J[a][c] = X[a][0] * el.minv[0 * 2 + c] + X[a][1] * el.minv[1 * 2 + c];
  }

  static double det3(const Element& el, const std::vector<double>& x)
  {
    double J[3][3];
    jacobian3(el, x, J);
    return J[0][0] * (J[1][1] * J[2][2] - J[1][2] * J[2][1]) - J[0][1] * (J[1][0] * J[2][2] - J[1][2] * J[2][0]) +
           J[0][2] * (J[1][0] * J[2][1] - J[1][1] * J[2][0]);
  }

  static double det2(const Element& el, const std::vector<double>& x)
  {
    double J[2][2];
    jacobian2(el, x, J);
    return J[0][0] * J[1][1] - J[0][1] * J[1][0];
  }

  // w * f_eps(J) of a tetrahedron; with `grad`, also its gradient with respect to the 4 x 3
  // coordinates of its corners (grad[3 k + a]: corner k, axis a)
  static double tet_term(const Element& el, const std::vector<double>& x, double eps, double theta, double* grad)
  {
    double J[3][3];
    jacobian3(el, x, J);
    // cofactor matrix (d det / d J)
    double C[3][3];
    C[0][0] = J[1][1] * J[2][2] - J[1][2] * J[2][1];
    C[0][1] = J[1][2] * J[2][0] - J[1][0] * J[2][2];
    C[0][2] = J[1][0] * J[2][1] - J[1][1] * J[2][0];
    C[1][0] = J[0][2] * J[2][1] - J[0][1] * J[2][2];
    C[1][1] = J[0][0] * J[2][2] - J[0][2] * J[2][0];
    C[1][2] = J[0][1] * J[2][0] - J[0][0] * J[2][1];
    C[2][0] = J[0][1] * J[1][2] - J[0][2] * J[1][1];
    C[2][1] = J[0][2] * J[1][0] - J[0][0] * J[1][2];
    C[2][2] = J[0][0] * J[1][1] - J[0][1] * J[1][0];
    const double D = J[0][0] * C[0][0] + J[0][1] * C[0][1] + J[0][2] * C[0][2];
    double tr = 0.;
    for(int a = 0; a < 3; ++a)
      for(int c = 0; c < 3; ++c)
        tr += J[a][c] * J[a][c];
    const double c = chi(D, eps), cd = chi_derivative(D, eps);
    const double c23 = std::cbrt(c * c);
    const double f = (1. - theta) * tr / c23 + theta * (D * D + 1.) / c;
    if(grad)
    {
      // dF/dJ = (1-theta) (2 J / c^(2/3) - 2/3 tr c' / c^(5/3) C) + theta (2 D / c - (D^2+1) c' / c^2) C
      const double a1 = (1. - theta) * 2. / c23;
      const double a2 = -(1. - theta) * (2. / 3.) * tr * cd / (c23 * c) + theta * (2. * D / c - (D * D + 1.) * cd / (c * c));
      double G[3][3];
      for(int a = 0; a < 3; ++a)
        for(int k = 0; k < 3; ++k)
          G[a][k] = el.weight * (a1 * J[a][k] + a2 * C[a][k]);
      // dF/dX = G * Minv^T: column k is the gradient of corner k + 1
      for(int a = 0; a < 3; ++a)
      {
        double s = 0.;
        for(int k = 0; k < 3; ++k)
        {
          const double gk = G[a][0] * el.minv[k * 3 + 0] + G[a][1] * el.minv[k * 3 + 1] + G[a][2] * el.minv[k * 3 + 2];
          grad[3 * (k + 1) + a] = gk;
          s += gk;
        }
        grad[a] = -s;
      }
    }
    return el.weight * f;
  }

  // the same for a surface triangle in its chart plane (grad[2 k + a]: corner k, in-plane axis a)
  static double tri_term(const Element& el, const std::vector<double>& x, double eps, double theta, double* grad)
  {
    double J[2][2];
    jacobian2(el, x, J);
    const double C[2][2] = {{J[1][1], -J[1][0]}, {-J[0][1], J[0][0]}};
    const double D = J[0][0] * J[1][1] - J[0][1] * J[1][0];
    const double tr = J[0][0] * J[0][0] + J[0][1] * J[0][1] + J[1][0] * J[1][0] + J[1][1] * J[1][1];
    const double c = chi(D, eps), cd = chi_derivative(D, eps);
    const double f = (1. - theta) * tr / c + theta * (D * D + 1.) / c;
    if(grad)
    {
      const double a1 = (1. - theta) * 2. / c;
      const double a2 = -(1. - theta) * tr * cd / (c * c) + theta * (2. * D / c - (D * D + 1.) * cd / (c * c));
      double G[2][2];
      for(int a = 0; a < 2; ++a)
        for(int k = 0; k < 2; ++k)
          G[a][k] = el.weight * (a1 * J[a][k] + a2 * C[a][k]);
      for(int a = 0; a < 2; ++a)
      {
        double s = 0.;
        for(int k = 0; k < 2; ++k)
        {
          const double gk = G[a][0] * el.minv[k * 2 + 0] + G[a][1] * el.minv[k * 2 + 1];
          grad[2 * (k + 1) + a] = gk;
          s += gk;
        }
        grad[a] = -s;
      }
    }
    return el.weight * f;
  }

  // E_eps(x), and its gradient in g when g is not null. The element terms are computed in parallel
  // (TBB, when linked) into per-element buffers, then summed and scattered in element order, so the
  // result does not depend on the number of threads.
  double energy(const std::vector<double>& x, double eps, std::vector<double>* g)
  {
    ++stats_.evaluations;
    const std::size_t nt = active_tets_.size(), nf = active_tris_.size(), n = nt + nf;
    stats_.work += double(n);
    const double theta = s_.theta;
    term_.resize(n);
    if(g)
      grad_.resize(12 * nt + 6 * nf);
    auto compute = [&](std::size_t begin, std::size_t end) {
      for(std::size_t i = begin; i < end; ++i)
      {
        if(i < nt)
          term_[i] = tet_term(tets_[active_tets_[i]], x, eps, theta, g ? grad_.data() + 12 * i : nullptr);
        else
          term_[i] = tri_term(tris_[active_tris_[i - nt]], x, eps, theta, g ? grad_.data() + 12 * nt + 6 * (i - nt) : nullptr);
      }
    };
#ifdef CGAL_LINKED_WITH_TBB
    if(n > 4096)
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1024),
                        [&](const tbb::blocked_range<std::size_t>& r) { compute(r.begin(), r.end()); });
    else
#endif
      compute(0, n);
    double e = 0.;
    for(std::size_t i = 0; i < n; ++i)
      e += term_[i];
    if(!g)
      return e;
    auto gather = [&](std::size_t begin, std::size_t end) {
      for(std::size_t u = begin; u < end; ++u)
      {
        double sum = 0.;
        for(std::size_t i = gather_offsets_[u]; i < gather_offsets_[u + 1]; ++i)
          sum += grad_[gather_entries_[i]];
        (*g)[u] = sum;
      }
    };
#ifdef CGAL_LINKED_WITH_TBB
    if(n > 4096)
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, g->size(), 4096),
                        [&](const tbb::blocked_range<std::size_t>& r) { gather(r.begin(), r.end()); });
    else
#endif
      gather(0, g->size()); // an unknown that does not move has no entry: its gradient is 0
    return e;
  }

  // L-BFGS (two-loop recursion, memory 10) with a backtracking Armijo line search, over the
  // movable unknowns only
  template <class TimePoint>
  void minimize(std::vector<double>& x, double eps, std::vector<double>& full_gradient, const TimePoint& start)
  {
    typedef std::chrono::steady_clock Clock;
    std::vector<std::size_t> idx;
    for(std::size_t i = 0; i < x.size(); ++i)
      if(movable_[i])
        idx.push_back(i);
    const std::size_t n = idx.size(), m = 10;
    if(n == 0)
      return;
    auto dot = [n](const std::vector<double>& a, const std::vector<double>& b) {
      double r = 0.;
      for(std::size_t i = 0; i < n; ++i)
        r += a[i] * b[i];
      return r;
    };
    std::deque<std::vector<double> > S, Y;
    std::deque<double> rho;
    std::vector<double> g(n), gn(n), d(n), alpha(m), xn = x;
    double e = energy(x, eps, &full_gradient);
    for(std::size_t i = 0; i < n; ++i)
      g[i] = full_gradient[idx[i]];
    for(unsigned int it = 0; it < s_.max_inner_iterations; ++it)
    {
      // d = -H g
      for(std::size_t i = 0; i < n; ++i)
        d[i] = -g[i];
      for(std::size_t k = S.size(); k-- > 0;)
      {
        alpha[k] = rho[k] * dot(S[k], d);
        for(std::size_t i = 0; i < n; ++i)
          d[i] -= alpha[k] * Y[k][i];
      }
      const double gg = dot(g, g);
      if(!(gg > 0.))
        return;
      // without curvature pairs, a first step that moves the unknowns by about 1e-3
      const double gamma = S.empty() ? 1e-3 / std::sqrt(gg) : dot(S.back(), Y.back()) / dot(Y.back(), Y.back());
      for(std::size_t i = 0; i < n; ++i)
        d[i] *= gamma;
      for(std::size_t k = 0; k < S.size(); ++k)
      {
        const double b = rho[k] * dot(Y[k], d);
        for(std::size_t i = 0; i < n; ++i)
          d[i] += S[k][i] * (alpha[k] - b);
      }
      double gd = dot(g, d);
      if(!(gd < 0.))
      {
        // not a descent direction: restart from the gradient
        S.clear();
        Y.clear();
        rho.clear();
        for(std::size_t i = 0; i < n; ++i)
          d[i] = -g[i] * 1e-3 / std::sqrt(gg);
        gd = -1e-3 * std::sqrt(gg);
      }
      double step = 1., en = 0.;
      bool ok = false;
      for(int ls = 0; ls < 40; ++ls)
      {
        for(std::size_t i = 0; i < n; ++i)
          xn[idx[i]] = x[idx[i]] + step * d[i];
        en = energy(xn, eps, &full_gradient);
        if(std::isfinite(en) && en <= e + 1e-4 * step * gd)
        {
          ok = true;
          break;
        }
        step *= 0.5;
      }
      if(!ok)
      {
        for(std::size_t i = 0; i < n; ++i)
          xn[idx[i]] = x[idx[i]];
        return;
      }
      std::vector<double> sv(n), yv(n);
      for(std::size_t i = 0; i < n; ++i)
      {
        gn[i] = full_gradient[idx[i]];
        sv[i] = xn[idx[i]] - x[idx[i]];
        yv[i] = gn[i] - g[i];
        x[idx[i]] = xn[idx[i]];
      }
      const double sy = dot(sv, yv), decrease = e - en;
      g.swap(gn);
      e = en;
      if(sy > 1e-300)
      {
        S.push_back(std::move(sv));
        Y.push_back(std::move(yv));
        rho.push_back(1. / sy);
        if(S.size() > m)
        {
          S.pop_front();
          Y.pop_front();
          rho.pop_front();
        }
      }
      if(decrease <= 1e-10 * std::abs(e))
        return;
      if(stats_.work > s_.max_work)
        return;
      if((it & 15) == 15 && std::chrono::duration<double>(Clock::now() - start).count() > s_.max_seconds)
        return;
    }
  }

  const Reduced_coordinates& rc_;
  Settings s_;
  std::vector<Element> tets_, tris_;
  std::vector<std::size_t> active_tets_, active_tris_;
  std::vector<char> movable_;
  std::vector<double> term_, grad_; // per active element: its energy term and its corner gradients
  std::vector<std::size_t> gather_offsets_, gather_entries_; // per unknown, its entries of grad_ (CSR)
  std::vector<std::vector<std::size_t> > vertex_elements_;
  Foldover_free_statistics stats_;
};

} // namespace internal
} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_INTERNAL_DEFORMATION_FOLDOVER_FREE_H
