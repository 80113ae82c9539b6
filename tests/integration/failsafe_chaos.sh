#!/usr/bin/env bash
# One death is one death: in realtime, each of the four components is killed (SIGKILL) ten
# times and frozen (SIGSTOP for 0.5 s, then SIGCONT) ten times, in 40 short runs of the four
# processes (over UDP, the default transport). No other process ever dies of a signal or
# aborts (no "owner died", "terminate called", "Aborted" or "pure virtual" in any log): each
# either finishes its horizon or gives up with its own error and exit status 1.
# The domain is claimed as `shipland launch` claims its own. CHAOS_ROUNDS changes the number of
# rounds, CHAOS_QOS the Fast DDS profile file (to measure another transport).
source "$(dirname "$0")/lib.sh"
bin=$1 paper=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
claim_domain
realtime_variant "$paper" "$work/s.yaml" 3.0 2.0
roles=(vessel_motion quadrotor_plant disturbance_observer landing_controller)
rounds=${CHAOS_ROUNDS:-10}
export SKIP_DEFAULT_XML_FILE=1
declare -A exits
for round in $(seq 1 "$rounds"); do
  for v in 0 1 2 3; do
    victim=${roles[$v]} frozen=${roles[$(( (v + 1 + round % 3) % 4 ))]}
    run="$work/r${round}_$victim"
    mkdir -p "$run"
    declare -A pid=()
    for r in "${roles[@]}"; do
      "$bin/$r" --config "$work/s.yaml" --domain "$DOMAIN" ${CHAOS_QOS:+--qos "$CHAOS_QOS"} > "$run/$r.log" 2>&1 &
      pid[$r]=$!
    done
    sleep 1.2
    kill -STOP "${pid[$frozen]}" 2>/dev/null || true
    sleep 0.5
    kill -CONT "${pid[$frozen]}" 2>/dev/null || true
    sleep 0.2
    kill -KILL "${pid[$victim]}" 2>/dev/null || true
    for r in "${roles[@]}"; do
      st=0
      wait "${pid[$r]}" || st=$?
      [ "$r" = "$victim" ] && continue
      exits["$r:$st"]=$(( ${exits["$r:$st"]:-0} + 1 ))
      if [ "$st" -gt 128 ]; then
        tail -5 "$run/$r.log"
        fail "round $round: $r died of signal $((st - 128)) after $victim was killed (froze $frozen)"
      fi
      if grep -Eq "owner died|terminate called|Aborted|pure virtual" "$run/$r.log"; then
        grep -E "owner died|terminate called|Aborted|pure virtual" "$run/$r.log"
        fail "round $round: $r aborted after $victim was killed (froze $frozen)"
      fi
    done
    rm -rf "$run"
  done
done
for k in "${!exits[@]}"; do echo "exit status of ${k%%:*}: ${k##*:} in ${exits[$k]} run(s)"; done | sort
assert_no_leftovers "$work/"
echo "$((rounds * 4)) runs: every kill and freeze stayed one process's"
