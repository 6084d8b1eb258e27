#!/usr/bin/env bash
# The test command (README, .ci/run): installs the Debian packages that are missing, then
#   1. "asan": builds everything (the program, the benchmarks, every test program) under
#      AddressSanitizer + UndefinedBehaviorSanitizer (build-asan/) and runs every test there;
#   2. "tsan": builds only the programs holding tests labelled "threaded" under ThreadSanitizer
#      (build-tsan/) and runs those tests.
# The tests run under ASan+UBSan instead of once more in a plain build: on a 2-core machine from
# a fresh clone the plain stage (build and tests) was about 6 minutes of the 20 that CI must stay
# well under (issue 7 note). The plain -O2 program is what the main command builds and runs.
# Suppressions (one comment per entry) are in cmake/sanitizers/. Prints each stage's wall time.
# CERA_TEST_STAGES picks stages: "asan tsan" (the default); "plain" builds everything in build/
# and runs every test there without a sanitizer (the quick local run); "program" builds the
# program and the benchmarks in build/ and runs the regression scenarios with that program.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
stages="${CERA_TEST_STAGES:-asan tsan}"
jobs="$(nproc)"
timings=()

stage() {  # stage NAME COMMAND...: runs it, records its wall time
  local name="$1" start=$SECONDS
  shift
  echo "== $name"
  "$@"
  timings+=("$(printf '%-22s %5d s' "$name" $((SECONDS - start)))")
}
report() {
  echo "== stage wall times"
  printf '%s\n' "${timings[@]}"
}
trap report EXIT

supp="$root/cmake/sanitizers"
export UBSAN_OPTIONS="print_stacktrace=1:suppressions=$supp/ubsan.supp"
export ASAN_OPTIONS="detect_leaks=1:strict_string_checks=1"
export LSAN_OPTIONS="suppressions=$supp/lsan.supp"
export TSAN_OPTIONS="suppressions=$supp/tsan.supp:second_deadlock_stack=1"

stage setup bash "$root/scripts/setup.sh"
# the MCAP test's reader (tests/mcap/package-lock.json), from the npm registry
stage "npm (tests/mcap)" npm ci --prefix "$root/tests/mcap" --no-audit --no-fund --loglevel=error
# the report pages' driver (tests/browser/package-lock.json: puppeteer-core, pointed at Debian's chromium)
stage "npm (tests/browser)" npm ci --prefix "$root/tests/browser" --no-audit --no-fund --loglevel=error
if [[ " $stages " == *" program "* ]]; then
  stage "build program" env BUILD_TARGETS="cera_cli cera_benchmarks" bash "$root/scripts/build.sh" "$root/build"
  stage "regression" ctest --test-dir "$root/build" --output-on-failure -j "$jobs" -L regression
fi
if [[ " $stages " == *" plain "* ]]; then
  stage "build" bash "$root/scripts/build.sh" "$root/build"
  stage "test" ctest --test-dir "$root/build" --output-on-failure -j "$jobs"
fi
if [[ " $stages " == *" asan "* ]]; then
  stage "build asan+ubsan" bash "$root/scripts/build.sh" "$root/build-asan" -DCERA_SANITIZER=address
  stage "test asan+ubsan" ctest --test-dir "$root/build-asan" --output-on-failure -j "$jobs"
fi
if [[ " $stages " == *" tsan "* ]]; then
  stage "build tsan (threaded)" env BUILD_TARGETS="cera_tests_threaded" bash "$root/scripts/build.sh" "$root/build-tsan" \
    -DCERA_SANITIZER=thread -DCERA_BUILD_BENCH=OFF
  stage "test tsan (threaded)" ctest --test-dir "$root/build-tsan" --output-on-failure -j "$jobs" -L threaded
fi
