#!/usr/bin/env bash
# `shipland sim` twice with the same seed gives bit-identical files (summary.json apart from
# the host's wall time); `shipland plot` then writes the four figures as PNG files.
set -euo pipefail
shipland=$1 config=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
"$shipland" sim "$config" --out "$work/a" --no-progress
"$shipland" sim "$config" --out "$work/b" --no-progress
cmp "$work/a/trajectory.csv" "$work/b/trajectory.csv"
strip() { grep -v -E '"(wall_time_s|real_time_factor)"' "$1"; }
diff <(strip "$work/a/summary.json") <(strip "$work/b/summary.json")
rows=$(($(wc -l < "$work/a/trajectory.csv") - 1))
[ "$rows" -eq 60001 ] || { echo "expected 60001 rows, got $rows"; exit 1; }
head -1 "$work/a/trajectory.csv" | grep -q '^t,z_e,phi_e,theta_e,psi_e,dz_e,p_e,q_e,r_e,U0_1,U0_2,U0_3,U0_4,U_1,U_2,U_3,U_4,Dhat_1,Dhat_2,Dhat_3,Dhat_4,D_1,D_2,D_3,D_4,z1,phi1,theta1,psi1,u1,v1,w1,p1,q1,r1,z2,psi2,u2,v2,w2,r2'
"$shipland" sim "$config" --out "$work/c" --no-progress --seed 2 --horizon 2
if cmp -s <(head -100 "$work/a/trajectory.csv") <(head -100 "$work/c/trajectory.csv"); then
  echo "a different seed gave the same trajectory"; exit 1
fi
"$shipland" plot "$work/a"
for f in fig2_altitude_attitude fig3_velocities fig4_inputs fig5_observer_error; do
  png="$work/a/$f.png"
  [ -s "$png" ] || { echo "missing $png"; exit 1; }
  head -c 8 "$png" | od -An -tx1 | grep -q '89 50 4e 47 0d 0a 1a 0a' || { echo "$png is not a PNG"; exit 1; }
done
echo "sim repeatable and plotted"
