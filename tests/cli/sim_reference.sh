#!/usr/bin/env bash
# `shipland sim SCENARIO` gives the trajectory the code gave before (tests/reference/), to 1e-9
# in every column at every step the reference holds:
#   sim_reference.sh SHIPLAND SCENARIO WORK REFERENCE.csv[.gz] [idealised]
# idealised: the scenario with vessel.estimator off, no quadrotor.rotor_lag and no horizontal
# disturbance observer (the reference is from before the air side estimated the deck, the rotors
# lagged and the loop over the deck observed its disturbance: with those off, nothing else may
# have changed).
set -euo pipefail
shipland=$1 config=$2 work=$3 reference=$4
rm -rf "$work"; mkdir -p "$work"
if [ "${5:-}" = idealised ]; then
  sed -e "s/^  sensor:/  estimator: {on: false}\n&/" -e "/^  rotor_lag:/,+2d" \
    -e "s/^  horizontal: {}/  horizontal: {observer_gain_per_s: 0}/" "$config" > "$work/idealised.yaml"
  grep -q "^  estimator: {on: false}" "$work/idealised.yaml" || { echo "could not turn the estimator off"; exit 1; }
  ! grep -q "rotor_lag" "$work/idealised.yaml" || { echo "could not take the rotor lag out"; exit 1; }
  grep -q "^  horizontal: {observer_gain_per_s: 0}" "$work/idealised.yaml" || { echo "could not turn the horizontal observer off"; exit 1; }
  config=$work/idealised.yaml
fi
"$shipland" sim "$config" --out "$work/sim" --no-progress
/usr/bin/python3 "$(dirname "$reference")/match_reference.py" "$reference" "$work/sim/trajectory.csv" 1e-9
echo "sim matches the reference $(basename "$reference")"
