#!/usr/bin/env bash
# The lockstep loop across a lossy ship-air link: two network namespaces joined by a veth pair
# (as tests/integration/two_hosts.sh), nftables dropping LOSS % of the packets each way on air's
# end, the paper's scenario over HORIZON s with deploy/ship-air.yaml. Prints the loop's steps/s
# and checks the trajectory against `shipland sim` (a lossy link must cost time, never
# exactness). A measurement, not a test: run as root from the repository root.
#   tools/lossy_link.sh [LOSS_PERCENT...]      (default 0 5 20; HORIZON=20 QOS=FILE)
set -euo pipefail
cd "$(dirname "$0")/.."
command -v nft > /dev/null || { echo "lossy_link: nft is missing: apt-get install nftables" >&2; exit 1; }
work=$(mktemp -d /tmp/shipland-lossy.XXXXXX)
source tests/integration/lib.sh
shipland=build/bin/shipland
trap 'netns_teardown; rm -rf "$work"' EXIT
netns_setup
netns_multicast on
scenario_variant configs/paper.yaml "$work/paper.yaml" "${HORIZON:-20}"
"$shipland" sim "$work/paper.yaml" --out "$work/sim" --no-progress 2> /dev/null
manifest=deploy/ship-air.yaml
for loss in "${@:-0 5 20}"; do
  for l in $loss; do
    ip netns exec "$AIR" nft flush ruleset
    if [ "$l" != 0 ]; then
      ip netns exec "$AIR" nft -f - <<NFT
table inet lossy {
  chain in { type filter hook input priority 0; iifname "$AIR_IF" meta l4proto udp numgen random mod 100 < $l drop; }
  chain out { type filter hook output priority 0; oifname "$AIR_IF" meta l4proto udp numgen random mod 100 < $l drop; }
}
NFT
    fi
    pids=()
    for h in air ship; do
      ns=$SHIP; [ "$h" = air ] && ns=$AIR
      ip netns exec "$ns" env ${QOS:+SHIPLAND_QOS_FILE=$(realpath "$QOS")} "$shipland" launch "$work/paper.yaml" \
        --deploy "$manifest" --host "$h" --out "$work/l$l/$h" --no-progress --no-plot --peer-timeout 60 \
        > "$work/l$l.$h.log" 2>&1 &
      pids+=($!)
      [ "$h" = air ] && sleep 2
    done
    for p in "${pids[@]}"; do wait "$p" || { tail -20 "$work/l$l".*.log; echo "loss $l %: a launch failed"; exit 1; }; done
    rate=$(grep -o "run took [0-9.]* s ([0-9]* steps/s)" "$work/l$l.air.log" | tail -1)
    same=exact
    "$shipland" compare "$work/sim/trajectory.csv" "$work/l$l/air/trajectory.csv" --tolerance 1e-9 > /dev/null || same=DIFFERS
    echo "loss $l % each way: $rate; trajectory against sim: $same"
  done
done
