#!/usr/bin/env bash
# Opt-in real-time scheduling (scenario key realtime:). As root: every thread of a component
# given a SCHED_FIFO priority (the middleware's too, created after it was applied) runs
# SCHED_FIFO at that priority, on the CPUs asked, with its memory locked, while a component
# without settings keeps the default scheduler; the realtime run flows to its end. As an
# unprivileged user: the refusal names the setting, the system's reason and what would allow it,
# and the component exits 1 before it joins the domain; with on_refusal: continue it warns and
# runs on.
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
if [ "$(id -u)" -ne 0 ]; then
  echo "SKIPPED: SCHED_FIFO and mlockall need root (or CAP_SYS_NICE and CAP_IPC_LOCK); run the tests as root"
  exit 77
fi
bin=$(dirname "$shipland")
realtime_variant "$paper" "$work/rt.yaml" 3.0
cat >> "$work/rt.yaml" <<'YAML'

realtime:
  components:
    - {name: quadrotor_plant, priority: 20, cpus: [0], lock_memory: true, prefault_kib: 1024}
    - {name: landing_controller, priority: 20, cpus: [0], lock_memory: true}
    - {name: disturbance_observer, priority: 10}
YAML
"$shipland" launch "$work/rt.yaml" --out "$work/run" --no-progress --no-plot > "$work/launch.log" 2>&1 &
launcher=$!
wait_loop_started "$work/run/logs"
/usr/bin/python3 - "$work/rt.yaml" <<'PY' || { kill "$launcher" 2>/dev/null; fail "the real-time settings are not what the scenario asked"; }
import glob, subprocess, sys
want = {"quadrotor_plant": (1, 20, "0", True), "landing_controller": (1, 20, "0", True),
        "disturbance_observer": (1, 10, None, False), "vessel_motion": (0, 0, None, False)}
bad = []
for comp, (policy, prio, cpus, locked) in want.items():
    pids = subprocess.run(["pgrep", "-f", f"/{comp} --config {sys.argv[1]}"], capture_output=True,
                          text=True).stdout.split()
    if len(pids) != 1:
        bad.append(f"{comp}: {len(pids)} processes"); continue
    pid = pids[0]
    tasks = glob.glob(f"/proc/{pid}/task/*/stat")
    seen = set()
    for t in tasks:
        fields = open(t).read().rsplit(")", 1)[1].split()
        seen.add((int(fields[38]), int(fields[37])))  # policy (field 41), rt_priority (40)
    status = dict(l.split(":", 1) for l in open(f"/proc/{pid}/status").read().splitlines() if ":" in l)
    allowed = status["Cpus_allowed_list"].strip()
    vmlck = int(status["VmLck"].split()[0])
    print(f"{comp}: {len(tasks)} threads, (policy, priority) {sorted(seen)}, CPUs {allowed}, VmLck {vmlck} kB")
    if seen != {(policy, prio)}:
        bad.append(f"{comp}: threads at {sorted(seen)}, not {(policy, prio)}")
    if cpus is not None and allowed != cpus:
        bad.append(f"{comp}: CPUs {allowed}, not {cpus}")
    if locked and vmlck == 0:
        bad.append(f"{comp}: no memory locked")
    if len(tasks) < 4:
        bad.append(f"{comp}: {len(tasks)} threads: the middleware's are not there yet")
for b in bad: print("FAIL:", b)
sys.exit(1 if bad else 0)
PY
status=0
wait "$launcher" || status=$?
[ "$status" -eq 0 ] || { cat "$work/launch.log"; fail "the launch with real-time settings exited $status"; }
grep -q "real-time settings: CPUs \[0\], memory locked, 1024 KiB prefaulted, SCHED_FIFO priority 20" \
  "$work/run/logs/quadrotor_plant.log" || fail "the plant did not log what it applied"
# The run flowed: every component's last input seq reached the last step.
assert_loop_flowed() {
  /usr/bin/python3 - "$1" 3000 <<'PY'
import json, sqlite3, sys
db, last = sqlite3.connect(sys.argv[1]), int(sys.argv[2])
for table in ("quadrotor_state", "control_command", "disturbance_estimate", "vessel_state"):
    n, top = db.execute(f"SELECT COUNT(*), MAX(seq) FROM {table}").fetchone()
    print(f"{table}: {n} samples, last seq {top}")
    assert top == last, f"{table} ended at {top}, not {last}"
PY
}
assert_loop_flowed "$work/run/recording.sqlite" || fail "the loop did not flow to its last step"

# Unprivileged: the refusal, from a copy of the binary where any user may run it.
jail=$(mktemp -d /tmp/shipland-rt.XXXXXX)
trap 'rm -rf "$jail"' EXIT
chmod 755 "$jail"
cp "$bin/landing_controller" "$work/rt.yaml" "$jail/"
chmod 644 "$jail/rt.yaml"
as_nobody() { setpriv --reuid=65534 --regid=65534 --clear-groups --inh-caps=-all "$@"; }
status=0
(cd "$jail" && as_nobody ./landing_controller --config rt.yaml --domain 232 --startup-timeout 1) \
  > "$work/refused.log" 2>&1 || status=$?
cat "$work/refused.log"
[ "$status" -eq 1 ] || fail "an unprivileged SCHED_FIFO request exited $status, not 1"
grep -q "realtime.components\[landing_controller\].priority 20: SCHED_FIFO refused: Operation not permitted (needs root, CAP_SYS_NICE or an RLIMIT_RTPRIO of at least 20" \
  "$work/refused.log" || fail "the refusal does not name the setting, the reason and the remedy"
grep -q "realtime.on_refusal: continue runs on without it" "$work/refused.log" || fail "the refusal does not say how to run on"
sed -i 's/^realtime:$/realtime:\n  on_refusal: continue/' "$jail/rt.yaml"
status=0
(cd "$jail" && as_nobody ./landing_controller --config rt.yaml --domain 232 --startup-timeout 1) \
  > "$work/continued.log" 2>&1 || status=$?
cat "$work/continued.log"
grep -q "SCHED_FIFO refused: Operation not permitted.*running on without it" "$work/continued.log" || fail "no warning with on_refusal: continue"
grep -q "never heard from" "$work/continued.log" || fail "with on_refusal: continue it did not run on to discovery"
assert_no_leftovers "$work/"
echo "real-time settings applied where allowed, refused with their reason where not"
