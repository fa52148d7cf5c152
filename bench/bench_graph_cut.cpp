// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Benchmark of the graph-cut engine (issue 3): Potts and PolyCut-style 6-label energies on the dual graphs
// of shared meshes, side by side with CGAL::alpha_expansion_graphcut (Boost adjacency-list backend).
// Usage: bench_graph_cut [repetitions=3] [mesh.off ...]   (default: bunny, fertility_52k, elephant)
// Prints a Markdown table (median wall-clock times over the repetitions).
//        bench_graph_cut --polycut-only [solves=21] [mesh.off ...]   (default: fertility_52k)
// Runs only the PolyCut-style solve from the constant start, `solves` times on one solver per mesh, and prints
// the min / median / max thread CPU time (and wall time) of the solves, the energy, the number of moves and the
// hash of the labels: for reproducible A/B comparisons of two builds (alternate the two binaries).

#include "../test/Polycube/dual_mesh.h"

#include <CGAL/Polycube/Alpha_expansion.h>
#include <CGAL/Polycube/Multilabel_energy.h>
#include <CGAL/Polycube/label.h>

#include <CGAL/boost/graph/alpha_expansion_graphcut.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <queue>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <time.h>

using namespace CGAL::Polycube;

namespace {

const double INF = std::numeric_limits<double>::infinity();

using Polycube_test::Dual_mesh;
using Polycube_test::fidelity;
using Polycube_test::read_dual_mesh;


double thread_cpu_seconds()
{
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

// wall-clock and thread CPU time of one measured call (the machine is shared: CPU time is the steadier one)
struct Stopwatch
{
  std::chrono::steady_clock::time_point w0 = std::chrono::steady_clock::now();
  double c0 = thread_cpu_seconds();
};

double seconds_since(const Stopwatch& sw, std::vector<double>& cpu)
{
  cpu.push_back(thread_cpu_seconds() - sw.c0);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - sw.w0).count();
}

double median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double compactness_weight(double dot)
{
  const double x = (dot - 1.) / 0.25;
  return 3. * std::exp(-0.5 * x * x);
}

void set_fidelity(Multilabel_energy& e, const Dual_mesh& dm)
{
  for(std::size_t f = 0; f < dm.normals.size(); ++f)
    for(std::size_t l = 0; l < 6; ++l)
      e.set_unary(f, l, fidelity(dm.normals[f], l));
}

std::vector<double> potts_table(bool forbid_opposite)
{
  std::vector<double> t(36, 1.);
  for(std::size_t a = 0; a < 6; ++a)
  {
    t[a * 6 + a] = 0.;
    if(forbid_opposite)
      t[a * 6 + (a ^ 1)] = INF;
  }
  return t;
}

// FNV-1a hash of a labeling (to check that a change of the solver leaves the labels unchanged)
unsigned long long labels_hash(const std::vector<std::size_t>& labels)
{
  unsigned long long h = 1469598103934665603ull;
  for(std::size_t l : labels)
  {
    h ^= static_cast<unsigned long long>(l);
    h *= 1099511628211ull;
  }
  return h;
}

// a window of about `fraction` of the faces, grown by BFS over edge-adjacent faces from a seed
std::vector<std::size_t> window(const Dual_mesh& dm, std::size_t seed, double fraction)
{
  const std::size_t n = dm.normals.size();
  std::vector<std::vector<std::size_t> > adj(n);
  for(const auto& pq : dm.edge_pairs)
  {
    adj[pq[0]].push_back(pq[1]);
    adj[pq[1]].push_back(pq[0]);
  }
  const std::size_t target = std::size_t(fraction * double(n));
  std::vector<char> seen(n, 0);
  std::vector<std::size_t> out;
  std::queue<std::size_t> q;
  q.push(seed);
  seen[seed] = 1;
  while(!q.empty() && out.size() < target)
  {
    std::size_t f = q.front();
    q.pop();
    out.push_back(f);
    for(std::size_t g : adj[f])
      if(!seen[g])
      {
        seen[g] = 1;
        q.push(g);
      }
  }
  return out;
}

// the PolyCut-style energy of the bench: fidelity, Potts on edge-adjacent faces with opposite labels forbidden,
// opposite labels forbidden on vertex-only adjacent faces (weight 0)
void build_polycut_energy(Multilabel_energy& pc, const Dual_mesh& dm)
{
  set_fidelity(pc, dm);
  const std::size_t te = pc.add_pair_table(potts_table(true));
  std::vector<double> only_forbidden(36, 0.);
  for(std::size_t a = 0; a < 6; ++a)
    only_forbidden[a * 6 + (a ^ 1)] = INF;
  const std::size_t tv = pc.add_pair_table(only_forbidden);
  for(std::size_t i = 0; i < dm.edge_pairs.size(); ++i)
    pc.add_pair(dm.edge_pairs[i][0], dm.edge_pairs[i][1], compactness_weight(dm.edge_dot[i]), te);
  for(const auto& pq : dm.vertex_pairs)
    pc.add_pair(pq[0], pq[1], 0., tv);
}

// --polycut-only: the PolyCut constant-start solve only, `solves` times per mesh
int polycut_only(int solves, const std::vector<std::string>& files)
{
  for(const std::string& file : files)
  {
    Dual_mesh dm;
    if(!read_dual_mesh(file, dm))
    {
      std::fprintf(stderr, "cannot read %s (skipped)\n", file.c_str());
      continue;
    }
    const std::string name = file.substr(file.find_last_of('/') + 1);
    const std::size_t n = dm.normals.size();
    Multilabel_energy pc(n, 6);
    build_polycut_energy(pc, dm);
    Alpha_expansion ae(pc);
    std::vector<double> wall, cpu;
    std::vector<std::size_t> labels;
    Alpha_expansion_result res;
    unsigned long long hash = 0;
    bool same_hash = true;
    for(int r = 0; r < solves; ++r)
    {
      labels.assign(n, 0);
      Stopwatch t0;
      res = ae.solve(labels);
      wall.push_back(seconds_since(t0, cpu));
      const unsigned long long h = labels_hash(labels);
      if(r > 0 && h != hash)
        same_hash = false;
      hash = h;
    }
    std::vector<double> sc = cpu;
    std::sort(sc.begin(), sc.end());
    std::printf("%s: %zu faces, PolyCut constant start, %d solves: CPU min %.4f median %.4f max %.4f s (wall median "
                "%.4f s); energy %.6f, %zu moves, %s; labels hash %016llx%s\n",
                name.c_str(), n, solves, sc.front(), median(cpu), sc.back(), median(wall), res.energy, res.moves,
                res.message.c_str(), hash, same_hash ? "" : " (HASH DIFFERS BETWEEN SOLVES)");
    std::fflush(stdout);
    if(!same_hash)
      return EXIT_FAILURE;
  }
  return EXIT_SUCCESS;
}

} // namespace

int main(int argc, char** argv)
{
  int reps = 3;
  std::vector<std::string> files;
  const bool only_polycut = argc > 1 && std::string(argv[1]) == "--polycut-only";
  const int first_arg = only_polycut ? 2 : 1;
  if(only_polycut)
    reps = 21;
  if(argc > first_arg)
    reps = std::max(1, std::atoi(argv[first_arg]));
  for(int i = first_arg + 1; i < argc; ++i)
    files.push_back(argv[i]);
  if(files.empty())
  {
    if(only_polycut)
      files.push_back(std::string(POLYCUBE_SHARED_DIR) + "/data/meshes/fertility_52k.off");
    else
      for(const char* name : {"bunny.off", "fertility_52k.off", "elephant.off"})
        files.push_back(std::string(POLYCUBE_SHARED_DIR) + "/data/meshes/" + name);
  }
  if(only_polycut)
    return polycut_only(reps, files);

  std::printf("| mesh | faces | edge pairs | vertex-only pairs | energy | solver | wall (s) | CPU (s) | energy value | moves | note |\n");
  std::printf("|---|---:|---:|---:|---|---|---:|---:|---:|---:|---|\n");
  for(const std::string& file : files)
  {
    Dual_mesh dm;
    if(!read_dual_mesh(file, dm))
    {
      std::fprintf(stderr, "cannot read %s (skipped)\n", file.c_str());
      continue;
    }
    std::string name = file.substr(file.find_last_of('/') + 1);
    const std::size_t n = dm.normals.size();
    char head[256];
    std::snprintf(head, sizeof(head), "| %s | %zu | %zu | %zu ", name.c_str(), n, dm.edge_pairs.size(),
                  dm.vertex_pairs.size());

    // ---------------- Potts: ours vs CGAL (adjacency list)
    Multilabel_energy potts(n, 6);
    set_fidelity(potts, dm);
    const std::size_t tp = potts.add_pair_table(potts_table(false));
    std::vector<double> w;
    std::vector<std::pair<std::size_t, std::size_t> > edges;
    for(std::size_t i = 0; i < dm.edge_pairs.size(); ++i)
    {
      w.push_back(compactness_weight(dm.edge_dot[i]));
      edges.emplace_back(dm.edge_pairs[i][0], dm.edge_pairs[i][1]);
      potts.add_pair(dm.edge_pairs[i][0], dm.edge_pairs[i][1], w.back(), tp);
    }
    std::vector<std::vector<double> > cost(6, std::vector<double>(n));
    for(std::size_t l = 0; l < 6; ++l)
      for(std::size_t f = 0; f < n; ++f)
        cost[l][f] = potts.unary(f, l);

    std::vector<double> t_ours, t_cgal, t_build, c_ours, c_cgal, c_build;
    double e_ours = 0., e_cgal = 0.;
    std::size_t moves_ours = 0;
    for(int r = 0; r < reps; ++r)
    {
      Stopwatch t0;
      Alpha_expansion ae(potts);
      t_build.push_back(seconds_since(t0, c_build));
      std::vector<std::size_t> labels(n, 0);
      t0 = Stopwatch();
      Alpha_expansion_result res = ae.solve(labels);
      t_ours.push_back(seconds_since(t0, c_ours));
      e_ours = potts.energy(labels);
      moves_ours = res.moves;
      std::vector<std::size_t> cl(n, 0);
      t0 = Stopwatch();
      CGAL::alpha_expansion_graphcut(edges, w, cost, cl, CGAL::Alpha_expansion_boost_adjacency_list_tag());
      t_cgal.push_back(seconds_since(t0, c_cgal));
      e_cgal = potts.energy(cl);
    }
    std::printf("%s| Potts | Polycube Alpha_expansion | %.4f | %.4f | %.6f | %zu | solver construction %.4f s |\n", head,
                median(t_ours), median(c_ours), e_ours, moves_ours, median(t_build));
    std::printf("%s| Potts | CGAL alpha_expansion_graphcut (adjacency list) | %.4f | %.4f | %.6f | - | speed-up %.1fx (CPU), energy ours-CGAL %.2e |\n",
                head, median(t_cgal), median(c_cgal), e_cgal, median(c_cgal) / median(c_ours), e_ours - e_cgal);

    // ---------------- PolyCut-style: opposite labels forbidden on edge- and vertex-adjacent pairs
    Multilabel_energy pc(n, 6);
    build_polycut_energy(pc, dm);

    Alpha_expansion ae(pc);
    std::vector<double> t_full, t_warm, t_win, c_full, c_warm, c_win;
    std::vector<std::size_t> labels;
    Alpha_expansion_result res;
    for(int r = 0; r < reps; ++r)
    {
      labels.assign(n, 0);
      Stopwatch t0;
      res = ae.solve(labels);
      t_full.push_back(seconds_since(t0, c_full));
    }
    const bool feasible = std::isfinite(pc.energy(labels));
    std::printf("%s| PolyCut | Polycube Alpha_expansion, constant start | %.4f | %.4f | %.6f | %zu | %s, %s; labels hash %016llx |\n",
                head, median(t_full), median(c_full), res.energy, res.moves, feasible ? "feasible" : "INFEASIBLE",
                res.message.c_str(), labels_hash(labels));

    // local cost change on 5% of the faces: perturb the fidelity of a window, then re-solve
    const std::vector<std::size_t> converged = labels;
    std::vector<std::size_t> win = window(dm, n / 3, 0.05);
    std::mt19937 rng(1);
    std::normal_distribution<double> noise(0., 0.3);
    for(std::size_t f : win)
    {
      std::array<double, 3> nn = dm.normals[f];
      for(double& c : nn)
        c += noise(rng);
      const double len = std::sqrt(nn[0] * nn[0] + nn[1] * nn[1] + nn[2] * nn[2]);
      for(double& c : nn)
        c /= len;
      for(std::size_t l = 0; l < 6; ++l)
        pc.set_unary(f, l, fidelity(nn, l));
    }
    Alpha_expansion_result rw, rf;
    std::vector<std::size_t> lw, lf;
    for(int r = 0; r < reps; ++r)
    {
      lw = converged;
      Stopwatch t0;
      rw = ae.solve(lw, win);
      t_win.push_back(seconds_since(t0, c_win));
      lf = converged;
      t0 = Stopwatch();
      rf = ae.solve(lf);
      t_warm.push_back(seconds_since(t0, c_warm));
    }
    std::printf("%s| PolyCut, 5%% window changed | full re-solve from previous labels | %.4f | %.4f | %.6f | %zu | |\n", head,
                median(t_warm), median(c_warm), pc.energy(lf), rf.moves);
    std::printf("%s| PolyCut, 5%% window changed | active-window re-solve (%zu nodes) | %.5f | %.5f | %.6f | %zu | %.0fx faster (CPU) than the full solve from a constant start, %.0fx than the full warm re-solve; %s |\n",
                head, win.size(), median(t_win), median(c_win), pc.energy(lw), rw.moves, median(c_full) / median(c_win),
                median(c_warm) / median(c_win), std::isfinite(pc.energy(lw)) ? "feasible" : "INFEASIBLE");
    std::fflush(stdout);
  }
  return EXIT_SUCCESS;
}
