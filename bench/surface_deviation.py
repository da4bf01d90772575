#!/usr/bin/env python3
"""Independent check of the hausdorff boundary mode: the two-sided distance
between the boundary surfaces of two tet meshes, by dense sampling, and the
change of the domain's volume. It shares no code with the library (NumPy,
SciPy's KD-tree, its own point-triangle distance).

    /usr/bin/python3 bench/surface_deviation.py INPUT.node OUTPUT.node [--level 8] [--json]

Each face of one surface is sampled on a barycentric grid of `level`
subdivisions (corners, edge points, interior points), plus extra levels on
faces longer than the median, so samples lie at most ~1/level of an edge
apart. Each sample's distance to the other surface is the exact distance to
the nearest triangle of the other surface: every triangle owning a sample
of the other surface within (the best distance so far + the sample spacing)
is tested, so the distances are exact at the samples. Distances are reported absolute and as a fraction of the input's
bounding-box diagonal.
"""
import argparse
import json
import sys

import numpy as np
from scipy.spatial import cKDTree


def read_tetgen(path):
    base = path[:-5] if path.endswith(".node") else path
    with open(base + ".node") as f:
        rows = [l.split("#")[0].split() for l in f]
    rows = [r for r in rows if r]
    n = int(rows[0][0])
    pts = {}
    for r in rows[1:1 + n]:
        pts[int(r[0])] = [float(r[1]), float(r[2]), float(r[3])]
    ids = sorted(pts)
    index = {v: i for i, v in enumerate(ids)}
    points = np.array([pts[v] for v in ids])
    with open(base + ".ele") as f:
        rows = [l.split("#")[0].split() for l in f]
    rows = [r for r in rows if r]
    m = int(rows[0][0])
    tets = np.array([[index[int(x)] for x in r[1:5]] for r in rows[1:1 + m]])
    return points, tets


def boundary(points, tets):
    faces = np.concatenate([tets[:, [1, 2, 3]], tets[:, [0, 3, 2]], tets[:, [0, 1, 3]], tets[:, [0, 2, 1]]])
    key = np.sort(faces, axis=1)
    _, inverse, counts = np.unique(key, axis=0, return_inverse=True, return_counts=True)
    return faces[counts[inverse.ravel()] == 1]


def volume(points, tets):
    a, b, c, d = (points[tets[:, k]] for k in range(4))
    return float(np.sum(np.einsum("ij,ij->i", np.cross(b - a, c - a), d - a)) / 6.0)


def samples(tri, level):
    """Barycentric grid points of every triangle (tri: (n, 3, 3)), with the owning face."""
    out, owner = [], []
    lengths = np.linalg.norm(tri[:, [1, 2, 0]] - tri, axis=2).max(axis=1)
    median = np.median(lengths)
    for lv in sorted(set([level, 2 * level, 4 * level])):
        pick = np.ones(len(tri), bool) if lv == level else lengths > median * lv / (2 * level)
        if not pick.any():
            continue
        w = np.array([(i, j, lv - i - j) for i in range(lv + 1) for j in range(lv + 1 - i)], float) / lv
        sub = tri[pick]
        out.append(np.einsum("sk,nkd->nsd", w, sub).reshape(-1, 3))
        owner.append(np.repeat(np.nonzero(pick)[0], len(w)))
    return np.concatenate(out), np.concatenate(owner)


def point_triangle_distance(p, a, b, c):
    """Vectorized exact distance from points p to triangles (a, b, c) (all (n, 3))."""
    ab, ac, ap = b - a, c - a, p - a
    d1, d2 = np.einsum("ij,ij->i", ab, ap), np.einsum("ij,ij->i", ac, ap)
    bp = p - b
    d3, d4 = np.einsum("ij,ij->i", ab, bp), np.einsum("ij,ij->i", ac, bp)
    cp = p - c
    d5, d6 = np.einsum("ij,ij->i", ab, cp), np.einsum("ij,ij->i", ac, cp)
    va, vb, vc = d3 * d6 - d5 * d4, d5 * d2 - d1 * d6, d1 * d4 - d3 * d2
    denom = va + vb + vc
    with np.errstate(divide="ignore", invalid="ignore"):
        v = vb / denom
        w = vc / denom
        q = a + v[:, None] * ab + w[:, None] * ac
        # Regions outside the face: the nearest point of each edge.
        def seg(u, e):
            t = np.clip(np.einsum("ij,ij->i", p - u, e) / np.einsum("ij,ij->i", e, e), 0, 1)
            return u + t[:, None] * e
        best = np.full(len(p), np.inf)
        inside = (va >= 0) & (vb >= 0) & (vc >= 0) & (denom > 0)
        best[inside] = np.linalg.norm(p[inside] - q[inside], axis=1)
        for u, e in ((a, ab), (a, ac), (b, c - b)):
            best = np.minimum(best, np.linalg.norm(p - seg(u, e), axis=1))
    return best


def one_sided(from_tri, to_tri, level, k=16):
    pts, _ = samples(from_tri, level)
    to_pts, to_owner, spacing = samples_with_spacing(to_tri, level)
    tree = cKDTree(to_pts)
    _, idx = tree.query(pts, k=k)
    best = np.full(len(pts), np.inf)
    for j in range(k):
        t = to_tri[to_owner[idx[:, j]]]
        best = np.minimum(best, point_triangle_distance(pts, t[:, 0], t[:, 1], t[:, 2]))
    # The nearest triangle has a sample within best + its spacing: every
    # triangle owning a sample that close is a candidate (exhaustive, so the
    # distance is exact up to rounding, not a sampling estimate).
    for chunk in np.array_split(np.arange(len(pts)), max(1, len(pts) // 20000)):
        near = tree.query_ball_point(pts[chunk], best[chunk] + spacing)
        rows = np.repeat(chunk, [len(n) for n in near])
        cols = to_owner[np.concatenate([np.asarray(n, dtype=np.int64) for n in near])] if len(rows) else np.zeros(0, int)
        pairs = np.unique(np.stack([rows, cols], axis=1), axis=0)
        t = to_tri[pairs[:, 1]]
        d = point_triangle_distance(pts[pairs[:, 0]], t[:, 0], t[:, 1], t[:, 2])
        np.minimum.at(best, pairs[:, 0], d)
    return float(best.max()) if len(best) else 0.0


def samples_with_spacing(tri, level):
    """samples() plus the largest distance from a point of a face to its nearest sample."""
    pts, owner = samples(tri, level)
    lengths = np.linalg.norm(tri[:, [1, 2, 0]] - tri, axis=2).max(axis=1)
    median = np.median(lengths)
    # A face of longest edge L sampled at level lv: every point lies within L / lv of a grid point.
    lv = np.where(lengths > median * 2, 4 * level, np.where(lengths > median, 2 * level, level))
    return pts, owner, float((lengths / lv).max())


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("input")
    ap.add_argument("output")
    ap.add_argument("--level", type=int, default=8)
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    p0, t0 = read_tetgen(a.input)
    p1, t1 = read_tetgen(a.output)
    s0, s1 = p0[boundary(p0, t0)], p1[boundary(p1, t1)]
    diag = float(np.linalg.norm(s0.reshape(-1, 3).max(0) - s0.reshape(-1, 3).min(0)))
    out_in = one_sided(s1, s0, a.level)
    in_out = one_sided(s0, s1, a.level)
    v0, v1 = volume(p0, t0), volume(p1, t1)
    r = {"diagonal": diag, "output_to_input": out_in, "input_to_output": in_out,
         "hausdorff": max(out_in, in_out), "hausdorff_relative": max(out_in, in_out) / diag,
         "volume_before": v0, "volume_after": v1, "volume_change": (v1 - v0) / v0}
    if a.json:
        print(json.dumps(r))
    else:
        print(f"two-sided {r['hausdorff']:.4g} ({r['hausdorff_relative']:.3g} of the diagonal; "
              f"output->input {out_in:.4g}, input->output {in_out:.4g}), volume change {100 * r['volume_change']:.4f} %")
    return 0


if __name__ == "__main__":
    sys.exit(main())
