#!/usr/bin/env bash
# Installs what is needed, builds, and runs every test under ctest.
# Exit status is non-zero on any failure. Long tests are included.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${SFRIDA_BUILD_DIR:-$root/build}"
"$root/scripts/setup.sh"
"$root/scripts/build.sh" "$@"
cd "$build"
ctest --output-on-failure -j 2 --timeout 1800
