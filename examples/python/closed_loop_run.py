#!/usr/bin/env python3
"""A simulated closed-loop run from a run file with pkmcore, as `pkm run`.

    PYTHONPATH=build/python python3 examples/python/closed_loop_run.py \
        [config/runs/huang2025-smc.yaml] [--duration 3] [--plot run.png]

Prints the summary `pkm run` prints (RMS, max and settling per axis, peak
force) and, with matplotlib and --plot, draws tracking and forces over time.
"""

import argparse
import math
from pathlib import Path

import numpy as np

import pkmcore

SOURCE = Path(__file__).resolve().parents[2]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run_file", nargs="?", default=str(SOURCE / "config/runs/huang2025-smc.yaml"))
    parser.add_argument("--duration", type=float)
    parser.add_argument("--plant", choices=["ida", "ode"])
    parser.add_argument("--plot", help="write the figure to this file (needs matplotlib)")
    args = parser.parse_args()

    out = pkmcore.run(args.run_file, duration=args.duration, plant=args.plant)
    rec, s = out["records"], out["summary"]
    print(f"run {s['run']}: {s['robot']}, {s['controller']} controller, {s['cycles']} cycles at {s['rate_hz']:.0f} Hz")
    for k, axis in enumerate(s["axes"]):
        angle = axis in ("alpha", "beta")
        scale, unit = (180 / math.pi, "deg") if angle else (1000, "mm")
        settling = f"settling {s['settling_time_s'][k]:.3f} s" if s["settled"][k] else "not settled"
        print(f"  {axis:5s} RMS {s['rms'][k] * scale:.4g} {unit}  max {s['max_abs'][k] * scale:.4g} {unit}"
              f"  {settling}")
    print(f"peak |slider force| {s['peak_force_N']:.4g} N; stop: {', '.join(s['stop_reasons']) or 'none'}")

    if args.plot:
        try:
            import matplotlib

            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
        except ImportError:
            print("matplotlib not installed (apt-get install python3-matplotlib): no plot")
            return
        t = rec["t"]
        fig, axes = plt.subplots(4, 1, figsize=(9, 10), sharex=True)
        for ax, axis in zip(axes, s["axes"]):
            scale = 180 / math.pi if axis in ("alpha", "beta") else 1000
            ax.plot(t, rec[f"{axis}_true"] * scale, label=f"{axis} (plant)")
            ax.plot(t, rec[f"{axis}_ref"] * scale, "--", label=f"{axis} reference")
            ax.set_ylabel(axis + (" [deg]" if scale != 1000 else " [mm]"))
            ax.legend(loc="best")
        for k in range(3):
            axes[3].plot(t, rec[f"F{k + 1}"], label=f"F{k + 1}")
        axes[3].set(xlabel="t [s]", ylabel="slider force [N]")
        axes[3].legend(loc="best")
        fig.tight_layout()
        fig.savefig(args.plot)
        print(f"plot: {args.plot}")
    return np.isfinite(s["rms"]).all()


if __name__ == "__main__":
    main()
