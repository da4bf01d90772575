#!/usr/bin/env bash
# Builds and runs the benchmarks, printing the figures recorded in
# docs/performance.md. Extra arguments go to the benchmark binary, e.g.
#   tools/bench.sh --benchmark_filter=quality
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/tools/build.sh"
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(date -u +%Y-%m-%d)"
OMP_NUM_THREADS="${OMP_NUM_THREADS:-1}" "$here/build/release/bench/remesh_bench" --benchmark_counters_tabular=true "$@"
