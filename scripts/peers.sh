#!/usr/bin/env bash
# The benchmark peers in the build of scripts/bootstrap.sh: installs Embree 3 and OSMesa (Mesa's
# llvmpipe) when missing, reconfigures ./build with -DAVIS_BENCH_PEERS=ON and builds what uses them
# (peers_bench, `avis bench --peers` and their tests in tests/bench/). Run scripts/bootstrap.sh first.
#   BUILD_DIR=dir    the build to extend (default build)
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(libembree-dev libosmesa6-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "peers: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

build="${BUILD_DIR:-build}"
cmake -S . -B "$build" -DAVIS_BENCH_PEERS=ON >/dev/null
cmake --build "$build" -j"$(nproc)" --target avis peers_bench test_peers
