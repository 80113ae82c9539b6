#!/usr/bin/env bash
# Restart and rejoin (docs/standby.md): with `--standby landing_controller,disturbance_observer
# --restart landing_controller` the schedule kills the active controller at 4 s and again at
# 8 s of a 12 s run of configs/paper.yaml. Each time the standby takes over, the launch starts
# the dead process again, and it rejoins as the standby from the other's RoleState; at 8 s the
# rejoined one takes over. Realtime: the launch exits 0, TRACKING throughout, the plant's own
# hold never engages, |z_e| over the last 2 s within 5 cm, summary.json has both failovers and
# both rejoins within their bound, and after the second kill only the instance it did not hit.
# Lockstep: the same kills, and the trajectory equals `shipland sim` to 1e-9, which it could
# not if the state transfer missed a part (the rejoined controller flies the last 4 s). With
# both instances killed at once, the restarted ones find no state to take: they say so and
# publish nothing, and the vehicle's own hold catches it.
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
scenario_variant "$paper" "$work/paper12.yaml" 12.0
cat > "$work/kills.yaml" <<'YAML'
faults:
  - {kind: kill, target: landing_controller, at_s: 4.0}
  - {kind: kill, target: landing_controller, at_s: 8.0}
YAML
standby=(--standby landing_controller,disturbance_observer --restart landing_controller)

# $1: run directory, $2: realtime or lockstep, $3: the launch's output.
check_run() {
  /usr/bin/python3 - "$1" "$2" "$3" <<'PY' || fail "$2: the restarts disturbed the landing"
import csv, json, re, sqlite3, sys
run, mode, launch_log = sys.argv[1], sys.argv[2], open(sys.argv[3]).read()
db = sqlite3.connect(f"{run}/recording.sqlite")
modes = {m for (m,) in db.execute("SELECT flight_mode FROM landing_status")}
assert modes == {0}, f"flight modes other than TRACKING: {sorted(modes)}"
first = db.execute("SELECT MIN(seq) FROM quadrotor_state WHERE command_seq < 1e19").fetchone()[0]
held = db.execute("SELECT COUNT(*) FROM quadrotor_state WHERE autopilot_hold != 0 AND seq > ?",
                  (first,)).fetchone()[0]
assert held == 0, f"the plant's own hold engaged in {held} states after the first command"
kills = [1 if "(landing_controller#standby," in d else 0
         for (d,) in db.execute("SELECT detail FROM fault_event WHERE kind = 'kill' ORDER BY idx")]
assert len(kills) == 2, f"kills: {kills}"
# Each kill hit the active instance then (on a loaded machine a reader may change over to the
# rejoined standby before the second kill: that one is then the one killed).
rows = db.execute("SELECT seq, instance FROM control_command ORDER BY seq").fetchall()
between = {i for s, i in rows if 4.5 < s * 0.001 < 7.9}
after = {i for s, i in rows if 8.5 < s * 0.001 < 9.5}
assert 1 - kills[0] in between, f"commands of instances {between} between the kills"
# In the second after the second kill: the other alone (later, under load, a reader may change
# over to the one restarted again, once it is the standby: the rule is symmetric).
assert after == {1 - kills[1]}, f"commands of instances {after} after the second kill"
with open(f"{run}/trajectory.csv") as f:
    last = [abs(float(r["z_e"])) for r in csv.DictReader(f) if float(r["t"]) >= 10.0]
assert last and max(last) <= 0.05, f"|z_e| over the last 2 s up to {max(last):.4f} m"
summary = json.load(open(f"{run}/summary.json"))
name = lambda i: "landing_controller" + ("#standby" if i == 1 else "")
for t, k in ((4.0, kills[0]), (8.0, kills[1])):
    # The event the kill caused (a reader that changed over before it, under load, its
    # instance a deadline late, is an event of its own): every reader after the kill, within
    # 0.5 s, from the instance it hit to the other.
    e = [e for e in summary["failovers"] if e["component"] == "landing_controller"
         and e["cause"].startswith("kill") and e["cause"].endswith(f"at {t:.3f} s")]
    assert len(e) == 1 and e[0]["from"] == name(k) and e[0]["to"] == name(1 - k), (t, summary["failovers"])
    assert all(t <= r["switched_at_step"] * 0.001 <= t + 0.5 for r in e[0]["readers"]), e[0]
rejoins = summary["rejoins"]
# Each kill's process rejoined; a rejoin besides those is of a process the launch says exited on
# its own and restarted (under load a lockstep standby, which the loop does not wait for, can
# fall behind its writers' history, lose a step and exit: the restart is how it comes back).
rejoined = sorted(r["process"] for r in rejoins)
for k in kills:
    assert name(k) in rejoined, (kills, rejoins)
    rejoined.remove(name(k))
for p in rejoined:
    assert re.search(re.escape(p) + r" exited with status [1-9][0-9]*: .*restarted \(standby.restart", launch_log), \
        f"{p} rejoined, but neither a kill nor an exit of its own restarted it: {rejoins}"
    print(f"{mode}: {p} exited on its own and rejoined as well")
for r in rejoins:
    assert r["within_bound"] and 1 <= r["rejoin_steps"] <= r["bound_steps"], r
    if mode == "lockstep":
        assert r["rejoin_steps"] == 1, r  # it goes on at the step after its state's
    print(f"{mode}: {r['process']} (pid {r['pid']}) hot {r['rejoin_steps']} step(s) after its "
          f"state, {r['rejoin_ms']:.0f} ms after it started (bound {r['bound_steps']} steps)")
print(f"{mode}: two failovers, the second onto the rejoined process; TRACKING, no hold, "
      f"|z_e| over the last 2 s <= {max(last):.4f} m")
PY
}

"$shipland" launch "$work/paper12.yaml" --mode realtime "${standby[@]}" \
  --faults "$work/kills.yaml" --out "$work/rt" --no-progress --no-plot > "$work/rt.log" 2>&1 ||
  { cat "$work/rt.log"; fail "realtime: the launch with restarts failed"; }
[ "$(grep -c "restarted (standby.restart" "$work/rt.log")" -eq 2 ] ||
  { cat "$work/rt.log"; fail "realtime: not two restarts"; }
grep -q "hot again" "$work/rt/logs/landing_controller.restart1.log" || fail "the first restart did not say it was hot"
grep -q "takes instance [01] (a restarted process rejoining)" "$work/rt/logs/quadrotor_plant.log" ||
  fail "the plant did not take the rejoined writer"
check_run "$work/rt" realtime "$work/rt.log"

"$shipland" sim "$work/paper12.yaml" --out "$work/sim" --no-progress
"$shipland" launch "$work/paper12.yaml" --mode lockstep "${standby[@]}" \
  --faults "$work/kills.yaml" --out "$work/ls" --no-progress --no-plot > "$work/ls.log" 2>&1 ||
  { cat "$work/ls.log"; fail "lockstep: the launch with restarts failed"; }
"$shipland" compare "$work/ls/trajectory.csv" "$work/sim/trajectory.csv" --tolerance 1e-9 ||
  fail "lockstep: the trajectory with two restarts is not sim's"
check_run "$work/ls" lockstep "$work/ls.log"

# Both instances killed at once: no state to take. The restarted ones wait for one
# (standby.rejoin_timeout_s), say why, and publish nothing; the vehicle holds by itself.
sed -e 's/^standby:.*//' "$work/paper12.yaml" > "$work/both.yaml"
printf 'standby: {rejoin_timeout_s: 1.0}\n' >> "$work/both.yaml"
cat > "$work/both_kills.yaml" <<'YAML'
faults:
  - {kind: kill, target: landing_controller, at_s: 3.0}
  - {kind: kill, target: landing_controller#standby, at_s: 3.0}
YAML
status=0
"$shipland" launch "$work/both.yaml" --mode realtime --standby landing_controller \
  --restart landing_controller --faults "$work/both_kills.yaml" --out "$work/both" --no-progress \
  --no-plot > "$work/both.log" 2>&1 || status=$?
grep -q "no state of instance [01] could be taken within standby.rejoin_timeout_s = 1 s (none came" \
  "$work"/both/logs/landing_controller*.restart1.log || { cat "$work/both.log"; fail "no rejoiner said why it had no state"; }
/usr/bin/python3 - "$work/both" <<'PY' || fail "both killed: a rejoiner without a state published, or nothing held the vehicle"
import sqlite3, sys
db = sqlite3.connect(f"{sys.argv[1]}/recording.sqlite")
late = db.execute("SELECT COUNT(*) FROM control_command WHERE seq > 3200").fetchone()[0]
assert late == 0, f"{late} commands after both were killed"
# Every state the plant published from 0.5 s after the kills on is flagged as held by its own
# failsafe (how many there are until the launch ends the run depends on the machine's speed).
held, unheld = db.execute("SELECT SUM(autopilot_hold != 0), SUM(autopilot_hold = 0) FROM quadrotor_state "
                          "WHERE seq > 3500").fetchone()
assert held and not unheld, f"after the kills {held} states held by the vehicle, {unheld} not"
print(f"both killed: no command after 3.2 s, every one of the {held} states after 3.5 s held by the vehicle")
PY
[ "$status" -ne 0 ] || fail "both killed: the launch exited 0 although the landing lost its controller"
grep -q "is not the process reporting as" "$work/both.log" && fail "both killed: a restarted process was taken for an impostor"
assert_no_leftovers "$work/"
echo "the restarted controllers rejoined as standbys"
