#!/usr/bin/env bash
# Writes the texture filter images of the README into docs/img/: the checkerboard plane receding
# to the horizon rendered with each --texture-filter (texture_<filter>.png) and coloured by the
# mip level Williams' filter chooses per pixel (texture_levels.png: level 0 red, 1 orange, 2
# yellow, 3 green, 4 cyan, 5 blue, 6 violet, 7 magenta, 8 white, linear between), and prints the
# quality measurements (bench/texture_bench.cpp) as JSON.
#
#   bash scripts/texture_images.sh        # BUILD_DIR (default build) holds a Release build
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD_DIR" -j2 --target texture_bench >/dev/null
mkdir -p docs/img
"$BUILD_DIR/bench/texture_bench" --size 320x200 --texture 256 --images docs/img --levels-image docs/img/texture_levels.png
