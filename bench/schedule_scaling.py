#!/usr/bin/python3
"""The whole static schedule in speculative rounds at 1 and 2 threads, side by
side: for each mesh, `remesh_bench_improve MESH --threads T --output F` at
T = 1 and T = 2 alternating --runs times (1, 2, 1, 2, ...), so that the
machine's drift hits both alike. Prints per mesh the median wall and CPU
seconds at each count, the median of the pairwise wall ratios (the
speed-up), whether every output file was the same (cmp), and, from the
one-thread runs, the serial fraction and the projected speed-ups at 2, 4, 8
and 16 threads (2 to hold against the measured one; bench/improve_scaling.cpp
explains the model, which bounds the speed-up from above).

Default meshes: those of ../shared/meshes with at least 10^4 tets, and
armadillo_large (--meshes a,b,c to choose; --skip-large to leave out
armadillo_large, about 8 minutes a pair).

    bench/schedule_scaling.py [--bench BUILD/bench/remesh_bench_improve] [--runs 2] [--meshes a,b]
"""
import argparse, filecmp, os, re, statistics, subprocess, sys, tempfile

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(here)
mesh_dir = os.path.normpath(os.path.join(root, "..", "shared", "meshes"))
default_meshes = ["cube10k", "ball17k", "bunny_q", "bunny_tetwild", "fandisk_delaunay", "screwdriver_delaunay",
                  "fertility_q", "spot_q", "armadillo_large"]


def run(bench, mesh, threads, out):
    text = subprocess.run([bench, mesh, "--threads", str(threads), "--output", out], capture_output=True, text=True,
                          check=True).stdout
    wall, cpu = map(float, re.search(r"wall ([\d.]+) s\s+cpu ([\d.]+) s", text).groups())
    r = {"wall": wall, "cpu": cpu}
    m = re.search(r"serial fraction ([\d.]+)", text)
    if m:
        r["serial"] = float(m.group(1))
        r["projected"] = {int(n): float(x) for n, x in re.findall(r"(\d+): [\d.]+ s \(([\d.]+)x\)", text)}
    m = re.search(r"dihedral [\d.]+/[\d.]+ -> ([\d.]+)/([\d.]+)", text)
    r["quality"] = "%s/%s" % m.groups()
    return r


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bench", default=os.path.join(root, "build", "release", "bench", "remesh_bench_improve"))
    ap.add_argument("--runs", type=int, default=2)
    ap.add_argument("--meshes", default="")
    ap.add_argument("--skip-large", action="store_true")
    a = ap.parse_args()
    names = a.meshes.split(",") if a.meshes else default_meshes
    if a.skip_large:
        names = [n for n in names if n != "armadillo_large"]
    print("%-20s %13s %8s %8s %8s %8s %8s %6s %7s %25s" % (
        "mesh", "out min/max", "1t wall", "1t cpu", "2t wall", "2t cpu", "speedup", "same", "serial",
        "projected 2/4/8/16"), flush=True)
    with tempfile.TemporaryDirectory() as tmp:
        for name in names:
            mesh = os.path.join(mesh_dir, name + ".node")
            if not os.path.exists(mesh):
                sys.exit("schedule_scaling.py: no mesh %s" % mesh)
            ones, twos, same = [], [], True
            first = os.path.join(tmp, "first.vtu")
            for k in range(a.runs):
                for threads, into in ((1, ones), (2, twos)):
                    out = os.path.join(tmp, "out%d.vtu" % threads)
                    into.append(run(a.bench, mesh, threads, out))
                    if k == 0 and threads == 1:
                        os.replace(out, first)
                    elif not filecmp.cmp(first, out, shallow=False):
                        same = False
            ratio = statistics.median(o["wall"] / t["wall"] for o, t in zip(ones, twos))
            med = lambda rs, key: statistics.median(r[key] for r in rs)
            proj = ones[0].get("projected", {})
            print("%-20s %13s %8.1f %8.1f %8.1f %8.1f %7.2fx %6s %7.3f %25s" % (
                name, ones[0]["quality"], med(ones, "wall"), med(ones, "cpu"), med(twos, "wall"), med(twos, "cpu"),
                ratio, "yes" if same else "NO", statistics.median(r.get("serial", 0) for r in ones),
                "/".join("%.2f" % proj.get(n, 0) for n in (2, 4, 8, 16))), flush=True)


if __name__ == "__main__":
    main()
