#!/usr/bin/env bash
# Builds sfrida with AddressSanitizer + UndefinedBehaviorSanitizer into
# build-asan/ and runs the whole ctest suite there: every suite, the twin's
# included (docs/reliability.md#sanitizers). Prints the wall time of the build
# and of the suite. Extra arguments go to ctest (e.g. -R execute_cli_test, or
# -L sanitized_ci as .ci/run does); only the suites they select are built, and
# the sfrida program for the suites that run it.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${SFRIDA_ASAN_BUILD_DIR:-$root/build-asan}"
"$root/scripts/setup.sh"
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache); fi
start=$(date +%s)
# -O1 -g: fast enough to run the twin, precise enough for the reports.
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
  -DSFRIDA_SANITIZE=ON -DSFRIDA_WERROR=ON -DSFRIDA_BUILD_BENCH=OFF -DSFRIDA_WITH_TORCH=OFF -DSFRIDA_WITH_PYTHON=OFF \
  "${launcher[@]}" >/dev/null
# Every suite is its own target of the same name (tests/CMakeLists.txt).
# (Tests that are not targets, such as the Slurm fixture or the README's
# example script, are run by ctest but not built.)
mapfile -t targets < <(cmake --build "$build" --target help | sed -n 's/^\.\.\. \([^ ]*\).*/\1/p')
mapfile -t suites < <(cd "$build" && ctest -N "$@" | sed -n 's/^ *Test *#[0-9]*: *//p' | grep -Fx -f <(printf '%s\n' "${targets[@]}"))
if [ "${#suites[@]}" -eq 0 ]; then
  echo "test_sanitized: no suite matches: $*" >&2
  exit 2
fi
echo "test_sanitized: ${#suites[@]} suites: ${suites[*]}"
cmake --build "$build" -j "${SFRIDA_JOBS:-2}" --target sfrida "${suites[@]}"
built=$(date +%s)
echo "test_sanitized: build $((built - start)) s"
cd "$build"
# Errors abort the process under test (halt_on_error), so a sanitizer finding fails its suite.
export ASAN_OPTIONS="${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}"
set +e
ctest --output-on-failure -j 2 --timeout 3600 "$@"
rc=$?
set -e
echo "test_sanitized: suite $(( $(date +%s) - built )) s, ctest exit $rc"
exit $rc
