#!/usr/bin/python3
"""Robustness matrix of the dynamic step: `remesh deform` over meshes x the
four motions x --return, at two step counts and two pairs of bounds. One row
per run: frames with an inverted tet (counted from the written VTU frames with
`remesh quality --json`, not from steps.csv), frames out of bounds, sub-steps,
cumulative remeshed volume, median and worst seconds per step, exit code.

usage: bench/dynamic_robustness.py [--remesh BIN] [--meshes a,b,...] [--steps 90,30]
                                   [--bounds 10:170,15:165] [--motions twist,pinch,...]
                                   [--timeout SECONDS] [--jobs N] [--prepare-each]
Meshes are looked up in ../shared/meshes, then tests/data. Each mesh is
prepared once per pair of bounds (deform's default --prepare static: the
static schedule, then a repair to the bounds at rest; it does not depend on
the motion, and its step_0000.vtu is then the input of the rows with those
bounds, with --prepare none); --prepare-each prepares it again in every row. Prints a Markdown
table (the one in docs/performance.md) and exits 1 if a row has a frame with
an inverted tet, more than 2 % of frames out of bounds, or a step over 60 s.
"""
import argparse, concurrent.futures, csv, glob, json, os, statistics, subprocess, sys, tempfile, time

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(here)
ap = argparse.ArgumentParser()
ap.add_argument("--remesh", default=os.path.join(root, "build/release/tools/remesh"))
ap.add_argument("--meshes", default="cube1k,cube10k,bar_delaunay,lshape_delaunay,bunny_q,ball8k,knight_delaunay,octopus")
ap.add_argument("--motions", default="twist,pinch,stretch,bow")
ap.add_argument("--steps", default="90,30")
ap.add_argument("--bounds", default="10:170,15:165")
ap.add_argument("--timeout", type=float, default=1800)
ap.add_argument("--jobs", type=int, default=1)
ap.add_argument("--prepare-each", action="store_true")
args = ap.parse_args()
prepared_dir = tempfile.TemporaryDirectory()
prepared = {}


def prepare(name, lo, hi):
    """The mesh deform's --prepare static makes of `name` for bounds lo-hi (written as its step 0)."""
    out = os.path.join(prepared_dir.name, "%s-%g-%g" % (name, lo, hi))
    subprocess.run([args.remesh, "deform", mesh_path(name), "-o", out, "--motion", "twist", "--angle", "0", "--steps", "1",
                    "--min-angle", str(lo), "--max-angle", str(hi), "--quiet"], check=True, capture_output=True, text=True)
    return os.path.join(out, "step_0000.vtu")


def mesh_path(name):
    for d in (os.path.join(root, "..", "shared", "meshes"), os.path.join(root, "tests", "data")):
        p = os.path.join(d, name + ".node")
        if os.path.exists(p):
            return p
    return None


def quality(path):
    p = subprocess.run([args.remesh, "quality", "--json", path], capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError("remesh quality %s: exit %d: %s" % (path, p.returncode, p.stderr.strip()))
    return json.loads(p.stdout)


def run(job):
    name, motion, steps, (lo, hi) = job
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "out")
        source = [mesh_path(name)] if args.prepare_each else [prepared[name, lo, hi], "--prepare", "none"]
        cmd = [args.remesh, "deform", *source, "-o", out, "--motion", motion, "--steps", str(steps), "--return",
               "--min-angle", str(lo), "--max-angle", str(hi), "--quiet"]
        t0 = time.time()
        try:
            rc = subprocess.run(cmd, capture_output=True, text=True, timeout=args.timeout).returncode
        except subprocess.TimeoutExpired:
            rc = "timeout"
        wall = time.time() - t0
        rows = list(csv.DictReader(open(os.path.join(out, "steps.csv")))) if os.path.exists(os.path.join(out, "steps.csv")) else []
        frames = sorted(glob.glob(os.path.join(out, "step_*.vtu")))[1:]  # step 0 is the (prepared) input
        inverted = out_of_bounds = 0
        for f in frames:
            q = quality(f)
            inverted += q["inverted"] > 0
            out_of_bounds += q["min_dihedral"] < lo or q["max_dihedral"] > hi
        secs = [float(r["seconds"]) for r in rows]
        return dict(mesh=name, motion=motion, steps=steps, bounds="%g-%g" % (lo, hi), frames=len(frames),
                    expected=2 * steps, inverted=inverted, oob=out_of_bounds,
                    substeps=sum(int(r["substeps"]) for r in rows), max_substeps=max((int(r["substeps"]) for r in rows), default=0),
                    remeshed=100 * float(rows[-1]["remeshed_volume_cumulative"]) if rows else float("nan"),
                    median=statistics.median(secs) if secs else float("nan"), worst=max(secs, default=float("nan")),
                    rc=rc, wall=wall)


jobs = []
for name in args.meshes.split(","):
    if mesh_path(name) is None:
        print("skipped %s (mesh not found)" % name, file=sys.stderr)
        continue
    for steps in map(int, args.steps.split(",")):
        for b in args.bounds.split(","):
            lo, hi = map(float, b.split(":"))
            if not args.prepare_each and (name, lo, hi) not in prepared:
                prepared[name, lo, hi] = prepare(name, lo, hi)
            for motion in args.motions.split(","):
                jobs.append((name, motion, steps, (lo, hi)))

print("| mesh | motion | steps ×2 | bounds | frames | frames inverted | frames out of bounds | sub-steps (max/step) "
      "| remeshed % | median s/step | worst s/step | exit |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|")
failed = 0
with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
    for r in pool.map(run, jobs):
        bad = (r["inverted"] > 0 or r["oob"] > 0.02 * max(r["frames"], 1) or r["worst"] > 60
               or r["frames"] != r["expected"] or r["rc"] != 0)
        failed += bad
        print("| %s | %s | %d | %s | %d | %d | %d | %d (%d) | %.2f | %.3f | %.2f | %s%s |" % (
            r["mesh"], r["motion"], r["steps"], r["bounds"], r["frames"], r["inverted"], r["oob"], r["substeps"],
            r["max_substeps"], r["remeshed"], r["median"], r["worst"], r["rc"], " **fails**" if bad else ""))
        sys.stdout.flush()
print("\n%d of %d rows fail (an inverted frame, > 2 %% of frames out of bounds, a step over 60 s, or missing frames)"
      % (failed, len(jobs)))
sys.exit(1 if failed else 0)
