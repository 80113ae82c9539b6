#!/usr/bin/env bash
# Forged and corrupt samples change nothing, in realtime: a second writer of ControlCommand at
# full thrust and one of VesselState with NaN heave (the launch's second_writer faults, through
# `shipland inject`), and one ControlCommand with seq 2^62 and zero thrust published once by a
# separate program (the test's own `shipland inject`). Every reader refuses them (counted per
# reason in ComponentStatus, named in the summary), no NaN and no foreign command reaches the
# plant (its QuadrotorState.command_seq only ever names the controller's commands), nothing
# non-finite is recorded, and the quadrotor lands. (9 s: a new participant's writer can take
# seconds under load before every reader has matched it on its side, and a refusal counts once
# it is in the reader's final ComponentStatus.)
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
realtime_variant "$paper" "$work/s.yaml" 9.0 3.0
cat >> "$work/s.yaml" <<'YAML'

faults:
  - {kind: second_writer, topic: ControlCommand, at_s: 2.0, duration_s: 1.0}
  - {kind: second_writer, topic: VesselState, at_s: 3.5, duration_s: 1.0}
YAML
"$shipland" launch "$work/s.yaml" --out "$work/run" --no-progress --no-plot > "$work/launch.log" 2>&1 &
launcher=$!
wait_loop_started "$work/run/logs"
domain=$(grep -o "on domain [0-9]*" "$work/launch.log" | head -1 | awk '{print $3}')
[ -n "$domain" ] || fail "no domain in the launch's output"
"$shipland" inject --config "$work/s.yaml" --domain "$domain" --mode realtime --topic ControlCommand \
  --seq 4611686018427387904 --set U_0=0 --set U0_0=0 --set F_total_N=0 --count 3 --readers 3 > "$work/forged.txt" 2> "$work/forged.log" \
  || { cat "$work/forged.log"; fail "the forged command could not be published"; }
[ "$(cat "$work/forged.txt")" = "3" ] || fail "the forged command was not published"
if grep -q "publishing anyway\|not every reader acknowledged" "$work/forged.log"; then cat "$work/forged.log"; fail "the forger did not match the command's readers"; fi
status=0
wait $launcher || status=$?
cat "$work/launch.log"
[ "$status" -eq 0 ] || fail "launch exited $status"
grep -q "quadrotor_plant refused on shipland/control_command:.*foreign_writer=" "$work/launch.log" || fail "the plant's refusals are not in the summary"
grep -o "published [0-9]* sample(s) of shipland/control_command" "$work/run/logs/second_writer_0.log" | grep -o "[0-9]*" > "$work/second_writer_count.txt" || fail "the second writer did not say how many it published"
/usr/bin/python3 - "$work/run/recording.sqlite" "$work/run/summary.json" "$work/second_writer_count.txt" <<'PY'
import json, sqlite3, sys
db = sqlite3.connect(sys.argv[1])
summary = json.load(open(sys.argv[2]))
refused = summary["refused"]
print(json.dumps(refused, indent=1))
plant = refused["quadrotor_plant"]["shipland/control_command"]
# The full-thrust writer was refused (how many of its 1 s at 1 kHz reached the plant before
# the reader matched it depends on the machine's load; the bound is checked below).
assert plant.get("foreign_writer", 0) >= 1, plant
# The seq 2^62 command: refused for its stamp (time far past the horizon) or its seq.
assert plant.get("out_of_envelope", 0) + plant.get("seq_jump", 0) >= 1, plant
for reader in ("disturbance_observer", "landing_controller"):
    v = refused[reader]["shipland/vessel_state"]
    assert v.get("not_finite", 0) + v.get("foreign_writer", 0) >= 1, (reader, v)
steps = 9000
seqs = db.execute("SELECT MAX(command_seq) FROM quadrotor_state WHERE command_seq < 1.8e19").fetchone()[0]
assert seqs <= steps, f"the plant held command {seqs}"
# No forged command was taken: the plant accepted no more ControlCommands than the controller
# wrote (it writes ControlCommand and LandingStatus one for one), while the forged ones that
# reached it are counted as refused (some never reach it: a reader drops a new writer's data
# until it has matched that writer on its side).
published = int(open(sys.argv[3]).read().split()[-1])
def final_status(component):
    return db.execute("SELECT samples_published, inputs FROM component_status WHERE component = ? "
                      "ORDER BY publish_system_ns DESC LIMIT 1", (component,)).fetchone()
ctrl_commands = final_status("landing_controller")[0] // 2
plant_inputs = {i["topic"]: i for i in json.loads(final_status("quadrotor_plant")[1])}
accepted = plant_inputs["shipland/control_command"]["received"]
print(f"second writer published {published}, the plant refused {plant['foreign_writer']} as foreign; "
      f"it accepted {accepted} of the controller's {ctrl_commands} commands")
assert 1 <= plant["foreign_writer"] <= published, (published, plant)
assert accepted <= ctrl_commands, f"the plant accepted {accepted} commands, the controller wrote {ctrl_commands}"
for table, cols in (("control_command", ["U0_0", "U_0", "F_total_N"]), ("vessel_state", ["z2_m"]),
                    ("quadrotor_state", ["p_E_m_2", "eta_rad_0"])):
    bad = db.execute(f"SELECT COUNT(*) FROM {table} WHERE " + " OR ".join(f"{c} IS NULL" for c in cols)).fetchone()[0]
    assert bad == 0, f"{bad} non-finite rows in {table}"
full = db.execute("SELECT COUNT(*) FROM control_command WHERE U_0 >= 10.0 AND M_B_Nm_0 = 0 AND M_B_Nm_1 = 0").fetchone()[0]
assert full == 0, f"{full} full-thrust forged commands recorded"
z = db.execute("SELECT e1_0 FROM landing_status ORDER BY seq DESC LIMIT 1").fetchone()[0]
print(f"final z_e {z:.4f} m")
assert abs(z) < 0.1, f"did not land: z_e {z}"
PY
assert_no_leftovers "$work/"
echo "forged and corrupt samples refused"
