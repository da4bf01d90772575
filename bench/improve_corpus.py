#!/usr/bin/python3
"""Runs `remesh improve` (default options unless given after --) on every mesh
of ../shared/meshes (or the meshes named with --meshes) and prints one row per
mesh: tets in/out, min/max dihedral in/out (measured independently with
../shared/tools/tetstats.py when available), seconds. Usage:

    bench/improve_corpus.py [--remesh BUILD/tools/remesh] [--meshes a,b] [--skip a,b] [-- improve options]
"""
import argparse, json, os, resource, subprocess, sys, tempfile, time

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(here)
shared = os.path.normpath(os.path.join(root, "..", "shared"))


def tetstats(path):
    tool = os.path.join(shared, "tools", "tetstats.py")
    if not os.path.exists(tool):
        return None
    out = subprocess.run(["/usr/bin/python3", tool, path], capture_output=True, text=True, check=True).stdout
    return json.loads(out)


def ours(remesh, path):
    out = subprocess.run([remesh, "quality", "--json", path], capture_output=True, text=True, check=True).stdout
    return json.loads(out)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--remesh", default=os.path.join(root, "build", "release", "tools", "remesh"))
    ap.add_argument("--meshes", default="")
    ap.add_argument("--skip", default="")
    ap.add_argument("extra", nargs=argparse.REMAINDER)
    a = ap.parse_args()
    extra = [x for x in a.extra if x != "--"]
    mesh_dir = os.path.join(shared, "meshes")
    names = a.meshes.split(",") if a.meshes else sorted(f[:-5] for f in os.listdir(mesh_dir) if f.endswith(".node"))
    skip = set(a.skip.split(",")) if a.skip else set()
    # Wall seconds and CPU seconds (user + system of the child): on a shared
    # machine the CPU figure is the one to compare.
    print("%-22s %8s %8s %17s %17s %8s %8s" % ("mesh", "tets in", "tets out", "in min/max", "out min/max", "wall s",
                                             "cpu s"))
    total = total_cpu = 0.0
    with tempfile.TemporaryDirectory() as tmp:
        for n in names:
            if n in skip:
                continue
            src = os.path.join(mesh_dir, n + ".node")
            dst = os.path.join(tmp, n + ".vtu")
            q0 = ours(a.remesh, src)
            t0 = time.time()
            r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
            subprocess.run([a.remesh, "improve", src, "-o", dst, "-q"] + extra, check=True)
            dt = time.time() - t0
            r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
            total += dt
            total_cpu += cpu
            q1 = tetstats(dst) or ours(a.remesh, dst)
            print("%-22s %8d %8d %8.2f/%8.2f %8.2f/%8.2f %8.1f %8.1f" % (n, q0["tets"], q1["tets"], q0["min_dihedral"],
                  q0["max_dihedral"], q1["min_dihedral"], q1["max_dihedral"], dt, cpu), flush=True)
    print("total seconds: wall %.1f, cpu %.1f" % (total, total_cpu))


if __name__ == "__main__":
    main()
