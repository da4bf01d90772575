#!/usr/bin/env python3
"""Size-control benchmark (reference ch. 6).

Runs `remesh improve` and prints one row per target:
  coarsen cube10k to 2x its median edge length: tets 10-17% of the input,
      >= 98% of the edges in [s*l, l*l], min dihedral >= 25 deg;
  refine cube1k to 1/2 median: 6x-9x the tets, same edge and angle conditions;
  --keep-sizes on rand2: median edge within +-10% of the input, min/max
      dihedral within 2 deg of the unconstrained run.

Usage: bench/size_control.py [--remesh build/release/tools/remesh]
                             [--meshes ../shared/meshes] [--only NAME ...]
Figures: docs/performance.md, section "Size control".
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


def run(remesh, mesh, args, tmp, name):
    out = os.path.join(tmp, name + ".vtu")
    stats = os.path.join(tmp, name + ".json")
    t0 = time.time()
    subprocess.run([remesh, "improve", mesh, "-o", out, "--stats", stats, "-q"] + args, check=True)
    s = json.load(open(stats))
    s["wall"] = time.time() - t0
    return s


def row(name, s, checks):
    z = s.get("size", {})
    b, a = s["before"], s["after"]
    e0, e1 = (z.get("before", {}), z.get("after", {})) if z else ({}, {})
    ok = all(c for _, c in checks)
    print("| %s | %d | %d | %.3f | %s | %s | %.2f / %.2f | %.2f / %.2f | %.0f | %s |" % (
        name, b["tets"], a["tets"], a["tets"] / b["tets"],
        ("%.4f -> %.4f" % (e0["median_length"], e1["median_length"])) if e1 else "-",
        ("%.1f%%" % (100 * e1["fraction_in_range"])) if e1 else "-",
        b["min_dihedral"], b["max_dihedral"], a["min_dihedral"], a["max_dihedral"], s["wall"],
        ("PASS" if ok else "FAIL: " + ", ".join(n for n, c in checks if not c))))
    return ok


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--remesh", default=os.path.join(ROOT, "build", "release", "tools", "remesh"))
    ap.add_argument("--meshes", default=os.path.join(ROOT, "..", "shared", "meshes"))
    ap.add_argument("--only", nargs="*", default=None, help="coarsen refine keep")
    a = ap.parse_args()
    want = lambda n: a.only is None or n in a.only
    mesh = lambda n: os.path.join(a.meshes, n + ".node")
    all_ok = True
    print("| run | tets in | tets out | ratio | median edge | edges in range | in min/max | out min/max | s | target |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        if want("coarsen"):
            s = run(a.remesh, mesh("cube10k"), ["--size", "2x"], tmp, "coarsen")
            r = s["after"]["tets"] / s["before"]["tets"]
            all_ok &= row("cube10k --size 2x", s, [("tets 10-17%", 0.10 <= r <= 0.17),
                                                   ("98% in range", s["size"]["after"]["fraction_in_range"] >= 0.98),
                                                   ("min >= 25", s["after"]["min_dihedral"] >= 25)])
        if want("refine"):
            s = run(a.remesh, mesh("cube1k"), ["--size", "0.5x"], tmp, "refine")
            r = s["after"]["tets"] / s["before"]["tets"]
            all_ok &= row("cube1k --size 0.5x", s, [("6x-9x tets", 6 <= r <= 9),
                                                    ("98% in range", s["size"]["after"]["fraction_in_range"] >= 0.98),
                                                    ("min >= 25", s["after"]["min_dihedral"] >= 25)])
        if want("keep"):
            free = run(a.remesh, mesh("rand2"), [], tmp, "free")
            row("rand2 (unconstrained)", free, [])
            s = run(a.remesh, mesh("rand2"), ["--keep-sizes"], tmp, "keep")
            m0, m1 = s["size"]["before"]["median_length"], s["size"]["after"]["median_length"]
            all_ok &= row("rand2 --keep-sizes", s, [
                ("median +-10%", abs(m1 - m0) <= 0.10 * m0),
                ("min within 2 deg", s["after"]["min_dihedral"] >= free["after"]["min_dihedral"] - 2),
                ("max within 2 deg", s["after"]["max_dihedral"] <= free["after"]["max_dihedral"] + 2)])
    return 0 if all_ok else 1


if __name__ == "__main__":
    sys.exit(main())
