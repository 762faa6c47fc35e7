#!/usr/bin/env bash
# Times the README's first command on a fresh Debian 12: a minimal Debian 12 (debootstrap
# --variant=minbase, bookworm with its updates and security suites) in a folder, a clone of this
# checkout's HEAD in it, then the README's first command run in a chroot, unchanged, as root.
# Prints its output, then one summary line: the total, and its split into packages (until the
# build's CMake cache appears), configure and build (until the avis binary appears) and the demo.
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
# The phases, from what appears in the clone: the build's cache (packages installed, configure
# begins), the avis binary (built), the demo. Polled twice a second.
rm -f "$dir"/t_*
(
  set +e
  seen() { [ -f "$dir/t_$1" ] || { [ -e "$2" ] && echo "$(date +%s.%N)" >"$dir/t_$1"; }; }
  while sleep 0.5; do
    seen configure "$root/root/avis/build/CMakeCache.txt"
    seen built "$root/root/avis/build/cli/avis"
  done
) &
watcher=$!
status=0
chroot "$root" /usr/bin/env -i HOME=/root PATH=/usr/sbin:/usr/bin:/sbin:/bin TERM=dumb \
  /bin/bash -c "cd /root/avis && $cmd" || status=$?
end=$(date +%s.%N)
sleep 0.6
kill "$watcher" 2>/dev/null || true
t() { [ -f "$dir/t_$1" ] && cat "$dir/t_$1" || echo "$end"; }
awk -v s="$start" -v c="$(t configure)" -v b="$(t built)" -v e="$end" 'BEGIN {
  printf "fresh_setup: total %.0f s: packages %.0f s, configure and build %.0f s, demo %.1f s\n", e - s, c - s, b - c, e - b }'
[ -s "$root/root/avis/demo.png" ] || { echo "fresh_setup: no demo.png" >&2; status=1; }
exit "$status"
