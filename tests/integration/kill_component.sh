#!/usr/bin/env bash
# Killing one component mid-run (SIGKILL) makes `shipland launch` report which one died and
# exit non-zero, and leaves no process behind.
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
paced_variant "$paper" "$work/paper.yaml" 60.0 1000  # the kill comes by the wall clock
"$shipland" launch "$work/paper.yaml" --out "$work/run" --no-progress --no-plot > "$work/launch.log" 2>&1 &
launcher=$!
# Wait until the loop runs (the controller has published commands), then kill the controller.
wait_loop_started "$work/run/logs"
sleep 1
victim=$(pgrep -f -- "landing_controller --config $work/paper.yaml") || fail "controller not running"
kill -9 $victim
status=0
wait $launcher || status=$?
cat "$work/launch.log"
[ "$status" -ne 0 ] || fail "launch exited 0 after a component was killed"
grep -q "landing_controller killed by signal 9 (SIGKILL)" "$work/launch.log" || fail "the dead component was not named"
sleep 0.5
assert_no_leftovers "$work/"
echo "a killed component is reported"
