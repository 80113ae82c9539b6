#!/usr/bin/env bash
# `cmake --install` into a prefix, then a copy of that prefix alone: with the source and build
# trees out of reach (a mount namespace lays an empty directory over each, as root), the
# installed shipland finds its data beside itself and runs `sim`, a lockstep launch (also one
# that replays the sample motion log) and `plot`.
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3 build=$4
source_dir=$(cd "$(dirname "$paper")/.." && pwd)
rm -rf "$work"; mkdir -p "$work"
tmp=$(mktemp -d /tmp/shipland-install.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" > "$work/install.log" 2>&1 \
  || { cat "$work/install.log"; fail "cmake --install failed"; }
for f in bin/shipland bin/vessel_motion bin/quadrotor_plant bin/disturbance_observer \
         bin/landing_controller share/shipland/qos/shipland_qos.xml \
         share/shipland/plot/plot_run.py share/shipland/configs/paper.yaml \
         share/shipland/configs/jonswap.yaml share/shipland/configs/vessel_jonswap_hs0.2_tp8.csv \
         share/shipland/configs/sea_state_3.yaml share/shipland/configs/sea_state_4.yaml \
         share/shipland/configs/sea_state_5.yaml share/shipland/configs/sea_state_6.yaml \
         share/shipland/configs/sea_state_4_wind.yaml share/shipland/configs/sea_state_6_wind.yaml \
         share/shipland/deploy/local.yaml share/shipland/deploy/ship-air.yaml \
         share/shipland/idl/ShiplandTypes.idl lib/systemd/system/shipland@.service \
         lib/sysctl.d/50-shipland.conf; do
  [ -e "$tmp/prefix/$f" ] || fail "cmake --install did not install $f"
done
# The unit names the prefix it was installed into.
grep -q "^ExecStart=$tmp/prefix/bin/shipland launch" "$tmp/prefix/lib/systemd/system/shipland@.service" \
  || fail "the installed unit does not start $tmp/prefix/bin/shipland"
# Moved: nothing may depend on where it was installed.
mv "$tmp/prefix" "$tmp/copy"
cat > "$tmp/run.sh" <<RUN
set -euo pipefail
cd "$tmp"
bin="$tmp/copy/bin" share="$tmp/copy/share/shipland"
"\$bin/shipland" --version > version.txt
grep -q "^resources: \$share (installed)" version.txt || { cat version.txt; echo "FAIL: not the installed resources"; exit 1; }
"\$bin/shipland" sim "\$share/configs/paper.yaml" --horizon 1 --out sim > sim.log 2>&1
sed -e "s/^  horizon_s: .*/  horizon_s: 0.3/" "\$share/configs/paper.yaml" > short.yaml
"\$bin/shipland" launch short.yaml --out launch --no-plot --no-progress > launch.log 2>&1
"\$bin/shipland" launch short.yaml --out replay --no-plot --no-progress \\
  --vessel-replay "\$share/configs/vessel_jonswap_hs0.2_tp8.csv" > replay.log 2>&1
"\$bin/shipland" plot launch > plot.log 2>&1
RUN
if [ "$(id -u)" -eq 0 ] && unshare -m true 2>/dev/null; then
  build=$(cd "$build" && pwd)
  # The build tree first: it may lie inside the source tree.
  hide="mount -t tmpfs none '$build' && mount -t tmpfs none '$source_dir' &&"
  unshare -m sh -c "$hide [ -z \"\$(ls -A '$source_dir')\" ] && [ ! -e '$build/bin/shipland' ]" \
    || fail "could not hide the trees"
  echo "source tree $source_dir and build tree $build hidden in a mount namespace"
  unshare -m sh -c "$hide bash '$tmp/run.sh'" || status=$?
else
  echo "not root: the trees stay visible; the installed copy must still use its own resources"
  bash "$tmp/run.sh" || status=$?
fi
for f in sim.log launch.log replay.log plot.log; do [ -f "$tmp/$f" ] && cp "$tmp/$f" "$work/"; done
[ "${status:-0}" -eq 0 ] || { tail -n 5 "$work"/*.log; fail "the installed copy failed ($status)"; }
for f in sim/trajectory.csv replay/trajectory.csv launch/recording.sqlite launch/summary.json \
         launch/fig2_altitude_attitude.png; do
  [ -s "$tmp/$f" ] || fail "the installed copy wrote no $f"
done
python3 -c "import json,sys; s=json.load(open(sys.argv[1])); assert s['finite'], s" "$tmp/launch/summary.json"
echo "installed copy: sim, launch and plot from its own files"
