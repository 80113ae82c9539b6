#!/usr/bin/python3
"""Figures of a shipland run, corresponding to Figs. 2-5 of the paper.

Usage: plot_run.py RUN_DIR  (reads RUN_DIR/trajectory.csv and RUN_DIR/summary.json,
writes RUN_DIR/fig2_altitude_attitude.png ... fig5_observer_error.png, and deck_forecast.png
where the run has a landing window's forecast; a directory of
`shipland sweep` instead: RUN_DIR/sweep.json and sweep.csv, writing sweep_success.png and
sweep_touchdown_speed.png).
Runs with Debian's /usr/bin/python3, which has python3-matplotlib and python3-numpy.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def load(run_dir):
    path = os.path.join(run_dir, "trajectory.csv")
    data = np.genfromtxt(path, delimiter=",", names=True)
    if data.size < 2:
        sys.exit(f"{path}: fewer than two rows, nothing to plot")
    summary = {}
    spath = os.path.join(run_dir, "summary.json")
    if os.path.exists(spath):
        with open(spath) as f:
            summary = json.load(f)
    return data, summary


def figure(rows, title):
    fig, axes = plt.subplots(rows, 1, figsize=(8, 2.2 * rows + 0.6), sharex=True)
    fig.suptitle(title)
    return fig, np.atleast_1d(axes)


def finish(fig, axes, path):
    axes[-1].set_xlabel("time t [s]")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(path)


def save_sweep_figure(fig, ax, run_dir, name, title):
    """A sweep figure with its legend and title, written as RUN_DIR/name."""
    ax.legend(fontsize=7)
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(os.path.join(run_dir, name), dpi=110)
    plt.close(fig)


def plot_sweep(run_dir):
    """What an engineer judges landings by: success per variant with its 95 % interval, the
    touchdown-speed distribution against its limit, the deck's roll against its pitch at each
    touchdown inside the limits' box (failures marked by cause), and the time to land."""
    import csv

    with open(os.path.join(run_dir, "sweep.json")) as f:
        sweep = json.load(f)
    variants = sweep["variants"]
    labels = [v["label"] for v in variants]
    limits = variants[0].get("limits", {}) if variants else {}
    rows = {i: [] for i in range(len(variants))}
    with open(os.path.join(run_dir, "sweep.csv")) as f:
        for row in csv.DictReader(f):
            rows[int(row["variant"])].append(row)
    title = f"shipland sweep of {os.path.basename(sweep['scenario'])}, seeds {sweep['seeds']}"

    fig, ax = plt.subplots(figsize=(8, 1.5 + 0.4 * len(variants)))
    rates = [100.0 * v["success_rate"] for v in variants]
    ci = [v.get("success_rate_ci95", [v["success_rate"]] * 2) for v in variants]
    err = [[r - 100.0 * c[0] for r, c in zip(rates, ci)], [100.0 * c[1] - r for r, c in zip(rates, ci)]]
    ax.barh(range(len(variants)), rates, xerr=err, capsize=3)
    ax.set_yticks(range(len(variants)))
    ax.set_yticklabels(labels, fontsize=7)
    ax.set_xlabel("landed within landing.limits [%] (bars: Wilson 95 % interval)")
    ax.set_xlim(0, 100)
    for i, v in enumerate(variants):
        ax.text(min(rates[i], 80), i, f" {v['successes']}/{v['runs']}", va="center", fontsize=7)
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(os.path.join(run_dir, "sweep_success.png"), dpi=110)
    plt.close(fig)

    def column(i, name):
        return [float(r[name]) for r in rows[i] if r.get(name)]

    fig, ax = plt.subplots(figsize=(8, 4.5))
    for i, v in enumerate(variants):
        if column(i, "touchdown_speed_mps"):
            ax.hist(column(i, "touchdown_speed_mps"), bins=30, histtype="step", label=v["label"])
    if "sink_speed_mps" in limits:
        ax.axvline(limits["sink_speed_mps"], color="r", ls=":", label="limit")
    ax.set_xlabel("touchdown vertical speed relative to the deck [m/s]")
    ax.set_ylabel("runs")
    save_sweep_figure(fig, ax, run_dir, "sweep_touchdown_speed.png", "touchdown-speed distribution")

    # Deck roll against pitch at touchdown: successes as dots, failures by their first cause.
    fig, ax = plt.subplots(figsize=(7, 6))
    markers = iter("xs^vD*P")
    causes = {}
    for i, v in enumerate(variants):
        good = [r for r in rows[i] if r["success"] == "1" and r["deck_roll_deg"]]
        ax.plot([float(r["deck_roll_deg"]) for r in good], [float(r["deck_pitch_deg"]) for r in good],
                ".", ms=4, label=f"{v['label']}: landed")
        for r in rows[i]:
            if r["success"] == "1" or not r["deck_roll_deg"]:
                continue
            cause = (r["failure"].split() or ["failed"])[0]
            if cause not in causes:
                causes[cause] = next(markers, "o")
                ax.plot([], [], causes[cause], color="r", label=f"failed: {cause}")
            ax.plot(float(r["deck_roll_deg"]), float(r["deck_pitch_deg"]), causes[cause], color="r")
    if "deck_roll_deg" in limits:
        lr, lp = limits["deck_roll_deg"], limits["deck_pitch_deg"]
        ax.plot([-lr, lr, lr, -lr, -lr], [-lp, -lp, lp, lp, -lp], "r:", label="landing.limits")
    ax.set_xlabel("deck roll at touchdown [deg]")
    ax.set_ylabel("deck pitch at touchdown [deg]")
    save_sweep_figure(fig, ax, run_dir, "sweep_deck_attitude.png", "the deck at each touchdown")

    # Time to land: the share of runs landed by each time.
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for i, v in enumerate(variants):
        times = sorted(float(r["time_to_land_s"]) for r in rows[i]
                       if r["success"] == "1" and r["time_to_land_s"])
        if not times:
            continue
        share = [100.0 * (k + 1) / len(rows[i]) for k in range(len(times))]
        p = v.get("time_to_land_s", {})
        ax.step(times, share, where="post",
                label=f"{v['label']} (p50 {p.get('p50') or float('nan'):.0f} s, "
                      f"p95 {p.get('p95') or float('nan'):.0f} s)")
    ax.set_xlabel("time to land [s]")
    ax.set_ylabel("runs landed within the limits by then [%]")
    ax.set_ylim(0, 100)
    save_sweep_figure(fig, ax, run_dir, "sweep_time_to_land.png", "time to land")


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: plot_run.py RUN_DIR")
    run_dir = sys.argv[1]
    if os.path.exists(os.path.join(run_dir, "sweep.json")) and not os.path.exists(
        os.path.join(run_dir, "trajectory.csv")
    ):
        plot_sweep(run_dir)
        return
    d, summary = load(run_dir)
    t = d["t"]
    deg = 180.0 / np.pi

    # Fig. 2: altitude and attitude of the quadrotor and the vessel.
    fig, ax = figure(4, "Fig. 2: altitude and attitude of the quadrotor and the vessel")
    ax[0].plot(t, d["z1"], label="quadrotor $z_1$")
    ax[0].plot(t, d["z2"], "--", label="vessel $z_2$")
    ax[0].set_ylabel("altitude [m]")
    # The deck's roll and pitch where it moves (a sea, a replay with them), else the paper's
    # level vessel.
    moves = "phi2" in d.dtype.names and bool(np.any(d["phi2"] != 0) or np.any(d["theta2"] != 0))
    level = " (level)" if not moves else ""
    phi2 = d["phi2"] if moves else 0 * t
    theta2 = d["theta2"] if moves else 0 * t
    ax[1].plot(t, d["phi1"] * deg, label=r"quadrotor $\phi_1$")
    ax[1].plot(t, phi2 * deg, "--", label=r"deck $\phi_2$" + level)
    ax[1].set_ylabel("roll [deg]")
    ax[2].plot(t, d["theta1"] * deg, label=r"quadrotor $\theta_1$")
    ax[2].plot(t, theta2 * deg, "--", label=r"deck $\theta_2$" + level)
    ax[2].set_ylabel("pitch [deg]")
    ax[3].plot(t, d["psi1"], label=r"quadrotor $\psi_1$")
    ax[3].plot(t, d["psi2"], "--", label=r"vessel $\psi_2$")
    ax[3].set_ylabel("yaw [rad]")
    finish(fig, ax, os.path.join(run_dir, "fig2_altitude_attitude.png"))

    # Fig. 3: velocities of both vehicles.
    fig, ax = figure(4, "Fig. 3: velocities of the quadrotor and the vessel")
    ax[0].plot(t, d["dz_e"] + d["w2"], label=r"quadrotor $\dot z_1$")
    ax[0].plot(t, d["w2"], "--", label=r"vessel $w_2$")
    ax[0].set_ylabel("vertical speed [m/s]")
    for name, lab in (("u1", "$u_1$"), ("v1", "$v_1$"), ("w1", "$w_1$")):
        ax[1].plot(t, d[name], label="quadrotor " + lab)
    ax[1].plot(t, d["u2"], "--", label="vessel $u_2$")
    ax[1].plot(t, d["v2"], "--", label="vessel $v_2$")
    ax[1].set_ylabel("body velocity [m/s]")
    ax[2].plot(t, d["p1"], label="quadrotor $p_1$")
    ax[2].plot(t, d["q1"], label="quadrotor $q_1$")
    ax[2].set_ylabel("roll/pitch rate [rad/s]")
    ax[3].plot(t, d["r1"], label="quadrotor $r_1$")
    ax[3].plot(t, d["r2"], "--", label="vessel $r_2$")
    ax[3].set_ylabel("yaw rate [rad/s]")
    finish(fig, ax, os.path.join(run_dir, "fig3_velocities.png"))

    # Fig. 4: the four inputs, before (U0) and after (U) saturation, with the bounds.
    bounds = summary.get("bounds", {})
    lower, upper = bounds.get("lower"), bounds.get("upper")
    units = ["m/s$^2$", "rad/s$^2$", "rad/s$^2$", "rad/s$^2$"]
    fig, ax = figure(4, "Fig. 4: control inputs of the quadrotor")
    for i in range(4):
        ax[i].plot(t, d[f"U0_{i + 1}"], color="0.6", label=f"$U_{{0{i + 1}}}$ (designed)")
        ax[i].plot(t, d[f"U_{i + 1}"], label=f"$U_{i + 1}$ (saturated)")
        if lower and upper:
            ax[i].axhline(lower[i], color="r", ls=":", label="bounds")
            ax[i].axhline(upper[i], color="r", ls=":")
            span = upper[i] - lower[i]
            ax[i].set_ylim(lower[i] - 0.4 * span, upper[i] + 0.4 * span)
        ax[i].set_ylabel(f"$U_{i + 1}$ [{units[i]}]")
    finish(fig, ax, os.path.join(run_dir, "fig4_inputs.png"))

    # Fig. 5: lumped-disturbance observation errors D - D_hat.
    fig, ax = figure(4, r"Fig. 5: lumped disturbance observation errors $D - \hat D$")
    for i in range(4):
        err = d[f"D_{i + 1}"] - d[f"Dhat_{i + 1}"]
        ax[i].plot(t, err, label=rf"$\tilde D_{i + 1}$")
        ax[i].set_ylabel(rf"$\tilde D_{i + 1}$ [{units[i]}]")
    finish(fig, ax, os.path.join(run_dir, "fig5_observer_error.png"))

    plot_forecast(run_dir, d)


def plot_forecast(run_dir, d):
    """The landing window's deck forecast (trajectory.csv fc_*) against the deck as it was at
    the time each forecast was made for, with the limits and the final descents shaded, and the
    deck estimator's estimate at t (est_*) where there is one."""
    names = d.dtype.names
    if "fc_horizon" not in names or not np.isfinite(d["fc_horizon"]).any():
        return
    t = d["t"]
    deg = 180.0 / np.pi
    ok = np.isfinite(d["fc_horizon"])
    horizon = float(np.median(d["fc_horizon"][ok]))
    target = t[ok] + d["fc_horizon"][ok]
    # The truth at each forecast's time (steps are evenly spaced: the nearest one).
    at = np.clip(np.searchsorted(t, target - 1e-9), 0, len(t) - 1)
    inside = target <= t[-1] + 1e-9
    channels = (
        ("fc_w2", "w2", 1.0, "heave rate [m/s]", 1.0, "est_w2"),
        ("fc_phi2", "phi2", deg, "deck roll [deg]", 2.5, "est_phi2"),
        ("fc_theta2", "theta2", deg, "deck pitch [deg]", 1.5, "est_theta2"),
    )
    estimated = "est_w2" in names and np.isfinite(d["est_w2"]).any()
    fig, ax = figure(4, f"Deck forecast {horizon:.2f} s ahead (the final descent's touchdown time)")
    final = d["phase"] == 3
    for i, (fc, truth, scale, label, limit, est) in enumerate(channels):
        ax[i].plot(t, d[truth] * scale, color="0.4", label="deck (true)")
        if estimated:
            # vessel.estimator: the deck the law used at t (what the forecast starts from).
            ax[i].plot(t, d[est] * scale, color="tab:orange", lw=0.8, label="estimate at t")
        ax[i].plot(target, d[fc][ok] * scale, "--", label=f"forecast made {horizon:.2f} s before")
        ax[i].axhline(limit, color="r", ls=":", label="limit")
        ax[i].axhline(-limit, color="r", ls=":")
        ax[i].fill_between(t, 0, 1, where=final, color="g", alpha=0.15,
                           transform=ax[i].get_xaxis_transform(), label="FINAL")
        ax[i].set_ylabel(label)
        err = (d[fc][ok] - d[truth][at]) * scale
        rms = float(np.sqrt(np.mean(err[inside] ** 2))) if inside.any() else float("nan")
        ax[3].plot(target[inside], err[inside], label=f"{label.split(' [')[0]} (RMS {rms:.3g})")
    ax[3].set_ylabel("forecast - deck")
    finish(fig, ax, os.path.join(run_dir, "deck_forecast.png"))


if __name__ == "__main__":
    main()
