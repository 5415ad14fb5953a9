#!/usr/bin/env bash
# Runs every benchmark program and the three reference runs of
# docs/performance.md, and prints one table: figure, value, goal.
#
#   scripts/bench.sh [--out DIR] [--baseline-rev REV] [--rounds N] [--quick] [--no-paint]
#
#   --out DIR           where the runs and the raw results go (default build/bench)
#   --baseline-rev REV  also builds REV (a commit of this repository) into
#                       DIR/baseline and runs the same commands with it, one
#                       after the other on this machine, for the before/after
#                       ratios the goals are stated in
#   --rounds N          runs the reference runs N times (default 1), current
#                       and baseline alternately (A B A B ...), and gives each
#                       ratio per round and their mean: this machine's speed
#                       drifts from minute to minute (docs/performance.md)
#   --quick             fewer repetitions and a 100-stroke painting run (a smoke
#                       run of the script, not the reported figures)
#   --no-paint          skips the painting run (the longest: minutes per binary)
#
# The table is also written to DIR/bench.md and DIR/bench.json. Speed figures
# are machine- and load-dependent: the table records the machine, the load
# average and the date. Nothing here is a test (tests never assert times).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${SFRIDA_BUILD_DIR:-$root/build}"
out="$build/bench"
baseline_rev=""
rounds=1
quick=0
paint=1
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out="${2:?--out needs a folder}"; shift 2 ;;
    --baseline-rev) baseline_rev="${2:?--baseline-rev needs a commit}"; shift 2 ;;
    --rounds) rounds="${2:?--rounds needs a count}"; shift 2 ;;
    --quick) quick=1; shift ;;
    --no-paint) paint=0; shift ;;
    -h | --help) awk 'NR > 1 && !/^#/ {exit} NR > 1' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "bench: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[[ "$rounds" =~ ^[1-9][0-9]?$ ]] || { echo "bench: --rounds must be a whole number from 1 to 99, not '$rounds'" >&2; exit 2; }
python=/usr/bin/python3
[ -x "$python" ] || { echo "bench: Debian's python3 (/usr/bin/python3) is needed to collect the results" >&2; exit 2; }
[ -x /usr/bin/time ] || { echo "bench: /usr/bin/time is needed (apt-get install time)" >&2; exit 2; }
if [ -n "$baseline_rev" ]; then
  git -C "$root" rev-parse --verify --quiet "$baseline_rev^{commit}" >/dev/null ||
    { echo "bench: --baseline-rev '$baseline_rev' is not a commit of this repository" >&2; exit 2; }
fi
mkdir -p "$out"
out="$(cd "$out" && pwd)"
say() { echo "bench: $*" >&2; }

# Only what is run here (scripts/build.sh builds everything, tests included).
targets=(sfrida otg_bench render_bench guidance_bench robot_bench twin_bench)
{ cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DSFRIDA_WERROR=ON &&
  cmake --build "$build" -j "$(nproc)" --target "${targets[@]}"; } >"$out/build.log" 2>&1 ||
  { say "the build failed: $out/build.log"; exit 1; }
sfrida="$build/apps/sfrida"
bench="$build/tests/bench"

base_sfrida=""
if [ -n "$baseline_rev" ]; then
  src="$out/baseline/src"
  rev="$(git -C "$root" rev-parse "$baseline_rev")"
  if [ ! -d "$src" ] || [ "$(git -C "$src" rev-parse HEAD 2>/dev/null)" != "$rev" ]; then
    rm -rf "$src"
    git -C "$root" worktree prune
    git -C "$root" worktree add --detach "$src" "$rev" >/dev/null
  fi
  say "building the baseline $baseline_rev into $src/build"
  # As scripts/build.sh, through ccache when it is there (the baseline shares most sources).
  launcher=()
  if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
  cmake -S "$src" -B "$src/build" -DCMAKE_BUILD_TYPE=Release -DSFRIDA_WERROR=ON "${launcher[@]}" \
    >"$out/baseline/build.log" 2>&1
  cmake --build "$src/build" -j "$(nproc)" --target sfrida >>"$out/baseline/build.log" 2>&1 ||
    { say "the baseline build failed: $out/baseline/build.log"; exit 1; }
  base_sfrida="$src/build/apps/sfrida"
fi

reps=5
strokes=400
if [ "$quick" = 1 ]; then reps=1; strokes=100; fi
gbench() {  # NAME [FILTER]: a Google Benchmark program, JSON into DIR/NAME.json
  local name="$1" filter="${2:-.}"
  say "$name"
  "$bench/$name" --benchmark_filter="$filter" --benchmark_repetitions="$reps" \
    --benchmark_report_aggregates_only=true --benchmark_format=json >"$out/$name.json" 2>"$out/$name.err"
}
gbench otg_bench 'BM_Otg(Baseline|Paired)?/7'
gbench render_bench
gbench guidance_bench 'BM_PlannerIteration|BM_GuidanceOverheadPaired'
gbench robot_bench
gbench twin_bench 'BM_TwinPressingStroke|BM_TwinCheckpoint'

timed() {  # LABEL BINARY ARGS...: a run under /usr/bin/time, its figures into DIR/LABEL.time
  local label="$1"
  shift
  say "$label"
  rm -rf "$out/$label"
  /usr/bin/time -v -o "$out/$label.time" "$@" --out "$out/$label" >"$out/$label.log" 2>&1 ||
    { say "$label failed: $out/$label.log"; exit 1; }
}
plan_args=(plan --target "$root/assets/targets/sunset.png" --strokes 400 --iters 400 --quiet)
paint_args=(paint --target "$root/assets/targets/sunset.png" --strokes "$strokes" --iters 400
  --video-fps 25 --video-speed 16 --quiet)
cal_args=(calibrate --brush "$root/models/brushes/round_8mm.json" --quiet)
rm -rf "$out"/{plan,calibrate,paint}_{current,baseline}_r* "$out"/plan_calibrated_current_r*
for ((r = 1; r <= rounds; r++)); do
  for who in current baseline; do
    bin="$sfrida"
    if [ "$who" = baseline ]; then
      [ -n "$base_sfrida" ] || continue
      bin="$base_sfrida"
    fi
    timed "plan_${who}_r$r" "$bin" "${plan_args[@]}"
    timed "calibrate_${who}_r$r" "$bin" "${cal_args[@]}"
    # Issue 15's second planner goal: the same plan with the stroke model
    # that calibration just fitted (the current program only: the baseline
    # reads no version 2 model), against the baseline's default-model plan.
    if [ "$who" = current ]; then
      timed "plan_calibrated_current_r$r" "$bin" "${plan_args[@]}" \
        --brush-model "$out/calibrate_current_r$r/brush_model.json"
    fi
    if [ "$paint" = 1 ]; then timed "paint_${who}_r$r" "$bin" "${paint_args[@]}"; fi
  done
done

"$python" "$root/scripts/bench_table.py" "$out" --strokes "$strokes" --quick "$quick" --rounds "$rounds" \
  ${baseline_rev:+--baseline-rev "$baseline_rev"}
