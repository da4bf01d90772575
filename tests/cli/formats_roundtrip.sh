#!/usr/bin/env bash
# remesh convert through every format and back: the quality report (counts,
# angles) must be identical to the input's.
set -eu
REMESH="$1"; DATA="$2"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
ref="$("$REMESH" quality --json "$DATA/cube1k.node")"
for ext in mesh vtu vtk node; do
    "$REMESH" convert -q "$DATA/cube1k.node" "$tmp/a.$ext"
    "$REMESH" convert -q "$tmp/a.$ext" "$tmp/b.vtu"
    got="$("$REMESH" quality --json "$tmp/b.vtu")"
    if [ "$got" != "$ref" ]; then echo "FAIL round trip through .$ext changed the mesh"; echo "$ref"; echo "$got"; exit 1; fi
    echo "ok   .$ext"
done
