#!/usr/bin/env bash
# Failover figures of the hot standby (docs/standby.md), printed, never judged:
#  1. N realtime runs of configs/paper.yaml (3 s each) with a standby controller, the active one
#     killed at a different time in each; the failover time is the plant's: from the last valid
#     command of the killed instance to the change-over (its reader's log line), p50/p99/max;
#  2. the cost of a standby on the loop: state -> command latency at the plant (p50/p99) and the
#     controllers' CPU, 10 s realtime without and with `--standby landing_controller`.
#   benchmarks/failover.sh [BUILD_DIR] [N]     (default build, 50)
set -euo pipefail
build=${1:-build} n=${2:-50}
root=$(cd "$(dirname "$0")/.." && pwd)
shipland=$build/bin/shipland
work=$(mktemp -d /tmp/shipland_failover.XXXXXX)
trap 'rm -rf "$work"' EXIT
sed -e "s/^  horizon_s: .*/  horizon_s: 3.0/" "$root/configs/paper.yaml" > "$work/paper3.yaml"
sed -e "s/^  horizon_s: .*/  horizon_s: 10.0/" "$root/configs/paper.yaml" > "$work/paper10.yaml"
: > "$work/times"
for i in $(seq 1 "$n"); do
  at=$(awk -v i="$i" 'BEGIN { printf "%.3f", 1.0 + (i % 20) * 0.05 + (i % 7) * 0.0007 }')
  printf 'faults:\n  - {kind: kill, target: landing_controller, at_s: %s}\n' "$at" > "$work/kill.yaml"
  rm -rf "$work/run"
  if ! "$shipland" launch "$work/paper3.yaml" --mode realtime --standby landing_controller \
      --faults "$work/kill.yaml" --out "$work/run" --no-progress --no-plot > "$work/launch.log" 2>&1; then
    echo "run $i (kill at $at s): the launch failed; see below" >&2
    tail -5 "$work/launch.log" >&2
    continue
  fi
  sed -n 's/.*shipland\/control_command: instance 0 sent nothing valid for \([0-9.]*\) ms.*/\1/p' \
    "$work/run/logs/quadrotor_plant.log" | head -1 >> "$work/times"
  printf '\rkill %d of %d' "$i" "$n" >&2
done
echo >&2
/usr/bin/python3 - "$work/times" "$n" <<'PY'
import statistics, sys
t = sorted(float(x) for x in open(sys.argv[1]) if x.strip())
n = int(sys.argv[2])
if not t:
    sys.exit("no failover measured")
p99 = t[min(len(t) - 1, int(round(0.99 * (len(t) - 1))))]
print(f"failover at the plant over {len(t)} of {n} kills: p50 {statistics.median(t):.1f} ms, "
      f"p99 {p99:.1f} ms, max {t[-1]:.1f} ms, min {t[0]:.1f} ms (the failover time is 10 ms)")
PY
for standby in "" landing_controller; do
  rm -rf "$work/run"
  args=()
  [ -n "$standby" ] && args=(--standby "$standby")
  "$shipland" launch "$work/paper10.yaml" --mode realtime "${args[@]}" --out "$work/run" \
    --no-progress --no-plot > "$work/launch.log" 2>&1 || { tail -5 "$work/launch.log"; exit 1; }
  /usr/bin/python3 - "$work/run/recording.sqlite" "${standby:-none}" <<'PY'
import json, sqlite3, sys
db = sqlite3.connect(sys.argv[1])
def last(component):
    row = db.execute("SELECT figures, cpu_time_s FROM component_status WHERE component = ? "
                     "ORDER BY receive_system_ns DESC LIMIT 1", (component,)).fetchone()
    return (json.loads(row[0]), row[1]) if row else ({}, 0.0)
plant, _ = last("quadrotor_plant")
cpu = [last(c)[1] for c in ("landing_controller", "landing_controller#standby")]
print(f"standby {sys.argv[2]}: state -> command p50 {plant.get('state_to_command_p50_us', 0):.0f} us, "
      f"p99 {plant.get('state_to_command_p99_us', 0):.0f} us; controller CPU "
      + " + ".join(f"{c:.2f} s" for c in cpu if c > 0) + " over 10 s")
PY
done
