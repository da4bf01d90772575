#!/usr/bin/env bash
# ThreadSanitizer run of the test suite: clang + LLVM's libomp
# (GCC's libgomp is not instrumented, so TSan would report its internal
# synchronization as races), build in build/tsan, tests run with 2 threads
# (the OpenMP regions really run in parallel).
#
#   tools/tsan.sh                 # every test (library, CLI, elastic_sim)
#   tools/tsan.sh --unit [TAGS]   # only the unit-test binary (no CLI, no
#                                 # elastic_sim build: ~40 % less to compile),
#                                 # optionally only Catch2 TAGS, e.g.
#                                 # tools/tsan.sh --unit '[parallel],[quality]'
#   tools/tsan.sh --core          # quickest: the mesh core, quality and I/O
#                                 # sources with their tests ([core], [quality],
#                                 # [io], [parallel], [coloring]) linked into one
#                                 # binary, for a loaded machine: every parallel
#                                 # loop of the library except the dynamic scan
# Other arguments go to ctest. Exit status: the tests' (a TSan report fails
# the test: halt_on_error).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/tools/install-deps.sh" --tsan
build="$here/build/tsan"
unit=0 core=0
if [ "${1:-}" = "--unit" ]; then unit=1; shift; fi
if [ "${1:-}" = "--core" ]; then unit=1; core=1; shift; fi
# -O1 keeps TSan runs of the mesh tests tolerable; -g for readable reports.
flags="-fsanitize=thread -g -O1 -fno-omit-frame-pointer"
extra=(-DREMESH_BUILD_BENCH=OFF -DREMESH_PYTHON=OFF)
if [ $unit = 1 ]; then extra+=(-DREMESH_BUILD_SIM=OFF -DREMESH_BUILD_TOOLS=OFF); else extra+=(-DREMESH_BUILD_SIM=ON -DREMESH_BUILD_TOOLS=ON); fi
CC=clang CXX=clang++ cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_FLAGS="$flags" -DCMAKE_CXX_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=thread" -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=thread" \
  "${extra[@]}" >/dev/null
jobs="${TSAN_JOBS:-2}"
if [ $core = 1 ]; then
  lib=(core/tet_mesh core/boundary core/parallel core/mesh_check quality/quality
       quality/mesh_quality geometry/predicates io/mesh_io io/tetgen_io io/text_input io/text_output io/medit_io
       io/vtu_io io/vtk_legacy_io io/vtk_support io/vtk_cells)
  tests=(main support/test_support core/test_parallel core/test_tet_mesh
         core/test_boundary quality/test_mesh_quality quality/test_quality io/test_io)
  objs=()
  for f in "${lib[@]}"; do objs+=("libremesh/CMakeFiles/remesh.dir/src/$f.cpp.o"); done
  for f in "${tests[@]}"; do objs+=("tests/CMakeFiles/remesh_tests.dir/$f.cpp.o"); done
  ninja -C "$build" -j "$jobs" "${objs[@]}"
  # The library's own link line (VTK, GMP, MPFR) from the generated build file.
  libs="$(grep -A12 '^build libremesh/libremesh.so' "$build/build.ninja" | sed -n 's/^ *LINK_LIBRARIES = //p' | head -1)"
  (cd "$build" && clang++ -fsanitize=thread -fopenmp=libomp "${objs[@]}" $libs -o tsan_core_tests)
fi
if [ $core = 1 ]; then
  :
elif [ $unit = 1 ]; then cmake --build "$build" -j "$jobs" --target remesh_tests; else cmake --build "$build" -j "$jobs"; fi
# Archer (libarcher, part of libomp-dev) annotates libomp's barriers and tasks
# for TSan; without it every parallel region would look racy.
archer="$(ls /usr/lib/llvm-*/lib/libarcher.so 2>/dev/null | sort -V | tail -1 || true)"
export OMP_TOOL_LIBRARIES="${archer}"
export OMP_NUM_THREADS="${OMP_NUM_THREADS:-2}"
# Uninstrumented libraries (VTK, GMP) are not analysed.
export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 ignore_noninstrumented_modules=1 ${TSAN_OPTIONS:-}"
# Canary: a clean run means nothing unless TSan, libomp and Archer work
# together here. A deliberate race must be reported, a reduction must not.
cat > "$build/canary.cpp" <<'CPP'
#include <cstdio>
#include <cstring>
int main(int argc, char** argv) {
    long racy = 0, reduced = 0;
    if (argc > 1 && std::strcmp(argv[1], "race") == 0) {
#pragma omp parallel for num_threads(2)
        for (int i = 0; i < 100000; ++i) racy += i;
    }
#pragma omp parallel for num_threads(2) reduction(+ : reduced)
    for (int i = 0; i < 100000; ++i) reduced += i;
    std::printf("%ld %ld\n", racy, reduced);
    return 0;
}
CPP
clang++ -fsanitize=thread -g -O1 -fopenmp=libomp "$build/canary.cpp" -o "$build/canary"
if ! "$build/canary" >/dev/null 2>&1; then echo "tsan.sh: false positive on an OpenMP reduction (is Archer loaded?)"; exit 1; fi
if "$build/canary" race >/dev/null 2>&1; then echo "tsan.sh: TSan missed a deliberate race"; exit 1; fi
echo "tsan.sh: canary ok (race reported, reduction clean; OMP_TOOL_LIBRARIES=$OMP_TOOL_LIBRARIES)"
if [ $core = 1 ]; then
  "$build/tsan_core_tests" "[core],[quality],[io],[parallel],[coloring]"
  exit $?
fi
if [ $unit = 1 ] && [ $# -gt 0 ] && [ "${1:0:1}" = "[" ]; then
  "$build/tests/remesh_tests" "$1"
  exit $?
fi
if [ $unit = 1 ]; then
  "$build/tests/remesh_tests"
  exit $?
fi
ctest --test-dir "$build" --output-on-failure -j "$jobs" --timeout 3000 "$@"
