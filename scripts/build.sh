#!/usr/bin/env bash
# Configures and builds trav_costmap into build/ (or $TRAV_BUILD_DIR). Used by demo.sh and test.sh.
#   scripts/build.sh [extra cmake -D options]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${TRAV_BUILD_DIR:-$root/build}
# catkin, dynamic_reconfigure and rostest need Debian's Python, not a pyenv/venv python3 on PATH.
export PATH=/usr/bin:$PATH
generator=()
if command -v ninja >/dev/null 2>&1 && [[ ! -f "$build/CMakeCache.txt" || -f "$build/build.ninja" ]]; then
  generator=(-G Ninja)
fi
jobs=${TRAV_JOBS:-$(nproc)}
cmake -S "$root" -B "$build" "${generator[@]}" \
  -DCMAKE_BUILD_TYPE="${TRAV_BUILD_TYPE:-Release}" \
  -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 "$@" >/dev/null
cmake --build "$build" -j "$jobs"
