#!/usr/bin/env bash
# Configures and builds sfrida into build/ (warnings are errors).
# Extra arguments go to cmake's configure step, e.g. -DSFRIDA_SANITIZE=ON.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${SFRIDA_BUILD_DIR:-$root/build}"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DSFRIDA_WERROR=ON "$@"
cmake --build "$build" -j "$(nproc)"
