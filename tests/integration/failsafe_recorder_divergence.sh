#!/usr/bin/env bash
# 1. The recorder is not flight-critical: killed mid-run in realtime, its death is reported
#    loudly, every component flies to its horizon and exits 0, and the launch exits 1 at the end
#    saying the run was not recorded; with --stop-on-recorder-loss the run ends at once.
# 2. A component killed by hand in realtime: named at once, the flight goes on, exit 1 at the end.
# 3. Divergence is a fault: a relative state outside failsafe.relative_envelope sends the
#    controller to ABORT, and the launch exits non-zero naming the step (here the envelope is
#    set so tight that the paper's initial heading error, 2 rad, is outside it at step 0).
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
realtime_variant "$paper" "$work/rt.yaml" 4.0 3.0
for variant in goes_on stops; do
  extra=()
  [ "$variant" = stops ] && extra=(--stop-on-recorder-loss)
  "$shipland" launch "$work/rt.yaml" --out "$work/$variant" --no-progress --no-plot "${extra[@]}" > "$work/$variant.log" 2>&1 &
  launcher=$!
  wait_loop_started "$work/$variant/logs"
  kill -9 "$(pgrep -f -- "record --config $work/rt.yaml")"
  status=0
  wait $launcher || status=$?
  cat "$work/$variant.log"
  [ "$status" -eq 1 ] || fail "$variant: launch exited $status after the recorder died, expected 1"
  if [ "$variant" = goes_on ]; then
    grep -q "THE RUN IS NOT BEING RECORDED; the flight goes on" "$work/$variant.log" || fail "the recorder's death was not reported loudly"
    grep -q "during the flight: the recorder died" "$work/$variant.log" || fail "the end does not say the recorder died"
    for r in vessel_motion quadrotor_plant; do
      grep -q "done at t = 4" "$work/$variant/logs/$r.log" || fail "$r did not fly to its horizon"
    done
    grep -q "\] done" "$work/$variant/logs/landing_controller.log" || fail "the controller did not finish"
  else
    grep -q "launch failed: 1 problem(s); every process is stopped" "$work/$variant.log" || fail "--stop-on-recorder-loss did not stop the run"
    if grep -q "done at t = 4" "$work/$variant/logs/quadrotor_plant.log"; then fail "the plant flew on"; fi
  fi
  sleep 0.5
  assert_no_leftovers "$work/"
done

# 2. A component killed by hand (not by a schedule) in realtime: named at once, the flight goes
#    on to the horizon without it, and the launch exits 1 at the end naming it.
"$shipland" launch "$work/rt.yaml" --out "$work/death" --no-progress --no-plot > "$work/death.log" 2>&1 &
launcher=$!
wait_loop_started "$work/death/logs"
kill -9 "$(pgrep -f -- "disturbance_observer --config $work/rt.yaml")"
status=0
wait $launcher || status=$?
cat "$work/death.log"
[ "$status" -eq 1 ] || fail "launch exited $status after a component died, expected 1"
grep -q "disturbance_observer killed by signal 9 (SIGKILL).*the flight goes on without it" "$work/death.log" || fail "the death was not named at once"
grep -q "during the flight: disturbance_observer killed by signal 9" "$work/death.log" || fail "the end does not name the death"
grep -q "done at t = 4" "$work/death/logs/quadrotor_plant.log" || fail "the plant did not fly to its horizon"
sleep 0.5
assert_no_leftovers "$work/"

scenario_variant "$paper" "$work/tight.yaml" 0.5
cat >> "$work/tight.yaml" <<'YAML'

failsafe:
  relative_envelope: {max_abs_heading_error_rad: 1.0}
YAML
status=0
"$shipland" launch "$work/tight.yaml" --out "$work/diverged" --no-progress --no-plot > "$work/diverged.log" 2>&1 || status=$?
cat "$work/diverged.log"
[ "$status" -ne 0 ] || fail "a diverged run exited 0"
grep -q "landing_controller exited with status 1: the loop diverged at step 0: diverged: |psi_e| = 2 rad > 1" "$work/diverged.log" || fail "the launch did not name the step"
grep -q "TRACKING -> ABORT at step 0" "$work/diverged/logs/landing_controller.log" || fail "no ABORT"
echo "the recorder's death and a divergence are handled"
