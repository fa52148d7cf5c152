#!/usr/bin/env python3
"""Runs `polycut` on meshes and prints a Markdown table of the labeling results.

usage: bench/labeling_table.py POLYCUT OUTROOT MESH... [-- EXTRA POLYCUT ARGS]
"""
import json, os, subprocess, sys, time

from bench_args import split_extra_args

def main():
    args, extra = split_extra_args(sys.argv[1:])
    polycut, outroot, meshes = args[0], args[1], args[2:]
    print("| mesh | faces | init charts/corners/TP | final charts | final corners | final TP | valid | monotone | iterations | hill climbing s | total s |")
    print("|---|---:|---|---:|---:|---:|---|---|---:|---:|---:|")
    for m in meshes:
        name = os.path.splitext(os.path.basename(m))[0]
        out = os.path.join(outroot, name)
        t = time.time()
        r = subprocess.run([polycut, m, "-o", out, "-q"] + extra, capture_output=True, text=True)
        wall = time.time() - t
        if r.returncode != 0:
            print(f"| {name} | | error: {r.stderr.strip()} | | | | | | | | {wall:.1f} |")
            continue
        rep = json.load(open(os.path.join(out, "report.json")))
        lab = rep["labeling"]
        i, f = lab["initial"], lab["final"]
        hc = lab.get("hill_climbing", {})
        ts = rep["timing_s"]
        print(f"| {name} | {rep['input']['faces']} | {i['charts']}/{i['corners']}/{i['turning_points']} | {f['charts']} | {f['corners']} | {f['turning_points']} | {'yes' if f['valid'] else 'NO'} | {'yes' if f['all_monotone'] else 'NO'} | {hc.get('iterations', '')} | {ts.get('hill_climbing', 0):.2f} | {ts['total']:.2f} |", flush=True)

if __name__ == "__main__":
    main()
