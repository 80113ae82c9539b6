#!/usr/bin/env bash
# `shipland sim SCENARIO` gives the trajectory the code gave before (tests/reference/), to 1e-9
# in every column at every step the reference holds:
#   sim_reference.sh SHIPLAND SCENARIO WORK REFERENCE.csv[.gz] [raw-deck]
# raw-deck: the scenario with vessel.estimator off (the reference is from before the air side
# estimated the deck: with it off, nothing else may have changed).
set -euo pipefail
shipland=$1 config=$2 work=$3 reference=$4
rm -rf "$work"; mkdir -p "$work"
if [ "${5:-}" = raw-deck ]; then
  sed -e "s/^  sensor:/  estimator: {on: false}\n&/" "$config" > "$work/raw_deck.yaml"
  grep -q "^  estimator: {on: false}" "$work/raw_deck.yaml" || { echo "could not turn the estimator off"; exit 1; }
  config=$work/raw_deck.yaml
fi
"$shipland" sim "$config" --out "$work/sim" --no-progress
/usr/bin/python3 "$(dirname "$reference")/match_reference.py" "$reference" "$work/sim/trajectory.csv" 1e-9
echo "sim matches the reference $(basename "$reference")"
