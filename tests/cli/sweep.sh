#!/usr/bin/env bash
# `shipland sweep`: seeds times a grid of scenario values, one row per run, each row the landing
# `shipland sim --seed` of the same scenario gives (summary.json "landing"); the figures per
# variant in sweep.json; the PNGs; bad input refused with one line and exit 2.
source "$(dirname "$0")/../integration/lib.sh"
shipland=$1 configs=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
# The shipped sea state 4 with its window's first fit at 30 s, so that 45 s see landings.
ss4=$work/sea_state_4.yaml
sed 's/^    predictor: {first_fit_s: 60} /    predictor: {first_fit_s: 30} /' \
  "$configs/sea_state_4.yaml" > "$ss4"
grep -q "first_fit_s: 30" "$ss4" || fail "could not move the first fit"
"$shipland" sweep "$ss4" --seeds 3..5 --set vessel.waves.hs_m=1.25,4.0 --horizon 45 \
  --jobs 2 --out "$work/sweep" --no-progress > "$work/sweep.log" 2>&1 \
  || { cat "$work/sweep.log"; fail "the sweep failed"; }
for f in sweep.csv sweep.json sweep_success.png sweep_touchdown_speed.png sweep_deck_attitude.png \
         sweep_time_to_land.png; do
  [ -s "$work/sweep/$f" ] || fail "no $f"
done
# The run of seed 4 at Hs 4 m, alone.
sed 's/^    hs_m: 2.5 /    hs_m: 4.0 /' "$ss4" > "$work/hs4.yaml"
grep -q "hs_m: 4.0 " "$work/hs4.yaml" || fail "could not set hs_m"
"$shipland" sim "$work/hs4.yaml" --seed 4 --horizon 45 --out "$work/one" --no-progress --no-csv
/usr/bin/python3 - "$work/sweep" "$work/one/summary.json" <<'PY' || fail "sweep.csv and sweep.json"
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1] + "/sweep.csv")))
assert len(rows) == 6, len(rows)
assert {"success", "touchdown_speed_mps", "failure", "wave_offs", "time_to_land_s"} <= set(rows[0])
assert sorted((r["vessel.waves.hs_m"], r["seed"]) for r in rows) == sorted(
    (h, s) for h in ("1.25", "4.0") for s in ("3", "4", "5"))
one = json.load(open(sys.argv[2]))["landing"]
row = next(r for r in rows if r["seed"] == "4" and r["vessel.waves.hs_m"] == "4.0")
print("seed 4, Hs 4 m:", dict(row))
assert int(row["success"]) == int(one["landed"]), (row, one)
assert abs(float(row["touchdown_speed_mps"]) - one["touchdown"]["sink_speed_mps"]) < 1e-8
assert abs(float(row["miss_distance_m"]) - one["touchdown"]["miss_distance_m"]) < 1e-8
assert (row["failure"] or None) == one["failure"], (row["failure"], one["failure"])
j = json.load(open(sys.argv[1] + "/sweep.json"))
assert [v["label"] for v in j["variants"]] == ["vessel.waves.hs_m=1.25", "vessel.waves.hs_m=4.0"]
for v in j["variants"]:
    mine = [r for r in rows if r["vessel.waves.hs_m"] == v["set"]["vessel.waves.hs_m"]]
    ok = sum(int(r["success"]) for r in mine)
    assert v["runs"] == 3 and v["successes"] == ok and abs(v["success_rate"] - ok / 3) < 1e-12, v
    # Wilson's 95 % interval of ok in 3, and the limits the runs were judged by.
    z, n, p = 1.959963984540054, 3, ok / 3
    mid, half = (p + z * z / (2 * n)) / (1 + z * z / n), z * (p * (1 - p) / n + z * z / (4 * n * n)) ** 0.5 / (1 + z * z / n)
    lo, hi = v["success_rate_ci95"]
    assert abs(lo - max(0, mid - half)) < 1e-12 and abs(hi - min(1, mid + half)) < 1e-12, v
    assert lo <= v["success_rate"] <= hi, v
    assert v["limits"]["sink_speed_mps"] == 0.5 and abs(v["limits"]["deck_pitch_deg"] - 1.5) < 1e-12, v
    speeds = sorted(float(r["touchdown_speed_mps"]) for r in mine if r["touchdown_speed_mps"])
    assert abs(v["touchdown_speed_mps"]["max"] - speeds[-1]) < 1e-8, v
PY
expect 2 "--seeds 5..3: B must be at least A" -- "$shipland" sweep "$ss4" --seeds 5..3 --out "$work/x"
expect 2 "--seeds x: expected A..B" -- "$shipland" sweep "$ss4" --seeds x --out "$work/x"
expect 2 "--set vessel.waves.hs_m: expected KEY=V1,V2" -- "$shipland" sweep "$ss4" --set vessel.waves.hs_m --out "$work/x"
expect 2 "vessel.waves.hs_mm: unknown key" -- "$shipland" sweep "$ss4" --set vessel.waves.hs_mm=1 --out "$work/x"
expect 2 "vessel.waves.hs_m: -1 is not allowed" -- "$shipland" sweep "$ss4" --set vessel.waves.hs_m=1,-1 --out "$work/x"
expect 0 "--seeds" -- "$shipland" sweep --help
[ "$expect_failed" -eq 0 ] || fail "bad input was not refused as it should be"
echo "a sweep is its runs, each the one sim gives"
