#!/usr/bin/env bash
# The four real executables in lockstep on configs/paper.yaml (10 s of simulated time) match
# `shipland sim` on the same scenario to 1e-9 in every column at every step, and the reference
# trajectory of the paper's scenario (tests/reference/, made before the roles held every
# decision) at every 50th step; the recorder lost nothing: every per-step topic has one sample
# per step.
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
