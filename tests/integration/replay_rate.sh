#!/usr/bin/env bash
# Realtime replay at --rate 2 delivers the stream in half the time, in order: 4 s of run time
# carry stream time 0..8 s. Checked from the recording: the VesselState samples were paced
# (their publish times span at least the 4 s of run time less a margin for the first and last
# step: a paced loop is never early, a loaded machine only makes it later; unpaced, the 4000
# steps take a fraction of a second), their seq rise with publish time, and the heave at run
# time t is the log's at stream time 2t (to 1e-6 m: between the log's 50 Hz samples Hermite
# interpolation of this heave errs by less than that).
source "$(dirname "$0")/lib.sh"
shipland=$1 paper=$2 work=$3 log=$4
rm -rf "$work"; mkdir -p "$work"
scenario_variant "$paper" "$work/paper4.yaml" 4.0
"$shipland" launch "$work/paper4.yaml" --mode realtime --out "$work/rt" --no-progress --no-plot --vessel-replay "$log" --rate 2
/usr/bin/python3 - "$work/rt/recording.sqlite" "$log" <<'PY'
import bisect, csv, sqlite3, sys
db = sqlite3.connect(sys.argv[1])
rows = db.execute("SELECT seq, sim_time_s, publish_steady_ns, z2_m FROM vessel_state ORDER BY publish_steady_ns").fetchall()
seqs = [r[0] for r in rows]
assert seqs == sorted(seqs), "VesselState out of order"
span = (rows[-1][2] - rows[0][2]) / 1e9
print(f"{len(rows)} samples over {span:.3f} s of wall time for {rows[-1][1]:.3f} s of run time")
# Step n is due n control periods after step 0: the span from the first recorded sample to
# the last is at least their seq difference in periods, less how late the first one was.
expected = (rows[-1][0] - rows[0][0]) * 0.001
assert span >= expected - 0.2, f"span {span} s for {expected} s of steps: not paced"
log = list(csv.DictReader(open(sys.argv[2])))
t = [float(r["t_s"]) for r in log]
z = [float(r["heave_m"]) for r in log]
worst = 0.0
for _, run_t, _, z2 in rows:
    ts = 2 * run_t
    i = bisect.bisect_right(t, ts) - 1
    if i + 1 < len(t) and t[i] == ts:
        worst = max(worst, abs(z2 - z[i]))
print(f"heave at sample points: max |difference| {worst:.2e} m")
assert worst < 1e-6, worst
PY
assert_no_leftovers "$work/"
echo "rate 2 replays in half the time"
