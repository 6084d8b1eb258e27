#!/usr/bin/env bash
# The main job: installs the Debian packages that are missing, builds the `cera` program and
# runs the default episode (office world, curiosity model, 300 simulated seconds, lockstep),
# leaving its video and data in results/default/. Extra arguments go to `cera run`
# (e.g. --seed 2, --model frontier, --duration 60).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bash "$root/scripts/setup.sh"
build="$root/build"
# the same configuration as the test command's plain and program stages (build/), so neither
# rebuilds the other's work
# the program, and the Python package beside it (README: Episodes from Python)
BUILD_TARGETS="cera_cli cera_python" bash "$root/scripts/build.sh" "$build"
exec "$build/src/experiments/cera" run --out "$root/results/default" "$@"
