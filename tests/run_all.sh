#!/usr/bin/env bash
# The whole test suite: the core and FreeCAD 0.20 tests on the host's Debian
# /usr/bin/python3, then the same suite on FreeCAD 1.0 in the Debian 13 chroot
# (skipped with a message when the chroot has not been built: .ci/trixie-chroot.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=${FH_TRIXIE_ROOT:-/var/cache/freecad-harmonic/trixie}
echo "== host: Debian 12, FreeCAD 0.20 =="
/usr/bin/python3 -m pytest -q -rs -p no:cacheprovider tests
if [ -f "$ROOT/.freecad-harmonic-ready" ]; then
  echo "== chroot: Debian 13, FreeCAD 1.0 =="
  mountpoint -q "$ROOT/proc" || mount -t proc proc "$ROOT/proc"
  rm -rf "$ROOT/work/freecad-harmonic"; mkdir -p "$ROOT/work"
  cp -a . "$ROOT/work/freecad-harmonic"
  chroot "$ROOT" /bin/sh -c 'cd /work/freecad-harmonic && python3 -m pytest -q -rs -p no:cacheprovider tests'
else
  echo "FreeCAD 1.0 chroot missing at $ROOT: run bash .ci/trixie-chroot.sh (as root) to add that run"
fi
