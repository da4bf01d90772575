#!/usr/bin/env bash
# AddressSanitizer + UndefinedBehaviorSanitizer run of the unit and CLI
# tests: GCC (the release compiler; the command's sources use structured
# bindings in lambdas, which clang 14 rejects), build in build/asan, -O1,
# every report fatal (-fno-sanitize-recover=all, halt_on_error=1). Reports are also written to
# build/asan/reports/, and any report fails the run even where a CLI test
# only looks at messages (a process whose exit status nobody checks).
#
#   tools/sanitize.sh          # the CI selection: every test but those in LEFT_OUT (printed)
#   tools/sanitize.sh --all    # every test, elastic_sim's too (about four times as long)
# Other arguments go to ctest. Exit status: non-zero on a failed test or any report.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
all=0
if [ "${1:-}" = "--all" ]; then all=1; shift; fi
"$here/tools/install-deps.sh"
build="$here/build/asan"
flags="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
CC=gcc CXX=g++ cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g -DNDEBUG" -DCMAKE_CXX_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="$flags" -DCMAKE_SHARED_LINKER_FLAGS="$flags" \
  -DREMESH_BUILD_BENCH=OFF -DREMESH_BUILD_SIM=$([ $all = 1 ] && echo ON || echo OFF) -DREMESH_BUILD_TOOLS=ON \
  -DREMESH_PYTHON=OFF >/dev/null
nice -n 15 cmake --build "$build" -j "${SANITIZE_JOBS:-2}"

# Left out of the CI selection (the release ctest runs all of them; under
# ASan each takes 20-220 s, together three quarters of the suite's time):
#   threads1.remesh_tests   the unit-test binary again on one thread
#   cli.deform_matrix, cli.deform, cli.improve, cli.size, cli.threads,
#   cli.tetstats_agreement  long end-to-end runs of the schedules (their code
#                           runs in the unit tests kept here)
#   cli.time_limit          a 48k-tet run with time and memory bounds of the
#                           release build (ASan's own memory exceeds them)
#   package.install_package builds the examples against an installed copy
#   cli.render and [sim]    elastic_sim is not built (its scene parser is fuzzed)
#   python.*                the Python module is not built (REMESH_PYTHON=OFF): an
#                           ASan extension needs libasan preloaded into the
#                           interpreter, whose own allocations then dominate the
#                           reports; its C++ is the library's, tested here
#   the whole-schedule unit tests named below (improve_mesh on the corpus,
#   size control, resize escape, tensor runs, the dynamic property test)
LEFT_OUT='^(threads1\.remesh_tests|package\.install_package|cli\.(deform_matrix|deform|improve|size|threads|tetstats_agreement|render|time_limit)'
LEFT_OUT+='|every --no switch|DynamicMesher property|the static schedule reaches|size control refines'
LEFT_OUT+='|the resize escape|improve_mesh|on a curved domain|a graded field|angle goals|min_relative_gain'
LEFT_OUT+='|parallel insertion pass|improve with a tensor)'
reports="$build/reports"
rm -rf "$reports"
mkdir -p "$reports"
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:log_path=$reports/asan:${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:log_path=$reports/ubsan:${UBSAN_OPTIONS:-}"
# VTK's own leak on corrupt VTU files (see the file).
export LSAN_OPTIONS="suppressions=$here/tests/fuzz/lsan.supp:${LSAN_OPTIONS:-}"
exclude=()
if [ $all = 0 ]; then
  exclude=(-E "$LEFT_OUT")
  echo "sanitize.sh: left out (tools/sanitize.sh --all runs them):"
  ctest --test-dir "$build" -N "${exclude[@]/-E/-R}" | sed -n 's/^ *Test *#[0-9]*: /  /p'
  echo "  elastic_sim's tests (not built)"
fi
rc=0
nice -n 15 ctest --test-dir "$build" --output-on-failure -j "${SANITIZE_JOBS:-2}" --timeout 1800 "${exclude[@]}" "$@" || rc=$?
if compgen -G "$reports/*" >/dev/null; then
  echo "sanitize.sh: sanitizer reports:"
  for f in "$reports"/*; do echo "--- $f"; head -40 "$f"; done
  rc=1
fi
exit $rc
