#!/usr/bin/env bash
# One screenshot of each kind of page crashlab writes (#25), for docs/screenshots/: the folders
# made by the README's own commands, each page rendered by headless Chromium at 1200 px wide.
# Usage: scripts/screenshots.sh [BUILD_DIR] (default build); writes docs/screenshots/KIND.png.
# About 3 minutes on 2 cores. The pages themselves are checked by the suite (report_test.cc).
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${1:-build}/crashlab"
[ -x "$bin" ] || { echo "screenshots: no $bin: build first (scripts/setup.sh)" >&2; exit 2; }
command -v chromium >/dev/null || { echo "screenshots: chromium is not installed" >&2; exit 2; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
shots=docs/screenshots
mkdir -p "$shots"
q() { "$bin" "$@" >/dev/null 2>&1 || { echo "screenshots: crashlab $* failed" >&2; exit 1; }; }

q demo --out "$work/demo"
q simulate datasets/scenarios/t-bone.yaml --out "$work/simulate"
q reconstruct datasets/real/pucks_collide/videos/PucksCollide.mp4 \
  --trk datasets/real/pucks_collide/PucksCollide.trk --trk-unit cm \
  --vehicles datasets/vehicles/pucks.yaml --out "$work/reconstruct"
q track datasets/real/two_carts/videos/two-carts_two-carts.mp4 \
  --trk datasets/real/two_carts/two-carts_two-carts.trk --vehicles datasets/vehicles/carts.yaml \
  --out "$work/track"
q fit "$work/track/tracks.csv" --vehicles datasets/vehicles/carts.yaml --out "$work/fit"
q simulate datasets/scenarios/lamp-robot-teacher.yaml --out "$work/lamp"  # the class gets lamp-robot.yaml
q identify "$work/lamp/trajectory.csv" --scenario datasets/scenarios/lamp-robot.yaml \
  --out "$work/identify"
q experiment --scenario datasets/scenarios/lamp-robot.yaml --out "$work/experiment"
q homework make datasets/homework/momentum.yaml --roster datasets/homework/roster.csv \
  --out "$work/homework_make"
q homework check "$work/homework_make/key.json" datasets/homework/answers-example.csv \
  --out "$work/homework_check"

for kind in demo simulate reconstruct track fit identify experiment homework_make homework_check; do
  page="$work/$kind/report.html"
  if [ "$kind" = experiment ]; then
    page="$work/$kind/experiment.svg"  # experiment writes a figure, no folder page
  elif [ ! -f "$page" ]; then
    q report "$work/$kind"
  fi
  chromium --headless --no-sandbox --disable-gpu --hide-scrollbars --window-size=1200,1800 \
    --screenshot="$PWD/$shots/$kind.png" "file://$page" >/dev/null 2>&1
  echo "$shots/$kind.png"
done
