#!/usr/bin/env python3
"""Benchmark of the topological step (graph cut + corner splitting + hill climbing) of `polycut`.

Runs `polycut` sequentially (one process at a time) and prints Markdown tables:
  1. every mesh of MESHDIR/*.off with default settings (fast hill climbing, c = 3); meshes whose
     final labeling is not valid + all-monotone are re-run with --hill-climbing restartable;
  2. the models of Table 1 of the PolyCut paper at the paper's compactness, beside the paper's
     corners / charts;
  3. a compactness sweep on bunny (paper Table 2);
  4. a summary.
For every run it records the wall time of the process and its CPU time (user + sys, from
resource.getrusage(RUSAGE_CHILDREN) deltas), since polycut is multi-threaded.
Identical runs (same mesh, same arguments) are executed once and reused across tables.

usage: bench/topological_step_benchmark.py POLYCUT MESHDIR OUTROOT [--json RAW.json] [--timeout S]
                                          [--meshes STEM,STEM,...] [--no-paper-tables]
  --meshes: only these meshes (file stems) in table 1 (and in tables 2-3 where they appear);
  --no-paper-tables: table 1 and the summary only.
"""
import argparse, glob, json, os, resource, subprocess, sys, time

PAPER_TABLE1 = [  # (mesh stem, display name, compactness, paper corners, paper charts)
    ("bunny", "bunny", 3, 64, 34),
    ("kitten", "kitten", 3, 32, 16),
    ("bimba", "bimba", 4, 30, 17),
    ("fertility", "fertility", 3, 94, 42),
    ("rocker_arm", "rocker arm", 3, 62, 34),
    ("bumpy_torus", "bumpy torus", 3, 172, 86),
    ("kiss", "kiss", 3, 120, 56),
    ("armadillo", "armadillo", 4.5, 140, 72),
    ("lion_recon", "lion (lion_recon)", 4, 74, 39),
]
PAPER_TABLE2 = [(3, 64), (6, 34), (10, 16), (17, 8)]  # bunny: compactness, paper corners

_cache = {}


def busy_cpu_s():
    """System-wide busy CPU seconds (all cores) from /proc/stat, to see what else ran meanwhile."""
    try:
        f = open("/proc/stat").readline().split()[1:]
        v = [int(x) for x in f]
        idle = v[3] + (v[4] if len(v) > 4 else 0)
        return (sum(v[:8]) - idle) / os.sysconf("SC_CLK_TCK")
    except OSError:
        return float("nan")


def run(polycut, mesh, outroot, extra, timeout):
    key = (mesh, tuple(extra))
    if key in _cache:
        return _cache[key]
    stem = os.path.splitext(os.path.basename(mesh))[0]
    tag = "_".join(a.lstrip("-") for a in extra) or "default"
    out = os.path.join(outroot, tag, stem)
    cmd = [polycut, mesh, "-o", out, "-q"] + extra
    ru0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    b0 = busy_cpu_s()
    t0 = time.monotonic()
    res = {"mesh": stem, "args": extra, "cmd": " ".join(cmd)}
    try:
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
        res["returncode"] = r.returncode
        res["stderr"] = r.stderr.strip()[-500:]
    except subprocess.TimeoutExpired:
        res["returncode"] = None
        res["stderr"] = f"timeout after {timeout} s"
    wall = time.monotonic() - t0
    ru1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    res["wall_s"] = wall
    res["cpu_s"] = (ru1.ru_utime - ru0.ru_utime) + (ru1.ru_stime - ru0.ru_stime)
    # CPU time used by every other process on the machine during the run (0 = quiet machine)
    res["others_cpu_s"] = max(0.0, busy_cpu_s() - b0 - res["cpu_s"])
    rep_path = os.path.join(out, "report.json")
    if res["returncode"] == 0 and os.path.exists(rep_path):
        res["report"] = json.load(open(rep_path))
    print(f"[{time.strftime('%H:%M:%S')}] {stem} {' '.join(extra)}: rc={res['returncode']} "
          f"wall={wall:.1f}s cpu={res['cpu_s']:.1f}s others={res['others_cpu_s']:.1f}s", file=sys.stderr, flush=True)
    _cache[key] = res
    return res


def ok(res):
    rep = res.get("report")
    return bool(rep) and rep["labeling"]["final"]["valid"] and rep["labeling"]["final"]["all_monotone"]


def yn(b):
    return "yes" if b else "NO"


def collapsing(rep):
    """collapsing triangles: after the search -> after the clean-up (the final labeling)"""
    hc = rep["labeling"].get("hill_climbing", {})
    final = rep["labeling"]["final"].get("collapsing_triangles", "?")
    return f"{hc.get('collapsing_triangles_before_cleanup', '?')}→{final}"


def row_table1(res, mode):
    rep = res.get("report")
    if not rep:
        return f"| {res['mesh']} | {mode} | | | | | | | | | | | {res['wall_s']:.2f} | {res['cpu_s']:.2f} | {res['others_cpu_s']:.1f} | error: {res['stderr']} |"
    lab = rep["labeling"]
    i, f, hc, ts = lab["initial"], lab["final"], lab.get("hill_climbing", {}), rep["timing_s"]
    reason = "" if ok(res) else hc.get("stop_reason", "")
    if hc.get("cap_reached"):
        reason += " (cap reached)"
    return (f"| {res['mesh']} | {mode} | {rep['input']['faces']} | {rep['input']['genus']} | "
            f"{i['charts']}/{i['corners']}/{i['turning_points']} | "
            f"{f['charts']}/{f['corners']}/{f['turning_points']} | {yn(f['valid'])} | {yn(f['all_monotone'])} | "
            f"{hc.get('iterations', '')} | {collapsing(rep)} | {ts.get('hill_climbing', 0):.2f} | {ts['total']:.2f} | "
            f"{res['wall_s']:.2f} | {res['cpu_s']:.2f} | {res['others_cpu_s']:.1f} | {reason} |")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("polycut")
    ap.add_argument("meshdir")
    ap.add_argument("outroot")
    ap.add_argument("--json", default=None)
    ap.add_argument("--timeout", type=float, default=900)
    ap.add_argument("--meshes", default=None, help="comma-separated mesh stems (default: all)")
    ap.add_argument("--no-paper-tables", action="store_true")
    a = ap.parse_args()
    meshes = sorted(glob.glob(os.path.join(a.meshdir, "*.off")))
    only = set(a.meshes.split(",")) if a.meshes else None
    if only is not None:
        meshes = [m for m in meshes if os.path.splitext(os.path.basename(m))[0] in only]
    out = []
    P = lambda s="": out.append(s)

    # ---- 1. all meshes, fast; restartable for failures
    P("### 1. All shared meshes, default settings (fast hill climbing, c = 3)")
    P()
    P("init / final = charts/corners/TP. `hc s` and `polycut total s` are polycut's own `timing_s`; "
      "`wall s` and `CPU s` are measured around the process (CPU = user + sys of the child, 2 cores); "
      "`others' CPU s` = busy CPU time of all other processes on the machine during the run (/proc/stat), "
      "0 on a quiet machine. `collapsing` = collapsing triangles (faces that must degenerate in the exact PolyCube) "
      "after the search → after the clean-up (final labeling).")
    P()
    P("| mesh | mode | faces | genus | init | final | valid | monotone | iterations | collapsing | hc s | polycut total s | wall s | CPU s | others' CPU s | stop_reason (failures) |")
    P("|---|---|---:|---:|---|---|---|---|---:|---|---:|---:|---:|---:|---:|---|")
    fast, rest = {}, {}
    for m in meshes:
        r = run(a.polycut, m, a.outroot, [], a.timeout)
        fast[r["mesh"]] = r
        P(row_table1(r, "fast"))
        if not ok(r):
            r2 = run(a.polycut, m, a.outroot, ["--hill-climbing", "restartable"], a.timeout)
            rest[r2["mesh"]] = r2
            P(row_table1(r2, "restartable"))
    P()

    # ---- 2. paper Table 1
    table1 = [t for t in PAPER_TABLE1 if only is None or t[0] in only] if not a.no_paper_tables else []
    table2 = PAPER_TABLE2 if not a.no_paper_tables and (only is None or "bunny" in only) else []
    P("### 2. Paper Table 1 models at the paper's compactness (fast hill climbing)")
    P()
    P("| model | c | paper corners/charts | ours corners/charts | valid | monotone | fidelity angle (deg) | collapsing | hc s | wall s | CPU s | others' CPU s |")
    P("|---|---:|---|---|---|---|---:|---|---:|---:|---:|---:|")
    t1 = []
    for stem, name, c, pco, pch in table1:
        mesh = os.path.join(a.meshdir, stem + ".off")
        extra = [] if c == 3 else ["--compactness", str(c)]
        r = run(a.polycut, mesh, a.outroot, extra, a.timeout)
        t1.append((name, r))
        rep = r.get("report")
        if not rep:
            P(f"| {name} | {c} | {pco}/{pch} | error | | | | | | {r['wall_s']:.2f} | {r['cpu_s']:.2f} | {r['others_cpu_s']:.1f} |")
            continue
        f = rep["labeling"]["final"]
        P(f"| {name} | {c} | {pco}/{pch} | {f['corners']}/{f['charts']} | {yn(f['valid'])} | {yn(f['all_monotone'])} | "
          f"{f['fidelity_mean_angle_deg']:.2f} | {collapsing(rep)} | {rep['timing_s'].get('hill_climbing', 0):.2f} | {r['wall_s']:.2f} | {r['cpu_s']:.2f} | {r['others_cpu_s']:.1f} |")
    P()

    # ---- 3. bunny compactness sweep
    P("### 3. Compactness sweep on bunny (paper Table 2, fast hill climbing)")
    P()
    P("| c | paper corners | ours corners | ours charts | valid | monotone | fidelity angle (deg) | collapsing | hc s | wall s | CPU s | others' CPU s |")
    P("|---:|---:|---:|---:|---|---|---:|---|---:|---:|---:|---:|")
    bunny = os.path.join(a.meshdir, "bunny.off")
    for c, pco in table2:
        extra = [] if c == 3 else ["--compactness", str(c)]
        r = run(a.polycut, bunny, a.outroot, extra, a.timeout)
        rep = r.get("report")
        if not rep:
            P(f"| {c} | {pco} | error | | | | | | | {r['wall_s']:.2f} | {r['cpu_s']:.2f} | {r['others_cpu_s']:.1f} |")
            continue
        f = rep["labeling"]["final"]
        P(f"| {c} | {pco} | {f['corners']} | {f['charts']} | {yn(f['valid'])} | {yn(f['all_monotone'])} | "
          f"{f['fidelity_mean_angle_deg']:.2f} | {collapsing(rep)} | {rep['timing_s'].get('hill_climbing', 0):.2f} | {r['wall_s']:.2f} | {r['cpu_s']:.2f} | {r['others_cpu_s']:.1f} |")
    P()

    # ---- 4. summary
    n = len(fast)
    nfast = sum(ok(r) for r in fast.values())
    nrest_fixed = [k for k, r in rest.items() if ok(r)]
    still = [k for k, r in rest.items() if not ok(r)]
    small = {k: r for k, r in fast.items() if r.get("report") and r["report"]["input"]["faces"] < 60000}
    small_all = list(small.values()) + [r for k, r in rest.items() if k in small]
    mx = max(small_all, key=lambda r: r["wall_s"]) if small_all else None
    mx_fast = max(small.values(), key=lambda r: r["wall_s"]) if small else None
    P("### 4. Summary")
    P()
    P(f"- valid + all-monotone with fast hill climbing: {nfast}/{n} meshes.")
    P(f"- re-run with restartable: {len(rest)} meshes; valid + all-monotone after restartable: {len(nrest_fixed)} "
      f"({', '.join(nrest_fixed) or 'none'}); total valid + all-monotone with fast, else restartable: {nfast + len(nrest_fixed)}/{n}.")
    for k in sorted(rest):
        rf, rr = fast[k], rest[k]
        def why(r):
            rep = r.get("report")
            if not rep:
                return "error: " + r["stderr"]
            f, hc = rep["labeling"]["final"], rep["labeling"]["hill_climbing"]
            return (f"valid={yn(f['valid'])}, monotone={yn(f['all_monotone'])}, invalid charts {f['invalid_charts']}, "
                    f"non-monotone boundaries {f['non_monotone_boundaries']}, stop_reason \"{hc.get('stop_reason', '')}\""
                    f"{' (cap reached)' if hc.get('cap_reached') else ''}")
        P(f"  - {k}: fast: {why(rf)}; restartable: {why(rr)}")
    if mx_fast:
        P(f"- max wall time over the {len(small)} meshes with < 60k faces, fast runs: {mx_fast['wall_s']:.2f} s ({mx_fast['mesh']}, CPU {mx_fast['cpu_s']:.2f} s).")
    if mx and mx is not mx_fast:
        P(f"- max wall time including the restartable re-runs: {mx['wall_s']:.2f} s ({mx['mesh']} {' '.join(mx['args'])}, CPU {mx['cpu_s']:.2f} s).")
    over = [r for r in small_all if r["wall_s"] > 30]
    P(f"- runs on meshes < 60k faces over 30 s wall: {', '.join(r['mesh'] + ' ' + ' '.join(r['args']) for r in over) or 'none'}.")
    b = fast.get("bunny")
    if b and b.get("report"):
        P(f"- bunny (c = 3, fast): hill climbing {b['report']['timing_s'].get('hill_climbing', 0):.2f} s, graph cut "
          f"{b['report']['timing_s'].get('graphcut', 0):.2f} s, polycut total {b['report']['timing_s']['total']:.2f} s, "
          f"wall {b['wall_s']:.2f} s, CPU {b['cpu_s']:.2f} s (target: topological step <= 10 s).")
    allr = list(_cache.values())
    P(f"- CPU time used by other processes during the runs: total {sum(r['others_cpu_s'] for r in allr):.1f} s over "
      f"{len(allr)} runs ({sum(r['wall_s'] for r in allr):.0f} s wall); max {max(r['others_cpu_s'] for r in allr):.1f} s in one run.")
    print("\n".join(out))
    if a.json:
        json.dump(list(_cache.values()), open(a.json, "w"), indent=1)


if __name__ == "__main__":
    main()
