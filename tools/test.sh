#!/usr/bin/env bash
# README test command: install what is missing, build, run every test —
# the release suite (ctest in build/release), then the ASan+UBSan suite
# (tools/sanitize.sh, build/asan) and a short fuzz pass of every fuzz
# target (tools/fuzz.sh, build/fuzz, REMESH_FUZZ_SECONDS each, default 20).
# These two are separate trees built with clang and other flags, so they run
# here after ctest rather than as ctest tests (a test that builds a tree
# would compete with the suite ctest runs in parallel, and rebuild on every
# ctest -R). Arguments go to the release ctest; REMESH_TEST_RELEASE_ONLY=1
# runs only the release suite.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/tools/build.sh"
ctest --test-dir "$here/build/release" --output-on-failure -j "$(nproc)" "$@"
if [ "${REMESH_TEST_RELEASE_ONLY:-0}" = 1 ]; then exit 0; fi
"$here/tools/sanitize.sh"
"$here/tools/fuzz.sh" "${REMESH_FUZZ_SECONDS:-20}"
