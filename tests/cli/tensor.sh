#!/usr/bin/env bash
# Anisotropy (reference ch. 7): remesh quality/improve --tensor with built-in
# fields and a per-vertex tensor file; angles are reported in isotropic space
# (text and --json); bad specs and files exit 2 with a clear message and no
# output file.
set -u
REMESH="$1"; DATA="$2"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
fail=0
PY=/usr/bin/python3

# quality --tensor: isotropic-space angles, and the field named in the JSON.
"$REMESH" quality "$DATA/cube1k.node" --json > "$tmp/iso.json" || { echo "FAIL quality exit $?"; exit 1; }
"$REMESH" quality "$DATA/cube1k.node" --json --tensor stretch:x:3 > "$tmp/aniso.json" \
    || { echo "FAIL quality --tensor exit $?"; exit 1; }
$PY - "$tmp/iso.json" "$tmp/aniso.json" <<'PY' || fail=1
import json, sys
i, a = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
assert "tensor" not in i and a["tensor"] == "stretch x 3", a.get("tensor")
assert a["min_dihedral"] < i["min_dihedral"] and a["max_dihedral"] > i["max_dihedral"], (i, a)
assert a["volume"] == i["volume"] and a["tets"] == i["tets"]  # physical volume
print("ok   quality --tensor --json: %.2f-%.2f deg (isotropic input %.2f-%.2f)" % (
    a["min_dihedral"], a["max_dihedral"], i["min_dihedral"], i["max_dihedral"]))
PY
"$REMESH" quality "$DATA/cube1k.node" --tensor sink:0.5,0.5,0.5 | grep -q "^tensor: sink" \
    || { echo "FAIL quality --tensor text report names the field"; fail=1; }

# A per-vertex tensor file equal to diag(3,1,1) everywhere gives the same angles.
$PY - "$DATA/cube1k.node" "$tmp/e.txt" <<'PY'
import sys
lines = [l.split('#')[0].split() for l in open(sys.argv[1])]
lines = [l for l in lines if l]
with open(sys.argv[2], "w") as f:
    f.write("# XX YY ZZ XY YZ XZ\n")
    for i in range(int(lines[0][0])):
        f.write("3 1 1 0 0 0\n")
PY
"$REMESH" quality "$DATA/cube1k.node" --json --tensor "$tmp/e.txt" > "$tmp/file.json" \
    || { echo "FAIL quality --tensor FILE exit $?"; fail=1; }
$PY - "$tmp/aniso.json" "$tmp/file.json" <<'PY' || fail=1
import json, sys
a, f = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
assert abs(a["min_dihedral"] - f["min_dihedral"]) < 1e-9 and abs(a["max_dihedral"] - f["max_dihedral"]) < 1e-9, (a, f)
print("ok   quality --tensor FILE matches stretch:x:3")
PY

# improve --tensor (a varying field, quality only): valid output, stats name the field.
"$REMESH" improve "$DATA/rand1.node" -o "$tmp/out.vtu" --tensor swirl:0.5,0.5,0.5 --no-tensor-sizes \
    --max-angle 179 --stats "$tmp/run.json" -q || { echo "FAIL improve --tensor exit $?"; fail=1; }
"$REMESH" quality "$tmp/out.vtu" --json --tensor swirl:0.5,0.5,0.5 > "$tmp/out.json" || fail=1
$PY - "$tmp/run.json" "$tmp/out.json" <<'PY' || fail=1
import json, sys
r, q = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
assert r["tensor"].startswith("swirl"), r.get("tensor")
assert "size" not in r  # --no-tensor-sizes: no size control
assert q["inverted"] == 0
assert r["after"]["min_dihedral"] > r["before"]["min_dihedral"], r
assert abs(q["min_dihedral"] - r["after"]["min_dihedral"]) < 1e-9, (q["min_dihedral"], r["after"])
print("ok   improve --tensor swirl: %.2f-%.2f -> %.2f-%.2f deg (isotropic space)" % (
    r["before"]["min_dihedral"], r["before"]["max_dihedral"], r["after"]["min_dihedral"], r["after"]["max_dihedral"]))
PY

# Bad specs and files: exit 2, the problem named, no output file.
printf '1 1 1 0 0\n' > "$tmp/five.txt"
printf '1 1 1 0 0 0\n' > "$tmp/one.txt"
$PY - "$DATA/rand1.node" "$tmp/neg.txt" <<'PY'
import sys
n = int(open(sys.argv[1]).readline().split()[0])
with open(sys.argv[2], "w") as f:
    for i in range(n):
        f.write("1 1 1 0 0 0\n" if i != 4 else "1 -2 1 0 0 0\n")
PY
check_bad() {  # command, expected-substring, args...
    local cmd="$1" want="$2"; shift 2
    rm -f "$tmp/bad.vtu"
    if [ "$cmd" = improve ]; then
        err="$("$REMESH" improve "$DATA/rand1.node" -o "$tmp/bad.vtu" "$@" 2>&1 >/dev/null)"; rc=$?
    else
        err="$("$REMESH" quality "$DATA/rand1.node" "$@" 2>&1 >/dev/null)"; rc=$?
    fi
    if [ $rc -ne 2 ] || [ -e "$tmp/bad.vtu" ] || [[ "$err" != *"$want"* ]] || [ "$(wc -l <<<"$err")" -gt 1 ]; then
        echo "FAIL $cmd '$*': exit $rc: $err (wanted '$want')"; fail=1
    else
        echo "ok   $cmd '$*': $err"
    fi
}
check_bad improve "axis must be x, y or z" --tensor stretch:w:3
check_bad improve "factor must be positive" --tensor stretch:x:0
check_bad improve "expected stretch:AXIS:S" --tensor stretch:x
check_bad improve "is not a number" --tensor stretch:x:big
check_bad improve "the center must be X,Y,Z" --tensor sink:1,2
check_bad improve "'along' or 'normal'" --tensor sine:up
check_bad improve "not positive definite" --tensor matrix:1,1,-1,0,0,0
check_bad improve "neither a built-in field nor an existing file" --tensor nosuchfield
check_bad improve "five.txt:1:" --tensor "$tmp/five.txt"
check_bad improve "expected 308" --tensor "$tmp/one.txt"
check_bad improve "neg.txt:5:" --tensor "$tmp/neg.txt"
check_bad improve "needs --tensor" --no-tensor-sizes
check_bad quality "axis must be x, y or z" --tensor stretch:q:2
check_bad quality "neither a built-in field" --tensor nosuchfield
exit $fail
