#!/usr/bin/env bash
# The priority of what `shipland launch` starts: every thread of every component and of the
# recorder runs 5 nice levels above the launcher by default (--nice), at the launcher's with
# --nice 0, and a launcher that may not raise it says so and runs them at its own.
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
if [ "$(id -u)" -ne 0 ]; then
  echo "SKIPPED: raising the priority of the components needs root (or CAP_SYS_NICE)"
  exit 77
fi
realtime_variant "$paper" "$work/rt.yaml" 4.0

# run NAME EXPECTED_NICE [PREFIX...]: a launch (behind PREFIX), the niceness of every thread of
# its processes while they fly.
run() {
  local name=$1 expected=$2; shift 2
  "$@" "$shipland" launch "$work/rt.yaml" --out "$work/$name" --no-progress --no-plot \
    ${NICE_ARGS:-} > "$work/$name.log" 2>&1 &
  local launcher=$!
  wait_loop_started "$work/$name/logs"
  local pids seen=0
  pids=$(pgrep -f -- "--config $work/rt.yaml" || true)
  for p in $pids; do
    local comm nices
    comm=$(ps -o comm= -p "$p" || true)
    nices=$(ps -L -o ni= -p "$p" | sort -u | tr -d ' ' | tr '\n' ' ')
    [ -n "$comm" ] || continue
    echo "$name: $comm (pid $p) threads at nice $nices"
    [ "$nices" = "$expected " ] || fail "$name: $comm runs at nice $nices, not $expected"
    seen=$((seen + 1))
  done
  [ "$seen" -ge 5 ] || fail "$name: only $seen processes of the launch were found"
  wait "$launcher" || fail "$name: launch exited $? (see $work/$name.log)"
}

run default -5
grep -q "launcher's priority" "$work/default.log" && fail "default: a warning about priority"
NICE_ARGS="--nice 0" run nice0 0
NICE_ARGS="--nice -3" run nice3 -3
# Root without CAP_SYS_NICE may not raise a priority: the launch warns, once, and flies.
run nocap 0 setpriv --inh-caps=-sys_nice --bounding-set=-sys_nice
n=$(grep -c "the processes run at the launcher's priority: changing the niceness by -5 needs root or CAP_SYS_NICE" "$work/nocap.log" || true)
[ "$n" -eq 1 ] || { cat "$work/nocap.log"; fail "nocap: $n warnings about the priority, not 1"; }
echo "priorities as asked"
