#!/usr/bin/env bash
# DDS Security on one host (configs/paper.yaml, lockstep, 10 s):
# 1. `security init` makes two CAs and one identity per process; a secured run equals
#    `shipland sim` to 1e-9, while an intruder without credentials on the same domain discovers
#    no component (an unsecured monitor) and its ControlCommand writer matches no reader;
# 2. an identity without the permission to publish ControlCommand cannot create that writer;
# 3. refused at start, exit 2, one line naming the file and the reason: permissions signed by the
#    identity CA, permissions signed by a self-signed certificate, an expired certificate (with
#    its date), a missing key, a key readable by others, permissions and governance edited after
#    signing, a certificate that is not one, a peers file missing, with a name or no address;
# 4. `security check` reports expiry within N days (exit 1), `security renew` reissues from the
#    same CAs, and a run with the renewed credentials records every step, as one in each other
#    protection mode; clear-steps keeps an intruder out; a directory without a mode's
#    governance is refused with the remedy, which renew writes;
#    a launch with a certificate that expires before the run may end flies and says so.
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3
bin=$(dirname "$shipland")
rm -rf "$work"; mkdir -p "$work"
scenario_variant "$paper" "$work/paper.yaml" 10.0
sec=$work/sec
"$shipland" security init "$sec" --days 365 > "$work/init.log" 2>&1 || { cat "$work/init.log"; fail "security init failed"; }
host=$sec/hosts/local
for f in "$sec/ca/identity_ca.key" "$sec/ca/permissions_ca.key" "$host/landing_controller/key.pem"; do
  [ "$(stat -c %a "$f")" = 600 ] || fail "$f is not mode 0600"
done
! ls "$host" | grep -q '\.key$' || fail "a CA key is in the host's directory"
openssl x509 -in "$host/identity_ca.pem" -noout -text | grep -A1 "Basic Constraints: critical" | grep -q "CA:TRUE" || fail "the identity CA lacks critical CA:true"
openssl x509 -in "$host/identity_ca.pem" -noout -text | grep -A1 "Key Usage: critical" | grep -q "Certificate Sign, CRL Sign" || fail "the identity CA's key usage"
[ "$(openssl x509 -in "$host/identity_ca.pem" -noout -fingerprint)" != "$(openssl x509 -in "$host/permissions_ca.pem" -noout -fingerprint)" ] || fail "one CA for both"
openssl x509 -in "$host/recorder/cert.pem" -noout -subject | grep -q "CN *= *recorder" || fail "the recorder's subject"
openssl smime -verify -in "$host/monitor/permissions.p7s" -CAfile "$host/permissions_ca.pem" > "$work/monitor_perm.xml" 2>/dev/null || fail "the monitor's permissions do not verify with the permissions CA"
grep -q "<topic>shipland/component_status</topic>" "$work/monitor_perm.xml" || fail "the monitor may not read ComponentStatus"
[ "$(grep -c "<topic>" "$work/monitor_perm.xml")" -eq 1 ] || fail "the monitor may do more than read ComponentStatus"
openssl smime -verify -in "$host/landing_controller/permissions.p7s" -CAfile "$host/permissions_ca.pem" 2>/dev/null \
  | sed -n '/<publish>/,/<\/publish>/p' | grep -q "shipland/control_command" || fail "the controller may not publish ControlCommand"
for id in vessel_motion quadrotor_plant disturbance_observer recorder monitor launch; do
  openssl smime -verify -in "$host/$id/permissions.p7s" -CAfile "$host/permissions_ca.pem" 2>/dev/null \
    | sed -n '/<publish>/,/<\/publish>/p' | grep -q "shipland/control_command" && fail "$id may publish ControlCommand"
done

"$shipland" sim "$work/paper.yaml" --out "$work/sim" --no-progress 2> "$work/sim.log"

# The intruder's QoS: shipland's own, discovering as the secured processes do (unicast to every
# participant id on 127.0.0.1), so that its announcements reach them. That it discovers an
# unsecured run shows it would see one.
/usr/bin/python3 - "$(dirname "$paper")/qos/shipland_qos.xml" "$work/intruder.xml" <<'PY'
import sys
x = open(sys.argv[1]).read()
x = x.replace("<type>UDPv4</type>", "<type>UDPv4</type><maxInitialPeersRange>32</maxInitialPeersRange>")
x = x.replace("<builtin>", "<builtin><initialPeersList><locator><udpv4><address>127.0.0.1</address></udpv4></locator></initialPeersList>", 1)
open(sys.argv[2], "w").write(x)
PY
grep -q "initialPeersList" "$work/intruder.xml" || fail "could not write the intruder's profile"
claim_domain; domain=$DOMAIN
scenario_variant "$paper" "$work/clear.yaml" 3.0
"$shipland" launch "$work/clear.yaml" --domain $domain --out "$work/clear" --no-progress --no-plot > "$work/clear.log" 2>&1 &
clear_launch=$!
wait_loop_started "$work/clear/logs"
SHIPLAND_QOS_FILE=$work/intruder.xml "$shipland" monitor --domain $domain --once > "$work/clear_monitor.txt" 2>&1 || true
wait $clear_launch || { cat "$work/clear.log"; fail "the unsecured launch failed"; }
grep -Eq "^landing_controller +[^-]" "$work/clear_monitor.txt" || { cat "$work/clear_monitor.txt"; fail "the intruder's profile does not discover even an unsecured run"; }

# 1. The secured run, with an intruder beside it.
"$shipland" launch "$work/paper.yaml" --domain $domain --security "$sec" --out "$work/run" \
  --no-progress --no-plot > "$work/launch.log" 2>&1 &
launcher=$!
wait_loop_started "$work/run/logs"
# The intruder's monitor: no credentials, same domain, sees nobody.
status=0
SHIPLAND_QOS_FILE=$work/intruder.xml "$shipland" monitor --domain $domain --once > "$work/intruder_monitor.txt" 2>&1 || status=$?
cat "$work/intruder_monitor.txt"
[ "$status" -eq 1 ] || fail "the unsecured monitor exited $status, not 1"
for c in vessel_motion quadrotor_plant disturbance_observer landing_controller; do
  grep -Eq "^$c +- +- +MISSING +never" "$work/intruder_monitor.txt" || fail "the intruder's monitor discovered $c"
done
! grep -q "^recorder " "$work/intruder_monitor.txt" || fail "the intruder's monitor discovered the recorder"
# The intruder's ControlCommand writer: full thrust, never matched (intruder_inject NAME).
intruder_inject() {
  local status=0
  SHIPLAND_QOS_FILE=$work/intruder.xml "$shipland" inject --config "$work/paper.yaml" --domain $domain \
    --topic ControlCommand --seq 3000 --count 50 --readers 1 --wait 4 > "$work/$1_inject.log" 2>&1 || status=$?
  cat "$work/$1_inject.log"
  [ "$status" -eq 1 ] || fail "the intruder's inject ($1) exited $status"
  grep -q "no reader of shipland/control_command within 4 s" "$work/$1_inject.log" || fail "the intruder's writer matched a reader ($1)"
}
intruder_inject intruder
# 2. A valid identity that may not publish ControlCommand (the vessel's): its writer is refused.
status=0
"$shipland" inject --config "$work/paper.yaml" --domain $domain --topic ControlCommand --seq 3000 \
  --security "$sec" --identity vessel_motion --wait 4 > "$work/vessel_inject.log" 2>&1 || status=$?
cat "$work/vessel_inject.log"
[ "$status" -eq 1 ] || fail "inject with the vessel's identity exited $status"
grep -q "cannot create a writer for shipland/control_command.*permissions do not allow publishing it" \
  "$work/vessel_inject.log" || fail "the vessel's identity created a ControlCommand writer"
status=0
wait $launcher || status=$?
cat "$work/launch.log"
[ "$status" -eq 0 ] || fail "the secured launch exited $status"
grep -q "DDS Security (encrypt): every process joins with its identity from $host" "$work/launch.log" || fail "the launch did not say it is secured"
"$shipland" compare "$work/run/trajectory.csv" "$work/sim/trajectory.csv" --tolerance 1e-9 || fail "the secured run differs from shipland sim"
grep -q "recording: every seq of every per-step topic, 0-10000" "$work/launch.log" || fail "not every step recorded"
[ "$(sqlite3 "$work/run/recording.sqlite" "SELECT COUNT(*) FROM refused")" -eq 0 ] || fail "the recorder saw a second writer"

# 3. Refusals at start: exit 2 and one line that names the file and the reason.
bad() {  # bad NAME: a copy of the host's directory to spoil
  rm -rf "$work/$1"; cp -a "$host" "$work/$1"; echo "$work/$1"
}
expect_failed=0
# Permissions signed by the identity CA.
d=$(bad by_identity_ca)
openssl smime -verify -in "$d/landing_controller/permissions.p7s" -noverify 2>/dev/null | tail -n +2 > "$work/perm.xml"
openssl smime -sign -text -in "$work/perm.xml" -signer "$sec/ca/identity_ca.pem" -inkey "$sec/ca/identity_ca.key" \
  -out "$d/landing_controller/permissions.p7s" || fail "openssl could not sign"
expect 2 "$d/landing_controller/permissions.p7s: refused: .*permissions CA" -- \
  "$bin/landing_controller" --config "$work/paper.yaml" --domain $domain --security "$d"
expect 2 "$d/landing_controller/permissions.p7s: refused" -- \
  "$shipland" launch "$work/paper.yaml" --domain $domain --security "$d" --out "$work/refused1" --no-progress --no-plot
# Permissions signed by a self-signed certificate of their own.
d=$(bad self_signed)
openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:P-256 -nodes -subj "/O=shipland/CN=landing_controller" \
  -keyout "$work/self.key" -out "$work/self.pem" -days 30 2>/dev/null
openssl smime -sign -text -in "$work/perm.xml" -signer "$work/self.pem" -inkey "$work/self.key" \
  -out "$d/landing_controller/permissions.p7s"
expect 2 "$d/landing_controller/permissions.p7s: refused" -- \
  "$bin/landing_controller" --config "$work/paper.yaml" --domain $domain --security "$d"
# An expired certificate, issued by the right CA (2020-01-01 to 2020-02-01).
d=$(bad expired)
mkdir -p "$work/ca_db"; : > "$work/ca_db/index.txt"; echo 1000 > "$work/ca_db/serial"
cat > "$work/ca_db/ca.cnf" <<EOF
[ ca ]
default_ca = old
[ old ]
database = $work/ca_db/index.txt
serial = $work/ca_db/serial
new_certs_dir = $work/ca_db
default_md = sha256
policy = any
[ any ]
organizationName = optional
commonName = supplied
EOF
openssl req -new -key "$d/quadrotor_plant/key.pem" -subj "/O=shipland/CN=quadrotor_plant" -out "$work/plant.csr"
openssl ca -batch -config "$work/ca_db/ca.cnf" -cert "$sec/ca/identity_ca.pem" -keyfile "$sec/ca/identity_ca.key" \
  -in "$work/plant.csr" -out "$d/quadrotor_plant/cert.pem" -startdate 20200101000000Z -enddate 20200201000000Z \
  -notext > "$work/ca.log" 2>&1 || { cat "$work/ca.log"; fail "openssl ca failed"; }
expect 2 "$d/quadrotor_plant/cert.pem: expired on 2020-02-01 00:00:00 UTC" -- \
  "$bin/quadrotor_plant" --config "$work/paper.yaml" --domain $domain --security "$d"
expect 2 "$d/quadrotor_plant/cert.pem: expired on 2020-02-01" -- \
  "$shipland" launch "$work/paper.yaml" --domain $domain --security "$d" --out "$work/refused2" --no-progress --no-plot
# A missing key, a key others can read, a certificate of another CA.
d=$(bad missing); rm "$d/recorder/key.pem"
expect 2 "$d/recorder/key.pem: missing" -- \
  "$shipland" record --config "$work/paper.yaml" --domain $domain --security "$d" --out "$work/r.sqlite"
d=$(bad open_key); chmod 644 "$d/monitor/key.pem"
expect 2 "$d/monitor/key.pem: readable by other users (mode 0644)" -- \
  "$shipland" monitor --domain $domain --once --security "$d"
d=$(bad other_ca); cp "$work/self.pem" "$d/disturbance_observer/cert.pem"
expect 2 "$d/disturbance_observer/cert.pem: not issued by the identity CA" -- \
  "$bin/disturbance_observer" --config "$work/paper.yaml" --domain $domain --security "$d"
# Documents edited after signing (a grant widened, a topic's protection taken off), a
# certificate that is not one, a peers file that names something else than addresses or none.
d=$(bad edited_permissions); sed -i 's/<subscribe>/<publish>/' "$d/monitor/permissions.p7s"
expect 2 "$d/monitor/permissions.p7s: refused: its signature does not verify" -- \
  "$shipland" monitor --domain $domain --once --security "$d"
d=$(bad edited_governance); sed -i 's/ENCRYPT/NONE/' "$d/governance_encrypt.p7s"
expect 2 "$d/governance_encrypt.p7s: refused: its signature does not verify" -- \
  "$shipland" monitor --domain $domain --once --security "$d"
d=$(bad garbage_cert); echo "not a certificate" > "$d/recorder/cert.pem"
expect 2 "$d/recorder/cert.pem: not a PEM certificate" -- \
  "$shipland" record --config "$work/paper.yaml" --domain $domain --security "$d" --out "$work/r.sqlite"
d=$(bad peers_name); printf '127.0.0.1\nship.local\n' >> "$d/peers"
expect 2 "$d/peers:[0-9]*: 'ship.local' is not an IPv4 address" -- \
  "$shipland" monitor --domain $domain --once --security "$d"
d=$(bad peers_missing); rm "$d/peers"
expect 2 "$d/peers: missing" -- "$shipland" monitor --domain $domain --once --security "$d"
d=$(bad peers_none); sed -i '/^[0-9]/d' "$d/peers"
expect 2 "$d/peers: names no address" -- \
  "$bin/vessel_motion" --config "$work/paper.yaml" --domain $domain --security "$d"
[ "$expect_failed" -eq 0 ] || fail "a spoiled credential was not refused as it should be"
! ls "$work"/refused1/recording.sqlite "$work"/refused2/recording.sqlite 2>/dev/null || fail "a refused launch started a recorder"

# 4. Expiry checks and renewal.
status=0
"$shipland" security check "$sec" --within 400 > "$work/check400.txt" 2>&1 || status=$?
[ "$status" -eq 1 ] || { cat "$work/check400.txt"; fail "check --within 400 exited $status for 365-day certificates"; }
grep -q "subject CN=landing_controller,O=shipland" "$work/check400.txt" || fail "check does not name the subjects"
grep -q "issuer  CN=shipland identity CA,O=shipland" "$work/check400.txt" || fail "check does not name the issuer"
"$shipland" security check "$sec" --within 30 > "$work/check30.txt" 2>&1 || { cat "$work/check30.txt"; fail "check --within 30 failed"; }
before=$(openssl x509 -in "$host/landing_controller/cert.pem" -noout -serial)
ca_before=$(openssl x509 -in "$host/identity_ca.pem" -noout -fingerprint)
"$shipland" security renew "$sec" --days 500 > "$work/renew.log" 2>&1 || { cat "$work/renew.log"; fail "renew failed"; }
[ "$(openssl x509 -in "$host/landing_controller/cert.pem" -noout -serial)" != "$before" ] || fail "renew kept the old certificate"
[ "$(openssl x509 -in "$host/identity_ca.pem" -noout -fingerprint)" = "$ca_before" ] || fail "renew changed the CA"
"$shipland" security check "$sec" --within 400 > "$work/check_renewed.txt" 2>&1 || { cat "$work/check_renewed.txt"; fail "renewed certificates still expire within 400 days"; }
# A secure discovery of six participants is many handshakes: with two busy loops beside the
# suite one of the message-encrypt runs had not discovered every reader within 10 s; the time
# allowed for it is a setting, not what the test is about.
scenario_variant "$paper" "$work/short.yaml" 2.0 30.0
"$shipland" launch "$work/short.yaml" --domain $domain --security "$sec" --out "$work/renewed" --no-progress --no-plot > "$work/renewed.log" 2>&1 \
  || { cat "$work/renewed.log"; fail "the run with renewed credentials failed"; }
grep -q "recording: every seq of every per-step topic, 0-2000" "$work/renewed.log" || fail "the renewed run did not record every step"
# A certificate that is valid now but expires before the run may end (in 100 s; the launch
# allows the peer timeout, 60 s, twice the horizon and a minute): the run flies, and says so.
d=$(bad expiring); : > "$work/ca_db/index.txt"
openssl req -new -key "$d/quadrotor_plant/key.pem" -subj "/O=shipland/CN=quadrotor_plant" -out "$work/plant2.csr"
openssl ca -batch -config "$work/ca_db/ca.cnf" -cert "$sec/ca/identity_ca.pem" -keyfile "$sec/ca/identity_ca.key" \
  -in "$work/plant2.csr" -out "$d/quadrotor_plant/cert.pem" -startdate "$(date -u -d '-1 hour' +%Y%m%d%H%M%SZ)" \
  -enddate "$(date -u -d '+100 seconds' +%Y%m%d%H%M%SZ)" -notext > "$work/ca.log" 2>&1 || { cat "$work/ca.log"; fail "openssl ca failed"; }
"$shipland" launch "$work/short.yaml" --domain $domain --security "$d" --out "$work/expiring_run" --no-progress --no-plot \
  > "$work/expiring.log" 2>&1 || { cat "$work/expiring.log"; fail "the run with a certificate valid for 100 s more failed"; }
grep -q "$d/quadrotor_plant/cert.pem on .*: the credentials of quadrotor_plant expire before this run may end" "$work/expiring.log" \
  || { cat "$work/expiring.log"; fail "the launch did not say that a certificate expires during the run"; }
grep -q "expire before this run may end" "$work/renewed.log" && fail "a warning of expiry for credentials valid 500 days"
# Sign mode (the governance that authenticates without encrypting) runs the loop as well.
"$shipland" launch "$work/short.yaml" --domain $domain --security "$sec" --security-mode sign --out "$work/signed" \
  --no-progress --no-plot > "$work/signed.log" 2>&1 || { cat "$work/signed.log"; fail "the sign-mode run failed"; }
grep -q "DDS Security (sign)" "$work/signed.log" || fail "the run was not in sign mode"
"$shipland" compare "$work/signed/trajectory.csv" "$work/renewed/trajectory.csv" --tolerance 1e-9 || fail "sign mode changed the trajectory"
# The cheaper modes (docs/security.md, "Protection modes") run the loop to the same trajectory
# and record every step.
for m in message-encrypt message-sign clear-steps; do
  "$shipland" launch "$work/short.yaml" --domain $domain --security "$sec" --security-mode $m --out "$work/$m" \
    --no-progress --no-plot > "$work/$m.log" 2>&1 || { cat "$work/$m.log"; fail "the $m run failed"; }
  grep -q "DDS Security ($m)" "$work/$m.log" || fail "the run was not in $m mode"
  grep -q "recording: every seq of every per-step topic, 0-2000" "$work/$m.log" || fail "the $m run did not record every step"
  "$shipland" compare "$work/$m/trajectory.csv" "$work/renewed/trajectory.csv" --tolerance 1e-9 || fail "$m changed the trajectory"
done
# clear-steps leaves the per-step samples unprotected on the wire, not the access control: an
# intruder without credentials still matches no reader with its ControlCommand writer.
"$shipland" launch "$work/paper.yaml" --domain $domain --security "$sec" --security-mode clear-steps \
  --out "$work/clear_steps_long" --no-progress --no-plot > "$work/clear_steps_long.log" 2>&1 &
launcher=$!
wait_loop_started "$work/clear_steps_long/logs"
intruder_inject clear_steps
wait $launcher || { cat "$work/clear_steps_long.log"; fail "the long clear-steps run failed"; }
"$shipland" compare "$work/clear_steps_long/trajectory.csv" "$work/sim/trajectory.csv" --tolerance 1e-9 || fail "the clear-steps run differs from shipland sim"
# A directory made before a mode existed (its governance document absent) is refused with the
# remedy; `security renew` writes every mode's document again.
rm "$host/governance_clear-steps.p7s"
expect_failed=0
expect 2 "governance_clear-steps.p7s: missing: the directory was made before the clear-steps mode existed" -- \
  "$shipland" monitor --domain $domain --once --security "$sec" --security-mode clear-steps
[ "$expect_failed" -eq 0 ] || fail "a directory without the mode's governance was not refused so"
"$shipland" security renew "$sec" --days 500 > "$work/renew2.log" 2>&1 || { cat "$work/renew2.log"; fail "the second renew failed"; }
openssl smime -verify -in "$host/governance_clear-steps.p7s" -CAfile "$host/permissions_ca.pem" > "$work/clear_steps_gov.xml" 2>/dev/null \
  || fail "renew did not write the clear-steps governance"
grep -q "<topic_expression>shipland/control_command</topic_expression>" "$work/clear_steps_gov.xml" || fail "clear-steps has no rule for ControlCommand"
# A standby joins with an identity of its own (NAME#standby, the component's grants and the
# role state of a rejoin): a secured lockstep run with a standby controller that restarts, the
# active one killed at 1 s, rejoins and equals shipland sim; without the standby's identity the
# standby is refused at start naming its file.
openssl x509 -in "$host/landing_controller#standby/cert.pem" -noout -subject | grep -q "CN *= *landing_controller#standby" ||
  fail "the standby controller has no identity of its own"
openssl smime -verify -in "$host/landing_controller#standby/permissions.p7s" -CAfile "$host/permissions_ca.pem" 2>/dev/null \
  | grep -q "shipland/role_state" || fail "the standby may not hand over its state"
printf 'faults:\n  - {kind: kill, target: landing_controller, at_s: 1.0}\n' > "$work/kill1.yaml"
# 5 s: the restarted process's handshakes took longer than the 1 s left of a 2 s run in a loaded
# fresh-clone CI run, and it found the run ended.
scenario_variant "$paper" "$work/five.yaml" 5.0
"$shipland" sim "$work/five.yaml" --out "$work/five_sim" --no-progress 2> /dev/null
"$shipland" launch "$work/five.yaml" --domain $domain --security "$sec" --mode lockstep --standby landing_controller \
  --restart landing_controller --faults "$work/kill1.yaml" --out "$work/standby" --no-progress --no-plot > "$work/standby.log" 2>&1 ||
  { cat "$work/standby.log"; fail "the secured run with a standby that restarts failed"; }
grep -q "landing_controller (pid [0-9]*) rejoined as the standby" "$work/standby.log" || { cat "$work/standby.log"; fail "no rejoin under DDS Security"; }
"$shipland" compare "$work/standby/trajectory.csv" "$work/five_sim/trajectory.csv" --tolerance 1e-9 || fail "the secured failover and rejoin differ from shipland sim"
d=$work/no_standby_identity; rm -rf "$d"; cp -r "$sec" "$d"; rm -rf "$d/hosts/local/landing_controller#standby"
status=0
"$shipland" launch "$work/short.yaml" --domain $domain --security "$d" --standby landing_controller \
  --out "$work/no_standby" --no-progress --no-plot > "$work/no_standby.log" 2>&1 || status=$?
[ "$status" -ne 0 ] || fail "a standby without its identity was let in"
grep -q "landing_controller#standby/cert.pem" "$work/no_standby.log" || { cat "$work/no_standby.log"; fail "the refusal does not name the standby's certificate"; }
assert_no_leftovers "$work/"
echo "secured runs match shipland sim, intruders and spoiled credentials are refused"
