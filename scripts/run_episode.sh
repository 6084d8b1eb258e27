#!/usr/bin/env bash
# The main job: installs the Debian packages that are missing, builds the `cera` program and
# runs the default episode (office world, curiosity model, 300 simulated seconds, lockstep),
# leaving its video and data in results/default/. Extra arguments go to `cera run`
# (e.g. --seed 2, --model frontier, --duration 60).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bash "$root/scripts/setup.sh"
build="$root/build"
mkdir -p "$build"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo > "$build/configure.log" 2>&1 \
  || { cat "$build/configure.log"; exit 1; }
cmake --build "$build" --target cera_cli -j "$(nproc)"
exec "$build/src/experiments/cera" run --out "$root/results/default" "$@"
