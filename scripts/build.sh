#!/usr/bin/env bash
# Configures and builds freeflight (Release unless BUILD_TYPE says otherwise) into build/ (or $BUILD_DIR).
# Used by test.sh and run-demo.sh; safe to run again (incremental).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${BUILD_DIR:-$root/build}
type=${BUILD_TYPE:-Release}
jobs=${JOBS:-$(nproc)}
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE="$type" "$@" >"$root/.cmake-configure.log" 2>&1 || {
  cat "$root/.cmake-configure.log"; echo "build.sh: cmake configuration failed (log above)" >&2; exit 1; }
rm -f "$root/.cmake-configure.log"
cmake --build "$build" -j "$jobs"
