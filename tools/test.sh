#!/usr/bin/env bash
# README test command: install what is missing, build, run every test.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/tools/build.sh"
ctest --test-dir "$here/build/release" --output-on-failure -j "$(nproc)" "$@"
