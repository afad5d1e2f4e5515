#!/usr/bin/env bash
# Proves the README's two commands on a pristine Debian 12 (docs/build_and_ci.md, "A fresh machine"):
#
#   nice -n 19 bash scripts/fresh_machine.sh [DIR]      (as root; DIR default: a new /var/tmp/ofc_fresh.*)
#
# 1. installs debootstrap (by name, here: it is this script's tool, not ofc's dependency);
# 2. bootstraps a bookworm chroot (debootstrap's default variant: Debian's required and important
#    packages, what a minimal installation has; no compiler, no cmake, no git) from the archive this
#    machine's own apt sources name, read at run time (the first `bookworm` source of
#    /etc/apt/sources.list and /etc/apt/sources.list.d/*.{list,sources}; its security suite too);
# 3. clones the repository's HEAD (`git clone --no-local`, committed files only) into DIR/root/ofc;
# 4. inside the chroot, as root, with /proc, /sys, /dev, /dev/pts, /dev/shm and a /run tmpfs
#    mounted: command (2) `bash scripts/test.sh`, then command (1) `bash scripts/run_case_studies.sh`
#    (which finds the packages installed: its own install step then takes a second), each timed;
#    then the opt-in Slurm test `bash scripts/test_slurm.sh` (munged and a one-node Slurm).
# Prints and writes DIR/summary.txt: wall seconds and CPU seconds (user and sys of every process
# the command ran, from bash's `times`: the figure to compare on a loaded machine) of each
# command, its exit status, and ctest's
# passed / skipped / failed counts with the skip reasons. Logs in DIR/*.log. The chroot is left in
# place (unmounted) for inspection; remove it with `rm -rf DIR` once nothing is mounted under it.
# Services are not started by package installation in the chroot (policy-rc.d), so no daemon
# outlives the run; the Slurm test starts and stops its own.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
[ "$(id -u)" -eq 0 ] || { echo "fresh_machine: needs root (debootstrap, chroot, mounts)" >&2; exit 2; }
dir="${1:-$(mktemp -d /var/tmp/ofc_fresh.XXXXXX)}"
mkdir -p "$dir"
dir="$(realpath "$dir")"
root="$dir/root"
log() { echo "fresh_machine: $*" | tee -a "$dir/summary.txt"; }
: > "$dir/summary.txt"

# --- the archive this machine uses -----------------------------------------------------------
# deb822 (.sources: URIs / Suites stanzas) and one-line (.list: "deb URI SUITE COMPONENTS") forms.
sources_of() {  # prints "URI SUITE" for every enabled Debian source of this machine
  local f
  for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
    [ -f "$f" ] || continue
    awk '$1 == "deb" { i = 2; if ($2 ~ /^\[/) { while ($i !~ /\]$/) i++; i++ } print $i, $(i + 1) }' "$f"
  done
  for f in /etc/apt/sources.list.d/*.sources; do
    [ -f "$f" ] || continue
    awk 'function flush() { if (types ~ /(^| )deb( |$)/ && enabled != "no") { n = split(uris, u, " "); m = split(suites, s, " ");
                              for (i = 1; i <= n; i++) for (j = 1; j <= m; j++) print u[i], s[j] } types = uris = suites = ""; enabled = "" }
         /^[ \t]*$/ { flush(); next }
         /^Types:/ { sub(/^Types:[ \t]*/, ""); types = $0 }
         /^URIs:/ { sub(/^URIs:[ \t]*/, ""); uris = $0 }
         /^Suites:/ { sub(/^Suites:[ \t]*/, ""); suites = $0 }
         /^Enabled:/ { sub(/^Enabled:[ \t]*/, ""); enabled = tolower($0) }
         END { flush() }' "$f"
  done
}
mirror="$(sources_of | awk '$2 == "bookworm" { print $1; exit }')"
security="$(sources_of | awk '$2 == "bookworm-security" { print $1; exit }')"
[ -n "$mirror" ] || { echo "fresh_machine: no 'bookworm' source in this machine's apt sources" >&2; exit 2; }
log "archive $mirror (security: ${security:-none}), chroot $root"

# --- debootstrap -------------------------------------------------------------------------------
if ! command -v debootstrap >/dev/null; then
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends debootstrap
fi
mounts=(proc sys dev dev/pts dev/shm run)
unmount_all() {
  local m k
  for ((k = ${#mounts[@]} - 1; k >= 0; k--)); do
    m="$root/${mounts[$k]}"
    mountpoint -q "$m" && umount -R -l "$m" 2>/dev/null || true
  done
}
trap unmount_all EXIT
if [ ! -x "$root/usr/bin/apt-get" ]; then
  t0=$SECONDS
  debootstrap bookworm "$root" "$mirror" > "$dir/debootstrap.log" 2>&1 ||
    { tail -n 20 "$dir/debootstrap.log"; echo "fresh_machine: debootstrap failed" >&2; exit 1; }
  log "debootstrap bookworm: $((SECONDS - t0)) s"
fi
{
  echo "deb $mirror bookworm main"
  echo "deb $mirror bookworm-updates main"
  [ -z "$security" ] || echo "deb $security bookworm-security main"
} > "$root/etc/apt/sources.list"
cp /etc/resolv.conf "$root/etc/resolv.conf" 2>/dev/null || true
cp /etc/hosts "$root/etc/hosts"
hostname > "$root/etc/hostname"
printf '#!/bin/sh\nexit 101\n' > "$root/usr/sbin/policy-rc.d"; chmod +x "$root/usr/sbin/policy-rc.d"

mount -t proc proc "$root/proc"
# /sys with its submounts (--rbind): slurmd needs the cgroup hierarchy under /sys/fs/cgroup,
# which a plain sysfs mount leaves empty (the Slurm test then skipped: "No filesystem mounted on
# /sys/fs/cgroup"); rslave, so that unmounting in the chroot never propagates to the host.
mount --rbind /sys "$root/sys"
mount --make-rslave "$root/sys"
mount --bind /dev "$root/dev"
mount --bind /dev/pts "$root/dev/pts"
mount -t tmpfs -o size=2g tmpfs "$root/dev/shm"
mount -t tmpfs tmpfs "$root/run"

# --- a clean clone of HEAD ---------------------------------------------------------------------
rm -rf "$root/root/ofc"
git clone -q --no-local "$repo" "$root/root/ofc"
head="$(git -C "$root/root/ofc" rev-parse --short HEAD)"
log "cloned $head into /root/ofc"

in_chroot() {  # NAME COMMAND...: runs COMMAND in the clone inside the chroot, timed, logged
  local name=$1; shift
  local t0=$SECONDS rc=0
  chroot "$root" /usr/bin/env -i HOME=/root PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
    LANG=C.UTF-8 TERM=dumb bash -c "cd /root/ofc && { $*; }; rc=\$?; echo \"cpu seconds (user sys of the command's processes): \$(times | tail -n 1)\"; exit \$rc" \
    > "$dir/$name.log" 2>&1 || rc=$?
  log "$name: '$*' exit $rc, $((SECONDS - t0)) s wall, $(grep '^cpu seconds' "$dir/$name.log" | tail -n 1) (log $dir/$name.log)"
  return 0
}
in_chroot test 'bash scripts/test.sh'
summary="$(grep -E 'tests passed|tests failed' "$dir/test.log" | tail -n 1 || true)"
log "ctest: ${summary:-no summary line}"
skipped="$(grep -c -E '\(Skipped\)|\*\*\*Skipped' "$dir/test.log" || true)"
log "ctest: $skipped skipped"
grep -E -A50 '^skipped tests and why:' "$dir/test.log" | sed 's/^/  /' | tee -a "$dir/summary.txt" || true
grep -E '^ *[0-9]+ - .*\((Failed|Timeout|SEGFAULT|Not Run|Subprocess aborted)\)' "$dir/test.log" | sed 's/^/  failed: /' | tee -a "$dir/summary.txt" || true
in_chroot case_studies 'bash scripts/run_case_studies.sh'
grep -E '^== |failed' "$dir/case_studies.log" | tail -n 12 | sed 's/^/  /' | tee -a "$dir/summary.txt" || true
in_chroot slurm 'bash scripts/test_slurm.sh build/ofc'
grep -E 'test_slurm: (PASSED|FAILED|SKIPPED)' "$dir/slurm.log" | sed 's/^/  /' | tee -a "$dir/summary.txt" || true
log "done; chroot kept at $root (unmounted on exit)"
