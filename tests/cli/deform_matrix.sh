#!/usr/bin/env bash
# Robustness matrix of `remesh deform` (safe sub-steps): meshes x motions with
# --return and few, large steps, bounds 10-170. Every written frame is read
# back with `remesh quality --json`: 0 frames with an inverted tet, at most
# 2 % of the frames out of bounds, exit 0, a substeps column in steps.csv;
# the consistency checker runs after every step (--check).
# Plus the README's twist example (bar_delaunay, 90 steps and back).
set -u
REMESH="$1"; DATA="$2"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
fail=0
run() {  # name mesh (a test mesh's name or a path) args...
    local name="$1" mesh="$2"; shift 2
    local input="$DATA/$mesh.node"
    [ -e "$mesh" ] && input="$mesh"  # a path instead of a test mesh's name
    "$REMESH" deform "$input" -o "$tmp/$name" --return --check --quiet "$@"; local rc=$?
    /usr/bin/python3 - "$REMESH" "$tmp/$name" "$name" "$rc" <<'PY' || fail=1
import csv, glob, json, os, subprocess, sys
remesh, out, name, rc = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
assert rc == 0, "%s: deform exit %d" % (name, rc)
rows = list(csv.DictReader(open(os.path.join(out, "steps.csv"))))
frames = sorted(glob.glob(os.path.join(out, "step_*.vtu")))[1:]
assert len(frames) == len(rows) > 0, (name, len(frames), len(rows))
inverted = oob = 0
for f in frames:
    p = subprocess.run([remesh, "quality", "--json", f], capture_output=True, text=True)
    assert p.returncode == 0, "remesh quality %s: exit %d: %s" % (f, p.returncode, p.stderr.strip())
    q = json.loads(p.stdout)
    inverted += q["inverted"] > 0
    oob += q["min_dihedral"] < 10 - 1e-9 or q["max_dihedral"] > 170 + 1e-9
substeps = sum(int(r["substeps"]) for r in rows)
assert inverted == 0, "%s: %d frames with inverted tets" % (name, inverted)
assert oob <= 0.02 * len(frames), "%s: %d of %d frames out of 10-170" % (name, oob, len(frames))
print("ok   %-22s %3d frames, 0 inverted, %d out of bounds, %d sub-steps, remeshed %.2f%%" % (
    name, len(frames), oob, substeps, 100 * float(rows[-1]["remeshed_volume_cumulative"])))
PY
}
# The README's example.
run readme_twist bar_delaunay --motion twist --steps 90
# Each mesh is prepared once (deform's default --prepare static, which does
# not depend on the motion; written as step 0 of a run that does not move)
# and its four motions start from that mesh, with --prepare none.
for mesh in bar_delaunay cube1k lshape_delaunay ball2k; do
    "$REMESH" deform "$DATA/$mesh.node" -o "$tmp/prepared-$mesh" --motion twist --angle 0 --steps 1 --quiet ||
        { echo "FAIL $mesh: preparation exit $?"; fail=1; continue; }
    for motion in twist pinch stretch bow; do
        run "$mesh-$motion" "$tmp/prepared-$mesh/step_0000.vtu" --prepare none --motion "$motion" --steps 8
    done
done
exit $fail
