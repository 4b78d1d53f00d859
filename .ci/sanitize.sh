#!/usr/bin/env bash
# The whole ctest suite under AddressSanitizer + UndefinedBehaviorSanitizer (issue 9).
#
#   .ci/sanitize.sh                    # build in build-asan/, run every test
#   .ci/sanitize.sh -R Reliability     # extra arguments go to ctest
#
# Builds RelWithDebInfo with -DSTONEWALK_SANITIZE=ON (GCC, -fno-sanitize-recover), then
# runs ctest with the sanitizers set to stop at the first finding, so a finding fails
# its test; the binaries the tests start inherit the same settings. Leaks in
# third-party libraries are suppressed by .ci/lsan.supp (each entry says why); nothing
# of ours is. ctest's log is build-asan/Testing/Temporary/LastTest.log.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${SANITIZE_BUILD_DIR:-$root/build-asan}
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi

mkdir -p "$build"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSTONEWALK_SANITIZE=ON \
  "${launcher[@]}" >"$build/configure.log" 2>&1 || { cat "$build/configure.log" >&2; exit 3; }
cmake --build "$build" -j2

export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:detect_stack_use_after_return=0:strict_string_checks=1:check_initialization_order=1"
export LSAN_OPTIONS="suppressions=$root/.ci/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
# Sanitized code runs several times slower; the tests' wall-clock bounds (interrupts
# stop within a second) are scaled by this.
export STONEWALK_TEST_TIME_SCALE=${STONEWALK_TEST_TIME_SCALE:-3}
cd "$build"
ctest --output-on-failure --timeout 3000 "$@"
