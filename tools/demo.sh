#!/usr/bin/env bash
# README main command: install what is missing, build, improve a sample mesh
# and report its quality before and after. (When elastic_sim lands this runs
# a simulation scene instead.)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/tools/build.sh"
mkdir -p "$here/out"
in="$here/tests/data/cube1k.node"
out="$here/out/cube1k_improved.vtu"
"$here/build/release/tools/remesh" improve "$in" -o "$out" --stats "$here/out/cube1k_improved.stats.json"
"$here/build/release/tools/remesh" quality "$out" | head -6
echo "improved mesh: $out (open in ParaView); statistics: out/cube1k_improved.stats.json"
