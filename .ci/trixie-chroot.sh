#!/usr/bin/env bash
# Build (once) a Debian 13 chroot with FreeCAD 1.0 for the second test run.
# Idempotent: a finished chroot is marked by $ROOT/.freecad-harmonic-ready.
set -euo pipefail
ROOT=${FH_TRIXIE_ROOT:-/var/cache/freecad-harmonic/trixie}
# the Python packages the tests need inside the chroot (added to a chroot built before)
PKGS="freecad xvfb xauth git freecad-python3 python3-scipy python3-pytest python3-hypothesis python3-matplotlib python3-shapely python3-ezdxf python3-dask python3-distributed"
if [ -f "$ROOT/.freecad-harmonic-ready" ]; then
  missing=$(chroot "$ROOT" /bin/sh -c "for p in $PKGS; do dpkg -s \$p >/dev/null 2>&1 || echo \$p; done" | tr "\n" " ")
  if [ -n "$missing" ]; then
    mountpoint -q "$ROOT/proc" || mount -t proc proc "$ROOT/proc"
    chroot "$ROOT" /bin/sh -c "apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $missing"
  fi
  echo "chroot ready: $ROOT"; exit 0
fi
command -v debootstrap >/dev/null || { apt-get update -qq; DEBIAN_FRONTEND=noninteractive apt-get install -y -qq debootstrap; }
rm -rf "$ROOT"; mkdir -p "$ROOT"
debootstrap --variant=minbase trixie "$ROOT" http://deb.debian.org/debian
mountpoint -q "$ROOT/proc" || mount -t proc proc "$ROOT/proc"
chroot "$ROOT" /bin/sh -c "apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $PKGS"
touch "$ROOT/.freecad-harmonic-ready"
echo "chroot built: $ROOT"
