#!/usr/bin/env python3
"""The speed target of the exact PolyCube (issue 6): tetrahedral mesh + approximate deformation +
exact PolyCube of a 50k-face mesh in at most 20 s on the project's 2-core machine.

usage: bench/polycube_timing.py POLYCUT OUTDIR [--mesh NAME] [--mesh-dir DIR] [--runs N]
                                [--target S] [-- EXTRA POLYCUT ARGS]

  POLYCUT     the polycut binary (a Release build)
  OUTDIR      each run writes its outputs to OUTDIR/run<i> and its stderr to OUTDIR/run<i>.log
  --mesh      a mesh name without .off (default fertility_52k, 52456 faces)
  --mesh-dir  default: ../shared/data/meshes next to the repository
  --runs      runs, one after the other (default 3)
  --target    seconds (default 20)

Runs `polycut MESH -o OUTDIR/run<i> --stage polycube -q` and reads report.json `timing_s`: the
measured time is tet_mesh + approximate_deformation + deformation (the stages of the target; the
labeling and the boundary optimization are not in it). Prints one Markdown row per run, with the
TetGen time alone as a measure of how fast the host is that day, and the inverted elements left.
Exits with status 1 when the median measured time is over the target, when a PolyCube keeps
inverted elements, or when a run fails. Run it on a quiet machine: the times are wall-clock times.
"""
import json, os, statistics, subprocess, sys, time

from bench_args import split_extra_args

STAGES = ("tet_mesh", "approximate_deformation", "deformation")


def measured_time(timing):
    """the time of the target's stages in a report's `timing_s`

    >>> measured_time({"tet_mesh": 1.0, "approximate_deformation": 0.5, "deformation": 10.0, "total": 20.0})
    11.5
    >>> measured_time({"tet_mesh": 1.0})
    Traceback (most recent call last):
    ...
    KeyError: 'approximate_deformation'
    """
    return sum(timing[s] for s in STAGES)


def verdict(times, inverted, target):
    """(exit status, message) of the runs' measured times and inverted element counts

    >>> verdict([12.0, 30.0, 14.0], [0, 0, 0], 20.0)
    (0, 'median 14.0 s, target 20.0 s: met')
    >>> verdict([21.0, 25.0], [0, 0], 20.0)
    (1, 'median 23.0 s, target 20.0 s: NOT met')
    >>> verdict([5.0], [2], 20.0)
    (1, 'median 5.0 s, target 20.0 s: met, but a PolyCube keeps inverted elements')
    """
    median = statistics.median(times)
    message = f"median {median:.1f} s, target {target:.1f} s: " + ("met" if median <= target else "NOT met")
    if any(n > 0 for n in inverted):
        message += ", but a PolyCube keeps inverted elements"
    return (0 if median <= target and not any(n > 0 for n in inverted) else 1), message


def main(argv):
    own, extra = split_extra_args(argv)
    if len(own) < 2 or own[0] in ("-h", "--help"):
        print(__doc__)
        return 0 if own and own[0] in ("-h", "--help") else 2
    polycut, outdir = own[0], own[1]
    options = {"--mesh": "fertility_52k", "--runs": "3", "--target": "20",
               "--mesh-dir": os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "shared", "data",
                                          "meshes")}
    rest = own[2:]
    while rest:
        if rest[0] not in options or len(rest) < 2:
            print(f"polycube_timing.py: unknown option or missing value: {rest[0]}", file=sys.stderr)
            return 2
        options[rest[0]] = rest[1]
        rest = rest[2:]
    mesh = os.path.join(options["--mesh-dir"], options["--mesh"] + ".off")
    if not os.path.exists(mesh):
        print(f"polycube_timing.py: no mesh {mesh}", file=sys.stderr)
        return 2
    runs, target = int(options["--runs"]), float(options["--target"])
    os.makedirs(outdir, exist_ok=True)
    print(f"{options['--mesh']}: `polycut {os.path.basename(mesh)} --stage polycube -q {' '.join(extra)}`, "
          f"{runs} runs, {os.cpu_count()} cores, load average {os.getloadavg()[0]:.2f} at the start\n")
    print("| run | faces | tetrahedra | tet_mesh (TetGen) | approximate deformation | exact PolyCube | **measured** "
          "| end to end | inverted tets / triangles |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---|")
    times, inverted = [], []
    for i in range(runs):
        out = os.path.join(outdir, f"run{i}")
        report = os.path.join(out, "report.json")
        if os.path.exists(report):
            os.remove(report)  # a failed run must not read the report of an earlier one
        t = time.time()
        with open(out + ".log", "w") as log:
            rc = subprocess.run([polycut, mesh, "-o", out, "--stage", "polycube", "-q"] + extra, stdout=log,
                                stderr=subprocess.STDOUT).returncode
        wall = time.time() - t
        if rc != 0 or not os.path.exists(report):
            print(f"polycube_timing.py: run {i} failed (exit status {rc}), see {out}.log", file=sys.stderr)
            return 1
        rep = json.load(open(report))
        timing, p = rep["timing_s"], rep.get("polycube", {})
        if "flipped_tetrahedra" not in p or any(s not in timing for s in STAGES):
            print(f"polycube_timing.py: run {i}: report.json has no polycube counts or stage times", file=sys.stderr)
            return 1
        times.append(measured_time(timing))
        inverted.append(p["flipped_tetrahedra"] + p["flipped_triangles"])
        print(f"| {i} | {rep.get('input', {}).get('faces')} | {p.get('tetrahedra')} | {timing['tet_mesh']:.2f} s "
              f"| {timing['approximate_deformation']:.2f} s | {timing['deformation']:.2f} s | **{times[-1]:.1f} s** "
              f"| {wall:.1f} s | {p['flipped_tetrahedra']} / {p['flipped_triangles']} |", flush=True)
    status, message = verdict(times, inverted, target)
    print("\n" + message)
    return status


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
