#!/usr/bin/env bash
# Set-up on a fresh Debian 12 machine (as root): installs the Debian packages that are missing, then
# configures and builds avis in ./build (Release). Safe to run again.
#   bash scripts/bootstrap.sh           what rendering needs: the libraries' packages, and the
#                                       `avis` binary only (the README's first command)
#   bash scripts/bootstrap.sh --tests   everything the test suite needs too (OpenMesh for .om
#                                       files, Catch2, pybind11, NumPy, pytest, OpenEXR, Open MPI for the
#                                       scale-out tests, cairo for PDF drawings, rsvg-convert for the SVG
#                                       tests), and every target: the tests, the Python
#                                       module, the benchmarks (the README's second command, CI)
#   BUILD_DIR=dir    build somewhere else          CMAKE_ARGS="..."  extra configure flags
set -euo pipefail
cd "$(dirname "$0")/.."

tests=0
case "${1:-}" in
  "") ;;
  --tests) tests=1 ;;
  *) echo "bootstrap: unknown argument '$1' (expected nothing or --tests)" >&2; exit 2 ;;
esac

packages=(build-essential cmake libcgal-dev libgmp-dev libmpfr-dev libboost-dev libglm-dev
          libtbb-dev libcli11-dev nlohmann-json3-dev libpng-dev)
if [ "$tests" = 1 ]; then
  packages+=(libopenmesh-dev catch2 python3 python3-dev python3-pybind11 python3-numpy python3-pytest libopenexr-dev libopenmpi-dev openmpi-bin
            libcairo2-dev librsvg2-bin)
fi
source scripts/install_missing.sh
install_missing "${packages[@]}"

build="${BUILD_DIR:-build}"
if [ "$tests" = 1 ]; then
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DAVIS_TESTS=ON ${CMAKE_ARGS:-} >/dev/null
  cmake --build "$build" -j"$(nproc)"
else
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DAVIS_TESTS=OFF ${CMAKE_ARGS:-} >/dev/null
  cmake --build "$build" -j"$(nproc)" --target avis
fi
