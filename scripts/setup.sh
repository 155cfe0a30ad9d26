#!/usr/bin/env bash
# Installs what crashlab needs on Debian 12 (as root, non-interactive, idempotent),
# then configures and builds it in ./build. Usage: scripts/setup.sh [cmake args...]
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake pkg-config ccache git
  clang libclang-rt-dev python3   # fuzz/ (libFuzzer), scripts/function_lengths.py
  libbullet-dev libbullet-extras-dev   # Bullet, with its double-precision (-float64) build
  libceres-dev libeigen3-dev
  libopencv-dev libopencv-contrib-dev ffmpeg
  libavformat-dev libavcodec-dev libavutil-dev   # video/: the container's frame timestamps
  libyaml-cpp-dev libyaml-dev nlohmann-json3-dev libcli11-dev
  libpugixml-dev libzip-dev   # video/: Tracker projects (.trk) and bundles (.trz)
  libjpeg-dev   # video/: damaged JPEG frames
  libgtest-dev libgmock-dev libbenchmark-dev
  chromium fonts-dejavu-core   # tests/e2e/report_test.cc opens `crashlab report` pages headless
  poppler-utils   # tests/e2e/sheets_print_test.cc renders the sheets Chromium printed to PDF
  pybind11-dev python3-dev python3-numpy python3-pytest   # python/: the module and its tests
  slurmctld slurmd munge slurm-client   # tests/cluster/slurm_test.sh starts a one-node Slurm
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# ccache keys on paths relative to the checkout, so clones elsewhere share it.
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$PWD}"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build build -j"$(nproc)"
