#!/usr/bin/env bash
# A manifest whose host writes its logs to an absolute directory (as a service does, say
# /var/log/shipland) and an --out that does not exist yet: the launch makes both, the logs go to
# the absolute one, the recording and summary to --out.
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
echo "absolute log_dir and a new --out: both made, each file where it belongs"
