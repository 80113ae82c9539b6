#!/usr/bin/env bash
# `shipland export --mcap` of a lockstep landing (configs/sea_state_4.yaml, the descent at 4 s,
# the landing window on 8 s of history, 12 s): read back by the libraries Foxglove itself uses
# (@mcap/core with CRCs validated, the OMG IDL parser, the CDR reader): every channel's schema
# parses, every message decodes, its counts equal the recording's rows and every field equals
# the recording's value for the same seq (tests/mcap/check_mcap.cjs against `export --csv`),
# with zstd, lz4 and no compression; the mode transitions and the touchdown are channels; bad
# arguments are refused.
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3 npm=$4
rm -rf "$work"; mkdir -p "$work"
check=$(cd "$(dirname "$0")/../mcap" && pwd)/check_mcap.cjs
[ -d "$npm/node_modules/@mcap/core" ] \
  || fail "the npm packages of tests/mcap are not in $npm (tools/setup.sh installs them)"
export SHIPLAND_NPM=$npm
configs=$(cd "$(dirname "$paper")" && pwd)
scenario_variant "$configs/sea_state_4.yaml" "$work/land.yaml" 12.0
sed -i -e 's/^  seed: 1$/  seed: 4/' -e 's/^  descent_start_s: 20.0 /  descent_start_s: 4.0 /' \
  -e 's/^  window: .*/  window: {predictor: {order: 10, window_s: 8.0, first_fit_s: 8.0}}/' \
  -e '/^    predictor: {first_fit_s: [0-9]*}/d' "$work/land.yaml"
grep -q "first_fit_s: 8.0" "$work/land.yaml" || fail "could not shorten the window's history"
"$shipland" launch "$work/land.yaml" --out "$work/launch" --no-progress --no-plot \
  > "$work/launch.log" 2>&1 || { cat "$work/launch.log"; fail "the launch failed"; }
rec=$work/launch/recording.sqlite
"$shipland" export "$rec" --csv "$work/csv" > "$work/csv.log" 2>&1 \
  || { cat "$work/csv.log"; fail "export --csv"; }
for c in zstd lz4 none; do
  "$shipland" export "$rec" --mcap "$work/run_$c.mcap" --compression "$c" --chunk-bytes 65536 \
    > "$work/mcap_$c.log" 2>&1 || { cat "$work/mcap_$c.log"; fail "export --mcap ($c)"; }
  node "$check" export "$work/run_$c.mcap" "$work/csv" > "$work/check_$c.txt" \
    || { cat "$work/check_$c.txt"; fail "the $c MCAP file does not read back as the recording"; }
done
cat "$work/check_zstd.txt"
# Every per-step table is a cdr channel with its omgidl schema; the events are json channels.
for t in vessel_state quadrotor_state disturbance_estimate control_command landing_status; do
  n=$(rows "$rec" "$t")
  grep -qP "^shipland/$t\tshipland::msg::\w+\tomgidl/cdr\t$n$" "$work/check_zstd.txt" \
    || fail "shipland/$t is not a cdr channel of $n messages"
done
grep -qP "^shipland/touchdown\tshipland/touchdown\tjsonschema/json\t1$" "$work/check_zstd.txt" \
  || fail "the touchdown is not a json channel with its one event"
transitions=$(grep -P "^shipland/mode_transition\t" "$work/check_zstd.txt" | cut -f4)
[ "${transitions:-0}" -ge 3 ] || fail "$transitions mode transitions (HOLD, DESCEND, FINAL, TOUCHDOWN)"
status=$(grep -P "^shipland/component_status\t" "$work/check_zstd.txt" | cut -f4)
[ "$status" -eq "$(rows "$rec" component_status)" ] || fail "component_status: $status messages"
# Compression does what it is for; an uncompressed file is larger than the zstd one.
z=$(stat -c %s "$work/run_zstd.mcap") n=$(stat -c %s "$work/run_none.mcap")
[ "$z" -lt "$n" ] || fail "the zstd file ($z bytes) is not smaller than the uncompressed ($n)"
echo "sizes: zstd $z, lz4 $(stat -c %s "$work/run_lz4.mcap"), none $n, sqlite $(stat -c %s "$rec") bytes"
# Refusals: what is allowed is named, exit 2.
expect 2 "gzip not in {zstd,lz4,none}" -- "$shipland" export "$rec" --mcap "$work/x.mcap" --compression gzip
expect 2 "\[--csv,--mcap\] is required" -- "$shipland" export "$rec"
echo "not a recording" > "$work/bad.sqlite"
expect 2 "bad.sqlite" -- "$shipland" export "$work/bad.sqlite" --mcap "$work/y.mcap"
expect 1 "cannot be written" -- "$shipland" export "$rec" --mcap "$work/no/such/dir/z.mcap"
[ "$expect_failed" -eq 0 ] || fail "a bad export was not refused as it should be"
echo "mcap_export: ok"
