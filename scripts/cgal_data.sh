#!/usr/bin/env bash
# Prints the directory of libcgal-demo's meshes (*.off ...), installing the package when missing and
# unpacking its tarball
# (/usr/share/doc/libcgal-dev/data.tar.gz) once into ${XDG_CACHE_HOME:-~/.cache}/avis/cgal-data:
# the directory `avis bench` reads by default.    M=$(bash scripts/cgal_data.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
tarball=/usr/share/doc/libcgal-dev/data.tar.gz
root="${XDG_CACHE_HOME:-$HOME/.cache}/avis/cgal-data"
if [ ! -d "$root/data/meshes" ]; then
  if [ ! -f "$tarball" ]; then
    source scripts/install_missing.sh
    install_missing libcgal-demo >&2
  fi
  [ -f "$tarball" ] || { echo "cgal_data: $tarball is missing (apt-get install libcgal-demo)" >&2; exit 1; }
  tmp="$root.tmp$$"
  mkdir -p "$tmp"
  echo "cgal_data: unpacking libcgal-demo's meshes into $root (once)" >&2
  tar xzf "$tarball" -C "$tmp" data/meshes
  mv -T "$tmp" "$root" 2>/dev/null || rm -rf "$tmp"  # another run may have put it there first
fi
echo "$root/data/meshes"
