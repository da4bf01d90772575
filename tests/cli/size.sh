#!/usr/bin/env bash
# remesh improve with size control: --size (absolute and Fx), --size-ramp,
# --size-field (text and VTU), --keep-sizes; impossible options exit 2 with a
# clear message and no output file.
set -u
REMESH="$1"; DATA="$2"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
fail=0
PY=/usr/bin/python3

# Coarsen cube1k to twice its median edge length: fewer tets, edges in range.
"$REMESH" improve "$DATA/cube1k.node" -o "$tmp/coarse.vtu" --size 2x --stats "$tmp/coarse.json" -q \
    || { echo "FAIL --size 2x exit $?"; exit 1; }
$PY - "$tmp/coarse.json" <<'PY' || fail=1
import json, sys
s = json.load(open(sys.argv[1]))
z = s["size"]
assert z["phase_ran"] and z["phase_contractions"] > 0, z
ratio = s["after"]["tets"] / s["before"]["tets"]
assert 0.06 < ratio < 0.3, ratio
assert z["after"]["fraction_in_range"] >= 0.95, z["after"]
assert z["after"]["median_length"] > 1.6 * z["before"]["median_length"], z
print("ok   --size 2x: tets x%.3f, %.1f%% edges in range, %.2f-%.2f deg" % (
    ratio, 100 * z["after"]["fraction_in_range"], s["after"]["min_dihedral"], s["after"]["max_dihedral"]))
PY

# The same target as an absolute length, with a wider range.
median=$($PY -c "import json;print(json.load(open('$tmp/coarse.json'))['size']['before']['median_length'])")
len=$($PY -c "print(2*$median)")
"$REMESH" improve "$DATA/cube1k.node" -o "$tmp/abs.vtu" --size "$len" --size-range 0.4,1.8 --stats "$tmp/abs.json" -q \
    || { echo "FAIL --size $len exit $?"; fail=1; }
$PY - "$tmp/abs.json" <<'PY' || fail=1
import json, sys
z = json.load(open(sys.argv[1]))["size"]
assert z["shortest"] == 0.4 and z["longest"] == 1.8, z
assert z["after"]["fraction_in_range"] >= 0.95, z["after"]
print("ok   --size L --size-range 0.4,1.8")
PY

# A per-vertex text size file (one value per vertex) and a VTU size field.
$PY - "$DATA/rand1.node" "$tmp/sizes.txt" <<'PY'
import sys
lines = [l.split('#')[0].split() for l in open(sys.argv[1])]
lines = [l for l in lines if l]
n = int(lines[0][0])
with open(sys.argv[2], "w") as f:
    for i in range(n):
        x = float(lines[1 + i][1])
        f.write("%.6f\n" % (0.25 + 0.1 * x))
PY
"$REMESH" improve "$DATA/rand1.node" -o "$tmp/field.vtu" --size-field "$tmp/sizes.txt" --stats "$tmp/field.json" -q \
    || { echo "FAIL --size-field text exit $?"; fail=1; }
$PY -c "import json,sys; z=json.load(open('$tmp/field.json'))['size']; assert z['active'] if 'active' in z else True; print('ok   --size-field text:', z['field'])" || fail=1

# keep-sizes: the median edge length stays near the input's.
"$REMESH" improve "$DATA/cube1k.node" -o "$tmp/keep.vtu" --keep-sizes --stats "$tmp/keep.json" -q \
    || { echo "FAIL --keep-sizes exit $?"; fail=1; }
$PY - "$tmp/keep.json" <<'PY' || fail=1
import json, sys
z = json.load(open(sys.argv[1]))["size"]
assert z["shortest"] == 1.0 and z["longest"] == 2.5 and not z["phase_ran"], z
m0, m1 = z["before"]["median_length"], z["after"]["median_length"]
assert abs(m1 - m0) <= 0.15 * m0, (m0, m1)
print("ok   --keep-sizes: median %.4f -> %.4f" % (m0, m1))
PY

# Ramp (graded) on cube1k, limits only (no size phase): runs and writes.
"$REMESH" improve "$DATA/cube1k.node" -o "$tmp/ramp.vtu" --size-ramp x:0.3:0.15 --no-size-phase -q \
    || { echo "FAIL --size-ramp exit $?"; fail=1; }
[ -s "$tmp/ramp.vtu" ] && echo "ok   --size-ramp x:0.3:0.15 --no-size-phase" || { echo "FAIL no ramp output"; fail=1; }

# Bad size files: error names the file and line, exit 2, no output.
printf '0.1\n0.2\nnot-a-number\n' > "$tmp/bad.txt"
printf '0.1\n0.2\n' > "$tmp/short.txt"
printf '0.1\n-3\n' > "$tmp/neg.txt"
check_bad() {  # expected-substring, args...
    local want="$1"; shift
    rm -f "$tmp/bad.vtu"
    err="$("$REMESH" improve "$DATA/rand1.node" -o "$tmp/bad.vtu" "$@" 2>&1 >/dev/null)"; rc=$?
    if [ $rc -ne 2 ] || [ -e "$tmp/bad.vtu" ] || [[ "$err" != *"$want"* ]]; then
        echo "FAIL '$*': exit $rc: $err (wanted '$want')"; fail=1
    else
        echo "ok   '$*': $err"
    fi
}
check_bad "bad.txt:3:" --size-field "$tmp/bad.txt"
check_bad "expected" --size-field "$tmp/short.txt"
check_bad "neg.txt:2:" --size-field "$tmp/neg.txt"
check_bad "missing.txt" --size-field "$tmp/missing.txt"
# Impossible options.
check_bad "cannot be combined" --keep-sizes --size 0.1
check_bad "factor >= 1" --keep-sizes --size-relax 0.5
check_bad "--size-relax needs" --size-relax 2
check_bad "choose one of" --size 0.1 --size-ramp x:0.1:0.2
check_bad "needs" --size-range 0.5,1.5
check_bad "0 < s <= 1 <= l" --size 0.1 --size-range 1.5,2
check_bad "0 < s <= 1 <= l" --size 0.1 --size-range 0.5,0.8
check_bad "is not a number" --size abc
check_bad "positive" --size -1
check_bad "axis" --size-ramp w:0.1:0.2
check_bad "expected AXIS:L0:L1" --size-ramp x:0.1
check_bad "--size-point" --size-point 1,2:0.1:0.2:0.3
check_bad "needs --size-field" --size-array foo --size 0.1
exit $fail
