#!/usr/bin/env bash
# Quick start, command 2: installs what is missing, builds, and runs the whole test suite with ctest.
#   scripts/test.sh [ctest options, e.g. -R grid]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${TRAV_BUILD_DIR:-$root/build}
"$root/scripts/setup.sh"
"$root/scripts/build.sh"
export PATH=/usr/bin:$PATH
cd "$build"
ctest --output-on-failure -j "${TRAV_JOBS:-$(nproc)}" "$@"
