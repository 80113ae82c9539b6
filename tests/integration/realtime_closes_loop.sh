#!/usr/bin/env bash
# A realtime run of 5 s closes the loop, and every component reported running.
#
# Tolerance: in realtime the plant holds each command for as long as it takes to arrive
# (typically one or two 1 ms steps late on this kind of machine), and the observer integrates
# over measured rather than nominal steps. Those delays are of the order of the time constants'
# thousandths, so e1 must follow the simulator's closely: at t = 5 s, |z_e| within 5 cm and each
# angle within 0.02 rad of the simulator's value, with |z_e| under 0.1 m (it starts at 0.5 m).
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
for name, tol in (("z_e", 0.05), ("phi_e", 0.02), ("theta_e", 0.02), ("psi_e", 0.02)):
    a, b = sim["e1"][name]["final"], rt["e1"][name]["final"]
    print(f"{name}: sim {a:+.5f}, realtime {b:+.5f}, tolerance {tol}")
    ok = ok and abs(a - b) <= tol
ok = ok and abs(rt["e1"]["z_e"]["final"]) < 0.1
sys.exit(0 if ok else 1)
PY
rows=$(($(wc -l < "$work/rt/trajectory.csv") - 1))
[ "$rows" -gt 4500 ] || fail "only $rows realtime steps in the trajectory"
for c in vessel_motion quadrotor_plant disturbance_observer landing_controller; do
  n=$(sqlite3 "$work/rt/recording.sqlite" "SELECT COUNT(*) FROM component_status WHERE component='$c' AND state='running'")
  [ "$n" -ge 1 ] || fail "$c never reported running"
done
assert_no_leftovers "$work/"
echo "realtime closes the loop"
