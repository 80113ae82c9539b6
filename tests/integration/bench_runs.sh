#!/usr/bin/env bash
# `shipland bench` on a short horizon completes every part and writes a bench.json with every
# figure it promises: both ping-pong implementations completed every round trip, the lockstep
# loop and the simulator ran the whole scenario, the realtime run has its end-to-end latency,
# every consumer's input and CPU use with and without the monitor, which saw all four
# components; with --security, the same secured beside it. No figure is compared with a
# target: timings are not asserted.
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
"$shipland" bench "$paper" --out "$work/bench" --horizon 12 --pings 300 --rounds 2 > "$work/table.txt" 2> "$work/bench.log" \
  || { cat "$work/bench.log"; fail "shipland bench failed"; }
grep -q "shipland / bare" "$work/table.txt" || fail "no ping-pong ratio in the table"
/usr/bin/python3 - "$work/bench/bench.json" <<'PY' || fail "bench.json"
import json, sys
r = json.load(open(sys.argv[1]))
p = r["pingpong"]
assert len(p["rounds"]) == 4 and all(x["round_trips"] == 300 and x["timeouts"] == 0 for x in p["rounds"]), p["rounds"]
assert p["transport"] in ("data-sharing", "shared memory", "UDP"), p["transport"]
assert p["ratio_p50"] > 0 and p["shipland"]["p50_us"] > 0 and p["bare"]["p50_us"] > 0, p
l = r["lockstep"]
assert l["steps"] == 12001 and l["distributed_steps_per_s"] > 0 and l["sim_steps_per_s"] > 0, l
t = r["realtime"]
assert t["end_to_end"]["commands"] > 0 and t["end_to_end"]["p50_us"] > 0, t["end_to_end"]
# Every input flowed (samples received, latency measured), and none received more samples than
# the run has steps (a count above it is a counting bug); how many arrived is a throughput figure
# of this machine's load, which the bench reports and no test asserts.
steps = l["steps"]
assert len(t["inputs"]) == 7 and all(i["received"] > 0 and i["received"] <= steps and i["latency_p50_us"] > 0 for i in t["inputs"]), t["inputs"]
names = {"vessel_motion", "quadrotor_plant", "disturbance_observer", "landing_controller"}
assert {c["name"] for c in t["components"]} == names, t["components"]
for c in t["components"]:
    assert c["cpu_percent_without_monitor"] and c["cpu_percent_with_monitor"], c
assert set(t["monitor_saw_running"]) == names | {"recorder"}, t["monitor_saw_running"]
print("bench.json complete:", json.dumps({"ratio_p50": p["ratio_p50"], "transport": p["transport"]}))
PY

# With --security the bench measures every part also secured, in the same run: a third
# ping-pong variant and a second lockstep and realtime run, whose secured monitor saw everyone.
"$shipland" security init "$work/sec" > "$work/sec.log" 2>&1 || { cat "$work/sec.log"; fail "security init"; }
"$shipland" bench "$paper" --out "$work/secured" --horizon 12 --pings 300 --rounds 1 --security "$work/sec" \
  > "$work/secured_table.txt" 2> "$work/secured.log" || { cat "$work/secured.log"; fail "shipland bench --security failed"; }
grep -q "DDS Security (encrypt), secured against unsecured in this run" "$work/secured_table.txt" || fail "no secured figures in the table"
/usr/bin/python3 - "$work/secured/bench.json" <<'PY' || fail "bench.json of the secured bench"
import json, sys
r = json.load(open(sys.argv[1]))
assert r["security"] == "encrypt", r["security"]
p = r["pingpong"]
assert len(p["rounds"]) == 3 and all(x["round_trips"] == 300 and x["timeouts"] == 0 for x in p["rounds"]), p["rounds"]
assert p["secured"]["p50_us"] > 0 and p["secured_over_shipland_p50"] > 0, p
assert r["lockstep_secured"]["steps"] == 12001 and r["lockstep_secured"]["distributed_steps_per_s"] > 0
names = {"vessel_motion", "quadrotor_plant", "disturbance_observer", "landing_controller"}
for part in ("realtime", "realtime_secured"):
    t = r[part]
    steps = r["lockstep_secured"]["steps"]
    assert len(t["inputs"]) == 7 and all(i["received"] > 0 and i["received"] <= steps for i in t["inputs"]), (part, t["inputs"])
    assert set(t["monitor_saw_running"]) == names | {"recorder"}, (part, t["monitor_saw_running"])
print("secured bench.json complete:", r["pingpong"]["secured_over_shipland_p50"])
PY
