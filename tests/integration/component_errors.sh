#!/usr/bin/env bash
# A component given a bad scenario exits non-zero with one clear line naming the file and key;
# a component whose inputs never appear reports them as never heard from and exits non-zero.
source "$(dirname "$0")/lib.sh"
bin=$1 paper=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
sed 's/k2: \[1.0, 3.5/k2: [1.0, -3.5/' "$paper" > "$work/bad.yaml"
status=0
"$bin/landing_controller" --config "$work/bad.yaml" --domain 231 > "$work/bad.log" 2>&1 || status=$?
cat "$work/bad.log"
[ "$status" -eq 2 ] || fail "bad scenario: exit status $status, expected 2"
[ "$(grep -c error "$work/bad.log")" -eq 1 ] || fail "expected one error line"
grep -q "bad.yaml:[0-9]*:[0-9]*: controller.k2\[1\]: -3.5 is not allowed: must be > 0" "$work/bad.log" || fail "message lacks file, key or value"

# Domain 231 is outside the 1..100 that `shipland launch` claims: nobody publishes there.
scenario_variant "$paper" "$work/short.yaml" 1.0 1.0
status=0
SKIP_DEFAULT_XML_FILE=1 "$bin/disturbance_observer" --config "$work/short.yaml" --domain 231 > "$work/never.log" 2>&1 || status=$?
cat "$work/never.log"
[ "$status" -ne 0 ] || fail "an observer without inputs exited 0"
grep -q "never heard from shipland/quadrotor_state, shipland/vessel_state, shipland/control_command" "$work/never.log" || fail "inputs not reported as never heard from"

# A domain whose discovery multicast port another socket holds without address reuse (as an
# outgoing socket given it from the ephemeral range does): the component says why it hears
# nobody, and which domains avoid it.
claim_domain
port=$((7400 + 250 * DOMAIN))
python3 -c "import socket, time; s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM); s.bind(('0.0.0.0', $port)); print('held', flush=True); time.sleep(60)" > "$work/holder.log" 2>&1 &
holder=$!
trap 'kill $holder 2>/dev/null || true' EXIT
for _ in $(seq 1 50); do grep -q held "$work/holder.log" && break; sleep 0.1; done
grep -q held "$work/holder.log" || fail "could not hold UDP port $port: $(cat "$work/holder.log")"
status=0
SKIP_DEFAULT_XML_FILE=1 "$bin/disturbance_observer" --config "$work/short.yaml" --domain "$DOMAIN" \
  --startup-timeout 1 > "$work/port.log" 2>&1 || status=$?
kill $holder 2>/dev/null || true
cat "$work/port.log"
[ "$status" -ne 0 ] || fail "an observer without discovery exited 0"
grep -q "Metatraffic multicast port $port cannot be opened.*multicast discovery on this domain will not reach this process.*use a domain of 1..100" "$work/port.log" \
  || fail "the taken multicast port is not explained"
status=0
"$bin/vessel_motion" --help > "$work/help.log" 2>&1 || status=$?
[ "$status" -eq 0 ] && grep -q -- "--domain" "$work/help.log" || fail "--help"
echo "component errors are clear"
