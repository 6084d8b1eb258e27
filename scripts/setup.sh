#!/usr/bin/env bash
# Installs the Debian packages the build needs, but only those that are missing.
set -euo pipefail

packages=(
  cmake g++ make pkg-config
  libmujoco-dev libmujoco-samples libqhull-dev
  libosmesa6-dev libeigen3-dev libopencv-dev libpng-dev libtinyxml2-dev
  libavformat-dev libavcodec-dev libavutil-dev libswscale-dev  # the video writer (libx264)
  libgtest-dev nlohmann-json3-dev
  ffmpeg
  libzstd-dev zstd zlib1g-dev  # the compressed trace, zstdcat; MCAP export (zstd chunks, CRC32);
                               # zlib also for generated floor plans (PNG) in src/robots
  clang libclang-rt-14-dev  # the fuzz targets (libFuzzer)
  lld                       # the linker the build uses where installed
  slurm-wlm munge           # the Slurm test (label slurm) starts a one-node cluster
  chromium                  # the report pages' tests (tests/browser, headless)
  pybind11-dev python3-dev python3-numpy python3-pandas python3-pytest  # the Python package, its tests
  python3-matplotlib        # python/examples/compare.py draws with it
)

# The MCAP test's independent reader (tests/mcap, npm package @mcap/core) needs node and npm. A
# machine may already have them from elsewhere (NodeSource's nodejs carries its own npm, and
# Debian's npm cannot be installed beside it), so Debian's are installed only when either is missing.
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  packages+=(nodejs npm)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if (( ${#missing[@]} > 0 )); then
  echo "setup: installing ${missing[*]}"
  sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}"
fi
