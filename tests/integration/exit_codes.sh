#!/usr/bin/env bash
# One set of exit codes for every command (README "Exit codes"): 0 done, 1 the run failed,
# 2 bad input or usage. Each command: a success, a usage error, bad input, and a failed run
# where the command runs one ("-" in the README's table otherwise).
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3
bin=$(dirname "$shipland")
rm -rf "$work"; mkdir -p "$work"
expect_failed=0
scenario_variant "$paper" "$work/short.yaml" 0.1
realtime_variant "$paper" "$work/rt.yaml" 30.0
# Unstable gains with the saturation opened: the loop diverges within ten steps.
sed -e 's/^  k2: .*/  k2: [5000.0, 5000.0, 5000.0, 5000.0]/' \
    -e 's/^    lower: .*/    lower: [-1e300, -1e300, -1e300, -1e300]/' \
    -e 's/^    upper: .*/    upper: [1e300, 1e300, 1e300, 1e300]/' "$work/short.yaml" > "$work/diverge.yaml"
grep -q "k2: \[5000.0" "$work/diverge.yaml" || fail "could not set the gains"
sed 's/mass_kg: 2.0/mass_kg: -1/' "$work/short.yaml" > "$work/bad.yaml"
echo "not a recording" > "$work/not_a_recording.sqlite"

# sim
expect 0 "wrote"              -- "$shipland" sim "$work/short.yaml" --out "$work/sim"
expect 2 "bogus"              -- "$shipland" sim "$work/short.yaml" --bogus
expect 2 "mass_kg: -1"        -- "$shipland" sim "$work/bad.yaml" --out "$work/o"
expect 1 "not finite\|diverge\|non-finite" -- "$shipland" sim "$work/diverge.yaml" --out "$work/sim_div"
# sweep (a landing that fails is a row: exit 0)
expect 0 "wrote"              -- "$shipland" sweep "$work/short.yaml" --seeds 1..2 --out "$work/sweep" --no-plot
expect 2 "bogus"              -- "$shipland" sweep "$work/short.yaml" --bogus
expect 2 "mass_kg: -1"        -- "$shipland" sweep "$work/bad.yaml" --out "$work/o"
touch "$work/a_file"
expect 1 "cannot create"      -- "$shipland" sweep "$work/short.yaml" --seeds 1 --out "$work/a_file/sub" --no-plot
# plot
expect 0 ""                   -- "$shipland" plot "$work/sim"
expect 2 "bogus"              -- "$shipland" plot "$work/sim" --bogus
expect 2 "no trajectory.csv"  -- "$shipland" plot "$work"
expect 1 "plotting failed"    -- "$shipland" plot "$work/sim" --python /bin/false
# launch
expect 0 "run took"           -- "$shipland" launch "$work/short.yaml" --out "$work/launch" --no-plot --no-progress
expect 2 "bogus"              -- "$shipland" launch "$work/short.yaml" --bogus
expect 2 "mass_kg: -1"        -- "$shipland" launch "$work/bad.yaml" --out "$work/o"
expect 1 "diverged"           -- "$shipland" launch "$work/diverge.yaml" --out "$work/launch_div" --no-plot --no-progress
# export
expect 0 "wrote"              -- "$shipland" export "$work/launch/recording.sqlite" --csv "$work/export"
expect 2 "bogus"              -- "$shipland" export "$work/launch/recording.sqlite" --csv "$work/o" --bogus
expect 2 "not a database"     -- "$shipland" export "$work/not_a_recording.sqlite" --csv "$work/o"
expect 1 "not finite"         -- "$shipland" export "$work/launch_div/recording.sqlite" --csv "$work/export_div"
# compare
expect 0 ""                   -- "$shipland" compare "$work/sim/trajectory.csv" "$work/export/trajectory.csv"
expect 2 "bogus"              -- "$shipland" compare "$work/sim/trajectory.csv" "$work/sim/trajectory.csv" --bogus
expect 2 "does not exist"     -- "$shipland" compare "$work/none.csv" "$work/sim/trajectory.csv"
expect 1 "differ"             -- "$shipland" compare "$work/sim/trajectory.csv" "$work/sim_div/trajectory.csv"
# nan (a column without a value) agrees with nan, and with nothing else
printf 't,fc_z2\n0,nan\n1,0.5\n' > "$work/nan_a.csv"
printf 't,fc_z2\n0,nan\n1,0.5\n' > "$work/nan_b.csv"
printf 't,fc_z2\n0,0.0\n1,0.5\n' > "$work/nan_c.csv"
expect 0 ""                   -- "$shipland" compare "$work/nan_a.csv" "$work/nan_b.csv"
expect 1 "fc_z2: max |difference| inf at row 1" -- "$shipland" compare "$work/nan_a.csv" "$work/nan_c.csv"
# record (its success: every launch runs one; here its own run on a domain of this test)
claim_domain
expect 2 "bogus"              -- "$shipland" record --config "$work/short.yaml" --domain "$DOMAIN" --bogus
expect 2 "does not exist"     -- "$shipland" record --config "$work/none.yaml" --domain "$DOMAIN"
expect 1 "cannot open"        -- "$shipland" record --config "$work/short.yaml" --domain "$DOMAIN" --out /nonexistent/r.sqlite
# monitor and inject, against a running launch
"$shipland" launch "$work/rt.yaml" --out "$work/rt" --no-plot --no-progress > "$work/rt.log" 2>&1 &
launcher=$!
trap 'kill $launcher 2>/dev/null || true' EXIT
wait_loop_started "$work/rt/logs"
d=$(sed -n 's/.* mode on domain \([0-9]*\):.*/\1/p' "$work/rt.log" | head -1)
expect 0 "landing_controller" -- "$shipland" monitor --once --domain "$d"
expect 2 "bogus"              -- "$shipland" monitor --once --bogus
expect 2 "qos"                -- "$shipland" monitor --once --domain "$d" --qos "$work/none.xml"
expect 1 "a component is missing" -- "$shipland" monitor --once --domain "$DOMAIN"
expect 0 "published"          -- "$shipland" inject --config "$work/rt.yaml" --domain "$d" --mode realtime --topic VesselState --count 1
expect 2 "bogus"              -- "$shipland" inject --config "$work/rt.yaml" --domain "$d" --topic VesselState --bogus
expect 2 "Foo"                -- "$shipland" inject --config "$work/rt.yaml" --domain "$d" --topic Foo
expect 1 "no sample"          -- "$shipland" inject --config "$work/rt.yaml" --domain "$DOMAIN" --mode realtime --topic VesselState --wait 1
kill $launcher 2>/dev/null || true
wait $launcher || true
trap - EXIT
# bench
expect 0 "lockstep"           -- "$shipland" bench "$work/short.yaml" --only lockstep --out "$work/bench"
expect 2 "bogus"              -- "$shipland" bench "$work/short.yaml" --bogus
expect 2 "does not exist"     -- "$shipland" bench "$work/none.yaml"
expect 1 "diverged\|failed"   -- "$shipland" bench "$work/diverge.yaml" --only lockstep --out "$work/bench_div"
# topology (no input, no run)
expect 0 "ControlCommand"     -- "$shipland" topology
expect 2 "bogus"              -- "$shipland" topology --bogus
# the components
for c in vessel_motion quadrotor_plant disturbance_observer landing_controller; do
  expect 0 "Usage"            -- "$bin/$c" --help
  expect 2 "bogus"            -- "$bin/$c" --config "$work/short.yaml" --domain "$DOMAIN" --bogus
  expect 2 "cannot open the scenario file" -- "$bin/$c" --config "$work/none.yaml" --domain "$DOMAIN"
  expect 2 "mass_kg: -1"      -- "$bin/$c" --config "$work/bad.yaml" --domain "$DOMAIN"
done
# security
expect 0 "certificates valid for 30 days" -- "$shipland" security init "$work/sec" --days 30
expect 2 "bogus"              -- "$shipland" security init "$work/sec2" --bogus
expect 2 "exists already"     -- "$shipland" security init "$work/sec"
expect 0 "none expires within 10 days" -- "$shipland" security check "$work/sec" --within 10
expect 1 "expire within 40 days" -- "$shipland" security check "$work/sec" --within 40
expect 2 "not a directory"    -- "$shipland" security check "$work/none"
expect 0 "reissued"           -- "$shipland" security renew "$work/sec" --days 30
expect 2 "policy.yaml: missing" -- "$shipland" security renew "$work/sec/hosts/local"
expect 2 "no identity_ca.pem here" -- "$shipland" monitor --domain "$DOMAIN" --once --security "$work"
[ "$expect_failed" -eq 0 ] && echo "exit codes: 0 done, 1 failed run, 2 bad input or usage, for every command"
exit "$expect_failed"
