#!/usr/bin/env bash
# The README's remesh-mpi example, run as written there (its mpirun line,
# with the build tree and the test data of this checkout): on this 2-core
# machine with 4 ranks, which is what --oversubscribe is for.
#   readme_example.sh README MPIEXEC REMESH_MPI DATA_DIR OUT_DIR
set -euo pipefail
readme=$1 mpiexec=$2 remesh_mpi=$3 data=$4 out=$5
line=$(grep -m1 '^mpirun .*remesh-mpi improve' "$readme") || { echo "FAIL: no remesh-mpi example in $readme"; exit 1; }
read -r -a words <<< "$line"
words[0]=$mpiexec
for i in "${!words[@]}"; do
    case ${words[$i]} in
        build/release/tools/remesh-mpi) words[$i]=$remesh_mpi ;;
        tests/data/*) words[$i]=$data/${words[$i]#tests/data/} ;;
    esac
done
mkdir -p "$out"
cd "$out"
rm -f out.pvtu out_*.vtu
"${words[@]}"
test -f out.pvtu || { echo "FAIL: no out.pvtu"; exit 1; }
np=$(grep -o -- '-np [0-9]*' <<< "$line" | cut -d' ' -f2)
test "$(grep -c '<Piece ' out.pvtu)" = "$np" || { echo "FAIL: out.pvtu does not list $np pieces"; exit 1; }
for ((r = 0; r < np; r++)); do test -s "out_$r.vtu" || { echo "FAIL: piece out_$r.vtu missing"; exit 1; }; done
echo "OK: the README's example on $np ranks"
