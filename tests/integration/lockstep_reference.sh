#!/usr/bin/env bash
# The four processes in lockstep over the whole of configs/paper.yaml (60 s) and of
# configs/sea_state_4.yaml (180 s: the deck window, its predictors' refits, the final descent,
# the touchdown and the rest on the deck) give the trajectories the code gave before the roles'
# structure was redone (tests/reference/), to 1e-9 in every column at every step the reference
# holds, and `shipland sim`'s to 1e-9 at every step.
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
configs=$(cd "$(dirname "$paper")" && pwd)
reference=$(cd "$(dirname "$0")/../reference" && pwd)
for pair in "paper.yaml paper_trajectory_every50.csv" \
            "sea_state_4.yaml sea_state_4_trajectory_every100.csv.gz"; do
  read -r scenario ref <<<"$pair"
  name=${scenario%.yaml}
  "$shipland" sim "$configs/$scenario" --out "$work/$name-sim" --no-progress
  "$shipland" launch "$configs/$scenario" --mode lockstep --out "$work/$name" --no-progress --no-plot \
    > "$work/$name.log" 2>&1 || { tail -30 "$work/$name.log"; fail "$scenario: the lockstep launch failed"; }
  "$shipland" compare "$work/$name/trajectory.csv" "$work/$name-sim/trajectory.csv" --tolerance 1e-9 ||
    fail "$scenario: lockstep differs from sim"
  /usr/bin/python3 "$reference/match_reference.py" "$reference/$ref" "$work/$name/trajectory.csv" 1e-9 ||
    fail "$scenario: lockstep differs from the reference $ref"
  # The recordings are large (about 64 MB a minute): what was checked need not stay.
  rm -f "$work/$name/recording.sqlite" "$work/$name-sim/trajectory.csv"
done
assert_no_leftovers "$work/"
echo "lockstep gives the reference trajectories of the paper and of sea state 4"
