#!/usr/bin/env bash
# A motion log that fails validation is refused before anything is published, with its file
# and line in the one error line; an undeclared unit names the column; `shipland launch`
# prints that line itself.
source "$(dirname "$0")/lib.sh"
bin=$1 paper=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
scenario_variant "$paper" "$work/short.yaml" 1.0 2.0
printf 't_s,heave_m,heading_rad,surge_mps,sway_mps\n0,0,0,1,0\n0.1,0,0,1,0\n0.1,0,0,1,0\n' > "$work/repeat.csv"
printf 't_s,heave_in,heading_rad,surge_mps,sway_mps\n0,0,0,1,0\n' > "$work/unit.csv"
check() {  # check CSV PATTERN
  local status=0
  SKIP_DEFAULT_XML_FILE=1 "$bin/vessel_motion" --config "$work/short.yaml" --domain 232 --replay "$1" > "$work/out.log" 2>&1 || status=$?
  cat "$work/out.log"
  [ "$status" -ne 0 ] || fail "$1 was accepted"
  grep -q -- "$2" "$work/out.log" || fail "the message lacks '$2'"
  ! grep -q "lockstep mode" "$work/out.log" || fail "the loop started on a refused stream"
}
check "$work/repeat.csv" "repeat.csv:4: column 1 't_s': 0.1 repeats the previous row's time"
check "$work/unit.csv" "unit.csv:1: column 2 'heave_in': unit 'in' is not declared"
# Values no reader accepts (fuzzing found a 1e12 heading looping for ever and a 1e308 heave
# flying NaN): refused with file, line and column.
fuzz=$(dirname "$0")/../fuzz/regressions/motion_csv
check "$fuzz/heading_1e12.csv" "heading_1e12.csv:3: column 3 'heading_rad': 1e12 is not allowed: |heading| must be at most 10000 rad"
check "$fuzz/heave_1e308.csv" "heave_1e308.csv:3: column 2 'heave_m': 1e308 is not allowed: |heave| must be at most 30 m"
# Through `shipland launch`, the user sees the same line from the launch itself, not only in
# logs/vessel_motion.log.
status=0
"$bin/shipland" launch "$work/short.yaml" --vessel-replay "$work/repeat.csv" --out "$work/launch" \
  --no-progress --no-plot > "$work/launch.log" 2>&1 || status=$?
cat "$work/launch.log"
[ "$status" -eq 1 ] || fail "the launch with a refused log exited $status"
grep -q "vessel_motion exited with status [0-9]*: .*repeat.csv:4: column 1 't_s': 0.1 repeats the previous row's time" "$work/launch.log" \
  || fail "the launch did not print vessel_motion's error"
sleep 0.5
assert_no_leftovers "$work/launch"
echo "bad motion logs are refused"
