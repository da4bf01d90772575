#!/usr/bin/python3
"""Cost per tet of `remesh improve` with the defaults, from a reference mesh
to millions of tets: for each mesh, the CPU seconds and the peak memory of
the whole run per input tet, and the peak memory of loading it alone
(`remesh quality`: read, build the TetMesh with its checks, summarize).

Meshes: jittered Kuhn grids of the unit cube generated with
tools/jittered_grid.py (6 N^3 tets: --grids 40,80 gives 384,000 and
3,072,000 tets) and, when ../shared/meshes exists, armadillo_large. Each
process is measured on its own (wait4: user + system seconds, maximum
resident set); the improvement's `--stats` adds its peak private memory
(resident less the clean file pages mapped at start,
tools/remesh/process_memory.hpp). The fixed cost of a process is taken from
a run on tests/data/cube1k.node and subtracted before dividing by the tets.

    bench/large_mesh.py [--remesh BUILD/tools/remesh] [--grids 40,80] [--threads 1]
                        [--work DIR] [--no-reference] [-- improve options]

A 3-million-tet grid (--grids 80) takes about 40 minutes at one thread and
0.9 GB.
"""
import argparse, json, os, subprocess, sys, tempfile

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(here)
shared_meshes = os.path.normpath(os.path.join(root, "..", "shared", "meshes"))


def measure(cmd):
    """Runs cmd; returns (cpu seconds, peak resident MiB, stdout). Fails loudly."""
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, text=True)
    out = p.stdout.read()
    _, status, ru = os.wait4(p.pid, 0)
    code = os.waitstatus_to_exitcode(status)
    if code != 0:
        sys.exit("large_mesh.py: %s exited with %d" % (" ".join(cmd), code))
    return ru.ru_utime + ru.ru_stime, ru.ru_maxrss / 1024.0, out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--remesh", default=os.path.join(root, "build", "release", "tools", "remesh"))
    ap.add_argument("--grids", default="40,80")
    ap.add_argument("--threads", default="1")
    ap.add_argument("--work", default="")
    ap.add_argument("--no-reference", action="store_true")
    ap.add_argument("extra", nargs=argparse.REMAINDER)
    a = ap.parse_args()
    extra = [x for x in a.extra if x != "--"]
    work = a.work or tempfile.mkdtemp(prefix="large_mesh.")
    os.makedirs(work, exist_ok=True)

    meshes = []
    reference = os.path.join(shared_meshes, "armadillo_large.node")
    if not a.no_reference and os.path.exists(reference):
        meshes.append(("armadillo_large", reference))
    for n in [int(x) for x in a.grids.split(",") if x]:
        base = os.path.join(work, "grid%d" % n)
        if not os.path.exists(base + ".ele"):
            subprocess.run(["/usr/bin/python3", os.path.join(root, "tools", "jittered_grid.py"), str(n), base],
                           check=True, stdout=subprocess.DEVNULL)
        meshes.append(("grid %d^3" % n, base + ".node"))

    small = os.path.join(root, "tests", "data", "cube1k.node")
    _, fixed_mib, _ = measure([a.remesh, "quality", "--json", small])
    print("fixed cost of a process (remesh quality on cube1k): %.1f MiB; improve --threads %s %s"
          % (fixed_mib, a.threads, " ".join(extra)))
    print("%-16s %10s %10s %15s %15s %9s %9s %9s %9s %10s %9s" % (
        "mesh", "tets in", "tets out", "in min/max", "out min/max", "cpu s", "ms/tet", "load MiB", "KiB/tet",
        "run MiB", "KiB/tet"), flush=True)
    for name, path in meshes:
        _, load_mib, report = measure([a.remesh, "quality", "--json", path])  # the load alone, once
        q0 = json.loads(report)
        out = os.path.join(work, os.path.basename(path)[:-len(".node")] + "_out.vtu")
        stats = out + ".json"
        cpu, run_mib, _ = measure([a.remesh, "improve", path, "-o", out, "-q", "--threads", a.threads, "--stats", stats]
                               + extra)
        s = json.load(open(stats))
        q1 = s["after"]
        tets = q0["tets"]
        per_tet = lambda mib: (mib - fixed_mib) * 1024.0 / tets
        print("%-16s %10d %10d %7.2f/%7.2f %7.2f/%7.2f %9.1f %9.3f %9.1f %9.3f %10s %9.3f" % (
            name, tets, q1["tets"], q0["min_dihedral"], q0["max_dihedral"], q1["min_dihedral"], q1["max_dihedral"],
            cpu, 1000.0 * cpu / tets, load_mib, per_tet(load_mib),
            "%.1f (%.0f)" % (run_mib, s.get("peak_private_mib", 0)), per_tet(run_mib)), flush=True)
    print("outputs and --stats files in %s" % work)


if __name__ == "__main__":
    main()
