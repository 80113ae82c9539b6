#!/usr/bin/env bash
# Swapping the simulated vessel for a recorded stream (lockstep, configs/paper.yaml, 5 s):
# 1. replaying a run's own recording gives the identical trajectory (every column, 1e-9);
# 2. a CSV log written from that recording at its 1 kHz reproduces the run: the samples fall on
#    the plant's steps, so interpolation adds no error and the quadrotor's columns match to
#    1e-9 (the D columns differ by the vessel's disturbance terms, which a CSV does not carry);
# 3. the same log decimated to 10 Hz still lands. Between samples 100 ms apart, cubic Hermite
#    heave errs by at most h^4/384 max|z''''| (below 1e-9 m for this slow heave), but the
#    accelerations and the surge/sway are linear in between. Measured: e1 differs from the
#    1 kHz run by at most 6e-7; the test allows 1e-5, and |z_e| must end under 5 cm;
# 4. the shipped replay scenario equals its reference trajectory (tests/reference/) to 1e-9.
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
scenario_variant "$paper" "$work/paper5.yaml" 5.0
"$shipland" launch "$work/paper5.yaml" --out "$work/a" --no-progress --no-plot
"$shipland" launch "$work/paper5.yaml" --out "$work/b" --no-progress --no-plot --vessel-replay "$work/a/recording.sqlite"
"$shipland" compare "$work/b/trajectory.csv" "$work/a/trajectory.csv" --tolerance 1e-9

/usr/bin/python3 - "$work/a/recording.sqlite" "$work/log1k.csv" "$work/log10.csv" <<'PY'
import sqlite3, sys
rows = sqlite3.connect(sys.argv[1]).execute(
    "SELECT sim_time_s, z2_m, w2_mps, psi2_rad, r2_radps, u2_mps, v2_mps, heave_acc_mps2, yaw_acc_radps2 "
    "FROM vessel_state ORDER BY seq").fetchall()
head = "t_s,heave_m,heave_rate_mps,heading_rad,yaw_rate_radps,surge_mps,sway_mps,heave_acc_mps2,yaw_acc_radps2\n"
for path, every in ((sys.argv[2], 1), (sys.argv[3], 100)):
    with open(path, "w") as f:
        f.write(head)
        for r in rows[::every]:
            f.write(",".join(repr(x) for x in r) + "\n")
PY
"$shipland" launch "$work/paper5.yaml" --out "$work/c" --no-progress --no-plot --vessel-replay "$work/log1k.csv"
quad_cols="t,z_e,phi_e,theta_e,psi_e,dz_e,p_e,q_e,r_e,U0_1,U0_2,U0_3,U0_4,U_1,U_2,U_3,U_4,Dhat_1,Dhat_2,Dhat_3,Dhat_4,z1,phi1,theta1,psi1,u1,v1,w1,p1,q1,r1,z2,psi2,u2,v2,w2,r2"
"$shipland" compare "$work/c/trajectory.csv" "$work/a/trajectory.csv" --tolerance 1e-9 --columns ${quad_cols//,/ }
"$shipland" launch "$work/paper5.yaml" --out "$work/d" --no-progress --no-plot --vessel-replay "$work/log10.csv"
"$shipland" compare "$work/d/trajectory.csv" "$work/c/trajectory.csv" --tolerance 1e-5 --columns z_e phi_e theta_e psi_e
/usr/bin/python3 -c "
import json, sys; s = json.load(open('$work/d/summary.json'))
z = s['e1']['z_e']['final']; print('10 Hz log: final z_e', z); sys.exit(0 if abs(z) < 0.05 else 1)" || fail "the 10 Hz log did not land"
# 4. The shipped replay scenario (configs/jonswap.yaml, its first 10 s) in lockstep and in
# `shipland sim` gives the trajectory the code gave before the observer's split
# (tests/reference/), to 1e-9.
scenario_variant "$(dirname "$paper")/jonswap.yaml" "$work/jonswap10.yaml" 10.0
sed -i "s#file: vessel_jonswap#file: $(cd "$(dirname "$paper")" && pwd)/vessel_jonswap#" "$work/jonswap10.yaml"
"$shipland" launch "$work/jonswap10.yaml" --out "$work/j" --no-progress --no-plot
reference=$(dirname "$0")/../reference
/usr/bin/python3 "$reference/match_reference.py" "$reference/jonswap_trajectory_10s_every50.csv" "$work/j/trajectory.csv" 1e-9
# ... and `shipland sim` replays it through the same player: the same trajectory.
"$shipland" sim "$work/jonswap10.yaml" --out "$work/jsim" --no-progress
/usr/bin/python3 "$reference/match_reference.py" "$reference/jonswap_trajectory_10s_every50.csv" "$work/jsim/trajectory.csv" 1e-9
"$shipland" compare "$work/jsim/trajectory.csv" "$work/j/trajectory.csv" --tolerance 1e-9
assert_no_leftovers "$work/"
echo "replay reproduces the run"
