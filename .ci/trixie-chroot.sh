#!/usr/bin/env bash
# Build (once) a Debian 13 chroot with FreeCAD 1.0 for the second test run.
# Idempotent: a finished chroot is marked by $ROOT/.freecad-harmonic-ready; packages
# added to PKGS later are installed into a chroot built before.
set -euo pipefail
ROOT=${FH_TRIXIE_ROOT:-/var/cache/freecad-harmonic/trixie}
# what the tests need inside the chroot (gmsh and ccx for the flexspline stress analysis)
PKGS="freecad xvfb xauth git gmsh libarpack2t64 freecad-python3 python3-scipy python3-pytest python3-hypothesis python3-matplotlib python3-shapely python3-ezdxf python3-dask python3-distributed python3-threadpoolctl"

# Debian 13 dropped CalculiX (calculix-ccx and libspooles2.2 are not in trixie). The
# chroot carries Debian 12's ccx 2.20 in /opt/calculix, fetched by the host's apt
# (this script runs on Debian 12), with its spooles beside it; every other library it
# links (arpack, lapack, openmpi's libmpi.so.40) is trixie's own. /usr/local/bin/ccx
# is the wrapper FreeCAD's FEM finds on PATH.
install_ccx() {
  [ -x "$ROOT/usr/local/bin/ccx" ] && return 0
  local tmp; tmp=$(mktemp -d)
  (cd "$tmp" && apt-get download calculix-ccx libspooles2.2) || {
    echo "could not fetch calculix-ccx for the chroot: the FEM tests skip on FreeCAD 1.0"; rm -rf "$tmp"; return 0; }
  mkdir -p "$ROOT/opt/calculix"
  for deb in "$tmp"/*.deb; do dpkg-deb -x "$deb" "$ROOT/opt/calculix"; done
  rm -rf "$tmp"
  cat > "$ROOT/usr/local/bin/ccx" <<'WRAP'
#!/bin/sh
LD_LIBRARY_PATH=/opt/calculix/usr/lib/x86_64-linux-gnu${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH} exec /opt/calculix/usr/bin/ccx "$@"
WRAP
  chmod +x "$ROOT/usr/local/bin/ccx"
}

if [ -f "$ROOT/.freecad-harmonic-ready" ]; then
  missing=$(chroot "$ROOT" /bin/sh -c "for p in $PKGS; do dpkg -s \$p >/dev/null 2>&1 || echo \$p; done" | tr "\n" " ")
  if [ -n "$missing" ]; then
    mountpoint -q "$ROOT/proc" || mount -t proc proc "$ROOT/proc"
    chroot "$ROOT" /bin/sh -c "apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $missing"
  fi
  install_ccx
  echo "chroot ready: $ROOT"; exit 0
fi
command -v debootstrap >/dev/null || { apt-get update -qq; DEBIAN_FRONTEND=noninteractive apt-get install -y -qq debootstrap; }
rm -rf "$ROOT"; mkdir -p "$ROOT"
debootstrap --variant=minbase trixie "$ROOT" http://deb.debian.org/debian
mountpoint -q "$ROOT/proc" || mount -t proc proc "$ROOT/proc"
chroot "$ROOT" /bin/sh -c "apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $PKGS"
install_ccx
touch "$ROOT/.freecad-harmonic-ready"
echo "chroot built: $ROOT"
