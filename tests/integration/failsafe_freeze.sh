#!/usr/bin/env bash
# The failsafe ladder and the vehicle's own failsafe, in realtime, from a fault schedule:
#  - vessel_motion frozen (SIGSTOP) at 0.5 s for 2 s: the controller enters HOLD_CLEAR before the
#    vessel's next sample (still using the last VesselState from before the freeze), the
#    quadrotor stays at least the configured clearance above the deck from then until TRACKING
#    returns (ABORT after abort_after_s); the frozen steps are skipped, not published in a burst;
#  - DisturbanceEstimate dropped by its writer at 3.2 s for 0.3 s: NO_ESTIMATE, then TRACKING;
#  - disturbance_observer frozen at 4.5 s for 1 s: NO_ESTIMATE, then TRACKING;
#  - VesselState corrupted (z2_m NaN) at 6 s for 0.2 s: refused by every reader (not_finite),
#    so stale: HOLD_CLEAR, then TRACKING;
#  - landing_controller killed at 7 s: the plant's autopilot hold engages after the last command
#    and holds to the end; the launch names the dead process and the flight goes on.
# How soon each is detected is a matter of the clock: the exact rules (the deadline, the plant's
# command timeout) are checked on a manual clock in tests/unit/test_realtime_bindings.cpp, and
# the detection times are in summary.json's faults (printed below).
# No value that is not finite reaches a recorded ControlCommand or QuadrotorState, and the
# summary lists each fault with its transitions, times and lowest clearance.
# The freeze comes at 0.5 s, while the quadrotor still descends slowly (0.15 m/s at 0.47 m):
# with the paper's thrust bound (U1 <= 10 m/s^2, 0.2 m/s^2 above gravity) a descent at v needs
# v^2 / 0.4 m to stop, so no hold can keep a clearance that braking alone takes away.
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
realtime_variant "$paper" "$work/s.yaml" 9.0 3.0
cat >> "$work/s.yaml" <<'YAML'

failsafe:
  hold_clearance_m: 0.25
YAML
cat > "$work/faults.yaml" <<'YAML'
faults:
  - {kind: freeze, target: vessel_motion, at_s: 0.5, duration_s: 2.0}
  - {kind: drop, topic: DisturbanceEstimate, at_s: 3.2, duration_s: 0.3}
  - {kind: freeze, target: disturbance_observer, at_s: 4.5, duration_s: 1.0}
  - {kind: corrupt, topic: VesselState, field: z2_m, at_s: 6.0, duration_s: 0.2}
  - {kind: kill, target: landing_controller, at_s: 7.0}
YAML
status=0
"$shipland" launch "$work/s.yaml" --faults "$work/faults.yaml" --out "$work/run" --no-progress --no-plot > "$work/launch.log" 2>&1 || status=$?
cat "$work/launch.log"
[ "$status" -eq 0 ] || fail "launch exited $status; a scheduled fault is not a failure"
grep "landing_controller killed by signal 9 (SIGKILL)" "$work/launch.log" | grep -q "as the fault schedule asked" || fail "the killed controller was not named"
grep -q "fault 0 freeze vessel_motion" "$work/launch.log" || fail "the summary line of fault 0 is missing"
/usr/bin/python3 - "$work/run/recording.sqlite" "$work/run/summary.json" <<'PY'
import json, sqlite3, sys
db = sqlite3.connect(sys.argv[1])
summary = json.load(open(sys.argv[2]))
clearance = 0.25  # the test's hold_clearance_m
faults = {f["index"]: f for f in summary["faults"]}
assert len(faults) == 5, summary["faults"]
for f in faults.values():
    print(f"fault {f['index']} {f['kind']} {f['target']}: detect {f['detect_s']}, recover {f['recover_s']}, "
          f"modes {[t['to'] for t in f['transitions']]}, lowest clearance {f['lowest_clearance_m']}, "
          f"time in mode {f['time_in_mode_s']}")
modes = db.execute("SELECT sim_time_s, flight_mode FROM landing_status ORDER BY seq").fetchall()
def first_mode(mode, after):
    return next((t for t, m in modes if m == mode and t >= after), None)
def back_to_tracking(after):
    return next((t for t, m in modes if m == 0 and t >= after), None)

# 1. The vessel frozen at (about) 1 s.
v0 = faults[0]["applied_at_s"]
hold = first_mode(2, v0 - 0.1)
assert hold is not None, "never HOLD_CLEAR"
# The frozen vessel published nothing for a while, then went on from the step due then.
seqs = [r[0] for r in db.execute("SELECT seq FROM vessel_state WHERE seq < 4000 ORDER BY seq")]
gap = max((b - a, a) for a, b in zip(seqs, seqs[1:]))
before_gap, after_gap = gap[1], gap[1] + gap[0]
print(f"VesselState skips from step {before_gap} to {after_gap} over the freeze")
# Detected before the vessel's next sample: the first HOLD_CLEAR status still used a VesselState
# from before the gap, and was published before the first one after it.
hold_seq, vessel_seq, hold_pub = db.execute(
    "SELECT seq, vessel_seq, publish_steady_ns FROM landing_status WHERE flight_mode = 2 ORDER BY seq LIMIT 1").fetchone()
next_pub = db.execute("SELECT publish_steady_ns FROM vessel_state WHERE seq = ?", (after_gap,)).fetchone()[0]
last_pub = db.execute("SELECT publish_steady_ns FROM vessel_state WHERE seq = ?", (before_gap,)).fetchone()[0]
print(f"HOLD_CLEAR at step {hold_seq} with VesselState {vessel_seq}, {(hold_pub - last_pub) / 1e9:.3f} s after "
      f"VesselState {before_gap}, {(next_pub - hold_pub) / 1e9:.3f} s before VesselState {after_gap}")
assert vessel_seq <= before_gap and hold_pub < next_pub, (vessel_seq, before_gap, hold_pub, next_pub)
assert [t["to"] for t in faults[0]["transitions"]][:3] == ["HOLD_CLEAR", "ABORT", "TRACKING"], faults[0]["transitions"]
back = back_to_tracking(faults[0]["ended_at_s"])
assert back is not None and faults[0]["recover_s"] is not None
# Clearance above the deck from HOLD_CLEAR until TRACKING is back (the deck between the samples
# around the gap: the frozen vessel integrated on without publishing).
deck = db.execute("SELECT sim_time_s, z2_m FROM vessel_state ORDER BY seq").fetchall()
import bisect
times = [t for t, _ in deck]
def heave(t):
    i = bisect.bisect_left(times, t)
    if i < len(times) and times[i] == t: return deck[i][1]
    lo, hi = deck[i - 1], deck[min(i, len(deck) - 1)]
    return lo[1] + (t - lo[0]) / (hi[0] - lo[0]) * (hi[1] - lo[1]) if hi[0] > lo[0] else lo[1]
worst = min(z - heave(t) for t, z in db.execute(
    "SELECT sim_time_s, p_E_m_2 FROM quadrotor_state WHERE sim_time_s BETWEEN ? AND ?", (hold, back)))
print(f"lowest clearance from HOLD_CLEAR to TRACKING: {worst:.3f} m (configured {clearance} m)")
assert worst >= clearance, f"{worst} m above the deck"

# No burst after the freeze: every step the vessel did not publish it reports as skipped over a
# stall (its stalled_steps), and it published each other step once.
status = db.execute("SELECT figures, outputs FROM component_status WHERE component = 'vessel_motion' "
                    "ORDER BY publish_system_ns DESC LIMIT 1").fetchone()
figures = json.loads(status[0])
published = {o["topic"]: o["published"] for o in json.loads(status[1])}["shipland/vessel_state"]
print(f"vessel_motion published {published} VesselStates, skipped {figures['stalled_steps']:.0f} steps "
      f"in {figures['stalls']:.0f} stall(s)")
assert figures["stalls"] >= 1 and figures["stalled_steps"] >= gap[0] - 1, (figures, gap)
assert published + figures["stalled_steps"] == 9001, (published, figures)

# 2. The estimate dropped at 3.2 s, and the observer frozen at 4.5 s: NO_ESTIMATE while it
# lasts, TRACKING after it. 3. The vessel state corrupted at 6 s: refused, so stale.
# (Which mode comes first is not asserted: on a loaded machine other inputs can go stale too,
# and the ladder rightly says so.)
for i, mode in ((1, "NO_ESTIMATE"), (2, "NO_ESTIMATE"), (3, "HOLD_CLEAR")):
    to = [t["to"] for t in faults[i]["transitions"]]
    assert mode in to, f"fault {i}: no {mode} in {to}"
    assert faults[i]["recover_s"] is not None, f"fault {i}: not back to TRACKING"
# Both readers refused the corrupted samples, never more than the 200 of the fault's 0.2 s (how
# many the controller's figures hold depends on when its last status before the kill at 7 s
# went out: a loaded run reported 2 of them, the observer, alive to the end, all 200).
for reader in ("disturbance_observer", "landing_controller"):
    n = summary["refused"][reader]["shipland/vessel_state"]["not_finite"]
    assert 1 <= n <= 200, (reader, summary["refused"])

# 4. The controller killed at 7 s: the vehicle's own hold.
k0 = faults[4]["applied_at_s"]
last_cmd = db.execute("SELECT MAX(sim_time_s) FROM control_command").fetchone()[0]
held = db.execute("SELECT MIN(sim_time_s), COUNT(*) FROM quadrotor_state WHERE autopilot_hold = 1 AND sim_time_s > ?", (last_cmd,)).fetchone()
assert held[0] is not None, "the plant never held"
print(f"last command at {last_cmd:.3f} s, autopilot hold from {held[0]:.3f} s ({held[1]} states)")
unheld = db.execute("SELECT COUNT(*) FROM quadrotor_state WHERE autopilot_hold = 0 AND sim_time_s > ?", (held[0],)).fetchone()[0]
assert unheld == 0, f"{unheld} states after the hold engaged were not held: no command came back"
hold_alt = db.execute("SELECT MIN(p_E_m_2), MAX(p_E_m_2) FROM quadrotor_state WHERE autopilot_hold = 1 AND sim_time_s > 0.5").fetchone()
assert hold_alt[1] - hold_alt[0] < 0.2, f"the hold let the altitude wander {hold_alt}"

# Nothing non-finite was ever recorded (SQLite keeps NaN as NULL).
for table, cols in (("control_command", ["U0_0", "U_0", "U_1", "U_2", "U_3", "F_total_N", "M_B_Nm_0"]),
                    ("quadrotor_state", ["p_E_m_0", "p_E_m_2", "eta_rad_0", "V_B_mps_2", "Omega_B_radps_0"])):
    bad = db.execute(f"SELECT COUNT(*) FROM {table} WHERE " + " OR ".join(f"{c} IS NULL" for c in cols)).fetchone()[0]
    assert bad == 0, f"{bad} non-finite rows in {table}"
events = db.execute("SELECT idx, detail FROM fault_event ORDER BY rowid").fetchall()
assert any("SIGSTOP" in d for _, d in events) and any("SIGCONT" in d for _, d in events) and any("SIGKILL" in d for _, d in events), events
PY
assert_no_leftovers "$work/"
echo "freezes and a kill handled by the failsafes"
