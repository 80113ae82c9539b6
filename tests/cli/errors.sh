#!/usr/bin/env bash
# The command line refuses bad input with one clear line and a non-zero exit.
set -uo pipefail
shipland=$1 config=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
fail=0
expect() {  # expect STATUS PATTERN -- command...
  local want=$1 pattern=$2; shift 3
  local out status
  out=$("$@" 2>&1); status=$?
  if [ "$status" -ne "$want" ] || ! grep -q -- "$pattern" <<<"$out"; then
    echo "FAILED: $* -> status $status (want $want), output:"; echo "$out"; fail=1
  fi
}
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
[ "$fail" -eq 0 ] && echo "errors are clear"
exit "$fail"
