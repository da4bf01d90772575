#!/usr/bin/python3
"""The hausdorff boundary mode against the exact boundary (the default) on
the curved meshes of ../shared/meshes: quality, CPU time, the distances the
library reports and the independent ones of bench/surface_deviation.py, the
volume change, and the issue's targets (min dihedral >= min(30, the input's
sharpest feature angle - 0.5) at EPS 1e-3, >= min(25, ...) at 1e-4, max <=
135 at 1e-3, volume change <= 0.2 %, time <= 1.5x the default's). Prints a
Markdown table. Usage:

    bench/hausdorff_corpus.py [--remesh BUILD/tools/remesh] [--eps 1e-3,1e-4] [--meshes a,b] [--jobs 2]

Runs `remesh improve M.node -o OUT.node -q --stats S.json --threads 1
--time-limit 900` with and without `--boundary hausdorff --hausdorff EPS`,
`--jobs` at a time (CPU = user + system of each process).
"""
import argparse, concurrent.futures, itertools, json, os, subprocess, sys, tempfile

import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(here)
shared = os.path.normpath(os.path.join(root, "..", "shared"))
CURVED = ["bunny_q", "bunny_tetwild", "fertility_q", "spot_q", "screwdriver_delaunay", "fandisk_delaunay", "octopus"]


def read_tetgen(base):
    with open(base + ".node") as f:
        rows = [r for r in (l.split("#")[0].split() for l in f) if r]
    n = int(rows[0][0])
    ids = [int(r[0]) for r in rows[1:1 + n]]
    points = np.array([[float(x) for x in r[1:4]] for r in rows[1:1 + n]])
    index = {v: i for i, v in enumerate(ids)}
    with open(base + ".ele") as f:
        rows = [r for r in (l.split("#")[0].split() for l in f) if r]
    m = int(rows[0][0])
    tets = np.array([[index[int(x)] for x in r[1:5]] for r in rows[1:1 + m]])
    return points, tets


def sharpest_feature_angle(base, fold_degrees=45.0):
    """The smallest interior dihedral angle of the domain at a boundary edge
    whose faces fold by more than fold_degrees (the sum of its tets' dihedral
    angles there): no tet on that edge can have a larger dihedral angle."""
    p, tets = read_tetgen(base)
    faces = {}
    for t in tets:
        for f in itertools.combinations(sorted(t), 3):
            faces[f] = faces.get(f, 0) + 1
    boundary_edges = {}
    for f, c in faces.items():
        if c == 1:
            for e in itertools.combinations(f, 2):
                boundary_edges.setdefault(e, []).append(f)
    edge_tets = {}
    for t in tets:
        for e in itertools.combinations(sorted(t), 2):
            if e in boundary_edges:
                edge_tets.setdefault(e, []).append(t)
    best = 180.0
    for (a, b), tl in edge_tets.items():
        u = p[b] - p[a]
        u /= np.linalg.norm(u)

        def across(w):
            d = p[w] - p[a]
            d -= d.dot(u) * u
            return d / np.linalg.norm(d)

        interior = 0.0
        for t in tl:
            c, d = [w for w in t if w != a and w != b]
            interior += np.degrees(np.arccos(np.clip(across(c).dot(across(d)), -1, 1)))
        if 180.0 - interior > fold_degrees or interior - 180.0 > fold_degrees:
            best = min(best, interior)
    return best


def run(cmd):
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(p.pid, 0)
    err = p.stderr.read().decode()
    p.returncode = os.waitstatus_to_exitcode(status)
    if p.returncode != 0:
        sys.exit("failed (%d): %s\n%s" % (p.returncode, " ".join(cmd), err))
    return usage.ru_utime + usage.ru_stime


def improve(remesh, mesh, out, eps):
    src = os.path.join(shared, "meshes", mesh + ".node")
    cmd = [remesh, "improve", src, "-o", out + ".node", "-q", "--stats", out + ".json", "--threads", "1",
           "--time-limit", "900"]
    if eps is not None:
        cmd += ["--boundary", "hausdorff", "--hausdorff", str(eps)]
    cpu = run(cmd)
    with open(out + ".json") as f:
        stats = json.load(f)
    return cpu, stats


def deviation(mesh, out):
    src = os.path.join(shared, "meshes", mesh + ".node")
    res = subprocess.run(["/usr/bin/python3", os.path.join(here, "surface_deviation.py"), src, out + ".node", "--json"],
                         capture_output=True, text=True, check=True)
    return json.loads(res.stdout)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--remesh", default=os.path.join(root, "build", "release", "tools", "remesh"))
    ap.add_argument("--eps", default="1e-3,1e-4")
    ap.add_argument("--meshes", default=",".join(CURVED))
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    meshes = a.meshes.split(",")
    epss = [float(x) for x in a.eps.split(",")]
    with tempfile.TemporaryDirectory() as tmp, concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        jobs = {}
        for m in meshes:
            for e in [None] + epss:
                out = os.path.join(tmp, "%s.%s" % (m, "exact" if e is None else e))
                jobs[(m, e)] = (out, pool.submit(improve, a.remesh, m, out, e))
        caps = {m: pool.submit(sharpest_feature_angle, os.path.join(shared, "meshes", m)) for m in meshes}
        print("| mesh | run | min-max dihedral | target min | met | CPU s | × exact | two-sided / diag: library, independent "
              "| volume change: library, independent |")
        print("|---|---|---|---|---|---:|---:|---|---|")
        for m in meshes:
            cap = caps[m].result()
            exact_cpu, _ = jobs[(m, None)][1].result()
            for e in [None] + epss:
                out, fut = jobs[(m, e)]
                cpu, st = fut.result()
                lo, hi = st["after"]["min_dihedral"], st["after"]["max_dihedral"]
                if e is None:
                    print("| %s | exact | %.2f-%.2f | | | %.1f | 1 | 0 | 0 |" % (m, lo, hi, cpu))
                    continue
                target = min(30.0 if e >= 1e-3 else 25.0, cap - 0.5)
                s = st["surface"]
                dev = deviation(m, out)
                met = lo >= target and (hi <= 135.0 or e < 1e-3) and abs(s["volume_change"]) <= 0.002 and \
                    s["hausdorff"] <= s["bound"] and cpu <= 1.5 * exact_cpu
                print("| %s | ε %s | %.2f-%.2f | %.2f | %s | %.1f | %.2f | %.4g, %.4g | %+.3f %%, %+.3f %% |" % (
                    m, ("%.0e" % e).replace("e-0", "e-"), lo, hi, target, "yes" if met else "no", cpu, cpu / exact_cpu, s["hausdorff"] / s["diagonal"],
                    dev["hausdorff_relative"], 100 * s["volume_change"], 100 * dev["volume_change"]))
            sys.stdout.flush()


if __name__ == "__main__":
    main()
