#!/usr/bin/env bash
# `shipland record --format mcap`: the recorder writes the run as MCAP itself. The four
# components started by hand in lockstep with it as their recorder: the file it closes reads
# back complete with the libraries Foxglove uses (every message decoded, every step of every
# per-step topic, 0 ... the horizon's last, once). Then the same run with the recorder
# SIGKILLed once its file holds some chunks: what it leaves reads back with every message of
# its whole chunks, and each per-step topic's seqs in it have no gap (what a chunk holds is
# whole); shipland's own reader (a vessel replay from it) reads it too.
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3 npm=$4
bin=$(dirname "$shipland")
rm -rf "$work"; mkdir -p "$work"
check=$(cd "$(dirname "$0")/../mcap" && pwd)/check_mcap.cjs
[ -d "$npm/node_modules/@mcap/core" ] \
  || fail "the npm packages of tests/mcap are not in $npm (tools/setup.sh installs them)"
export SHIPLAND_NPM=$npm
pids=() recorder=""
cleanup() { for p in "${pids[@]}" $recorder; do kill "$p" 2>/dev/null || true; done; }
trap cleanup EXIT

# run NAME CONFIG: the recorder (MCAP) and the four components on a domain of their own.
run() {
  claim_domain
  "$shipland" record --config "$2" --domain "$DOMAIN" --format mcap --out "$work/$1.mcap" \
    > "$work/$1_recorder.log" 2>&1 &
  recorder=$!
  pids=()
  for c in vessel_motion quadrotor_plant disturbance_observer landing_controller; do
    "$bin/$c" --config "$2" --domain "$DOMAIN" --with-recorder > "$work/$1_$c.log" 2>&1 &
    pids+=($!)
  done
}

scenario_variant "$paper" "$work/short.yaml" 4.0
run whole "$work/short.yaml"
for p in "${pids[@]}"; do wait "$p" || { tail -n 5 "$work"/whole_*.log; fail "a component failed"; }; done
pids=()
wait "$recorder" || { cat "$work/whole_recorder.log"; fail "the MCAP recorder failed"; }
recorder=""
node "$check" stream "$work/whole.mcap" > "$work/whole.txt" || { cat "$work/whole.txt"; fail "read back"; }
cat "$work/whole.txt"
grep -qP "^complete\t1$" "$work/whole.txt" || fail "the closed file is not complete"
for t in vessel_state quadrotor_state disturbance_estimate control_command landing_status truth/vessel truth/quadrotor; do
  grep -qP "^shipland/$t\t\S+\tomgidl/cdr\t4001\t4001\t0\t4000$" "$work/whole.txt" \
    || fail "shipland/$t does not hold steps 0 ... 4000 once each"
done
grep -qP "^shipland/component_status\tshipland/component_status\tjsonschema/json\t[1-9]" \
  "$work/whole.txt" || fail "no ComponentStatus in the file"

# Killed: the paper's 60 s, the recorder SIGKILLed once its file has passed 256 KiB.
run killed "$paper"
for _ in $(seq 1 600); do
  [ "$(stat -c %s "$work/killed.mcap" 2>/dev/null || echo 0)" -gt 262144 ] && break
  kill -0 "$recorder" 2>/dev/null || fail "the recorder ended before it was killed"
  sleep 0.1
done
kill -KILL "$recorder"; wait "$recorder" 2>/dev/null || true; recorder=""
cleanup; pids=()
node "$check" stream "$work/killed.mcap" > "$work/killed.txt" \
  || { cat "$work/killed.txt"; fail "the killed recorder's file does not read back"; }
cat "$work/killed.txt"
grep -qP "^complete\t0$" "$work/killed.txt" || fail "the killed file claims to be complete"
/usr/bin/python3 - "$work/killed.txt" <<'PY' || fail "the killed file's steps"
import sys
rows = [l.rstrip("\n").split("\t") for l in open(sys.argv[1])]
steps = [r for r in rows if len(r) == 7 and r[2] == "omgidl/cdr"]
assert len(steps) == 7, steps
for topic, schema, enc, count, distinct, first, last in steps:
    n = int(count)
    assert n > 0, f"{topic}: nothing of the killed run"
    assert n == int(distinct) == int(last) + 1 and first == "0", f"{topic}: a gap {count} {first}-{last}"
    print(f"{topic}: steps 0 ... {last}, no gap")
PY
# A replay refuses the cut-short file, saying so (exit 2), and takes the closed one.
sed -e "/^vessel:/a\\  source: {kind: replay, file: $work/killed.mcap}" "$work/short.yaml" > "$work/replay_killed.yaml"
grep -q "killed.mcap" "$work/replay_killed.yaml" || fail "could not write the replay scenario"
expect 2 "cut short" -- "$shipland" sim "$work/replay_killed.yaml" --out "$work/replayed" --no-progress
[ "$expect_failed" -eq 0 ] || fail "the cut-short file was not refused as it should be"
echo "mcap_record: ok"
