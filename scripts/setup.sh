#!/usr/bin/env bash
# One-time set-up on a fresh Debian 12 machine: install every Debian package graincal needs,
# then configure and build. Safe to run again: it skips what is already done.
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  liggghts libliggghts-dev openmpi-bin libopenmpi-dev
  libnlopt-cxx-dev libvtk9-dev libfmt-dev
  libcli11-dev libtomlplusplus-dev nlohmann-json3-dev libeigen3-dev libexpected-dev
  libgtest-dev gnuplot-nox libboost-dev
  clang libclang-rt-14-dev  # scripts/fuzz.sh: libFuzzer, AddressSanitizer, UBSan
  slurm-wlm munge  # scripts/slurm-local.sh: the single-node Slurm of the Slurm executor's test
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  if dpkg-query -W -f='${Status}' python3-paraview 2>/dev/null | grep -q "install ok installed"; then
    echo "setup: python3-paraview is installed; it conflicts with python3-vtk9 (needed by libvtk9-dev)." >&2
    echo "setup: remove paraview/python3-paraview first, or install VTK headers by hand." >&2
    exit 1
  fi
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  echo "setup: installing ${missing[*]}"
  $SUDO apt-get update -q
  # --no-install-recommends: liggghts recommends paraview, which conflicts with libvtk9-dev.
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

BUILD_DIR=${BUILD_DIR:-build}
if [ ! -f "$BUILD_DIR/build.ninja" ]; then
  cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release -DGRAINCAL_WERROR=ON
fi
cmake --build "$BUILD_DIR" -j "$(nproc)"
