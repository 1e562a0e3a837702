#!/usr/bin/env python3
"""The control robustness matrix (docs/results/control-robustness.md).

Every controller x condition on huang2025, trajectory (52) started on the
reference (z = 0, alpha = 0, beta = 45 deg, at rest), through `pkm run`
(lock-step, RK4 plant). The error is the plant's truth minus the reference,
measured after 0.5 s (the start transient: the reference starts with
alpha' = pi/18 rad/s, the plant at rest). Per run: RMS and max error per axis,
peak |F|, RMS of the force change between cycles (chattering), the cycles
with a saturated force, and whether the run ended in a safe stop.

    scripts/control-robustness.py --pkm build-ci/apps/pkm [--out docs/results/control-robustness.md]
                                  [--check] [--identified ROBOT.yaml]

The whole matrix takes about 20 s (3 s runs at ~50x real time, and the
identification), so the ctest `control_robustness` (label `control`) runs it
as it is. --check exits 1 when an ordering claim the doc makes does not hold
(the claims are printed with the table). The joint PID is tuned here, honestly, before the
matrix: a grid over (kp, ki, kd) on the nominal condition, keeping the gains
with the smallest sum of the three axes' RMS errors in units of 1 um / 10 urad
among the runs that neither saturate nor stop (the grid and the winner are in
the doc). The condition "slider friction compensated from the identified
model" runs the controller on a robot file identified here from a logged run
on the friction plant (pkm excite -> pkm run -> pkm identify, 10 s;
scripts/identified-model-in-the-loop.sh is the same workflow on a plant with a
payload too); --identified FILE uses a file identified before instead.
"""
import argparse
import csv
import itertools
import math
import os
import subprocess
import sys
import tempfile

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ROBOT = os.path.join(REPO, "config", "robots", "huang2025.yaml")
FRICTION_ROBOT = os.path.join(REPO, "config", "robots", "huang2025-friction.yaml")
T_FROM = 0.5
SATURATED = 1  # kLimitSaturated (include/pkm/control/actuator_limits.hpp)
FORCE_MAX_N = 1000.0  # limits.force_max of every run

# Controller rows: (name, controller block, estimator block). Gains: Huang 2025
# §4.2 for the sliding mode (c = 10, eps = kappa = 1), the shipped computed-torque
# runs (kp = 2500 1/s^2, kd = 100 1/s, config/runs/huang2025-exp54.yaml).
SMC = "  type: sliding_mode\n  c: 10\n  epsilon: 1\n  kappa: 1\n"
CT = "  type: computed_torque\n  kp: 2500\n  kd: 100\n"
OBSERVER = "estimator: {type: model_observer, bandwidth: 300%s}\n"
OBSERVER_D = "estimator: {type: model_observer, bandwidth: 300, disturbance: true%s}\n"
COMPENSATION = "  disturbance_compensation: true\n"


def controllers(pid_gains):
    kp, ki, kd = pid_gains
    pid = ("  type: joint_pid\n  kp: %g\n  ki: %g\n  kd: %g\n  derivative_filter: 0.001\n"
           "  output_limit: 1000\n  gravity_feedforward: true\n" % (kp, ki, kd))
    return [
        ("joint PID (tuned), alpha-beta", pid, "", False),
        ("computed torque, alpha-beta", CT, "", False),
        ("computed torque, observer", CT, OBSERVER, True),
        ("computed torque, observer + disturbance compensation", CT + COMPENSATION, OBSERVER_D, True),
        ("FL + SMC sign (paper), alpha-beta", SMC + "  boundary_layer: 0\n", "", False),
        ("FL + SMC sign (paper), observer", SMC + "  boundary_layer: 0\n", OBSERVER, True),
        ("FL + SMC boundary layer 0.01, observer", SMC + "  boundary_layer: 0.01\n", OBSERVER, True),
        ("FL + SMC boundary layer 0.01, observer + disturbance compensation",
         SMC + "  boundary_layer: 0.01\n" + COMPENSATION, OBSERVER_D, True),
        ("FL + SMC boundary layer 0.01, c = 40, observer + disturbance compensation",
         SMC.replace("c: 10", "c: 40") + "  boundary_layer: 0.01\n" + COMPENSATION, OBSERVER_D, True),
    ]


# Conditions: (name, plant block lines, extra top-level text, controller robot, friction feed-forward,
# observer latency compensation).
def conditions(identified):
    return [
        ("nominal", "", "", None, False, False),
        ("payload +30 % of the platform mass", "  mismatch: {platform_mass: 1.3}\n", "", None, False, False),
        ("inertia parameters +20 %", "  mismatch: {inertia: 1.2}\n", "", None, False, False),
        ("inertia parameters -20 %", "  mismatch: {inertia: 0.8}\n", "", None, False, False),
        ("slider friction the controller does not know", "  robot: %s\n  friction: true\n" % FRICTION_ROBOT,
         "", None, False, False),
        ("slider friction compensated from the identified model",
         "  robot: %s\n  friction: true\n" % FRICTION_ROBOT, "", identified, True, False),
        ("encoder noise 0.5 counts", "  encoder_noise: 0.5\n", "", None, False, False),
        ("encoder noise 2 counts", "  encoder_noise: 2\n", "", None, False, False),
        ("CAN path: permille torque, one-period feedback latency",
         "  drive_path: {permille_torque: true, feedback_latency: true}\n", "", None, False, True),
        ("CAN path: permille torque only", "  drive_path: {permille_torque: true}\n", "", None, False, False),
        ("CAN path: one-period feedback latency only, observer without latency compensation",
         "  drive_path: {feedback_latency: true}\n", "", None, False, False),
        ("CAN path: one-period feedback latency only, observer with latency compensation",
         "  drive_path: {feedback_latency: true}\n", "", None, False, True),
        ("one skipped cycle in 100", "", "timing: {inject_overrun_every: 100}\n", None, False, False),
        ("nominal, trajectory (54): alpha = (3 pi/180) t^2", "", "", None, False, False, "54"),
        ("nominal, trajectory (55)", "", "", None, False, False, "55"),
    ]


# Trajectories: (52) started on the reference; (54) and (55) start at rest at the home pose, as their
# references do (Huang 2025 §5).
TRAJECTORIES = {
    "52": ("huang2025_smc", "{z: 0.0, alpha_deg: 0, beta_deg: 45}"),
    "54": ("huang2025_exp54", "{z: 0.0, alpha_deg: 0, beta_deg: 0}"),
    "55": ("huang2025_exp55", "{z: 0.0, alpha_deg: 0, beta_deg: 0}"),
}


def run_file(path, duration, controller, estimator, plant_lines, extra, robot, friction_ff, latency, traj="52"):
    est = estimator % (", latency_periods: 1" if latency else "") if estimator else ""
    ff = "  friction_feedforward: true\n" if friction_ff else ""
    kind, pose = TRAJECTORIES[traj]
    text = ("robot: %s\nduration: %g\nrate: 1000\n"
            "initial_pose: " + pose + "\n"
            "trajectory: {type: " + kind + "}\n"
            "controller:\n%s%s%s"
            "plant:\n  method: ode\n%s"
            "limits:\n  force_max: %g\n%s") % (robot or ROBOT, duration, controller, ff, est, plant_lines, FORCE_MAX_N, extra)
    with open(path, "w") as f:
        f.write(text)


def evaluate(csv_path, returncode):
    rows = list(csv.DictReader(open(csv_path)))
    err = {"z": [], "alpha": [], "beta": []}
    forces, sat = [], 0
    stopped = returncode != 0
    for r in rows:
        if int(r["stop_reason"]) != 0:
            stopped = True
        if float(r["t"]) <= T_FROM:
            continue
        for ax in err:
            err[ax].append(float(r[ax + "_true"]) - float(r[ax + "_ref"]))
        forces.append([float(r["F%d" % i]) for i in (1, 2, 3)])
        # Saturated: the limiter clamped (limit_flags), or a law's own output clamp sits at the limit.
        if int(r["limit_flags"]) & SATURATED or max(abs(x) for x in forces[-1]) >= FORCE_MAX_N - 1e-6:
            sat += 1
    m = {"stopped": stopped, "saturated": sat}
    for ax, v in err.items():
        finite = [x for x in v if math.isfinite(x)]
        m[ax + "_rms"] = math.sqrt(sum(x * x for x in finite) / len(finite)) if finite else math.inf
        m[ax + "_max"] = max((abs(x) for x in finite), default=math.inf)
    m["F_peak"] = max((abs(x) for f in forces for x in f), default=0.0)
    d = [forces[k][i] - forces[k - 1][i] for k in range(1, len(forces)) for i in range(3)]
    m["dF_rms"] = math.sqrt(sum(x * x for x in d) / len(d)) if d else 0.0
    return m


def run(pkm, workdir, name, duration, controller, estimator, plant, extra, robot, ff, latency, traj="52"):
    y = os.path.join(workdir, name + ".yaml")
    c = os.path.join(workdir, name + ".csv")
    run_file(y, duration, controller, estimator, plant, extra, robot, ff, latency, traj)
    p = subprocess.run([pkm, "run", "--config", y, "--out", c], capture_output=True, text=True)
    if p.returncode not in (0, 1):
        sys.exit("control-robustness: pkm run failed on %s:\n%s" % (y, p.stderr))
    return evaluate(c, p.returncode)


def identify_friction_plant(pkm, workdir, duration=10.0):
    """The identified model of the friction plant: `pkm excite` -> a logged `pkm run` of
    config/runs/huang2025-excite.yaml on huang2025-friction -> `pkm identify` (slider
    Coulomb + viscous, the plant's law) from huang2025.yaml (docs/identification.md §8)."""
    excite_csv = os.path.join(workdir, "huang2025-excite.csv")
    steps = [[pkm, "excite", "--robot", ROBOT, "--duration", "%g" % duration, "--period", "10",
              "--iterations", "100", "--seed", "1", "--out", excite_csv]]
    run_yaml = os.path.join(workdir, "excite-friction.yaml")
    with open(os.path.join(REPO, "config", "runs", "huang2025-excite.yaml")) as f:
        text = f.read()
    text = text.replace("robot: huang2025\n", "robot: %s\n" % ROBOT, 1)
    text = text.replace("  robot: huang2025-actual", "  robot: %s" % FRICTION_ROBOT)
    text = text.replace("file: huang2025-excite.csv", "file: %s" % excite_csv)
    with open(run_yaml, "w") as f:
        f.write(text)
    log = os.path.join(workdir, "excite-friction-log.csv")
    identified = os.path.join(workdir, "huang2025-friction-identified.yaml")
    steps.append([pkm, "run", "--config", run_yaml, "--duration", "%g" % duration, "--out", log])
    steps.append([pkm, "identify", "--robot", ROBOT, "--log", log, "--friction", "viscous", "--out", identified])
    for cmd in steps:
        p = subprocess.run(cmd, capture_output=True, text=True)
        if p.returncode != 0:
            sys.exit("control-robustness: %s failed (exit %d):\n%s" % (" ".join(cmd[:2]), p.returncode, p.stderr))
    return identified


def score(m):
    return m["z_rms"] / 1e-6 + m["alpha_rms"] / 1e-5 + m["beta_rms"] / 1e-5


KP_GRID = [1e4, 2e4, 4e4, 8e4, 1.6e5, 3.2e5, 6.4e5, 1.28e6]  # N/m
KI_GRID = [0, 1.25e4, 5e4, 2e5, 8e5, 3.2e6, 1.28e7, 5.12e7]  # N/(m s)
KD_GRID = [94, 188, 375, 750, 1500, 3000, 6000]  # N s/m


def tune_pid(pkm, workdir, duration, plant="", tag="nominal"):
    grid = list(itertools.product(KP_GRID, KI_GRID, KD_GRID))
    best, results = None, []
    for kp, ki, kd in grid:
        name = "tune-%s-%g-%g-%g" % (tag, kp, ki, kd)
        _, block, _, _ = controllers((kp, ki, kd))[0]
        m = run(pkm, workdir, name, duration, block, "", plant, "", None, False, False)
        ok = not m["stopped"] and m["saturated"] == 0
        results.append(((kp, ki, kd), m, ok))
        if ok and (best is None or score(m) < score(best[1])):
            best = ((kp, ki, kd), m)
    return best[0], results


def fmt(m):
    if m["stopped"]:
        stop = "yes"
    else:
        stop = "no"
    return ("| %.3g | %.3g | %.3g | %.3g | %.3g | %.3g | %.1f | %.3g | %d | %s |" % (
        m["z_rms"] * 1e6, m["z_max"] * 1e6, m["alpha_rms"] * 1e6, m["alpha_max"] * 1e6,
        m["beta_rms"] * 1e6, m["beta_max"] * 1e6, m["F_peak"], m["dF_rms"], m["saturated"], stop))


def beats(a, b):
    """a beats b on every axis, RMS and max."""
    return all(a[ax + k] < b[ax + k] for ax in ("z", "alpha", "beta") for k in ("_rms", "_max"))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--pkm", required=True, help="the pkm binary (e.g. build-ci/apps/pkm)")
    ap.add_argument("--out", help="markdown table (default: print only)")
    ap.add_argument("--check", action="store_true", help="exit 1 when a claim fails")
    ap.add_argument("--identified", help="identified robot file for the friction-compensated condition")
    a = ap.parse_args()
    duration = 3.0
    work = tempfile.mkdtemp(prefix="pkm-robustness-")

    identified = a.identified
    if identified is None:
        print("identifying the friction plant (pkm excite, pkm run, pkm identify) ...", file=sys.stderr)
        identified = identify_friction_plant(a.pkm, work)
    print("tuning the joint PID on the nominal condition ...", file=sys.stderr)
    pid_gains, tuning = tune_pid(a.pkm, work, duration)
    # A machine on a CAN bus has its PDO latency: its PID is tuned there (on the latency alone,
    # without the permille rounding, which the integral absorbs).
    print("tuning the joint PID with the one-period feedback latency ...", file=sys.stderr)
    pid_can, tuning_can = tune_pid(a.pkm, work, duration, "  drive_path: {feedback_latency: true}\n", "can")
    rows = controllers(pid_gains)
    rows_can = controllers(pid_can)
    conds = conditions(identified)
    table = {}
    for ci, (cname, plant, extra, robot, ff, latency, *traj) in enumerate(conds):
        print("[%d/%d] %s" % (ci + 1, len(conds), cname), file=sys.stderr)
        on_can = "feedback_latency: true" in plant
        for ri, (rname, block, est, _) in enumerate(rows):
            if on_can and ri == 0:
                block = rows_can[0][1]
            table[(cname, rname)] = run(a.pkm, work, "c%d-r%d" % (ci, ri), duration, block, est, plant, extra,
                                        robot, ff, latency, *traj)

    nominal = conds[0][0]
    pid, ct_ab, ct_mo, ct_dc, sign_ab, sign_mo, bl_mo, bl_dc, bl40_dc = [r[0] for r in rows]
    T = lambda c, r: table[(c, r)]
    lat_off = "CAN path: one-period feedback latency only, observer without latency compensation"
    lat_on = "CAN path: one-period feedback latency only, observer with latency compensation"
    noise2 = "encoder noise 2 counts"
    payload = "payload +30 % of the platform mass"
    axes = ("z", "alpha", "beta")
    exp54 = "nominal, trajectory (54): alpha = (3 pi/180) t^2"
    friction = "slider friction the controller does not know"
    friction_id = "slider friction compensated from the identified model"
    can = "CAN path: permille torque, one-period feedback latency"
    exp55 = "nominal, trajectory (55)"
    model_laws = (ct_mo, ct_dc, bl_mo, bl_dc, bl40_dc)
    claims = [
        ("nominal: computed torque with the observer and disturbance compensation beats the tuned joint PID on "
         "every axis, RMS and max", beats(T(nominal, ct_dc), T(nominal, pid))),
        ("nominal: FL + SMC (boundary layer, c = 40) with the observer and disturbance compensation beats the tuned "
         "joint PID on every axis, RMS and max", beats(T(nominal, bl40_dc), T(nominal, pid))),
        ("nominal: with the paper's c = 10, FL + SMC does not beat the tuned joint PID on alpha (RMS), with or "
         "without disturbance compensation: on the surface e decays as exp(-c t), too slowly to leave the start "
         "transient (alpha' = pi/18 rad/s at t = 0, the plant at rest) before 0.5 s",
         all(T(nominal, r)["alpha_rms"] > T(nominal, pid)["alpha_rms"] for r in (bl_mo, bl_dc))),
        ("nominal: the observer lowers the paper's FL + SMC z error (RMS) against the alpha-beta filter",
         T(nominal, sign_mo)["z_rms"] < T(nominal, sign_ab)["z_rms"]),
        ("nominal: the observer lowers computed torque's error on every axis (RMS) against the alpha-beta filter",
         all(T(nominal, ct_mo)[ax + "_rms"] < T(nominal, ct_ab)[ax + "_rms"] for ax in axes)),
        ("nominal: disturbance compensation lowers computed torque's error on every axis (RMS): it also removes "
         "the zero-order hold's rate bias",
         all(T(nominal, ct_dc)[ax + "_rms"] < T(nominal, ct_mo)[ax + "_rms"] for ax in axes)),
        ("nominal: the boundary layer cuts the force chattering (RMS of dF) of the sign function by 10x or more",
         T(nominal, bl_mo)["dF_rms"] * 10 <= T(nominal, sign_mo)["dF_rms"]),
        ("payload +30 %: without disturbance compensation the tuned joint PID beats every model-based law on "
         "every axis (RMS): the linearisation cancels the wrong gravity, and the paper's eps = 1 m/s^2 is below "
         "the ~1.7 m/s^2 the missing mass asks",
         all(T(payload, pid)[ax + "_rms"] < T(payload, r)[ax + "_rms"]
             for r in (ct_ab, ct_mo, sign_ab, sign_mo, bl_mo) for ax in axes)),
        ("payload +30 %, inertia +-20 %, encoder noise 0.5 and 2 counts, one skipped cycle in 100, trajectories "
         "(54) and (55): computed torque with the observer and disturbance compensation beats the tuned joint PID "
         "on every axis, RMS and max",
         all(beats(T(c, ct_dc), T(c, pid)) for c in (payload, "inertia parameters +20 %", "inertia parameters -20 %",
                                                      "encoder noise 0.5 counts", noise2,
                                                      "one skipped cycle in 100", exp54, exp55))),
        ("unknown slider friction: the tuned joint PID (its integral) beats every model-based law on z (RMS); "
         "disturbance compensation cuts computed torque's z RMS by 100x or more, but a Coulomb force that flips "
         "with the rate is faster than the observer's disturbance state",
         all(T(friction, pid)["z_rms"] < T(friction, r)["z_rms"] for r in model_laws)
         and 100 * T(friction, ct_dc)["z_rms"] <= T(friction, ct_mo)["z_rms"]),
        ("slider friction from the identified model: its friction feed-forward lowers the error of computed "
         "torque on every axis (RMS) against the unknown-friction runs, with and without disturbance compensation",
         all(T(friction_id, r)[ax + "_rms"] < T(friction, r)[ax + "_rms"] for r in (ct_mo, ct_dc) for ax in axes)),
        ("slider friction from the identified model: FL + SMC (c = 40) with the observer and disturbance "
         "compensation beats the tuned joint PID on every axis, RMS and max",
         beats(T(friction_id, bl40_dc), T(friction_id, pid))),
        ("one-period feedback latency: the observer's latency variant keeps computed torque within 1.2x of its "
         "nominal RMS on every axis; without it the z RMS is 10x the nominal or more",
         all(T(lat_on, ct_mo)[ax + "_rms"] <= 1.2 * T(nominal, ct_mo)[ax + "_rms"] for ax in axes)
         and T(lat_off, ct_mo)["z_rms"] >= 10 * T(nominal, ct_mo)["z_rms"]),
        ("CAN path (permille torque and latency): computed torque with the observer's latency variant and "
         "disturbance compensation beats the joint PID tuned for the latency on every axis, RMS and max",
         beats(T(can, ct_dc), T(can, pid))),
        ("no run of a model-based law with disturbance compensation ends in a safe stop; without it, FL + SMC "
         "under the unknown slider friction drifts until forward kinematics fails and the loop stops safely",
         not any(T(c[0], r)["stopped"] for c in conds for r in (ct_dc, bl_dc, bl40_dc))
         and T(friction, bl_mo)["stopped"]),
    ]

    lines = []
    lines.append("# Control robustness matrix (huang2025, trajectory (52))\n")
    lines.append("Generated by `scripts/control-robustness.py --pkm build-ci/apps/pkm --out "
                 "docs/results/control-robustness.md`; do not edit by hand. Each run: `pkm run`, lock-step, "
                 "RK4 plant, %g s, started on the reference (z = 0, alpha = 0, beta = 45 deg, at rest); errors "
                 "are the plant's truth minus the reference after %.1f s, in um (z) and urad (alpha, beta). "
                 "dF: RMS of the force change between cycles (N), the chattering. Sat.: cycles with a saturated "
                 "force (|F| = 1000 N). Controllers and conditions: docs/control.md, \"Robustness matrix\".\n"
                 % (duration, T_FROM))
    def tuning_line(where, gains, results):
        edge = [name for name, grid, v in (("kp", KP_GRID, gains[0]), ("ki", KI_GRID, gains[1]),
                                            ("kd", KD_GRID, gains[2])) if v in (grid[0], grid[-1])]
        return ("- %s: kp = %g N/m, ki = %g N/(m s), kd = %g N s/m (score %.3g; %d of %d grid points stable and "
                "unsaturated%s)" % (where, gains[0], gains[1], gains[2],
                                    score([m for g, m, ok in results if g == gains][0]),
                                    sum(1 for _, _, ok in results if ok), len(results),
                                    "; at the grid's edge in " + ", ".join(edge) if edge else "; inside the grid"))
    lines.append("Joint PID tuning: a grid kp x ki x kd = {%s} N/m x {%s} N/(m s) x {%s} N s/m (%d points), "
                 "gravity feed-forward, derivative filter 1 ms, output clamp at the force limit; score = z RMS / "
                 "1 um + alpha RMS / 10 urad + beta RMS / 10 urad, over the runs that neither saturate nor stop. "
                 "Tuned on the nominal condition for every simulated condition, and again with the one-period "
                 "feedback latency for the CAN-path conditions with latency (where the nominal gains are "
                 "unstable):\n" % (", ".join("%g" % x for x in KP_GRID), ", ".join("%g" % x for x in KI_GRID),
                                   ", ".join("%g" % x for x in KD_GRID), len(tuning)))
    lines.append(tuning_line("nominal", pid_gains, tuning))
    lines.append(tuning_line("with the feedback latency", pid_can, tuning_can) + "\n")
    header = ("| controller | z RMS | z max | alpha RMS | alpha max | beta RMS | beta max | peak F (N) | dF (N) "
              "| sat. | safe stop |\n|---|---|---|---|---|---|---|---|---|---|---|")
    for cname, *_ in conds:
        lines.append("\n## %s\n" % cname)
        lines.append(header)
        for rname, *_ in rows:
            lines.append("| %s %s" % (rname, fmt(T(cname, rname))))
    lines.append("\n## Claims (asserted by the ctest `control_robustness`)\n")
    for text, ok in claims:
        lines.append("- %s: **%s**" % (text, "holds" if ok else "FAILS"))
    doc = "\n".join(lines) + "\n"
    if a.out:
        with open(a.out, "w") as f:
            f.write(doc)
    print(doc)
    failed = [t for t, ok in claims if not ok]
    if a.check and failed:
        print("control-robustness: %d claim(s) fail:\n  %s" % (len(failed), "\n  ".join(failed)), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
