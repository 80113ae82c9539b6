#!/usr/bin/env bash
# A lockstep launch with `transport: shm+udp`: it flies the whole horizon, records every step,
# and neither its output nor any process's log carries Fast DDS 2.9.1's "Buffer is being
# invalidated" warning, which every process used to log at its first shared-memory send (the
# segment it had filled itself at start, not a lack of space).
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
scenario_variant "$paper" "$work/s.yaml" 0.5
sed 's/^transport: .*/transport: shm+udp/' "$(dirname "$paper")/../deploy/local.yaml" > "$work/shm.yaml"
grep -q '^transport: shm+udp' "$work/shm.yaml" || fail "could not set shm+udp in $work/shm.yaml"
"$shipland" launch "$work/s.yaml" --deploy "$work/shm.yaml" --host local --out "$work/run" \
  --no-plot --no-progress > "$work/run.log" 2>&1 || { cat "$work/run.log"; fail "launch failed"; }
grep -q "transport shm+udp" "$work/run.log" || fail "the launch did not use shared memory"
grep -q "recording: every seq of every per-step topic, 0-500" "$work/run.log" \
  || { cat "$work/run.log"; fail "the recording is not whole"; }
if grep -l "Buffer is being invalidated" "$work/run.log" "$work/run/logs/"*.log; then
  fail "the shared-memory start-up warning is shown"
fi
echo "shared memory: whole run, no start-up warning"
