#!/usr/bin/env bash
# remesh quality --json agrees with the independent ../shared/tools/tetstats.py
# on min/max dihedral (1e-6 degrees) and tet count for every corpus mesh.
# Skipped (exit 77) when ../shared or numpy is not available.
set -u
REMESH="$1"; DATA="$2"
SHARED="$(cd "$DATA/../../.." && pwd)/shared"
[ -f "$SHARED/tools/tetstats.py" ] || { echo "no ../shared: skipped"; exit 77; }
/usr/bin/python3 -c "import numpy" 2>/dev/null || { echo "no numpy: skipped"; exit 77; }
exec /usr/bin/python3 - "$REMESH" "$SHARED" <<'PY'
import json, subprocess, sys, glob, os
remesh, shared = sys.argv[1], sys.argv[2]
bad = 0
for node in sorted(glob.glob(os.path.join(shared, "meshes", "*.node"))):
    ours = json.loads(subprocess.run([remesh, "quality", "--json", node], check=True, capture_output=True, text=True).stdout)
    ref = json.loads(subprocess.run(["/usr/bin/python3", os.path.join(shared, "tools", "tetstats.py"), node],
                                    check=True, capture_output=True, text=True).stdout)
    dmin = abs(ours["min_dihedral"] - ref["min_dihedral"]); dmax = abs(ours["max_dihedral"] - ref["max_dihedral"])
    ok = ours["tets"] == ref["tets"] and dmin <= 1e-6 and dmax <= 1e-6 and ours["inverted"] == ref["inverted"]
    bad += not ok
    print(("ok  " if ok else "FAIL"), os.path.basename(node), ours["tets"], ref["tets"], "dmin=%.2e dmax=%.2e" % (dmin, dmax))
sys.exit(1 if bad else 0)
PY
