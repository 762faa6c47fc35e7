#!/usr/bin/env bash
# The benchmark peers in the build of scripts/bootstrap.sh: installs Embree 3 and OSMesa (Mesa's
# llvmpipe) when missing, reconfigures ./build with -DAVIS_BENCH_PEERS=ON and builds what uses them
# (peers_bench, `avis bench --peers` and their tests in tests/bench/). Run scripts/bootstrap.sh first.
#   BUILD_DIR=dir    the build to extend (default build)
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(pkg-config libembree-dev libosmesa6-dev)
source scripts/install_missing.sh
install_missing "${packages[@]}"

build="${BUILD_DIR:-build}"
cmake -S . -B "$build" -DAVIS_BENCH_PEERS=ON >/dev/null
cmake --build "$build" -j"$(nproc)" --target avis peers_bench test_peers
