#!/usr/bin/env bash
# Configures and builds one build tree: scripts/build.sh [BUILD_DIR] [extra cmake args...]
# BUILD_TARGETS="a b" builds only those targets (default: all).
# A unity build (CMake compiles a target's .cpp files eight to a translation unit): on this
# 2-core machine it halves the CPU time of a build from scratch (ASan tree: 1900 -> 977 CPU
# seconds), which is most of the test command's time. -DCMAKE_UNITY_BUILD=OFF after the
# directory turns it off, e.g. for quick rebuilds of one file while editing.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build}"
shift || true
mkdir -p "$build"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_UNITY_BUILD=ON "$@" > "$build/configure.log" 2>&1 \
  || { cat "$build/configure.log"; exit 1; }
targets=()
[[ -n "${BUILD_TARGETS:-}" ]] && read -r -a targets <<< "$BUILD_TARGETS"
cmake --build "$build" -j "$(nproc)" ${targets[@]+--target "${targets[@]}"}
