#!/usr/bin/python3
"""Dynamic-improvement benchmark: runs `remesh deform` and
prints one row per run from the written steps.csv.

usage: bench/dynamic_deform.py [REMESH_BINARY] [--quick]
"""
import csv, os, subprocess, sys, tempfile, time

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(here)
remesh = sys.argv[1] if len(sys.argv) > 1 and not sys.argv[1].startswith("-") else os.path.join(root, "build/release/tools/remesh")
shared = os.path.join(root, "..", "shared", "meshes")
data = os.path.join(root, "tests", "data")

def mesh(name):
    for d in (shared, data):
        if os.path.exists(os.path.join(d, name + ".node")):
            return os.path.join(d, name + ".node")
    return None

RUNS = [
    ("twist bar_delaunay 360 deg, 90 steps + return", "bar_delaunay", ["--motion", "twist", "--steps", "90", "--return"], ["dynamic", "static", "none"], (10, 170)),
    ("stretch x5 / compress x1/5 cube1k", "cube1k", ["--motion", "stretch", "--steps", "90", "--return", "--min-angle", "15", "--max-angle", "165"], ["dynamic"], (15, 165)),
    ("bow cube10k (few bad tets)", "cube10k", ["--motion", "bow", "--bow-amplitude", "0.1", "--steps", "40"], ["dynamic"], (10, 170)),
]

print("%-48s %-8s %7s %9s %9s %8s %11s %11s %9s" % ("run", "schedule", "steps", "min_dih", "max_dih", "inverted", "remeshed%", "topo%", "steps/s"))
with tempfile.TemporaryDirectory() as tmp:
    for title, name, args, schedules, bounds in RUNS:
        m = mesh(name)
        if m is None:
            print("%-48s skipped (mesh %s not found)" % (title, name))
            continue
        for s in schedules:
            out = os.path.join(tmp, name + s)
            t0 = time.time()
            subprocess.run([remesh, "deform", m, "-o", out, "--schedule", s, "--no-vtu", "--quiet"] + args, check=True)
            rows = list(csv.DictReader(open(os.path.join(out, "steps.csv"))))
            secs = sum(float(r["seconds"]) for r in rows)
            print("%-48s %-8s %7d %9.2f %9.2f %8d %11.2f %11s %9.1f" % (
                title, s, len(rows), min(float(r["min_dihedral"]) for r in rows), max(float(r["max_dihedral"]) for r in rows),
                max(int(r["inverted"]) for r in rows), 100 * float(rows[-1]["remeshed_volume_cumulative"]), "-",
                len(rows) / secs if secs > 0 else float("inf")))
            sys.stdout.flush()
