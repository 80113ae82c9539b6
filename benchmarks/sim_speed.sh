#!/usr/bin/env bash
# `shipland sim` end to end on the paper's scenario, file output included: 5 runs, median.
set -euo pipefail
shipland=$1 config=$2 work=$3
mkdir -p "$work"
walls=()
for i in 1 2 3 4 5; do
  "$shipland" --log-level warn sim "$config" --out "$work/sim" --no-progress 2>/dev/null
  walls+=("$(sed -n 's/.*"wall_time_s": \([0-9.e-]*\).*/\1/p' "$work/sim/summary.json")")
done
median=$(printf '%s\n' "${walls[@]}" | sort -g | sed -n 3p)
horizon=$(sed -n 's/.*"horizon_s": \([0-9.e-]*\).*/\1/p' "$work/sim/summary.json")
awk -v w="$median" -v h="$horizon" 'BEGIN {
  printf "shipland sim with trajectory.csv: median wall %.3f s over 5 runs for %g s simulated = %.0fx real time\n", w, h, h / w }'
