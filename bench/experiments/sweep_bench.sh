#!/usr/bin/env bash
# Sweep throughput: the wall time of one sweep with -j 1 and with -j 2 (target: -j 2 at least
# 1.8 x faster on 2 cores). Runs are interleaved (j1, j2, j1, j2, ...) so that a change in the
# machine's load hits both; prints every run, the medians and their ratio.
#
#   bench/experiments/sweep_bench.sh [CERA_BINARY] [REPEATS] [EPISODE_SECONDS]
#
# The sweep: the default scenario (office), sonar range noise 0, 0.05, 0.1 x models null,
# curiosity x seeds 1-2 (12 episodes), no video, no trace.
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
cera=${1:-$here/build/src/experiments/cera}
repeats=${2:-3}
episode_s=${3:-20}
[[ -x $cera ]] || { echo "sweep_bench: $cera: no cera binary (build the target cera_cli)" >&2; exit 2; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat > "$work/bench.xml" <<XML
<sweep name="bench">
  <scenario file="$here/scenarios/default.xml"/>
  <seeds values="1-2"/>
  <set path="run.duration_s" value="$episode_s"/>
  <set path="video.enabled" value="false"/>
  <set path="trace.level" value="none"/>
  <vary path="noise.sonar.range_sd_m" values="0, 0.05, 0.1"/>
  <vary path="model.name" values="null, curiosity"/>
</sweep>
XML

median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }

declare -A times
echo "sweep_bench: 12 episodes of ${episode_s} s simulated, $repeats runs per job count, $(nproc) cores"
for ((r = 1; r <= repeats; ++r)); do
  for j in 1 2; do
    start=$(date +%s.%N)
    "$cera" sweep "$work/bench.xml" -j "$j" --out "$work/j$j-run$r" > /dev/null 2> "$work/j$j-run$r.log" ||
      { echo "sweep_bench: the sweep failed (see below)" >&2; tail -5 "$work/j$j-run$r.log" >&2; exit 3; }
    t=$(echo "$(date +%s.%N) - $start" | bc)
    times[$j]+="$t "
    printf 'run %d  -j %d  %.2f s wall  (load average %s)\n' "$r" "$j" "$t" "$(cut -d' ' -f1 /proc/loadavg)"
  done
done
m1=$(tr ' ' '\n' <<< "${times[1]}" | grep . | median)
m2=$(tr ' ' '\n' <<< "${times[2]}" | grep . | median)
printf 'median -j 1: %.2f s   median -j 2: %.2f s   speed-up -j 2 / -j 1: %.2f x\n' "$m1" "$m2" "$(echo "$m1 / $m2" | bc -l)"
