#!/usr/bin/env python3
"""Identification of a 3-PRS's inertial and friction parameters with pkmcore, as `pkm excite` + `pkm identify`.

    PYTHONPATH=build/python python3 examples/python/identification.py [--robot huang2025-friction] \
        [--noise 0.05] [--out identified.yaml] [--plot ident.png]

Optimises an excitation trajectory, synthesises its drive forces with the
robot's Newton-Euler inverse dynamics with friction plus Gaussian noise (a
stand-in for a logged run), identifies the base inertial parameters and the
slider friction (docs/identification.md), prints each estimate with its
sigma, and checks that the identified robot predicts the noise-free forces.
With --out writes the identified robot file; with --plot the forces.
"""

import argparse

import numpy as np

import pkmcore


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robot", default="huang2025-friction")
    parser.add_argument("--duration", type=float, default=10.0)
    parser.add_argument("--noise", type=float, default=0.05, help="force noise sigma, N (default 0.05)")
    parser.add_argument("--friction", default="viscous", choices=["none", "viscous", "load", "static"])
    parser.add_argument("--out", help="write the identified robot file here")
    parser.add_argument("--plot", help="write the figure to this file (needs matplotlib)")
    args = parser.parse_args()

    robot = pkmcore.load_robot(args.robot)
    e = robot.excitation(args.duration, rate=250, iterations=100)
    print(f"excitation: {len(e)} samples, condition number {e.summary['condition_number']:.4g}, "
          f"in the workspace: {e.summary['in_workspace']}")
    true = robot.inverse_dynamics(e.q, e.qd, e.qdd).force
    measured = true + np.random.default_rng(1).normal(0.0, args.noise, true.shape)

    res = robot.identify(e.q, e.qd, e.qdd, force=measured, friction=args.friction)
    print(f"identified ({args.friction} friction): {res.samples} samples, Ceres "
          f"{'converged' if res.converged else 'NOT converged'} in {res.ceres_iterations} iterations")
    print(f"  {'parameter':48s} {'initial':>12s} {'identified':>12s} {'sigma':>10s}")
    for est in res.estimates:
        print(f"  {est['name']:48s} {est['initial']:12.5g} {est['value']:12.5g} {est['sigma']:10.3g}"
              f"{'' if est['identifiable'] else '  (not identifiable)'}")
    predicted = res.robot.inverse_dynamics(e.q, e.qd, e.qdd).force
    rms = np.sqrt(((predicted - true) ** 2).mean(axis=0))
    print(f"  noise sigma estimated {np.array2string(res.noise_sigma, precision=4)} N (put in {args.noise} N); "
          f"prediction RMS vs noise-free forces {np.array2string(rms, precision=3)} N")
    if args.out:
        res.robot.save(args.out, f"identified by examples/python/identification.py from {args.robot}")
        print(f"robot file: {args.out}")

    if args.plot:
        try:
            import matplotlib

            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
        except ImportError:
            print("matplotlib not installed (apt-get install python3-matplotlib): no plot")
            return res.converged
        fig, axes = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
        for k, ax in enumerate(axes):
            ax.plot(e.t, measured[:, k], ".", markersize=1, label=f"F{k + 1} measured")
            ax.plot(e.t, predicted[:, k], label=f"F{k + 1} identified model")
            ax.set_ylabel("[N]")
            ax.legend(loc="best")
        axes[-1].set_xlabel("t [s]")
        fig.suptitle(f"{robot.name}: drive forces, measured and predicted by the identified robot")
        fig.tight_layout()
        fig.savefig(args.plot)
        print(f"plot: {args.plot}")
    return res.converged and bool(np.all(rms < args.noise))


if __name__ == "__main__":
    raise SystemExit(0 if main() else 1)
