#!/usr/bin/env bash
# A realtime launch at the scenario's 1 kHz seen by `shipland monitor --json`: all four
# components running, and every input of every consumer flowing over a window of 4 s of the run
# (a rate above zero: how the rate is computed from the statuses is StatusAggregator's unit test,
# on constructed times; how high it is on a machine is the benchmarks' business); every consumer
# reports the age of what it used, and every component its CPU use.
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
scenario_variant "$paper" "$work/paper.yaml" 7.0
claim_domain; domain=$DOMAIN  # held as a launch holds its own
"$shipland" launch "$work/paper.yaml" --mode realtime --domain $domain --out "$work/run" --no-progress --no-plot > "$work/launch.log" 2>&1 &
launcher=$!
trap 'kill $launcher 2>/dev/null || true; wait $launcher 2>/dev/null || true' EXIT
wait_loop_started "$work/run/logs"
sleep 1
"$shipland" monitor --domain $domain --json --window 4 --duration 5 > "$work/monitor.jsonl"
wait $launcher || { cat "$work/launch.log"; fail "the launch failed"; }
/usr/bin/python3 - "$work/monitor.jsonl" "$work/paper.yaml" <<'PY' || fail "rates"
import json, re, sys
lines = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
dt = float(re.search(r"control_dt_s:\s*([0-9.eE+-]+)", open(sys.argv[2]).read()).group(1))
rate = 1.0 / dt
s = lines[-1]  # 5 s into the monitor: its 4 s window lies within the run
running = {c["name"] for c in s["components"] if c["state"] == "running"}
assert running == {"vessel_motion", "quadrotor_plant", "disturbance_observer", "landing_controller", "recorder"}, s["components"]
expected = {("shipland/vessel_state", "disturbance_observer"), ("shipland/vessel_state", "landing_controller"),
            ("shipland/quadrotor_state", "disturbance_observer"), ("shipland/quadrotor_state", "landing_controller"),
            ("shipland/disturbance_estimate", "landing_controller"),
            ("shipland/control_command", "quadrotor_plant"), ("shipland/control_command", "disturbance_observer")}
for c in s["components"]:  # a 1 kHz loop uses CPU; a figure of 0 or over two cores is wrong
    print(f"{c['name']:22s} CPU {c['cpu_percent']:5.1f} % ({c['cpu_time_s']:.2f} s)")
    assert 0 < c["cpu_percent"] < 200 and c["cpu_time_s"] > 0, c
seen = {(i["topic"], i["consumer"]): i for i in s["inputs"]}
assert expected <= set(seen), sorted(seen)
bad = []
for key in sorted(expected):
    i = seen[key]
    print(f"{key[0]:30s} -> {key[1]:22s} {i['rate_hz']:7.1f} Hz  latency p50 {i['latency_us']['p50']:7.0f} us  "
          f"age p50 {i['age_at_use_us']['p50']:7.0f} us  deadline misses {i['deadline_missed']}")
    if not i["rate_hz"] > 0:
        bad.append(f"{key}: not flowing ({i['rate_hz']:.1f} Hz, configured {rate:.0f} Hz)")
    if i["used"] == 0 or i["age_at_use_us"]["max"] <= 0:
        bad.append(f"{key}: no age at use")
assert not bad, bad
print(f"all {len(expected)} inputs flowing (configured {rate:.0f} Hz)")
PY
