#!/usr/bin/env bash
# timing.status_rate_hz: a realtime run whose controller publishes LandingStatus at 10 Hz (one
# in 100 commands, a period longer than the control period's 50 ms deadline) and at every change
# of flight mode. Every command is still published and
# recorded, every state has its trajectory row, each mode change (the observer frozen for
# 0.4 s: TRACKING -> NO_ESTIMATE -> TRACKING) has its status at the step it happened, the last
# status is the horizon's, and the recording's report does not take the statuses left out by
# the rate for missing ones. A lockstep scenario with the key is refused.
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
realtime_variant "$paper" "$work/s.yaml" 4.0
sed -i 's/^  mode: realtime/  mode: realtime\n  status_rate_hz: 10/' "$work/s.yaml"
grep -q "status_rate_hz: 10" "$work/s.yaml" || fail "could not set the status rate"
cat > "$work/faults.yaml" <<'YAML'
faults:
  - {kind: freeze, target: disturbance_observer, at_s: 2.0, duration_s: 0.4}
YAML
status=0
"$shipland" launch "$work/s.yaml" --faults "$work/faults.yaml" --out "$work/run" --no-progress \
  --no-plot > "$work/launch.log" 2>&1 || status=$?
cat "$work/launch.log"
[ "$status" -eq 0 ] || fail "launch exited $status"
grep -q "landing_status misses" "$work/launch.log" &&
  fail "the statuses the rate leaves out were reported missing"
/usr/bin/python3 - "$work/run/recording.sqlite" "$work/run/summary.json" "$work/run/trajectory.csv" \
  "$work/run/logs/landing_controller.log" <<'PY'
import csv, json, re, sqlite3, sys
db = sqlite3.connect(sys.argv[1])
summary = json.load(open(sys.argv[2]))
rows = list(csv.DictReader(open(sys.argv[3])))
status = [(int(s), int(m)) for s, m in db.execute("SELECT seq, flight_mode FROM landing_status ORDER BY seq")]
commands = [s for (s,) in db.execute("SELECT seq FROM control_command ORDER BY seq")]
states = db.execute("SELECT COUNT(*) FROM quadrotor_state").fetchone()[0]
print(f"{len(status)} statuses, {len(commands)} commands, {states} states, {len(rows)} rows")
# 10 Hz over 4 s: 40 periods, plus the mode changes and the last step.
modes = [m for _, m in status]
assert len(commands) > 10 * len(status), "commands are no longer published with every state"
assert status[-1][0] == 4000, f"the last status is of step {status[-1][0]}, not the horizon's"
# The rule (ControllerRole::StatusDue), replayed over the commands as published, whatever states
# a loaded machine made the controller pass over: the first command at or after each 100-step
# period's start has a status, and so has the horizon's; any other status is a change of mode
# (a command between two statuses has the mode of the one before, or it would have one).
by_seq = dict(status)
assert set(by_seq) <= set(commands), "a status without its command"
next_due, last_mode, by_period, by_change = 0, None, 0, 0
for c in commands:
    period_due = c >= next_due or c == 4000
    if c in by_seq:
        if period_due:
            by_period += 1
        else:
            assert by_seq[c] != last_mode, f"the status of step {c} is neither due nor a change of mode"
            by_change += 1
        next_due = (c // 100 + 1) * 100
        last_mode = by_seq[c]
    else:
        assert not period_due, f"command {c} was due a status (the period from {next_due}) and has none"
print(f"{by_period} statuses of the period, {by_change} of a change of mode alone")
# Each mode change the controller logged has its status: the statuses change mode as the log
# says, in order; one logged at a step ("TRACKING -> NO_ESTIMATE at step N") has its status at
# that step, in the new mode, after one in the old. (One logged "with no new QuadrotorState",
# the ladder alone, has its status with the next command.)
names = ["TRACKING", "NO_ESTIMATE", "HOLD_CLEAR", "ABORT"]
log = open(sys.argv[4]).read()
logged = re.findall(r"([A-Z_]+) -> ([A-Z_]+) (?:at step (\d+)|with no new QuadrotorState)", log)
print("transitions logged:", logged)
said = [(names[a], names[b]) for a, b in zip(modes, modes[1:]) if a != b]
assert len(logged) >= 2 and said == [(a, b) for a, b, _ in logged], (said, logged)
for a, b, k in logged:
    if not k:
        continue
    k = int(k)
    assert by_seq.get(k) == names.index(b), f"no {b} status at step {k}"
    before = max(s for s, _ in status if s < k)
    assert by_seq[before] == names.index(a), f"the status before step {k} is not {a}"
# The trajectory has a row for each answered state once the estimates came (the export's pairing
# carries the vessel offset and the phase from the status before).
assert len(rows) >= len(commands) - 200, (len(rows), len(commands))
# The status topic's deadline follows its rate (sim::topology::DeadlineS): at the control
# period's (50 ms) the controller's writer would miss one every 100 ms period.
missed = db.execute("SELECT MAX(offered_deadline_missed) FROM component_status "
                    "WHERE component = 'landing_controller'").fetchone()[0]
assert missed == 0, f"the controller's writers missed {missed} offered deadlines"
rec = summary["recording"]["topics"]["landing_status"]
assert rec["missing"] == 0 and rec["lost"] == 0, rec
PY
# The key belongs to realtime.
scenario_variant "$paper" "$work/lockstep.yaml" 1.0
sed -i 's/^  mode: lockstep/  mode: lockstep\n  status_rate_hz: 50/' "$work/lockstep.yaml"
status=0
"$shipland" sim "$work/lockstep.yaml" --out "$work/sim" --no-progress > "$work/refused.log" 2>&1 || status=$?
cat "$work/refused.log"
[ "$status" -eq 2 ] || fail "a lockstep status_rate_hz: exit $status, not 2"
grep -q "timing.status_rate_hz.*is for timing.mode realtime" "$work/refused.log" ||
  fail "the refusal does not name the key and the reason"
assert_no_leftovers "$work/"
echo "LandingStatus at its rate"
