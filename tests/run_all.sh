#!/usr/bin/env bash
# The whole test suite: the FreeCAD 0.20 tests on the host's Debian /usr/bin/python3 and
# the same on FreeCAD 1.0 in the Debian 13 chroot (skipped with a message when the chroot
# has not been built: .ci/trixie-chroot.sh), the core tests shared between the two.
# The two runs go side by side (one per core of a 2-core machine: about half the time
# of one after the other); the chroot's output is shown when both have ended. Each
# prints its slowest tests and its time; the exit status fails when either failed.
set -uo pipefail
cd "$(dirname "$0")/.."
ROOT=${FH_TRIXIE_ROOT:-/var/cache/freecad-harmonic/trixie}
# The core tests (numpy and scipy, no FreeCAD) run once a run: the files below in the
# chroot (Python 3.13, numpy 2), the other core files on the host (Python 3.11, numpy
# 1.24), chosen so that both halves take about the same time. Every cad and gui test runs
# on both FreeCAD versions but the few marked once_on. Tests named on the command line
# run whole on both; without the chroot the host runs everything.
CHROOT_CORE=(test_envelope test_wave_generators test_hostile test_inputs
             test_load test_round_tip test_pancake test_pins test_exports)
# The FreeCAD tests marked once_on (tests/conftest.py: CalculiX's physics, further sizes of a
# solid built on both, one of each pair of STEP round trips)
# run on the version they name only, with the whole suite.
skip_in_chroot=() skip_on_host=() share_host="" share_chroot=""
if [ $# -eq 0 ]; then
  set -- tests
  share_host="FH_SHARE=0.20" share_chroot="FH_SHARE=1.0"
  for f in tests/core/test_*.py; do
    name=$(basename "$f" .py)
    if [[ " ${CHROOT_CORE[*]} " == *" $name "* ]]; then skip_on_host+=(--ignore="$f"); else skip_in_chroot+=(--ignore="$f"); fi
  done
fi
PYTEST=(-m pytest -q -rfEs -p no:cacheprovider --durations=30 "$@")
start=$(date +%s)
minutes() { awk -v s="$1" 'BEGIN { printf "%.1f min", s / 60 }'; }

chroot_rc=skipped
if [ -f "$ROOT/.freecad-harmonic-ready" ]; then
  mountpoint -q "$ROOT/proc" || mount -t proc proc "$ROOT/proc"
  rm -rf "$ROOT/work/freecad-harmonic"; mkdir -p "$ROOT/work"
  cp -a . "$ROOT/work/freecad-harmonic"
  log=$(mktemp)
  args=$(printf ' %q' "${PYTEST[@]}" "${skip_in_chroot[@]}")
  ( chroot "$ROOT" /bin/sh -c "cd /work/freecad-harmonic && $share_chroot python3$args" >"$log" 2>&1
    echo $? >"$log.rc"; echo $(( $(date +%s) - start )) >"$log.time" ) &
  chroot_pid=$!
fi

echo "== host: Debian 12, FreeCAD 0.20 =="
host_log=$(mktemp)
[ -n "${chroot_pid:-}" ] || { skip_on_host=(); share_host=""; }  # no chroot: the host runs every test
env $share_host /usr/bin/python3 "${PYTEST[@]}" "${skip_on_host[@]}" 2>&1 | tee "$host_log"
host_rc=${PIPESTATUS[0]}
host_time=$(( $(date +%s) - start ))
echo "== host: exit $host_rc after $(minutes $host_time) =="

if [ -n "${chroot_pid:-}" ]; then
  wait "$chroot_pid"
  echo "== chroot: Debian 13, FreeCAD 1.0 (run beside the host's) =="
  cat "$log"
  chroot_rc=$(cat "$log.rc")
  echo "== chroot: exit $chroot_rc after $(minutes "$(cat "$log.time")") =="
  rm -f "$log" "$log.rc" "$log.time"
else
  echo "FreeCAD 1.0 chroot missing at $ROOT: run bash .ci/trixie-chroot.sh (as root) to add that run"
fi
# the host's verdict again at the end, where a log cut to its tail still shows it
echo "== host's summary (exit $host_rc) =="
grep -E '^(FAILED|ERROR) |^[0-9]+ (passed|failed)|^=+ .*(passed|failed|error)' "$host_log" | tail -40
rm -f "$host_log"
echo "== whole suite: $(minutes $(( $(date +%s) - start ))) =="
[ "$host_rc" = 0 ] && { [ "$chroot_rc" = 0 ] || [ "$chroot_rc" = skipped ]; }
