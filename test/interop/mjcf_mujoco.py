#!/usr/bin/env python3
"""Interop test of `pkm mjcf` (ctest label `interop`; docs/robot-format.md §MJCF
export, docs/results/huang2025-mujoco.md): MuJoCo (PyPI `mujoco`) as an
independent multibody formulation of the same robot.

* Load: for every shipped prs3 robot the MJCF loads; bodies, joints (the three
  sliders the only slide joints, in leg order), connects, motors, masses, rod
  inertia, rotor armature and gravity as the robot file says.
* Assembled hold: qpos from `pkm ik` at the home pose closes both connects and
  puts the platform at pkm ik's pose; under gravity, with the motors at the
  holding forces of `pkm id`, the platform stays put for 1 s at the file's
  (MuJoCo's default) solver settings: the loops open by no more than MuJoCo's
  soft-constraint sag allows (below), the platform moves by no more than that
  opening.
* Huang 2025 eq. (33) (Fig. 4-5): the slider forces that `pkm sim` integrates
  (a t,F1,F2,F3 table every 1 ms, linearly interpolated, a continuous function
  of time inside the integrator), applied as ctrl at each MuJoCo step (the
  table at the step's midpoint), 3 s from rest at z = alpha = beta = 0; the
  platform (z, alpha, beta) against `pkm sim --out`, at the default and at a
  stiff setting.

Bounds (all derived, docs/results/huang2025-mujoco.md):
* MuJoCo's connect is a soft constraint: held by a constraint force that
  needs an acceleration a0 cancelled, it opens at rest by about
  r = (1 - d) / d^2 * (d_max * timeconst * dampratio)^2 * |a0| (MuJoCo's
  solref/solimp model: k = d / (d_max tc zeta)^2, regularisation
  R = (1 - d) / d * A, r = R f / k with A f = a0). With |a0| of the order of
  g, OPENING_MARGIN = 3 on that scale (measured 1.1 to 1.6 times it).
* Stiff setting: MuJoCo's first-order integrator lags the continuous solution
  by about half a step, so |delta q| ~ |qdot| dt / 2 (measured: halving dt
  halves the error). Asserted: |delta q| <= LAG_MARGIN * max|qdot| * dt / 2
  with LAG_MARGIN = 2, qdot from our trajectory; plus the loop opening for z.
  Measured by perturbing MuJoCo's model: 1e-3 more platform inertia moves
  alpha by 1.9e-6 rad (5 times the bound), 1e-5 more platform mass z by
  2.3e-4 m.

usage: mjcf_mujoco.py PKM SOURCE_DIR WORK_DIR
"""
import csv
import math
import pathlib
import re
import subprocess
import sys
import time

import mujoco
import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from urdf_interop import expected_bodies, read_yaml, rotation  # noqa: E402

MASS_TOL = 1e-12            # kg, kg m²: the values are printed to round-trip exactly
NEGLIGIBLE_INERTIA = 1e-12  # kg m², docs/robot-format.md §Negligible inertia
ASSEMBLY_TOL = 1e-12        # m: loop opening at the assembled start (rounding of the kinematics)
POSE_TOL = 1e-9             # m, rotation entries: MuJoCo's platform pose vs pkm ik's
OPENING_MARGIN = 3.0        # on MuJoCo's static sag scale (see above)
LAG_MARGIN = 2.0            # on the half-step lag of the stiff run (see above)
HOLD_S = 1.0                # s of the static hold
SETTLED_FRACTION = 1e-3     # of the opening bound: the platform's motion in the hold's second half
EQ33_S = 3.0                # s, Huang 2025 Fig. 4-5
PERIOD_S = 1e-3             # the force table's step and pkm sim's output period
# The stiff setting: ten times smaller step, the smallest time constant MuJoCo
# advises (2 steps), impedance 0.99..0.999, implicitfast.
STIFF_TIMESTEP = 1e-5
STIFF_SOLREF = (2 * STIFF_TIMESTEP, 1.0)
STIFF_SOLIMP = (0.99, 0.999, 0.001, 0.5, 2.0)

failures = []


def check(condition, message):
    if not condition:
        failures.append(message)
        print("FAIL:", message)
    return condition


def run(*args):
    return subprocess.run(args, check=True, capture_output=True, text=True).stdout


def name_of(model, kind, index):
    return mujoco.mj_id2name(model, kind, index)


def check_load(name, robot_path, xml, e):
    """The contract's names, and the robot file's masses, inertia and gravity."""
    model = mujoco.MjModel.from_xml_path(str(xml))
    robot = read_yaml(robot_path)
    bodies = [name_of(model, mujoco.mjtObj.mjOBJ_BODY, b) for b in range(model.nbody)]
    expected = ["world", "base"] + [f"{k}_{i}" for i in (1, 2, 3) for k in ("slider", "rod")] + ["platform"]
    if e["payload_mass"]:
        expected.append("payload")
    check(sorted(bodies) == sorted(expected), f"{name}: bodies {bodies}")
    types = {name_of(model, mujoco.mjtObj.mjOBJ_JOINT, j): model.jnt_type[j] for j in range(model.njnt)}
    slides = [j for j, t in types.items() if t == mujoco.mjtJoint.mjJNT_SLIDE]
    check(slides == ["slider_1", "slider_2", "slider_3"], f"{name}: slide joints {slides} (in joint order)")
    hinges = [j for j, t in types.items() if t == mujoco.mjtJoint.mjJNT_HINGE]
    check(hinges == ["rod_1", "rod_2", "rod_3"], f"{name}: hinge joints {hinges}")
    balls = [j for j, t in types.items() if t == mujoco.mjtJoint.mjJNT_BALL]
    check(balls == ["leg_1_sphere"] and model.njnt == 7, f"{name}: ball joints {balls}, {model.njnt} joints")
    check(model.jnt_bodyid[model.joint("leg_1_sphere").id] == model.body("platform").id,
          f"{name}: the ball joint does not move the platform")
    for i in (1, 2, 3):
        check(np.allclose(model.jnt_axis[model.joint(f"slider_{i}").id], [0, 0, 1], atol=0),
              f"{name}: slider_{i} axis {model.jnt_axis[model.joint(f'slider_{i}').id]}")
    # Loop closures: legs 2 and 3, rod tip on the platform joint.
    check(model.neq == 2 and all(model.eq_type[k] == mujoco.mjtEq.mjEQ_CONNECT for k in range(model.neq)),
          f"{name}: {model.neq} equality constraints, expected 2 connects")
    for k in range(model.neq):
        check(model.eq_objtype[k] == mujoco.mjtObj.mjOBJ_SITE, f"{name}: connect {k} is not between sites")
        pair = (name_of(model, mujoco.mjtObj.mjOBJ_SITE, model.eq_obj1id[k]),
                name_of(model, mujoco.mjtObj.mjOBJ_SITE, model.eq_obj2id[k]))
        check(pair == (f"rod_{k + 2}_tip", f"platform_joint_{k + 2}"), f"{name}: connect {k} joins {pair}")
    # Motors: force along +Z on each slider, in leg order.
    force_max = float(robot.get("limits", {}).get("force_max", "inf"))
    check(model.nu == 3, f"{name}: {model.nu} actuators")
    for a in range(model.nu):
        joint = name_of(model, mujoco.mjtObj.mjOBJ_JOINT, model.actuator_trnid[a, 0])
        check(joint == f"slider_{a + 1}" and model.actuator_gear[a, 0] == 1,
              f"{name}: actuator {a} drives {joint} with gear {model.actuator_gear[a, 0]}")
        limited = bool(model.actuator_ctrllimited[a])
        check(limited == math.isfinite(force_max) and
              (not limited or np.array_equal(model.actuator_ctrlrange[a], [-force_max, force_max])),
              f"{name}: actuator {a} ctrlrange {model.actuator_ctrlrange[a]} (limited {limited}), "
              f"force_max {force_max}")
    # Masses, rod inertia (about the COM, rod frame), armature, gravity.
    masses = {"platform": e["platform_mass"], "payload": e["payload_mass"]}
    for i in (1, 2, 3):
        masses[f"slider_{i}"] = e["slider_mass"]
        masses[f"rod_{i}"] = e["rod_mass"]
    for body in bodies[2:]:
        check(abs(model.body(body).mass[0] - masses[body]) <= MASS_TOL,
              f"{name}: body {body} mass {model.body(body).mass[0]}, expected {masses[body]}")
    total = 3 * (e["slider_mass"] + e["rod_mass"]) + e["platform_mass"] + e["payload_mass"]
    check(abs(mujoco.mj_getTotalmass(model) - total) <= 1e-11, f"{name}: total mass {mujoco.mj_getTotalmass(model)}")
    rod = model.body("rod_2")
    R = np.zeros(9)
    mujoco.mju_quat2Mat(R, rod.iquat)
    R = R.reshape(3, 3)
    inertia = R @ np.diag(rod.inertia) @ R.T
    want = e["rod_inertia"].copy()
    want[0, 0] = max(want[0, 0], NEGLIGIBLE_INERTIA)
    check(np.abs(inertia - want).max() <= 1e-12 * (1 + np.abs(want).max()) and
          np.allclose(rod.ipos, [e["rod_com"], 0, 0], rtol=0, atol=1e-15),
          f"{name}: rod inertia {inertia.tolist()} at {rod.ipos}, expected {want.tolist()} at {e['rod_com']}")
    actuator = robot.get("actuator", {})
    rotor = float(actuator.get("rotor_inertia", "0"))
    lead = float(actuator.get("screw_lead", "0.005"))
    armature = rotor * (2 * math.pi / lead) ** 2  # docs/dynamics.md §1
    for i in (1, 2, 3):
        got = model.dof_armature[model.jnt_dofadr[model.joint(f"slider_{i}").id]]
        check(abs(got - armature) <= 1e-12 * (1 + armature), f"{name}: slider_{i} armature {got}, expected {armature}")
    gravity = np.array([float(v) for v in robot["gravity"].strip("[] ").split(",")])
    check(np.array_equal(model.opt.gravity, gravity), f"{name}: gravity {model.opt.gravity}, expected {gravity}")
    return model


def assemble(model, data, row, chart):
    """qpos for pkm ik's row (sliders, rod angles, the ball joint), at rest."""
    p = np.array([float(row[k]) for k in ("x", "y", "z")])
    R_WP = rotation(chart, float(row["alpha"]), float(row["beta"]), float(row["gamma"]))
    data.qpos[:] = model.qpos0
    data.qvel[:] = 0
    data.time = 0
    for i in (1, 2, 3):
        data.qpos[model.jnt_qposadr[model.joint(f"slider_{i}").id]] = float(row[f"h{i}"])
    mujoco.mj_kinematics(model, data)
    for i in (1, 2, 3):
        rod = model.body(f"rod_{i}").id
        B = p + R_WP @ model.site(f"platform_joint_{i}").pos
        d = (B - data.xpos[rod]) / np.linalg.norm(B - data.xpos[rod])
        frame = data.xmat[rod].reshape(3, 3)  # x along the rod at angle 0, y the hinge axis
        angle = math.atan2(np.dot(np.cross(frame[:, 0], d), frame[:, 1]), np.dot(frame[:, 0], d))
        data.qpos[model.jnt_qposadr[model.joint(f"rod_{i}").id]] = angle
    mujoco.mj_kinematics(model, data)
    R_rod_P0 = np.zeros(9)
    mujoco.mju_quat2Mat(R_rod_P0, model.body("platform").quat)
    R_ball = (data.xmat[model.body("rod_1").id].reshape(3, 3) @ R_rod_P0.reshape(3, 3)).T @ R_WP
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, R_ball.flatten())
    adr = model.jnt_qposadr[model.joint("leg_1_sphere").id]
    data.qpos[adr:adr + 4] = quat
    mujoco.mj_forward(model, data)
    return p, R_WP


def opening(model, data):
    """Largest distance between the two sides of a connect, m."""
    return max(np.linalg.norm(data.site_xpos[model.eq_obj1id[k]] - data.site_xpos[model.eq_obj2id[k]])
               for k in range(model.neq))


def sag_scale(model, g):
    """MuJoCo's static opening of a connect holding an acceleration g (module doc)."""
    tc, zeta = model.eq_solref[0]
    d, d_max = model.eq_solimp[0][0], model.eq_solimp[0][1]
    return (1 - d) / d ** 2 * (d_max * tc * zeta) ** 2 * g


def platform_pose(model, data):
    """z, alpha, beta in the zyx chart (R = Rz(gamma) Ry(beta) Rx(alpha))."""
    b = model.body("platform").id
    R = data.xmat[b].reshape(3, 3)
    return np.array([data.xpos[b][2], math.atan2(R[2, 1], R[2, 2]), -math.asin(R[2, 0])])


def check_hold(name, robot_path, pkm, model, chart, work):
    info = run(pkm, "info", "--robot", str(robot_path))
    z_home = float(re.search(r"home pose\s+z\s+(\S+)", info).group(1))
    poses = work / f"{name}-home.csv"
    poses.write_text(f"z,alpha,beta\n{z_home!r},0,0\n")
    ik = work / f"{name}-home-ik.csv"
    run(pkm, "ik", "--robot", str(robot_path), "--in", str(poses), "--out", str(ik))
    row = next(csv.DictReader(ik.open()))
    rest = work / f"{name}-rest.csv"
    rest.write_text(f"z,alpha,beta,dz,dalpha,dbeta,ddz,ddalpha,ddbeta\n{row['z']},0,0,0,0,0,0,0,0\n")
    id_out = work / f"{name}-rest-id.csv"
    run(pkm, "id", "--robot", str(robot_path), "--in", str(rest), "--out", str(id_out), "--friction", "off")
    holding = [float(next(csv.DictReader(id_out.open()))[f"F{i}"]) for i in (1, 2, 3)]
    data = mujoco.MjData(model)
    p, R_WP = assemble(model, data, row, chart)
    b = model.body("platform").id
    start_open = opening(model, data)
    pose_error = max(np.abs(data.xpos[b] - p).max(), np.abs(data.xmat[b].reshape(3, 3) - R_WP).max())
    check(start_open <= ASSEMBLY_TOL, f"{name}: loops open by {start_open:.3g} m at the assembled start")
    check(pose_error <= POSE_TOL, f"{name}: MuJoCo's platform pose off pkm ik's by {pose_error:.3g}")
    data.ctrl[:] = holding
    worst_open = worst_move = 0.0
    steps = round(HOLD_S / model.opt.timestep)
    for k in range(steps):
        mujoco.mj_step(model, data)
        worst_open = max(worst_open, opening(model, data))
        worst_move = max(worst_move, np.linalg.norm(data.xpos[b] - p))
        if k + 1 == steps // 2:
            halfway = data.xpos[b].copy()
    bound = OPENING_MARGIN * sag_scale(model, np.linalg.norm(model.opt.gravity))
    check(worst_open <= bound, f"{name}: under the holding forces {holding} the loops open by {worst_open:.3g} m "
                               f"(bound {bound:.3g} m)")
    # The platform sags as far as the soft loops give, no further: it moves
    # within the same bound and has settled (time constant solref[0] = 0.02 s,
    # critically damped: after HOLD_S / 2 = 25 time constants nothing is left
    # of the sag's approach). What still moves is a slow drift: the holding
    # forces are the rigid model's at the pose before the sag (measured up to
    # 2e-7 m in the second half); a holding force off by 1 % (0.03 m/s² on
    # huang2025) would move it 4e-3 m in that time.
    drift = np.linalg.norm(data.xpos[b] - halfway)
    check(worst_move <= bound, f"{name}: under the holding forces the platform moves {worst_move:.3g} m "
                               f"(bound {bound:.3g} m)")
    check(drift <= SETTLED_FRACTION * bound, f"{name}: the platform still moves {drift:.3g} m in the second half "
                                             f"of the hold (bound {SETTLED_FRACTION * bound:.3g} m)")
    return start_open, pose_error, worst_open, worst_move, drift, bound


def eq33_forces(g, robot):
    """Huang 2025 eq. (33) as in docs/results/huang2025-open-loop.md."""
    share = g * (float(robot["platform"]["mass"]) / 3 + float(robot["slider"]["mass"]) + float(robot["rod"]["mass"]))

    def force(t):
        return [share - 0.04 * t * t + 0.004, share - 0.04 * t * t + 0.004, share + 0.08 * t * t + 0.004]
    return force


def run_eq33(model, row, table_t, table_F, ours_t, ours_q):
    """MuJoCo over EQ33_S s; max |delta (z, alpha, beta)| at pkm sim's samples and the max loop opening."""
    data = mujoco.MjData(model)
    assemble(model, data, row, "zyx")
    dt = model.opt.timestep
    steps = round(PERIOD_S / dt)
    worst = np.zeros(3)
    worst_open = 0.0
    start = time.time()
    for k in range(1, len(ours_t)):
        for _ in range(steps):
            t_mid = data.time + dt / 2
            data.ctrl[:] = [np.interp(t_mid, table_t, table_F[:, i]) for i in range(3)]
            mujoco.mj_step(model, data)
        check(abs(data.time - ours_t[k]) < dt / 10, f"eq33: MuJoCo at t = {data.time}, pkm sim at {ours_t[k]}")
        worst = np.maximum(worst, np.abs(platform_pose(model, data) - ours_q[k]))
        worst_open = max(worst_open, opening(model, data))
    return worst, worst_open, time.time() - start


def check_eq33(pkm, source, xml, work):
    robot_path = source / "config/robots/huang2025.yaml"
    robot = read_yaml(robot_path)
    g = 9.81
    force = eq33_forces(g, robot)
    table = work / "eq33_forces.csv"
    n = round(EQ33_S / PERIOD_S)
    with table.open("w") as f:
        f.write("t,F1,F2,F3\n")
        for k in range(n + 1):
            t = k * PERIOD_S
            f.write(f"{t!r}," + ",".join(repr(v) for v in force(t)) + "\n")
    ours_csv = work / "eq33.csv"
    print(run(pkm, "sim", "--robot", str(robot_path), "--gravity", str(g), "--duration", str(EQ33_S),
              "--force-csv", str(table), "--out", str(ours_csv)).rstrip())
    rows = list(csv.DictReader(table.open()))
    table_t = np.array([float(r["t"]) for r in rows])
    table_F = np.array([[float(r[f"F{i}"]) for i in (1, 2, 3)] for r in rows])
    ours = list(csv.DictReader(ours_csv.open()))
    ours_t = np.array([float(r["t"]) for r in ours])
    ours_q = np.array([[float(r[k]) for k in ("z", "alpha", "beta")] for r in ours])
    check(len(ours) == n + 1, f"eq33: pkm sim wrote {len(ours)} rows, expected {n + 1}")
    qdot_max = np.abs(np.diff(ours_q, axis=0) / np.diff(ours_t)[:, None]).max(axis=0)
    start = work / "eq33-start.csv"
    start.write_text("z,alpha,beta\n0,0,0\n")
    ik = work / "eq33-start-ik.csv"
    run(pkm, "ik", "--robot", str(robot_path), "--in", str(start), "--out", str(ik))
    row = next(csv.DictReader(ik.open()))
    results = {}
    for setting in ("default", "stiff"):
        model = mujoco.MjModel.from_xml_path(str(xml))
        model.opt.gravity[:] = [0, 0, -g]  # pkm sim --gravity 9.81
        if setting == "stiff":
            model.opt.timestep = STIFF_TIMESTEP
            model.opt.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
            model.eq_solref[:] = STIFF_SOLREF
            model.eq_solimp[:] = STIFF_SOLIMP
        worst, worst_open, wall = run_eq33(model, row, table_t, table_F, ours_t, ours_q)
        results[setting] = (worst, worst_open, model.opt.timestep, sag_scale(model, g))
        print(f"eq33 {setting}: timestep {model.opt.timestep:g} s, solref {model.eq_solref[0]}, solimp "
              f"{model.eq_solimp[0]}, integrator {mujoco.mjtIntegrator(model.opt.integrator).name}: max |dz| "
              f"{worst[0]:.3g} m, |dalpha| {worst[1]:.3g} rad, |dbeta| {worst[2]:.3g} rad; max loop opening "
              f"{worst_open:.3g} m (sag scale {sag_scale(model, g):.3g} m); {wall:.1f} s")
    (d_worst, d_open, _, d_sag), (s_worst, s_open, s_dt, s_sag) = results["default"], results["stiff"]
    for what, sag, got in (("default", d_sag, d_open), ("stiff", s_sag, s_open)):
        check(got <= OPENING_MARGIN * sag, f"eq33 {what}: loop opening {got:.3g} m above {OPENING_MARGIN} x the "
                                           f"sag scale {sag:.3g} m")
    bound = LAG_MARGIN * qdot_max * s_dt / 2
    bound[0] += OPENING_MARGIN * s_sag
    print(f"eq33: max |qdot| of ours {qdot_max}; stiff bound {bound}")
    for k, what in enumerate(("z", "alpha", "beta")):
        check(s_worst[k] < d_worst[k], f"eq33: stiff |d{what}| {s_worst[k]:.3g} not below default {d_worst[k]:.3g}")
        check(s_worst[k] <= bound[k], f"eq33: stiff |d{what}| {s_worst[k]:.3g} above the bound {bound[k]:.3g}")
    check(s_open < d_open, f"eq33: stiff loop opening {s_open:.3g} not below default {d_open:.3g}")


def main():
    pkm, source, work = sys.argv[1], pathlib.Path(sys.argv[2]), pathlib.Path(sys.argv[3])
    work.mkdir(parents=True, exist_ok=True)
    robots = sorted(p for p in (source / "config/robots").glob("*.yaml")
                    if re.search(r"^mechanism:\s*prs3\b", p.read_text(), re.M))
    check(len(robots) >= 4, f"only {len(robots)} prs3 robots found in {source}/config/robots")
    print(f"mujoco {mujoco.__version__}")
    for robot_path in robots:
        name = robot_path.stem
        xml = work / f"{name}.xml"
        run(pkm, "mjcf", "--robot", str(robot_path), "--out", str(xml))
        e = expected_bodies(robot_path)
        model = check_load(name, robot_path, xml, e)
        start_open, pose_error, worst_open, worst_move, drift, bound = check_hold(
            name, robot_path, pkm, model, e["chart"], work)
        print(f"{name}: loads; assembled start: loop opening {start_open:.3g} m, platform pose vs pkm ik "
              f"{pose_error:.3g}; {HOLD_S:g} s under pkm id's holding forces: loop opening {worst_open:.3g} m, "
              f"platform moved {worst_move:.3g} m (bound {bound:.3g} m), {drift:.3g} m in the second half")
    check_eq33(pkm, source, work / "huang2025.xml", work)
    if failures:
        print(f"{len(failures)} check(s) failed")
        return 1
    print("all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
