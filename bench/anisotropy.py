#!/usr/bin/env python3
"""Anisotropy benchmark (reference ch. 7).

Runs `remesh improve --tensor ...` and prints one row per run: tets, the
isotropic-space dihedral range before/after, and the physical shape of the
output tets: the mean extents (bounding-box sizes) of the tets along x, y, z
and the ratio mean x-extent / mean of the y- and z-extents.

Target (stretch): cube10k with E = diag(3,1,1) (`--tensor stretch:x:3`):
isotropic-space angles >= 25 / <= 140 deg, and x-extent about 1/3 of the
y/z-extent (we accept 0.25-0.42).

Usage: bench/anisotropy.py [--remesh build/rel/tools/remesh]
                           [--meshes ../shared/meshes] [--only stretch scale sink swirl sine]
Figures: docs/performance.md, section "Anisotropy".
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def read_tetgen(base):
    """Points and tets of base.node / base.ele (TetGen text)."""
    def lines(path):
        with open(path) as f:
            for ln in f:
                ln = ln.split("#", 1)[0].split()
                if ln:
                    yield ln
    it = lines(base + ".node")
    n = int(next(it)[0])
    pts = {}
    for _ in range(n):
        r = next(it)
        pts[int(r[0])] = tuple(float(x) for x in r[1:4])
    it = lines(base + ".ele")
    m = int(next(it)[0])
    tets = [tuple(int(x) for x in next(it)[1:5]) for _ in range(m)]
    return pts, tets


def extents(base):
    pts, tets = read_tetgen(base)
    s = [0.0, 0.0, 0.0]
    for t in tets:
        for k in range(3):
            c = [pts[v][k] for v in t]
            s[k] += max(c) - min(c)
    n = max(1, len(tets))
    e = [x / n for x in s]
    return e, e[0] / (0.5 * (e[1] + e[2]))


def run(remesh, mesh, args, tmp, name):
    out = os.path.join(tmp, name)
    stats = out + ".json"
    t0 = time.time()
    subprocess.run([remesh, "improve", mesh, "-o", out + ".node", "--stats", stats, "-q"] + args, check=True)
    s = json.load(open(stats))
    s["wall"] = time.time() - t0
    s["extents"], s["xratio"] = extents(out)
    return s


def row(name, s, checks):
    b, a = s["before"], s["after"]
    e = s["extents"]
    ok = all(c for _, c in checks)
    print("| %s | %d | %d | %.2f / %.2f | %.2f / %.2f | %.4f %.4f %.4f | %.3f | %.0f | %s |" % (
        name, b["tets"], a["tets"], b["min_dihedral"], b["max_dihedral"], a["min_dihedral"], a["max_dihedral"],
        e[0], e[1], e[2], s["xratio"], s["wall"],
        ("PASS" if ok else "FAIL: " + ", ".join(n for n, c in checks if not c)) if checks else "-"))
    return ok


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--remesh", default=os.path.join(ROOT, "build", "rel", "tools", "remesh"))
    ap.add_argument("--meshes", default=os.path.join(ROOT, "..", "shared", "meshes"))
    ap.add_argument("--only", nargs="*", default=None, help="stretch scale sink swirl sine")
    ap.add_argument("--mesh", default="cube10k", help="corpus mesh of the rows (the target is on cube10k)")
    a = ap.parse_args()
    want = lambda n: a.only is None or n in a.only
    mesh = lambda n: os.path.join(a.meshes, n + ".node")
    all_ok = True
    print("| run | tets in | tets out | in min/max (iso) | out min/max (iso) | mean extent x y z | x / yz | s | target |")
    print("|---|---|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        e0, r0 = extents(os.path.join(a.meshes, a.mesh))
        print("| %s input (physical) | | | | | %.4f %.4f %.4f | %.3f | | |" % (a.mesh, e0[0], e0[1], e0[2], r0))
        if want("stretch"):
            s = run(a.remesh, mesh(a.mesh), ["--tensor", "stretch:x:3"], tmp, "stretch")
            all_ok &= row(a.mesh + " --tensor stretch:x:3", s, [
                ("min >= 25", s["after"]["min_dihedral"] >= 25),
                ("max <= 140", s["after"]["max_dihedral"] <= 140),
                ("x/yz about 1/3", 0.25 <= s["xratio"] <= 0.42)])
        for name, spec in [("scale", "scale-center:0.5,0.5,0.5"), ("sink", "sink:0.5,0.5,0.5"),
                           ("swirl", "swirl:0.5,0.5,0.5"), ("sine", "sine:along:3:0.15:1")]:
            if a.only is not None and name in a.only:
                s = run(a.remesh, mesh(a.mesh), ["--tensor", spec], tmp, name)
                row(a.mesh + " --tensor " + spec, s, [])
    return 0 if all_ok else 1


if __name__ == "__main__":
    sys.exit(main())
