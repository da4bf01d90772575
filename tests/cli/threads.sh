#!/usr/bin/env bash
# --threads N on every subcommand: the written files and reports are
# byte-identical for 1 and 2 threads (the library is deterministic for any
# thread count), and a bad count is rejected with exit 2.
set -u
REMESH="$1"; DATA="$2"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
fail=0
same() {  # same LABEL FILE1 FILE2
    if cmp -s "$2" "$3"; then echo "ok   $1: identical at 1 and 2 threads"; else echo "FAIL $1: $2 and $3 differ"; fail=1; fi
}
for t in 1 2; do
    "$REMESH" quality --json --threads $t "$DATA/cube1k.node" > "$tmp/q$t.json" || { echo "FAIL quality --threads $t"; fail=1; }
    "$REMESH" convert -q --threads $t "$DATA/octopus.node" "$tmp/c$t.vtu" || { echo "FAIL convert --threads $t"; fail=1; }
    # OMP_NUM_THREADS must not override an explicit --threads, nor change the output.
    OMP_NUM_THREADS=3 "$REMESH" improve -q --threads $t "$DATA/cube1k.node" -o "$tmp/i$t.vtu" ||
        { echo "FAIL improve --threads $t"; fail=1; }
    "$REMESH" deform --quiet --threads $t --prepare none --motion bow --steps 3 --no-vtu "$DATA/ball2k.node" -o "$tmp/d$t" ||
        { echo "FAIL deform --threads $t"; fail=1; }
    cut -d, -f1-7 "$tmp/d$t/steps.csv" > "$tmp/d$t.csv"  # without the seconds column
done
same "quality --json cube1k" "$tmp/q1.json" "$tmp/q2.json"
same "convert octopus" "$tmp/c1.vtu" "$tmp/c2.vtu"
same "improve cube1k" "$tmp/i1.vtu" "$tmp/i2.vtu"
same "deform ball2k (steps.csv)" "$tmp/d1.csv" "$tmp/d2.csv"
# The default (all cores) and OMP_NUM_THREADS=1 give the same output too.
OMP_NUM_THREADS=1 "$REMESH" quality --json "$DATA/cube1k.node" > "$tmp/q_env1.json"
same "quality --json (OMP_NUM_THREADS=1 vs --threads 2)" "$tmp/q_env1.json" "$tmp/q2.json"
for sub in "quality $DATA/cube1k.node" "convert $DATA/cube1k.node $tmp/bad.vtu" "improve $DATA/cube1k.node -o $tmp/bad.vtu"; do
    err="$("$REMESH" $sub --threads -1 2>&1 >/dev/null)"; rc=$?
    if [ $rc -ne 2 ] || [ -e "$tmp/bad.vtu" ]; then echo "FAIL '${sub%% *} --threads -1': exit $rc: $err"; fail=1
    else echo "ok   '${sub%% *} --threads -1' rejected"; fi
done
exit $fail
