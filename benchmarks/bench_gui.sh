#!/usr/bin/env bash
# Runs benchmarks/bench_gui.py in a real FreeCAD window under Xvfb, with the workbench
# installed in a throw-away HOME. Prints the figures.
set -euo pipefail
cd "$(dirname "$0")/.."
home=$(mktemp -d)
/usr/bin/python3 tools/install_workbench.py --home "$home" >/dev/null
echo "machine: $(uname -m), $(nproc) cores, FreeCAD $(dpkg-query -W -f='${Version}' freecad 2>/dev/null); $(date +%F)"
HOME="$home" QTWEBENGINE_DISABLE_SANDBOX=1 xvfb-run -a -s "-screen 0 1600x1000x24" \
  freecad benchmarks/bench_gui.py 2>/dev/null | grep -E "^(create|recompute|omega|task-panel|live preview|meshing animation)"
rm -rf "$home"
