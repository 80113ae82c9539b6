#!/usr/bin/env bash
# Rejoin figures of a restarted process (docs/standby.md, "Restart and rejoin"), printed,
# never judged:
#  1. N realtime runs of configs/paper.yaml (4 s each) with a standby controller that restarts,
#     the active one killed at a different time in each: the rejoined process's rejoin_steps
#     (from the state it took to its first output) and rejoin_ms (from its start), and the
#     time from the kill to its first output (its first output's step less the kill's), each
#     p50/p99/max;
#  2. the cost of offering the state (every 0.1 s): state -> command latency at the plant
#     (p50/p99) and the controllers' CPU, 10 s realtime with the standby, without and with
#     `--restart landing_controller` (the state of paper.yaml's controller is 1.4 KB).
#   benchmarks/rejoin.sh [BUILD_DIR] [N]     (default build, 20)
set -euo pipefail
build=${1:-build} n=${2:-20}
root=$(cd "$(dirname "$0")/.." && pwd)
shipland=$build/bin/shipland
work=$(mktemp -d /tmp/shipland_rejoin.XXXXXX)
trap 'rm -rf "$work"' EXIT
sed -e "s/^  horizon_s: .*/  horizon_s: 4.0/" "$root/configs/paper.yaml" > "$work/paper4.yaml"
sed -e "s/^  horizon_s: .*/  horizon_s: 10.0/" "$root/configs/paper.yaml" > "$work/paper10.yaml"
: > "$work/rows"
for i in $(seq 1 "$n"); do
  at=$(awk -v i="$i" 'BEGIN { printf "%.3f", 1.0 + (i % 20) * 0.05 + (i % 7) * 0.0007 }')
  printf 'faults:\n  - {kind: kill, target: landing_controller, at_s: %s}\n' "$at" > "$work/kill.yaml"
  rm -rf "$work/run"
  if ! "$shipland" launch "$work/paper4.yaml" --mode realtime --standby landing_controller \
      --restart landing_controller --faults "$work/kill.yaml" --out "$work/run" --no-progress \
      --no-plot > "$work/launch.log" 2>&1; then
    echo "run $i (kill at $at s): the launch failed; see below" >&2
    tail -5 "$work/launch.log" >&2
    continue
  fi
  /usr/bin/python3 - "$work/run" "$at" >> "$work/rows" <<'PY'
import glob, json, re, sys
run, at = sys.argv[1], float(sys.argv[2])
for r in json.load(open(f"{run}/summary.json"))["rejoins"]:
    hot = None
    for log in glob.glob(f"{run}/logs/*.restart1.log"):
        m = re.search(r"first output at step (\d+)", open(log).read())
        if m:
            hot = int(m.group(1)) * 0.001
    if hot is not None:
        print(r["rejoin_steps"], r["rejoin_ms"], (hot - at) * 1e3)
PY
  printf '\rkill %d of %d' "$i" "$n" >&2
done
echo >&2
/usr/bin/python3 - "$work/rows" "$n" <<'PY'
import statistics, sys
rows = [tuple(float(x) for x in l.split()) for l in open(sys.argv[1]) if l.strip()]
if not rows:
    sys.exit("no rejoin measured")
def q(values, unit):
    v = sorted(values)
    p99 = v[min(len(v) - 1, int(round(0.99 * (len(v) - 1))))]
    return f"p50 {statistics.median(v):.0f}{unit}, p99 {p99:.0f}{unit}, max {v[-1]:.0f}{unit}"
print(f"rejoins over {len(rows)} of {sys.argv[2]} kills:")
print(f"  steps from the state taken to the first output: {q([r[0] for r in rows], '')}")
print(f"  from the process's start to its first output:   {q([r[1] for r in rows], ' ms')}")
print(f"  from the kill to the rejoined one's first output: {q([r[2] for r in rows], ' ms')}")
PY
for restart in "" landing_controller; do
  rm -rf "$work/run"
  args=(--standby landing_controller)
  [ -n "$restart" ] && args+=(--restart "$restart")
  "$shipland" launch "$work/paper10.yaml" --mode realtime "${args[@]}" --out "$work/run" \
    --no-progress --no-plot > "$work/launch.log" 2>&1 || { tail -5 "$work/launch.log"; exit 1; }
  /usr/bin/python3 - "$work/run/recording.sqlite" "${restart:-none}" <<'PY'
import json, sqlite3, sys
db = sqlite3.connect(sys.argv[1])
def last(component):
    row = db.execute("SELECT figures, cpu_time_s FROM component_status WHERE component = ? "
                     "ORDER BY receive_system_ns DESC LIMIT 1", (component,)).fetchone()
    return (json.loads(row[0]), row[1]) if row else ({}, 0.0)
plant, _ = last("quadrotor_plant")
cpu = [last(c)[1] for c in ("landing_controller", "landing_controller#standby")]
print(f"restart {sys.argv[2]}: state -> command p50 {plant.get('state_to_command_p50_us', 0):.0f} us, "
      f"p99 {plant.get('state_to_command_p99_us', 0):.0f} us; controller CPU "
      + " + ".join(f"{c:.2f} s" for c in cpu if c > 0) + " over 10 s")
PY
done
