#!/usr/bin/env python3
"""Goal-driven runs against TetGen and Gmsh: each peer improves a mesh with its
own optimiser, and `remesh improve` is then given the peer's final quality as
its goal (--min-angle = the peer's smallest dihedral angle, --max-angle = its
largest). Whole processes are timed (start, reading, writing included), the
peer's and ours alternating, and the medians and the median of the pairwise
ratios reported. The goal-focused schedule is also compared with the
whole-mesh one (--no-goal-focus) in the same alternation.

    /usr/bin/python3 bench/goal_driven.py [--runs 5] [--meshes cube10k,bar_delaunay,fandisk_delaunay]

Peers (Debian packages, installed here if missing and running as root; never
dependencies of the library):
- TetGen 1.6: `tetgen -rqO9/7o/140 -Y -Q MESH.node` (reconstruct the given
  mesh, quality refinement, optimisation level 9 with all local operations,
  max dihedral target 140°, boundary kept).
- Gmsh 4.8 through its Python API (python3-gmsh): merge the Medit file,
  Mesh.OptimizeThreshold = 0.6, mesh.optimize("", force=True), write. Its
  command line does not optimise a mesh read from a file (the volume is a
  discrete entity), hence the API; the Python start is part of its time.

Meshes come from ../shared/meshes (next to the repository). Quality is
measured by `remesh quality --json` on every output.
"""
import argparse
import json
import math
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MESHES = ROOT.parent / "shared" / "meshes"
REMESH = ROOT / "build" / "release" / "tools" / "remesh"

GMSH_SCRIPT = """import sys, gmsh
gmsh.initialize(["", "-nopopup"])
gmsh.option.setNumber("General.Terminal", 0)
gmsh.merge(sys.argv[1])
gmsh.option.setNumber("Mesh.OptimizeThreshold", 0.6)
gmsh.model.mesh.optimize("", force=True)
gmsh.write(sys.argv[2])
gmsh.finalize()
"""


def have_gmsh_module():
    return subprocess.run(["/usr/bin/python3", "-c", "import gmsh"], capture_output=True).returncode == 0


def ensure_peers():
    missing = [p for p, ok in (("tetgen", shutil.which("tetgen")), ("python3-gmsh", have_gmsh_module())) if not ok]
    if not missing:
        return
    if os.geteuid() != 0:
        sys.exit("goal_driven.py: needs %s (apt-get install %s)" % (", ".join(missing), " ".join(missing)))
    print("installing %s ..." % " ".join(missing), file=sys.stderr)
    subprocess.run(["apt-get", "install", "-y", "-q"] + missing, check=True, capture_output=True,
                   env=dict(os.environ, DEBIAN_FRONTEND="noninteractive"))


def quality(path):
    p = subprocess.run([str(REMESH), "quality", "--json", str(path)], capture_output=True, text=True, check=True)
    q = json.loads(p.stdout)
    return q["min_dihedral"], q["max_dihedral"], q["tets"]


def timed(cmd, cwd):
    t0 = time.perf_counter()
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        sys.exit("goal_driven.py: %s: exit %d: %s" % (" ".join(cmd), p.returncode, p.stderr.strip()[-400:]))
    return wall


def goal_of(min_deg, max_deg):
    # At least the peer's quality: its smallest angle rounded up, its largest down.
    return math.ceil(min_deg * 1e4) / 1e4, math.floor(max_deg * 1e4) / 1e4


def compare(name, work, runs):
    shutil.copy(MESHES / (name + ".node"), work)
    shutil.copy(MESHES / (name + ".ele"), work)
    subprocess.run([str(REMESH), "convert", name + ".node", name + ".mesh"], cwd=work, check=True, capture_output=True)
    (work / "gmsh_optimize.py").write_text(GMSH_SCRIPT)
    peers = {
        "TetGen": (["tetgen", "-rqO9/7o/140", "-Y", "-Q", name + ".node"], work / (name + ".1.node")),
        "Gmsh": (["/usr/bin/python3", "gmsh_optimize.py", name + ".mesh", name + "_gmsh.mesh"], work / (name + "_gmsh.mesh")),
    }
    rows = []
    for peer, (cmd, out) in peers.items():
        timed(cmd, work)  # warm-up; also the output whose quality is the goal
        pmin, pmax, ptets = quality(out)
        lo, hi = goal_of(pmin, pmax)
        ours = [str(REMESH), "improve", name + ".node", "-o", name + "_ours.node", "--min-angle", str(lo),
                "--max-angle", str(hi), "--threads", "1", "--quiet"]
        whole = [name + "_whole.node" if x == name + "_ours.node" else x for x in ours] + ["--no-goal-focus"]
        timed(ours, work)
        t = {"peer": [], "ours": [], "whole": []}
        for _ in range(runs):
            t["peer"].append(timed(cmd, work))
            t["ours"].append(timed(ours, work))
            t["whole"].append(timed(whole, work))
        omin, omax, otets = quality(work / (name + "_ours.node"))
        wmin, wmax, _ = quality(work / (name + "_whole.node"))
        ratios = [o / p for o, p in zip(t["ours"], t["peer"])]
        rows.append(dict(mesh=name, peer=peer, peer_quality="%.2f / %.2f" % (pmin, pmax), peer_tets=ptets,
                         peer_wall=statistics.median(t["peer"]), goal="%.2f / %.2f" % (lo, hi),
                         ours_quality="%.2f / %.2f" % (omin, omax), ours_tets=otets,
                         ours_wall=statistics.median(t["ours"]), ratio=statistics.median(ratios),
                         met=omin >= lo and omax <= hi, whole_quality="%.2f / %.2f" % (wmin, wmax),
                         whole_wall=statistics.median(t["whole"])))
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--meshes", default="cube10k,bar_delaunay,fandisk_delaunay")
    ap.add_argument("--json", action="store_true", help="print the rows as JSON")
    a = ap.parse_args()
    if not REMESH.exists():
        sys.exit("goal_driven.py: build first (%s missing)" % REMESH)
    if not MESHES.is_dir():
        sys.exit("goal_driven.py: needs the shared meshes in %s" % MESHES)
    ensure_peers()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for name in a.meshes.split(","):
            work = Path(tmp) / name
            work.mkdir()
            rows += compare(name, work, a.runs)
    if a.json:
        print(json.dumps(rows, indent=1))
        return
    print("| mesh | peer | peer's result (min / max °, tets) | peer wall | our goal | ours (focused) | ours wall | ours / peer | goal met | whole-mesh schedule | its wall |")
    print("|---|---|---|---:|---|---|---:|---:|---|---|---:|")
    for r in rows:
        print("| %s | %s | %s, %d | %.3f s | %s | %s, %d | %.3f s | %.2f | %s | %s | %.3f s |" % (
            r["mesh"], r["peer"], r["peer_quality"], r["peer_tets"], r["peer_wall"], r["goal"], r["ours_quality"],
            r["ours_tets"], r["ours_wall"], r["ratio"], "yes" if r["met"] else "no", r["whole_quality"], r["whole_wall"]))


if __name__ == "__main__":
    main()
