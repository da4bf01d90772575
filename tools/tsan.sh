#!/usr/bin/env bash
# ThreadSanitizer run of the test suite (issue 9): clang + LLVM's libomp
# (GCC's libgomp is not instrumented, so TSan would report its internal
# synchronization as races), build in build/tsan, tests run with 2 threads
# (the OpenMP regions really run in parallel). Extra arguments go to ctest,
# e.g.  tools/tsan.sh -R 'parallel|quality'
# Exit status: ctest's (a TSan report makes the test fail: halt_on_error).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/tools/install-deps.sh" --tsan
build="$here/build/tsan"
# -O1 keeps TSan runs of the mesh tests tolerable; -g for readable reports.
flags="-fsanitize=thread -g -O1 -fno-omit-frame-pointer"
CC=clang CXX=clang++ cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_FLAGS="$flags" -DCMAKE_CXX_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=thread" -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=thread" \
  -DREMESH_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" -j "${TSAN_JOBS:-2}"
# Archer (libarcher, part of libomp-dev) annotates libomp's barriers and tasks
# for TSan; without it every parallel region would look racy.
archer="$(ls /usr/lib/llvm-*/lib/libarcher.so 2>/dev/null | sort -V | tail -1 || true)"
export OMP_TOOL_LIBRARIES="${archer}"
export OMP_NUM_THREADS="${OMP_NUM_THREADS:-2}"
# Uninstrumented libraries (VTK, GMP, CGAL's compiled parts) are not analysed.
export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 ignore_noninstrumented_modules=1 ${TSAN_OPTIONS:-}"
ctest --test-dir "$build" --output-on-failure -j "${TSAN_JOBS:-2}" --timeout 3000 "$@"
