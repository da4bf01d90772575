#!/usr/bin/env bash
# tools/render_frames.py and tools/plot_steps.py end to end: a 3-step bounce
# run, 2 frames and a plot are rendered; the PNGs must be valid, of the
# requested size and not blank. Bad input must give exit 2 and no traceback.
# Skipped (exit 77) without python3-vtk9 / python3-matplotlib, or without an
# X server (no $DISPLAY and no Xvfb).
#
# Arguments: the binary and data directory the cli/*.sh loop passes (remesh,
# tests/data). elastic-sim is $ELASTIC_SIM (set by tests/CMakeLists.txt),
# else $1 itself if it is elastic-sim, else the build tree's sibling of $1.
set -u
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
PY=/usr/bin/python3
SIM="${ELASTIC_SIM:-}"
if [ -z "$SIM" ]; then
    case "$(basename "${1:-}")" in
        elastic-sim) SIM="$1" ;;
        *) SIM="$(dirname "${1:-.}")/../elastic_sim/elastic-sim" ;;
    esac
fi
[ -x "$SIM" ] || { echo "FAIL elastic-sim not found (tried '$SIM'; set ELASTIC_SIM)"; exit 1; }
"$PY" -c "import vtkmodules.all" 2>/dev/null || { echo "no python3-vtk9: skipped"; exit 77; }
"$PY" -c "import numpy, matplotlib" 2>/dev/null || { echo "no python3-numpy/python3-matplotlib: skipped"; exit 77; }
if [ -z "${DISPLAY:-}" ] && ! command -v Xvfb >/dev/null; then echo "no X server and no Xvfb: skipped"; exit 77; fi

tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
fail=0

"$SIM" run "$root/scenes/bounce.json" -o "$tmp/run" --steps 3 --quiet || { echo "FAIL elastic-sim exit $?"; exit 1; }
"$PY" "$root/tools/render_frames.py" "$tmp/run" -o "$tmp/pics" --frames 0,last --size 640x480 --title "bounce test" \
    || { echo "FAIL render_frames.py exit $?"; fail=1; }
"$PY" "$root/tools/plot_steps.py" "$tmp/run/steps.csv" "$tmp/run" -o "$tmp/steps.png" --labels a,b --size 800x600 \
    || { echo "FAIL plot_steps.py exit $?"; fail=1; }

"$PY" - "$tmp" <<'PY' || fail=1
import struct, sys, zlib
import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.image as mpimg
tmp = sys.argv[1]
bad = 0
def check(path, w, h, min_coloured):
    global bad
    try:
        raw = open(path, "rb").read()
    except OSError as e:
        print("FAIL %s: %s" % (path, e)); bad += 1; return
    if raw[:8] != b"\x89PNG\r\n\x1a\n" or raw[12:16] != b"IHDR":
        print("FAIL %s: not a PNG" % path); bad += 1; return
    pw, ph = struct.unpack(">II", raw[16:24])
    if (pw, ph) != (w, h):
        print("FAIL %s: %dx%d, want %dx%d" % (path, pw, ph, w, h)); bad += 1; return
    if zlib.crc32(raw[12:29]) != struct.unpack(">I", raw[29:33])[0]:
        print("FAIL %s: bad IHDR checksum" % path); bad += 1; return
    a = mpimg.imread(path)[:, :, :3]
    sat = a.max(axis=2) - a.min(axis=2)
    coloured = float((sat > 0.25).mean())
    nonwhite = float((a.min(axis=2) < 0.9).mean())
    if coloured < min_coloured or nonwhite < 0.02:
        print("FAIL %s: looks blank (%.2f%% coloured, %.2f%% non-white pixels)" % (path, 100 * coloured, 100 * nonwhite))
        bad += 1; return
    print("ok   %s: %dx%d, %.1f%% coloured, %.1f%% non-white" % (path.split("/")[-1], pw, ph, 100 * coloured, 100 * nonwhite))
for f in ("frame_0000.png", "frame_0003.png"):
    check("%s/pics/%s" % (tmp, f), 640, 480, 0.03)
check(tmp + "/steps.png", 800, 600, 0.002)
sys.exit(1 if bad else 0)
PY

expect_error() {  # name, expected substring, command...
    local name="$1" pattern="$2"; shift 2
    local err rc
    err="$("$@" 2>&1 >/dev/null)"; rc=$?
    if [ $rc -ne 2 ]; then echo "FAIL $name: exit $rc (want 2): $err"; fail=1; return; fi
    if grep -q Traceback <<<"$err"; then echo "FAIL $name: traceback: $err"; fail=1; return; fi
    if ! grep -qF -- "$pattern" <<<"$err"; then echo "FAIL $name: message '$err' lacks '$pattern'"; fail=1; return; fi
    echo "ok   $name: $err"
}
R=("$PY" "$root/tools/render_frames.py")
P=("$PY" "$root/tools/plot_steps.py")
expect_error render-missing "no such file" "${R[@]}" "$tmp/nothing.pvd" -o "$tmp/x"
expect_error render-frame-range "does not exist" "${R[@]}" "$tmp/run" -o "$tmp/x" --frames 0,99
expect_error render-frame-list "not a frame index" "${R[@]}" "$tmp/run" -o "$tmp/x" --frames 1,b
expect_error render-size "--size" "${R[@]}" "$tmp/run" -o "$tmp/x" --size 12
mkdir -p "$tmp/empty"
expect_error render-no-frames "no .pvd or .vtu" "${R[@]}" "$tmp/empty" -o "$tmp/x"
printf 'step,foo\n0,1\n' > "$tmp/other.csv"
expect_error plot-missing "no such file" "${P[@]}" "$tmp/nothing.csv" -o "$tmp/x.png"
expect_error plot-columns "none of the plotted columns" "${P[@]}" "$tmp/other.csv" -o "$tmp/x.png"
expect_error plot-labels "--labels" "${P[@]}" "$tmp/run/steps.csv" --labels a,b -o "$tmp/x.png"
if [ -e "$tmp/x" ] || [ -e "$tmp/x.png" ]; then echo "FAIL output written on bad input"; fail=1; fi
exit $fail
