#!/usr/bin/env python3
"""Distributed improvement: work, memory, quality and communication per
number of ranks (docs/distributed.md).

    bench/distributed_scaling.py MESH [--ranks 1,2,4,8] [--pieces] [--build build/release] [--out DIR] [-- remesh-mpi options]

Runs `remesh improve MESH --threads 1` (the single-process reference, under
/usr/bin/time -v for its peak memory) and `mpirun -np N remesh-mpi improve
MESH` for each N (one thread per rank, ranks oversubscribed), then prints a
Markdown table: per-rank CPU seconds (max and sum over ranks), total work
relative to the single process, peak memory per rank (max) relative to the
single process's — both the peak resident set and the peak private memory
(the resident set less the clean shared-library pages, which the machine
holds once for all its ranks; tools/remesh/process_memory.hpp) — dihedral range, tets, and per round the interface faces and
bytes sent. The JSON statistics stay in DIR.

--pieces: before each measured run, MESH is cut into N pieces by an
unmeasured run of N ranks with every operation off, and the measured run
reads that .pvtu (piece i on rank i), so no rank holds the whole mesh and
peak memory per rank is the part's. Options after `--` go to both
`remesh improve` and `remesh-mpi improve` (the same vocabulary).
"""
import argparse
import json
import os
import re
import subprocess
import sys
import time


def run(cmd, env):
    t0 = time.time()
    p = subprocess.run(cmd, env=env, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"failed ({p.returncode}): {' '.join(cmd)}\n{p.stdout}\n{p.stderr}")
    return p, time.time() - t0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("mesh")
    ap.add_argument("--ranks", default="1,2,4,8")
    ap.add_argument("--build", default="build/release")
    ap.add_argument("--out", default="out/distributed_scaling")
    ap.add_argument("--no-single", action="store_true", help="skip the single-process run (reuse DIR/single.json)")
    ap.add_argument("--pieces", action="store_true", help="measured runs read N pieces (.pvtu) made beforehand")
    a, rest = ap.parse_known_args()
    extra = [x for x in rest if x != "--"]
    os.makedirs(a.out, exist_ok=True)
    a.build = os.path.abspath(a.build)
    env = dict(os.environ, OMP_NUM_THREADS="1", OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    name = os.path.basename(a.mesh).split(".")[0]
    single_json = os.path.join(a.out, f"{name}_single.json")
    if not a.no_single:
        p, wall = run(["/usr/bin/time", "-v", f"{a.build}/tools/remesh", "improve", a.mesh, "-o",
                       os.path.join(a.out, f"{name}_single.vtu"), "--threads", "1", "-q", "--stats",
                       os.path.join(a.out, f"{name}_single_stats.json")] + extra, env)
        cpu = sum(float(re.search(rf"{k} time \(seconds\): ([0-9.]+)", p.stderr).group(1)) for k in ("User", "System"))
        rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", p.stderr).group(1)) / 1024
        q, _ = run([f"{a.build}/tools/remesh", "quality", os.path.join(a.out, f"{name}_single.vtu"), "--json"], env)
        qj = json.loads(q.stdout)
        private = json.load(open(os.path.join(a.out, f"{name}_single_stats.json")))["peak_private_mib"]
        json.dump({"cpu": cpu, "rss": rss, "private": private, "wall": wall, "min": qj["min_dihedral"], "max": qj["max_dihedral"],
                   "tets": qj["tets"]}, open(single_json, "w"))
    s = json.load(open(single_json))
    rows = []
    for n in [int(x) for x in a.ranks.split(",")]:
        stats = os.path.join(a.out, f"{name}_np{n}.json")
        mpirun = ["mpirun", "--oversubscribe", "--bind-to", "none", "-np", str(n), f"{a.build}/tools/remesh-mpi", "improve"]
        source = a.mesh
        if a.pieces:
            source = os.path.join(a.out, f"{name}_in{n}.pvtu")
            run(mpirun + [a.mesh, "-o", source, "-q", "--iterations", "1", "--no-smoothing", "--no-edge-removal",
                          "--no-face-removal", "--no-contraction", "--no-insertion"], env)
        _, wall = run(mpirun + [source, "-o", os.path.join(a.out, f"{name}_np{n}.pvtu"), "--stats", stats, "-q"] + extra,
                      env)
        d = json.load(open(stats))
        rows.append((n, d, wall))
    print(f"| N | wall s | CPU s per rank (max) | CPU s total | work / single | peak MiB per rank (max) | "
          f"memory / single | private MiB per rank (max) | private / single | dihedral | tets | rounds (kept) | interface faces per round | MB sent per round |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    print(f"| single | {s['wall']:.0f} | {s['cpu']:.0f} | {s['cpu']:.0f} | 1.00 | {s['rss']:.0f} | 1.00 | "
          f"{s['private']:.0f} | 1.00 | {s['min']:.2f}-{s['max']:.2f} | {s['tets']} | - | - | - |")
    for n, d, wall in rows:
        cpu = d["cpu_seconds"]
        print(f"| {n} | {wall:.0f} | {max(cpu):.0f} | {sum(cpu):.0f} | {sum(cpu) / s['cpu']:.2f} | "
              f"{max(d['peak_rss_mib']):.0f} | {max(d['peak_rss_mib']) / s['rss']:.2f} | "
              f"{max(d['peak_private_mib']):.0f} | {max(d['peak_private_mib']) / s['private']:.2f} | "
              f"{d['after']['min_dihedral']:.2f}-{d['after']['max_dihedral']:.2f} | {d['after']['tets']} | "
              f"{len(d['rounds'])} ({d.get('kept_round', len(d['rounds']))}) | "
              f"{', '.join(str(r['interface_faces']) for r in d['rounds'])} | "
              f"{', '.join('%.1f' % (r['bytes_sent'] / 1e6) for r in d['rounds'])} |")


if __name__ == "__main__":
    main()
