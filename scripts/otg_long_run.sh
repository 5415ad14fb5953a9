#!/usr/bin/env bash
# The long-run check of the OTG (issue 15, docs/trajectory.md#tests):
# 10^7 random cases by default, as 10 seeds of 10^6 cases of otg_random_test
# (1/3/6/7 DoFs, rest-to-rest, moving start, moving target), two seeds at a
# time. Every case must reach its target within 1e-8 and hold every limit
# within 1e-12; the script prints each seed's line and a total, and exits 1
# when any case failed.
#
#   scripts/otg_long_run.sh [CASES_PER_SEED [SEEDS [PARALLEL]]]
#
# Needs the build (scripts/build.sh): build/tests/otg_random_test.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
test_bin="${SFRIDA_BUILD_DIR:-$root/build}/tests/otg_random_test"
per_seed="${1:-1000000}"
seeds="${2:-10}"
parallel="${3:-2}"
for v in "$per_seed" "$seeds" "$parallel"; do
  [[ "$v" =~ ^[1-9][0-9]*$ ]] || { echo "otg_long_run: counts must be positive integers, not '$v'" >&2; exit 2; }
done
[ -x "$test_bin" ] || { echo "otg_long_run: $test_bin not found: run scripts/build.sh first" >&2; exit 2; }
logs="$(mktemp -d)"
trap 'rm -rf "$logs"' EXIT
start=$(date +%s)
seq 1 "$seeds" | xargs -P "$parallel" -I{} sh -c \
  "SFRIDA_TEST_SEED={} SFRIDA_TEST_CASES=$per_seed '$test_bin' --gtest_brief=1 > '$logs/seed_{}.txt' 2>&1; echo \$? > '$logs/seed_{}.rc'"
failed=0
for s in $(seq 1 "$seeds"); do
  grep -h "^otg random:" "$logs/seed_$s.txt" || { echo "seed $s: no result line"; cat "$logs/seed_$s.txt"; }
  [ "$(cat "$logs/seed_$s.rc")" = 0 ] || failed=1
done
cat "$logs"/seed_*.txt | awk -v secs=$(($(date +%s) - start)) '
  /^otg random:/ { cases += $5; fails += $7; e = $NF + 0; if (e > maxe) maxe = e }
  END { printf "total: %d cases, %d failures, max final-state error %.3g, %d s wall\n", cases, fails, maxe, secs }'
exit "$failed"
