#!/usr/bin/env bash
# Installs the Shotpaint workbench where FreeCAD 0.20.2 finds it:
#   $HOME/.local/share/FreeCAD/Mod/Shotpaint  (package.xml, Init*.py, icons/,
#   shotpaint_freecad/ and the built `shotpaint` Python package next to them).
# Running it again replaces the previous install.
#   scripts/install_workbench.sh [--build DIR] [--dest DIR] [--with-tests]
#     --build DIR    the build folder holding python/shotpaint (default build/release)
#     --dest DIR     install there instead of the Mod folder under $HOME
#     --with-tests   also copy tests/freecad_workbench/Test*.py (for a FreeCAD
#                    started without PYTHONPATH pointing at them)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"

build="$root/build/release"
dest=""
with_tests=0
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --dest) dest="$2"; shift 2 ;;
    --with-tests) with_tests=1; shift ;;
    -h|--help) sed -n '2,11p' "$0"; exit 0 ;;
    *) echo "install_workbench: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
case "$build" in /*) ;; *) build="$PWD/$build" ;; esac
[ -n "$dest" ] || dest="${HOME:?HOME is not set}/.local/share/FreeCAD/Mod/Shotpaint"

package="$build/python/shotpaint"
if ! ls "$package"/_shotpaint*.so >/dev/null 2>&1; then
  echo "install_workbench: the Python module is not built: no $package/_shotpaint*.so." >&2
  echo "  Build it first (scripts/build.sh release), or name the build folder with --build." >&2
  exit 1
fi
source_dir="$root/freecad_workbench"
for f in package.xml Init.py shotpaint_freecad/document.py; do
  [ -e "$source_dir/$f" ] || { echo "install_workbench: $source_dir/$f is missing" >&2; exit 1; }
done

# A fresh copy each time, assembled beside the target and then swapped in,
# so a failed copy never leaves half an add-on behind.
mkdir -p "$(dirname "$dest")"
staging="$(mktemp -d "$(dirname "$dest")/.Shotpaint.XXXXXX")"
trap 'rm -rf "$staging"' EXIT
copy() {  # copy SRC DEST_DIR, leaving out byte-code caches and notes for developers
  tar -C "$(dirname "$1")" --exclude=__pycache__ --exclude='*.pyc' --exclude=README.md \
      -cf - "$(basename "$1")" | tar -C "$2" -xf -
}
for item in "$source_dir"/*; do copy "$item" "$staging"; done
copy "$package" "$staging"
if [ "$with_tests" = 1 ]; then
  for t in "$root"/tests/freecad_workbench/Test*.py; do
    [ -e "$t" ] && cp "$t" "$staging/"
  done
fi
chmod -R u+rwX,go+rX "$staging"
rm -rf "$dest"
mv "$staging" "$dest"
trap - EXIT
echo "install_workbench: installed Shotpaint in $dest"
