#!/usr/bin/env bash
# `shipland sim SCENARIO` gives the trajectory the code gave before (tests/reference/), to 1e-9
# in every column at every step the reference holds:
#   sim_reference.sh SHIPLAND SCENARIO WORK REFERENCE.csv[.gz]
set -euo pipefail
shipland=$1 config=$2 work=$3 reference=$4
rm -rf "$work"; mkdir -p "$work"
"$shipland" sim "$config" --out "$work/sim" --no-progress
/usr/bin/python3 "$(dirname "$reference")/match_reference.py" "$reference" "$work/sim/trajectory.csv" 1e-9
echo "sim matches the reference $(basename "$reference")"
