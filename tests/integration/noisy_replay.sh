#!/usr/bin/env bash
# A ship's motion as its motion reference unit records it lands. Ten sea-state-4 seaways of
# configs/sea_state_4.yaml (`shipland sim --seed N`) are logged at 50 Hz with a typical unit's
# white noise (tools/make_mru_log.py: heave 5 cm, heave rate 2 cm/s, roll and pitch 0.05 deg;
# deck roll and pitch columns) as CSV logs and as ROS 2 bags of nav_msgs/msg/Odometry, and flown
# with the scenario's waves and sensor replaced by the log (vessel.source kind replay, noise
# measured by default): at least 9 of 10 land within landing.limits from each, and none ends
# diverged (exit 0) after resting on the deck for the rest of the 180 s. What the plant took as
# the deck is the log smoothed (within 1.5 cm of the noise-free deck), what the air side
# received is the log as recorded (within a sample's hold), and the gear stays on the deck
# without bouncing. A CSV log without x and y lands on its dead-reckoned positions. One log flown
# by the four processes in lockstep equals `shipland sim` to 1e-9. The same log declared clean
# (the old interpolation of noisy data) does not land: what the estimator and the replay's
# reading of a log as measured data are for.
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3 npm=$4
rm -rf "$work"; mkdir -p "$work"
configs=$(cd "$(dirname "$paper")" && pwd)
tools=$(cd "$(dirname "$0")/../../tools" && pwd)
mcap_dir=$(cd "$(dirname "$0")/../mcap" && pwd)
[ -d "$npm/node_modules/@mcap/core" ] \
  || fail "the npm packages of tests/mcap are not in $npm (tools/setup.sh installs them)"
export SHIPLAND_NPM=$npm

# replay_of LOG OUT.yaml [SOURCE-EXTRA]: sea state 4 with the log for its sea and sensor.
replay_of() {
  sed -e "s#^  waves:#  source: {kind: replay, file: $1${3:+, $3}}\n  unused_waves:#" \
      -e "s#^  sensor:#  unused_sensor:#" "$configs/sea_state_4.yaml" |
    /usr/bin/python3 -c "
import sys, yaml
d = yaml.safe_load(sys.stdin)
d['vessel'].pop('unused_waves'); d['vessel'].pop('unused_sensor')
yaml.safe_dump(d, open('$2', 'w'), sort_keys=False)"
  grep -q "kind: replay" "$2" || fail "could not make $2"
}

# landed RUN: the run's touchdown was within the limits (summary.json).
landed() {
  /usr/bin/python3 -c "
import json, sys
t = json.load(open('$1/summary.json'))['landing']
sys.exit(0 if t['landed'] and t['touchdown']['within_limits'] else 1)"
}

csv_landed=0 bag_landed=0
for seed in 1 2 3 4 5 6 7 8 9 10; do
  "$shipland" sim "$configs/sea_state_4.yaml" --seed "$seed" --out "$work/sea$seed" --no-progress \
    > "$work/sea$seed.log" 2>&1 || { cat "$work/sea$seed.log"; fail "seed $seed: the source run failed"; }
  /usr/bin/python3 "$tools/make_mru_log.py" "$work/sea$seed/trajectory.csv" "$work/log$seed.csv" \
    --seed "$seed" --truth "$work/truth$seed.csv"
  node "$mcap_dir/write_ros2_bag.cjs" "$work/bag$seed.mcap" --from "$work/log$seed.csv"
  replay_of "$work/log$seed.csv" "$work/csv$seed.yaml"
  replay_of "$work/bag$seed.mcap" "$work/bag$seed.yaml" "topic: /ship/odom"
  for kind in csv bag; do
    "$shipland" sim "$work/$kind$seed.yaml" --out "$work/$kind$seed" --no-progress \
      > "$work/$kind$seed.log" 2>&1 || { cat "$work/$kind$seed.log"; fail "seed $seed: the $kind replay failed"; }
    if landed "$work/$kind$seed"; then
      [ $kind = csv ] && csv_landed=$((csv_landed + 1)) || bag_landed=$((bag_landed + 1))
    fi
    grep -E "landed|not landed" "$work/$kind$seed.log" | sed "s/^/seed $seed $kind: /"
  done
  rm -f "$work/sea$seed/trajectory.csv"
done
echo "landed within the limits: $csv_landed of 10 from the CSV logs, $bag_landed of 10 from the bags"
[ "$csv_landed" -ge 9 ] || fail "only $csv_landed of 10 CSV logs landed within the limits"
[ "$bag_landed" -ge 9 ] || fail "only $bag_landed of 10 bags landed within the limits"

# The plant's deck against the noise-free one; the air side's against the log; the gear on the
# deck after the touchdown: no bounce, no slip off the deck.
/usr/bin/python3 - "$work/csv3/trajectory.csv" "$work/truth3.csv" "$work/log3.csv" <<'PY' || fail "the deck of a measured replay"
import bisect, csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
truth = list(csv.DictReader(open(sys.argv[2])))
log = list(csv.DictReader(open(sys.argv[3])))
tt = [float(r["t_s"]) for r in truth]
def at(series, t, name):
    i = bisect.bisect_right(tt, t) - 1
    return float(series[i][name])
sq = {"z2": 0.0, "phi2": 0.0}
worst_meas = 0.0
n = 0
for r in rows[5000:-5000:20]:  # away from the ends, where the smoother starts at rest
    t = float(r["t"])
    i = bisect.bisect_right(tt, t) - 1
    if abs(tt[i] - t) > 1e-9:
        continue
    sq["z2"] += (float(r["z2"]) - float(truth[i]["heave_m"])) ** 2
    sq["phi2"] += (float(r["phi2"]) - math.radians(float(truth[i]["roll_deg"]))) ** 2
    n += 1
    # Received: the log's sample at or before t - 50 ms.
    j = bisect.bisect_right(tt, t - 0.05 + 1e-9) - 1
    worst_meas = max(worst_meas, abs(float(r["z2_meas"]) - float(log[j]["heave_m"])))
rms_z = math.sqrt(sq["z2"] / n)
rms_roll = math.degrees(math.sqrt(sq["phi2"] / n))
print(f"the plant's deck against the noise-free one: heave RMS {rms_z * 100:.2f} cm, roll RMS "
      f"{rms_roll:.4f} deg over {n} samples; received heave against the log: {worst_meas:.2e} m")
assert rms_z < 0.015, rms_z
assert rms_roll < 0.03, rms_roll
assert worst_meas < 1e-9, worst_meas
down = [r for r in rows if r["on_deck"] in ("1", "true", "True")]
assert down, "never on the deck"
t0 = float(down[0]["t"])
after = [r for r in rows if float(r["t"]) > t0 + 2.0]
off = [r["t"] for r in after if r["on_deck"] not in ("1", "true", "True")]
assert not off, f"left the deck after touching down at {t0:.3f} s: at {off[:3]}"
# The quadrotor's height over the deck's origin: it moves with the deck's tilt under the gear and
# the gear's compression (6 mm over the model's own deck at this sea state), never by a bounce:
# within 15 mm in all and 3 mm over any 0.1 s.
gap = [float(r["z1"]) - float(r["z2"]) for r in after]
jump = max(abs(gap[i + 100] - gap[i]) for i in range(len(gap) - 100))
print(f"{len(after) / 1000:.0f} s on the deck after the touchdown: the height over the deck "
      f"moved by {(max(gap) - min(gap)) * 1000:.2f} mm, at most {jump * 1000:.2f} mm in 0.1 s")
assert max(gap) - min(gap) < 0.015, (min(gap), max(gap))
assert jump < 0.003, jump
PY

# A CSV log without positions: dead-reckoned from surge, sway and heading.
grep -v '^$' "$work/log4.csv" | /usr/bin/python3 -c "
import csv, sys
r = csv.DictReader(sys.stdin)
names = [n for n in r.fieldnames if n not in ('x_m', 'y_m')]
w = csv.DictWriter(open('$work/nopos.csv', 'w', newline=''), names, extrasaction='ignore', lineterminator='\n')
w.writeheader(); w.writerows(r)"
replay_of "$work/nopos.csv" "$work/nopos.yaml"
"$shipland" sim "$work/nopos.yaml" --out "$work/nopos" --no-progress > "$work/nopos.log" 2>&1 \
  || { cat "$work/nopos.log"; fail "the log without positions"; }
grep -q "x and y dead-reckoned from surge, sway and heading" "$work/nopos.log" \
  || fail "the log without positions did not say it dead-reckons them"
landed "$work/nopos" || { grep landed "$work/nopos.log"; fail "the log without positions did not land within the limits"; }

# The same log declared clean: interpolated noise as the deck's truth.
replay_of "$work/log3.csv" "$work/clean.yaml" "noise: clean"
"$shipland" sim "$work/clean.yaml" --out "$work/clean" --no-progress > "$work/clean.log" 2>&1 || true
! landed "$work/clean" || fail "a noisy log declared clean landed: the test shows nothing"

# Lockstep: the four processes on one log equal `shipland sim` to 1e-9 (100 s: the touchdown and
# some 30 s on the deck).
scenario_variant "$work/csv3.yaml" "$work/lockstep.yaml" 100.0
"$shipland" sim "$work/lockstep.yaml" --out "$work/lockstep-sim" --no-progress > /dev/null 2>&1
"$shipland" launch "$work/lockstep.yaml" --mode lockstep --out "$work/lockstep" --no-progress --no-plot \
  > "$work/lockstep.log" 2>&1 || { tail -30 "$work/lockstep.log"; fail "the lockstep launch failed"; }
"$shipland" compare "$work/lockstep/trajectory.csv" "$work/lockstep-sim/trajectory.csv" --tolerance 1e-9 \
  || fail "lockstep differs from sim on a measured replay"
landed "$work/lockstep-sim" || fail "the lockstep log did not land"
grep -q "landed at t = " "$work/lockstep.log" || fail "the lockstep launch did not end with its landing line"
rm -f "$work/lockstep/recording.sqlite"
assert_no_leftovers "$work/"
echo "a ship's noisy motion log lands, as CSV and as a ROS 2 bag, in sim and in lockstep"
