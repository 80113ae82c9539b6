#!/usr/bin/env bash
# `shipland monitor --once` on a running lockstep launch sees all four components running and
# every per-step topic flowing, and exits 0; with the observer frozen (SIGSTOP) it reports it
# missing, the controller's deadline misses on its estimate rise and --once exits 1, and after
# SIGCONT it is running again; on a domain where nothing runs
# --once exits 1. --json gives one object per refresh.
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
# Paced at 1 kHz: the checks need the run going for about 10 s of its own (the trap ends it with
# the test), whatever the machine's speed.
paced_variant "$paper" "$work/paper.yaml" 120.0 1000
claim_domain; domain=$DOMAIN  # held as a launch holds its own
udp_only_manifest "$paper" "$work/udp.yaml"  # the observer is frozen below
"$shipland" launch "$work/paper.yaml" --deploy "$work/udp.yaml" --domain $domain --out "$work/run" --no-progress --no-plot --status-timeout 30 > "$work/launch.log" 2>&1 &
launcher=$!
trap 'kill -CONT $(pgrep -f -- "$work/paper.yaml") 2>/dev/null || true; kill $launcher 2>/dev/null || true; wait $launcher 2>/dev/null || true' EXIT
wait_loop_started "$work/run/logs"
sleep 1
"$shipland" monitor --qos "$work/run/fastdds_local.xml" --domain $domain --once > "$work/once.txt" || { cat "$work/once.txt"; fail "--once failed on a healthy run"; }
cat "$work/once.txt"
[ "$(grep -cE '^(vessel_motion|quadrotor_plant|disturbance_observer|landing_controller) .* running ' "$work/once.txt")" -eq 4 ] || fail "not all four running"
# Every input of every consumer (the README's process table: seven in realtime, the vessel's
# lockstep clock besides) flows, with age-at-use figures.
for input in "vessel_state disturbance_observer" "vessel_state landing_controller" \
             "quadrotor_state disturbance_observer" "quadrotor_state landing_controller" \
             "disturbance_estimate landing_controller" "control_command quadrotor_plant" \
             "control_command disturbance_observer" "control_command vessel_motion"; do
  set -- $input
  row=$(awk -v t="shipland/$1" -v c="$2" '$1 == t && $2 == c' "$work/once.txt")
  [ -n "$row" ] || fail "no row for $1 read by $2"
  rate=$(awk '{print $3}' <<<"$row")
  awk -v r="$rate" 'BEGIN { exit !(r > 0) }' || fail "$1 reaches $2 at $rate Hz"
  [ "$(awk '{print $5}' <<<"$row")" != "-" ] || fail "$2 reports no age at use for $1"
done
"$shipland" monitor --qos "$work/run/fastdds_local.xml" --domain $domain --json --duration 2 > "$work/json.txt"
/usr/bin/python3 -c "
import json, sys
lines = open('$work/json.txt').read().splitlines()
assert len(lines) >= 1, lines
j = json.loads(lines[-1])
assert {c['name'] for c in j['components'] if c['state'] == 'running'} >= {'vessel_motion', 'quadrotor_plant', 'disturbance_observer', 'landing_controller'}, j['components']
cmd = [i for i in j['inputs'] if i['topic'] == 'shipland/control_command' and i['consumer'] == 'quadrotor_plant']
assert cmd and cmd[0]['used'] > 0 and cmd[0]['age_at_use_us']['max'] >= cmd[0]['age_at_use_us']['p50'] > 0, cmd
print('json ok:', len(lines), 'objects')" || fail "--json"
# The controller's deadline misses on the observer's estimate (column DEADLINE) before the freeze.
deadline_of() { awk '$1 == "shipland/disturbance_estimate" && $2 == "landing_controller" {print $7}' "$1"; }
before=$(deadline_of "$work/once.txt")
kill -STOP "$(pgrep -f -- "disturbance_observer --config $work/paper.yaml")"
sleep 2.5
status=0
"$shipland" monitor --qos "$work/run/fastdds_local.xml" --domain $domain --once > "$work/frozen.txt" 2>&1 || status=$?
cat "$work/frozen.txt"
[ "$status" -eq 1 ] || fail "--once exited $status with a frozen component"
grep -qE '^disturbance_observer .* MISSING' "$work/frozen.txt" || fail "the frozen observer is not shown missing"
after=$(deadline_of "$work/frozen.txt")
[ "$after" -gt "$before" ] || fail "the controller's deadline misses on the estimate did not rise ($before -> $after)"
echo "deadline misses of the controller on the estimate: $before -> $after"
# SIGCONT: it reports again and is running once more.
kill -CONT "$(pgrep -f -- "disturbance_observer --config $work/paper.yaml")"
back=0
for _ in 1 2 3 4; do
  "$shipland" monitor --qos "$work/run/fastdds_local.xml" --domain $domain --once --expect disturbance_observer > "$work/back.txt" 2>&1 || true
  grep -qE '^disturbance_observer .* running ' "$work/back.txt" && { back=1; break; }
done
cat "$work/back.txt"
[ "$back" -eq 1 ] || fail "the observer is not running again after SIGCONT"
status=0
"$shipland" monitor --domain 232 --once > "$work/empty.txt" 2>&1 || status=$?
[ "$status" -eq 1 ] || fail "--once exited $status on an empty domain"
echo "the monitor sees the system"
