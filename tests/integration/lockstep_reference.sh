#!/usr/bin/env bash
# The four processes in lockstep over the whole of configs/paper.yaml (60 s) and the first 100 s
# of configs/sea_state_4.yaml with a 10 m/s wind over the deck, a gust, turbulence, the ship's airwake
# and the vehicle's drag (the deck window's first fit at 60 s and its refits, the final descent,
# the touchdown and the rest on the deck; the horizon changes no step before it)
# give `shipland sim`'s trajectory to 1e-9 at every step, and the paper's is the one the code
# gave before the roles' structure was redone (tests/reference/) to 1e-9 in every column at
# every step the reference holds. (Sea state 4's reference is from before the deck estimator
# and the rotor lag: cli.sim_reference_sea_state_4 holds sim to it with both off.)
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
configs=$(cd "$(dirname "$paper")" && pwd)
reference=$(cd "$(dirname "$0")/../reference" && pwd)
for run in "paper.yaml 60.0 paper_trajectory_every50.csv" \
           "sea_state_4.yaml 100.0 -"; do
  read -r scenario horizon ref <<<"$run"
  name=${scenario%.yaml}
  scenario_variant "$configs/$scenario" "$work/$scenario" "$horizon"
  if [ "$name" = sea_state_4 ]; then
    # With wind over the deck, a gust, turbulence, the ship's airwake and drag: the plant draws
    # the same wind and wake in the process as in sim.
    sed -i -e "s/^disturbance:/disturbance:\n  wind: {speed_mps: 10, from_deg: 20, over_deck: true, gust: {speed_mps: 3, from_deg: 90, start_s: 40}}\n  airwake: {}/" \
           -e "s/^  gear: {}/  drag: {}\n&/" "$work/$scenario"
    grep -q "^  wind: " "$work/$scenario" && grep -q "^  airwake: {}" "$work/$scenario" \
      && grep -q "^  drag: {}" "$work/$scenario" \
      || fail "could not add the wind, the airwake and the drag to $scenario"
  fi
  "$shipland" sim "$work/$scenario" --out "$work/$name-sim" --no-progress
  "$shipland" launch "$work/$scenario" --mode lockstep --out "$work/$name" --no-progress --no-plot \
    > "$work/$name.log" 2>&1 || { tail -30 "$work/$name.log"; fail "$scenario: the lockstep launch failed"; }
  "$shipland" compare "$work/$name/trajectory.csv" "$work/$name-sim/trajectory.csv" --tolerance 1e-9 ||
    fail "$scenario: lockstep differs from sim"
  if [ "$ref" != - ]; then
    /usr/bin/python3 "$reference/match_reference.py" "$reference/$ref" "$work/$name/trajectory.csv" 1e-9 ||
      fail "$scenario: lockstep differs from the reference $ref"
  fi
  # The recordings are large (about 64 MB a minute): what was checked need not stay.
  rm -f "$work/$name/recording.sqlite" "$work/$name-sim/trajectory.csv"
done
assert_no_leftovers "$work/"
echo "lockstep gives sim's trajectories of the paper and of sea state 4, and the paper's reference"
