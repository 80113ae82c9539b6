#!/usr/bin/env bash
# Figures of the distributed system on configs/paper.yaml, measured in one run:
#  - lockstep: steps per second of the four-process loop (from the recording: first to last
#    command), and of `shipland sim` on the same scenario;
#  - realtime at the scenario's rate for its horizon: deadline misses per topic as the
#    components counted them, and the latency from a QuadrotorState's publish to the plant
#    receiving the command computed from it (p50 / p99 / max, from the plant's log).
set -euo pipefail
shipland=$1 config=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
export SKIP_DEFAULT_XML_FILE=1
"$shipland" --log-level warn sim "$config" --out "$work/sim" --no-progress
"$shipland" --log-level warn launch "$config" --out "$work/lockstep" --no-progress --no-plot
"$shipland" --log-level warn launch "$config" --mode realtime --out "$work/realtime" --no-progress --no-plot
/usr/bin/python3 - "$work" <<'PY'
import json, re, sqlite3, sys
work = sys.argv[1]
sim = json.load(open(f"{work}/sim/summary.json"))
steps = sim["steps"]
sim_rate = steps / sim["wall_time_s"]
db = sqlite3.connect(f"{work}/lockstep/recording.sqlite")
t0, t1, n = db.execute("SELECT MIN(publish_steady_ns), MAX(publish_steady_ns), COUNT(*) FROM control_command").fetchone()
loop_rate = (n - 1) / ((t1 - t0) / 1e9)
whole = json.load(open(f"{work}/lockstep/summary.json"))
print(f"lockstep, {steps} steps: distributed loop {loop_rate:,.0f} steps/s "
      f"(whole launch incl. start-up {steps / whole['wall_time_s']:,.0f} steps/s); "
      f"shipland sim {sim_rate:,.0f} steps/s; sim / distributed = {sim_rate / loop_rate:.0f}x")
db = sqlite3.connect(f"{work}/realtime/recording.sqlite")
print("realtime deadline misses per topic (requested, as each reader counted them):")
for comp, inputs, offered in db.execute(
        "SELECT component, inputs, offered_deadline_missed FROM component_status WHERE state='stopped' ORDER BY component"):
    for i in json.loads(inputs):
        print(f"  {comp:22s} <- {i['topic']:32s} {i['deadline_missed']:6d}   received {i['received']}")
    print(f"  {comp:22s} offered deadline misses over its outputs: {offered}")
log = open(f"{work}/realtime/logs/quadrotor_plant.log").read()
m = re.search(r"latency over (\d+) commands: p50 ([\d.]+) us, p99 ([\d.]+) us, max ([\d.]+) us", log)
print(f"realtime state -> command latency over {m.group(1)} commands: p50 {m.group(2)} us, p99 {m.group(3)} us, max {m.group(4)} us")
PY
