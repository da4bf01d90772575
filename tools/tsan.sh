#!/usr/bin/env bash
# ThreadSanitizer run of the test suite (issue 9): clang + LLVM's libomp
# (GCC's libgomp is not instrumented, so TSan would report its internal
# synchronization as races), build in build/tsan, tests run with 2 threads
# (the OpenMP regions really run in parallel).
#
#   tools/tsan.sh                 # every test (library, CLI, elastic_sim)
#   tools/tsan.sh --unit [TAGS]   # only the unit-test binary (no CLI, no
#                                 # elastic_sim build: ~40 % less to compile),
#                                 # optionally only Catch2 TAGS, e.g.
#                                 # tools/tsan.sh --unit '[parallel],[quality]'
# Other arguments go to ctest. Exit status: the tests' (a TSan report fails
# the test: halt_on_error).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/tools/install-deps.sh" --tsan
build="$here/build/tsan"
unit=0
if [ "${1:-}" = "--unit" ]; then unit=1; shift; fi
# -O1 keeps TSan runs of the mesh tests tolerable; -g for readable reports.
flags="-fsanitize=thread -g -O1 -fno-omit-frame-pointer"
extra=(-DREMESH_BUILD_BENCH=OFF)
if [ $unit = 1 ]; then extra+=(-DREMESH_BUILD_SIM=OFF -DREMESH_BUILD_TOOLS=OFF); else extra+=(-DREMESH_BUILD_SIM=ON -DREMESH_BUILD_TOOLS=ON); fi
CC=clang CXX=clang++ cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_FLAGS="$flags" -DCMAKE_CXX_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=thread" -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=thread" \
  "${extra[@]}" >/dev/null
jobs="${TSAN_JOBS:-2}"
if [ $unit = 1 ]; then cmake --build "$build" -j "$jobs" --target remesh_tests; else cmake --build "$build" -j "$jobs"; fi
# Archer (libarcher, part of libomp-dev) annotates libomp's barriers and tasks
# for TSan; without it every parallel region would look racy.
archer="$(ls /usr/lib/llvm-*/lib/libarcher.so 2>/dev/null | sort -V | tail -1 || true)"
export OMP_TOOL_LIBRARIES="${archer}"
export OMP_NUM_THREADS="${OMP_NUM_THREADS:-2}"
# Uninstrumented libraries (VTK, GMP) are not analysed.
export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 ignore_noninstrumented_modules=1 ${TSAN_OPTIONS:-}"
if [ $unit = 1 ] && [ $# -gt 0 ] && [ "${1:0:1}" = "[" ]; then
  "$build/tests/remesh_tests" "$1"
  exit $?
fi
if [ $unit = 1 ]; then
  "$build/tests/remesh_tests"
  exit $?
fi
ctest --test-dir "$build" --output-on-failure -j "$jobs" --timeout 3000 "$@"
