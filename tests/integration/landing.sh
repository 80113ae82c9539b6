#!/usr/bin/env bash
# A landing on a sea-state-4 deck (configs/sea_state_4.yaml, its descent from the 3 m hold at
# t = 4 s while the loop over the deck catches the ship, its landing window on 8 s of history,
# 14 s, the observer on the applied command: controller.anti_windup): the four processes in
# lockstep equal `shipland sim` to 1e-9 (the deck forecast included: trajectory.csv fc_*),
# touchdown and rest on the deck included (the plant reads the vessel's state only here); the
# recording holds the one touchdown the plant published, as sim's summary.json has it; the
# landing's phases end at TOUCHDOWN; a run without gear does not give the plant the vessel.
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
configs=$(cd "$(dirname "$paper")" && pwd)
scenario_variant "$configs/sea_state_4.yaml" "$work/land.yaml" 14.0
# Seed 4: a sea whose deck the window lets the final descent begin at 8.6 s (at seed 1 the deck
# heaves at about 1 m/s through 16 s and the descent waits at the final height)
sed -i 's/^  seed: 1$/  seed: 4/' "$work/land.yaml"
grep -q "^  seed: 4" "$work/land.yaml" || fail "could not set the seed"
sed -i 's/^  descent_start_s: 20.0 /  descent_start_s: 4.0 /' "$work/land.yaml"
# The landing window on a short history (its first fit at 8 s, the final height reached at 8.4 s)
sed -i -e 's/^  window: .*/  window: {predictor: {order: 10, window_s: 8.0, first_fit_s: 8.0}}/' \
  -e '/^    predictor: {first_fit_s: [0-9]*}/d' "$work/land.yaml"
grep -q "first_fit_s: 8.0" "$work/land.yaml" || fail "could not shorten the window's history"
sed -i "s/^controller:$/controller:\n  anti_windup: true/" "$work/land.yaml"  # the observer on U in lockstep too
grep -q "anti_windup: true" "$work/land.yaml" || fail "could not turn the anti-windup on"
grep -q "^  descent_start_s: 4.0 " "$work/land.yaml" || fail "could not move the descent"
"$shipland" sim "$work/land.yaml" --out "$work/sim" --no-progress
"$shipland" launch "$work/land.yaml" --out "$work/launch" --no-progress --no-plot \
  > "$work/launch.log" 2>&1 || { cat "$work/launch.log"; fail "the landing launch failed"; }
"$shipland" compare "$work/launch/trajectory.csv" "$work/sim/trajectory.csv" --tolerance 1e-9
rec=$work/launch/recording.sqlite
rows=$(sqlite3 "$rec" "SELECT COUNT(*) FROM touchdown")
[ "$rows" -eq 1 ] || fail "the recording holds $rows touchdowns, not one"
grep -q "touchdown at t = " "$work/launch/logs/quadrotor_plant.log" \
  || fail "the plant did not log its touchdown"
/usr/bin/python3 - "$rec" "$work/sim/summary.json" "$work/launch/summary.json" <<'PY' \
  || fail "the touchdown as recorded"
import json, sqlite3, sys
db = sqlite3.connect(sys.argv[1])
seq, t, sink, miss = db.execute(
    "SELECT seq, sim_time_s, sink_speed_mps, miss_distance_m FROM touchdown").fetchone()
sim = json.load(open(sys.argv[2]))["landing"]["touchdown"]
launch = json.load(open(sys.argv[3]))["landing"]
print(f"touchdown at {t:.3f} s (step {seq}): sink {sink:.4f} m/s, miss {miss:.2f} m")
assert seq == sim["step"] and abs(t - sim["t_s"]) < 1e-12, (seq, t, sim)
assert abs(sink - sim["sink_speed_mps"]) < 1e-9 and abs(miss - sim["miss_distance_m"]) < 1e-9
assert launch["touchdown"]["step"] == seq, launch
# On the deck from the touchdown's step on, never before; the phases end at TOUCHDOWN.
first = db.execute("SELECT MIN(seq) FROM quadrotor_state WHERE on_deck = 1").fetchone()[0]
off_after = db.execute("SELECT COUNT(*) FROM quadrotor_state WHERE on_deck = 0 AND seq > ?",
                       (first,)).fetchone()[0]
assert first == seq and off_after == 0, (first, seq, off_after)
phases = [p for (p,) in db.execute(
    "SELECT landing_phase FROM landing_status ORDER BY seq")]
seen = [phases[0]] + [b for a, b in zip(phases, phases[1:]) if a != b]
print("phases:", seen)
assert seen == [1, 2, 3, 4], seen
# The plant read the vessel's state (its ComponentStatus lists it as an input).
inputs = db.execute("SELECT inputs FROM component_status WHERE component = "
                    "'quadrotor_plant' ORDER BY rowid DESC LIMIT 1").fetchone()[0]
assert "vessel_state" in inputs, inputs
# The statuses the monitor reads carry the landing: the phase, and the touchdown.
def figures(component):
    return json.loads(db.execute("SELECT figures FROM component_status WHERE component = ? "
                                 "ORDER BY rowid DESC LIMIT 1", (component,)).fetchone()[0])
plant, controller = figures("quadrotor_plant"), figures("landing_controller")
assert abs(plant["touchdown_t_s"] - t) < 1e-12 and plant["touchdown_within_limits"] == 1, plant
assert controller["landing_phase"] == 4, controller
# The deck forecast of the landing window went with each LandingStatus, once fitted.
n, first_fc = db.execute("SELECT COUNT(*), MIN(sim_time_s) FROM landing_status "
                         "WHERE forecast_valid = 1").fetchone()
print(f"{n} LandingStatus with a deck forecast, from t = {first_fc:.3f} s")
assert n > 1000 and 7.7 < first_fc < 8.3, (n, first_fc)  # 40 samples at 0.2 s: 7.8 s
PY
# Without gear the plant does not read the vessel.
scenario_variant "$configs/sea_state_4.yaml" "$work/nogear.yaml" 1.0
sed -i '/^  gear: {}/d' "$work/nogear.yaml"
! grep -q "gear:" "$work/nogear.yaml" || fail "could not take the gear off"
"$shipland" launch "$work/nogear.yaml" --out "$work/nogear" --no-progress --no-plot
inputs=$(sqlite3 "$work/nogear/recording.sqlite" "SELECT inputs FROM component_status WHERE \
  component = 'quadrotor_plant' ORDER BY rowid DESC LIMIT 1")
case $inputs in *vessel_state*) fail "the plant reads the vessel without gear: $inputs" ;; esac
[ "$(sqlite3 "$work/nogear/recording.sqlite" "SELECT COUNT(*) FROM touchdown")" -eq 0 ] \
  || fail "a touchdown without gear"
assert_no_leftovers "$work/"
echo "a landing is one flight in sim and in lockstep, touchdown included"
