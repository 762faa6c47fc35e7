#!/usr/bin/env bash
# Set-up on a fresh Debian 12 machine (as root): installs the Debian packages avis needs that
# are missing, then configures and builds avis in ./build (Release). Safe to run again.
#   BUILD_DIR=dir    build somewhere else          CMAKE_ARGS="..."  extra configure flags
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(build-essential cmake pkg-config libcgal-dev libgmp-dev libmpfr-dev libboost-dev libopenmesh-dev
          libglm-dev catch2 libtbb-dev libcli11-dev nlohmann-json3-dev libpng-dev libcgal-demo)
source scripts/install_missing.sh
install_missing "${packages[@]}"

build="${BUILD_DIR:-build}"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release ${CMAKE_ARGS:-} >/dev/null
cmake --build "$build" -j"$(nproc)"
