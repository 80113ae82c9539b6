#!/usr/bin/env bash
# A vessel freeze during the final descent is a wave-off, not a touchdown (realtime, the four
# processes, the fault from outside: SIGSTOP of vessel_motion). configs/sea_state_3.yaml over
# calm water, its descent at 2 s (FINAL from 5.8 s in `shipland sim` of it), the vessel frozen
# at 6 s for 1 s: the controller holds clear (HOLD_CLEAR), the landing is waved off (WAVE_OFF)
# with the gear still off the deck, climbs back to the hold once the vessel is back, and the next
# descent (retry_after_s 1) touches down, once, within landing.limits. The phases, the
# touchdown and the controller's counts are read from the recording.
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
configs=$(cd "$(dirname "$paper")" && pwd)
awk '/^  (waves|sensor):/ { skip = 1; next } skip && /^    / { next } { skip = 0; print }' \
  "$configs/sea_state_3.yaml" > "$work/calm_src.yaml"
realtime_variant "$work/calm_src.yaml" "$work/calm.yaml" 24.0
sed -i 's/^  descent_start_s: 20.0 .*/  descent_start_s: 2.0\n  retry_after_s: 1.0/' "$work/calm.yaml"
# No landing window: this is the failsafe's wave-off (a calm deck is always within the limits)
sed -i -e 's/^  window: .*/  window: false/' -e '/^    predictor: {first_fit_s: [0-9]*}/d' "$work/calm.yaml"
grep -q "^  window: false" "$work/calm.yaml" || fail "could not drop the window"
grep -q "^  retry_after_s: 1.0" "$work/calm.yaml" || fail "could not move the descent"
! grep -q "^  waves:" "$work/calm.yaml" || fail "could not calm the sea"
# A process starved for a few tens of ms on a loaded machine (a CI run had the observer's estimate
# 50 ms old at 4.5 s, and the descent waved off there) is judged stale at 0.25 s here, not at
# one deadline: the 1 s freeze alone is what waves the landing off.
cat >> "$work/calm.yaml" <<'YAML'

failsafe: {state_max_age_s: 0.25, vessel_max_age_s: 0.25, estimate_max_age_s: 0.25}
YAML
cat > "$work/faults.yaml" <<'YAML'
faults:
  - {kind: freeze, target: vessel_motion, at_s: 6.0, duration_s: 1.0}
YAML
status=0
"$shipland" launch "$work/calm.yaml" --faults "$work/faults.yaml" --out "$work/run" --no-progress \
  --no-plot > "$work/launch.log" 2>&1 || status=$?
[ "$status" -eq 0 ] || { cat "$work/launch.log"; fail "launch exited $status"; }
/usr/bin/python3 - "$work/run/recording.sqlite" "$work/run/summary.json" <<'PY' || fail "the wave-off"
import json, sqlite3, sys
db = sqlite3.connect(sys.argv[1])
rows = db.execute("SELECT sim_time_s, landing_phase, flight_mode FROM landing_status "
                  "ORDER BY seq").fetchall()
changes = [(rows[0][0], rows[0][1])] + [
    (b[0], b[1]) for a, b in zip(rows, rows[1:]) if a[1] != b[1]]
print("phases:", [(round(t, 2), p) for t, p in changes])
assert [p for _, p in changes] == [1, 2, 3, 5, 1, 2, 3, 4], changes
wave_off = next(t for t, p in changes if p == 5)
final = next(t for t, p in changes if p == 3)
held = [t for t, p, m in rows if m == 2]  # HOLD_CLEAR
assert held and final < wave_off <= held[0] + 0.01, (final, wave_off, held[:1])
# No contact before the second descent: the gear was off the deck through the freeze.
second = [t for t, p in changes if p == 2][1]
first_on = db.execute("SELECT MIN(sim_time_s) FROM quadrotor_state WHERE on_deck = 1").fetchone()[0]
assert first_on is not None and first_on > second, (first_on, second)
td = db.execute("SELECT sim_time_s, sink_speed_mps, miss_distance_m, within_limits "
                "FROM touchdown").fetchall()
print("touchdown:", td)
assert len(td) == 1 and td[0][0] > second and td[0][3] == 1, td
status = json.loads(db.execute("SELECT figures FROM component_status WHERE component = "
                               "'landing_controller' ORDER BY rowid DESC LIMIT 1").fetchone()[0])
figures = {f["name"]: f["value"] for f in status} if isinstance(status, list) else status
print("controller:", figures)
assert figures["wave_offs"] == 1 and figures["descents"] == 2, figures
summary = json.load(open(sys.argv[2]))
assert summary["landing"]["landed"] is True, summary["landing"]
PY
assert_no_leftovers "$work/"
echo "a vessel frozen in the final descent waves the landing off; the next attempt lands"
