#!/usr/bin/env bash
# One distributed run checked against the single-process one (registered by
# tests/distributed/CMakeLists.txt for cube10k and bunny_q, N = 1..4):
#   improve_mesh.sh MPIEXEC REMESH_MPI COMPARE N INPUT SINGLE OUT_DIR [remesh-mpi options]
# The gathered output must pass remesh_distributed_compare (consistency,
# exact boundary, volume, no duplicate or missing vertex, quality within 1°
# of SINGLE); the .pvtu output of the same run must hold the same mesh.
set -euo pipefail
mpiexec=$1 remesh_mpi=$2 compare=$3 n=$4 input=$5 single=$6 out=$7
shift 7
mkdir -p "$out"
rm -f "$out"/run_"$n"*
"$mpiexec" --oversubscribe --bind-to none -np "$n" "$remesh_mpi" improve "$input" -o "$out/run_$n.vtu" \
    --stats "$out/run_$n.json" "$@"
"$compare" "$input" "$single" "$out/run_$n.vtu"
# Every rank reports its memory: the private peak leaves out the libraries' clean pages.
/usr/bin/python3 - "$out/run_$n.json" "$n" <<'PY'
import json, sys
d, n = json.load(open(sys.argv[1])), int(sys.argv[2])
rss, private = d["peak_rss_mib"], d["peak_private_mib"]
assert len(rss) == n == len(private) and all(0 < p <= r for p, r in zip(private, rss)), (rss, private)
PY
# The pieces: read back by the driver (one piece per rank) and gathered.
"$mpiexec" --oversubscribe --bind-to none -np "$n" "$remesh_mpi" improve "$out/run_$n.vtu" -o "$out/run_${n}_pieces.pvtu" \
    --iterations 1 --no-smoothing --no-edge-removal --no-face-removal --no-contraction --no-insertion -q
test "$(grep -c '<Piece ' "$out/run_${n}_pieces.pvtu")" = "$n"
"$mpiexec" --oversubscribe --bind-to none -np "$n" "$remesh_mpi" improve "$out/run_${n}_pieces.pvtu" -o "$out/run_${n}_back.vtu" \
    --iterations 1 --no-smoothing --no-edge-removal --no-face-removal --no-contraction --no-insertion -q
"$compare" "$input" "$single" "$out/run_${n}_back.vtu"
echo "OK: $(basename "$input") on $n ranks"
