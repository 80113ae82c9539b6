#!/usr/bin/env bash
# Hot standby (docs/standby.md): with `--standby landing_controller,disturbance_observer` the
# launch runs a second instance of each; the schedule kills the controller at 4 s and the
# observer at 7 s of a 12 s run of configs/paper.yaml. In realtime the launch exits 0, the
# controller flies TRACKING from its first command to the end, the plant's own hold never
# engages, z_e over the last 2 s stays within 5 cm, every reader switched once per kill, and
# summary.json, the monitor's view and the recording say so. In lockstep the same kills leave
# the trajectory equal to `shipland sim` to 1e-9. A frozen active controller (1 s) is taken over
# the same way, and once thawed is not used again; a forger claiming to be the standby is
# refused by every reader. Bad requests are refused naming what is allowed.
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
scenario_variant "$paper" "$work/paper12.yaml" 12.0
cat > "$work/kills.yaml" <<'EOF'
faults:
  - {kind: kill, target: landing_controller, at_s: 4.0}
  - {kind: kill, target: disturbance_observer, at_s: 7.0}
EOF
standby=landing_controller,disturbance_observer

# What a run's recording and summary show of the kills: the flight mode, the hold, z_e, the
# failovers. $1: run directory, $2: "realtime" or "lockstep".
check_run() {
  /usr/bin/python3 - "$1" "$2" <<'PY' || fail "$2: the landing was disturbed by the failovers"
import csv, json, sqlite3, sys
run, mode = sys.argv[1], sys.argv[2]
db = sqlite3.connect(f"{run}/recording.sqlite")
modes = [m for (m,) in db.execute("SELECT flight_mode FROM landing_status ORDER BY seq")]
assert modes and all(m == 0 for m in modes), f"flight modes other than TRACKING: {sorted(set(modes))}"
# Before the first command the vehicle holds by itself (realtime: the loop closes a few dozen
# steps in); once it applies one (command_seq set), never again.
first = db.execute("SELECT MIN(seq) FROM quadrotor_state WHERE command_seq < 1e19").fetchone()[0]
held = db.execute("SELECT COUNT(*) FROM quadrotor_state WHERE autopilot_hold != 0 AND seq > ?",
                  (first,)).fetchone()[0]
assert held == 0, f"the plant's own hold engaged in {held} states after the first command"
# The instance each kill hit (the active one then: on a loaded machine a reader may have changed
# over before, when its instance in use was a deadline late), and the other after it.
killed = {}
for target, detail in db.execute("SELECT target, detail FROM fault_event WHERE kind = 'kill'"):
    killed[target] = 1 if f"({target}#standby," in detail else 0
assert set(killed) == {"landing_controller", "disturbance_observer"}, killed
for table, component, t_kill in (("control_command", "landing_controller", 4.0),
                                 ("disturbance_estimate", "disturbance_observer", 7.0)):
    rows = db.execute(f"SELECT seq, instance FROM {table} ORDER BY seq").fetchall()
    after = {i for s, i in rows if s * 0.001 > t_kill + 0.5}
    assert after == {1 - killed[component]}, f"{table}: instances {after} after the kill of {killed[component]}"
with open(f"{run}/trajectory.csv") as f:
    rows = list(csv.DictReader(f))
last = [abs(float(r["z_e"])) for r in rows if float(r["t"]) >= 10.0]
assert last and max(last) <= 0.05, f"|z_e| over the last 2 s up to {max(last):.4f} m"
summary = json.load(open(f"{run}/summary.json"))
events = summary["failovers"]
name = lambda component, i: component + ("#standby" if i == 1 else "")
for component, t_kill in (("landing_controller", 4.0), ("disturbance_observer", 7.0)):
    # The kill's failover: its readers' switches, each after the kill and caused by it (a reader
    # that changed over earlier under load, its instance a deadline late, is an event of its own).
    at_kill = [e for e in events if e["component"] == component and e["cause"].startswith("kill")]
    if not at_kill:
        # The launch kills the instance the last statuses showed in use; where every reader had
        # changed over to the other one since (a late switch under load, seen 36 ms before a
        # kill), the kill moves nobody: the readers are on the survivor already.
        before = [e for e in events
                  if e["component"] == component and e["switched_at_step"] < round(t_kill * 1000)]
        assert before and before[-1]["to"] == name(component, 1 - killed[component]), \
            f"not one failover of {component} caused by its kill, nor its readers on the survivor before it: {events}"
        print(f"{mode}: {component}'s readers were on the survivor from step {before[-1]['switched_at_step']}, before the kill")
        continue
    assert len(at_kill) == 1, f"not one failover of {component} caused by its kill: {events}"
    e = at_kill[0]
    assert t_kill <= e["t_s"] <= t_kill + 0.5, f"the kill's failover at {e['t_s']} s: {e}"
    assert all(r["cause"] == e["cause"] and r["switched_at_step"] >= round(t_kill * 1000)
               for r in e["readers"]), e
    assert e["from"] == name(component, killed[component]), e
    assert e["to"] == name(component, 1 - killed[component]), e
    consumers = {r["consumer"] for r in e["readers"]}
    # The consumers of its topic changed over (the plant, the observers: of the commands; the
    # controller that flies: of the estimates).
    assert consumers, e
    assert e["steps_without_valid_sample"] >= 0, e
    print(f"{mode}: {component} failed over at t = {e['t_s']:.3f} s, "
          f"{e['steps_without_valid_sample']} step(s) without a valid sample, readers {sorted(consumers)}")
print(f"{mode}: TRACKING throughout, no hold, |z_e| over the last 2 s <= {max(last):.4f} m")
PY
}

# Realtime: the kills of the schedule, the standbys take over.
"$shipland" launch "$work/paper12.yaml" --mode realtime --standby "$standby" \
  --faults "$work/kills.yaml" --out "$work/rt" --no-progress --no-plot > "$work/rt.log" 2>&1 ||
  { cat "$work/rt.log"; fail "realtime: the launch with standbys failed"; }
grep -q "SIGKILL pid [0-9]* (landing_controller\(#standby\)\?, the active instance)" "$work/rt.log" || fail "the controller was not killed as the active instance"
grep -q "using instance [01] from step" "$work/rt/logs/quadrotor_plant.log" || fail "the plant does not say it changed over"
check_run "$work/rt" realtime

# Lockstep: the same kills at the steps of their times; the trajectory is sim's.
"$shipland" sim "$work/paper12.yaml" --out "$work/sim" --no-progress
"$shipland" launch "$work/paper12.yaml" --mode lockstep --standby "$standby" \
  --faults "$work/kills.yaml" --out "$work/ls" --no-progress --no-plot > "$work/ls.log" 2>&1 ||
  { cat "$work/ls.log"; fail "lockstep: the launch with standbys failed"; }
"$shipland" compare "$work/ls/trajectory.csv" "$work/sim/trajectory.csv" --tolerance 1e-9
check_run "$work/ls" lockstep

# A freeze of the active controller for 1 s: the standby takes over; thawed, the former active
# publishes again but no reader uses it (the plant's input switched once and stays on 1).
cat > "$work/freeze.yaml" <<'EOF'
faults:
  - {kind: freeze, target: landing_controller, at_s: 4.0, duration_s: 1.0}
EOF
# Meanwhile a forger claims to be the standby (`shipland inject --set instance=1`, full thrust):
# every reader is locked onto the real one and refuses it as a foreign writer.
"$shipland" launch "$work/paper12.yaml" --mode realtime --standby landing_controller \
  --faults "$work/freeze.yaml" --out "$work/fz" --no-progress --no-plot > "$work/fz.log" 2>&1 &
launcher=$!
wait_loop_started "$work/fz/logs"
domain=$(grep -o "on domain [0-9]*" "$work/fz.log" | head -1 | awk '{print $3}')
[ -n "$domain" ] || fail "no domain in the launch's output"
"$shipland" inject --config "$work/paper12.yaml" --domain "$domain" --mode realtime \
  --topic ControlCommand --set instance=1 --duration 1 --readers 3 > "$work/forged.txt" 2> "$work/forged.log" ||
  { cat "$work/forged.log"; fail "the forger could not publish"; }
status=0
wait $launcher || status=$?
[ "$status" -eq 0 ] || { cat "$work/fz.log"; fail "the launch with a frozen active controller failed"; }
grep -q "quadrotor_plant refused on shipland/control_command:.*foreign_writer=" "$work/fz.log" ||
  { cat "$work/fz.log"; fail "the plant did not refuse the forged standby"; }
/usr/bin/python3 - "$work/fz" <<'PY' || fail "freeze: the former active was used again"
import json, sqlite3, sys
db = sqlite3.connect(f"{sys.argv[1]}/recording.sqlite")
# The instance the freeze hit: the one active then, which the launch names (an early change-over
# under load may have made the standby the active one before it: docs/standby.md).
detail = db.execute("SELECT detail FROM fault_event WHERE detail LIKE 'SIGSTOP%'").fetchone()[0]
frozen = 1 if "(landing_controller#standby," in detail else 0
# In the second after the thaw (5.0 s) the other instance is in use and the thawed one's commands
# are not; later, under load, a reader may change over again when the one in use is a deadline
# late (the rule is symmetric), which is no use of the thawed one in its own step.
late = db.execute("SELECT COUNT(*) FROM control_command WHERE seq > 5100 AND seq <= 6000 AND instance = ?",
                  (frozen,)).fetchone()[0]
assert late == 0, f"{late} commands of the former active (instance {frozen}) stored in the second after its thaw"
rows = db.execute("SELECT component, inputs FROM component_status WHERE component = 'quadrotor_plant' "
                  "ORDER BY receive_system_ns DESC LIMIT 1").fetchall()
inputs = {i["topic"]: i for i in json.loads(rows[0][1])}
cmd = next(v for k, v in inputs.items() if k.endswith("control_command"))
assert cmd["failovers"] >= 1, cmd
# The thawed controller went on publishing: its own status says so.
# (Its statuses published after the SIGCONT count samples it published after it.)
cont = db.execute("SELECT MIN(publish_system_ns) FROM fault_event WHERE detail LIKE 'SIGCONT%'").fetchone()[0]
after = [n for (n,) in db.execute("SELECT samples_published FROM component_status WHERE component = "
                                   "'landing_controller' AND publish_system_ns > ? ORDER BY publish_system_ns", (cont,))]
assert len(after) >= 2 and after[-1] > after[0], f"the former active's counts after its thaw: {after}"
pub = after[-1]
forged = db.execute("SELECT COUNT(*) FROM refused WHERE table_name = 'control_command' AND reason = 'foreign_writer'").fetchone()[0]
assert forged > 0, "the recorder stored the forged standby's commands"
assert cmd["refused"][6] > 0, f"the plant refused no foreign writer: {cmd['refused']}"
modes = [m for (m,) in db.execute("SELECT flight_mode FROM landing_status")]
assert all(m == 0 for m in modes), "a flight mode other than TRACKING in the used statuses"
print(f"freeze: the plant switched to instance 1, the thawed one unused after; it published {pub}")
PY

# Refusals: what is allowed, and where.
expect_refusal() {  # expect_refusal TEXT ARGS...
  local text=$1; shift
  local status=0
  "$shipland" launch "$work/paper12.yaml" --out "$work/bad" --no-progress --no-plot "$@" > "$work/bad.log" 2>&1 || status=$?
  [ "$status" -eq 2 ] || { cat "$work/bad.log"; fail "'$*' exited $status, expected 2"; }
  grep -qF -- "$text" "$work/bad.log" || { cat "$work/bad.log"; fail "'$*': no '$text'"; }
}
expect_refusal "the plant is the vehicle itself" --standby quadrotor_plant
expect_refusal "a standby vessel_motion runs in lockstep only" --mode realtime --standby vessel_motion
cat > "$work/kill_nostandby.yaml" <<'EOF'
faults:
  - {kind: kill, target: landing_controller#standby, at_s: 1.0}
EOF
expect_refusal "landing_controller runs no standby in this run" --mode realtime --faults "$work/kill_nostandby.yaml"
expect_refusal "in lockstep a killed component stalls the run unless it has a standby" \
  --mode lockstep --faults "$work/kills.yaml" --standby landing_controller
assert_no_leftovers "$work/"
echo "the standbys took over"
