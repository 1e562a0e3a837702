#!/usr/bin/env python3
"""The inertia-coupling index (ICI) map of a 3-PRS over (alpha, beta) with pkmcore, as `pkm ici`.

    PYTHONPATH=build/python python3 examples/python/ici_map.py [--robot huang2025] \
        [--z 0.5] [--count 41] [--plot ici.png]

ICI_i = sum over k != i of |M_I[i, k]| (kg m), M_I = (P / 2 pi) M_h the
motor-side inertia (Wang 2016 eq. (25), (27)): how strongly drive i feels the
acceleration of the other two. Prints the range of each index over the grid,
checks the map against the off-diagonal sums of M_I from dynamics_terms, and
with matplotlib and --plot draws the three maps (headless: the Agg backend).
"""

import argparse
import math

import numpy as np

import pkmcore


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robot", default="huang2025")
    parser.add_argument("--z", type=float, help="platform height, m (default: the robot's home height)")
    parser.add_argument("--tilt", type=float, default=20.0, help="alpha, beta range +-deg (default 20)")
    parser.add_argument("--count", type=int, default=41, help="grid points per axis (default 41)")
    parser.add_argument("--plot", help="write the figure to this file (needs matplotlib)")
    args = parser.parse_args()

    robot = pkmcore.load_robot(args.robot)
    if robot.mechanism != "prs3":
        raise SystemExit(f"{robot.name} is a {robot.mechanism}; the ICI map is for a 3-PRS")
    z = robot.home_height if args.z is None else args.z
    a = math.radians(args.tilt)
    m = robot.ici(alpha=(-a, a, args.count), beta=(-a, a, args.count), z=(z, z, 1))
    ok = m.reachable
    print(f"{robot.name}: ICI over alpha, beta in +-{args.tilt:g} deg at z = {z * 1000:.2f} mm, "
          f"{ok.sum()} of {len(m)} poses reachable")
    for i in range(3):
        v = m.ici[ok, i]
        print(f"  ICI{i + 1}: {v.min():.4g} .. {v.max():.4g} kg m (level pose: "
              f"{m.ici[len(m) // 2, i]:.4g})")

    # The same index from the motor-side inertia of dynamics_terms.
    MI = robot.dynamics_terms(np.column_stack([m.z, m.alpha, m.beta])[ok]).M_I
    ici = np.abs(MI).sum(axis=2) - np.abs(np.diagonal(MI, axis1=1, axis2=2))
    err = np.abs(ici - m.ici[ok]).max()
    print(f"  max |ICI(map) - ICI(dynamics_terms M_I)| = {err:.3g} kg m")

    if args.plot:
        try:
            import matplotlib

            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
        except ImportError:
            print("matplotlib not installed (apt-get install python3-matplotlib): no plot")
            return err < 1e-12
        n = args.count
        alpha = np.degrees(m.alpha.reshape(n, n))  # rows: alpha outermost, then beta
        beta = np.degrees(m.beta.reshape(n, n))
        fig, axes = plt.subplots(1, 3, figsize=(15, 4.5), sharey=True)
        for i, ax in enumerate(axes):
            c = ax.contourf(alpha, beta, m.ici[:, i].reshape(n, n), levels=20)
            fig.colorbar(c, ax=ax, label=f"ICI{i + 1} [kg m]")
            ax.set(xlabel="alpha [deg]", title=f"ICI{i + 1}")
        axes[0].set_ylabel("beta [deg]")
        fig.suptitle(f"{robot.name}: inertia coupling at z = {z * 1000:.1f} mm (Wang 2016 eq. (27))")
        fig.tight_layout()
        fig.savefig(args.plot)
        print(f"plot: {args.plot}")
    return err < 1e-12


if __name__ == "__main__":
    raise SystemExit(0 if main() else 1)
