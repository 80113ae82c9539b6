"""A trajectory.csv against the reference of configs/paper.yaml (tests/reference/): every row
of the reference whose step the trajectory has must agree in every column to the tolerance.

    /usr/bin/python3 match_reference.py REFERENCE.csv[.gz] TRAJECTORY.csv [TOLERANCE]

The reference holds every 50th step and the last one of `shipland sim configs/paper.yaml`,
as the code gave it before the roles held every decision (the commit that added this file):
whatever changes in the code, the paper's trajectory must not. jonswap_trajectory_10s_every50.csv
is the same for the first 10 s of the shipped replay scenario (configs/jonswap.yaml) in a
lockstep launch, as the code gave it before the observer's split (docs/modelling.md M12).
sea_state_4_trajectory_every100.csv.gz holds every 100th step and the last one of `shipland sim
configs/sea_state_4.yaml` (the deck window, its refits, the descent, the touchdown and the rest
on the deck), as the code gave it before the roles' structure was redone (issue 36).
"""
import csv
import gzip
import math
import sys


def rows_by_step(path):
    opener = gzip.open if path.endswith(".gz") else open
    with opener(path, "rt", newline="") as f:
        reader = csv.DictReader(f)
        return reader.fieldnames, {int(r["k"]): r for r in reader}


def main():
    ref_path, traj_path = sys.argv[1], sys.argv[2]
    tol = float(sys.argv[3]) if len(sys.argv) > 3 else 1e-9
    ref_cols, ref = rows_by_step(ref_path)
    cols, traj = rows_by_step(traj_path)
    missing_cols = [c for c in ref_cols if c not in cols]
    if missing_cols:
        sys.exit(f"{traj_path}: columns of the reference missing: {missing_cols}")
    common = sorted(set(ref) & set(traj))
    if len(common) < min(len(ref), 2):
        sys.exit(f"{traj_path}: only {len(common)} of the reference's {len(ref)} steps")
    worst = (0.0, None, None)
    for k in common:
        for c in ref_cols:
            a, b = float(ref[k][c]), float(traj[k][c])
            if math.isnan(a) and math.isnan(b):
                continue
            d = abs(a - b) if not (math.isnan(a) or math.isnan(b)) else math.inf
            if d > worst[0]:
                worst = (d, k, c)
    print(f"{len(common)} steps of the reference compared; largest difference {worst[0]:.3g}"
          + (f" (step {worst[1]}, {worst[2]})" if worst[1] is not None else ""))
    if worst[0] > tol:
        sys.exit(f"differs from the reference beyond {tol}")


main()
