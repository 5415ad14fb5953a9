#!/usr/bin/env bash
# Installs, builds and runs the main job: a painting planned from a sample
# target and left in a run folder (runs/demo by default).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${SFRIDA_BUILD_DIR:-$root/build}"
out="${1:-$root/runs/demo}"
"$root/scripts/setup.sh"
"$root/scripts/build.sh"
"$build/apps/sfrida" plan --target "$root/assets/targets/sunset.png" --out "$out" --strokes 100 --iters 150
echo "demo: run folder $out"
ls -l "$out"
