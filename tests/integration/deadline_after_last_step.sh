#!/usr/bin/env bash
# Deadline misses are those of the flight: a realtime run of the four components, started by
# hand with a recorder that is stopped (SIGSTOP) a second into the loop and held until every
# component has ended. Each component then waits 5 s in vain for the recorder to acknowledge
# its last samples; meanwhile nobody publishes VesselState any more. The observer's and the
# controller's deadline misses on it, as `shipland monitor --json` sees them, must not grow
# after their last step: their final (stopped) status carries the count of a status published
# seconds earlier, inside that wait. Counted on, the wait would add one miss per deadline.
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3
bin=$(dirname "$shipland")
rm -rf "$work"; mkdir -p "$work/logs"  # wait_loop_started reads logs/../recording.sqlite
scenario_variant "$paper" "$work/rt.yaml" 3.0
claim_domain
pids=() recorder="" monitor=""
cleanup() {
  [ -n "$recorder" ] && kill -CONT "$recorder" 2>/dev/null || true
  for p in "${pids[@]}" $recorder $monitor; do kill "$p" 2>/dev/null || true; done
}
trap cleanup EXIT
args=(--config "$work/rt.yaml" --domain "$DOMAIN" --mode realtime --with-recorder)
"$shipland" monitor --domain "$DOMAIN" --json --window 0.5 --duration 40 > "$work/monitor.jsonl" 2> "$work/monitor.log" &
monitor=$!
"$shipland" record --config "$work/rt.yaml" --domain "$DOMAIN" --mode realtime --out "$work/recording.sqlite" \
  > "$work/recorder.log" 2>&1 &
recorder=$!
for c in vessel_motion quadrotor_plant disturbance_observer landing_controller; do
  "$bin/$c" "${args[@]}" > "$work/$c.log" 2>&1 &
  pids+=($!)
done
wait_loop_started "$work/logs"
sleep 1
kill -STOP "$recorder"
for p in "${pids[@]}"; do
  wait "$p" || { tail -n 5 "$work"/*.log; fail "a component failed"; }
done
pids=()
kill -CONT "$recorder"
sleep 1
kill -INT "$monitor"; wait "$monitor" || true; monitor=""
kill "$recorder" 2>/dev/null || true; wait "$recorder" || true; recorder=""
for c in vessel_motion disturbance_observer landing_controller; do
  grep -q "not every reader acknowledged the last samples within 5 s" "$work/$c.log" \
    || fail "$c did not wait for the stopped recorder: the test tests nothing"
done
/usr/bin/python3 - "$work/monitor.jsonl" <<'PY' || fail "deadline misses after the last step"
import json, sys
snaps = [json.loads(l) for l in open(sys.argv[1]) if l.startswith("{")]
def component(s, name):
    return next((c for c in s["components"] if c["name"] == name), None)
def vessel_input(s, consumer):
    return next((i for i in s["inputs"] if i["topic"] == "shipland/vessel_state" and i["consumer"] == consumer), None)
def published(s):
    c = component(s, "vessel_motion")
    return c and c["samples_published"]
for consumer in ("disturbance_observer", "landing_controller"):
    stopped = next(s for s in snaps if (component(s, consumer) or {}).get("state") == "stopped")
    t_stop = stopped["system_time_ns"]
    # 3 s before the stopped status: inside the 5 s the component waited after its last step.
    early = [s for s in snaps if s["system_time_ns"] <= t_stop - 3e9 and vessel_input(s, consumer)]
    assert early, f"{consumer}: no snapshot 3 s before its stopped status"
    e = early[-1]
    final, then = vessel_input(stopped, consumer)["deadline_missed"], vessel_input(e, consumer)["deadline_missed"]
    print(f"{consumer}: vessel_state deadline misses {then} at {(t_stop - e['system_time_ns']) / 1e9:.1f} s "
          f"before its stopped status, {final} in it; vessel_motion published {published(e)} then, "
          f"{published(stopped)} at the end")
    assert published(e) == published(stopped), "VesselState still flowed: the test tests nothing"
    assert final == then, f"{consumer}: {final - then} deadline misses counted after its last step"
print("no deadline miss counted after a component's last step")
PY
assert_no_leftovers "$work/"
