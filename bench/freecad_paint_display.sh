#!/usr/bin/env bash
# The paint tool's stroke-to-picture time in the real FreeCAD 0.20.2 GUI under
# Xvfb, on the 69k bunny and the bunny subdivided to 1.1M triangles (a
# reported run: see docs/freecad_workbench.md).
#   bench/freecad_paint_display.sh [--build DIR] [OUT.json]
# Environment: SHOTPAINT_MESH_DIR (default ../shared/data/meshes),
# SHOTPAINT_BENCH_SAMPLES (mouse moves per stroke, default 30),
# SHOTPAINT_BENCH_BIG=0 to leave out the 1.1M mesh.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/.." && pwd)"
build_args=()
if [ "${1:-}" = "--build" ]; then build_args=(--build "$2"); shift 2; fi
out="${1:-}"
home="$(mktemp -d /tmp/shotpaint_bench_home.XXXXXX)"
trap 'rm -rf "$home"' EXIT
export HOME="$home" XDG_CONFIG_HOME="$home/.config" XDG_DATA_HOME="$home/.local/share"
export QTWEBENGINE_DISABLE_SANDBOX=1
mesh_dir="${SHOTPAINT_MESH_DIR:-$root/../shared/data/meshes}"
export SHOTPAINT_BENCH_MESH="$mesh_dir/stanford-bunny.obj"
[ -f "$SHOTPAINT_BENCH_MESH" ] || { echo "freecad_paint_display: no mesh at $SHOTPAINT_BENCH_MESH" >&2; exit 1; }
[ -n "$out" ] && export SHOTPAINT_BENCH_OUT="$(cd "$(dirname "$out")" && pwd)/$(basename "$out")"
mod="$home/.local/share/FreeCAD/Mod/Shotpaint"
mkdir -p "$(dirname "$mod")"
"$root/scripts/install_workbench.sh" "${build_args[@]}" --dest "$mod"
cp "$here/BenchPaintDisplay.py" "$mod/"
log="$home/freecad.log"
status=0
timeout 1800 xvfb-run -a -s "-screen 0 1280x1024x24" freecad -t BenchPaintDisplay >"$log" 2>&1 || status=$?
grep -E '^\|' "$log" || true
if [ "$status" -ne 0 ] || ! grep -qE '^OK( |$)' "$log"; then
  cat "$log" >&2
  echo "freecad_paint_display: the run failed (FreeCAD exit $status)" >&2
  exit 1
fi
