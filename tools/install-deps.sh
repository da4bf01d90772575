#!/usr/bin/env bash
# Installs the Debian 12 packages libremesh needs. Idempotent: a fast no-op
# when everything is present. Used by both README commands and by CI;
# `install-deps.sh --tsan` adds what tools/tsan.sh needs, `--fuzz` what
# tools/fuzz.sh and tools/sanitize.sh need.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev catch2 libcgal-dev libgmp-dev libmpfr-dev libcli11-dev
  libvtk9-dev libbenchmark-dev nlohmann-json3-dev
  python3 python3-numpy python3-vtk9 python3-matplotlib xvfb
  pybind11-dev python3-pybind11 python3-dev python3-scipy python3-meshio python3-pytest
  libopenmpi-dev openmpi-bin libptscotch-dev
)
# tools/tsan.sh builds the tests with clang's ThreadSanitizer and LLVM's
# OpenMP runtime (libomp, with the Archer tool that tells TSan about OpenMP's
# synchronization); CI does not need them.
if [ "${1:-}" = "--tsan" ]; then
  PACKAGES+=(clang libomp-dev)
fi
# tools/fuzz.sh builds libFuzzer targets with clang 14 (libFuzzer and the
# ASan/UBSan runtimes are in libclang-rt-14-dev) and LLVM's OpenMP runtime;
# tools/sanitize.sh uses the same compiler.
if [ "${1:-}" = "--fuzz" ]; then
  PACKAGES+=(clang-14 libclang-rt-14-dev libomp-dev)
fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
