#!/usr/bin/env bash
# The recording tells what happened, also when the run goes wrong:
#  1. the recorder killed with SIGKILL mid-run: the file passes PRAGMA integrity_check, exports,
#     and the export and summary.json say it is incomplete;
#  2. the launch killed with SIGKILL: its processes stop (none left running), the recorder
#     closes its file, and the export says it ends before the horizon;
#  3. a run made to diverge (unstable gains, saturation opened wide) is reported as not finite
#     with its step and topic, and the launch exits 1 (exporting what was recorded);
#  4. realtime alignment: with vessel_motion started late on purpose, the trajectory pairs each
#     quadrotor step with the vessel state its command used, and the summary's e1 is the one
#     the controller computed (LandingStatus), not the one of VesselState k;
#  5. a DDS teardown that hangs (the recorder's and vessel_motion's, by the test hook
#     SHIPLAND_TEST_HANG_TEARDOWN) ends within its bound: both exit 0 naming it, the recording
#     is closed and the launch succeeds.
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3
bin=$(dirname "$shipland")
rm -rf "$work"; mkdir -p "$work"
realtime_variant "$paper" "$work/rt.yaml" 4.0 5.0

# 1. SIGKILL of the recorder.
"$shipland" launch "$work/rt.yaml" --out "$work/killed" --no-progress --no-plot > "$work/killed.log" 2>&1 &
launcher=$!
wait_loop_started "$work/killed/logs"
sleep 0.5
kill -9 "$(pgrep -f -- "record --config $work/rt.yaml")"
status=0
wait $launcher || status=$?
cat "$work/killed.log"
[ "$status" -eq 1 ] || fail "launch exited $status after the recorder was killed, expected 1"
grep -q "the recording is incomplete: its recorder did not close it" "$work/killed.log" || fail "the launch's export did not say the recording is incomplete"
[ "$(sqlite3 "$work/killed/recording.sqlite" "PRAGMA integrity_check")" = ok ] || fail "integrity_check failed on the killed recording"
"$shipland" export "$work/killed/recording.sqlite" --csv "$work/killed_csv" > "$work/killed_export.log" 2>&1 || { cat "$work/killed_export.log"; fail "export of the killed recording failed"; }
cat "$work/killed_export.log"
grep -q "the recording is incomplete" "$work/killed_export.log" || fail "shipland export did not say the recording is incomplete"
python3 - "$work/killed_csv/summary.json" "$work/killed_csv/quadrotor_state.csv" <<'EOF'
import json, sys
s = json.load(open(sys.argv[1]))
assert s["recording"]["closed"] is False, s["recording"]
assert s["recording"]["complete"] is False
rows = sum(1 for _ in open(sys.argv[2])) - 1
assert 0 < rows < 4001, f"{rows} quadrotor states exported from the killed recording"
print(f"killed recorder: {rows} states exported, closed = false")
EOF

# 2. SIGKILL of the launch: its children get SIGTERM (PR_SET_PDEATHSIG) and stop as at Ctrl-C.
"$shipland" launch "$work/rt.yaml" --out "$work/orphans" --no-progress --no-plot > "$work/orphans.log" 2>&1 &
launcher=$!
wait_loop_started "$work/orphans/logs"
kill -9 $launcher
wait $launcher || true
for _ in $(seq 1 100); do
  pgrep -f -- "--config $work/rt.yaml" > /dev/null || break
  sleep 0.1
done
assert_no_leftovers "--config $work/rt.yaml"
"$shipland" export "$work/orphans/recording.sqlite" --csv "$work/orphans_csv" > "$work/orphans_export.log" 2>&1 || { cat "$work/orphans_export.log"; fail "export after the launch was killed failed"; }
cat "$work/orphans_export.log"
grep -q "the recording ends before the horizon" "$work/orphans_export.log" || fail "the export did not say the recording ends early"
python3 -c "
import json, sys
r = json.load(open('$work/orphans_csv/summary.json'))['recording']
assert r['closed'] is True and r['complete'] is False, r
"

# 3. Divergence: gains far beyond what the 1 ms step allows and saturation opened wide; the
#    first command asks for negative thrust, which every reader refuses.
scenario_variant "$paper" "$work/diverge.yaml" 2.0
sed -i -e 's/^  k2: .*/  k2: [5000.0, 5000.0, 5000.0, 5000.0]/' \
       -e 's/^    lower: .*/    lower: [-1e300, -1e300, -1e300, -1e300]/' \
       -e 's/^    upper: .*/    upper: [1e300, 1e300, 1e300, 1e300]/' "$work/diverge.yaml"
grep -q "k2: \[5000.0" "$work/diverge.yaml" || fail "could not set the gains"
status=0
"$shipland" sim "$work/diverge.yaml" --out "$work/diverge_sim" > "$work/diverge_sim.log" 2>&1 || status=$?
cat "$work/diverge_sim.log"
[ "$status" -eq 1 ] || fail "shipland sim exited $status on a diverging scenario, expected 1"
grep -q "the simulation diverged: .* at step [0-9]" "$work/diverge_sim.log" || fail "sim did not name the step"
status=0
"$shipland" launch "$work/diverge.yaml" --out "$work/diverge" --no-progress --no-plot > "$work/diverge.log" 2>&1 || status=$?
cat "$work/diverge.log"
[ "$status" -eq 1 ] || fail "launch exited $status on a diverging scenario, expected 1"
grep -q "the run is not finite .*first at shipland/control_command seq 0 .*F_total_N" "$work/diverge.log" || fail "the launch did not name where the run went wrong"
python3 - "$work/diverge/summary.json" <<'EOF'
import json, sys
s = json.load(open(sys.argv[1]))
assert s["finite"] is False, s["finite"]
f = s["first_non_finite"]
assert f["step"] == 0 and f["topic"] == "shipland/control_command", f
assert "out_of_envelope" in f["fields"], f
print("diverging run: first_non_finite", f)
EOF

# 4. Realtime alignment: the processes started by hand, vessel_motion 0.8 s after the others.
claim_domain
args=(--config "$work/rt.yaml" --domain "$DOMAIN" --mode realtime --with-recorder)
"$shipland" record --config "$work/rt.yaml" --domain "$DOMAIN" --mode realtime --out "$work/late/recording.sqlite" > "$work/late_recorder.log" 2>&1 &
recorder=$!
mkdir -p "$work/late"
pids=()
for c in quadrotor_plant disturbance_observer landing_controller; do
  "$bin/$c" "${args[@]}" > "$work/late_$c.log" 2>&1 &
  pids+=($!)
done
sleep 0.8
"$bin/vessel_motion" "${args[@]}" > "$work/late_vessel_motion.log" 2>&1 &
pids+=($!)
for p in "${pids[@]}" $recorder; do
  wait "$p" || { tail -n 5 "$work"/late_*.log; fail "a process of the late-vessel run failed"; }
done
"$shipland" export "$work/late/recording.sqlite" --csv "$work/late_csv" > "$work/late_export.log" 2>&1 || { cat "$work/late_export.log"; fail "export of the late-vessel run failed"; }
python3 - "$work/late/recording.sqlite" "$work/late_csv" <<'EOF'
import csv, json, sqlite3, sys
db = sqlite3.connect(sys.argv[1])
status = {r[0]: r[1:] for r in db.execute(
    "SELECT seq, flight_mode, vessel_seq, e1_0, e1_1, e1_2, e1_3 FROM landing_status")}
offsets = sorted(int(v[1]) - k for k, v in status.items() if v[0] == 0)
lead = offsets[len(offsets) // 2]
print(f"vessel steps behind the plant's (median): {-lead}")
assert lead <= -300, f"the vessel did not start late enough to test anything (offset {lead})"
vessel = {r[0]: r[1:] for r in db.execute("SELECT seq, z2_m, psi2_rad FROM vessel_state")}
rows = list(csv.DictReader(open(sys.argv[2] + "/trajectory.csv")))
checked = naive_off = 0
for r in rows:
    k = int(float(r["k"]))
    st = status.get(k)
    if st is None or st[0] != 0:
        continue
    e1 = [float(r[c]) for c in ("z_e", "phi_e", "theta_e", "psi_e")]
    assert e1 == list(st[2:]), f"step {k}: trajectory e1 {e1}, controller's {st[2:]}"
    # The vessel columns are those of the sample the controller used.
    assert float(r["z2"]) == vessel[int(st[1])][0], f"step {k}: z2 is not that of VesselState {st[1]}"
    if k in vessel and abs((float(r["z1"]) - vessel[k][0]) - e1[0]) > 1e-4:
        naive_off += 1
    checked += 1
# The property is of every TRACKING step, however many the machine's load leaves (929 of 4000
# with two busy loops beside the suite, about 3 000 alone); there must be some.
assert checked > 0, "no tracking step to compare"
assert naive_off > checked // 2, "pairing with VesselState k would give the same e1: the test tests nothing"
s = json.load(open(sys.argv[2] + "/summary.json"))
last = max(k for k, v in status.items() if v[0] == 0)
if last == max(status):
    assert [s["e1"][n]["final"] for n in ("z_e", "phi_e", "theta_e", "psi_e")] == list(status[last][2:]), s["e1"]
print(f"realtime alignment: {checked} tracking steps, e1 = the controller's in every one; "
      f"VesselState k would differ in {naive_off}")
EOF

# 5. A hung DDS teardown of the recorder and of vessel_motion.
scenario_variant "$paper" "$work/short.yaml" 0.5
status=0
SHIPLAND_TEST_HANG_TEARDOWN=recorder,vessel_motion "$shipland" launch "$work/short.yaml" --out "$work/hang" --no-progress --no-plot > "$work/hang.log" 2>&1 || status=$?
cat "$work/hang.log"
[ "$status" -eq 0 ] || fail "launch exited $status with a hung teardown, expected 0"
for c in recorder vessel_motion; do
  grep -q "$c: the DDS teardown did not finish within 5 s: ending without it" "$work/hang/logs/$c.log" || fail "$c did not end its hung teardown"
done
if grep -q "had not seen the last step after 15 s: stopping it" "$work/hang.log"; then fail "the launch had to stop the recorder"; fi
python3 -c "
import json
r = json.load(open('$work/hang/summary.json'))['recording']
assert r['closed'] is True and r['complete'] is True and r['missing'] == 0, r
"
assert_no_leftovers "--config $work/"
echo "the recording tells the truth of killed, diverging, late and hung runs"
