#!/usr/bin/env python3
"""Runs `polycut --stage polycube` end to end on shared meshes and compares the exact PolyCubes with
a saved summary, so that a change that makes a clean mesh unclean (or adds inverted elements) is
seen before it is committed.

usage: bench/polycube_regression.py POLYCUT OUTROOT [--meshes a,b,...] [--jobs N]
                                    [--mesh-dir DIR] [--baseline FILE] [--save FILE]
                                    [--time-limit S] [-- EXTRA POLYCUT ARGS]

  POLYCUT       the polycut binary (a Release build)
  OUTROOT       each mesh's outputs go to OUTROOT/<mesh>, its stderr to OUTROOT/<mesh>.log
  --meshes      mesh names without .off (default: DEFAULT_MESHES below)
  --jobs        runs at a time (default 2; each run is single-threaded)
  --mesh-dir    default: ../shared/data/meshes next to the repository
  --baseline    a summary saved by --save: each mesh is compared with it
  --save        write this run's summary (JSON) to FILE
  --time-limit  --untangling-time-limit of each run (default 100000 s: the untangling's work limit
                alone decides, so that results do not depend on the load of the machine)

Prints one Markdown row per mesh (inverted tetrahedra / triangles, the kept labeling, time) and,
with --baseline, a verdict per mesh. Exits with status 1 when a mesh that is clean in the baseline
is not clean, when a mesh has more inverted elements than in the baseline, or when a run fails.
"""
import concurrent.futures, json, os, subprocess, sys, time

from bench_args import split_extra_args

# the five meshes that are not clean (issue 6), then clean meshes of every kind that run in
# minutes: a CAD part, a genus-1 and a genus-2 shape, a statue and a stress case
DEFAULT_MESHES = ["in_volume_twist_remeshed", "lion_recon", "elephant", "greek_sculpture", "couplingdown",
                  "cube_meshed", "torus", "fandisk", "gearwheel", "eight", "kitten", "cuboid_torus_with_step_remeshed"]


def run_one(polycut, mesh_dir, outroot, name, time_limit, extra):
    out = os.path.join(outroot, name)
    cmd = [polycut, os.path.join(mesh_dir, name + ".off"), "-o", out, "--stage", "polycube", "-q",
           "--untangling-time-limit", str(time_limit)] + extra
    report = os.path.join(out, "report.json")
    if os.path.exists(report):
        os.remove(report)  # a failed run must not read the report of an earlier one
    t = time.time()
    with open(out + ".log", "w") as log:
        rc = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT).returncode
    wall = time.time() - t
    row = {"mesh": name, "returncode": rc, "wall_s": round(wall, 1)}
    if rc != 0:
        row["error"] = f"exit status {rc}, see {out}.log"
        return row
    try:
        rep = json.load(open(report))
    except (OSError, ValueError):
        row["error"] = f"no report.json (exit status {rc}, see {out}.log)"
        return row
    p = rep.get("polycube", {})
    row.update({
        "faces": rep.get("input", {}).get("faces"),
        "tetrahedra": p.get("tetrahedra"),
        "flipped_tetrahedra": p.get("flipped_tetrahedra"),
        "flipped_triangles": p.get("flipped_triangles"),
        "invalid_chart_polygons": p.get("invalid_chart_polygons"),
        "charts_with_handles": p.get("charts_with_handles"),
        "surface_self_intersects": p.get("surface_self_intersects"),
        "kept": p.get("labeling"),
        "compactness": p.get("compactness"),
        "tetgen_switches": p.get("tetgen_switches"),
        "candidates": len(p.get("candidates", [])),
    })
    if row["flipped_tetrahedra"] is None or row["flipped_triangles"] is None:
        row["error"] = "report.json has no polycube counts"
    return row


def inverted(row):
    return row["flipped_tetrahedra"] + row["flipped_triangles"]


def clean(row):
    return "error" not in row and inverted(row) == 0


def verdict(row, base):
    """(text, is_regression) of `row` against the baseline row `base` (None when absent)

    >>> run = lambda t, f: {"mesh": "m", "flipped_tetrahedra": t, "flipped_triangles": f}
    >>> verdict(run(0, 0), run(0, 0))
    ('same', False)
    >>> verdict(run(1, 0), run(0, 0))
    ('REGRESSION: clean in the baseline', True)
    >>> verdict(run(3, 4), run(2, 4))
    ('WORSE: 6 -> 7 inverted elements', True)
    >>> verdict(run(0, 2), run(2, 4))
    ('better: 6 -> 2', False)
    >>> verdict(run(0, 0), None)
    ('new', False)
    >>> verdict({"mesh": "m", "error": "exit status 2"}, run(0, 0))
    ('FAILED: exit status 2', True)
    """
    if "error" in row:
        return "FAILED: " + row["error"], True
    if base is None or "error" in base:
        return "new", False
    if clean(base) and not clean(row):
        return "REGRESSION: clean in the baseline", True
    if inverted(row) > inverted(base):
        return f"WORSE: {inverted(base)} -> {inverted(row)} inverted elements", True
    if inverted(row) < inverted(base):
        return f"better: {inverted(base)} -> {inverted(row)}", False
    return "same", False


def main():
    args, extra = split_extra_args(sys.argv[1:])
    opts = {"--meshes": None, "--jobs": "2", "--mesh-dir": None, "--baseline": None, "--save": None,
            "--time-limit": "100000"}
    positional = []
    while args:
        a = args.pop(0)
        if a in opts:
            if not args:
                sys.exit(f"{a} expects a value")
            opts[a] = args.pop(0)
        elif a.startswith("-"):
            sys.exit(f"unknown option {a}\n{__doc__}")
        else:
            positional.append(a)
    if len(positional) != 2:
        sys.exit(__doc__)
    polycut, outroot = os.path.abspath(positional[0]), positional[1]
    repo = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    mesh_dir = opts["--mesh-dir"] or os.path.join(os.path.dirname(repo), "shared", "data", "meshes")
    meshes = opts["--meshes"].split(",") if opts["--meshes"] else DEFAULT_MESHES
    missing = [m for m in meshes if not os.path.isfile(os.path.join(mesh_dir, m + ".off"))]
    if missing:
        sys.exit(f"not found in {mesh_dir}: {', '.join(missing)}")
    if not os.access(polycut, os.X_OK):
        sys.exit(f"{polycut} is not an executable")
    baseline = {}
    if opts["--baseline"]:
        baseline = {r["mesh"]: r for r in json.load(open(opts["--baseline"]))["runs"]}
    os.makedirs(outroot, exist_ok=True)

    start = time.strftime("%Y-%m-%d %H:%M:%S UTC", time.gmtime())
    print(f"# {start}: {polycut} on {len(meshes)} meshes, {opts['--jobs']} at a time, "
          f"--untangling-time-limit {opts['--time-limit']} {' '.join(extra)}", flush=True)
    print("| mesh | faces | tetrahedra | inverted tets / triangles | invalid faces | handles | kept | candidates | time s |"
          + (" against the baseline |" if baseline else ""))
    print("|---|---:|---:|---|---:|---:|---|---:|---:|" + ("---|" if baseline else ""), flush=True)
    rows, regressions = {}, 0
    with concurrent.futures.ThreadPoolExecutor(max_workers=int(opts["--jobs"])) as pool:
        futures = {pool.submit(run_one, polycut, mesh_dir, outroot, m, opts["--time-limit"], extra): m for m in meshes}
        for f in concurrent.futures.as_completed(futures):
            row = f.result()
            rows[row["mesh"]] = row
            text, bad = verdict(row, baseline.get(row["mesh"]))
            regressions += bad
            if "error" in row:
                cells = f"| {row['mesh']} | | | {row['error']} | | | | | {row['wall_s']} |"
            else:
                counts = f"**{row['flipped_tetrahedra']} / {row['flipped_triangles']}**" if clean(row) else \
                         f"{row['flipped_tetrahedra']} / {row['flipped_triangles']}"
                cells = (f"| {row['mesh']} | {row['faces']} | {row['tetrahedra']} | {counts} | {row['invalid_chart_polygons']} | "
                         f"{row['charts_with_handles']} | {row['kept']} (c = {row['compactness']}, {row['tetgen_switches']}) | "
                         f"{row['candidates']} | {row['wall_s']} |")
            print(cells + (f" {text} |" if baseline else ""), flush=True)
    ordered = [rows[m] for m in meshes]
    n_clean = sum(clean(r) for r in ordered)
    print(f"\nclean: {n_clean} / {len(ordered)}; regressions against the baseline: {regressions}")
    if opts["--save"]:
        with open(opts["--save"], "w") as out:
            json.dump({"started": start, "polycut": polycut, "time_limit": opts["--time-limit"], "extra": extra,
                       "runs": ordered}, out, indent=1)
            out.write("\n")
    return 1 if regressions else 0


if __name__ == "__main__":
    sys.exit(main())
