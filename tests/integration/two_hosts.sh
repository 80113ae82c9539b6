#!/usr/bin/env bash
# Two hosts, ship and air, as network namespaces joined by a veth pair, each running its part of
# deploy/ship-air.yaml (UDP only, data-sharing off: every ship<->air sample crosses the link).
# A lockstep run across them matches `shipland sim` to 1e-9, once with multicast discovery (air
# started first) and once through a discovery server on ship with multicast unrouted (ship
# started first); the link's packet counters prove the samples crossed it.
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3 manifest=$4
rm -rf "$work"; mkdir -p "$work"
trap netns_teardown EXIT
netns_setup
cp "$paper" "$work/paper.yaml"  # the paper's scenario whole: 60 s, 60001 steps
"$shipland" sim "$work/paper.yaml" --out "$work/sim" --no-progress 2> "$work/sim.log"
steps=60001

# run NAME MANIFEST FIRST SECOND: starts FIRST's part, then 3 s later SECOND's, and waits for both.
run() {
  local name=$1 m=$2 first=$3 second=$4 pids=()
  local rx0 tx0
  rx0=$(packets "$AIR" "$AIR_IF" rx); tx0=$(packets "$AIR" "$AIR_IF" tx)
  for h in "$first" "$second"; do
    local ns=$SHIP; [ "$h" = air ] && ns=$AIR
    ip netns exec "$ns" "$shipland" launch "$work/paper.yaml" --deploy "$m" --host "$h" \
      --out "$work/$name/$h" --no-progress --no-plot --peer-timeout 30 > "$work/$name.$h.log" 2>&1 &
    pids+=($!)
    [ "$h" = "$first" ] && sleep 3
  done
  if [ "${WATCH:-}" = 1 ]; then  # what a monitor on air says about the clocks
    sleep 3
    ip netns exec "$AIR" "$shipland" monitor --domain 42 --qos "$work/$name/air/fastdds_air.xml" --json \
      --duration 3 > "$work/$name.monitor.jsonl" 2> "$work/$name.monitor.log" || true
  fi
  for i in 0 1; do
    wait "${pids[$i]}" || { tail -n 30 "$work/$name".*.log; fail "$name: a host's launch failed"; }
  done
  rx=$(( $(packets "$AIR" "$AIR_IF" rx) - rx0 )); tx=$(( $(packets "$AIR" "$AIR_IF" tx) - tx0 ))
  echo "$name: air received $rx and sent $tx packets over the link"
  # Every step's VesselState reaches air and every ControlCommand reaches ship over the link.
  [ "$rx" -ge "$steps" ] && [ "$tx" -ge "$steps" ] || fail "$name: too few packets crossed the link"
  "$shipland" compare "$work/sim/trajectory.csv" "$work/$name/air/trajectory.csv" --tolerance 1e-9 \
    || fail "$name: the two-host run differs from shipland sim"
  grep -q "discovered vessel_motion on ship (10.77.0.1)" "$work/$name.air.log" || fail "$name: air never named its peer"
  grep -q 'transport udp' "$work/$name.ship.log" || fail "$name: ship did not run UDP only"
}

netns_multicast on
run multicast "$manifest" air ship

netns_multicast off  # nothing but the discovery server can introduce the hosts now
# ... and with clocks the manifest calls unsynchronised, which the monitor must say.
sed -e 's/^  kind: multicast .*/  kind: server/' -e 's/^clocks: synchronised .*/clocks: unsynchronised/' \
  "$manifest" > "$work/ship-air-server.yaml"
grep -q '^  kind: server' "$work/ship-air-server.yaml" || fail "could not switch the manifest to a discovery server"
WATCH=1 run server "$work/ship-air-server.yaml" ship air
grep -q "discovery server on 10.77.0.1:11811" "$work/server.ship.log" || fail "ship did not start the discovery server"
grep -q "CLIENT" "$work/server/air/fastdds_air.xml" || fail "air's profiles are not a discovery client's"
/usr/bin/python3 - "$work/server.monitor.jsonl" <<'PY' || fail "the monitor's clock marks"
import json, sys
s = [json.loads(l) for l in open(sys.argv[1]) if l.startswith("{")][-1]
clock = {(i["topic"], i["consumer"]): i["latency_clock"] for i in s["inputs"]}
print("latency clocks seen on air:", sorted(set(clock.values())))
assert clock[("shipland/vessel_state", "landing_controller")] == "system-unsynchronised", clock
assert clock[("shipland/quadrotor_state", "landing_controller")] == "steady", clock
PY
echo "two hosts match shipland sim with multicast discovery and with a discovery server"
