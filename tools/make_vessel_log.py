#!/usr/bin/python3
"""Writes a CSV vessel motion log from a JONSWAP sea, in the schema that vessel_motion replays.

Heave is the sum of N wave components whose amplitudes follow a JONSWAP spectrum at the given
significant wave height Hs and peak period Tp (peak enhancement gamma = 3.3, sigma 0.07 below
the peak and 0.09 above), with phases drawn from a seeded generator. The vessel is taken to
ride the waves (heave response 1 at these long periods), so its heave is the surface
elevation. Heading holds a course with a slow yaw oscillation; surge and sway are constant.
Heave rate and yaw rate are written analytically; the accelerations are left out, so that
vessel_motion derives them (and says how).

Usage: make_vessel_log.py OUT.csv [--hs 0.2] [--tp 8.0] [--duration 70] [--rate 50] [--seed 7]
Runs with Debian's /usr/bin/python3 (python3-numpy).
"""
import argparse

import numpy as np


def jonswap(w, hs, tp, gamma=3.3):
    wp = 2 * np.pi / tp
    sigma = np.where(w <= wp, 0.07, 0.09)
    r = np.exp(-((w - wp) ** 2) / (2 * sigma**2 * wp**2))
    s = w**-5 * np.exp(-1.25 * (wp / w) ** 4) * gamma**r
    # Scale so that 4 sqrt(m0) = Hs.
    m0 = np.trapz(s, w)
    return s * (hs / 4) ** 2 / m0


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("out")
    p.add_argument("--hs", type=float, default=0.2, help="significant wave height, m")
    p.add_argument("--tp", type=float, default=8.0, help="peak period, s")
    p.add_argument("--duration", type=float, default=70.0, help="s")
    p.add_argument("--rate", type=float, default=50.0, help="samples per second")
    p.add_argument("--components", type=int, default=64)
    p.add_argument("--seed", type=int, default=7)
    a = p.parse_args()

    rng = np.random.default_rng(a.seed)
    wp = 2 * np.pi / a.tp
    w = np.linspace(0.4 * wp, 3.0 * wp, a.components)
    dw = w[1] - w[0]
    amp = np.sqrt(2 * jonswap(w, a.hs, a.tp) * dw)
    phase = rng.uniform(0, 2 * np.pi, a.components)
    t = np.arange(0, a.duration + 1e-9, 1 / a.rate)
    arg = np.outer(t, w) + phase
    heave = (amp * np.sin(arg)).sum(axis=1)
    heave_rate = (amp * w * np.cos(arg)).sum(axis=1)
    heading = 2.0 + 0.05 * np.sin(2 * np.pi * t / 20.0)
    yaw_rate = 0.05 * (2 * np.pi / 20.0) * np.cos(2 * np.pi * t / 20.0)
    with open(a.out, "w") as f:
        f.write("t_s,heave_m,heave_rate_mps,heading_rad,yaw_rate_radps,surge_mps,sway_mps\n")
        for row in zip(t, heave, heave_rate, heading, yaw_rate):
            f.write("%.4f,%.6f,%.6f,%.6f,%.6f,1.0,0.0\n" % row)
    print(f"{a.out}: {len(t)} rows, Hs {a.hs} m, Tp {a.tp} s, heave std {heave.std():.4f} m "
          f"(Hs/4 = {a.hs / 4:.4f}), seed {a.seed}")


if __name__ == "__main__":
    main()
