#!/usr/bin/env bash
# Replays malformed and hostile inputs against every crashlab command and
# prints a table: tried / clean / crash / hang / partial output / accepted-bad
# / unclear message. Every case must end clean: bad input exits 2 with
# "crashlab: error: ..." naming the file or flag (and nothing written: no
# staging or temporary files left, a previous run's output untouched), an
# interrupt exits 128+signal leaving nothing behind, and a good-but-odd input
# exits 0 with finite numbers. Exits 1 if any case does not.
#
# Usage: scripts/hostile_inputs.sh [BUILD_DIR] [--quick]
#   BUILD_DIR  where crashlab was built (default: build)
#   --quick    leave out the slow cases (rendering whole scenes, the demo)
# Run by the test suite (ctest -R HostileInputs) and by hand for the table.
set -u
cd "$(dirname "$0")/.."
ROOT=$PWD
BUILD=build
QUICK=0
for arg in "$@"; do
  case "$arg" in
    --quick) QUICK=1 ;;
    *) BUILD=$arg ;;
  esac
done
BIN=$(cd "$BUILD" && pwd)/crashlab
[ -x "$BIN" ] || { echo "hostile_inputs: no executable $BIN (build first)" >&2; exit 2; }
TIMEOUT_S=${HOSTILE_TIMEOUT_S:-60}
WORK=$(mktemp -d "${TMPDIR:-/tmp}/crashlab_hostile.XXXXXX")
trap 'chmod -R u+w "$WORK" 2>/dev/null; rm -rf "$WORK"' EXIT

TBONE=$ROOT/datasets/scenarios/t-bone.yaml
PUCKS=$ROOT/datasets/vehicles/pucks.yaml
tried=0 clean=0 crash=0 hang=0 partial=0 accepted=0 unclear=0
failures=()
CASE="" D=""

# begin NAME: a fresh folder $D for the case (inputs in $D, outputs in $D/out).
begin() {
  [ -n "$CASE" ] && [ -n "${HOSTILE_VERBOSE:-}" ] && echo "$(date +%s.%N | cut -c1-14) done: $CASE" >&2
  CASE=$1
  tried=$((tried + 1))
  D=$WORK/case$tried
  mkdir -p "$D"
}

# A fingerprint of a folder's names and contents (empty if it does not exist).
fingerprint() {
  [ -e "$1" ] || { echo none; return; }
  [ -d "$1" ] || { sha1sum <"$1"; return; }
  (cd "$1" && find . -print0 | sort -z | xargs -0 -r sha1sum 2>/dev/null; find . | sort) | sha1sum
}

# Leftovers of a staged write or a temporary file anywhere under $D.
leftovers() {
  find "$D" \( -name '.*.staging.*' -o -name '.*.partial.*' -o -name '*.tmp.*' \
    -o -name '*.partial*' \) -print 2>/dev/null | head -n 3
}

fail() {
  failures+=("$CASE: $1")
}

# expect CODE WANT ARGS...: runs crashlab ARGS in $D. CODE 2: the input must
# be refused with a message containing WANT ("" for any) and $D/out left as it
# was; CODE 0: accepted, every output number finite.
expect() {
  local code=$1 want=$2
  shift 2
  local before
  before=$(fingerprint "$D/out")
  (cd "$D" && timeout -k 5 "$TIMEOUT_S" "$BIN" "$@" >"$D/.stdout" 2>"$D/.stderr" </dev/null)
  classify "$?" "$code" "$want" "$before"
}

# classify RC CODE WANT BEFORE: counts the case in one column.
classify() {
  local rc=$1 code=$2 want=$3 before=$4
  local err
  err=$(head -c 2000 "$D/.stderr" 2>/dev/null)
  if [ "$rc" -eq 124 ] || [ "$rc" -eq 137 ]; then
    hang=$((hang + 1)); fail "hang (over ${TIMEOUT_S} s)"; return
  fi
  if [ "$rc" -ne 0 ] && [ "$rc" -ne 2 ] && [ "$rc" -ne "$code" ] ||
    grep -q -e 'AddressSanitizer' -e 'runtime error:' -e 'internal error' "$D/.stderr"; then
    crash=$((crash + 1)); fail "crash (exit $rc): $(echo "$err" | tail -n 2)"; return
  fi
  local left
  left=$(leftovers)
  if [ -n "$left" ]; then
    partial=$((partial + 1)); fail "left behind: $left"; return
  fi
  if [ "$code" -ne 0 ]; then
    if [ "$rc" -eq 0 ]; then
      accepted=$((accepted + 1)); fail "accepted (exit 0)"; return
    fi
    if [ "$(fingerprint "$D/out")" != "$before" ]; then
      partial=$((partial + 1)); fail "the output folder changed"; return
    fi
    if [ "$rc" -ne "$code" ]; then
      crash=$((crash + 1)); fail "exit $rc, expected $code: $err"; return
    fi
    if [ "$code" -eq 2 ] && ! grep -q '^crashlab: error: ' "$D/.stderr"; then
      unclear=$((unclear + 1)); fail "no 'crashlab: error:' line: $err"; return
    fi
    if [ -n "$want" ] && ! grep -qF -- "$want" "$D/.stderr"; then
      unclear=$((unclear + 1)); fail "message lacks '$want': $err"; return
    fi
  else
    if [ "$rc" -ne 0 ]; then
      crash=$((crash + 1)); fail "refused a good input (exit $rc): $err"; return
    fi
    if [ -d "$D/out" ] && grep -rIliwq -e 'nan' -e '-nan' -e 'inf' "$D/out" 2>/dev/null; then
      accepted=$((accepted + 1)); fail "wrote non-finite numbers"; return
    fi
  fi
  clean=$((clean + 1))
}

# interrupt SIGNAL ARGS...: starts crashlab ARGS, sends SIGNAL after a second;
# it must exit 128+SIGNAL (or finish first) and leave no temporary file.
interrupt() {
  local sig=$1
  shift
  (cd "$D" && exec "$BIN" "$@" >"$D/.stdout" 2>"$D/.stderr" </dev/null) &
  local pid=$!
  # Signal once the command is staging its output (it has started for sure).
  for _ in $(seq 200); do
    compgen -G "$D/.out.staging.*" >/dev/null && break
    sleep 0.1
  done
  sleep 0.3
  kill -s "$sig" "$pid" 2>/dev/null
  local rc=0
  wait "$pid" || rc=$?
  local want_rc=0
  case "$sig" in INT) want_rc=130 ;; TERM) want_rc=143 ;; HUP) want_rc=129 ;; esac
  if [ "$rc" -eq 0 ]; then rm -rf "$D/out"; fi  # finished before the signal: fine
  if [ "$rc" -ne 0 ] && [ "$rc" -ne "$want_rc" ]; then
    crash=$((crash + 1)); fail "exit $rc on SIG$sig, expected $want_rc"; return
  fi
  local left
  left=$(leftovers)
  if [ -n "$left" ] || { [ "$rc" -ne 0 ] && [ -e "$D/out" ]; }; then
    partial=$((partial + 1)); fail "left behind after SIG$sig: ${left:-$D/out}"; return
  fi
  clean=$((clean + 1))
}

# with FILE SED: writes $D/FILE from the bundled T-bone with a sed edit.
tbone_with() {
  sed -e "$2" "$TBONE" >"$D/$1"
}

# ------------------------------------------------------------------ fixtures
FIX=$WORK/fixtures
mkdir -p "$FIX"
"$BIN" simulate "$TBONE" -q --out "$FIX/sim" || { echo "hostile_inputs: simulate failed" >&2; exit 1; }
TRAJ=$FIX/sim/trajectory.csv
cat >"$FIX/momentum.yaml" <<'EOF'
bodies:
  - name: car1
    mass_kg: 1200
    before: {speed_mps: 8.0, heading_deg: -90}
    after: {joined: car2}
  - name: car2
    mass_kg: 850
    before: {speed_mps: 17.0, heading_deg: 180}
    after: {speed_mps: unknown, heading_deg: unknown}
EOF
printf 'u_px,v_px,x_m,y_m\n100,400,0,0\n500,400,1,0\n500,100,1,1\n100,100,0,1\n' >"$FIX/points.csv"
"$BIN" render "$TBONE" -q --width 640 --height 360 --out "$FIX/r" || { echo "hostile_inputs: render failed" >&2; exit 1; }
CAM=$FIX/r/camera.yaml
FOOTAGE=$FIX/r/footage.mp4

# ------------------------------------------------------------------ the cases
# Every parser: scenario / vehicles YAML.
begin "scenario: /dev/zero"; expect 2 "/dev/zero" simulate /dev/zero --out out
begin "scenario: a directory"; mkdir -p "$D/dir"; expect 2 "is a directory" simulate dir --out out
begin "scenario: missing"; expect 2 "no such file" simulate nope.yaml --out out
begin "scenario: empty"; : >"$D/s.yaml"; expect 2 "s.yaml" simulate s.yaml --out out
begin "scenario: binary"; head -c 4096 /dev/urandom >"$D/s.yaml"; expect 2 "s.yaml" simulate s.yaml --out out
begin "scenario: 70 MB"; head -c 70000000 /dev/zero | tr '\0' '#' >"$D/s.yaml"; expect 2 "MiB" simulate s.yaml --out out
begin "scenario: a list"; echo "[1, 2, 3]" >"$D/s.yaml"; expect 2 "s.yaml" simulate s.yaml --out out
begin "scenario: duplicate key"; tbone_with s.yaml 's/^seed: 7/seed: 7\nseed: 8/'; expect 2 "duplicate key" simulate s.yaml --out out
begin "scenario: two documents"; { cat "$TBONE"; echo "---"; cat "$TBONE"; } >"$D/s.yaml"; expect 2 "documents" simulate s.yaml --out out
begin "scenario: UTF-8 BOM"; { printf '\xef\xbb\xbf'; cat "$TBONE"; } >"$D/s.yaml"; expect 0 "" simulate s.yaml --out out
begin "scenario: deep nesting"; { printf 'name: '; printf '[%.0s' $(seq 200); printf ']%.0s' $(seq 200); echo; } >"$D/s.yaml"; expect 2 "s.yaml" simulate s.yaml --out out
begin "scenario: billion laughs"; {
  echo 'a: &a [x, x, x, x, x, x, x, x, x, x]'
  prev=a
  for l in b c d e f g h i; do echo "$l: &$l [*$prev, *$prev, *$prev, *$prev, *$prev, *$prev, *$prev, *$prev, *$prev, *$prev]"; prev=$l; done
  echo 'duration_s: 1'
} >"$D/s.yaml"; expect 2 "s.yaml" simulate s.yaml --out out
begin "scenario: heading 1e12"; tbone_with s.yaml 's/heading_deg: 0,/heading_deg: 1e12,/'; expect 2 "heading_deg" simulate s.yaml --out out
begin "scenario: heading 1e12 (render)"; tbone_with s.yaml 's/heading_deg: 0,/heading_deg: 1e12,/'; expect 2 "heading_deg" render s.yaml --out out
begin "scenario: heading 1e12 (sim fit)"; tbone_with s.yaml 's/heading_deg: 0,/heading_deg: 1e12,/'; expect 2 "heading_deg" fit "$TRAJ" --vehicles s.yaml --simulation-fit --out out
begin "scenario: pwm auto at rest"; tbone_with s.yaml 's/pwm: 200/pwm: auto/; s/speed_mps: cruise}/speed_mps: 0}/'; expect 2 "pwm" simulate s.yaml --out out
begin "scenario: pwm fast"; tbone_with s.yaml 's/pwm: 200/pwm: fast/'; expect 2 "pwm" simulate s.yaml --out out
begin "scenario: floor tag id 99"; tbone_with s.yaml 's/^floor: {friction: 0.8}/floor: {friction: 0.8, tags: [{id: 99, x_m: 0, y_m: 0}]}/'; expect 2 "floor.tags[0].id" simulate s.yaml --out out
begin "scenario: floor tags twice"; tbone_with s.yaml 's/^floor: {friction: 0.8}/floor: {friction: 0.8, tags: [{id: 9, x_m: 0, y_m: 0}, {id: 9, x_m: 1, y_m: 0}]}/'; expect 2 "floor.tags[1].id" simulate s.yaml --out out
begin "scenario: floor tags a map"; tbone_with s.yaml 's/^floor: {friction: 0.8}/floor: {friction: 0.8, tags: {id: 9}}/'; expect 2 "floor.tags" simulate s.yaml --out out
begin "scenario: mass 1e308"; tbone_with s.yaml 's/mass_kg: 0.6/mass_kg: 1e308/'; expect 2 "mass_kg" simulate s.yaml --out out
begin "scenario: mass 1e-300"; tbone_with s.yaml 's/mass_kg: 0.6/mass_kg: 1e-300/'; expect 2 "mass_kg" simulate s.yaml --out out
begin "scenario: mass nan"; tbone_with s.yaml 's/mass_kg: 0.6/mass_kg: .nan/'; expect 2 "mass_kg" simulate s.yaml --out out
begin "scenario: speed inf"; tbone_with s.yaml 's/speed_mps: cruise}/speed_mps: .inf}/'; expect 2 "speed_mps" simulate s.yaml --out out
begin "scenario: x 1e300"; tbone_with s.yaml 's/x_m: -0.8/x_m: -1e300/'; expect 2 "x_m" simulate s.yaml --out out
begin "scenario: light at 1e9"; tbone_with s.yaml 's/x_m: 1.5/x_m: 1e9/'; expect 2 "x_m" simulate s.yaml --out out
begin "scenario: huge seed"; tbone_with s.yaml 's/^seed: 7/seed: 99999999999999999999999/'; expect 2 "seed" simulate s.yaml --out out
begin "scenario: duration 1e9"; tbone_with s.yaml 's/duration_s: 4.0/duration_s: 1e9/'; expect 2 "duration_s" simulate s.yaml --out out
begin "scenario: rate 1e-300"; tbone_with s.yaml 's/rate_hz: 1000}/rate_hz: 1000}\noutput: {rate_hz: 1e-300}/'; expect 2 "rate_hz" simulate s.yaml --out out
begin "scenario: key of a map"; tbone_with s.yaml 's/^seed: 7/? [a, b]\n: 1/'; expect 2 "s.yaml" simulate s.yaml --out out
begin "scenario: unknown colour (render)"; tbone_with s.yaml 's/color: red/color: chartreuse/'; expect 2 "marker.color" render s.yaml --out out
begin "scenario: motor 1e6 V"; tbone_with s.yaml 's/    mass_kg: 0.6/    mass_kg: 0.6\n    motor: {supply_v: 1e6}/'; expect 2 "s.yaml" simulate s.yaml --out out
begin "vehicles: not a map"; echo "- a" >"$D/v.yaml"; expect 2 "v.yaml" fit "$TRAJ" --vehicles v.yaml --out out
begin "vehicles: a directory"; mkdir -p "$D/v.yaml"; expect 2 "is a directory" fit "$TRAJ" --vehicles v.yaml --out out

# Tracks CSV.
csv_case() {  # csv_case NAME WANT CONTENT
  begin "tracks: $1"; printf '%b' "$3" >"$D/t.csv"; expect 2 "$2" fit t.csv --vehicles "$TBONE" --out out
}
csv_case "empty" "t.csv" ""
csv_case "header only" "t.csv" "t_s,vehicle,x_m,y_m\n"
csv_case "missing column" "x_m" "t_s,vehicle,y_m\n0,red,1\n"
csv_case "text for a number" "t.csv:2" "t_s,vehicle,x_m,y_m\n0,red,abc,1\n"
csv_case "nan" "t.csv:2" "t_s,vehicle,x_m,y_m\n0,red,nan,1\n"
csv_case "1e308" "t.csv:2" "t_s,vehicle,x_m,y_m\n0,red,1e308,1\n"
csv_case "too many fields" "t.csv:2" "t_s,vehicle,x_m,y_m\n0,red,1,1,1,1\n"
csv_case "time backwards" "t_s" "t_s,vehicle,x_m,y_m\n1,red,0,0\n0.5,red,0,0\n"
csv_case "binary" "t.csv" "\x00\x01\x02\xff\xfe,\n\x00"
csv_case "one vehicle" "t.csv" "t_s,vehicle,x_m,y_m\n0,red,0,0\n0.1,red,0.1,0\n"
begin "tracks: sigma_m 1e-200"; awk -F, 'NR==1{print $0",sigma_m"; next}{print $0",1e-200"}' "$TRAJ" >"$D/t.csv"; expect 2 "sigma_m" fit t.csv --vehicles "$TBONE" --out out
begin "tracks: UTF-8 BOM"; { printf '\xef\xbb\xbf'; cat "$TRAJ"; } >"$D/t.csv"; expect 0 "" fit t.csv --vehicles "$TBONE" --out out
begin "tracks: /dev/zero"; expect 2 "/dev/zero" fit /dev/zero --vehicles "$TBONE" --out out

# Fit flags.
begin "fit: --noise-sigma-m 1e-200"; expect 2 "noise" fit "$TRAJ" --vehicles "$TBONE" --noise-sigma-m 1e-200 --out out
begin "fit: --exposure-ms nan"; expect 2 "exposure" fit "$TRAJ" --vehicles "$TBONE" --simulation-fit --exposure-ms nan --out out
begin "fit: --pre-window-s inf"; expect 2 "window" fit "$TRAJ" --vehicles "$TBONE" --pre-window-s inf --out out
begin "fit: --out empty"; expect 2 "--out" fit "$TRAJ" --vehicles "$TBONE" --out ""
begin "fit: --out is a file"; echo keep >"$D/out"; expect 2 "--out" fit "$TRAJ" --vehicles "$TBONE" --out out
begin "fit: --out under a file"; echo keep >"$D/f"; expect 2 "f" fit "$TRAJ" --vehicles "$TBONE" --out f/out
begin "fit: --out /dev/null"; expect 2 "--out" fit "$TRAJ" --vehicles "$TBONE" --out /dev/null
begin "fit: failing fit keeps the last good output"; mkdir -p "$D/out"; echo '{"previous": true}' >"$D/out/reconstruction.json"; printf 't_s,vehicle,x_m,y_m\n0,red,0,0\n0.1,red,0.1,0\n0,blue,5,5\n0.1,blue,5,5.1\n' | awk 'NR==1||1' >"$D/t.csv"; expect 2 "t.csv" fit t.csv --vehicles "$TBONE" --out out
if [ "$(id -u)" -ne 0 ]; then
  begin "fit: --out read-only"; mkdir -p "$D/ro"; chmod a-w "$D/ro"; expect 2 "ro" fit "$TRAJ" --vehicles "$TBONE" --out ro/out
fi

# Momentum problems.
mom_case() {  # mom_case NAME WANT SED
  begin "momentum: $1"; sed -e "$3" "$FIX/momentum.yaml" >"$D/p.yaml"; expect 2 "$2" momentum p.yaml
}
mom_case "mass 1e308" "mass_kg" 's/mass_kg: 1200/mass_kg: 1e308/'
mom_case "speed 1e160" "speed_mps" 's/speed_mps: 8.0/speed_mps: 1e160/'
mom_case "mass 0" "mass_kg" 's/mass_kg: 1200/mass_kg: 0/'
mom_case "heading nan" "heading_deg" 's/heading_deg: -90/heading_deg: .nan/'
mom_case "joined to itself" "joined" 's/joined: car2/joined: car1/'
mom_case "duplicate key" "duplicate key" 's/mass_kg: 1200/mass_kg: 1200\n    mass_kg: 1300/'
for answer in "car2 12 m/s" "car9: 1 m/s" "car2: 1 furlong/s" "car2: nan m/s" "energy lost: 5 cal" "car2: 1e999 m/s"; do
  begin "momentum: --answer '$answer'"; expect 2 "--answer" momentum "$FIX/momentum.yaml" --answer "$answer"
done
begin "momentum: --rtol 0"; expect 2 "--rtol" momentum "$FIX/momentum.yaml" --answer "car2: 1 m/s" --rtol 0
begin "momentum: --atol-deg nan"; expect 2 "--atol-deg" momentum "$FIX/momentum.yaml" --answer "car2: 1 m/s" --atol-deg nan
begin "momentum: binary"; head -c 3000 /dev/urandom >"$D/p.yaml"; expect 2 "p.yaml" momentum p.yaml
begin "momentum: --out /dev/full"; expect 2 "/dev/full" momentum "$FIX/momentum.yaml" --out /dev/full
begin "momentum: --out a directory"; mkdir -p "$D/out"; expect 2 "--out" momentum "$FIX/momentum.yaml" --out out

# Reports.
begin "report: missing folder"; expect 2 "nope" report nope
begin "report: empty folder"; mkdir -p "$D/empty"; expect 2 "empty" report empty
begin "report: a file"; echo x >"$D/f"; expect 2 "f" report f
begin "report: corrupt reconstruction.json"; mkdir -p "$D/rep"; printf '{"vehicles": [' >"$D/rep/reconstruction.json"; expect 2 "reconstruction.json" report rep
begin "report: binary tracks.csv"; mkdir -p "$D/rep2"; head -c 3000 /dev/urandom >"$D/rep2/tracks.csv"; expect 2 "tracks.csv" report rep2

# Calibration.
begin "calibrate: checkerboard 99999x99999"; expect 2 "--checkerboard" calibrate --checkerboard 99999x99999:0.01 --views x.png --out cam.yaml
begin "calibrate: checkerboard nan square"; expect 2 "--checkerboard" calibrate --checkerboard 9x6:nan --views x.png --out cam.yaml
for fov in 0 nan -10 1e9; do
  begin "calibrate: --fov-deg $fov"; expect 2 "--fov-deg" calibrate --points "$FIX/points.csv" --image-size 640x480 --fov-deg "$fov" --out cam.yaml
done
begin "calibrate: --image-size bad"; expect 2 "--image-size" calibrate --points "$FIX/points.csv" --image-size 640y480 --out cam.yaml
begin "calibrate: --image-size huge"; expect 2 "--image-size" calibrate --points "$FIX/points.csv" --image-size 999999x999999 --out cam.yaml
begin "calibrate: --out /dev/full"; expect 2 "/dev/full" calibrate --points "$FIX/points.csv" --image-size 640x480 --out /dev/full
begin "calibrate: --out a directory"; mkdir -p "$D/out"; expect 2 "--out" calibrate --points "$FIX/points.csv" --image-size 640x480 --out out
begin "calibrate: points binary"; head -c 2000 /dev/urandom >"$D/p.csv"; expect 2 "p.csv" calibrate --points p.csv --image-size 640x480 --out cam.yaml
begin "calibrate: points nan"; printf 'u_px,v_px,x_m,y_m\nnan,1,0,0\n1,1,1,0\n2,2,1,1\n3,3,0,1\n' >"$D/p.csv"; expect 2 "p.csv" calibrate --points p.csv --image-size 640x480 --out cam.yaml
begin "calibrate: trk billion laughs"; {
  echo '<?xml version="1.0"?><!DOCTYPE lolz [<!ENTITY lol "lol">'
  echo '<!ENTITY lol2 "&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;">'
  echo '<!ENTITY lol3 "&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;">'
  echo '<!ENTITY lol4 "&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;">'
  echo '<!ENTITY lol5 "&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;">]>'
  echo '<object class="org.opensourcephysics.cabrillo.tracker.TrackerPanel"><property name="x">&lol5;</property></object>'
} >"$D/p.trk"; expect 2 "p.trk" calibrate --trk p.trk --image-size 640x480 --out cam.yaml
begin "calibrate: trk binary"; head -c 5000 /dev/urandom >"$D/p.trk"; expect 2 "p.trk" calibrate --trk p.trk --image-size 640x480 --out cam.yaml
begin "calibrate: trk /dev/zero"; expect 2 "/dev/zero" calibrate --trk /dev/zero --image-size 640x480 --out cam.yaml

# Camera files and tracking.
begin "track: camera translation 1e308"; awk '/camera_from_world_translation_m/{t=1} t&&/data:/{print "   data: [ 0., 0., 1e308 ]"; skip=1; next} skip&&/^ +[-0-9]/{next} {skip=0; print}' "$CAM" >"$D/cam.yaml"; expect 2 "cam.yaml" track "$FOOTAGE" --camera cam.yaml --vehicles "$TBONE" --out out
begin "track: camera focal nan"; sed 's/data: \[ [0-9.e+-]*, 0\., /data: [ .nan, 0., /' "$CAM" >"$D/cam.yaml"; expect 2 "cam.yaml" track "$FOOTAGE" --camera cam.yaml --vehicles "$TBONE" --out out
begin "track: camera binary"; head -c 3000 /dev/urandom >"$D/cam.yaml"; expect 2 "cam.yaml" track x.mp4 --camera cam.yaml --vehicles "$TBONE" --out out
begin "track: video missing"; expect 2 "nope.mp4" track nope.mp4 --camera "$CAM" --vehicles "$TBONE" --out out
begin "track: video is text"; cp "$TBONE" "$D/v.mp4"; expect 2 "v.mp4" track v.mp4 --camera "$CAM" --vehicles "$TBONE" --out out
begin "track: video is a directory"; mkdir -p "$D/v.mp4"; expect 2 "v.mp4" track v.mp4 --camera "$CAM" --vehicles "$TBONE" --out out
begin "track: camera of another size"; expect 2 "image_width" track "$ROOT/datasets/real/pucks_collide/videos/PucksCollide.mp4" --camera "$CAM" --vehicles "$PUCKS" --out out
begin "track: --out is a file"; echo keep >"$D/out"; expect 2 "--out" track "$FOOTAGE" --camera "$CAM" --vehicles "$TBONE" --out out
begin "track: --trk-unit without --trk"; expect 2 "--trk-unit" track x.mp4 --camera c.yaml --trk-unit cm --vehicles "$TBONE" --out out
begin "track: two vehicles of one colour"; tbone_with s.yaml 's/color: blue/color: red/'; expect 2 "s.yaml" track "$FOOTAGE" --camera "$CAM" --vehicles s.yaml --mode color --out out
begin "track: aruco without ids"; expect 2 "aruco_id" track "$FOOTAGE" --camera "$CAM" --vehicles "$TBONE" --mode aruco --out out
# Clips as teachers bring them (video/clip.h, video/trz.h).
begin "track: image pattern matching nothing"; expect 2 "img%03d.png" track "img%03d.png" --fps 30 --camera "$CAM" --vehicles "$TBONE" --out out
begin "track: image pattern with %s"; expect 2 "not an image pattern" track "img%s.png" --fps 30 --camera "$CAM" --vehicles "$TBONE" --out out
begin "track: image sequence without --fps"; mkdir -p "$D/seq"; ffmpeg -loglevel error -y -i "$FOOTAGE" -frames:v 3 "$D/seq/f%03d.png"; expect 2 "--fps" track "seq/f%03d.png" --camera "$CAM" --vehicles "$TBONE" --out out
begin "track: .trz that is not a zip"; cp "$TBONE" "$D/b.trz"; expect 2 "b.trz" track b.trz --vehicles "$TBONE" --out out
begin "track: .trz without a .trk"; python3 -c "import zipfile; zipfile.ZipFile('$D/b.trz','w').writestr('readme.txt','hi')"; expect 2 "no Tracker project" track b.trz --vehicles "$TBONE" --out out
begin "track: .trz naming a missing clip"; python3 -c "
import zipfile
t=open('$ROOT/datasets/real/pucks_collide/PucksCollide.trk').read() if __import__('os').path.exists('$ROOT/datasets/real/pucks_collide/PucksCollide.trk') else ''
zipfile.ZipFile('$D/b.trz','w').writestr('p.trk', t)"; expect 2 "b.trz" track b.trz --trk-unit cm --vehicles "$TBONE" --out out
begin "track: .trk naming a missing clip"; cp "$ROOT/datasets/real/pucks_collide/PucksCollide.trk" "$D/p.trk" 2>/dev/null || echo "<x/>" >"$D/p.trk"; expect 2 "p.trk" track p.trk --trk-unit cm --vehicles "$TBONE" --out out
begin "track: --init outside the frame"; tbone_with s.yaml 's/color: blue/color: red/'; expect 2 "--init" track "$FOOTAGE" --camera "$CAM" --vehicles s.yaml --init red:99999,5 --out out
begin "track: --init of an unknown vehicle"; tbone_with s.yaml 's/color: blue/color: red/'; expect 2 "--init" track "$FOOTAGE" --camera "$CAM" --vehicles s.yaml --init nobody:5,5 --out out
begin "track: --fps nan"; expect 2 "--fps" track x.mp4 --fps nan --camera "$CAM" --vehicles "$TBONE" --out out
begin "track: --trk-out without a project"; expect 2 "--trk-out" track "$FOOTAGE" --camera "$CAM" --vehicles "$TBONE" --trk-out --out out
begin "markers: charuco 99999x99999"; expect 2 "--charuco" markers --charuco 99999x99999:0.03:0.02 --out out
begin "markers: nothing to print"; expect 2 "--vehicles" markers --out out
begin "markers: tag side nan"; expect 2 "--tag-side-m" markers --vehicles "$TBONE" --tag-side-m nan --out out
begin "markers: paper a5"; expect 2 "--paper" markers --vehicles "$TBONE" --paper a5 --out out
begin "markers: tag too large for Letter"; expect 2 "--tag-side-m" markers --vehicles "$ROOT/datasets/scenarios/classroom.yaml" --tag-side-m 0.16 --paper letter --out out

# The command line.
begin "cli: unknown command"; expect 2 "" frobnicate
begin "cli: unknown flag"; expect 2 "" simulate "$TBONE" --out out --frob
begin "cli: no command"; expect 2 "" 
begin "simulate: --out empty"; expect 2 "--out" simulate "$TBONE" --out ""
begin "simulate: --out /dev/full"; expect 2 "--out" simulate "$TBONE" --out /dev/full
begin "simulate: keeps the last good output"; mkdir -p "$D/out"; echo previous >"$D/out/trajectory.csv"; tbone_with s.yaml 's/mass_kg: 0.6/mass_kg: -1/'; expect 2 "mass_kg" simulate s.yaml --out out
begin "simulate: odd but good (heading 3600)"; tbone_with s.yaml 's/heading_deg: 0,/heading_deg: 3600,/'; expect 0 "" simulate s.yaml --out out
begin "render: --out is a file"; echo keep >"$D/out"; expect 2 "--out" render "$TBONE" --out out
begin "render: --out under a file"; echo keep >"$D/f"; expect 2 "f" render "$TBONE" --out f/out
begin "render: --out empty"; expect 2 "--out" render "$TBONE" --out ""
begin "render: --fps nan"; expect 2 "fps" render "$TBONE" --fps nan --out out
begin "render: --distortion of 3"; expect 2 "--distortion" render "$TBONE" --distortion 0.1,0.2,0.3 --out out
begin "demo: --out is a file"; echo keep >"$D/out"; expect 2 "--out" demo --out out
begin "demo: --tilt-deg nan"; expect 2 "--tilt-deg" demo --tilt-deg nan --out out
begin "reconstruct: robots in a vehicles-only file for simulation fit"; printf 'vehicles:\n  - {name: a, body: robot}\n' >"$D/robots.yaml"; expect 2 "robots.yaml:2: body" reconstruct x.mp4 --camera c.yaml --vehicles "$D/robots.yaml" --simulation-fit --out out
begin "reconstruct: a puck with no diameter"; printf 'vehicles:\n  - {name: a, body: puck}\n' >"$D/v.yaml"; expect 2 "diameter_m" reconstruct x.mp4 --camera c.yaml --vehicles "$D/v.yaml" --out out
begin "reconstruct: a negative floor friction"; printf 'floor: {friction: -0.2}\nvehicles:\n  - {name: a}\n' >"$D/v.yaml"; expect 2 "floor.friction" reconstruct x.mp4 --camera c.yaml --vehicles "$D/v.yaml" --out out
begin "reconstruct: --about not a point"; expect 2 "--about" reconstruct x.mp4 --camera c.yaml --vehicles "$PUCKS" --about 0.1 --out out

# Identifying the robot's program, and designing the experiment.
LAMP=$ROOT/datasets/scenarios/lamp-robot.yaml
lamp_tracks() {  # $1: the vehicle's name; 12 rows of a robot moving along x
  echo "t_s,vehicle,x_m,y_m" >"$D/t.csv"
  for i in $(seq 0 11); do echo "$i,$1,0.0$i,0" >>"$D/t.csv"; done
}
begin "identify: a scenario without lamps"; grep -v '^lights:' "$LAMP" >"$D/s.yaml"; lamp_tracks robot; expect 2 "s.yaml" identify t.csv --scenario s.yaml --out out
begin "identify: unknown controller in a hypothesis"; lamp_tracks robot; echo "controller: curiosity" >"$D/h.yaml"; expect 2 "h.yaml" identify t.csv --scenario "$LAMP" --hypothesis h.yaml --out out
begin "identify: a hypothesis with a stray field"; lamp_tracks robot; printf 'controller: love\npwm: 3\n' >"$D/h.yaml"; expect 2 "h.yaml" identify t.csv --scenario "$LAMP" --hypothesis h.yaml --out out
begin "identify: a hypothesis that is not a map"; lamp_tracks robot; echo "- love" >"$D/h.yaml"; expect 2 "h.yaml" identify t.csv --scenario "$LAMP" --hypothesis h.yaml --out out
begin "identify: tracks of a vehicle the scenario lacks"; lamp_tracks green; expect 2 "t.csv" identify t.csv --scenario "$LAMP" --out out
begin "identify: a vehicles-only file"; lamp_tracks robot; expect 2 "pucks.yaml" identify t.csv --scenario "$PUCKS" --out out
begin "identify: --noise-sigma-m nan"; lamp_tracks robot; expect 2 "--noise-sigma-m" identify t.csv --scenario "$LAMP" --noise-sigma-m nan --out out
begin "identify: keeps the last good output"; mkdir -p "$D/out"; echo previous >"$D/out/identify.json"; lamp_tracks green; expect 2 "t.csv" identify t.csv --scenario "$LAMP" --out out
begin "experiment: one hypothesis"; expect 2 "--hypotheses" experiment --scenario "$LAMP" --hypotheses love --out out
begin "experiment: none:300"; expect 2 "--hypotheses" experiment --scenario "$LAMP" --hypotheses love,none:300 --out out
begin "experiment: --grid-m 0"; expect 2 "--grid-m" experiment --scenario "$LAMP" --grid-m 0 --out out
begin "experiment: a scenario without lamps"; grep -v '^lights:' "$LAMP" >"$D/s.yaml"; expect 2 "s.yaml" experiment --scenario s.yaml --out out

# homework make / check: a bad spec, roster or key is refused (exit 2, nothing
# written); hostile submissions are listed in errors.csv and the class is
# graded (exit 0).
HWSPEC=$ROOT/datasets/homework/momentum.yaml
printf 'student\ns1\ns2\n' >"$FIX/roster.csv"
"$BIN" homework make "$HWSPEC" --roster "$FIX/roster.csv" --out "$FIX/hw" >/dev/null 2>&1
begin "homework make: spec without base"; grep -v -e '^base:' -e '^  momentum:' "$HWSPEC" >"$D/s.yaml"; expect 2 "s.yaml" homework make s.yaml --roster "$FIX/roster.csv" --out out
begin "homework make: binary spec"; head -c 3000 /dev/urandom >"$D/s.yaml"; expect 2 "s.yaml" homework make s.yaml --roster "$FIX/roster.csv" --out out
begin "homework make: roster id ../x"; printf 'student\n../x\n' >"$D/r.csv"; expect 2 "r.csv:2" homework make "$HWSPEC" --roster r.csv --out out
begin "homework make: roster id twice"; printf 'student\na\na\n' >"$D/r.csv"; expect 2 "r.csv:3" homework make "$HWSPEC" --roster r.csv --out out
begin "homework make: roster in UTF-16"; printf '\xff\xfes\x00t\x00\n\x00' >"$D/r.csv"; expect 2 "r.csv" homework make "$HWSPEC" --roster r.csv --out out
begin "homework check: key not JSON"; echo '{"crashlab_homework_key": 1' >"$D/k.json"; expect 2 "k.json" homework check k.json --out out
begin "homework check: key is a roster"; expect 2 "roster.csv" homework check "$FIX/roster.csv" --out out
begin "homework check: hostile submissions"
python3 - "$D" <<'PY'
import sys, zipfile
d = sys.argv[1]
with zipfile.ZipFile(d + "/class.zip", "w") as z:
    z.writestr("../../slip.csv", "student,question,answer\ns1,heading,1\n")
    z.writestr("ok/s2.csv", "student,question,answer\ns2,heading,1\n")
laughs = '<?xml version="1.0"?><!DOCTYPE l [<!ENTITY a "aaaaaaaaaa">' + ''.join(
    '<!ENTITY %s "%s">' % (chr(98 + i), ('&%s;' % chr(97 + i)) * 10) for i in range(8)) + ']><x>&i;</x>'
open(d + "/laughs.trk", "w").write(laughs)
open(d + "/u16.csv", "wb").write("student,question,answer\n".encode("utf-16"))
PY
truncate -s 1G "$D/huge.csv"; head -c 2000 /dev/urandom >"$D/junk.yaml"
expect 0 "" homework check "$FIX/hw/key.json" class.zip laughs.trk u16.csv huge.csv junk.yaml --out out
[ -e "$WORK/slip.csv" ] || [ -e "$D/../slip.csv" ] && fail "a zip entry was written outside"
[ "$(grep -c -e slip.csv -e laughs.trk -e u16.csv -e huge.csv -e junk.yaml "$D/out/errors.csv" 2>/dev/null)" = 5 ] || fail "errors.csv does not name every bad file"

# ------------------------------------------------------------------ spreadsheet formulas
# Cells a spreadsheet would run as formulas (OWASP's CSV injection: = + - @
# tab CR first): every CSV written holds them as text (a leading '), plain
# numbers stay numbers, and crashlab reads its own files back as given.
formula_cells() {  # formula_cells FILE...: fails the case for a cell a spreadsheet would run
  local bad
  bad=$(python3 - "$@" <<'PY'
import csv, re, sys
number = re.compile(r'-?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$')
for name in sys.argv[1:]:
    for row in csv.reader(open(name, newline='', encoding='utf-8')):
        for cell in row:
            if cell and cell[0] in '=+-@\t\r' and not number.match(cell):
                print('%s: %r' % (name.rsplit('/', 1)[-1], cell))
PY
  )
  [ -z "$bad" ] || fail "a formula cell: $(echo "$bad" | head -n 2 | tr '\n' ' ')"
}
begin "homework check: formula answers, ids and names stay text"
printf 'student,name\n-1-1,=1+1\nx2,"@SUM(A1)"\n' >"$D/r.csv"
"$BIN" homework make "$HWSPEC" --roster "$D/r.csv" --out "$D/hw" >/dev/null 2>&1 || fail "homework make refused the roster"
printf 'student: "-1-1"\nanswers:\n  heading: "12 deg\\nor 13"\n  p_total: "-1+cmd|'"'"' /C calc'"'"'!A0"\n  velocity: "-2+3"\n' >"$D/a.yaml"
printf 'student: x2\nanswers:\n  heading: "\\t=1+1"\n  lost: "-1.2e+05 J"\n  ke1: -12\n' >"$D/b.yaml"
expect 0 "" homework check hw/key.json a.yaml b.yaml --out out
formula_cells "$D/out/grades.csv" "$D/out/summary.csv" "$D/out/gradebook.csv" "$D/out/errors.csv"
grep -q "'-1+cmd" "$D/out/grades.csv" || fail "grades.csv lost the guarded answer"
FORMULAS=$D
begin "report: grades.csv whose answers hold a line break and formulas"
cp -r "$FORMULAS/out" "$D/out"; expect 0 "" report out
begin "simulate: vehicles named as formulas"
tbone_with s.yaml 's/  - name: red/  - name: "=1+1"/; s/  - name: blue/  - name: "-2+3"/'
expect 0 "" simulate s.yaml --out out
formula_cells "$D/out/trajectory.csv"
FORMULAS=$D
begin "fit: tracks of vehicles named as formulas read back"
expect 0 "" fit "$FORMULAS/out/trajectory.csv" --vehicles "$FORMULAS/s.yaml" --out out
formula_cells "$D/out/motion.csv"
# Issue #22, item 5: names that become file names, full disks, partial
# outputs, hangs, accepted nonsense, internal errors, early interrupts.
tags_vehicles() {  # $1: a vehicle's name
  printf 'vehicles:\n  - {name: "%s", mass_kg: 0.5, marker: {aruco_id: 3}}\n' "$1" >"$D/v.yaml"
}
escaped() {  # any file named *escaped* outside an out/ folder
  find "$WORK" -name '*escaped*' ! -path '*/out/*' -print 2>/dev/null | head -n 1
}
for name in "/../../escaped" "x/../../../escaped2"; do
  begin "markers: vehicle named '$name'"; mkdir -p "$D/a/b/c"; D=$D/a/b/c; tags_vehicles "$name"
  expect 0 "" markers --vehicles v.yaml --out out
  [ -z "$(escaped)" ] || fail "wrote $(escaped) outside --out"
  grep -qF "vehicle $name" "$D/out/vehicle_tags_1.svg" || fail "no sheet in --out"
done
begin "markers: vehicles a/b and a_b on one sheet"; printf 'vehicles:\n  - {name: "a/b", mass_kg: 0.5, marker: {aruco_id: 3}}\n  - {name: "a_b", mass_kg: 0.5, marker: {aruco_id: 4}}\n' >"$D/v.yaml"; expect 0 "" markers --vehicles v.yaml --out out
grep -qF "vehicle a/b" "$D/out/vehicle_tags_1.svg" && grep -qF "vehicle a_b" "$D/out/vehicle_tags_1.svg" || fail "not both on the sheet"
begin "scenario: a NUL in a name"; tbone_with s.yaml 's/name: red/name: "r\\0ed"/'; expect 2 "name" simulate s.yaml --out out
begin "scenario: an ESC in a name"; tbone_with s.yaml 's/name: red/name: "r\\e[31med"/'; expect 2 "name" simulate s.yaml --out out
for gain in .nan 1e300; do
  begin "scenario: custom gains $gain"; tbone_with s.yaml "s/    controller: love/    controller: custom\n    gains: [[$gain, 0], [0, 1]]\n    bias: [0, 0]/"; expect 2 "gains" simulate s.yaml --out out
  begin "identify: custom hypothesis gains $gain"; lamp_tracks robot; printf 'controller: custom\ngains: [[%s, 0], [0, 1]]\nbias: [0, 0]\n' "$gain" >"$D/h.yaml"; expect 2 "h.yaml" identify t.csv --scenario "$LAMP" --hypothesis h.yaml --out out
done
begin "experiment: love,love"; expect 2 "--hypotheses" experiment --scenario "$LAMP" --hypotheses love,love --out out
begin "experiment: love,,fear"; expect 2 "--hypotheses" experiment --scenario "$LAMP" --hypotheses love,,fear --out out
begin "track: --init twice for one vehicle"; tbone_with s.yaml 's/color: blue/color: red/'; expect 2 "--init" track "$FOOTAGE" --camera "$CAM" --vehicles s.yaml --init red:5,5 --init red:6,6 --out out
begin "reconstruct: --simulation-fit --no-simulation-fit"; expect 2 "simulation-fit" reconstruct "$FOOTAGE" --camera "$CAM" --vehicles "$TBONE" --simulation-fit --no-simulation-fit --out out
begin "momentum: --answer ''"; expect 2 "--answer" momentum "$FIX/momentum.yaml" --answer ''
begin "homework make: a speed varied to 1e6 m/s"; sed -e "s|momentum: intersection.yaml|momentum: $ROOT/datasets/homework/intersection.yaml|" -e 's/field: car1.before.speed_mps, min: 6.0, max: 12.0, step: 0.1/field: car1.before.speed_mps, min: 6.0, max: 1e6, step: 1000/' "$HWSPEC" >"$D/s.yaml"; expect 2 "max" homework make s.yaml --roster "$FIX/roster.csv" --out out
begin "report: 1e999 in reconstruction.json"; mkdir -p "$D/rep"; printf '{"vehicles": [],\n "x": 1e999}\n' >"$D/rep/reconstruction.json"; expect 2 "reconstruction.json:2" report rep
begin "calibrate: a PNG declaring 100000x100000"; python3 - "$D/big.png" <<'PY'
import struct, sys, zlib
def chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 100000, 100000, 8, 2, 0, 0, 0))
png += chunk(b"IDAT", zlib.compress(b"\0" * 1000)) + chunk(b"IEND", b"")
open(sys.argv[1], "wb").write(png)
PY
expect 2 "big.png" calibrate --points "$FIX/points.csv" --image big.png --out cam.yaml
begin "calibrate: views of a PNG declaring 100000x100000"; cp "$WORK/case$((tried - 1))/big.png" "$D/"; expect 2 "big.png" calibrate --checkerboard 9x6:0.02 --views big.png --out cam.yaml
begin "scenario: a million unclosed ["; head -c 1000000 /dev/zero | tr '\0' '[' >"$D/s.yaml"; expect 2 "nested deeper" simulate s.yaml --out out

# Inputs that are FIFOs with no writer: refused before they are opened.
fifo_case() {  # fifo_case NAME FILE ARGS...
  begin "$1: a FIFO"; mkfifo "$D/$2"; shift 2; expect 2 "FIFO" "$@"
}
fifo_case "scenario" s.yaml simulate s.yaml --out out
fifo_case "roster" r.csv homework make "$HWSPEC" --roster r.csv --out out
fifo_case "homework key" k.json homework check k.json --out out
fifo_case "clip" v.mp4 track v.mp4 --camera "$CAM" --vehicles "$TBONE" --out out
fifo_case "image in a sequence" img000.png track img000.png --fps 30 --camera "$CAM" --vehicles "$TBONE" --out out
fifo_case "calibrate --image" i.png calibrate --points "$FIX/points.csv" --image i.png --out cam.yaml
fifo_case "tracks" t.csv fit t.csv --vehicles "$TBONE" --out out
begin "homework check: an answers FIFO"; mkfifo "$D/a.csv"; expect 0 "" homework check "$FIX/hw/key.json" a.csv --out out
grep -q 'a.csv' "$D/out/errors.csv" 2>/dev/null || fail "errors.csv does not name the FIFO"

# Many rows: refused at once, naming the file.
begin "fit --simulation-fit: 10^6 rows"; awk 'BEGIN{print "t_s,vehicle,x_m,y_m"; for(i=0;i<500000;i++){printf "%.4f,red,%.6f,0\n%.4f,blue,1,%.6f\n", i*1e-4, i*1e-6, i*1e-4, i*1e-6}}' >"$D/t.csv"; expect 2 "t.csv" fit t.csv --vehicles "$TBONE" --simulation-fit --out out
begin "identify: 10^6 rows"; awk 'BEGIN{print "t_s,vehicle,x_m,y_m"; for(i=0;i<1000000;i++) printf "%.4f,robot,%.6f,0\n", i*1e-4, i*1e-6}' >"$D/t.csv"; expect 2 "t.csv" identify t.csv --scenario "$LAMP" --out out

# Damaged clips: refused (or tracked with a word), never half an output.
keep_previous() { mkdir -p "$D/out"; echo previous >"$D/out/tracks.csv"; }
frames_of() {  # frames_of DIR EXT N: N frames of the footage as images
  mkdir -p "$D/$1"; ffmpeg -loglevel error -y -i "$FOOTAGE" -frames:v "$3" "$D/$1/f%03d.$2"
}
begin "track: a clip with flipped bytes"; keep_previous; python3 - "$FOOTAGE" "$D/v.mp4" <<'PY'
import sys
b = bytearray(open(sys.argv[1], "rb").read())
for i in range(len(b) // 3, len(b) // 3 + 4000): b[i] ^= 0xff
open(sys.argv[2], "wb").write(b)
PY
expect_track() {  # runs track; exit 0 with every output, or 2 with the previous one kept
  local before; before=$(fingerprint "$D/out")
  (cd "$D" && timeout -k 5 "$TIMEOUT_S" "$BIN" track "$@" --camera "$CAM" --vehicles "$TBONE" --out out >"$D/.stdout" 2>"$D/.stderr" </dev/null)
  local rc=$?
  if [ "$rc" -eq 0 ]; then
    [ -s "$D/out/tracks.json" ] && ! grep -qx previous "$D/out/tracks.csv" || fail "exit 0 without a whole output"
    classify 0 0 "" "$before"
  else
    classify "$rc" 2 "" "$before"
  fi
}
expect_track v.mp4
begin "track: a zero-byte image in a sequence"; keep_previous; frames_of seq png 6; : >"$D/seq/f003.png"; expect 2 "f003.png" track seq/f%03d.png --fps 30 --camera "$CAM" --vehicles "$TBONE" --out out
begin "track: an image of another size in a sequence"; keep_previous; frames_of seq png 6; ffmpeg -loglevel error -y -i "$D/seq/f003.png" -vf scale=320:180 "$D/x.png"; mv "$D/x.png" "$D/seq/f003.png"; expect 2 "f003.png" track seq/f%03d.png --fps 30 --camera "$CAM" --vehicles "$TBONE" --out out
corrupt_jpeg() {  # corrupt_jpeg FILE: 600 bytes of its scan overwritten
  python3 - "$1" <<'PY'
import random, sys
b = bytearray(open(sys.argv[1], "rb").read())
random.seed(5)
start = len(b) // 2
for i in range(start, min(len(b) - 2, start + 600)): b[i] = random.randrange(256)
open(sys.argv[1], "wb").write(b)
PY
}
begin "track: a corrupted JPEG mid-sequence"; keep_previous; frames_of seq jpg 6; corrupt_jpeg "$D/seq/f003.jpg"; expect 2 "f003.jpg: frame 2" track seq/f%03d.jpg --fps 30 --camera "$CAM" --vehicles "$TBONE" --out out
begin "track: a corrupted JPEG inside a .trz"; keep_previous; python3 - "$ROOT/datasets/real/collision_tethered/collision_tethered.trz" "$D/b.trz" <<'PY'
import random, sys, zipfile
random.seed(5)
with zipfile.ZipFile(sys.argv[1]) as src, zipfile.ZipFile(sys.argv[2], "w") as dst:
    for info in src.infolist():
        data = bytearray(src.read(info))
        if info.filename.endswith("tethered05.jpg"):
            start = len(data) // 2
            for i in range(start, start + 600): data[i] = random.randrange(256)
        dst.writestr(info, bytes(data))
PY
expect 2 "tethered05.jpg" track b.trz --vehicles "$ROOT/datasets/vehicles/tethered-pucks.yaml" --out out

# Outputs into a shared folder (sticky, world-writable, another user's file
# in it): refused before anything moves. Needs root to stage as two users.
if [ "$(id -u)" -eq 0 ] && command -v setpriv >/dev/null; then
  shared_case() {  # shared_case NAME FILE ARGS...: ARGS run as nobody into $D/shared
    begin "$1: into a shared folder"; chmod 755 "$WORK"; chmod 1777 "$D"; mkdir -p "$D/shared"; chmod 1777 "$D/shared"
    echo "root's" >"$D/shared/$2"; local file=$2; shift 2
    local before shared; before=$(fingerprint "$D/out"); shared=$(fingerprint "$D/shared")
    (cd "$D" && timeout -k 5 "$TIMEOUT_S" setpriv --reuid=nobody --regid=nogroup --clear-groups "$BIN" "$@" --out shared >"$D/.stdout" 2>"$D/.stderr" </dev/null)
    local rc=$?
    [ "$(fingerprint "$D/shared")" = "$shared" ] || fail "wrote into the shared folder, then failed"
    classify "$rc" 2 "$file" "$before"
  }
  chmod -R a+rX "$FIX"
  shared_case simulate trajectory.csv simulate "$TBONE"
  shared_case fit motion.csv fit "$TRAJ" --vehicles "$TBONE"
  shared_case track tracks.json track "$FOOTAGE" --camera "$CAM" --vehicles "$TBONE"
  shared_case "homework make" key.json homework make "$HWSPEC" --roster "$FIX/roster.csv"
fi

# An interrupt in the first milliseconds, while the executable still loads.
begin "render: SIGINT after 50 ms"
# (env: a background job of a script ignores SIGINT; crashlab is started as
# from a terminal, with SIGINT's default action.)
(cd "$D" && exec env --default-signal=INT "$BIN" render "$TBONE" --out out >"$D/.stdout" 2>"$D/.stderr" </dev/null) &
pid=$!; sleep 0.05; kill -INT "$pid" 2>/dev/null; rc=0; wait "$pid" || rc=$?
if [ "$rc" -ne 130 ] || ! grep -q 'interrupted' "$D/.stderr"; then
  crash=$((crash + 1)); fail "exit $rc without the cleanup's word (killed before its handler)"
elif [ -n "$(leftovers)" ] || [ -e "$D/out" ]; then
  partial=$((partial + 1)); fail "left behind after an early SIGINT"
else
  clean=$((clean + 1))
fi

# A file-size limit of 30 kB stands in for a full disk (SIGXFSZ ignored, so
# write() fails): the overlay video cannot be written whole.
begin "track --overlay: disk full (ulimit -f)"; keep_previous
before=$(fingerprint "$D/out")
(cd "$D" && ulimit -f 30 && timeout -k 5 "$TIMEOUT_S" "$BIN" track "$FOOTAGE" --camera "$CAM" --vehicles "$TBONE" --overlay --out out >"$D/.stdout" 2>"$D/.stderr" </dev/null)
classify "$?" 2 "overlay.mp4" "$before"

if [ "$QUICK" -eq 0 ]; then
  # A file-size limit stands in for a full disk: the footage cannot be written whole.
  begin "render: disk full (ulimit -f)"
  before=$(fingerprint "$D/out")
  (cd "$D" && ulimit -f 20 && timeout -k 5 "$TIMEOUT_S" "$BIN" render "$TBONE" --out out >"$D/.stdout" 2>"$D/.stderr" </dev/null)
  classify "$?" 2 "footage.mp4" "$before"
  begin "render: SIGINT"; interrupt INT render "$TBONE" --out out
  begin "render: SIGTERM"; interrupt TERM render "$TBONE" --out out
  begin "track --overlay: SIGINT"; interrupt INT track "$FOOTAGE" --camera "$CAM" --vehicles "$TBONE" --overlay --out out
  begin "reconstruct: failing fit writes no tracks"; mkdir -p "$D/out"; echo '{"previous": true}' >"$D/out/reconstruction.json"
  expect 2 "" reconstruct "$FOOTAGE" --camera "$CAM" --vehicles "$TBONE" --exclude-s 3 --out out
  begin "demo: run from another folder"; expect 0 "" demo --skip-simulation-fit --out out
fi

# ------------------------------------------------------------------ the table
printf '\n%-7s %-6s %-6s %-5s %-15s %-13s %-16s\n' tried clean crash hang "partial output" accepted-bad "unclear message"
printf '%-7s %-6s %-6s %-5s %-15s %-13s %-16s\n' "$tried" "$clean" "$crash" "$hang" "$partial" "$accepted" "$unclear"
if ((${#failures[@]})); then
  printf '\nnot clean:\n'
  printf '  %s\n' "${failures[@]}"
  exit 1
fi
exit 0
