#!/usr/bin/env bash
# scripts/fuzz.sh [SECONDS]: builds the libFuzzer targets (fuzz/) with clang, ASan and UBSan in
# build-fuzz/ and runs each for SECONDS (default 60) from its committed seed corpus
# (fuzz/corpus/<target>/; new inputs go to build-fuzz/corpus/<target>/, findings to
# build-fuzz/findings/<target>/). Prints executions per second and findings per target; exits 1
# if any target found something.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
seconds="${1:-60}"
build="$root/build-fuzz"
mkdir -p "$build"

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCERA_SANITIZER=address -DCERA_BUILD_FUZZ=ON -DCERA_BUILD_TESTS=OFF -DCERA_BUILD_BENCH=OFF \
  > "$build/configure.log" 2>&1 || { cat "$build/configure.log"; exit 1; }
targets=()
known="$(cmake --build "$build" --target help)"
for target in fuzz_scenario fuzz_map fuzz_sweep; do  # fuzz_sweep exists once the sweep parser does
  if grep -qx "\.\.\. $target" <<< "$known"; then targets+=("$target"); fi
done
cmake --build "$build" --target "${targets[@]}" -j "$(nproc)"

# Bad input must end in the parser's error: a leak, an overflow, undefined behaviour, more than
# 1 GB in one allocation or 2 GB in all, or 10 s on one input is a finding.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:${UBSAN_OPTIONS:-}"
status=0
summary=()
for target in "${targets[@]}"; do
  name="${target#fuzz_}"
  corpus="$build/corpus/$name" findings="$build/findings/$name"
  mkdir -p "$corpus" "$findings"
  dict=()
  [[ -f "$root/fuzz/$name.dict" ]] && dict=(-dict="$root/fuzz/$name.dict")
  log="$build/fuzz_$name.log"
  echo "== $target: $seconds s (log: $log)"
  set +e
  (cd "$build" && "./fuzz/$target" "$corpus" "$root/fuzz/corpus/$name" "${dict[@]}" \
    -max_total_time="$seconds" -timeout=10 -malloc_limit_mb=1024 -rss_limit_mb=2048 -max_len=4096 \
    -artifact_prefix="$findings/" -print_final_stats=1) > "$log" 2>&1
  rc=$?
  set -e
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  if [[ $rc -ne 0 ]]; then
    status=1
    grep -m1 -E "FINDING|ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error|Test unit written" "$log" || true
    echo "   (exit $rc; reproduce: $build/fuzz/$target <the file in $findings>)"
  fi
  summary+=("$(printf '%-14s %10s execs %8s execs/s  %s' "$target" "${execs:-?}" "${rate:-?}" \
    "$([[ $rc -eq 0 ]] && echo 'no finding' || echo "FINDING (exit $rc): $(ls -t "$findings" | head -1)")")")
done
echo "== summary ($seconds s per target)"
printf '%s\n' "${summary[@]}"
exit $status
