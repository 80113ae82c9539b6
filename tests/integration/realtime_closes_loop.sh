#!/usr/bin/env bash
# A realtime run of 5 s closes the loop, and every component reported running.
#
# Tolerance: in realtime the plant holds each command for as long as the next one takes to
# arrive, and the observer integrates over the measured steps. On this 2-core kind of machine,
# with five processes exchanging about 7,000 samples a second, the command arrives a median of
# about 1 ms after the state it answers, with bursts of up to ~100 ms. The attitude channels are
# fast and far from their bounds, so they follow the simulator closely: each angle within
# 0.02 rad of its value at t = 5 s. The altitude channel is the slowest (k1 = 0.01) and the most
# constrained (U1 <= 10 m/s^2 against 9.8 for hover); a burst of delay during the descent was
# seen to cost it up to 6 cm at 5 s. So: z_e within 7.5 cm of the simulator's, and under 10 cm
# in absolute value (it starts at 50 cm).
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
scenario_variant "$paper" "$work/paper5.yaml" 5.0
"$shipland" sim "$work/paper5.yaml" --out "$work/sim" --no-progress
"$shipland" launch "$work/paper5.yaml" --mode realtime --out "$work/rt" --no-progress --no-plot
/usr/bin/python3 - "$work/sim/summary.json" "$work/rt/summary.json" <<'PY'
import json, sys
sim, rt = (json.load(open(p)) for p in sys.argv[1:3])
assert rt["mode"] == "realtime", rt["mode"]
ok = True
for name, tol in (("z_e", 0.075), ("phi_e", 0.02), ("theta_e", 0.02), ("psi_e", 0.02)):
    a, b = sim["e1"][name]["final"], rt["e1"][name]["final"]
    print(f"{name}: sim {a:+.5f}, realtime {b:+.5f}, tolerance {tol}")
    ok = ok and abs(a - b) <= tol
ok = ok and abs(rt["e1"]["z_e"]["final"]) < 0.1
sys.exit(0 if ok else 1)
PY
# A row for every step the controller answered (a recorded LandingStatus) once estimates came, but those the export
# leaves out because the recording lacks a sample the controller used, and never more rows than
# recorded states; how many steps a loaded machine skips after stalls is a figure (the
# recording's warnings), not asserted.
rows=$(($(wc -l < "$work/rt/trajectory.csv") - 1))
# Steps answered before the observer's first estimate are not rows either (the export's "before
# the loop closed"): how many there are is a matter of which process the machine ran first (the
# first estimate at seq 89 after the first command at 32 was seen in 2 of 7 runs).
answered=$(sqlite3 "$work/rt/recording.sqlite" "SELECT COUNT(DISTINCT seq) FROM landing_status \
  WHERE seq >= (SELECT MIN(seq) FROM disturbance_estimate)")
states=$(sqlite3 "$work/rt/recording.sqlite" "SELECT COUNT(DISTINCT seq) FROM quadrotor_state")
left_out=$(/usr/bin/python3 -c "import json,sys; r=json.load(open(sys.argv[1]))['recording']['steps_left_out']; print(r['vessel_state'] + r['disturbance_estimate'])" "$work/rt/summary.json")
echo "trajectory: $rows rows; $answered steps answered, $left_out left out, $states states recorded"
[ "$rows" -gt 0 ] && [ "$rows" -ge $((answered - left_out)) ] && [ "$rows" -le "$states" ] ||
  fail "$rows realtime steps in the trajectory for $answered answered, $left_out left out, $states states"
for c in vessel_motion quadrotor_plant disturbance_observer landing_controller; do
  n=$(sqlite3 "$work/rt/recording.sqlite" "SELECT COUNT(*) FROM component_status WHERE component='$c' AND state='running'")
  [ "$n" -ge 1 ] || fail "$c never reported running"
done
assert_no_leftovers "$work/"
echo "realtime closes the loop"
