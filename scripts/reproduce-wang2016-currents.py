#!/usr/bin/env python3
"""Reproduces the motor-current experiment of Wang 2016 §4 (Table 2, Table 3) with
the pkm CLI on config/robots/wang2016.yaml: the current of axis Z3 in experiment 1
(Z1, Z2, Z3 all reciprocate) and experiment 2 (Z2, Z3 reciprocate, Z1 held), at
the poses α = 0° and α = 20° (β = 0, Z = 1.2 m). Results: docs/results/wang2016-currents.md.

  scripts/reproduce-wang2016-currents.py [--build BUILD_DIR] [--out DIR] [--no-plot]

Also, not in the paper, Z3 alone ("z3") and Z1 with Z3 ("z1z3", Z2 held).
Per case it writes DIR/<case>.csv (t, h1..3, z, alpha, beta, tau3, I3) and
DIR/summary.txt; with the plot, DIR/wang2016-currents.png. Model (stated ASSUMPTIONS):
- each moving slider runs 40 mm strokes back and forth about its height at the pose
  (from −20 mm to +20 mm), starting at rest at −20 mm, for 10 s (Wang 2016 §4);
- one stroke: sine acceleration a_max sin(π τ / T_a) up to the cruise speed, cruise,
  the mirror image down; a_max = 1 m/s² and an average speed of 50 mm/s over a stroke
  (Wang 2016 eq. (28)) give cruise 56.2 mm/s, T_a = 88.3 ms, 0.8 s a stroke;
- the current is the frictionless rigid-body motor torque tau3 (pkm id --friction off,
  reflected rotor inertia included) over a torque constant K_t CALIBRATED so that
  experiment 1 at α = 0 has the paper's mean 3.13 A: only the ratios are predictions.
"""
import argparse
import math
import os
import subprocess
import sys

import numpy as np

PAPER = {  # Wang 2016 §4, Table 2 (α = 0) and Table 3 (α = 20°): mean, max |I3| in A
    0: {"exp1": (3.13, 5.27), "exp2": (3.42, 5.43)},
    20: {"exp1": (5.14, 7.31), "exp2": (5.57, 7.69)},
}
Z_M = 1.2            # platform height of the experiment (the ICI₃ values of §4 are at Z = 1.2 m)
STROKE_M = 0.040     # Wang 2016 §4: 40 mm
A_MAX = 1.0          # m/s², Wang 2016 eq. (28)
V_MEAN = 0.050       # m/s, Wang 2016 eq. (28), average over a stroke
DURATION_S = 10.0    # Wang 2016 §4
RATE_HZ = 1000.0


def stroke_profile():
    """Cruise speed v, ramp time T_a, stroke time T for the sine-acceleration stroke."""
    # STROKE = v (T − T_a), T = STROKE / V_MEAN, T_a = π v / (2 a_max)  →  quadratic in v.
    T = STROKE_M / V_MEAN
    a, b, c = math.pi / (2 * A_MAX), -T, STROKE_M
    v = (-b - math.sqrt(b * b - 4 * a * c)) / (2 * a)
    return v, math.pi * v / (2 * A_MAX), T


def offset(t):
    """Slider displacement s(t) (m) from its pose height, and ṡ, s̈: back and forth in [−S/2, S/2]."""
    v, Ta, T = stroke_profile()
    n = np.floor(t / T)
    tau = t - n * T
    direction = np.where(n % 2 == 0, 1.0, -1.0)
    ramp_distance = v * Ta / 2
    k = math.pi / Ta
    # position along the stroke, from 0 to STROKE_M
    up = tau < Ta
    down = tau > T - Ta
    u = np.where(up, A_MAX / k * (tau - np.sin(k * tau) / k),
                 np.where(down, STROKE_M - A_MAX / k * ((T - tau) - np.sin(k * (T - tau)) / k),
                          ramp_distance + v * (tau - Ta)))
    du = np.where(up, A_MAX / k * (1 - np.cos(k * tau)),
                  np.where(down, A_MAX / k * (1 - np.cos(k * (T - tau))), v))
    ddu = np.where(up, A_MAX * np.sin(k * tau), np.where(down, -A_MAX * np.sin(k * (T - tau)), 0.0))
    s = np.where(direction > 0, -STROKE_M / 2 + u, STROKE_M / 2 - u)
    return s, direction * du, direction * ddu


def read_csv(path):
    with open(path) as f:
        names = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {n: data[:, i] for i, n in enumerate(names)}


def write_csv(path, columns):
    names = list(columns)
    np.savetxt(path, np.column_stack([columns[n] for n in names]), delimiter=",",
               header=",".join(names), comments="", fmt="%.10g")


def run(pkm, *args):
    r = subprocess.run([pkm, *args], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"reproduce-wang2016-currents: pkm {' '.join(args)} failed ({r.returncode}): {r.stderr.strip()}")


def simulate(pkm, robot, out, alpha_deg, moving):
    """Z3 motor torque over time when the sliders in `moving` (indices 0..2) reciprocate."""
    pose = os.path.join(out, "pose.csv")
    write_csv(pose, {"z": np.array([Z_M]), "alpha": np.array([math.radians(alpha_deg)]), "beta": np.array([0.0])})
    run(pkm, "ik", "--robot", robot, "--in", pose, "--out", pose + ".ik")
    ik = read_csv(pose + ".ik")
    h0 = [ik[f"h{i}"][0] for i in (1, 2, 3)]
    t = np.arange(0, round(DURATION_S * RATE_HZ) + 1) / RATE_HZ
    s, _, _ = offset(t)
    h = {f"h{i + 1}": h0[i] + (s if i in moving else 0.0 * s) for i in range(3)}
    hcsv = os.path.join(out, "h.csv")
    write_csv(hcsv, h)
    run(pkm, "fk", "--robot", robot, "--in", hcsv, "--out", hcsv + ".fk",
        "--guess", f"{Z_M},{math.radians(alpha_deg)},0")
    fk = read_csv(hcsv + ".fk")
    dt = 1 / RATE_HZ
    traj = {"t": t}
    for name in ("z", "alpha", "beta"):
        traj[name] = fk[name]
    for name in ("z", "alpha", "beta"):  # second-order central differences of the FK poses
        traj["d" + name] = np.gradient(fk[name], dt, edge_order=2)
    for name in ("z", "alpha", "beta"):
        traj["dd" + name] = np.gradient(traj["d" + name], dt, edge_order=2)
    tcsv = os.path.join(out, "traj.csv")
    write_csv(tcsv, traj)
    run(pkm, "id", "--robot", robot, "--in", tcsv, "--out", tcsv + ".id", "--friction", "off")
    tau3 = read_csv(tcsv + ".id")["tau3"]
    # The same poses at rest: the gravity (holding) part; tau3 − that is the inertial part.
    for name in ("z", "alpha", "beta"):
        traj["d" + name] = 0 * t
        traj["dd" + name] = 0 * t
    scsv = os.path.join(out, "static.csv")
    write_csv(scsv, traj)
    run(pkm, "id", "--robot", robot, "--in", scsv, "--out", scsv + ".id", "--friction", "off")
    tau3_static = read_csv(scsv + ".id")["tau3"]
    for f in (pose, pose + ".ik", hcsv, hcsv + ".fk", tcsv, tcsv + ".id", scsv, scsv + ".id"):
        os.remove(f)
    return {"t": t, **h, "z": fk["z"], "alpha": fk["alpha"], "beta": fk["beta"], "tau3": tau3,
            "tau3_static": tau3_static, "tau3_inertial": tau3 - tau3_static}


def main():
    repo = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--build", default=os.path.join(repo, "build"), help="build directory with apps/pkm")
    p.add_argument("--out", default=os.path.join(repo, "out", "wang2016-currents"), help="output directory")
    p.add_argument("--no-plot", action="store_true", help="skip the PNG (the fast path of the ctest)")
    a = p.parse_args()
    pkm = os.path.join(a.build, "apps", "pkm")
    if not os.access(pkm, os.X_OK):
        sys.exit(f"reproduce-wang2016-currents: {pkm} not built (cmake --build {a.build} --target pkm)")
    robot = os.path.join(repo, "config", "robots", "wang2016.yaml")
    os.makedirs(a.out, exist_ok=True)

    cases = {}
    for alpha in (0, 20):
        cases[(alpha, "exp1")] = simulate(pkm, robot, a.out, alpha, moving=(0, 1, 2))
        cases[(alpha, "exp2")] = simulate(pkm, robot, a.out, alpha, moving=(1, 2))
        # Not in the paper: Z3 alone, and Z3 with Z1 (Z2 held), the coupling Z1 → Z3 on its own.
        cases[(alpha, "z3")] = simulate(pkm, robot, a.out, alpha, moving=(2,))
        cases[(alpha, "z1z3")] = simulate(pkm, robot, a.out, alpha, moving=(0, 2))
    # K_t calibrated on experiment 1 at α = 0 (the paper's 3.13 A mean).
    kt = np.mean(np.abs(cases[(0, "exp1")]["tau3"])) / PAPER[0]["exp1"][0]
    lines = [f"# Wang 2016 §4 currents with pkm (scripts/reproduce-wang2016-currents.py)",
             f"stroke: cruise {stroke_profile()[0] * 1e3:.1f} mm/s, ramp {stroke_profile()[1] * 1e3:.1f} ms, "
             f"stroke {stroke_profile()[2]:.3f} s",
             f"K_t (calibrated: exp1, alpha 0, mean 3.13 A) = {kt:.3f} N.m/A"]
    for (alpha, exp), c in cases.items():
        c["I3"] = c["tau3"] / kt
        write_csv(os.path.join(a.out, f"alpha{alpha}-{exp}.csv"), c)
        i = np.abs(c["I3"])
        tau = np.abs(c["tau3"])
        tilt = np.degrees(np.max(np.abs(c["alpha"] - math.radians(alpha))))
        dyn = np.abs(c["tau3_inertial"])
        lines.append(f"alpha {alpha:2d} {exp}: tau3 mean {tau.mean():.3f} max {tau.max():.3f} N.m; "
                     f"I3 mean {i.mean():.2f} max {i.max():.2f} A"
                     + (f" (paper {PAPER[alpha][exp][0]:.2f}, {PAPER[alpha][exp][1]:.2f})" if exp in PAPER[alpha] else "")
                     + f"; max |alpha - alpha0| {tilt:.3f} deg, "
                     f"max |beta| {np.degrees(np.max(np.abs(c['beta']))):.3f} deg")
        lines.append(f"alpha {alpha:2d} {exp}: inertial part of tau3 mean {dyn.mean():.3f} max {dyn.max():.3f} N.m, "
                     f"gravity part {np.min(c['tau3_static']):.3f} .. {np.max(c['tau3_static']):.3f} N.m")
    for alpha in (0, 20):
        m1, x1 = np.mean(np.abs(cases[(alpha, "exp1")]["tau3"])), np.max(np.abs(cases[(alpha, "exp1")]["tau3"]))
        m2, x2 = np.mean(np.abs(cases[(alpha, "exp2")]["tau3"])), np.max(np.abs(cases[(alpha, "exp2")]["tau3"]))
        (pm1, px1), (pm2, px2) = PAPER[alpha]["exp1"], PAPER[alpha]["exp2"]
        lines.append(f"alpha {alpha:2d} exp2 vs exp1: mean {100 * (m2 / m1 - 1):+.1f} % (paper {100 * (pm2 / pm1 - 1):+.1f} %), "
                     f"max {100 * (x2 / x1 - 1):+.1f} % (paper {100 * (px2 / px1 - 1):+.1f} %)")
        d1, d2 = (np.abs(cases[(alpha, e)]["tau3_inertial"]) for e in ("exp1", "exp2"))
        lines.append(f"alpha {alpha:2d} exp2 vs exp1, inertial part only: mean {100 * (d2.mean() / d1.mean() - 1):+.1f} %, "
                     f"max {100 * (d2.max() / d1.max() - 1):+.1f} %")
        e1, e2 = (np.abs(cases[(alpha, e)]["tau3"]) for e in ("z3", "z1z3"))
        d1, d2 = (np.abs(cases[(alpha, e)]["tau3_inertial"]) for e in ("z3", "z1z3"))
        lines.append(f"alpha {alpha:2d} z1z3 vs z3 (not in the paper): mean {100 * (e2.mean() / e1.mean() - 1):+.1f} %, "
                     f"max {100 * (e2.max() / e1.max() - 1):+.1f} %; inertial part only: mean "
                     f"{100 * (d2.mean() / d1.mean() - 1):+.1f} %, max {100 * (d2.max() / d1.max() - 1):+.1f} %")
    text = "\n".join(lines) + "\n"
    with open(os.path.join(a.out, "summary.txt"), "w") as f:
        f.write(text)
    print(text, end="")

    if not a.no_plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, axes = plt.subplots(3, 1, figsize=(9, 9), sharex=True)
        for alpha in (0, 20):  # the two curves nearly coincide: their difference, in mA
            diff = cases[(alpha, "exp2")]["I3"] - cases[(alpha, "exp1")]["I3"]
            axes[2].plot(cases[(alpha, "exp1")]["t"], 1e3 * diff, label=f"α = {alpha}°", lw=0.9)
        axes[2].set_title("I3(exp. 2) − I3(exp. 1)")
        axes[2].set_ylabel("ΔI3 [mA]")
        axes[2].grid(True, alpha=0.3)
        axes[2].legend(loc="upper right", fontsize=8)
        for ax, alpha in zip(axes[:2], (0, 20)):
            for exp, label in (("exp1", "exp. 1: Z1, Z2, Z3 move"), ("exp2", "exp. 2: Z2, Z3 move, Z1 held")):  # Wang 2016 §4
                c = cases[(alpha, exp)]
                ax.plot(c["t"], c["I3"], label=label, lw=0.9)
            ax.set_title(f"axis Z3 current, α = {alpha}°, β = 0, Z = {Z_M} m (K_t = {kt:.2f} N·m/A, calibrated)")
            ax.set_ylabel("I3 [A]")
            ax.grid(True, alpha=0.3)
            ax.legend(loc="upper right", fontsize=8)
        axes[-1].set_xlabel("t [s]")
        fig.tight_layout()
        fig.savefig(os.path.join(a.out, "wang2016-currents.png"), dpi=110)
        print(f"reproduce-wang2016-currents: plot {os.path.join(a.out, 'wang2016-currents.png')}")


if __name__ == "__main__":
    main()
