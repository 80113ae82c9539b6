#!/usr/bin/env bash
# The four real executables in lockstep on configs/paper.yaml (10 s of simulated time) match
# `shipland sim` on the same scenario to 1e-9 in every column at every step, and the reference
# trajectory of the paper's scenario (tests/reference/, made before the roles held every
# decision) at every 50th step; the recorder lost nothing: every per-step topic has one sample
# per step (the truth tables from the states' truth); the vessel stays within its lead.
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
scenario_variant "$paper" "$work/paper10.yaml" 10.0
"$shipland" sim "$work/paper10.yaml" --out "$work/sim" --no-progress
"$shipland" launch "$work/paper10.yaml" --out "$work/launch" --no-progress --no-plot
"$shipland" compare "$work/launch/trajectory.csv" "$work/sim/trajectory.csv" --tolerance 1e-9
reference=$(dirname "$0")/../reference
/usr/bin/python3 "$reference/match_reference.py" "$reference/paper_trajectory_every50.csv" "$work/launch/trajectory.csv" 1e-9
for t in vessel_state vessel_truth quadrotor_state quadrotor_truth disturbance_estimate control_command landing_status; do
  n=$(rows "$work/launch/recording.sqlite" "$t")
  [ "$n" -eq 10001 ] || fail "$t has $n samples, expected 10001 (steps 0..10000)"
  d=$(sqlite3 "$work/launch/recording.sqlite" "SELECT COUNT(DISTINCT seq) FROM $t")
  [ "$d" -eq 10001 ] || fail "$t has $d distinct steps"
done
# The vessel runs ahead of the loop, never more than its lead (sim/topology.hpp kVesselLead = 32):
# VesselState n goes out only after ControlCommand n - 32; and every command answers a state and
# an estimate published before it (the observer's hop beside the plant's, not before it).
/usr/bin/python3 - "$work/launch/recording.sqlite" <<'PY' || fail "the loop's order"
import sqlite3, sys
db = sqlite3.connect(sys.argv[1])
def pub(t): return dict(db.execute(f"SELECT seq, publish_steady_ns FROM {t}"))
v, c, q, e = (pub(t) for t in ("vessel_state", "control_command", "quadrotor_state", "disturbance_estimate"))
early = [n for n in v if n >= 32 and v[n] < c[n - 32]]
assert not early, f"VesselState {early[:5]} before ControlCommand n - 32"
lead = max(sum(1 for m in v if v[m] < c[n]) - n for n in range(0, len(c), 97))
print(f"the vessel ran up to {lead} steps ahead of the commands (bound 32)")
assert all(q[n] <= c[n] and (n == 0 or e[n - 1] <= c[n]) for n in c), "a command before its inputs"
PY
# The recording explains itself: type names and the IDL text are stored with the samples.
types=$(sqlite3 "$work/launch/recording.sqlite" "SELECT type_name FROM topics")
grep -q 'shipland::msg::ControlCommand' <<<"$types" || fail "no type name"
idl=$(sqlite3 "$work/launch/recording.sqlite" "SELECT idl FROM topics LIMIT 1")
grep -q 'struct ControlCommand' <<<"$idl" || fail "no IDL text"
# The per-topic export.
"$shipland" export "$work/launch/recording.sqlite" --csv "$work/export"
[ "$(($(wc -l < "$work/export/control_command.csv") - 1))" -eq 10001 ] || fail "export lost rows"
"$shipland" compare "$work/export/trajectory.csv" "$work/sim/trajectory.csv" --tolerance 1e-9
assert_no_leftovers "$work/"
echo "lockstep matches sim"
