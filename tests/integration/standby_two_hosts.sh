#!/usr/bin/env bash
# A standby on a host of its own (docs/standby.md): two network namespaces stand in for two
# companion computers of the vehicle, air (10.77.0.2: the vessel source, the plant, the observer,
# the controller and the recorder) and air2 (10.77.0.1: `landing_controller#standby` only, as
# the manifest places it). Each host runs its part of the manifest; air's schedule kills the
# controller at 4 s of an 8 s realtime run. Both launches exit 0, the controller flies TRACKING
# to the end, the plant's own hold never engages after the first command, the commands used
# after the kill are air2's (instance 1, across the link), and summary.json has the failover.
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
trap netns_teardown EXIT
netns_setup
netns_multicast on
realtime_variant "$paper" "$work/paper8.yaml" 8.0 20.0
cat > "$work/air-air2.yaml" <<'YAML'
domain: 44
clocks: synchronised
peer_timeout_s: 30
transport: udp
discovery:
  kind: multicast
hosts:
  air2:
    address: 10.77.0.1
  air:
    address: 10.77.0.2
components:
  vessel_motion: air
  quadrotor_plant: air
  disturbance_observer: air
  landing_controller: air
  recorder: air
  landing_controller#standby: air2
YAML
cat > "$work/kill.yaml" <<'YAML'
faults:
  - {kind: kill, target: landing_controller, at_s: 4.0}
YAML
# The test needs air's controller to be the active one at the kill. Under load the plant may
# change over to air2's before it (a command a deadline late across the link: the rule allows
# it), and the kill of "the active instance" then names air2's, which air does not run ("not
# applied"): that run shows nothing of what this test is about, and is run again (3 at most).
for attempt in 1 2 3; do
  rm -rf "$work/air" "$work/air2"
  rx0=$(packets "$AIR" "$AIR_IF" rx)
  ip netns exec "$SHIP" "$shipland" launch "$work/paper8.yaml" --deploy "$work/air-air2.yaml" \
    --host air2 --out "$work/air2" --no-progress --no-plot > "$work/air2.log" 2>&1 &
  air2=$!
  sleep 2
  ip netns exec "$AIR" "$shipland" launch "$work/paper8.yaml" --deploy "$work/air-air2.yaml" \
    --host air --faults "$work/kill.yaml" --out "$work/air" --no-progress --no-plot > "$work/air.log" 2>&1 &
  air=$!
  st=0; wait $air || st=$?
  [ "$st" -eq 0 ] || { tail -n 30 "$work/air.log" "$work/air2.log"; fail "air's launch exited $st"; }
  st=0; wait $air2 || st=$?
  [ "$st" -eq 0 ] || { tail -n 30 "$work/air2.log"; fail "air2's launch exited $st"; }
  grep -q "not applied: landing_controller#standby is not running" "$work/air.log" || break
  echo "attempt $attempt: the plant used air2's controller before the kill; once more"
done
rx=$(( $(packets "$AIR" "$AIR_IF" rx) - rx0 ))
echo "air received $rx packets over the link"
grep -q "discovered landing_controller#standby on air2 (10.77.0.1)" "$work/air.log" || fail "air never named the standby's host"
grep -q "SIGKILL pid [0-9]* (landing_controller, the active instance)" "$work/air.log" || fail "the active controller was not killed"
/usr/bin/python3 - "$work/air" <<'PY' || fail "the standby on air2 did not take over"
import json, sqlite3, sys
run = sys.argv[1]
db = sqlite3.connect(f"{run}/recording.sqlite")
modes = {m for (m,) in db.execute("SELECT flight_mode FROM landing_status")}
assert modes == {0}, f"flight modes {modes}"
first = db.execute("SELECT MIN(seq) FROM quadrotor_state WHERE command_seq < 1e19").fetchone()[0]
held = db.execute("SELECT COUNT(*) FROM quadrotor_state WHERE autopilot_hold != 0 AND seq > ?", (first,)).fetchone()[0]
assert held == 0, f"the plant's hold engaged in {held} states"
after = {i for (i,) in db.execute("SELECT DISTINCT instance FROM control_command WHERE seq > 4500")}
assert after == {1}, f"instances {after} after the kill"
hosts = {c: h for c, h in db.execute("SELECT component, host FROM component_status")}
assert hosts.get("landing_controller#standby") == "air2", hosts
# (A reader may have changed over before, where a command of the first came a deadline late:
# under load, across the link; that is an event of its own, its cause "late". The plant's change
# at the kill is the one that counts.)
events = json.load(open(f"{run}/summary.json"))["failovers"]
at_kill = [e for e in events if e["cause"].startswith("kill") and 4.0 <= e["t_s"] <= 4.5
           and e["to"] == "landing_controller#standby"]
assert at_kill, events
plant = [r for e in at_kill for r in e["readers"] if r["consumer"] == "quadrotor_plant"]
assert plant, f"the plant did not change over at the kill: {events}"
print(f"the standby on air2 flew from step {plant[0]['switched_at_step']}, "
      f"{at_kill[0]['steps_without_valid_sample']} step(s) without a valid command; "
      f"{len(events)} failover event(s) in all")
PY
[ "$rx" -ge 3000 ] || fail "too few packets from air2 crossed the link ($rx)"
echo "the standby on the second host took over"
