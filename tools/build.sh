#!/usr/bin/env bash
# Installs missing dependencies, then configures and builds the release tree
# in build/release (incremental on later runs).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/tools/install-deps.sh"
cmake -S "$here" -B "$here/build/release" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$here/build/release" -j "$(nproc)"
