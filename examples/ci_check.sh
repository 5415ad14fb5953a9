#!/usr/bin/env bash
# The CI step of README.md ("Checking a run in CI"): paint a small plan on the
# twin, then hold its report to bounds with `sfrida check` (exit 1 names each
# failed bound; check.xml is JUnit for the CI's test view). ctest runs it
# (readme_ci_example_test), so the README's step is known to pass.
# SFRIDA: the program (default build/apps/sfrida); OUT: the run folder (default runs/ci).
set -euo pipefail
sfrida=${SFRIDA:-build/apps/sfrida}
out=${OUT:-runs/ci}
$sfrida paint --target assets/targets/shapes.png --strokes 8 --iters 60 --seed 1 --no-video --quiet --out "$out"
$sfrida check "$out/report.json" --junit "$out/check.xml" \
    --min metrics.planned_vs_canvas.ssim=0.9 \
    --max metrics.planned_vs_canvas.mean_delta_e2000=2 \
    --max tracking_error_rad.max=0.01 \
    --max contacts.ferrule_canvas=0
