#!/usr/bin/env bash
# Installs the Debian 12 packages Shotpaint needs, only those missing.
#   scripts/setup.sh build   what building and running the main job needs
#   scripts/setup.sh test    that, plus what the tests drive (PrusaSlicer, FreeCAD, OCCT sample parts)
set -euo pipefail

profile="${1:-build}"
packages=(g++ cmake ninja-build ccache pkg-config python3
          libeigen3-dev libopenmesh-dev nlohmann-json3-dev libcli11-dev libzip-dev libpugixml-dev
          libgtest-dev libgmock-dev libbenchmark-dev
          # OpenCASCADE for STEP/IGES export; its CMake targets link libtbb.so,
          # which libocct-foundation-dev does not pull in.
          libocct-foundation-dev libocct-modeling-data-dev libocct-modeling-algorithms-dev
          libocct-data-exchange-dev libocct-ocaf-dev libtbb-dev
          # CGAL (header-only, with GMP/MPFR) for splitting scanned meshes.
          libcgal-dev
          # The main job's pictures are rendered by POV-Ray (run as a program);
          # the render tests decode PNGs with zlib.
          povray zlib1g-dev
          # Haptic devices (Novint Falcon, SpaceMouse) are driven over libusb.
          libusb-1.0-0-dev
          # The Python module FreeCAD imports: pybind11, Debian's Python, numpy.
          pybind11-dev python3-dev python3-numpy)
if [ "$profile" = test ]; then
  # PrusaSlicer opens our 3MF and FreeCAD our STEP (its GUI under Xvfb);
  # occt-misc ships the real STEP/IGES/BRep parts the CAD tests read
  # (/usr/share/opencascade/data).
  packages+=(prusa-slicer freecad xvfb xauth occt-misc python3-pytest)
elif [ "$profile" != build ]; then
  echo "usage: scripts/setup.sh [build|test]" >&2
  exit 2
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

if [ "$(id -u)" -eq 0 ]; then
  sudo_cmd=()
elif command -v sudo >/dev/null; then
  sudo_cmd=(sudo)
else
  echo "setup: missing packages (${missing[*]}) and not root; install them with apt-get" >&2
  exit 1
fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
