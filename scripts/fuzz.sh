#!/usr/bin/env bash
# Builds the libFuzzer harnesses (fuzz/, clang, ASan+UBSan) in build-fuzz and
# runs each for SECONDS (default 60) on a corpus seeded from the bundled files,
# then prints a table: harness, executions, crashes. Exits 1 if any harness
# crashed (its crash-* or timeout-* input is left in
# build-fuzz/fuzz/findings/RUN/, one folder per run: a later run never
# deletes an earlier one's findings).
#
# Usage: scripts/fuzz.sh [SECONDS] [HARNESS...]
#   scripts/fuzz.sh 20          # CI's short run (.ci/run)
#   scripts/fuzz.sh 600         # the 10-minute run per harness
set -uo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
seconds=${1:-60}
shift || true
all=(scenario_fuzzer vehicles_fuzzer momentum_fuzzer tracks_fuzzer camera_fuzzer trk_fuzzer
  calibration_points_fuzzer cli_fuzzer answer_fuzzer)
harnesses=("${@:-${all[@]}}")
[ ${#harnesses[@]} -gt 0 ] || harnesses=("${all[@]}")

if [ -z "${FUZZ_NO_BUILD:-}" ]; then  # FUZZ_NO_BUILD=1: run what is built
CXX=clang++ CC=clang cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCRASHLAB_FUZZ=ON \
  -DCRASHLAB_BUILD_TESTS=OFF -DCRASHLAB_BUILD_BENCH=OFF >/dev/null || exit 2
cmake --build build-fuzz -j"$(nproc)" --target "${harnesses[@]}" >build-fuzz/build.log 2>&1 || {
  tail -n 30 build-fuzz/build.log
  exit 2
}
fi

# The seed corpus of each harness: the bundled files of its kind.
seeds() {
  case "$1" in
    scenario_fuzzer) echo datasets/scenarios ;;
    vehicles_fuzzer) echo datasets/vehicles datasets/scenarios ;;
    momentum_fuzzer) echo fuzz/corpus/momentum ;;
    tracks_fuzzer) echo fuzz/corpus/tracks ;;
    camera_fuzzer) echo fuzz/corpus/camera ;;
    trk_fuzzer)
      echo fuzz/corpus/trk
      for f in datasets/real/*/*.trk; do [ -f "$f" ] && dirname "$f"; done | sort -u
      ;;
    calibration_points_fuzzer) echo fuzz/corpus/points ;;
    cli_fuzzer) echo fuzz/corpus/cli ;;
    answer_fuzzer) echo fuzz/corpus/answers ;;
  esac
}

run=$(date -u +%Y%m%dT%H%M%SZ)
findings=build-fuzz/fuzz/findings/$run
mkdir -p "$findings"
status=0
rows=()
for h in "${harnesses[@]}"; do
  work=$(mktemp -d)
  log=build-fuzz/fuzz/$h.log
  # A fresh corpus folder first (libFuzzer adds what it finds there), then
  # the seeds, read only. -close_fd_mask=3: the harnesses' own output is noise.
  (cd build-fuzz/fuzz && ./"$h" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -max_len=65536 -print_final_stats=1 -artifact_prefix="findings/$run/$h-" -close_fd_mask=3 \
    "$work" $(for d in $(seeds "$h"); do echo "$ROOT/$d"; done)) >"$log" 2>&1
  rc=$?
  runs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | tail -n 1 | awk '{print $2}')
  crashes=$(ls "$findings" 2>/dev/null | grep -c "^$h-")
  if [ "$rc" -ne 0 ] && [ "$crashes" -eq 0 ]; then crashes=1; fi
  [ "$crashes" -eq 0 ] || status=1
  rows+=("$(printf '%-27s %12s %8s %6s' "$h" "${runs:-?}" "$crashes" "$seconds")")
  rm -rf "$work"
done
printf '\n%-27s %12s %8s %6s\n' harness executions crashes "s"
printf '%s\n' "${rows[@]}"
exit $status
