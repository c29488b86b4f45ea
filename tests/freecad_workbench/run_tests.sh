#!/usr/bin/env bash
# Runs the FreeCAD workbench's tests in the real FreeCAD 0.20.2, each run
# with its own temporary HOME holding a fresh install of the add-on.
#   tests/freecad_workbench/run_tests.sh [--build DIR]
#     --build DIR   the build folder holding python/shotpaint (default build/release)
# Environment: SHOTPAINT_MESH_DIR (the test meshes), SHOTPAINT_FREECAD_TIMINGS
# (a file for the measured timings, JSON). Exits non-zero when a test fails.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"

build="$root/build/release"
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    *) echo "run_tests: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
if ! command -v freecadcmd >/dev/null; then
  echo "run_tests: freecadcmd is not installed (scripts/setup.sh test installs FreeCAD)" >&2
  exit 1
fi

scratch="$(mktemp -d "${TMPDIR:-/tmp}/shotpaint_freecad_tests.XXXXXX")"
trap 'rm -rf "$scratch"' EXIT
export SHOTPAINT_MESH_DIR="${SHOTPAINT_MESH_DIR:-$root/../shared/data/meshes}"
# FreeCAD honours PYTHONPATH, so the test modules are found where they are.
export PYTHONPATH="$here${PYTHONPATH:+:$PYTHONPATH}"

failed=0

# ---- Headless: the document side ----------------------------------------------
HOME="$scratch/headless" "$root/scripts/install_workbench.sh" --build "$build"
log="$scratch/headless.log"
if HOME="$scratch/headless" freecadcmd -t TestShotpaint </dev/null >"$log" 2>&1; then
  status=0
else
  status=$?
fi
cat "$log"
# freecadcmd -t exits 1 on a failed test; a crash or an import error can
# still end with 0, so the runner's own closing line is checked as well.
if [ "$status" -ne 0 ] || ! grep -q '^OK' "$log"; then
  echo "run_tests: headless FreeCAD tests FAILED (exit $status)" >&2
  failed=1
fi

# The GUI tests run under Xvfb from run_gui_tests.sh (ctest: freecad_gui_tests).

exit "$failed"
