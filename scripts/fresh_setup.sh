#!/usr/bin/env bash
# Times the README's first command on a fresh Debian 12: a minimal Debian 12 (debootstrap
# --variant=minbase, bookworm with its updates and security suites) in a folder, a clone of this
# checkout's HEAD in it, then the README's first command run in a chroot, unchanged, as root.
# Prints every line of its output with the seconds since the start, then one summary line: the
# total, and its split into packages and configure (until the first compile), build (until the
# avis target is built) and demo.
#   bash scripts/fresh_setup.sh [DIR]   (as root; DIR default /var/tmp/avis-fresh; the minimal
#                                        system is cached there as bookworm-minbase.tgz)
# Needs network access to deb.debian.org. The machine's other load counts: run it on a quiet one.
set -euo pipefail
cd "$(dirname "$0")/.."
[ "$(id -u)" -eq 0 ] || { echo "fresh_setup: run as root (debootstrap, chroot)" >&2; exit 2; }
dir="${1:-/var/tmp/avis-fresh}"
source scripts/install_missing.sh
install_missing debootstrap git

mkdir -p "$dir"
base="$dir/bookworm-minbase.tgz"
if [ ! -f "$base" ]; then
  rm -rf "$dir/base"
  debootstrap --variant=minbase bookworm "$dir/base" http://deb.debian.org/debian >/dev/null
  tar czf "$base.tmp" -C "$dir/base" . && mv "$base.tmp" "$base"
  rm -rf "$dir/base"
fi

root="$dir/root"
cleanup() { umount -R "$root/proc" "$root/sys" "$root/dev" 2>/dev/null || umount -l -R "$root/sys" "$root/dev" 2>/dev/null || true; }
trap cleanup EXIT
cleanup
rm -rf "$root"
mkdir -p "$root"
tar xzf "$base" -C "$root"
cp /etc/resolv.conf "$root/etc/"
rm -f "$root/etc/apt/sources.list"
cat >"$root/etc/apt/sources.list.d/debian.sources" <<'EOF'
Types: deb
URIs: http://deb.debian.org/debian
Suites: bookworm bookworm-updates
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg

Types: deb
URIs: http://deb.debian.org/debian-security
Suites: bookworm-security
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
EOF
mount -t proc proc "$root/proc"
mount --rbind /sys "$root/sys"
mount --rbind /dev "$root/dev"
git clone -q "$PWD" "$root/root/avis"
git -C "$root/root/avis" checkout -q "$(git rev-parse HEAD)"

# The README's first command: the first line of its first ```sh block.
cmd=$(awk '/^```sh/ {getline; print; exit}' README.md)
echo "fresh_setup: $cmd"
start=$(date +%s.%N)
status=0
chroot "$root" /usr/bin/env -i HOME=/root PATH=/usr/sbin:/usr/bin:/sbin:/bin TERM=dumb \
  /bin/bash -c "cd /root/avis && $cmd" 2>&1 |
  awk -v start="$start" '
    function now(   t) { "date +%s.%N" | getline t; close("date +%s.%N"); return t - start }
    { t = now(); printf "%7.1f  %s\n", t, $0; fflush() }
    /Building CXX/ && !build { build = t }
    /Built target avis$/ { built = t }
    /^avis: rendered/ { demo = t }
    END { printf "fresh_setup: total %.0f s: packages and configure %.0f s, build %.0f s, demo %.1f s\n", t, build, built - build, demo - built > "/dev/stderr" }' ||
  status=$?
[ -s "$root/root/avis/demo.png" ] || { echo "fresh_setup: no demo.png" >&2; status=1; }
exit "$status"
