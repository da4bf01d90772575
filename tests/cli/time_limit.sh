#!/usr/bin/env bash
# Long passes honour --time-limit and SIGINT, and improve's memory stays
# within its documented bound per tet (docs/reliability.md), on a jittered
# grid of 48,000 tets (tools/jittered_grid.py), whose contraction pass runs
# from about 1 s to well past 4 s: the limit and the signal land inside it.
set -u
REMESH="$1"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
fail=0
/usr/bin/python3 "$here/tools/jittered_grid.py" 20 "$tmp/g" >/dev/null || { echo "FAIL cannot generate the grid"; exit 1; }

# 1. --time-limit 4: the library's own time (--stats "seconds") ends within
#    0.5 s of the limit; peak RSS at most 25 MB + 1 KB per input tet.
/usr/bin/time -f %M -o "$tmp/rss" "$REMESH" improve "$tmp/g.node" -o "$tmp/out.vtu" --time-limit 4 \
    --stats "$tmp/s.json" --threads 1 --quiet || { echo "FAIL improve --time-limit exit $?"; fail=1; }
/usr/bin/python3 - "$tmp/s.json" "$tmp/rss" <<'PY' || fail=1
import json, sys
s = json.load(open(sys.argv[1]))
rss = int(open(sys.argv[2]).read().split()[-1]) * 1024
tets = s["before"]["tets"]
assert s["stop_reason"] == "time limit reached", s["stop_reason"]
assert s["seconds"] <= 4.5, "ran %.2f s with --time-limit 4" % s["seconds"]
bound = 25e6 + 1000 * tets
assert rss <= bound, "peak RSS %.1f MB > %.1f MB (25 MB + 1 KB per tet)" % (rss / 1e6, bound / 1e6)
print("ok   time-limit: %.2f s of 4 s (passes: %s), peak RSS %.1f MB = %.0f B/tet above 25 MB" % (
    s["seconds"], ", ".join("%s to %.1f s" % (p["name"], p["elapsed"]) for p in s["passes"]),
    rss / 1e6, max(0, rss - 25e6) / tets))
PY

# 2. SIGINT 4 s into an unlimited run: exit 130 within 2 s, no output.
"$REMESH" improve "$tmp/g.node" -o "$tmp/int.vtu" --threads 1 --quiet 2>"$tmp/err" &
pid=$!
sleep 4
if kill -0 $pid 2>/dev/null; then
    t0=$(date +%s.%N)
    kill -INT $pid
    wait $pid; rc=$?
    t1=$(date +%s.%N)
    took=$(/usr/bin/python3 -c "print('%.2f' % ($t1 - $t0))")
    if [ $rc -ne 130 ]; then echo "FAIL sigint: exit $rc (want 130): $(cat "$tmp/err")"; fail=1
    elif /usr/bin/python3 -c "import sys; sys.exit(0 if $took <= 2 else 1)"; then echo "ok   sigint: exit 130 after ${took} s"
    else echo "FAIL sigint: exit took ${took} s"; fail=1; fi
    [ -e "$tmp/int.vtu" ] && { echo "FAIL sigint: wrote int.vtu"; fail=1; }
else
    wait $pid; echo "FAIL sigint: improve finished within 4 s (exit $?)"; fail=1
fi
exit $fail
