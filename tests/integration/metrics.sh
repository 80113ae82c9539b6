#!/usr/bin/env bash
# Metrics for existing dashboards: with monitoring.metrics_port in the scenario, `shipland
# launch` serves the monitor's figures in the Prometheus text format; curl, a real HTTP client,
# scrapes them from loopback while the run goes on.
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
scenario_variant "$paper" "$work/paper.yaml" 60.0
port=$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
printf 'monitoring:\n  metrics_port: %s\n  metrics_bind: 127.0.0.1\n' "$port" >> "$work/paper.yaml"
"$shipland" launch "$work/paper.yaml" --out "$work/run" --no-progress --no-plot > "$work/launch.log" 2>&1 &
launcher=$!
trap 'kill $launcher 2>/dev/null || true; wait $launcher 2>/dev/null || true' EXIT
ok=0
for _ in $(seq 1 100); do
  sleep 0.2
  curl -sf "http://127.0.0.1:$port/metrics" > "$work/metrics.txt" || continue
  grep -q 'shipland_component_up{component="landing_controller"} 1' "$work/metrics.txt" &&
    grep -q 'shipland_input_rate_hz{consumer="quadrotor_plant",topic="shipland/control_command"}' "$work/metrics.txt" && { ok=1; break; }
done
cat "$work/launch.log"
[ "$ok" -eq 1 ] || { cat "$work/metrics.txt" 2>/dev/null | head -40; fail "no shipland metrics on port $port"; }
sleep 2
curl -sf "http://127.0.0.1:$port/metrics" > "$work/metrics.txt" || fail "the endpoint went away"
for c in vessel_motion quadrotor_plant disturbance_observer landing_controller; do
  grep -q "shipland_component_up{component=\"$c\"} 1" "$work/metrics.txt" || fail "$c is not up"
done
rate=$(sed -n 's/^shipland_input_rate_hz{consumer="landing_controller",topic="shipland\/quadrotor_state"} //p' "$work/metrics.txt")
awk -v r="$rate" 'BEGIN { exit !(r > 0) }' || fail "quadrotor_state rate $rate"
count=$(sed -n 's/^shipland_input_latency_microseconds_count{clock="steady",consumer="disturbance_observer",topic="shipland\/vessel_state"} //p' "$work/metrics.txt")
[ -n "$count" ] && [ "$count" -gt 0 ] || fail "the latency histogram holds '$count' samples"
grep -qE 'shipland_input_latency_microseconds_bucket\{clock="steady",consumer="disturbance_observer",topic="shipland/vessel_state",le="1000(\.0+)?"\}' "$work/metrics.txt" || fail "no histogram buckets"
grep -q 'shipland_input_age_at_use_p99_microseconds{consumer="quadrotor_plant",topic="shipland/control_command"}' "$work/metrics.txt" || fail "no age at use"
grep -qE 'shipland_component_cpu_percent\{component="quadrotor_plant"\} [0-9]' "$work/metrics.txt" || fail "no CPU use"
echo "metrics scraped: quadrotor_state at $rate Hz, $count vessel_state latencies"
