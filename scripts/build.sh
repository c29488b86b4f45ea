#!/usr/bin/env bash
# Configures and builds Shotpaint with CMake, Ninja and ccache.
#   scripts/build.sh release    build/release: everything (CLI, tests, benchmarks)
#   scripts/build.sh sanitize   build/sanitize: the kernel, haptics and their tests under ASan + UBSan
# Further arguments name Ninja targets to build (default: all).
set -euo pipefail
cd "$(dirname "$0")/.."

kind="${1:-release}"
shift || true
jobs="${SHOTPAINT_JOBS:-2}"
case "$kind" in
  release)
    flags=(-DCMAKE_BUILD_TYPE=Release) ;;
  sanitize)
    flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DSHOTPAINT_SANITIZE=ON
           -DSHOTPAINT_BUILD_EXPORT=OFF -DSHOTPAINT_BUILD_CLI=OFF -DSHOTPAINT_BUILD_BENCH=OFF) ;;
  *)
    echo "usage: scripts/build.sh [release|sanitize]" >&2; exit 2 ;;
esac
export CCACHE_DIR="${CCACHE_DIR:-$HOME/.cache/ccache}"
cmake -S . -B "build/$kind" -G Ninja "${flags[@]}" >/dev/null
ninja -C "build/$kind" -j "$jobs" "$@"
