#!/usr/bin/env bash
# Ctrl-C on `shipland launch` stops every process it started; a component frozen with SIGSTOP
# (alive, but silent) is reported as having stopped publishing, and the launch fails cleanly.
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
paced_variant "$paper" "$work/paper.yaml" 60.0 1000  # the signals come by the wall clock

# 1. SIGINT, as Ctrl-C sends it.
"$shipland" launch "$work/paper.yaml" --out "$work/int" --no-progress --no-plot > "$work/int.log" 2>&1 &
launcher=$!
wait_loop_started "$work/int/logs"
sleep 1
kill -INT $launcher
status=0
wait $launcher || status=$?
cat "$work/int.log"
[ "$status" -eq 130 ] || fail "interrupted launch exited $status, expected 130"
grep -q "interrupted: stopping every component" "$work/int.log" || fail "no word of the interruption"
sleep 0.5
assert_no_leftovers "$work/"

# 2. SIGSTOP on the observer: its ComponentStatus goes quiet (UDP only: see udp_only_manifest).
udp_only_manifest "$paper" "$work/udp.yaml"
"$shipland" launch "$work/paper.yaml" --deploy "$work/udp.yaml" --out "$work/stop" --no-progress --no-plot --status-timeout 2 > "$work/stop.log" 2>&1 &
launcher=$!
wait_loop_started "$work/stop/logs"
sleep 1.5
kill -STOP "$(pgrep -f -- "disturbance_observer --config $work/paper.yaml")"
status=0
wait $launcher || status=$?
cat "$work/stop.log"
[ "$status" -eq 1 ] || fail "launch with a frozen component exited $status, expected 1"
grep -q "disturbance_observer stopped publishing ComponentStatus" "$work/stop.log" || fail "the frozen component was not named"
sleep 0.5
assert_no_leftovers "$work/"
echo "interrupt and freeze handled"
