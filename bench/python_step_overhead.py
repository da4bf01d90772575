#!/usr/bin/python3
"""The Python binding's overhead per DynamicMesher step.

    PYTHONPATH=build/release/python bench/python_step_overhead.py [MESH] [--steps 40] [--degrees 4] [--repeat 3]

Twists MESH (default ../shared/meshes/cube10k.node) about the x axis by
--degrees more every step and times each remesh.DynamicMesher.step call
around it in Python (argument checks, the copy of the positions, the GIL
release, the zero-copy result arrays, the two scipy.sparse.csr_matrix maps)
against the C++ DynamicMesher::step inside it (StepStats::seconds, measured by
the library in the same call). Prints the totals over all steps and the
relative overhead; the figures of docs/performance.md come from it.
"""

import argparse
import pathlib
import statistics
import time

import numpy as np

import remesh

ROOT = pathlib.Path(__file__).resolve().parents[1]


def twisted(points, degrees):
    lo, hi = points[:, 0].min(), points[:, 0].max()
    c = (points.min(axis=0) + points.max(axis=0)) / 2
    a = np.radians(degrees) * (points[:, 0] - lo) / (hi - lo)
    out = points.copy()
    y, z = points[:, 1] - c[1], points[:, 2] - c[2]
    out[:, 1] = c[1] + np.cos(a) * y - np.sin(a) * z
    out[:, 2] = c[2] + np.sin(a) * y + np.cos(a) * z
    return out


def run(mesh, steps, degrees):
    m = remesh.DynamicMesher(mesh.points, mesh.tets)
    rest = m.improve().points
    python, cpp, remeshed = [], [], 0
    for k in range(1, steps + 1):
        pos = twisted(rest, degrees * k)
        t0 = time.perf_counter()
        r = m.step(pos)
        python.append(time.perf_counter() - t0)
        cpp.append(r.stats["seconds"])
        remeshed += r.status != "unchanged"
        rest = r.vertex_map @ rest
    return np.array(python), np.array(cpp), remeshed, len(r.tets)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("mesh", nargs="?", default=ROOT.parent / "shared" / "meshes" / "cube10k.node")
    ap.add_argument("--steps", type=int, default=40)
    ap.add_argument("--degrees", type=float, default=4.0)
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args()
    mesh = remesh.read(a.mesh)
    rows = []
    for i in range(a.repeat):
        py, cpp, remeshed, tets = run(mesh, a.steps, a.degrees)
        over = py - cpp
        rows.append((py.sum(), cpp.sum(), over.sum(), np.median(over)))
        print(f"run {i + 1}: {a.steps} steps ({remeshed} remeshed, {tets} tets at the end): Python step "
              f"{py.sum():.3f} s, C++ step {cpp.sum():.3f} s, overhead {over.sum() * 1e3:.1f} ms = "
              f"{100 * over.sum() / cpp.sum():.2f} % (median {np.median(over) * 1e6:.0f} us/step, "
              f"max {over.max() * 1e6:.0f} us)")
    best = min(rows, key=lambda r: r[0])
    print(f"median over runs: overhead {statistics.median(100 * r[2] / r[1] for r in rows):.2f} %, "
          f"{statistics.median(r[3] for r in rows) * 1e6:.0f} us/step; fastest run {100 * best[2] / best[1]:.2f} %")


if __name__ == "__main__":
    main()
