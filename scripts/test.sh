#!/usr/bin/env bash
# Every test: set up, build, run all tests (kernel, command line, PrusaSlicer
# checks), then the kernel's tests again under AddressSanitizer and
# UndefinedBehaviorSanitizer.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh test

echo "== release build and tests"
scripts/build.sh release
scripts/install_workbench.sh --build build/release
ctest --test-dir build/release --output-on-failure -j 2

echo "== sanitizer build and kernel tests"
scripts/build.sh sanitize
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build/sanitize --output-on-failure -j 2
