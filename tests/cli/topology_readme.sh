#!/usr/bin/env bash
# The README's process table is the declared topology (sim/topology.cpp), row for row, and
# every component says on --help which side it is.
source "$(dirname "$0")/../integration/lib.sh"
shipland=$1 readme=$2
bin=$(dirname "$shipland")
declared=$("$shipland" topology | grep '^| `')
written=$(grep '^| `\(vessel_motion\|quadrotor_plant\|disturbance_observer\|landing_controller\)` |' "$readme" | head -4)
if [ "$declared" != "$written" ]; then
  echo "README.md's process table differs from the declared topology:" >&2
  diff <(echo "$written") <(echo "$declared") >&2
  exit 1
fi
"$shipland" topology --full | grep -q '`shipland/control_command` | `ControlCommand` | landing_controller' ||
  fail "shipland topology --full does not list the control command's writer"
expect 0 "Ship side" -- "$bin/vessel_motion" --help
for c in quadrotor_plant disturbance_observer landing_controller; do
  expect 0 "Air side" -- "$bin/$c" --help
done
[ "$expect_failed" -eq 0 ] && echo "the README's process table is the declared topology"
exit "$expect_failed"
