# Shared by the multi-process tests: a scenario variant in the test's work directory, and
# checks that fail the test with a message.
set -euo pipefail

# scenario_variant SRC DST HORIZON [STARTUP_TIMEOUT]
scenario_variant() {
  sed -e "s/^  horizon_s: .*/  horizon_s: $3/" \
      -e "s/^  startup_timeout_s: .*/  startup_timeout_s: ${4:-10.0}/" "$1" > "$2"
  grep -q "horizon_s: $3" "$2" || { echo "could not set the horizon in $2"; exit 1; }
}

# paced_variant SRC DST HORIZON RATE: scenario_variant of a lockstep run paced at RATE steps a
# second (timing.lockstep_max_rate_hz), for a test that acts on the running launch by the wall
# clock: how far the run has got then no longer depends on the machine's speed.
paced_variant() {
  scenario_variant "$1" "$2" "$3"
  sed -i "s/^timing:/timing:\n  lockstep_max_rate_hz: $4/" "$2"
  grep -q "^  lockstep_max_rate_hz: $4" "$2" || { echo "could not set the pace in $2"; exit 1; }
}

# realtime_variant SRC DST HORIZON [STARTUP_TIMEOUT]: scenario_variant in realtime mode.
realtime_variant() {
  scenario_variant "$@"
  sed -i 's/^  mode: .*/  mode: realtime/' "$2"
  grep -q "^  mode: realtime" "$2" || { echo "could not set realtime mode in $2"; exit 1; }
}

fail() { echo "FAIL: $*"; exit 1; }

# claim_domain: sets DOMAIN to a DDS domain no `shipland launch` or other test of this machine
# holds, by the launch's own locks (/tmp/shipland-domains/N.lock, flock), taken from 100
# downwards (launches claim upwards) and held on a descriptor of its own until the test exits
# (so a test can claim several).
claim_domain() {
  mkdir -p /tmp/shipland-domains
  local d fd
  for d in $(seq 100 -1 1); do
    exec {fd}> "/tmp/shipland-domains/$d.lock"
    if flock -n "$fd"; then DOMAIN=$d; return 0; fi
    exec {fd}>&-
  done
  fail "no free DDS domain among 1..100"
}

# The number of rows of a table in a recording.
rows() { sqlite3 "$1" "SELECT COUNT(*) FROM $2"; }

# No process of this test is left: nothing whose command line names the test's directory.
assert_no_leftovers() {
  local left
  left=$(pgrep -f -- "$1" || true)
  [ -z "$left" ] || { ps -o pid,args -p $left; fail "processes left behind"; }
}

# wait_loop_started LOGDIR: until the loop of a launch runs, as its samples show: the recording
# beside LOGDIR holds the controller's first LandingStatus (logs are for people, not tests).
wait_loop_started() {
  local rec="$1/../recording.sqlite" n
  for _ in $(seq 1 200); do
    n=$(sqlite3 "file:$rec?mode=ro" "SELECT COUNT(*) FROM landing_status" 2>/dev/null || true)
    [ -n "$n" ] && [ "$n" -gt 0 ] && return 0
    sleep 0.1
  done
  fail "the loop did not start: no LandingStatus in $rec (see $1)"
}

# Two network namespaces joined by a veth pair stand in for the hosts `ship` (10.77.0.1) and
# `air` (10.77.0.2) of deploy/ship-air.yaml. Sets SHIP, AIR (namespace names) and SHIP_IF,
# AIR_IF (their ends of the link). Exits 77 (reported as skipped, with the reason) where the
# machine cannot create namespaces. The caller's trap must call netns_teardown.
netns_setup() {
  if [ "$(id -u)" -ne 0 ]; then
    echo "SKIPPED: creating network namespaces (ip netns) needs root; run the tests as root"
    exit 77
  fi
  SHIP=shipland-ship-$$ AIR=shipland-air-$$ SHIP_IF=sls$$ AIR_IF=sla$$
  if ! ip netns add "$SHIP" 2> "$work/netns.err"; then
    echo "SKIPPED: this machine cannot create network namespaces: $(cat "$work/netns.err")"
    exit 77
  fi
  ip netns add "$AIR"
  ip link add "$SHIP_IF" type veth peer name "$AIR_IF"
  ip link set "$SHIP_IF" netns "$SHIP"
  ip link set "$AIR_IF" netns "$AIR"
  ip -n "$SHIP" addr add 10.77.0.1/24 dev "$SHIP_IF"
  ip -n "$AIR" addr add 10.77.0.2/24 dev "$AIR_IF"
  for ns in "$SHIP" "$AIR"; do ip -n "$ns" link set lo up; done
  ip -n "$SHIP" link set "$SHIP_IF" up
  ip -n "$AIR" link set "$AIR_IF" up
}

# netns_multicast on|off: whether multicast (discovery) is routed over the link.
netns_multicast() {
  if [ "$1" = on ]; then
    ip -n "$SHIP" route replace 224.0.0.0/4 dev "$SHIP_IF"
    ip -n "$AIR" route replace 224.0.0.0/4 dev "$AIR_IF"
  else
    ip -n "$SHIP" route del 224.0.0.0/4 2>/dev/null || true
    ip -n "$AIR" route del 224.0.0.0/4 2>/dev/null || true
  fi
}

# Kills whatever still runs in the namespaces and removes them (safe to call twice).
netns_teardown() {
  for ns in "${SHIP:-}" "${AIR:-}"; do
    [ -n "$ns" ] || continue
    ip netns pids "$ns" 2>/dev/null | xargs -r kill -9 2>/dev/null || true
    for _ in $(seq 1 50); do
      [ -z "$(ip netns pids "$ns" 2>/dev/null)" ] && break
      sleep 0.1
    done
    ip netns del "$ns" 2>/dev/null || true
    if [ -e "/run/netns/$ns" ]; then echo "could not remove network namespace $ns" >&2; fi
  done
}

# packets NS IF rx|tx: the interface's packet counter in that namespace.
packets() { ip netns exec "$1" cat "/sys/class/net/$2/statistics/$3_packets"; }

# expect STATUS PATTERN -- COMMAND...: runs the command; unless it exits with STATUS and its
# output matches PATTERN (grep), prints both and sets expect_failed=1 (the caller decides).
expect_failed=0
expect() {
  local want=$1 pattern=$2; shift 3
  local out status
  out=$("$@" 2>&1) && status=0 || status=$?
  if [ "$status" -ne "$want" ] || ! grep -q -- "$pattern" <<<"$out"; then
    echo "FAILED: $* -> status $status (want $want), output:"; echo "$out"; expect_failed=1
  fi
}

# udp_only_manifest PAPER OUT: deploy/local.yaml with transport udp (no shared memory). The
# freeze tests use it: with the shared-memory transport a peer of a SIGSTOPped process was seen
# to abort ("boost::interprocess ... owner died"), which is the transport's own problem; these
# tests are about what the launch and the monitor see of a frozen component.
udp_only_manifest() {
  sed 's/^transport: shm+udp.*/transport: udp/' "$(dirname "$1")/../deploy/local.yaml" > "$2"
  grep -q '^transport: udp' "$2" || fail "could not make $2 UDP only"
}
