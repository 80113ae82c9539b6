#!/usr/bin/env bash
# The Debian package: built by CPack, lintian finds no error in it, dpkg installs it on this
# machine, /usr/bin/shipland names its installed resources and flies a short lockstep launch,
# the systemd unit and the sysctl file are where systemd looks, every executable has a manual
# page (lintian's no-manual-page is an error here), and a purge removes it all.
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3 build=$4
rm -rf "$work"; mkdir -p "$work"
if [ "$(id -u)" -ne 0 ]; then
  echo "SKIPPED: installing a package with dpkg needs root"
  exit 77
fi
if dpkg-query -W -f='${Status}' shipland 2>/dev/null | grep -q "install ok installed"; then
  echo "SKIPPED: a shipland package is installed on this machine already; this test would replace it"
  exit 77
fi
cmake --build "$build" --target package > "$work/package.log" 2>&1 \
  || { tail -n 20 "$work/package.log"; fail "cmake --build --target package failed"; }
deb=$(ls "$build"/shipland_*_*.deb)
echo "built $deb"
lintian --fail-on error "$deb" > "$work/lintian.log" 2>&1 || { cat "$work/lintian.log"; fail "lintian reports errors"; }
grep -E "^E: " "$work/lintian.log" && fail "lintian reports errors"
grep "no-manual-page" "$work/lintian.log" && fail "an executable has no manual page"
depends=$(dpkg-deb -f "$deb" Depends)
for d in libfastrtps2.9 libyaml-cpp0.7 libspdlog libsqlite3-0 libprometheus-cpp python3-matplotlib; do
  grep -q "$d" <<< "$depends" || fail "the package does not depend on $d: $depends"
done
trap 'dpkg --purge shipland > /dev/null 2>&1 || true' EXIT
dpkg -i "$deb" > "$work/dpkg.log" 2>&1 || { cat "$work/dpkg.log"; fail "dpkg -i failed"; }
/usr/bin/shipland --version > "$work/version.txt"
cat "$work/version.txt"
grep -q "^resources: /usr/share/shipland (installed)" "$work/version.txt" || fail "not the package's resources"
grep -q "^fast dds: 2.9" "$work/version.txt" || fail "no Fast DDS version"
[ -f /usr/lib/systemd/system/shipland@.service ] || [ -f /lib/systemd/system/shipland@.service ] \
  || fail "no systemd unit where systemd looks"
grep -q "^ExecStart=/usr/bin/shipland launch" /usr/lib/systemd/system/shipland@.service \
  || fail "the unit does not start /usr/bin/shipland"
[ -f /usr/lib/sysctl.d/50-shipland.conf ] || fail "no sysctl file"
for e in shipland vessel_motion quadrotor_plant disturbance_observer landing_controller shipland_pingpong; do
  zcat "/usr/share/man/man1/$e.1.gz" | grep -q "^\.SH OPTIONS" || fail "no manual page of $e with its options"
done
zcat /usr/share/man/man1/shipland.1.gz | grep -q "^launch$" || fail "the manual page of shipland does not list its subcommands"
[ "$(cat /proc/sys/net/core/rmem_max)" -ge 4194304 ] || fail "net.core.rmem_max not raised"
sed -e "s/^  horizon_s: .*/  horizon_s: 0.3/" /usr/share/shipland/configs/paper.yaml > "$work/short.yaml"
(cd "$work" && /usr/bin/shipland launch short.yaml --out run --no-plot --no-progress > launch.log 2>&1) \
  || { cat "$work/launch.log"; fail "a lockstep launch from /usr/bin failed"; }
grep -q "recording: every seq of every per-step topic, 0-300" "$work/launch.log" \
  || { cat "$work/launch.log"; fail "the launch from /usr/bin did not record every step"; }
dpkg --purge shipland > "$work/purge.log" 2>&1 || { cat "$work/purge.log"; fail "dpkg --purge failed"; }
trap - EXIT
for f in /usr/bin/shipland /usr/bin/vessel_motion /usr/share/shipland /usr/lib/systemd/system/shipland@.service; do
  [ ! -e "$f" ] || fail "$f is left after the purge"
done
echo "package: lintian clean, installed, flown from /usr/bin, purged"
