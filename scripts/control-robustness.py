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

The whole matrix takes about 10 s (3 s runs at ~50x real time), so the ctest
`control_robustness` (label `control`) runs it as it is. --check exits 1 when an ordering claim the doc makes does not hold (the claims are
printed with the table). The joint PID is tuned here, honestly, before the
matrix: a grid over (kp, ki, kd) on the nominal condition, keeping the gains
with the smallest sum of the three axes' RMS errors in units of 1 um / 10 urad
among the runs that neither saturate nor stop (the grid and the winner are in
the doc). --identified: the robot file `pkm identify` wrote from a logged run
on the plant with friction (scripts/identified-model-in-the-loop.sh); without
it the condition "friction compensated" is left out.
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
        ("FL + SMC sign (paper), alpha-beta", SMC + "  boundary_layer: 0\n", "", False),
        ("FL + SMC sign (paper), observer", SMC + "  boundary_layer: 0\n", OBSERVER, True),
        ("FL + SMC boundary layer 0.01, observer", SMC + "  boundary_layer: 0.01\n", OBSERVER, True),
        ("FL + SMC boundary layer 0.01, c = 40, observer",
         SMC.replace("c: 10", "c: 40") + "  boundary_layer: 0.01\n", OBSERVER, True),
        ("computed torque, observer + disturbance compensation", CT + COMPENSATION, OBSERVER_D, True),
        ("FL + SMC boundary layer 0.01, c = 40, observer + disturbance compensation",
         SMC.replace("c: 10", "c: 40") + "  boundary_layer: 0.01\n" + COMPENSATION, OBSERVER_D, True),
    ]


# Conditions: (name, plant block lines, extra top-level text, controller robot, friction feed-forward,
# observer latency compensation).
def conditions(identified):
    out = [
        ("nominal", "", "", None, False, False),
        ("payload +30 % of the platform mass", "  mismatch: {platform_mass: 1.3}\n", "", None, False, False),
        ("inertia parameters +20 %", "  mismatch: {inertia: 1.2}\n", "", None, False, False),
        ("inertia parameters -20 %", "  mismatch: {inertia: 0.8}\n", "", None, False, False),
    ]
    if os.path.exists(FRICTION_ROBOT):
        out.append(("slider friction the controller does not know", "  robot: %s\n  friction: true\n" % FRICTION_ROBOT,
                    "", None, False, False))
    if identified:
        out.append(("friction compensated from the identified model",
                    "  robot: %s\n  friction: true\n" % FRICTION_ROBOT, "", identified, True, False))
    out += [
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
    return out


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
            "limits:\n  force_max: 1000\n%s") % (robot or ROBOT, duration, controller, ff, est, plant_lines, extra)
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
        if int(r["limit_flags"]) & SATURATED:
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


def score(m):
    return m["z_rms"] / 1e-6 + m["alpha_rms"] / 1e-5 + m["beta_rms"] / 1e-5


def tune_pid(pkm, workdir, duration):
    grid = list(itertools.product([2e4, 4e4, 8e4, 1.6e5], [1e5, 2e5, 4e5], [750, 1500, 3000]))
    best, results = None, []
    for kp, ki, kd in grid:
        name = "tune-%g-%g-%g" % (kp, ki, kd)
        _, block, _, _ = controllers((kp, ki, kd))[0]
        m = run(pkm, workdir, name, duration, block, "", "", "", None, False, False)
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

    print("tuning the joint PID on the nominal condition ...", file=sys.stderr)
    pid_gains, tuning = tune_pid(a.pkm, work, duration)
    rows = controllers(pid_gains)
    conds = conditions(a.identified)
    table = {}
    for ci, (cname, plant, extra, robot, ff, latency, *traj) in enumerate(conds):
        print("[%d/%d] %s" % (ci + 1, len(conds), cname), file=sys.stderr)
        for ri, (rname, block, est, _) in enumerate(rows):
            table[(cname, rname)] = run(a.pkm, work, "c%d-r%d" % (ci, ri), duration, block, est, plant, extra,
                                        robot, ff, latency, *traj)

    nominal = conds[0][0]
    pid, ct_ab, ct_mo, sign_ab, sign_mo, bl_mo, bl40_mo, ct_dc, bl40_dc = [r[0] for r in rows]
    T = lambda c, r: table[(c, r)]
    lat_off = "CAN path: one-period feedback latency only, observer without latency compensation"
    lat_on = "CAN path: one-period feedback latency only, observer with latency compensation"
    noise2 = "encoder noise 2 counts"
    payload = "payload +30 % of the platform mass"
    axes = ("z", "alpha", "beta")
    exp54 = "nominal, trajectory (54): alpha = (3 pi/180) t^2"
    exp55 = "nominal, trajectory (55)"
    claims = [
        ("nominal: computed torque with the observer beats the tuned joint PID on every axis, RMS and max",
         beats(T(nominal, ct_mo), T(nominal, pid))),
        ("nominal: FL + SMC (boundary layer, c = 40) with the observer beats the tuned joint PID on every axis, "
         "RMS and max", beats(T(nominal, bl40_mo), T(nominal, pid))),
        ("nominal: with the paper's c = 10, FL + SMC (boundary layer) with the observer beats the tuned joint PID "
         "on z (RMS and max) but not on alpha and beta (RMS): e decays as exp(-c t) on the surface, too slowly "
         "to leave the start transient before 0.5 s",
         T(nominal, bl_mo)["z_rms"] < T(nominal, pid)["z_rms"] and T(nominal, bl_mo)["z_max"] < T(nominal, pid)["z_max"]
         and T(nominal, bl_mo)["alpha_rms"] > T(nominal, pid)["alpha_rms"]
         and T(nominal, bl_mo)["beta_rms"] > T(nominal, pid)["beta_rms"]),
        ("nominal: the observer lowers the paper's FL + SMC z error (RMS) against the alpha-beta filter",
         T(nominal, sign_mo)["z_rms"] < T(nominal, sign_ab)["z_rms"]),
        ("nominal: the observer lowers computed torque's error on every axis (RMS) against the alpha-beta filter",
         all(T(nominal, ct_mo)[ax + "_rms"] < T(nominal, ct_ab)[ax + "_rms"] for ax in axes)),
        ("nominal: the boundary layer cuts the force chattering (RMS of dF) of the sign function by 10x or more",
         T(nominal, bl_mo)["dF_rms"] * 10 <= T(nominal, sign_mo)["dF_rms"]),
        ("encoder noise 2 counts: computed torque and FL + SMC (c = 40), both with the observer, still beat the "
         "tuned joint PID on every axis (RMS)",
         all(T(noise2, r)[ax + "_rms"] < T(noise2, pid)[ax + "_rms"] for r in (ct_mo, bl40_mo) for ax in axes)),
        ("one-period feedback latency: the observer's latency variant keeps computed torque within 1.2x of its "
         "nominal RMS on every axis; without it the z RMS is 10x the nominal or more",
         all(T(lat_on, ct_mo)[ax + "_rms"] <= 1.2 * T(nominal, ct_mo)[ax + "_rms"] for ax in axes)
         and T(lat_off, ct_mo)["z_rms"] >= 10 * T(nominal, ct_mo)["z_rms"]),
        ("payload +30 %: without disturbance compensation the tuned joint PID beats every model-based law on "
         "every axis (RMS): the linearisation cancels the wrong gravity, and the paper's eps = 1 m/s^2 is below "
         "the ~1.7 m/s^2 the missing mass asks",
         all(T(payload, pid)[ax + "_rms"] < T(payload, r)[ax + "_rms"]
             for r in (ct_ab, ct_mo, sign_ab, sign_mo, bl_mo, bl40_mo) for ax in axes)),
        ("payload +30 % and inertia +-20 %: with the observer's disturbance estimate compensated, computed torque "
         "beats the tuned joint PID on every axis, RMS and max",
         all(beats(T(c, ct_dc), T(c, pid)) for c in (payload, "inertia parameters +20 %",
                                                      "inertia parameters -20 %"))),
        ("nominal: disturbance compensation does not make computed torque worse on any axis (RMS)",
         all(T(nominal, ct_dc)[ax + "_rms"] <= T(nominal, ct_mo)[ax + "_rms"] for ax in axes)),
        ("trajectories (54) and (55): computed torque and FL + SMC (c = 40, boundary layer), with the observer "
         "and its disturbance estimate compensated, beat the tuned joint PID on every axis, RMS and max",
         all(beats(T(c, r), T(c, pid)) for c in (exp54, exp55) for r in (ct_dc, bl40_dc))),
        ("trajectory (55): computed torque and FL + SMC (c = 10 and c = 40, boundary layer) with the observer "
         "beat the tuned joint PID on every axis, RMS and max, without disturbance compensation too",
         all(beats(T(exp55, r), T(exp55, pid)) for r in (ct_mo, bl_mo, bl40_mo))),
        ("trajectory (54): without disturbance compensation the observer-based laws lose to the tuned joint PID "
         "on alpha (RMS): the model acceleration is held over the period while the pose moves (zero-order hold), "
         "a rate bias only the disturbance state removes",
         all(T(exp54, r)["alpha_rms"] > T(exp54, pid)["alpha_rms"] for r in (ct_mo, bl_mo, bl40_mo))),
        ("CAN path (permille torque and latency): computed torque with the observer's latency variant and "
         "disturbance compensation beats the tuned joint PID on every axis, RMS and max",
         beats(T("CAN path: permille torque, one-period feedback latency", ct_dc),
               T("CAN path: permille torque, one-period feedback latency", pid))),
        ("no run of a model-based law with the observer ends in a safe stop",
         not any(T(c[0], r)["stopped"] for c in conds for r in (ct_mo, bl_mo, bl40_mo, ct_dc, bl40_dc))),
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
    lines.append("Joint PID tuning (nominal condition, %d grid points kp x ki x kd = {2e4, 4e4, 8e4, 1.6e5} N/m x "
                 "{1e5, 2e5, 4e5} N/(m s) x {750, 1500, 3000} N s/m, gravity feed-forward, derivative filter 1 ms; "
                 "score = z RMS / 1 um + alpha RMS / 10 urad + beta RMS / 10 urad over the runs that neither "
                 "saturate nor stop): kp = %g, ki = %g, kd = %g (score %.3g; %d of %d grid points stable and "
                 "unsaturated).\n" % (len(tuning), pid_gains[0], pid_gains[1], pid_gains[2],
                                       score([m for g, m, ok in tuning if g == pid_gains][0]),
                                       sum(1 for _, _, ok in tuning if ok), len(tuning)))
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
