#!/usr/bin/python3
"""elastic_sim scene benchmark (reference §9.4): runs every
scene with the given remesh modes, checks every written VTU frame for
inverted tets (signed volumes recomputed from the file) and prints one row per
run from summary.json / steps.csv.

usage: bench/elastic_scenes.py [ELASTIC_SIM_BINARY] [--quick] [--scenes a,b]
"""
import csv, json, os, subprocess, sys, tempfile

import numpy as np
from vtk.util.numpy_support import vtk_to_numpy
import vtk

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(here)
args = [a for a in sys.argv[1:] if not a.startswith("--")]
binary = args[0] if args else os.path.join(root, "build/release/elastic_sim/elastic-sim")
quick = "--quick" in sys.argv
only = None
for a in sys.argv[1:]:
    if a.startswith("--scenes="):
        only = a.split("=", 1)[1].split(",")

RUNS = [
    ("crush", ["dynamic", "static", "none"]),
    ("bounce", ["dynamic", "static", "none"]),
    ("bounce_hard", ["dynamic", "static"]),
    ("poke", ["dynamic"]),
    ("twist", ["dynamic", "static", "none"]),
]


def inverted_in_frames(out):
    """Largest number of non-positive tets over the written frames."""
    worst, frames = 0, 0
    fdir = os.path.join(out, "frames")
    for name in sorted(os.listdir(fdir)):
        r = vtk.vtkXMLUnstructuredGridReader()
        r.SetFileName(os.path.join(fdir, name))
        r.Update()
        g = r.GetOutput()
        p = vtk_to_numpy(g.GetPoints().GetData())
        c = vtk_to_numpy(g.GetCells().GetConnectivityArray()).reshape(-1, 4)
        a, b, cc, d = p[c[:, 0]], p[c[:, 1]], p[c[:, 2]], p[c[:, 3]]
        vol = np.einsum("ij,ij->i", np.cross(b - a, cc - a), d - a)
        worst = max(worst, int((vol <= 0).sum()))
        frames += 1
    return worst, frames


print("%-12s %-8s %6s %6s %15s %4s %4s %10s %8s %8s %7s %8s" % (
    "scene", "mode", "steps", "tets", "dihedral range", "inv", "vtu", "remeshed%", "dent%", "steps/s", "Newton", "remesh%"))
with tempfile.TemporaryDirectory() as tmp:
    for scene, modes in RUNS:
        if only and scene not in only:
            continue
        for mode in modes:
            out = os.path.join(tmp, scene + "_" + mode)
            cmd = [binary, "run", os.path.join(root, "scenes", scene + ".json"), "-o", out, "--remesh", mode, "--quiet"]
            if quick:
                cmd += ["--steps", "20"]
            subprocess.run(cmd, check=True, cwd=root, stdout=subprocess.DEVNULL)
            s = json.load(open(os.path.join(out, "summary.json")))
            rows = list(csv.DictReader(open(os.path.join(out, "steps.csv"))))[1:]  # step 0 = input mesh
            lo = min(float(r["min_dihedral"]) for r in rows)
            hi = max(float(r["max_dihedral"]) for r in rows)
            inv, frames = inverted_in_frames(out)
            tets = int(rows[-1]["tets"])
            share = 100.0 * s["remesh_seconds"] / max(1e-12, s["remesh_seconds"] + s["sim_seconds"])
            print("%-12s %-8s %6d %6d %7.2f-%7.2f %4d %4d %10.1f %8.2f %8.1f %7.2f %8.1f" % (
                scene, mode, s["steps"], tets, lo, hi, max(inv, s["max_inverted"]), frames,
                100.0 * s["remeshed_volume_cumulative"], 100.0 * s["sphere_deviation_final"], s["steps_per_second"],
                s["mean_newton_iterations"], share), flush=True)
