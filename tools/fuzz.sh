#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz in build/fuzz (clang; the whole
# library with sanitizer coverage, ASan and UBSan) and runs each for SECONDS
# (default 60), one after the other on one core at the lowest priority.
#
#   tools/fuzz.sh [SECONDS] [TARGET...]   # TARGET: tetgen, medit, vtu, ... (default: all)
#
# Each run starts from a copy of the seed corpus tests/fuzz/corpus/<target>
# (the repository's corpus is never written) and the inputs of past findings
# (tests/data/bad/<target>), with the target's dictionary.
# A finding (crash, sanitizer report, one input taking > FUZZ_TIMEOUT s of
# wall time (default 10; raise it when other work shares the cores, since
# the fuzzers run at the lowest priority), > 2 GB RSS, a single allocation
# > 512 MB) stops that target; its input is kept in
# build/fuzz/findings/ and the script exits 1 after the other targets ran.
# Figures (runs, exec/s, seconds) are printed and appended to
# build/fuzz/fuzz-stats.tsv.
#   tools/fuzz.sh --stats                 # totals per target from build/fuzz/fuzz-stats.tsv
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [ "${1:-}" = "--stats" ]; then
  # Executions per CPU second: libFuzzer's exec/s is per wall second, which
  # on a shared machine says more about the load than about the target.
  printf '%-12s %5s %10s %7s %12s %s\n' target runs execs "CPU s" "execs/CPU s" findings
  awk -F'\t' 'NR > 1 { runs[$2] += $4; cpu[$2] += $6; n[$2]++; if ($7 != "ok") f[$2]++ }
    END { for (t in runs) printf "%-12s %5d %10d %7d %12.0f %d\n", t, n[t], runs[t], cpu[t], cpu[t] ? runs[t] / cpu[t] : 0, f[t] }' \
    "$here/build/fuzz/fuzz-stats.tsv" | sort
  exit 0
fi
seconds=60
if [ $# -gt 0 ] && [[ "$1" =~ ^[0-9]+$ ]]; then seconds="$1"; shift; fi
"$here/tools/install-deps.sh" --fuzz
build="$here/build/fuzz"
CC=clang-14 CXX=clang++-14 cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DREMESH_FUZZ=ON -DREMESH_BUILD_TESTS=OFF -DREMESH_BUILD_BENCH=OFF -DREMESH_BUILD_TOOLS=OFF \
  -DREMESH_BUILD_SIM=ON -DREMESH_PYTHON=OFF >/dev/null
nice -n 15 cmake --build "$build" -j "${FUZZ_JOBS:-2}" --target fuzzers

targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  for f in "$here"/tests/fuzz/fuzz_*.cpp; do
    name="$(basename "$f" .cpp)"; name="${name#fuzz_}"
    [ "$name" = support ] || targets+=("$name")
  done
fi
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
mkdir -p "$build/findings"
stats="$build/fuzz-stats.tsv"
[ -f "$stats" ] || printf 'date\ttarget\tseconds\truns\texec_per_s\tcpu_s\tresult\n' >"$stats"
# One thread: libFuzzer runs one input at a time, and the library's results
# do not depend on the thread count.
export OMP_NUM_THREADS=1
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:allocator_may_return_null=0:${ASAN_OPTIONS:-}"
export LSAN_OPTIONS="suppressions=$here/tests/fuzz/lsan.supp:${LSAN_OPTIONS:-}"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:${UBSAN_OPTIONS:-}"
failed=()
for name in "${targets[@]}"; do
  bin="$build/tests/fuzz/fuzz_$name"
  [ -x "$bin" ] || { echo "fuzz.sh: no target fuzz_$name"; exit 2; }
  corpus="$scratch/corpus/$name" work="$scratch/work/$name"
  mkdir -p "$corpus" "$work"
  cp -r "$here/tests/fuzz/corpus/$name/." "$corpus/"
  # Past findings (tests/data/bad/<target>) seed the run too, read-only:
  # libFuzzer writes new inputs only to the first corpus directory.
  bad=()
  [ -d "$here/tests/data/bad/$name" ] && bad=("$here/tests/data/bad/$name")
  dict=()
  [ -f "$here/tests/fuzz/$name.dict" ] && dict=("-dict=$here/tests/fuzz/$name.dict")
  log="$build/fuzz-$name.log"
  # VTK's reader leaks on some corrupt files (tests/fuzz/lsan.supp); the
  # suppression needs full stacks through VTK, which has no frame pointers.
  unwind=""
  case "$name" in vtu|field_vtu) unwind=":fast_unwind_on_malloc=0" ;; esac
  rc=0
  # The target's scratch files (and any relative path an input names) stay
  # in its own directory.
  (cd "$work" && TMPDIR="$work" ASAN_OPTIONS="$ASAN_OPTIONS$unwind" /usr/bin/time -f '%U %S' -o "$work/time" nice -n 19 "$bin" "${dict[@]}" \
     -max_total_time="$seconds" -timeout="${FUZZ_TIMEOUT:-10}" -rss_limit_mb=2048 -malloc_limit_mb=512 -print_final_stats=1 \
     -artifact_prefix="$build/findings/$name-" "$corpus" "${bad[@]}" >"$log" 2>&1) || rc=$?
  runs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)"
  eps="$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)"
  cpu="$(tail -1 "$work/time" | awk '{printf "%.0f", $1 + $2}' 2>/dev/null || echo '?')"
  result=ok
  if [ $rc -ne 0 ]; then result=FINDING; failed+=("$name"); fi
  printf 'fuzz %-12s %6s s  %9s runs  %6s exec/s  %5s CPU s  %s\n' "$name" "$seconds" "${runs:-?}" "${eps:-?}" "$cpu" "$result"
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$(date -u +%FT%TZ)" "$name" "$seconds" "${runs:-}" "${eps:-}" "$cpu" "$result" >>"$stats"
  if [ $rc -ne 0 ]; then
    grep -E 'ERROR|SUMMARY|fuzz finding|runtime error|Test unit written' "$log" | head -8 | sed 's/^/    /'
    echo "    full log: $log"
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz.sh: findings in ${failed[*]} (inputs in $build/findings/)"
  exit 1
fi
echo "fuzz.sh: ${#targets[@]} targets, ${seconds} s each, no finding"
