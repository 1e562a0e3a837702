#!/usr/bin/env python3
"""Workspace slice and inverse kinematics of the Huang 2025 3-PRS with pkmcore.

    PYTHONPATH=build/python python3 examples/python/workspace_slice.py [--plot out.png]

Prints the reachable share of an (alpha, beta) slice at the home height, the
slider heights along a tilt sweep, and checks FK(IK(q)) = q. With matplotlib
installed (python3-matplotlib) and --plot, draws the slice and the sweep.
"""

import argparse

import numpy as np

import pkmcore


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robot", default="huang2025")
    parser.add_argument("--plot", help="write the figure to this file (needs matplotlib)")
    args = parser.parse_args()

    robot = pkmcore.load_robot(args.robot)
    if robot.mechanism != "prs3":
        raise SystemExit(f"{robot.name} is a {robot.mechanism}; this example is for a 3-PRS")
    z0 = robot.home_height
    print(f"{robot.name}: home height {z0 * 1000:.2f} mm, stroke {robot.stroke} m")

    # Workspace slice at the home height: alpha, beta in +-70 deg, 61 x 61.
    lim = np.radians(70)
    ws = robot.workspace(z=z0, first=(-lim, lim, 61), second=(-lim, lim, 61))
    print(f"workspace slice: {ws.reachable.mean() * 100:.1f} % of {len(ws)} cells reachable")
    reasons = {r for r in ws.reason if r}
    print("  unreachable because:", ", ".join(sorted(reasons)) or "-")

    # A tilt sweep: alpha from -30 to 30 deg at beta = 10 deg.
    alpha = np.radians(np.linspace(-30, 30, 121))
    q = np.column_stack([np.full_like(alpha, z0), alpha, np.full_like(alpha, np.radians(10))])
    ik = robot.inverse_kinematics(q)
    fk = robot.forward_kinematics(ik.h[ik.reachable])
    err = np.abs(fk.q - q[ik.reachable]).max()
    print(f"tilt sweep: {ik.reachable.sum()} of {len(q)} poses reachable, max |FK(IK(q)) - q| = {err:.2e}")
    J, ok, _ = robot.jacobian(q)
    cond = np.array([np.linalg.cond(j) if o else np.nan for j, o in zip(J, ok)])
    print(f"  condition number of dh/dq: {np.nanmin(cond):.2f} .. {np.nanmax(cond):.2f}")

    if args.plot:
        try:
            import matplotlib

            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
        except ImportError:
            print("matplotlib not installed (apt-get install python3-matplotlib): no plot")
            return
        fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.5))
        grid = ws.reachable.reshape(61, 61).T  # rows: beta, columns: alpha
        a.imshow(grid, origin="lower", extent=[-70, 70, -70, 70], cmap="Greens")
        a.set(xlabel="alpha [deg]", ylabel="beta [deg]", title=f"reachable at z = {z0 * 1000:.0f} mm")
        for k in range(3):
            b.plot(np.degrees(alpha), ik.h[:, k] * 1000, label=f"h{k + 1}")
        b.set(xlabel="alpha [deg]", ylabel="slider height [mm]", title="inverse kinematics, beta = 10 deg")
        b.legend()
        fig.tight_layout()
        fig.savefig(args.plot)
        print(f"plot: {args.plot}")


if __name__ == "__main__":
    main()
