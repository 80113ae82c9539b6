#!/usr/bin/env bash
# A launch that itself waits for a CPU (stopped 1.2 s, three times, in a 12 s lockstep run)
# loses datagrams on its socket, among them components' ComponentStatus, and reads what it did
# get late: it must not take a component that goes on stepping for frozen. The run ends at its
# horizon with exit 0, every step recorded, and no component reported silent. (What makes it
# hold: the status writers' 200 ms heartbeat repairs a lost status, and the launch does not judge
# silence until it has caught up after a stall of its own.)
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
# Paced at 1 kHz (a quiet machine steps an unpaced run at 2-4 kHz, and one had ended before the
# third stall): 12 s of run against about 7 s of stalls and the waits between them.
paced_variant "$paper" "$work/paper.yaml" 12.0 1000
"$shipland" launch "$work/paper.yaml" --out "$work/run" --no-progress --no-plot > "$work/launch.log" 2>&1 &
launcher=$!
wait_loop_started "$work/run/logs"
for i in 1 2 3; do
  sleep 1
  kill -STOP $launcher 2>/dev/null || fail "the run ended before stall $i (its horizon is too short for this machine)"
  sleep 1.2
  kill -CONT $launcher
done
status=0
wait $launcher || status=$?
cat "$work/launch.log"
[ "$status" -eq 0 ] || fail "the stalled launch exited $status"
! grep -q "stopped publishing ComponentStatus" "$work/launch.log" || fail "a stepping component was taken for silent"
grep -q "recording: every seq of every per-step topic, 0-12000" "$work/launch.log" || fail "not every step was recorded"
# The pace held: 12 000 steps at 1 000 a second take 12 s at least (unpaced, this machine
# steps them in 3-6 s), whatever the load.
took=$(grep -o "run took [0-9.]* s" "$work/launch.log" | awk '{print $3}')
awk -v t="$took" 'BEGIN { exit !(t >= 11.9) }' || fail "the paced run took ${took:-?} s, under its 12 s of pace"
assert_no_leftovers "$work/"
echo "a stalled launch does not take a working component for frozen"
