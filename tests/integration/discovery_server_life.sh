#!/usr/bin/env bash
# The discovery server a server-mode launch starts ends with that launch, however it ends: at
# its horizon, on Ctrl-C, and when the launch itself is killed with SIGKILL; the next
# server-mode launch on the same port then starts its own and flies.
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
claim_domain
port=$((21000 + DOMAIN))
cat > "$work/server.yaml" <<YAML
domain: $DOMAIN
transport: udp
discovery:
  kind: server
  server_host: local
  server_port: $port
  start_server: true
hosts:
  local: {address: 127.0.0.1}
components:
  vessel_motion: local
  quadrotor_plant: local
  disturbance_observer: local
  landing_controller: local
  recorder: local
YAML
scenario_variant "$paper" "$work/short.yaml" 0.3
realtime_variant "$paper" "$work/rt.yaml" 30.0
server_pids() { pgrep -f -- "fast-discovery-server -i 0 -l 127.0.0.1 -p $port" || true; }
gone_within() {  # gone_within SECONDS: no discovery server on the port within that time
  for _ in $(seq 1 $(($1 * 10))); do [ -z "$(server_pids)" ] && return 0; sleep 0.1; done
  return 1
}
[ -z "$(server_pids)" ] || fail "a discovery server runs on port $port already"

# at its horizon
"$shipland" launch "$work/short.yaml" --deploy "$work/server.yaml" --host local --out "$work/a" \
  --no-plot --no-progress > "$work/a.log" 2>&1 || { cat "$work/a.log"; fail "server-mode launch failed"; }
grep -q "discovery server on 127.0.0.1:$port" "$work/a.log" || fail "no discovery server started"
gone_within 3 || fail "the discovery server outlived a launch that reached its horizon"

# killed: SIGINT (Ctrl-C) and SIGKILL
for sig in INT KILL; do
  "$shipland" launch "$work/rt.yaml" --deploy "$work/server.yaml" --host local --out "$work/$sig" \
    --no-plot --no-progress > "$work/$sig.log" 2>&1 &
  launcher=$!
  wait_loop_started "$work/$sig/logs"
  [ -n "$(server_pids)" ] || fail "$sig: no discovery server while the launch flies"
  kill -$sig $launcher
  wait $launcher 2>/dev/null || true
  gone_within 10 || { ps -o pid,ppid,args -p "$(server_pids)"; fail "the discovery server outlived a launch ended by SIG$sig"; }
  for _ in $(seq 1 50); do [ -z "$(pgrep -f -- "--config $work/rt.yaml" || true)" ] && break; sleep 0.2; done
  assert_no_leftovers "--config $work/rt.yaml"
  echo "SIG$sig: the discovery server and every process ended with the launch"
done

# the next one on the same port
"$shipland" launch "$work/short.yaml" --deploy "$work/server.yaml" --host local --out "$work/b" \
  --no-plot --no-progress > "$work/b.log" 2>&1 || { cat "$work/b.log"; fail "the next server-mode launch failed"; }
grep -q "discovery server on 127.0.0.1:$port" "$work/b.log" || fail "the next launch started no server"
gone_within 3 || fail "the discovery server outlived the last launch"

# A port already taken (here by a server of the test's own): the launch says why, exit 1.
fast-discovery-server -i 0 -l 127.0.0.1 -p "$port" > "$work/squatter.log" 2>&1 &
squatter=$!
trap 'kill $squatter 2>/dev/null || true' EXIT
sleep 0.5
rc=0
"$shipland" launch "$work/short.yaml" --deploy "$work/server.yaml" --host local --out "$work/c" \
  --no-plot --no-progress > "$work/c.log" 2>&1 || rc=$?
kill $squatter; wait $squatter 2>/dev/null || true
[ "$rc" -eq 1 ] || { cat "$work/c.log"; fail "a taken port: launch exited $rc, not 1"; }
grep -q "the discovery server did not start: exited with status 1: Discovery Server wasn't able to allocate the specified listening port" \
  "$work/c.log" || { cat "$work/c.log"; fail "a taken port: the launch did not say why"; }
echo "discovery server: lives and ends with its launch, and a taken port is named"
