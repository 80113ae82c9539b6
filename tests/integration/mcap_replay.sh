#!/usr/bin/env bash
# The vessel from a ROS 2 bag: a bag written by the libraries Foxglove uses (tests/mcap/
# write_ros2_bag.cjs: nav_msgs/msg/Odometry of a ship on /ship/odom at 20 Hz, lz4 chunks,
# beside a std_msgs/msg/String topic) flown in lockstep by the four processes: the deck's heave,
# heading, roll, pitch, surge, sway, heave and yaw rates in trajectory.csv equal the bag's at
# its sample times (ENU/FLU to shipland's frames: docs/recording.md), and equal `shipland
# sim`'s run to 1e-9. The same from PoseStamped with TwistStamped (`shipland sim`; the twist
# topic found beside the pose's, the bag's other twist topic left alone). shipland's own MCAP
# export replays as its recording does. A topic of another type is refused with the file's
# topics and types; a file that is not MCAP, one cut short and a message that does not decode
# are refused with exit 2. (The bag is made from exact sines: its scenarios declare it clean,
# vessel.source.noise, so the deck is the bag itself.)
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3 npm=$4
bin=$(dirname "$shipland")
rm -rf "$work"; mkdir -p "$work"
mcap_dir=$(cd "$(dirname "$0")/../mcap" && pwd)
[ -d "$npm/node_modules/@mcap/core" ] \
  || fail "the npm packages of tests/mcap are not in $npm (tools/setup.sh installs them)"
export SHIPLAND_NPM=$npm
node "$mcap_dir/write_ros2_bag.cjs" "$work/bag.mcap" 12
node "$mcap_dir/write_ros2_bag.cjs" "$work/bad.mcap" 12 --bad-message
node "$mcap_dir/write_ros2_bag.cjs" "$work/posetwist.mcap" 12 --pose-twist
# with_source SRC DST SOURCE: a scenario variant with vessel.source SOURCE (YAML flow map).
with_source() {
  scenario_variant "$paper" "$2" 10.0
  sed -i "/^vessel:/a\\  source: $3" "$2"
  grep -q "^  source: " "$2" || fail "could not set vessel.source in $2"
}
with_source "$paper" "$work/bag.yaml" "{kind: replay, noise: clean, file: $work/bag.mcap, topic: /ship/odom}"
"$shipland" launch "$work/bag.yaml" --out "$work/launch" --no-progress --no-plot \
  > "$work/launch.log" 2>&1 || { cat "$work/launch.log"; fail "the launch on the bag failed"; }
grep -q "replaying $work/bag.mcap" "$work/launch/logs/vessel_motion.log" \
  || fail "vessel_motion did not replay the bag"
"$shipland" sim "$work/bag.yaml" --out "$work/sim" --no-progress > "$work/sim.log" 2>&1 \
  || { cat "$work/sim.log"; fail "sim on the bag"; }
"$shipland" compare "$work/launch/trajectory.csv" "$work/sim/trajectory.csv" --tolerance 1e-9
with_source "$paper" "$work/posetwist.yaml" "{kind: replay, noise: clean, file: $work/posetwist.mcap, topic: /ship/pose}"
"$shipland" sim "$work/posetwist.yaml" --out "$work/posetwist" --no-progress > "$work/posetwist.log" 2>&1 \
  || { cat "$work/posetwist.log"; fail "sim on PoseStamped with TwistStamped"; }
for run in launch posetwist; do
/usr/bin/python3 - "$work/$run/trajectory.csv" "$work/bag.csv" <<'PY' || fail "the deck ($run) is not the bag's"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
truth = list(csv.DictReader(open(sys.argv[2])))
by_step = {round(float(r["t"]) * 1000): r for r in rows}
checked = 0
for s in truth:
    k = round(float(s["t"]) * 1000)
    if k not in by_step:
        continue
    r = by_step[k]
    for ours, theirs in (("z2", "z"), ("psi2", "psi"), ("phi2", "roll"), ("theta2", "pitch"),
                         ("u2", "u"), ("v2", "v"), ("w2", "w"), ("r2", "r")):
        a, b = float(r[ours]), float(s[theirs])
        assert abs(a - b) < 1e-9, f"t = {s['t']}: {ours} {a} against the bag's {theirs} {b}"
    checked += 1
assert checked >= 200, checked
print(f"deck heave, heading, roll, pitch, surge, sway and heave rate equal the bag's at {checked} sample times")
PY
done
# shipland's own export as the stream: the replayed deck equals the run it came from.
"$shipland" export "$work/launch/recording.sqlite" --mcap "$work/run.mcap" > /dev/null 2>&1 \
  || fail "export --mcap of the bag run"
with_source "$paper" "$work/own.yaml" "{kind: replay, file: $work/run.mcap}"
"$shipland" sim "$work/own.yaml" --out "$work/own" --no-progress > "$work/own.log" 2>&1 \
  || { cat "$work/own.log"; fail "sim on shipland's own MCAP export"; }
/usr/bin/python3 - "$work/own/trajectory.csv" "$work/launch/trajectory.csv" <<'PY' || fail "own export replay"
import csv, sys
a = list(csv.DictReader(open(sys.argv[1])))
b = list(csv.DictReader(open(sys.argv[2])))
assert len(a) == len(b), (len(a), len(b))
for x, y in zip(a, b):
    for c in ("z2", "psi2", "w2", "phi2", "theta2"):
        assert abs(float(x[c]) - float(y[c])) < 1e-12, (x["t"], c, x[c], y[c])
print("shipland's MCAP export replays to the deck it recorded")
PY
# Refusals, each naming the file and what is wrong.
with_source "$paper" "$work/other.yaml" "{kind: replay, file: $work/bag.mcap, topic: /ship/status}"
expect 2 "topic /ship/status is std_msgs/msg/String" -- "$shipland" sim "$work/other.yaml" --out "$work/x" --no-progress
expect 2 "/ship/odom (nav_msgs/msg/Odometry, 241 message(s))" -- "$shipland" sim "$work/other.yaml" --out "$work/x" --no-progress
with_source "$paper" "$work/none.yaml" "{kind: replay, file: $work/bag.mcap, topic: /no/such}"
expect 2 "no topic /no/such" -- "$shipland" sim "$work/none.yaml" --out "$work/x" --no-progress
echo "t,z" > "$work/text.mcap"
with_source "$paper" "$work/text.yaml" "{kind: replay, file: $work/text.mcap}"
expect 2 "not an MCAP file" -- "$shipland" sim "$work/text.yaml" --out "$work/x" --no-progress
for cut in 5000 $(( $(stat -c %s "$work/bag.mcap") - 30 )); do
  head -c "$cut" "$work/bag.mcap" > "$work/cut.mcap"
  with_source "$paper" "$work/cut.yaml" "{kind: replay, file: $work/cut.mcap}"
  expect 2 "cut short" -- "$shipland" sim "$work/cut.yaml" --out "$work/x" --no-progress
done
with_source "$paper" "$work/bad.yaml" "{kind: replay, file: $work/bad.mcap}"
expect 2 "/ship/odom message 9: the message ends" -- "$shipland" sim "$work/bad.yaml" --out "$work/x" --no-progress
# The component itself says the same, before it publishes anything (a component that cannot
# start exits 1).
expect 1 "std_msgs/msg/String" -- "$bin/vessel_motion" --config "$work/bag.yaml" --domain 0 \
  --replay "$work/bag.mcap" --replay-topic /ship/status
[ "$expect_failed" -eq 0 ] || fail "a bad MCAP stream was not refused as it should be"
echo "mcap_replay: ok"
