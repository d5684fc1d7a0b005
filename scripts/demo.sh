#!/usr/bin/env bash
# Quick start, command 1: installs what is missing, builds, and runs the main job end to end on the
# embedded default input. Output lands in trav_demo_out/ (the PNG path is printed).
#   scripts/demo.sh [trav_demo options, see: build/bin/trav_demo --help]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/setup.sh"
"$root/scripts/build.sh"
exec "${TRAV_BUILD_DIR:-$root/build}/bin/trav_demo" --out "$root/trav_demo_out" "$@"
