#!/usr/bin/env bash
# A vessel in waves (configs/sea_state_4.yaml, its first 5 s, the deck as its sensor measures
# it): the four processes in lockstep equal `shipland sim` to 1e-9 (vessel_motion generates the
# same sea and the same sensor errors from the same seeds), the recording carries the deck's roll
# and pitch and what the sensor got wrong, and a recording replays with them: `shipland sim` on
# a replay of the run's own recording gives the run again, truth columns included. A recording made before the deck
# had an attitude (its columns dropped) still replays, with a level deck.
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
configs=$(cd "$(dirname "$paper")" && pwd)
scenario_variant "$configs/sea_state_4.yaml" "$work/sea5.yaml" 5.0
"$shipland" sim "$work/sea5.yaml" --out "$work/sim" --no-progress
"$shipland" launch "$work/sea5.yaml" --out "$work/launch" --no-progress --no-plot
"$shipland" compare "$work/launch/trajectory.csv" "$work/sim/trajectory.csv" --tolerance 1e-9
rec=$work/launch/recording.sqlite
# The deck moves in heave, roll and pitch (a sea of Hs 2.5 m; 5 s is part of one wave).
read -r heave roll pitch <<<"$(sqlite3 -separator ' ' "$rec" \
  "SELECT MAX(z2_m) - MIN(z2_m), MAX(ABS(deck_roll_rad)), MAX(ABS(deck_pitch_rad)) FROM vessel_state")"
echo "over 5 s: heave range $heave m, roll up to $roll rad, pitch up to $pitch rad"
awk -v h="$heave" -v r="$roll" -v p="$pitch" 'BEGIN { exit !(h > 0.1 && r > 1e-3 && p > 1e-3) }' \
  || fail "the deck does not move (heave range $heave m, roll $roll, pitch $pitch rad)"
# The run's recording as the vessel source: the same deck, the same flight.
# Over waves the quadrotor starts above the deck's initial heave; over a replay at altitude_m:
# the replay starts it where the run's quadrotor started.
z1_0=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "z1") c = i } NR == 2 { print $c }' \
  "$work/sim/trajectory.csv")
replay_of() {  # replay_of RECORDING OUT.yaml: the scenario with the recording for its sea and sensor
  sed -e "s#^  waves:#  source: {kind: replay, file: $1, interpolation: linear}\n  unused:#" \
      -e "s#^  sensor:#  unused:#" \
      -e "s#^    altitude_m: 3.0 #    altitude_m: $z1_0 #" "$work/sea5.yaml" |
    awk '/^  unused:/ { skip = 1; next } skip && /^    / { next } { skip = 0; print }' > "$2"
  grep -q "kind: replay" "$2" || fail "could not make $2"
}
replay_of "$rec" "$work/replay.yaml"
"$shipland" sim "$work/replay.yaml" --out "$work/replayed" --no-progress
"$shipland" compare "$work/replayed/trajectory.csv" "$work/sim/trajectory.csv" --tolerance 1e-9
"$shipland" launch "$work/replay.yaml" --out "$work/replayed_launch" --no-progress --no-plot
n=$(sqlite3 "$work/replayed_launch/recording.sqlite" "SELECT COUNT(*) FROM vessel_state WHERE deck_roll_rad != 0")
[ "$n" -gt 4000 ] || fail "the replayed vessel lost the deck's roll ($n steps with one)"
# The air side got the deck as measured: 50 ms late, held 20 ms, noisy (5 cm RMS and more).
/usr/bin/python3 - "$work/sim/trajectory.csv" <<'PY' || fail "the deck as measured"
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
err = [float(r["z2_meas"]) - float(r["z2"]) for r in rows]
rms = math.sqrt(sum(e * e for e in err) / len(err))
print(f"heave as received less true: RMS {rms:.3f} m over {len(err)} steps")
assert 0.04 < rms < 0.3, rms
assert all(r["phi2_meas"] != r["phi2"] for r in rows[100:]), "roll not measured"
PY
# An older recording: no deck columns, no sensor error. It replays, level, with the heave it
# has, and the quadrotor flies as it did.
cp "$rec" "$work/old.sqlite"
for c in deck_roll_rad deck_pitch_rad deck_roll_rate_radps deck_pitch_rate_radps; do
  sqlite3 "$work/old.sqlite" "ALTER TABLE vessel_state DROP COLUMN $c"
done
for i in 0 1 2 3 4 5 6; do
  sqlite3 "$work/old.sqlite" "ALTER TABLE vessel_truth DROP COLUMN sensor_error_$i"
done
replay_of "$work/old.sqlite" "$work/old.yaml"
"$shipland" launch "$work/old.yaml" --out "$work/old_launch" --no-progress --no-plot
tilted=$(sqlite3 "$work/old_launch/recording.sqlite" \
  "SELECT COUNT(*) FROM vessel_state WHERE deck_roll_rad != 0 OR deck_pitch_rad != 0")
[ "$tilted" -eq 0 ] || fail "an old recording replayed with a tilted deck ($tilted steps)"
"$shipland" compare "$work/old_launch/trajectory.csv" "$work/sim/trajectory.csv" --tolerance 1e-9 \
  --columns z1 phi1 theta1 psi1 u1 v1 w1 p1 q1 r1 U0_1 U0_2 U0_3 U0_4 U_1 U_2 U_3 U_4 z2_meas w2_meas \
  || fail "the older recording's heave did not replay exactly"
assert_no_leftovers "$work/"
echo "a vessel in waves is one sea in sim, in lockstep and in replay"
