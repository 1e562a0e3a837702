#!/usr/bin/env python3
"""Open-loop forward simulation of a 3-PRS with pkmcore, as `pkm sim`, checked by inverse dynamics.

    PYTHONPATH=build/python python3 examples/python/forward_simulation.py [--robot huang2025] \
        [--duration 0.5] [--method ida|ode] [--plot sim.png]

Starts the platform at rest, tilted, drives it with the forces that hold it
there plus a step and a ramp on slider 1 (a force table), integrates with
IDA on the constrained DAE (or RK4 on the minimal ODE), and prints the energy
balance T + V - W and how far the Newton-Euler inverse dynamics of the
simulated motion (qdd by central differences) is from the applied forces.
With matplotlib and --plot draws the pose, the slider heights and the energy.
"""

import argparse

import numpy as np

import pkmcore


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robot", default="huang2025")
    parser.add_argument("--duration", type=float, default=0.5)
    parser.add_argument("--method", choices=["ida", "ode"], default="ida")
    parser.add_argument("--plot", help="write the figure to this file (needs matplotlib)")
    args = parser.parse_args()

    robot = pkmcore.load_robot(args.robot)
    if robot.mechanism != "prs3":
        raise SystemExit(f"{robot.name} is a {robot.mechanism}; this example is for a 3-PRS")
    q0 = np.array([robot.home_height, 0.05, -0.03])
    hold = robot.holding_forces(q0).force[0]
    times = np.array([0.0, 0.1, 0.3, args.duration])
    forces = np.array([hold, hold + [4.0, 0.0, 0.0], hold + [-2.0, 1.0, 0.0], hold])
    sim = robot.simulate(args.duration, force=forces, force_times=times, start=q0, method=args.method, substeps=4)
    s = sim.summary
    print(f"{robot.name}, {s['method']}: {s['periods']} periods of 1 ms, {s['integrator_steps']} integrator steps, "
          f"status {s['status']}, real-time factor {s['real_time_factor']:.0f}")
    print(f"  max loop-closure residual {s['max_constraint_residual_m']:.3g} m; energy T + V - W drift "
          f"{s['max_energy_drift_J']:.3g} J ({s['energy_drift_relative']:.3g} of max T)")
    dz = sim.q[-1] - q0
    print(f"  end pose - start: dz {dz[0] * 1000:.3f} mm, dalpha {np.degrees(dz[1]):.3f} deg, "
          f"dbeta {np.degrees(dz[2]):.3f} deg")

    # Inverse dynamics of the simulated motion returns the applied forces.
    dt = sim.t[1] - sim.t[0]
    qdd = (sim.qd[2:] - sim.qd[:-2]) / (2 * dt)
    applied = np.column_stack([np.interp(sim.t[1:-1], times, forces[:, k]) for k in range(3)])
    back = robot.inverse_dynamics(sim.q[1:-1], sim.qd[1:-1], qdd, friction=False).force
    # Away from the kinks of the force table, where a central difference straddles one.
    smooth = np.all(np.abs(sim.t[1:-1, None] - times[None, :]) > 1.5 * dt, axis=1)
    err = np.abs(back - applied)[smooth].max()
    print(f"  max |F(inverse dynamics of the motion) - F(applied)| = {err:.3g} N "
          f"(of {np.abs(applied).max():.4g} N)")

    if args.plot:
        try:
            import matplotlib

            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
        except ImportError:
            print("matplotlib not installed (apt-get install python3-matplotlib): no plot")
            return s["ok"]
        fig, axes = plt.subplots(3, 1, figsize=(9, 9), sharex=True)
        axes[0].plot(sim.t, (sim.z - q0[0]) * 1000, label="z - z0 [mm]")
        axes[0].plot(sim.t, np.degrees(sim.alpha), label="alpha [deg]")
        axes[0].plot(sim.t, np.degrees(sim.beta), label="beta [deg]")
        axes[0].legend(loc="best")
        for k in range(3):
            axes[1].plot(sim.t, sim.h[:, k] * 1000, label=f"h{k + 1}")
        axes[1].set_ylabel("slider height [mm]")
        axes[1].legend(loc="best")
        E = sim.kinetic_energy + sim.potential_energy - sim.work
        axes[2].plot(sim.t, sim.kinetic_energy, label="T")
        axes[2].plot(sim.t, E - E[0], label="(T + V - W) - E0")
        axes[2].set(xlabel="t [s]", ylabel="energy [J]")
        axes[2].legend(loc="best")
        fig.suptitle(f"{robot.name} open loop ({s['method']})")
        fig.tight_layout()
        fig.savefig(args.plot)
        print(f"plot: {args.plot}")
    return s["ok"]


if __name__ == "__main__":
    raise SystemExit(0 if main() else 1)
