#!/usr/bin/env bash
# The main job: set up, build, and paint the bundled default part.
# Results go to ./out/demo (or the folder given as the first argument).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh build
echo "building shotpaint (the first run takes a few minutes)"
scripts/build.sh release shotpaint shotpaint_python
# The FreeCAD workbench, where FreeCAD 0.20.2 finds it (start `freecad`, pick Shotpaint).
scripts/install_workbench.sh --build build/release
build/release/cli/shotpaint demo -o "${1:-out/demo}"
