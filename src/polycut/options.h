// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Command-line options of `polycut` (a small hand-written parser, unit-tested in
// test/Polycube/test_polycut_command.cpp).

#ifndef POLYCUT_OPTIONS_H
#define POLYCUT_OPTIONS_H

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

namespace polycut {

enum class Stage { GRAPHCUT, LABEL, POLYCUBE };

inline const char* stage_name(Stage s)
{
  return s == Stage::GRAPHCUT ? "graphcut" : s == Stage::LABEL ? "label" : "polycube";
}

struct Options
{
  std::string input;
  std::string output_directory; // empty: polycut_out/<input stem>
  std::string labels_file;      // non-empty: this labeling instead of the topological step (stages label, polycube)
  double compactness = 3.;
  Stage stage = Stage::LABEL;
  std::string hill_climbing = "fast";
  std::string energy_weighting = "area_length";
  bool boundary_optimization = true; // §3.2.2, stage polycube only
  bool absorb_slivers = true;        // hill climbing
  unsigned realizability_iterations = 30; // hill climbing: more iterations for a realizable labeling
  bool repair_realizability = true; // exact PolyCube (stage polycube)
  double untangling_work_limit = 1.2e8; // stage polycube: element evaluations of the untangling (compute_exact_polycube's default)
  double untangling_time_limit = 60.;   // stage polycube: wall-clock seconds of each untangling (compute_exact_polycube's default)
  std::string tetgen_switches = "q2.0"; // stage polycube: TetGen quality switches (compute_exact_polycube's default)
  std::vector<double> compactness_retries{2.}; // stage polycube: factors of `compactness` labeled again when inverted elements remain
  std::vector<double> axis_stretches{0.6, 0.8}; // stage polycube: factors of each axis in turn, the input labeled again compressed along it, when inverted elements remain at the end
  std::vector<std::string> tetgen_retries{"q1.5"}; // stage polycube: other TetGen switches for the kept labeling when inverted elements remain
  bool stronger_untangling = true; // stage polycube: the kept labeling solved again with a stronger untangling when inverted elements remain
  bool enforce_side_orders = false; // stage polycube: the plane orders of the chart sides (and holes) enforced after each hard solve
  bool level_splits = true;        // stage polycube: the kept candidate's invalid charts split at a level when inverted elements remain
  bool chart_flips = true;         // stage polycube: the misaligned charts near the kept candidate's defects flipped when inverted elements remain
  bool misaligned_pieces = true;   // stage polycube: the misaligned pieces of charts near the kept candidate's defects relabeled when inverted elements remain
  std::string orientation;         // "input" or "best"; empty: best, or input with --labels (a given labeling is in the input's axes)
  unsigned threads = 0; // 0: all cores
  bool quiet = false;
  bool verbose = false; // detailed log of the exact PolyCube stage

  // whether the input is rotated to its best axis orientation (when that gains enough)
  bool best_orientation() const { return orientation == "best" || (orientation.empty() && labels_file.empty()); }
};

// --orientation best: the smallest Axis_orientation::gain() for which the input is rotated. The
// shared meshes that gain more are wrench 0.48, rolling_stage 0.39 and master_cylinder 0.33, CAD
// parts given at an angle; the organic shapes gain at most 0.105 (the embedded elephant, rotated
// by 48 degrees: its legs would no longer be upright), bimba 0.08, the others below 0.06.
constexpr double min_orientation_gain = 0.25;

enum class Parse_outcome { RUN, HELP, VERSION, ERROR };

inline const char* usage()
{
  return
"usage: polycut INPUT [-o OUTDIR] [--compactness C] [--stage graphcut|label|polycube]\n"
"               [--hill-climbing fast|restartable|none] [--energy-weighting none|area_length|scale_free]\n"
"               [--slivers absorb|keep] [--realizability-iterations N] [--boundary-optimization on|off]\n"
"               [--repair-realizability on|off] [--compactness-retries F,...|none]\n"
"               [--axis-stretches F,...|none]\n"
"               [--level-splits on|off] [--chart-flips on|off] [--misaligned-pieces on|off]\n"
"               [--stronger-untangling on|off] [--enforce-side-orders on|off]\n"
"               [--orientation input|best]\n"
"               [--untangling-work-limit W] [--untangling-time-limit T] [--tetgen-switches S]\n"
"               [--labels FILE] [--threads N] [--quiet] [--verbose]\n"
"               [--help] [--version]\n"
"\n"
"Computes a PolyCube labeling of the closed triangle mesh INPUT (OFF, OBJ, PLY or STL) with the\n"
"PolyCut method (Livesu et al., SIGGRAPH Asia 2013): every triangle gets one of the six axis\n"
"directions 0:+X 1:-X 2:+Y 3:-Y 4:+Z 5:-Z.\n"
"\n"
"options:\n"
"  -o, --output DIR        folder for the results (default: polycut_out/<input stem>); created if needed\n"
"  --compactness C         compactness factor c of Eq. 1, C > 0 (default 3; larger = fewer charts)\n"
"  --stage S               last stage to run (default: label):\n"
"                            graphcut  the pure graph-cut labeling of section 3.1 (no corner splitting)\n"
"                            label     the whole topological step: graph cut, corner splitting and\n"
"                                      hill climbing to a valid, all-monotone labeling\n"
"                            polycube  also the tetrahedral mesh (TetGen) and its deformation into the\n"
"                                      exact PolyCube (section 4), with the distortion metrics; opt-in\n"
"                                      while inverted elements can remain on real meshes (reported)\n"
"  --orientation input|best\n"
"                          best (default): when the rotation in which the faces look most along the\n"
"                          axes (the area-weighted mean of |n_x| + |n_y| + |n_z| over the unit normals\n"
"                          smallest) removes at least 25% of the input's misalignment above 1, label and\n"
"                          deform the rotated input; labels.txt and polycube.off are then in the rotated\n"
"                          axes (the rotation is in report.json orientation), segmentation.ply, tets.mesh\n"
"                          and the turning points in the input's. input: the input's axes. With --labels\n"
"                          the default is input (a given labeling is read in the input's axes); give\n"
"                          --orientation best to read a labels.txt written in the rotated axes\n"
"  --hill-climbing M       hill-climbing strategy of section 3.2 (default fast):\n"
"                            fast         charts found valid in any branch are frozen in all branches\n"
"                            restartable  also restart all branches after each freeze or chart split\n"
"                            none         no search: the corner-split graph cut is the result\n"
"  --energy-weighting W    none: Eq. 1 as printed (plain sums); area_length (default): fidelity terms\n"
"                          weighted by face area / mean area, compactness by edge length / mean length;\n"
"                          scale_free: the area_length weights of a uniform mesh of 50,000 faces of the\n"
"                          same area, so that results do not depend on the mesh resolution (closer to\n"
"                          the paper's tables on meshes of 20k-60k faces, noisier on coarse meshes)\n"
"  --slivers absorb|keep   hill climbing: absorb slivers (charts of a few faces, valid by the rules but\n"
"                          squeezed in the exact PolyCube) into their neighbours, or keep them like\n"
"                          any chart (default absorb; searched again with keep when absorb fails)\n"
"  --realizability-iterations N\n"
"                          hill climbing: when the first valid, all-monotone labeling has chart sides\n"
"                          that no chart planes can realize, search on for at most N iterations for\n"
"                          one that they can, and keep the most realizable (default 30; 0: stop at the\n"
"                          first valid, all-monotone labeling, as in the paper); then split the charts\n"
"                          whose plane must lie above itself by a strip of another label (0: not).\n"
"                          Stage polycube: when the exact PolyCube of that labeling keeps inverted\n"
"                          elements, the one before the splits and the first valid, all-monotone one\n"
"                          are tried too; the one with fewer is kept\n"
"  --boundary-optimization on|off\n"
"                          stage polycube: before the exact PolyCube, deform the labeling into an\n"
"                          approximate PolyCube and relabel pairs of charts and corner triplets to\n"
"                          align the boundaries with their axes (section 3.2.2, Eq. 5), keeping the\n"
"                          charts, their adjacency and corners, validity and monotonicity (default on)\n"
"  --repair-realizability on|off\n"
"                          stage polycube: when PolyCube faces are not valid polygons after the hard\n"
"                          solve, relabel around the chart sides that no chart planes can realize,\n"
"                          keeping the labeling valid (boundaries may become non-monotone); undone\n"
"                          unless the next hard solve has fewer invalid faces (default on). When\n"
"                          such relabelings leave inverted elements, the labeling is also solved\n"
"                          without them and the PolyCube with fewer inverted elements is kept\n"
"  --compactness-retries F,...|none\n"
"                          stage polycube: when every exact PolyCube so far keeps inverted elements,\n"
"                          run the graph cut and the hill climbing again at compactness F x C for\n"
"                          each factor F in turn, and solve those labelings too, until one is clean;\n"
"                          the PolyCube with the fewest inverted elements is kept (default 2; none:\n"
"                          only compactness C)\n"
"  --axis-stretches F,...|none\n"
"                          stage polycube: when the kept exact PolyCube still has inverted elements\n"
"                          after every other step, run the graph cut and the hill climbing again on\n"
"                          the input scaled by F along one axis (x, then y, then z), for each factor\n"
"                          F in turn, and solve each such labeling on the input itself (its final\n"
"                          labeling again when relabeled faces leave inverted elements), until one is\n"
"                          clean. F < 1 makes the fidelity favour that axis's labels on faces that\n"
"                          are tilted towards it (a tunnel winding around another one gets its steps\n"
"                          of that axis; lion_recon's thin parts get charts of the right sides with\n"
"                          y scaled by 0.8). The PolyCube with the fewest inverted elements is kept\n"
"                          (default 0.6,0.8; none to skip)\n"
"  --level-splits on|off  stage polycube: when every exact PolyCube so far keeps inverted elements, split\n"
"                          the charts of the kept one whose PolyCube face is not a valid polygon or\n"
"                          that have a handle at a level of their axis (walls between the parts below\n"
"                          and above, searched from when not valid), and solve that labeling too,\n"
"                          again from it while it is kept, 3 rounds at most; then, when inverted\n"
"                          elements remain and several charts are to split, each of at most 3 of\n"
"                          them alone, the next one among those of the kept PolyCube (default on)\n"
"  --chart-flips on|off   stage polycube: after the level splits, when inverted elements remain, flip\n"
"                          the charts near the kept PolyCube's defective charts whose faces look\n"
"                          across or against their label (alignment below 0.3) to the opposite label\n"
"                          of their axis, where the labeling stays valid, all-monotone and not less\n"
"                          realizable, and solve that labeling too (default on)\n"
"  --misaligned-pieces on|off\n"
"                          stage polycube: after the chart flips, when inverted elements remain, relabel\n"
"                          the pieces of the charts near the kept PolyCube's defective charts whose faces\n"
"                          look against their label (at least 3 faces connected within their chart, each\n"
"                          with alignment below -0.3) with the label closest to their mean normal, behind\n"
"                          a wall of another axis when that is the opposite label, where the labeling\n"
"                          stays valid and not less realizable (boundaries may become non-monotone), and\n"
"                          solve that labeling too (default on)\n"
"  --stronger-untangling on|off\n"
"                          stage polycube: when the kept exact PolyCube still has inverted elements,\n"
"                          solve its labeling once more with a stronger untangling (100 instead of 50\n"
"                          iterations per barrier step, stopping after 8 instead of 4 steps without\n"
"                          progress) and keep it when it has fewer inverted elements (default on)\n"
"  --enforce-side-orders on|off\n"
"                          stage polycube: after each hard solve, move the planes so that every chart\n"
"                          side lies between the planes its polygon needs (and every hole inside its\n"
"                          face) when that leaves fewer invalid PolyCube faces; the planes then stay\n"
"                          fixed in the first untangling when every face is valid (default off)\n"
"  --untangling-work-limit W\n"
"                          stage polycube: a deterministic bound on the work of the untangling of each\n"
"                          exact PolyCube, in element evaluations, W > 0 (default 1.2e8; larger: slower,\n"
"                          fewer inverted elements on hard inputs)\n"
"  --untangling-time-limit T\n"
"                          stage polycube: a wall-clock bound on each untangling, in seconds, T > 0\n"
"                          (default 60). It makes results depend on the machine's load; raise it for\n"
"                          reproducible benchmarks, where the work limit alone bounds the untangling\n"
"  --tetgen-switches S    stage polycube: the quality switches of the tetrahedral mesh (TetGen), made of\n"
"                          q (radius-edge bound, q[R][/A]), a (volume bound, aV), O (mesh optimization,\n"
"                          O[L][/M]), S (Steiner point limit, SN) and T (tolerance, TE) with plain decimal\n"
"                          numbers; p, Y, z and Q are always on, so that the surface is kept exactly\n"
"                          (default q2.0; a smaller q bound adds interior points)\n"
"  --tetgen-retries S1,S2,...\n"
"                          stage polycube: when inverted elements remain after the other steps (before\n"
"                          the stronger untangling), solve the kept candidate's final labeling, then\n"
"                          those of the two runners-up (the other candidates with the fewest inverted\n"
"                          elements), again on the tetrahedral mesh of each of these TetGen switches in\n"
"                          turn (as --tetgen-switches), each kept when it has fewer inverted elements;\n"
"                          none to skip (default q1.5)\n"
"  --labels FILE           use the labeling in FILE (one label 0..5 per input face, in input face order,\n"
"                          as labels.txt) instead of the topological step: no graph cut, no hill\n"
"                          climbing, no compactness retries. Stage label: its analysis (validity,\n"
"                          monotonicity, corners) in report.json; stage polycube: also its boundary\n"
"                          optimization and exact PolyCube. Not with stage graphcut\n"
"  --threads N             worker threads (default: all cores); results do not depend on it\n"
"  -q, --quiet             no progress on stderr (errors are still printed)\n"
"  -v, --verbose           stage polycube: a detailed log of the exact PolyCube on stderr (passes,\n"
"                          hard solves, repairs, untangling)\n"
"  -h, --help              print this help and exit\n"
"  --version               print the version and exit\n"
"\n"
"outputs in OUTDIR (stage polycube adds polycube.off, tets.mesh and polycube_tets.mesh): initial_labels.txt (graph-cut labeling;\n"
"not with --labels), labels.txt (final labeling, one label\n"
"per input face), segmentation.ply (mesh coloured by label: X blue, Y red, Z grey, - darker),\n"
"turning_points.xyz (turning points of initial_labels.txt, or of the --labels file), final_turning_points.xyz, report.json\n"
"(input, parameters, labeling statistics, hill climbing, boundary optimization, timings).\n"
"exit status: 0 on success, 1 on bad input or failure, 2 on a usage error.\n";
}

namespace detail {
inline bool parse_double(const std::string& s, double& out)
{
  if(s.empty())
    return false;
  char* end = nullptr;
  errno = 0;
  const double d = std::strtod(s.c_str(), &end);
  if(errno != 0 || end == s.c_str() || *end != '\0' || !std::isfinite(d))
    return false;
  out = d;
  return true;
}
inline bool parse_unsigned(const std::string& s, unsigned& out)
{
  if(s.empty() || s.size() > 6)
    return false;
  for(char c : s)
    if(c < '0' || c > '9')
      return false;
  out = static_cast<unsigned>(std::stoul(s));
  return true;
}
// the items of a comma-separated list, none for "none" (an empty item stays, for the caller to reject)
inline std::vector<std::string> comma_list(const std::string& v)
{
  std::vector<std::string> items;
  if(v == "none")
    return items;
  std::size_t start = 0;
  for(;;)
  {
    const std::size_t comma = v.find(',', start);
    items.push_back(v.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if(comma == std::string::npos)
      return items;
    start = comma + 1;
  }
}
// positive factors separated by commas, or none (an empty list)
inline bool parse_factors(const std::string& v, std::vector<double>& out)
{
  std::vector<double> factors;
  for(const std::string& item : comma_list(v))
  {
    double f = 0.;
    if(!parse_double(item, f) || f <= 0.)
      return false;
    factors.push_back(f);
  }
  out.swap(factors);
  return true;
}
// TetGen quality switches that keep the surface (p, Y, z and Q are set by the wrapper): each
// of q, a, O, S, T followed by an optional decimal number and, for q and O, an optional /number
inline bool valid_tetgen_switches(const std::string& s)
{
  std::size_t i = 0;
  const auto number = [&]() {
    const std::size_t start = i;
    bool dot = false;
    for(; i < s.size() && ((s[i] >= '0' && s[i] <= '9') || (s[i] == '.' && !dot)); ++i)
      if(s[i] == '.')
        dot = true;
    return i > start && !(i == start + 1 && s[start] == '.');
  };
  while(i < s.size())
  {
    const char c = s[i++];
    if(c != 'q' && c != 'a' && c != 'O' && c != 'S' && c != 'T')
      return false;
    const bool has_number = i < s.size() && s[i] != '/' && std::string("qaOST").find(s[i]) == std::string::npos;
    if(has_number && !number())
      return false;
    if(i < s.size() && s[i] == '/')
    {
      if(c != 'q' && c != 'O')
        return false;
      ++i;
      if(!number())
        return false;
    }
    if((c == 'a' || c == 'S' || c == 'T') && !has_number)
      return false;
  }
  return true;
}
} // namespace detail

/// parses `args` (without the program name); on ERROR, `error` holds one line
inline Parse_outcome parse_options(const std::vector<std::string>& args, Options& opt, std::string& error)
{
  for(std::size_t i = 0; i < args.size(); ++i)
  {
    std::string a = args[i], value;
    bool has_inline_value = false;
    if(a.size() > 2 && a[0] == '-' && a[1] == '-')
    {
      const std::size_t eq = a.find('=');
      if(eq != std::string::npos)
      {
        value = a.substr(eq + 1);
        a = a.substr(0, eq);
        has_inline_value = true;
      }
    }
    auto need_value = [&](std::string& v) -> bool {
      if(has_inline_value) { v = value; return true; }
      if(i + 1 >= args.size()) { error = "option " + a + " needs a value"; return false; }
      v = args[++i];
      return true;
    };
    std::string v;
    if(a == "-h" || a == "--help")
      return Parse_outcome::HELP;
    else if(a == "--version")
      return Parse_outcome::VERSION;
    else if(a == "-q" || a == "--quiet")
      opt.quiet = true;
    else if(a == "-v" || a == "--verbose")
      opt.verbose = true;
    else if(a == "-o" || a == "--output")
    {
      if(!need_value(v)) return Parse_outcome::ERROR;
      if(v.empty()) { error = "option " + a + " needs a non-empty folder name"; return Parse_outcome::ERROR; }
      opt.output_directory = v;
    }
    else if(a == "--compactness")
    {
      if(!need_value(v)) return Parse_outcome::ERROR;
      if(!detail::parse_double(v, opt.compactness) || opt.compactness <= 0.)
      { error = "--compactness expects a positive number, got '" + v + "'"; return Parse_outcome::ERROR; }
    }
    else if(a == "--stage")
    {
      if(!need_value(v)) return Parse_outcome::ERROR;
      if(v == "graphcut") opt.stage = Stage::GRAPHCUT;
      else if(v == "label") opt.stage = Stage::LABEL;
      else if(v == "polycube") opt.stage = Stage::POLYCUBE;
      else if(v == "hex" || v == "all")
      { error = "--stage " + v + " is not implemented yet (implemented: graphcut, label, polycube)"; return Parse_outcome::ERROR; }
      else { error = "--stage expects graphcut, label or polycube, got '" + v + "'"; return Parse_outcome::ERROR; }
    }
    else if(a == "--hill-climbing")
    {
      if(!need_value(v)) return Parse_outcome::ERROR;
      if(v != "fast" && v != "restartable" && v != "none")
      { error = "--hill-climbing expects fast, restartable or none, got '" + v + "'"; return Parse_outcome::ERROR; }
      opt.hill_climbing = v;
    }
    else if(a == "--energy-weighting")
    {
      if(!need_value(v)) return Parse_outcome::ERROR;
      if(v != "none" && v != "area_length" && v != "scale_free")
      { error = "--energy-weighting expects none, area_length or scale_free, got '" + v + "'"; return Parse_outcome::ERROR; }
      opt.energy_weighting = v;
    }
    else if(a == "--slivers")
    {
      if(!need_value(v)) return Parse_outcome::ERROR;
      if(v != "absorb" && v != "keep")
      { error = "--slivers expects absorb or keep, got '" + v + "'"; return Parse_outcome::ERROR; }
      opt.absorb_slivers = v == "absorb";
    }
    else if(a == "--boundary-optimization")
    {
      if(!need_value(v)) return Parse_outcome::ERROR;
      if(v != "on" && v != "off")
      { error = "--boundary-optimization expects on or off, got '" + v + "'"; return Parse_outcome::ERROR; }
      opt.boundary_optimization = v == "on";
    }
    else if(a == "--repair-realizability")
    {
      if(!need_value(v)) return Parse_outcome::ERROR;
      if(v != "on" && v != "off")
      { error = "--repair-realizability expects on or off, got '" + v + "'"; return Parse_outcome::ERROR; }
      opt.repair_realizability = v == "on";
    }
    else if(a == "--compactness-retries" || a == "--axis-stretches")
    {
      if(!need_value(v)) return Parse_outcome::ERROR;
      if(!detail::parse_factors(v, a == "--axis-stretches" ? opt.axis_stretches : opt.compactness_retries))
      { error = a + " expects positive factors separated by commas, or none, got '" + v + "'"; return Parse_outcome::ERROR; }
    }
    else if(a == "--tetgen-retries")
    {
      if(!need_value(v)) return Parse_outcome::ERROR;
      opt.tetgen_retries.clear();
      for(const std::string& item : detail::comma_list(v))
      {
        if(item.empty() || !detail::valid_tetgen_switches(item))
        { error = "--tetgen-retries expects TetGen switches (as --tetgen-switches) separated by commas, or none, got '" + v + "'"; return Parse_outcome::ERROR; }
        opt.tetgen_retries.push_back(item);
      }
    }
    else if(a == "--level-splits")
    {
      if(!need_value(v)) return Parse_outcome::ERROR;
      if(v != "on" && v != "off")
      { error = "--level-splits expects on or off, got '" + v + "'"; return Parse_outcome::ERROR; }
      opt.level_splits = v == "on";
    }
    else if(a == "--chart-flips")
    {
      if(!need_value(v)) return Parse_outcome::ERROR;
      if(v != "on" && v != "off")
      { error = "--chart-flips expects on or off, got '" + v + "'"; return Parse_outcome::ERROR; }
      opt.chart_flips = v == "on";
    }
    else if(a == "--misaligned-pieces")
    {
      if(!need_value(v)) return Parse_outcome::ERROR;
      if(v != "on" && v != "off")
      { error = "--misaligned-pieces expects on or off, got '" + v + "'"; return Parse_outcome::ERROR; }
      opt.misaligned_pieces = v == "on";
    }
    else if(a == "--orientation")
    {
      if(!need_value(v)) return Parse_outcome::ERROR;
      if(v != "input" && v != "best")
      { error = "--orientation expects input or best, got '" + v + "'"; return Parse_outcome::ERROR; }
      opt.orientation = v;
    }
    else if(a == "--stronger-untangling")
    {
      if(!need_value(v)) return Parse_outcome::ERROR;
      if(v != "on" && v != "off")
      { error = "--stronger-untangling expects on or off, got '" + v + "'"; return Parse_outcome::ERROR; }
      opt.stronger_untangling = v == "on";
    }
    else if(a == "--enforce-side-orders")
    {
      if(!need_value(v)) return Parse_outcome::ERROR;
      if(v != "on" && v != "off")
      { error = "--enforce-side-orders expects on or off, got '" + v + "'"; return Parse_outcome::ERROR; }
      opt.enforce_side_orders = v == "on";
    }
    else if(a == "--untangling-work-limit")
    {
      if(!need_value(v)) return Parse_outcome::ERROR;
      if(!detail::parse_double(v, opt.untangling_work_limit) || opt.untangling_work_limit <= 0.)
      { error = "--untangling-work-limit expects a positive number, got '" + v + "'"; return Parse_outcome::ERROR; }
    }
    else if(a == "--untangling-time-limit")
    {
      if(!need_value(v)) return Parse_outcome::ERROR;
      if(!detail::parse_double(v, opt.untangling_time_limit) || opt.untangling_time_limit <= 0.)
      { error = "--untangling-time-limit expects a positive number of seconds, got '" + v + "'"; return Parse_outcome::ERROR; }
    }
    else if(a == "--tetgen-switches")
    {
      if(!need_value(v)) return Parse_outcome::ERROR;
      if(!detail::valid_tetgen_switches(v))
      { error = "--tetgen-switches expects TetGen switches among q, a, O, S and T with decimal numbers (e.g. q1.5 or q1.8a0.001), got '" + v + "'"; return Parse_outcome::ERROR; }
      opt.tetgen_switches = v;
    }
    else if(a == "--realizability-iterations")
    {
      if(!need_value(v)) return Parse_outcome::ERROR;
      if(!detail::parse_unsigned(v, opt.realizability_iterations))
      { error = "--realizability-iterations expects a non-negative integer, got '" + v + "'"; return Parse_outcome::ERROR; }
    }
    else if(a == "--labels")
    {
      if(!need_value(v)) return Parse_outcome::ERROR;
      if(v.empty()) { error = "option --labels needs a file name"; return Parse_outcome::ERROR; }
      opt.labels_file = v;
    }
    else if(a == "--threads")
    {
      if(!need_value(v)) return Parse_outcome::ERROR;
      if(!detail::parse_unsigned(v, opt.threads) || opt.threads == 0)
      { error = "--threads expects a positive integer, got '" + v + "'"; return Parse_outcome::ERROR; }
    }
    else if(a.size() > 1 && a[0] == '-')
    { error = "unknown option " + a + " (see polycut --help)"; return Parse_outcome::ERROR; }
    else
    {
      if(!opt.input.empty())
      { error = "more than one input file given ('" + opt.input + "' and '" + a + "')"; return Parse_outcome::ERROR; }
      opt.input = a;
    }
  }
  if(opt.input.empty())
  { error = "no input mesh given (see polycut --help)"; return Parse_outcome::ERROR; }
  if(!opt.labels_file.empty() && opt.stage == Stage::GRAPHCUT)
  { error = "--labels replaces the topological step: use it with --stage label or polycube, not graphcut"; return Parse_outcome::ERROR; }
  return Parse_outcome::RUN;
}

} // namespace polycut

#endif // POLYCUT_OPTIONS_H
