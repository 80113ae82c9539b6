#!/usr/bin/env bash
# The command line refuses bad input with one clear line and a non-zero exit.
source "$(dirname "$0")/../integration/lib.sh"
shipland=$1 config=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
sed 's/mass_kg: 2.0/mass_kg: -1/' "$config" > "$work/bad.yaml"
line=$(grep -n 'mass_kg: 2.0' "$config" | head -1 | cut -d: -f1)
expect 2 "bad.yaml:$line:.*quadrotor.mass_kg: -1 is not allowed: must be > 0" -- "$shipland" sim "$work/bad.yaml" --out "$work/o"
# A replay past the end of its stream (the log is 70 s long, vessel.source.end stop).
expect 1 "the stream has no sample for run time" -- "$shipland" sim "$(dirname "$config")/jonswap.yaml" --horizon 75 --out "$work/o"
sed 's/hs_m: 2.5/hs_m: -2.5/' "$(dirname "$config")/sea_state_4.yaml" > "$work/bad_sea.yaml"
expect 2 "bad_sea.yaml:[0-9]*:.*vessel.waves.hs_m: -2.5 is not allowed: must be >= 0" -- "$shipland" sim "$work/bad_sea.yaml" --out "$work/o"
expect 2 "does not exist" -- "$shipland" sim "$work/none.yaml"
expect 2 "no trajectory.csv" -- "$shipland" plot "$work"
expect 0 "Usage" -- "$shipland" --help
expect 0 "--out" -- "$shipland" sim --help
expect 0 "dir" -- "$shipland" plot --help
expect 2 "A subcommand is required" -- "$shipland"
# Hostile files (the findings of fuzzing, tests/fuzz/regressions/): one line naming the file and
# line, exit 2, from every command that reads them; never "terminate called" or an abort.
fuzz=$(dirname "$0")/../fuzz/regressions
for cmd in sim launch; do
  expect 2 "key_is_a_list.yaml:1:1: the document: a key is a list" -- "$shipland" $cmd "$fuzz/scenario/key_is_a_list.yaml" --out "$work/o"
  expect 2 "duplicate_key.yaml:16:3: quadrotor.mass_kg: given twice (first at line 15 as .2.0., here as .-5.0.)" -- "$shipland" $cmd "$fuzz/scenario/duplicate_key.yaml" --out "$work/o"
  expect 2 "horizon_1e12.yaml:4:14: simulation.horizon_s: 1.0e12 is not allowed: .*at most 1e9 s" -- "$shipland" $cmd "$fuzz/scenario/horizon_1e12.yaml" --out "$work/o"
done
expect 2 "key_is_a_mapping.yaml:1:1: the document: a key is a mapping" -- "$shipland" launch "$config" --deploy "$fuzz/deployment/key_is_a_mapping.yaml" --host ship --out "$work/o"
expect 2 "duplicate_key.yaml:.*transport: given twice" -- "$shipland" launch "$config" --deploy "$fuzz/deployment/duplicate_key.yaml" --host ship --out "$work/o"
if grep -rq "terminate called" "$work" 2>/dev/null; then echo "FAILED: an abort reached the user"; expect_failed=1; fi
[ "$expect_failed" -eq 0 ] && echo "errors are clear"
exit "$expect_failed"
