#!/usr/bin/env bash
# `shipland monitor` without --domain: with no launch on this machine it says so (exit 2); with
# one it watches that launch's domain and names it; with two it lists both and asks for
# --domain (exit 2); a launch killed by SIGKILL is no longer offered. Runs alone (RUN_SERIAL):
# another test's launch would be one more.
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
realtime_variant "$paper" "$work/rt.yaml" 20.0
launches=()
trap 'kill "${launches[@]}" 2>/dev/null || true; wait 2>/dev/null || true' EXIT

rc=0; "$shipland" monitor --once > "$work/none.log" 2>&1 || rc=$?
[ "$rc" -eq 2 ] || { cat "$work/none.log"; fail "no launch: monitor exited $rc, not 2"; }
grep -q "no shipland launch is running on this machine: give --domain" "$work/none.log" \
  || { cat "$work/none.log"; fail "no launch: not said"; }

start_launch() {  # start_launch NAME: a realtime launch in the background, until its loop runs
  "$shipland" launch "$work/rt.yaml" --out "$work/$1" --no-plot --no-progress > "$work/$1.log" 2>&1 &
  launches+=($!)
  wait_loop_started "$work/$1/logs"
}
domain_of() { sed -n 's/.* mode on domain \([0-9]*\):.*/\1/p' "$work/$1.log" | head -1; }

start_launch one
d1=$(domain_of one)
[ -n "$d1" ] || fail "the launch did not say its domain"
rc=0; "$shipland" monitor --once > "$work/attach.log" 2>&1 || rc=$?
cat "$work/attach.log"
grep -q "watching domain $d1: the launch of $work/rt.yaml (pid ${launches[0]}, host local, out $work/one)" \
  "$work/attach.log" || fail "one launch: the monitor did not name the launch and its domain $d1"
for c in vessel_motion quadrotor_plant disturbance_observer landing_controller recorder; do
  grep -q "$c" "$work/attach.log" || fail "one launch: $c not in the monitor's table"
done
grep -q "a component is missing" "$work/attach.log" && fail "one launch: the monitor misses a component"

start_launch two
d2=$(domain_of two)
[ "$d1" != "$d2" ] || fail "two launches on one domain $d1"
rc=0; "$shipland" monitor --once > "$work/two.log" 2>&1 || rc=$?
cat "$work/two.log"
[ "$rc" -eq 2 ] || fail "two launches: monitor exited $rc, not 2"
grep -q "2 shipland launches are running on this machine; say which with --domain" "$work/two.log" \
  || fail "two launches: no question"
grep -q -- "--domain $d1: $work/rt.yaml (pid ${launches[0]}" "$work/two.log" || fail "launch one not listed"
grep -q -- "--domain $d2: $work/rt.yaml (pid ${launches[1]}" "$work/two.log" || fail "launch two not listed"

# A launch that dies without cleaning up is not offered (its processes die with it).
kill -KILL "${launches[0]}"
sleep 0.5
rc=0; "$shipland" monitor --once > "$work/after.log" 2>&1 || rc=$?
grep -q "watching domain $d2: the launch of" "$work/after.log" \
  || { cat "$work/after.log"; fail "after the SIGKILL: not attached to the remaining launch"; }
echo "monitor: attaches to the one launch, asks between two, forgets a dead one"
