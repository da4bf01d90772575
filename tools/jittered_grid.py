#!/usr/bin/python3
"""Writes a jittered Kuhn grid of the unit cube as TetGen .node/.ele: N^3 cubes
of 6 tets each (6 N^3 tets), interior vertices moved by a seeded uniform
jitter of up to J grid spacings per coordinate (default 0.2: every tet stays
positively oriented; checked, and the script fails otherwise). A
reproducible mesh of any size for tests and benchmarks.

usage: tools/jittered_grid.py N OUT_BASE [--jitter J] [--seed S]
"""
import argparse, sys
import numpy as np

ap = argparse.ArgumentParser()
ap.add_argument("n", type=int)
ap.add_argument("out")
ap.add_argument("--jitter", type=float, default=0.2)
ap.add_argument("--seed", type=int, default=1)
a = ap.parse_args()
n, h = a.n, 1.0 / a.n
ijk = np.stack(np.meshgrid(*[np.arange(n + 1)] * 3, indexing="ij"), -1).reshape(-1, 3)
points = ijk * h
interior = np.all((ijk > 0) & (ijk < n), axis=1)
rng = np.random.default_rng(a.seed)
points[interior] += rng.uniform(-a.jitter, a.jitter, (interior.sum(), 3)) * h
vid = lambda i, j, k: (i * (n + 1) + j) * (n + 1) + k
c = np.stack(np.meshgrid(*[np.arange(n)] * 3, indexing="ij"), -1).reshape(-1, 3)
corner = lambda d: vid(c[:, 0] + d[0], c[:, 1] + d[1], c[:, 2] + d[2])
# The six Kuhn tets of a cube share its main diagonal (0,0,0)-(1,1,1); each
# follows one order of the axes.
tets = []
for order in [(0, 1, 2), (0, 2, 1), (1, 0, 2), (1, 2, 0), (2, 0, 1), (2, 1, 0)]:
    path = [np.zeros(3, int)]
    for axis in order:
        step = path[-1].copy(); step[axis] = 1; path.append(step)
    tets.append(np.stack([corner(p) for p in path], 1))
tets = np.concatenate(tets)
p = points[tets]
vol = np.einsum("ij,ij->i", np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), p[:, 3] - p[:, 0])
tets[vol < 0] = tets[vol < 0][:, [0, 2, 1, 3]]
vol = np.abs(vol)
if vol.min() <= 1e-6 * h ** 3:
    sys.exit("jittered_grid.py: jitter %g makes a degenerate tet; use a smaller one" % a.jitter)
with open(a.out + ".node", "w") as f:
    f.write("%d 3 0 0\n" % len(points))
    np.savetxt(f, np.column_stack([np.arange(len(points)), points]), fmt="%d %.17g %.17g %.17g")
with open(a.out + ".ele", "w") as f:
    f.write("%d 4 0\n" % len(tets))
    np.savetxt(f, np.column_stack([np.arange(len(tets)), tets]), fmt="%d")
print("%s: %d vertices, %d tets" % (a.out, len(points), len(tets)))
