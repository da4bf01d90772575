#!/usr/bin/env bash
# remesh deform end to end: a short twist with dynamic improvement writes one
# VTU per step, a .pvd and a CSV; every written frame has no inverted tet and
# holds the bounds; bad options exit 2 before anything is written.
set -u
REMESH="$1"; DATA="$2"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
fail=0
"$REMESH" deform "$DATA/cube1k.node" -o "$tmp/twist" --motion twist --angle 120 --steps 6 --return --check --quiet \
    || { echo "FAIL deform exit $?"; exit 1; }
"$REMESH" deform "$DATA/cube1k.node" -o "$tmp/twist_none" --motion twist --angle 120 --steps 6 --return --schedule none --quiet \
    || { echo "FAIL deform --schedule none exit $?"; exit 1; }
/usr/bin/python3 - "$REMESH" "$tmp/twist" "$tmp/twist_none" <<'PY' || fail=1
import csv, glob, json, os, subprocess, sys
remesh, out, none = sys.argv[1:]
def quality(path):  # remesh quality --json, with its stderr in the failure message
    p = subprocess.run([remesh, "quality", "--json", path], capture_output=True, text=True)
    assert p.returncode == 0, "remesh quality %s: exit %d: %s" % (path, p.returncode, p.stderr.strip())
    return json.loads(p.stdout)
rows = list(csv.DictReader(open(os.path.join(out, "steps.csv"))))
assert len(rows) == 12, "expected 12 steps, got %d" % len(rows)
assert list(rows[0].keys()) == ["step", "min_dihedral", "max_dihedral", "inverted", "tets", "remeshed_volume_step",
                                "remeshed_volume_cumulative", "seconds", "substeps", "repair_work"], rows[0].keys()
frames = sorted(glob.glob(os.path.join(out, "step_*.vtu")))
assert len(frames) == 13, "expected 13 frames, got %d" % len(frames)
pvd = open(os.path.join(out, "deform.pvd")).read()
assert pvd.count("<DataSet") == 13
cum = 0.0
for r in rows:
    cum += float(r["remeshed_volume_step"])
    assert abs(cum - float(r["remeshed_volume_cumulative"])) < 1e-9
for f in frames[1:]:
    q = quality(f)
    assert q["inverted"] == 0, f
    assert q["min_dihedral"] >= 10 - 1e-9 and q["max_dihedral"] <= 170 + 1e-9, (f, q["min_dihedral"], q["max_dihedral"])
    # The motion itself changes the piecewise-linear volume (a twisted face is
    # not flat); remeshing may change it only a little (quadric smoothing).
    ref = quality(os.path.join(none, os.path.basename(f)))
    assert abs(q["volume"] - ref["volume"]) < 2e-3 * ref["volume"], (f, q["volume"], ref["volume"])
print("ok   deform twist: 12 steps, cumulative remeshed volume %.2f%%" % (100 * cum))
PY
"$REMESH" deform "$DATA/cube1k.node" -o "$tmp/pinch" --motion pinch --pinch-depth 0.6 --steps 8 --check --no-vtu --quiet \
    || { echo "FAIL deform pinch"; fail=1; }
/usr/bin/python3 - "$tmp/pinch/steps.csv" <<'PY' || fail=1
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 8
for r in rows:
    assert int(r["inverted"]) == 0, r
    assert float(r["min_dihedral"]) >= 10 - 1e-9 and float(r["max_dihedral"]) <= 170 + 1e-9, r
print("ok   deform pinch: 8 steps within 10-170, cumulative remeshed volume %.2f%%" % (100 * float(rows[-1]["remeshed_volume_cumulative"])))
PY
"$REMESH" deform "$DATA/cube1k.node" -o "$tmp/none" --motion pinch --pinch-depth 0.1 --steps 3 --schedule none --prepare none --no-vtu --quiet \
    || { echo "FAIL deform --schedule none"; fail=1; }
[ -e "$tmp/none/steps.csv" ] && [ ! -e "$tmp/none/deform.pvd" ] || { echo "FAIL --no-vtu outputs"; fail=1; }
for bad in "--motion wobble" "--steps 0" "--schedule later" "--min-angle 80" "--boundary soft" "--axis w" "--max-substeps 0"; do
    err="$("$REMESH" deform "$DATA/cube1k.node" -o "$tmp/bad" $bad 2>&1 >/dev/null)"; rc=$?
    if [ $rc -ne 2 ] || [ -e "$tmp/bad" ]; then echo "FAIL '$bad': exit $rc: $err"; fail=1; else echo "ok   '$bad': $err"; fi
done
# A motion that must invert with one sub-step per step: everything is
# written, then exit 3 with a message naming the step and the count.
err="$("$REMESH" deform "$DATA/cube1k.node" -o "$tmp/inv" --motion twist --steps 1 --max-substeps 1 --prepare none --quiet 2>&1 >/dev/null)"; rc=$?
if [ $rc -ne 3 ] || [ ! -e "$tmp/inv/deform.pvd" ] || [ ! -e "$tmp/inv/step_0001.vtu" ] \
    || ! grep -q "first: step 1" <<<"$err" || ! grep -q "inverted tets" <<<"$err"; then
    echo "FAIL inverting motion with --max-substeps 1: exit $rc: $err"; fail=1
else
    echo "ok   inverting motion with --max-substeps 1: exit 3: $err"
fi
err="$("$REMESH" deform "$DATA/missing.node" -o "$tmp/bad2" 2>&1 >/dev/null)"; rc=$?
[ $rc -eq 2 ] && [ ! -e "$tmp/bad2" ] || { echo "FAIL missing input: exit $rc: $err"; fail=1; }
exit $fail
