#!/usr/bin/env bash
# Runs the workbench's GUI tests in a real FreeCAD 0.20.2 under Xvfb, with a
# throw-away HOME holding a fresh install of the workbench.
#   tests/freecad_workbench/run_gui_tests.sh [--build DIR]
# Environment: SHOTPAINT_SCREENSHOTS (where the PNGs go), SHOTPAINT_MESH_DIR,
# SHOTPAINT_TIMINGS (a JSON file for the measured times). Exit status: FreeCAD's
# (non-zero when a test fails), or 1 when the run did not report success.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build_args=()
[ "${1:-}" = "--build" ] && build_args=(--build "$2")

home="$(mktemp -d /tmp/shotpaint_gui_home.XXXXXX)"
trap 'rm -rf "$home"' EXIT
export HOME="$home" XDG_CONFIG_HOME="$home/.config" XDG_DATA_HOME="$home/.local/share"
export QTWEBENGINE_DISABLE_SANDBOX=1
export SHOTPAINT_MESH_DIR="${SHOTPAINT_MESH_DIR:-$root/../shared/data/meshes}"
export SHOTPAINT_SCREENSHOTS="${SHOTPAINT_SCREENSHOTS:-$(mktemp -d /tmp/shotpaint_screenshots.XXXXXX)}"
mkdir -p "$SHOTPAINT_SCREENSHOTS"
mod="$home/.local/share/FreeCAD/Mod/Shotpaint"
mkdir -p "$(dirname "$mod")"
"$root/scripts/install_workbench.sh" "${build_args[@]}" --dest "$mod" --with-tests
export PYTHONPATH="$here${PYTHONPATH:+:$PYTHONPATH}"

log="$home/freecad.log"
status=0
timeout 900 xvfb-run -a -s "-screen 0 1280x1024x24" freecad -t TestShotpaintGui >"$log" 2>&1 || status=$?
cat "$log"
echo "screenshots in $SHOTPAINT_SCREENSHOTS"
if [ "$status" -ne 0 ]; then
  echo "run_gui_tests: FreeCAD exited with $status" >&2
  exit "$status"
fi
# Belt and braces: FreeCAD must have printed unittest's success line.
if ! grep -qE '^OK( |$)' "$log"; then
  echo "run_gui_tests: the tests did not report OK" >&2
  exit 1
fi
