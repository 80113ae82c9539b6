#!/usr/bin/env python3
"""The recorder's CPU time, SQLite against MCAP, in a realtime run at 1 kHz: the four components
started by hand with `shipland record --format F` as their recorder, on a domain each, ROUNDS
rounds (the figure of docs/recording.md's MCAP section). Prints one line per run.

  tools/recorder_cpu.py [--horizon S] [--rounds N] [--build DIR]
"""
import argparse
import os
import pathlib
import subprocess
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--horizon", type=float, default=15.0)
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--build", default=str(ROOT / "build"))
    a = ap.parse_args()
    bin_dir = pathlib.Path(a.build) / "bin"
    env = dict(os.environ, SKIP_DEFAULT_XML_FILE="1")
    work = pathlib.Path(tempfile.mkdtemp(prefix="shipland_recorder_cpu_"))
    cfg = work / "rt.yaml"
    text = (ROOT / "configs" / "paper.yaml").read_text()
    cfg.write_text(text.replace("horizon_s: 60.0", f"horizon_s: {a.horizon}")
                   .replace("  mode: lockstep", "  mode: realtime"))
    for rnd in range(a.rounds):
        for k, fmt in enumerate(("sqlite", "mcap")):
            domain = str(150 + 2 * rnd + k)
            out = work / f"rec_{rnd}.{fmt}"
            rec = subprocess.Popen([str(bin_dir / "shipland"), "record", "--config", str(cfg),
                                    "--domain", domain, "--format", fmt, "--out", str(out)],
                                   env=env, stderr=subprocess.DEVNULL)
            time.sleep(1.0)  # its readers exist before the first step
            comps = [subprocess.Popen([str(bin_dir / c), "--config", str(cfg), "--domain", domain,
                                       "--with-recorder"], env=env, stdout=subprocess.DEVNULL,
                                      stderr=subprocess.DEVNULL)
                     for c in ("vessel_motion", "quadrotor_plant", "disturbance_observer",
                               "landing_controller")]
            _, status, ru = os.wait4(rec.pid, 0)
            for c in comps:
                c.wait()
            print(f"{fmt} round {rnd}: recorder CPU {ru.ru_utime + ru.ru_stime:.2f} s (user "
                  f"{ru.ru_utime:.2f}, sys {ru.ru_stime:.2f}), exit {os.waitstatus_to_exitcode(status)}, "
                  f"file {out.stat().st_size} bytes", flush=True)


if __name__ == "__main__":
    main()
