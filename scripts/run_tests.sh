#!/usr/bin/env bash
# The test command (README, .ci/run): installs the Debian packages that are missing, then
#   1. builds everything (RelWithDebInfo, build/) and runs every test;
#   2. builds the test programs under AddressSanitizer + UndefinedBehaviorSanitizer
#      (build-asan/, no benchmarks) and runs every test there;
#   3. builds only the programs holding tests labelled "threaded" under ThreadSanitizer
#      (build-tsan/) and runs those tests.
# Suppressions (one comment per entry) are in cmake/sanitizers/. Prints each stage's wall time.
# CERA_TEST_STAGES picks stages: "plain tsan" (the default), "plain asan tsan" for all three,
# "plain" for the quick local run. The ASan stage is not in the default: on a fresh clone on an
# idle 2-core machine it took 398 s to build and 317 s to test, beside 641 s for the default two
# stages; all three (1356 s) would pass the 20 minutes CI is kept under (issue 7 note).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
stages="${CERA_TEST_STAGES:-plain tsan}"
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
if [[ " $stages " == *" plain "* ]]; then
  stage "build" bash "$root/scripts/build.sh" "$root/build"
  stage "test" ctest --test-dir "$root/build" --output-on-failure -j "$jobs"
fi
if [[ " $stages " == *" asan "* ]]; then
  stage "build asan+ubsan" bash "$root/scripts/build.sh" "$root/build-asan" -DCERA_SANITIZER=address -DCERA_BUILD_BENCH=OFF
  stage "test asan+ubsan" ctest --test-dir "$root/build-asan" --output-on-failure -j "$jobs"
fi
if [[ " $stages " == *" tsan "* ]]; then
  stage "build tsan (threaded)" env BUILD_TARGETS="cera_tests_threaded" bash "$root/scripts/build.sh" "$root/build-tsan" \
    -DCERA_SANITIZER=thread -DCERA_BUILD_BENCH=OFF
  stage "test tsan (threaded)" ctest --test-dir "$root/build-tsan" --output-on-failure -j "$jobs" -L threaded
fi
