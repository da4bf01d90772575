#!/usr/bin/env bash
# README main command: install what is missing, build, run the crush scene
# (elastic_sim with dynamic remeshing) into out/crush/, render pictures and
# plots, and say where everything is.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/tools/build.sh"
out="$here/out/crush"
rm -rf "$out"
"$here/build/release/elastic_sim/elastic-sim" run "$here/scenes/crush.json" -o "$out"
pictures=""
if /usr/bin/python3 -c "import vtk, matplotlib" 2>/dev/null; then
    /usr/bin/python3 "$here/tools/render_frames.py" "$out" -o "$out/pictures" --frames 0,100,150,180,300 -q \
        && /usr/bin/python3 "$here/tools/plot_steps.py" "$out/steps.csv" -o "$out/pictures/steps.png" \
        && pictures="$out/pictures/ (frame_*.png, steps.png)"
fi
echo
echo "ParaView collection: $out/crush.pvd"
echo "per-step CSV:        $out/steps.csv   (summary: $out/summary.json)"
[ -n "$pictures" ] && echo "pictures:            $pictures" || echo "pictures: skipped (python3-vtk9 / python3-matplotlib missing)"
