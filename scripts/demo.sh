#!/usr/bin/env bash
# Installs, builds and runs the main job: a sound-guided painting (thunder) planned,
# executed on the MuJoCo twin, and left in a run folder
# (runs/demo by default): plan.json, planned.png, painted.png, canvas.png,
# comparison.png (planned | canvas), video.mp4, scene.xml, report.json, log.txt.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${SFRIDA_BUILD_DIR:-$root/build}"
out="${1:-$root/runs/demo}"
strokes="${SFRIDA_DEMO_STROKES:-30}"
"$root/scripts/setup.sh"
"$root/scripts/build.sh"
"$build/apps/sfrida" paint --audio "$root/assets/sounds/thunder.wav" --out "$out" \
  --strokes "$strokes" --iters 100 --video-fps 25 --video-speed 8
echo "demo: run folder $out"
ls -l "$out"
