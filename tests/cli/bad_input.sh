#!/usr/bin/env bash
# Every bad-input case: exit code 2, one error line naming the file (and the
# line where there is one), and no output file left behind.
set -u
REMESH="$1"
DATA="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fail=0

expect_error() {  # name, expected substring, args...
    local name="$1" pattern="$2"
    shift 2
    local err rc
    err="$("$REMESH" "$@" 2>&1 >/dev/null)"
    rc=$?
    if [ $rc -ne 2 ]; then echo "FAIL $name: exit $rc (want 2): $err"; fail=1; return; fi
    if ! grep -qF -- "$pattern" <<<"$err"; then echo "FAIL $name: message '$err' lacks '$pattern'"; fail=1; return; fi
    if [ "$(wc -l <<<"$err")" -gt 2 ]; then echo "FAIL $name: message longer than expected: $err"; fail=1; return; fi
    echo "ok   $name: $err"
}

node() { printf '%s\n' "$@" > "$tmp/$NAME.node"; }
ele() { printf '%s\n' "$@" > "$tmp/$NAME.ele"; }
GOOD_NODE=("5 3 0 0" "0 0 0 0" "1 1 0 0" "2 0 1 0" "3 0.3 0.3 -1" "4 0.3 0.3 1")
GOOD_ELE=("2 4 0" "0 0 1 2 4" "1 0 2 1 3")

NAME=good; node "${GOOD_NODE[@]}"; ele "${GOOD_ELE[@]}"
"$REMESH" quality "$tmp/good.node" >/dev/null || { echo "FAIL good mesh rejected"; fail=1; }

NAME=truncated; node "5 3 0 0" "0 0 0 0" "1 1 0 0"; ele "${GOOD_ELE[@]}"
expect_error truncated-node "truncated.node" quality "$tmp/truncated.node"

NAME=nonnumeric; node "5 3 0 0" "0 0 0 0" "1 1 x 0" "2 0 1 0" "3 0.3 0.3 -1" "4 0.3 0.3 1"; ele "${GOOD_ELE[@]}"
expect_error non-numeric "nonnumeric.node:3" quality "$tmp/nonnumeric.node"

NAME=nan; node "5 3 0 0" "0 0 0 0" "1 1 0 0" "2 0 nan 0" "3 0.3 0.3 -1" "4 0.3 0.3 1"; ele "${GOOD_ELE[@]}"
expect_error nan-coordinate "nan.node:4" quality "$tmp/nan.node"

NAME=inf; node "5 3 0 0" "0 0 0 0" "1 1 0 0" "2 0 inf 0" "3 0.3 0.3 -1" "4 0.3 0.3 1"; ele "${GOOD_ELE[@]}"
expect_error inf-coordinate "inf.node:4" quality "$tmp/inf.node"

NAME=range; node "${GOOD_NODE[@]}"; ele "2 4 0" "0 0 1 2 4" "1 0 2 1 9"
expect_error out-of-range-index "range.ele:3" quality "$tmp/range.node"

NAME=dupnode; node "5 3 0 0" "0 0 0 0" "1 1 0 0" "1 0 1 0" "3 0.3 0.3 -1" "4 0.3 0.3 1"; ele "${GOOD_ELE[@]}"
expect_error duplicate-index "dupnode.node:4" quality "$tmp/dupnode.node"

NAME=count; node "${GOOD_NODE[@]}"; ele "3 4 0" "0 0 1 2 4" "1 0 2 1 3"
expect_error count-mismatch "count.ele" quality "$tmp/count.node"

NAME=empty; node "0 3 0 0"; ele "0 4 0"
expect_error empty-mesh "empty." quality "$tmp/empty.node"

NAME=fold; node "5 3 0 0" "0 0 0 0" "1 1 0 0" "2 0 1 0" "3 0.2 0.2 0.5" "4 0.3 0.3 1"; ele "${GOOD_ELE[@]}"
expect_error fold "fold" quality "$tmp/fold.node"

NAME=degenerate; node "5 3 0 0" "0 0 0 0" "1 1 0 0" "2 0 1 0" "3 0.3 0.3 0" "4 0.3 0.3 1"; ele "${GOOD_ELE[@]}"
expect_error degenerate "degenerate" quality "$tmp/degenerate.node"

NAME=duptet; node "${GOOD_NODE[@]}"; ele "3 4 0" "0 0 1 2 4" "1 0 2 1 3" "2 1 0 2 4"
expect_error duplicate-tet "duplicate tets" quality "$tmp/duptet.node"

expect_error missing-file "nosuchfile" quality "$tmp/nosuchfile.node"
expect_error unknown-extension "mesh.xyz" quality "$tmp/mesh.xyz"

printf 'MeshVersionFormatted 1\nDimension 3\nVertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n' > "$tmp/short.mesh"
expect_error medit-truncated "short.mesh" quality "$tmp/short.mesh"

printf '<?xml version="1.0"?>\n<VTKFile type="UnstructuredGrid"><Unstruct' > "$tmp/broken.vtu"
expect_error vtu-broken "broken.vtu" quality "$tmp/broken.vtu"

# convert: bad input leaves no output; bad output extension is refused up front.
expect_error convert-bad-input "fold.node" convert "$tmp/fold.node" "$tmp/out_fold.vtu"
[ -e "$tmp/out_fold.vtu" ] && { echo "FAIL convert left a partial output"; fail=1; }
expect_error convert-bad-extension "out.abc" convert "$tmp/good.node" "$tmp/out.abc"
expect_error convert-unwritable "nodir" convert "$tmp/good.node" "$tmp/nodir/sub/out.vtu"

# Option values found by fuzzing (tests/fuzz, inputs in tests/data/bad/):
# motions that overflow mid-run and size specs whose mesh-independent parts
# are wrong are refused before anything is read or written.
expect_error motion-overflow "motion parameters too large" deform "$tmp/good.node" -o "$tmp/out_motion" --motion bow --bow-amplitude 1e308 --prepare none
[ -e "$tmp/out_motion" ] && { echo "FAIL deform created its output for a refused motion"; fail=1; }
expect_error twist-overflow "motion parameters too large" deform "$tmp/good.node" -o "$tmp/out_motion" --angle -1.7e308 --prepare none
expect_error size-ramp-equal-coordinates "--size-ramp" improve "$tmp/nosuchfile.node" -o "$tmp/out_ramp.vtu" --size-ramp y:1:2:1:1
expect_error size-point-zero-radius "--size-point" improve "$tmp/nosuchfile.node" -o "$tmp/out_point.vtu" --size-point 0,0,0:0.1:0.2:0
# Mesh files found by fuzzing (or made to resemble its findings: headers
# announcing 10^12 elements): exit 2, and convert writes nothing.
for f in "$DATA"/bad/vtu/*.vtu "$DATA"/bad/medit/*.mesh "$DATA"/bad/vtk_legacy/*.vtk; do
    expect_error "fuzz-$(basename "$f")" "$(basename "$f")" convert "$f" "$tmp/out_bad.vtk"
    [ -e "$tmp/out_bad.vtk" ] && { echo "FAIL convert wrote an output for $f"; fail=1; }
done
# Size and tensor field files found by fuzzing: the file is named, nothing written.
for f in "$DATA"/bad/field_vtu/*.vtu; do
    for flag in --size --tensor; do
        expect_error "fuzz-field$flag-$(basename "$f")" "$(basename "$f")" improve "$tmp/good.node" -o "$tmp/out_field.vtu" "$flag" "$f"
        [ -e "$tmp/out_field.vtu" ] && { echo "FAIL improve wrote an output for $flag $f"; fail=1; }
    done
done

exit $fail
