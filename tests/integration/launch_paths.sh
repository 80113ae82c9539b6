#!/usr/bin/env bash
# A manifest whose host writes its logs to an absolute directory (as a service does, say
# /var/log/shipland) and an --out that does not exist yet: the launch makes both, the logs go to
# the absolute one, the recording and summary to --out. And a component executable that is not
# there is named with the reason in the launch's output.
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
scenario_variant "$paper" "$work/s.yaml" 0.2
sed "s|^  local: {}|  local: {log_dir: $work/var/log/shipland}|" \
  "$(dirname "$paper")/../deploy/local.yaml" > "$work/abs.yaml"
grep -q "log_dir: $work/var/log/shipland" "$work/abs.yaml" || fail "could not set log_dir"
"$shipland" launch "$work/s.yaml" --deploy "$work/abs.yaml" --host local \
  --out "$work/var/lib/shipland/run" --no-plot --no-progress > "$work/run.log" 2>&1 \
  || { cat "$work/run.log"; fail "launch with an absolute log_dir failed"; }
for f in vessel_motion quadrotor_plant disturbance_observer landing_controller recorder; do
  [ -s "$work/var/log/shipland/$f.log" ] || fail "no $f.log in the absolute log_dir"
done
for f in recording.sqlite summary.json trajectory.csv; do
  [ -s "$work/var/lib/shipland/run/$f" ] || fail "no $f in --out"
done
[ ! -e "$work/var/lib/shipland/run/logs" ] || fail "logs written under --out as well"

# A component executable missing beside shipland: the launch names it and why, exit 1.
mkdir -p "$work/bin"
bin=$(dirname "$shipland")
cp "$shipland" "$bin/vessel_motion" "$bin/quadrotor_plant" "$bin/disturbance_observer" "$work/bin/"
rc=0
"$work/bin/shipland" launch "$work/s.yaml" --out "$work/missing" --no-plot --no-progress \
  > "$work/missing.log" 2>&1 || rc=$?
[ "$rc" -eq 1 ] || { cat "$work/missing.log"; fail "a missing component: launch exited $rc, not 1"; }
grep -q "landing_controller exited with status 127: cannot execute $work/bin/landing_controller: No such file or directory" \
  "$work/missing.log" || { cat "$work/missing.log"; fail "a missing component: the launch did not say why"; }
echo "absolute log_dir and a new --out: both made, each file where it belongs; a missing executable named"
