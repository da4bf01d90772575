#!/usr/bin/env python3
"""The dynamic step at scale: a jittered Kuhn grid of the unit cube
(tools/jittered_grid.py N: 6 N^3 tets) poked by a Gaussian bump at its centre,
in and out, through the Python package; per step the wall time and its split
(StepStats::Times: motion, scan, boundary, repair, output), the bad tets and
the sub-steps. A low, narrow bump makes a few tets bad, a wider one (--width
0.1) hundreds; a steep one (larger --amplitudes) would invert tets at the
targets and takes safe sub-steps.

    PYTHONPATH=build/release/python /usr/bin/python3 bench/dynamic_step_scale.py [--n 55] [--amplitudes 1,2] [--width 0.03] [--threads 0]
"""
import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import remesh

ROOT = Path(__file__).resolve().parents[1]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--n", type=int, default=55, help="grid cells per side (55: about 10^6 tets)")
    ap.add_argument("--amplitudes", default="1,2", help="bump heights in units of its width, comma-separated")
    ap.add_argument("--width", type=float, default=0.03, help="the bump's width (standard deviation; the cube is 1 wide)")
    ap.add_argument("--threads", type=int, default=0)
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        base = os.path.join(tmp, "grid")
        subprocess.run(["/usr/bin/python3", str(ROOT / "tools" / "jittered_grid.py"), str(a.n), base], check=True,
                       capture_output=True)
        mesh = remesh.read(base + ".node")
    t0 = time.perf_counter()
    mesher = remesh.DynamicMesher(mesh.points, mesh.tets, threads=a.threads)
    print("%d tets, %d vertices; mesher built in %.2f s" % (len(mesh.tets), len(mesh.points), time.perf_counter() - t0))
    print()
    print("| step | bump | status | bad tets | sub-steps | step s | motion | scan | boundary | repair | output |")
    print("|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    width, centre = a.width, np.array([0.5, 0.5, 0.5])
    k = 0
    for amp in (float(x) for x in a.amplitudes.split(",")):
        for sign in (1.0, -1.0):  # in, then back
            k += 1
            p = np.array(mesher.points)
            r2 = ((p - centre) ** 2).sum(axis=1)
            p[:, 2] += sign * amp * width * np.exp(-r2 / (2 * width * width))
            r = mesher.step(p)
            s = r.stats
            t = s["times"]
            print("| %d | %s%g | %s | %d | %d | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f |" % (
                k, "+" if sign > 0 else "−", amp, r.status.name, s["bad_tets_before"], s["substeps"], s["seconds"],
                t["motion"], t["scan"], t["boundary"], t["repair"], t["output"]))
            sys.stdout.flush()


if __name__ == "__main__":
    main()
