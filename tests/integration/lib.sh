# Shared by the multi-process tests: a scenario variant in the test's work directory, and
# checks that fail the test with a message.
set -euo pipefail

# scenario_variant SRC DST HORIZON [STARTUP_TIMEOUT]
scenario_variant() {
  sed -e "s/^  horizon_s: .*/  horizon_s: $3/" \
      -e "s/^  startup_timeout_s: .*/  startup_timeout_s: ${4:-10.0}/" "$1" > "$2"
  grep -q "horizon_s: $3" "$2" || { echo "could not set the horizon in $2"; exit 1; }
}

fail() { echo "FAIL: $*"; exit 1; }

# The number of rows of a table in a recording.
rows() { sqlite3 "$1" "SELECT COUNT(*) FROM $2"; }

# No process of this test is left: nothing whose command line names the test's directory.
assert_no_leftovers() {
  local left
  left=$(pgrep -f -- "$1" || true)
  [ -z "$left" ] || { ps -o pid,args -p $left; fail "processes left behind"; }
}

# wait_loop_started LOGDIR: until the controller of a launch has started its step loop.
wait_loop_started() {
  for _ in $(seq 1 200); do
    grep -qE "(lockstep|realtime) mode" "$1/landing_controller.log" 2>/dev/null && return 0
    sleep 0.1
  done
  fail "the components did not start (see $1)"
}
