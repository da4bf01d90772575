#!/usr/bin/env bash
# remesh-mpi on bad input or options: every rank ends, with one clear error
# line (printed by rank 0), a non-zero exit and no output file; no hang
# (each run under `timeout`).
#   errors.sh MPIEXEC REMESH_MPI DATA_DIR TMP_DIR
set -uo pipefail
mpiexec=$1 remesh_mpi=$2 data=$3 tmp=$4
mkdir -p "$tmp"
rm -f "$tmp"/*
fails=0
expect_error() {  # expect_error N PATTERN ARGS...
    local n=$1 pattern=$2
    shift 2
    timeout 120 "$mpiexec" --oversubscribe --bind-to none -np "$n" "$remesh_mpi" "$@" >"$tmp/out" 2>"$tmp/err"
    local rc=$?
    local lines
    lines=$(grep -c "^remesh-mpi: error: " "$tmp/err")
    if [ $rc = 0 ] || [ $rc = 124 ] || [ "$lines" != 1 ] || ! grep -q -- "$pattern" "$tmp/err"; then
        echo "FAIL: -np $n $* (exit $rc, $lines error lines):"
        cat "$tmp/err"
        fails=$((fails + 1))
    else
        echo "ok: -np $n $*: $(grep '^remesh-mpi: error: ' "$tmp/err")"
    fi
}
expect_error 3 "cannot open\|No such\|not" improve "$tmp/missing.node" -o "$tmp/x.vtu"
printf '3 3 0 0\n0 0 0 0\n1 1 0 0\n' >"$tmp/trunc.node"
printf '1 4 0\n0 0 1 2 3\n' >"$tmp/trunc.ele"
expect_error 2 "trunc.node" improve "$tmp/trunc.node" -o "$tmp/x.vtu"
# One bad piece, read by the last rank only.
cat >"$tmp/bad.pvtu" <<'X'
<?xml version="1.0"?>
<VTKFile type="PUnstructuredGrid"><PUnstructuredGrid>
<Piece Source="good_0.vtu"/><Piece Source="good_1.vtu"/><Piece Source="broken.vtu"/>
</PUnstructuredGrid></VTKFile>
X
"$mpiexec" --oversubscribe --bind-to none -np 2 "$remesh_mpi" improve "$data/cube1k.node" -o "$tmp/good.pvtu" \
    --iterations 1 --no-insertion -q || { echo "FAIL: could not write good.pvtu"; fails=$((fails + 1)); }
echo '<VTKFile type="UnstructuredGrid"><broken' >"$tmp/broken.vtu"
expect_error 3 "rank 2: .*broken.vtu" improve "$tmp/bad.pvtu" -o "$tmp/x.vtu"
expect_error 3 "iterations" improve "$data/cube1k.node" -o "$tmp/x.vtu" --iterations 0
expect_error 2 "min-angle" improve "$data/cube1k.node" -o "$tmp/x.vtu" --min-angle 80
expect_error 2 "extension\|format" improve "$data/cube1k.node" -o "$tmp/x.xyz"
expect_error 2 "hausdorff" improve "$data/cube1k.node" -o "$tmp/x.vtu" --boundary hausdorff
expect_error 2 "not supported" improve "$data/cube1k.node" -o "$tmp/x.vtu" --size 2x
[ -e "$tmp/x.vtu" ] && { echo "FAIL: an output file was written"; fails=$((fails + 1)); }
[ $fails = 0 ] && echo "OK: every bad run ended every rank with one error"
exit $fails
