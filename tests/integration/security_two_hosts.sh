#!/usr/bin/env bash
# DDS Security across the ship-air link (two network namespaces, deploy/ship-air.yaml with
# `security:`, multicast discovery, lockstep, configs/paper.yaml for 10 s):
# 1. credentials from `shipland security init --deploy`: ship receives vessel_motion's, air the
#    plant's, the observer's, the controller's and the recorder's, and neither a CA key;
# 2. the secured run across the link equals `shipland sim` to 1e-9;
# 3. a capture of the link (tshark on air's end) holds no sample payload in clear, and no topic
#    name outside the permissions documents the authentication handshake carries (those are
#    sent in clear by design of DDS Security: README "Security"). The same capture of an
#    unsecured run finds both, which shows the search can see them; message-encrypt hides both
#    as well, clear-steps shows the per-step payload (as it says) but no topic name.
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3 manifest=$4
rm -rf "$work"; mkdir -p "$work"
command -v tshark > /dev/null || fail "tshark is not installed (tools/setup.sh installs it)"
trap netns_teardown EXIT
netns_setup
netns_multicast on
scenario_variant "$paper" "$work/paper.yaml" 10.0
steps=10001
"$shipland" sim "$work/paper.yaml" --out "$work/sim" --no-progress 2> "$work/sim.log"

sec=$work/sec
"$shipland" security init "$sec" --deploy "$manifest" > "$work/init.log" 2>&1 || { cat "$work/init.log"; fail "security init --deploy failed"; }
cat "$work/init.log"
[ -f "$sec/hosts/ship/vessel_motion/key.pem" ] && [ ! -e "$sec/hosts/ship/landing_controller" ] || fail "ship's directory"
for c in quadrotor_plant disturbance_observer landing_controller recorder; do
  [ -f "$sec/hosts/air/$c/cert.pem" ] || fail "air lacks $c"
done
[ ! -e "$sec/hosts/air/vessel_motion" ] || fail "air holds the vessel's key"
! find "$sec/hosts" -name '*.key' | grep -q . || fail "a CA key is in a host's directory"
grep -q "domain: 42" "$sec/ca/policy.yaml" || fail "the permissions are not for the manifest's domain"
# Each host gets its own copy, as an operator would scp it.
for h in ship air; do cp -a "$sec/hosts/$h" "$work/$h-security"; done
sed -e '/^transport: udp/a security: SECURITY_DIR' "$manifest" > "$work/secured.yaml"
for m in message-encrypt clear-steps; do
  sed -e "/^transport: udp/a security: {dir: SECURITY_DIR, mode: $m}" "$manifest" > "$work/$m.yaml"
done

# run NAME MANIFEST [security]: ship then air, with a capture of air's end of the link.
run() {
  local name=$1 m=$2 pids=()
  ip netns exec "$AIR" tshark -i "$AIR_IF" -F pcap -w "$work/$name.pcap" -q > "$work/$name.tshark.log" 2>&1 &
  local cap=$!
  for _ in $(seq 1 50); do grep -q "Capturing on" "$work/$name.tshark.log" && break; sleep 0.1; done
  for h in ship air; do
    local ns=$SHIP; [ "$h" = air ] && ns=$AIR
    local mh=$m
    if [ "${3:-}" = security ]; then
      sed "s|SECURITY_DIR|$work/$h-security|" "$m" > "$work/$name-$h.yaml"; mh=$work/$name-$h.yaml
    fi
    ip netns exec "$ns" "$shipland" launch "$work/paper.yaml" --deploy "$mh" --host "$h" \
      --out "$work/$name/$h" --no-progress --no-plot --peer-timeout 30 > "$work/$name.$h.log" 2>&1 &
    pids+=($!)
    [ "$h" = ship ] && sleep 2
  done
  for i in 0 1; do
    wait "${pids[$i]}" || { tail -n 30 "$work/$name".*.log; fail "$name: a host's launch failed"; }
  done
  kill -INT $cap; wait $cap || true
  "$shipland" compare "$work/sim/trajectory.csv" "$work/$name/air/trajectory.csv" --tolerance 1e-9 \
    || fail "$name: the two-host run differs from shipland sim"
}

run secured "$work/secured.yaml" security
grep -q "DDS Security (encrypt): every process joins with its identity from $work/ship-security" "$work/secured.ship.log" || fail "ship was not secured"
grep -q "DDS Security (encrypt): every process joins with its identity from $work/air-security" "$work/secured.air.log" || fail "air was not secured"
run clear "$manifest"
# The cheaper modes over the link (docs/security.md, "Protection modes"): message-encrypt hides
# as much as encrypt; clear-steps shows the per-step samples, as it says, and nothing else.
for m in message-encrypt clear-steps; do
  run $m "$work/$m.yaml" security
  grep -q "DDS Security ($m): every process joins" "$work/$m.air.log" || fail "air was not in $m mode"
done

# What crossed the link: topic names (and where), and the bytes of recorded VesselState heave
# and ControlCommand thrust values, which every step carries from ship to air and back.
/usr/bin/python3 - "$work" <<'PY'
import sqlite3, struct, sys
work = sys.argv[1]
names = [b"shipland/vessel_state", b"shipland/control_command", b"shipland/quadrotor_state",
         b"shipland/component_status", b"shipland/truth/vessel", b"shipland/landing_status"]
def frames(path):
    data = open(path, "rb").read()
    assert data[:4] in (b"\xd4\xc3\xb2\xa1", b"\xa1\xb2\xc3\xd4"), path + ": not a pcap file"
    off, out = 24, []
    while off + 16 <= len(data):
        n = struct.unpack_from("<I", data, off + 8)[0]
        out.append(data[off + 16: off + 16 + n]); off += 16 + n
    return out
def payload_values(run):
    c = sqlite3.connect(f"{work}/{run}/air/recording.sqlite")
    v = [r[0] for r in c.execute("SELECT z2_m FROM vessel_state WHERE seq % 97 = 5")]
    v += [r[0] for r in c.execute("SELECT U_0 FROM control_command WHERE seq % 97 = 5")]
    return [struct.pack("<d", x) for x in v if x != 0.0]
def scan(run):
    fs = frames(f"{work}/{run}.pcap")
    blob = b"".join(fs)
    outside = {}  # topic name -> frames where it is not inside <topic>...</topic>
    for f in fs:
        for n in names:
            i = f.find(n)
            while i >= 0:
                if not f[max(0, i - 7):i] == b"<topic>":
                    outside[n] = outside.get(n, 0) + 1
                i = f.find(n, i + 1)
    values = payload_values(run)
    seen = sum(1 for v in values if v in blob)
    print(f"{run}: {len(fs)} frames; topic names outside permissions documents: "
          f"{ {k.decode(): v for k, v in outside.items()} }; heave and thrust values in clear: {seen} of {len(values)}")
    return outside, seen, len(values)
out_s, seen_s, n_s = scan("secured")
out_c, seen_c, n_c = scan("clear")
assert n_s > 50 and n_c > 50, "too few recorded values to look for"
assert seen_c > n_c // 2, "the unsecured capture does not show the payload: the search is blind"
assert out_c, "the unsecured capture does not show topic names: the search is blind"
assert seen_s == 0, f"{seen_s} VesselState or ControlCommand values crossed the secured link in clear"
assert not out_s, f"topic names crossed the secured link outside the handshake: {out_s}"
out_m, seen_m, n_m = scan("message-encrypt")
assert n_m > 50 and seen_m == 0, f"{seen_m} values crossed the message-encrypt link in clear"
assert not out_m, f"topic names crossed the message-encrypt link outside the handshake: {out_m}"
out_o, seen_o, n_o = scan("clear-steps")
assert seen_o > n_o // 2, f"clear-steps hid the per-step payload ({seen_o} of {n_o} seen): not what it says"
assert not out_o, f"topic names crossed the clear-steps link outside the handshake: {out_o}"
PY
[ $? -eq 0 ] || fail "the secured link showed what it should hide"
rm -f "$work"/*.pcap  # 60 MB
echo "a secured run across the link matches shipland sim and shows nothing in clear"
