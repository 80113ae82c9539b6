#!/usr/bin/env bash
# The command line refuses bad input with one clear line and a non-zero exit.
source "$(dirname "$0")/../integration/lib.sh"
shipland=$1 config=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
sed 's/mass_kg: 2.0/mass_kg: -1/' "$config" > "$work/bad.yaml"
line=$(grep -n 'mass_kg: 2.0' "$config" | head -1 | cut -d: -f1)
expect 2 "bad.yaml:$line:.*quadrotor.mass_kg: -1 is not allowed: must be > 0" -- "$shipland" sim "$work/bad.yaml" --out "$work/o"
expect 2 "shipland sim runs the vessel model only" -- "$shipland" sim "$(dirname "$config")/jonswap.yaml" --out "$work/o"
expect 105 "does not exist" -- "$shipland" sim "$work/none.yaml"
expect 2 "no trajectory.csv" -- "$shipland" plot "$work"
expect 0 "Usage" -- "$shipland" --help
expect 0 "--out" -- "$shipland" sim --help
expect 0 "dir" -- "$shipland" plot --help
expect 106 "A subcommand is required" -- "$shipland"
[ "$expect_failed" -eq 0 ] && echo "errors are clear"
exit "$expect_failed"
