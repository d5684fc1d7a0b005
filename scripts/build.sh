#!/usr/bin/env bash
# Configures and builds trav_costmap into build/ (or $TRAV_BUILD_DIR). Used by demo.sh and test.sh.
#   scripts/build.sh [extra cmake -D options]
# The build is for the machine it runs on (-DTRAV_COSTMAP_NATIVE=ON: Eigen vectorises with this CPU's
# AVX2/AVX-512, which the real-time costmap needs on a 2-core CPU). TRAV_PORTABLE=1 builds portable
# binaries instead (SSE2; several times slower inference), as a package for other machines needs.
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
native=ON
[[ "${TRAV_PORTABLE:-0}" == 1 ]] && native=OFF
cmake -S "$root" -B "$build" "${generator[@]}" \
  -DCMAKE_BUILD_TYPE="${TRAV_BUILD_TYPE:-Release}" -DTRAV_COSTMAP_NATIVE="$native" \
  -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 "$@" >/dev/null
cmake --build "$build" -j "$jobs"
