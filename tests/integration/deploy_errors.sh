#!/usr/bin/env bash
# `shipland launch --deploy`: a manifest or host it cannot use is refused before anything starts,
# with one line naming file, key, value and what is allowed (exit 2); a host whose peers never
# appear gives up after the peer timeout naming the missing component and its host (exit 1),
# leaving no process behind; a host that read another scenario file is refused by name;
# deploy/local.yaml runs like a plain launch.
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3 deploy=$4
rm -rf "$work"; mkdir -p "$work"
scenario_variant "$paper" "$work/paper.yaml" 2.0
m=$deploy/ship-air.yaml
expect 2 "names 2 hosts (ship, air): say which this one is with --host" -- "$shipland" launch "$work/paper.yaml" --deploy "$m" --out "$work/o"
expect 2 "\-\-host boat: not a host of .*ship-air.yaml; hosts: ship, air" -- "$shipland" launch "$work/paper.yaml" --deploy "$m" --host boat --out "$work/o"
expect 2 "requires --deploy" -- "$shipland" launch "$work/paper.yaml" --host air --out "$work/o"
sed 's/^  vessel_motion: ship/  vessel_motion: ship\n  vessel_motion: air/' "$m" > "$work/twice.yaml"
line=$(grep -n '^  vessel_motion: air' "$work/twice.yaml" | cut -d: -f1)
expect 2 "twice.yaml:$line:3: components.vessel_motion: given twice (first at line $((line - 1)) as 'ship', here as 'air')" -- "$shipland" launch "$work/paper.yaml" --deploy "$work/twice.yaml" --host air --out "$work/o"
sed 's/address: 10.77.0.1/address: 10.77.0/' "$m" > "$work/addr.yaml"
expect 2 "hosts.ship.address: '10.77.0' is not allowed: must be an IPv4 address" -- "$shipland" launch "$work/paper.yaml" --deploy "$work/addr.yaml" --host air --out "$work/o"
sed 's/address: 10.77.0.2/interface: nosuch0/' "$m" > "$work/iface.yaml"
expect 2 "host air: interface 'nosuch0' does not exist on this machine" -- "$shipland" launch "$work/paper.yaml" --deploy "$work/iface.yaml" --host air --out "$work/o"
sed 's/^domain: 42.*//' "$m" > "$work/nodomain.yaml"
expect 2 "must agree on a DDS domain" -- "$shipland" launch "$work/paper.yaml" --deploy "$work/nodomain.yaml" --host air --out "$work/o"
[ -d "$work/o/logs" ] && { echo "FAILED: a refused launch created $work/o/logs"; expect_failed=1; }

# Air alone on this machine: its components wait, the launch gives up after the peer timeout
# (air names its interface, lo, rather than an address: it is looked up on this machine.)
# Its logs go where its log_dir says.
sed -e 's/10.77.0.1/127.0.0.1/; s/address: 10.77.0.2/interface: lo\n    log_dir: airlogs/' "$m" > "$work/loopback.yaml"
claim_domain; domain=$DOMAIN
start=$(date +%s)
expect 1 "vessel_motion on ship (127.0.0.1) was not discovered within 3 s: start that host's part there (shipland launch .* --host ship)" -- \
  "$shipland" launch "$work/paper.yaml" --deploy "$work/loopback.yaml" --host air --domain $domain --peer-timeout 3 --out "$work/alone" --no-progress --no-plot
[ $(( $(date +%s) - start )) -lt 30 ] || { echo "FAILED: the peer timeout took too long"; expect_failed=1; }
sleep 0.5
assert_no_leftovers "$work/alone"
[ -s "$work/alone/airlogs/quadrotor_plant.log" ] || { echo "FAILED: no plant log in air's log_dir"; expect_failed=1; }

# The ship side started (by hand, as its own host would) with another scenario file: air's launch
# sees its digest in vessel_motion's ComponentStatus and refuses the run, naming both.
cp "$work/paper.yaml" "$work/ship_paper.yaml"
echo "# edited on the ship" >> "$work/ship_paper.yaml"
claim_domain; domain=$DOMAIN
"$shipland" launch "$work/paper.yaml" --deploy "$work/loopback.yaml" --host air --domain $domain \
  --peer-timeout 20 --out "$work/differ" --no-progress --no-plot > "$work/differ.log" 2>&1 &
air=$!
for _ in $(seq 1 100); do [ -s "$work/differ/fastdds_air.xml" ] && break; sleep 0.1; done
SHIPLAND_QOS_FILE="$work/differ/fastdds_air.xml" "$(dirname "$shipland")/vessel_motion" \
  --config "$work/ship_paper.yaml" --domain $domain --mode lockstep --with-recorder \
  --host-name ship --startup-timeout 20 > "$work/differ_ship.log" 2>&1 &
ship=$!
status=0; wait $air || status=$?
kill $ship 2>/dev/null || true; wait $ship 2>/dev/null || true
if [ "$status" -ne 1 ] || ! grep -q "vessel_motion on ship read a different scenario (digest [0-9a-f]*) from the one this launch read (.*paper.yaml, digest [0-9a-f]*)" "$work/differ.log"; then
  cat "$work/differ.log"; echo "FAILED: different scenario files were not refused (exit $status)"; expect_failed=1
fi
sleep 0.5
assert_no_leftovers "$work/differ"

# deploy/local.yaml is what a plain launch does.
"$shipland" launch "$work/paper.yaml" --deploy "$deploy/local.yaml" --out "$work/local" --no-progress --no-plot > "$work/local.log" 2>&1 \
  || { cat "$work/local.log"; fail "the launch with deploy/local.yaml failed"; }
"$shipland" sim "$work/paper.yaml" --out "$work/sim" --no-progress 2> /dev/null
"$shipland" compare "$work/sim/trajectory.csv" "$work/local/trajectory.csv" --tolerance 1e-9 > /dev/null \
  || fail "deploy/local.yaml differs from shipland sim"
[ "$expect_failed" -eq 0 ] || exit 1
echo "deployment errors are clear; a lone host times out naming its peer; local.yaml matches sim"
