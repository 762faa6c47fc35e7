#!/usr/bin/env bash
# Set-up on a fresh Debian 12 machine (as root): installs the Debian packages avis needs that
# are missing, then configures and builds avis in ./build (Release). Safe to run again.
#   BUILD_DIR=dir    build somewhere else          CMAKE_ARGS="..."  extra configure flags
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(build-essential cmake pkg-config libcgal-dev libgmp-dev libmpfr-dev libboost-dev libopenmesh-dev
          libglm-dev catch2 libtbb-dev libcli11-dev nlohmann-json3-dev libpng-dev libcgal-demo)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "bootstrap: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

build="${BUILD_DIR:-build}"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release ${CMAKE_ARGS:-} >/dev/null
cmake --build "$build" -j"$(nproc)"
