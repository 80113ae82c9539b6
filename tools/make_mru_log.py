#!/usr/bin/python3
"""Writes a ship's motion log as a motion reference unit (MRU) would record it, from the deck of
a `shipland sim` run (its trajectory.csv, the vessel as it was): heave, heave rate and
acceleration, deck roll and pitch with their rates, heading, yaw rate, surge, sway and the
landing point's horizontal position, every 1/RATE s, each with white noise of a typical unit
(the defaults of vessel.sensor: heave 5 cm, heave rate 2 cm/s, heave acceleration 5 cm/s^2,
roll and pitch 0.05 deg, their rates 0.1 deg/s), seeded. The deck's roll and pitch rates are
centred differences of the run's (noise-free) roll and pitch.

Usage: make_mru_log.py TRAJECTORY.csv OUT.csv [--rate 50] [--seed 1] [--noise-scale 1]
       [--no-positions] [--truth TRUTH.csv]
--no-positions: no x and y columns (replay dead-reckons them from surge, sway and heading).
--truth: the same rows without noise, for checking what a replay made of the log.
Runs with Debian's /usr/bin/python3 (python3-numpy).
"""
import argparse
import csv

import numpy as np


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("trajectory")
    p.add_argument("out")
    p.add_argument("--rate", type=float, default=50.0, help="samples per second")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--noise-scale", type=float, default=1.0, help="times the typical noise")
    p.add_argument("--no-positions", action="store_true")
    p.add_argument("--truth", help="also write the rows without noise here")
    a = p.parse_args()

    with open(a.trajectory, newline="") as f:
        rows = list(csv.DictReader(f))
    col = lambda name: np.array([float(r[name]) for r in rows])
    t = col("t")
    every = max(1, int(round((1.0 / a.rate) / (t[1] - t[0]))))
    idx = np.arange(0, len(t), every)
    roll, pitch = col("phi2"), col("theta2")
    d = {
        "t_s": t[idx],
        "heave_m": col("z2")[idx],
        "heave_rate_mps": col("w2")[idx],
        "heave_acc_mps2": col("heave_acc2")[idx],
        "roll_deg": np.degrees(roll[idx]),
        "pitch_deg": np.degrees(pitch[idx]),
        "roll_rate_degps": np.degrees(np.gradient(roll, t))[idx],
        "pitch_rate_degps": np.degrees(np.gradient(pitch, t))[idx],
        "heading_rad": col("psi2")[idx],
        "yaw_rate_radps": col("r2")[idx],
        "surge_mps": col("u2")[idx],
        "sway_mps": col("v2")[idx],
    }
    if not a.no_positions:
        d["x_m"] = col("xl")[idx]
        d["y_m"] = col("yl")[idx]
    noise = {"heave_m": 0.05, "heave_rate_mps": 0.02, "heave_acc_mps2": 0.05, "roll_deg": 0.05,
             "pitch_deg": 0.05, "roll_rate_degps": 0.1, "pitch_rate_degps": 0.1}
    names = list(d)

    def write(path, values):
        with open(path, "w", newline="") as f:
            w = csv.writer(f, lineterminator="\n")
            w.writerow(names)
            for i in range(len(idx)):
                w.writerow([repr(float(values[n][i])) for n in names])

    if a.truth:
        write(a.truth, d)
    g = np.random.default_rng(a.seed)
    noisy = dict(d)
    for name, rms in noise.items():
        noisy[name] = d[name] + a.noise_scale * rms * g.standard_normal(len(idx))
    write(a.out, noisy)


if __name__ == "__main__":
    main()
