#!/usr/bin/env bash
# remesh improve end to end: output valid and better, stats JSON written,
# bad options rejected with exit 2 and no output file.
set -u
REMESH="$1"; DATA="$2"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
fail=0
"$REMESH" improve "$DATA/rand1.node" -o "$tmp/out.vtu" --stats "$tmp/s.json" -q || { echo "FAIL improve exit $?"; exit 1; }
/usr/bin/python3 - "$REMESH" "$DATA/rand1.node" "$tmp/out.vtu" "$tmp/s.json" <<'PY' || fail=1
import json, subprocess, sys
remesh, src, out, stats = sys.argv[1:]
q = lambda p: json.loads(subprocess.run([remesh, "quality", "--json", p], check=True, capture_output=True, text=True).stdout)
a, b, s = q(src), q(out), json.load(open(stats))
assert b["inverted"] == 0, "inverted tets in output"
assert b["min_dihedral"] > a["min_dihedral"] + 10 and b["max_dihedral"] < a["max_dihedral"] - 10, (a, b)
assert abs(b["volume"] - a["volume"]) <= 1e-10 * a["volume"], "volume changed"
assert s["quality_regressions"] == 0 and s["passes"], "bad stats"
assert abs(s["after"]["min_dihedral"] - b["min_dihedral"]) < 1e-9, "stats disagree with the written mesh"
# The process's memory: the private peak leaves out the libraries' clean pages
# (equal to the resident peak where /proc/self/smaps_rollup is missing).
assert 0 < s["peak_private_mib"] <= s["peak_rss_mib"], "bad memory figures"
print("ok   improve rand1: %.2f-%.2f -> %.2f-%.2f" % (a["min_dihedral"], a["max_dihedral"], b["min_dihedral"], b["max_dihedral"]))
PY
# --seed: the same seed writes the same file; another seed another (valid) mesh.
for sd in 5 5 9; do
    "$REMESH" improve "$DATA/rand1.node" -o "$tmp/seed_$sd.$RANDOM.vtu" --seed $sd -q || { echo "FAIL --seed $sd exit $?"; fail=1; }
done
set -- "$tmp"/seed_5.*.vtu
if cmp -s "$1" "$2"; then echo "ok   --seed 5 twice: identical files"; else echo "FAIL --seed 5 twice differ"; fail=1; fi
if cmp -s "$1" "$tmp"/seed_9.*.vtu; then echo "FAIL --seed 9 wrote the same mesh as --seed 5"; fail=1; else echo "ok   --seed 9 differs"; fi
for bad in "--boundary sideways" "--measure nope" "--min-angle 95" "--time-limit -1" "--seed -3" \
           "--passes sometimes" "--parallel-passes --passes sequential"; do
    err="$("$REMESH" improve "$DATA/rand1.node" -o "$tmp/bad.vtu" $bad 2>&1 >/dev/null)"; rc=$?
    if [ $rc -ne 2 ] || [ -e "$tmp/bad.vtu" ]; then echo "FAIL '$bad': exit $rc: $err"; fail=1; else echo "ok   '$bad': $err"; fi
done
exit $fail
