#!/usr/bin/env bash
# ROS 2 on the wire, against a peer that is what rmw_fastrtps puts there (shipland_ros2_peer):
# the vessel live from a ROS 2 topic (vessel.source kind ros2_topic: nav_msgs/msg/Odometry on
# /ship/odom at 50 Hz) in a realtime run of the four processes, the deck following it; the same
# source gone stale ends vessel_motion saying so, none at all and only forged samples (a zero
# quaternion) are refused within the startup time, lockstep and `shipland sim` refuse a live
# source; and `launch --ros2-names` puts every
# topic on the wire as rt/shipland/... with shipland_msgs::msg::dds_::..._ types, where a ROS 2
# reader takes the samples, the run still equal to `shipland sim`.
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3
bin=$(dirname "$shipland")
peer=$bin/shipland_ros2_peer
rm -rf "$work"; mkdir -p "$work"
peers=()
trap 'for p in "${peers[@]}"; do kill "$p" 2>/dev/null || true; done' EXIT
live_variant() {  # live_variant DST HORIZON STARTUP_TIMEOUT
  realtime_variant "$paper" "$1" "$2" "$3"
  sed -i "/^vessel:/a\\  source: {kind: ros2_topic, topic: /ship/odom, max_age_s: 0.3}" "$1"
  grep -q "kind: ros2_topic" "$1" || fail "could not set the live source in $1"
}

# Live: the peer publishes for longer than the run.
claim_domain
live_variant "$work/live.yaml" 6.0 10.0
"$peer" odom "$DOMAIN" 40 50 > "$work/peer.log" 2>&1 & peers+=($!)
"$shipland" launch "$work/live.yaml" --domain "$DOMAIN" --out "$work/live" --no-progress --no-plot \
  > "$work/live.log" 2>&1 || { cat "$work/live.log"; tail -5 "$work/live/logs/vessel_motion.log"; fail "the live run failed"; }
kill "${peers[@]}" 2>/dev/null || true; peers=()
grep -q "live from ROS 2 topic /ship/odom (rt/ship/odom, nav_msgs::msg::dds_::Odometry_)" \
  "$work/live/logs/vessel_motion.log" || fail "vessel_motion did not take the live topic"
/usr/bin/python3 - "$work/live/recording.sqlite" <<'PY' || fail "the deck does not follow the live topic"
import sqlite3, sys
db = sqlite3.connect(sys.argv[1])
rows = db.execute("SELECT z2_m, psi2_rad, u2_mps FROM vessel_state").fetchall()
# From the run's start to its end (the horizon is 6 s; under load a stalled vessel passes steps
# over without publishing them, so their count depends on the machine).
first, last = db.execute("SELECT MIN(seq), MAX(seq) FROM vessel_state").fetchone()
assert rows and first < 1000 and last >= 5950, (len(rows), first, last)
z = [r[0] for r in rows]
assert all(abs(r[1] - 0.7) < 1e-9 for r in rows), "heading is not the topic's 0.7 rad"
assert all(abs(r[2] - 3.0) < 1e-9 for r in rows), "surge is not the topic's 3 m/s"
# 0.4 sin(t) carried forward at most 0.3 s by its rate: within 0.4 + 0.12 m
assert max(abs(v) for v in z) < 0.52 and max(z) - min(z) > 0.4, (min(z), max(z))
print(f"{len(rows)} VesselState from the live topic: heave {min(z):.3f} ... {max(z):.3f} m, heading 0.7 rad, surge 3 m/s")
PY

# Stale: the peer stops 3 s into a 6 s run; vessel_motion says the ship's motion is lost.
claim_domain
"$peer" odom "$DOMAIN" 4 50 > "$work/peer_stale.log" 2>&1 & peers+=($!)
status=0
"$shipland" launch "$work/live.yaml" --domain "$DOMAIN" --out "$work/stale" --no-progress --no-plot \
  > "$work/stale.log" 2>&1 || status=$?
[ "$status" -ne 0 ] || fail "a run whose live source went silent passed"
grep -q "more than vessel.source.max_age_s 0.3 s: the ship's motion is lost" \
  "$work/stale/logs/vessel_motion.log" || { tail -5 "$work/stale/logs/vessel_motion.log"; fail "no staleness message"; }
peers=()

# None: no publisher within the startup time.
claim_domain
live_variant "$work/none.yaml" 2.0 2.0
expect 1 "no valid nav_msgs/msg/Odometry on /ship/odom (rt/ship/odom) within 2 s" -- \
  env SKIP_DEFAULT_XML_FILE=1 "$bin/vessel_motion" --config "$work/none.yaml" --domain "$DOMAIN"
# Forged: every orientation a zero quaternion: each sample refused, none used, and it says why.
claim_domain
"$peer" odom "$DOMAIN" 10 50 bad > "$work/peer_bad.log" 2>&1 & peers+=($!)
expect 1 "refused, the last: /ship/odom: pose.orientation is not a unit quaternion (norm 0)" -- \
  env SKIP_DEFAULT_XML_FILE=1 "$bin/vessel_motion" --config "$work/none.yaml" --domain "$DOMAIN"
kill "${peers[@]}" 2>/dev/null || true; peers=()
# Live is realtime only, and not for sim.
sed 's/^  mode: realtime/  mode: lockstep/' "$work/live.yaml" > "$work/lockstep.yaml"
expect 2 "vessel.source.kind: ros2_topic is a live topic: it needs timing.mode realtime" -- "$shipland" sim "$work/lockstep.yaml" --out "$work/x"
expect 2 "shipland sim has no live source" -- "$shipland" sim "$work/live.yaml" --out "$work/x"
[ "$expect_failed" -eq 0 ] || fail "a live source was not refused as it should be"

# ROS 2 names: a lockstep launch seen by a ROS 2 reader.
claim_domain
# Long enough for the peer to discover every writer before the run ends, also on a loaded machine
scenario_variant "$paper" "$work/names.yaml" 12.0
"$peer" listen "$DOMAIN" 60 > "$work/listen.log" 2>&1 & peers+=($!)
sleep 1
"$shipland" --ros2-names launch "$work/names.yaml" --domain "$DOMAIN" --out "$work/names" \
  --no-progress --no-plot > "$work/names.log" 2>&1 || { cat "$work/names.log"; fail "the launch with ROS 2 names failed"; }
sleep 1.5
kill "${peers[@]}" 2>/dev/null || true; peers=()
cat "$work/listen.log" | grep writer
for t in vessel_state quadrotor_state disturbance_estimate control_command landing_status component_status; do
  type=$(tr '_' ' ' <<<"$t" | sed -E 's/(^| )(.)/\U\2/g')
  grep -q "^writer rt/shipland/$t shipland_msgs::msg::dds_::${type}_$" "$work/listen.log" \
    || fail "no writer of rt/shipland/$t with type shipland_msgs::msg::dds_::${type}_"
done
! grep -q "^writer shipland/" "$work/listen.log" || fail "a writer under shipland's own names"
n=$(grep "^vessel_state samples" "$work/listen.log" | tail -1 | cut -d' ' -f3)
[ "${n:-0}" -gt 0 ] || fail "the ROS 2 reader took no VesselState"
echo "a ROS 2 reader took $n VesselState samples under ROS 2 names"
"$shipland" sim "$work/names.yaml" --out "$work/names_sim" --no-progress > /dev/null 2>&1
"$shipland" compare "$work/names/trajectory.csv" "$work/names_sim/trajectory.csv" --tolerance 1e-9
echo "ros2_live: ok"
