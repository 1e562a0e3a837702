#!/usr/bin/env python3
"""Interop test of `pkm urdf` (ctest label `interop`, docs/robot-format.md
§Loading the URDF in other tools): for every shipped prs3 robot, write its URDF
with `pkm urdf` and

* load it in MuJoCo (PyPI `mujoco`): bodies, joints, the sliders' ranges and body
  masses against the robot file (the rod hinges' ranges: test/io/urdf_test.cpp), no contact at the home pose;
* load it in Pinocchio (PyPI `pin`) with the loop constraints built from its
  <loop_joint> elements by the snippet in docs/robot-format.md (run from the
  document itself, as is its usage block): the joint tree, per-joint masses
  and rod inertia against the robot file, non-zero limits, the visual and
  collision shapes; then for a few poses, fix the sliders at the heights
  `pkm ik` gives, close the loops in Pinocchio (Newton over the passive joints)
  and compare Pinocchio's platform pose with pkmcore's full pose (x, y, z and
  the rotation of alpha, beta, gamma in the robot's chart), to 1e-9; at that
  configuration MuJoCo's body poses must equal Pinocchio's, to 1e-9, with no
  contact between the shapes, and the holding forces of `pkm id` must keep
  Pinocchio's constrained model (pin.constraintDynamics with the loop
  constraints) at rest: to 1e-9 m/s² without the negligible inertia, to 1e-6
  with it.

usage: urdf_interop.py PKM SOURCE_DIR WORK_DIR
"""
import csv
import math
import os
import pathlib
import re
import subprocess
import sys
import xml.etree.ElementTree as ET

import mujoco
import numpy as np
import pinocchio as pin

KINEMATICS_TOL = 1e-9  # m and rotation-matrix entries (the bound)
# Static hold under pkm id's forces. Without the negligible inertia the model
# is pkmcore's and stays at rest to rounding (1e-13 measured); with it, the
# negligible bodies that pkmcore does not hold leave ~1e-7 (measured), far
# below what a 1 % force error gives (0.1 m/s²).
HOLD_ACCELERATION_TOL = 1e-9           # m/s², rad/s², negligible inertia removed
HOLD_ACCELERATION_NEGLIGIBLE_TOL = 1e-6  # m/s², rad/s², the model as loaded
MASS_TOL = 1e-12       # kg, kg m²: the values are printed to round-trip exactly
NEGLIGIBLE_MASS = 1e-9  # kg, docs/robot-format.md §Negligible inertia
NEGLIGIBLE_INERTIA = 1e-12  # kg m², the same section: also a rod's least axial moment
# Poses relative to the home pose at mid-stroke: (dz m, alpha rad, beta rad).
POSES = [(0.0, 0.0, 0.0), (0.02, 0.05, -0.03), (-0.03, -0.1, 0.08), (0.01, 0.15, 0.1), (0.0, -0.2, -0.15)]

failures = []


def check(condition, message):
    if not condition:
        failures.append(message)
        print("FAIL:", message)
    return condition


def doc_blocks(doc):
    """The python blocks under '### Loading in Pinocchio with the loop constraints':
    the functions, and their use."""
    text = doc.read_text()
    at = text.index("### Loading in Pinocchio with the loop constraints")
    blocks = re.findall(r"```python\n(.*?)```", text[at:], re.S)
    return blocks[0], blocks[1]


def doc_snippet(doc):
    """The functions of the document's Pinocchio block, defined by running it."""
    namespace = {}
    exec(compile(doc_blocks(doc)[0], f"{doc} (Pinocchio snippet)", "exec"), namespace)
    return namespace


def check_doc_usage(doc, snippet, pkm, robot_path, work):
    """The document's usage block, run as it stands in WORK (where huang2025.urdf
    was written) with h from `pkm ik`, gives pkm ik's platform pose."""
    poses = work / "doc-usage-poses.csv"
    poses.write_text("z,alpha,beta\n0.16,0.1,-0.05\n")
    ik = work / "doc-usage-ik.csv"
    run(pkm, "ik", "--robot", str(robot_path), "--in", str(poses), "--out", str(ik))
    row = next(csv.DictReader(ik.open()))
    namespace = dict(snippet, h=[float(row[f"h{i}"]) for i in (1, 2, 3)])
    cwd = pathlib.Path.cwd()
    os.chdir(work)
    try:
        exec(compile(doc_blocks(doc)[1], f"{doc} (Pinocchio usage)", "exec"), namespace)
    finally:
        os.chdir(cwd)
    pose = namespace["platform_pose"]
    ours_p = np.array([float(row[k]) for k in ("x", "y", "z")])
    ours_R = rotation("zyx", float(row["alpha"]), float(row["beta"]), float(row["gamma"]))
    error = max(np.abs(pose.translation - ours_p).max(), np.abs(pose.rotation - ours_R).max())
    check(error <= KINEMATICS_TOL, f"the document's usage block: platform pose off pkm ik's by {error:.3g}")
    return error


def read_yaml(path):
    """The two levels of a robot file that this test needs (scalars, flow lists)."""
    out, section = {}, None
    for raw in path.read_text().splitlines():
        line = raw.split("#", 1)[0].rstrip()
        if not line.strip():
            continue
        m = re.match(r"^(\s*)([A-Za-z_0-9]+):\s*(.*)$", line)
        if not m:
            continue
        indent, key, value = m.groups()
        if not indent:
            section = key
            out[key] = value if value else {}
        elif isinstance(out.get(section), dict) and len(indent) == 2:
            out[section][key] = value
    return out


def number_list(text):
    return [float(v) for v in text.strip("[] ").split(",")]


def inertia_matrix(six):
    xx, yy, zz, xy, xz, yz = six
    return np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])


def expected_bodies(robot_path):
    """Masses and rod inertia from the robot file (from its URDF on the URDF route)."""
    robot = read_yaml(robot_path)
    e = {"chart": robot["rotation_chart"], "payload_mass": 0.0}
    if "urdf" in robot:
        links = {l.get("name"): l for l in ET.parse(robot_path.parent / robot["urdf"]).getroot().iter("link")}

        def inertial(name):
            i = links[name].find("inertial")
            six = [float(i.find("inertia").get(k)) for k in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")]
            com = [float(v) for v in i.find("origin").get("xyz").split()]
            return float(i.find("mass").get("value")), com, six

        e["slider_mass"] = inertial("slider_1")[0]
        e["rod_mass"], com, six = inertial("rod_1")
        e["rod_com"], e["rod_inertia"] = com[0], inertia_matrix(six)
        e["platform_mass"] = inertial("platform")[0]
        if "payload" in links:
            e["payload_mass"] = inertial("payload")[0]
    else:
        e["slider_mass"] = float(robot["slider"]["mass"])
        e["rod_mass"] = float(robot["rod"]["mass"])
        e["rod_com"] = float(robot["rod"]["com_from_slider"])
        e["rod_inertia"] = inertia_matrix(number_list(robot["rod"]["inertia"]))
        e["platform_mass"] = float(robot["platform"]["mass"])
        if isinstance(robot.get("payload"), dict) and "mass" in robot["payload"]:
            e["payload_mass"] = float(robot["payload"]["mass"])
    limits = robot.get("limits", {})
    e["slider_min"] = float(limits.get("slider_min", "-1000"))
    e["slider_max"] = float(limits.get("slider_max", "1000"))
    return e


def rotation(chart, alpha, beta, gamma):
    """pkmcore's charts (docs/kinematics.md): zyx R = Rz(γ)Ry(β)Rx(α), xyz R = Rx(α)Ry(β)Rz(γ)."""
    def rx(a):
        return np.array([[1, 0, 0], [0, math.cos(a), -math.sin(a)], [0, math.sin(a), math.cos(a)]])

    def ry(a):
        return np.array([[math.cos(a), 0, math.sin(a)], [0, 1, 0], [-math.sin(a), 0, math.cos(a)]])

    def rz(a):
        return np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])

    if chart == "zyx":
        return rz(gamma) @ ry(beta) @ rx(alpha)
    if chart == "xyz":
        return rx(alpha) @ ry(beta) @ rz(gamma)
    raise ValueError(f"unknown rotation_chart {chart}")


def run(*args):
    return subprocess.run(args, check=True, capture_output=True, text=True).stdout


def check_mujoco(name, urdf, e):
    model = mujoco.MjModel.from_xml_path(str(urdf))
    # Static links are fused: world (+ base), slider_i, rod_i (+ tip), the three
    # sphere links (the last + platform + payload).
    check(model.nbody == 10, f"{name} MuJoCo: nbody {model.nbody}, expected 10")
    check(model.njnt == 9, f"{name} MuJoCo: njnt {model.njnt}, expected 9")
    # Collision shapes: three columns, three sliders, three rods, the platform.
    check(model.ngeom == 10, f"{name} MuJoCo: ngeom {model.ngeom}, expected 10")
    mass = {mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, b): model.body_mass[b] for b in range(model.nbody)}
    expected = {"rod_1_sphere_x": NEGLIGIBLE_MASS, "rod_1_sphere_y": NEGLIGIBLE_MASS,
                "rod_1_sphere_z": NEGLIGIBLE_MASS + e["platform_mass"] + e["payload_mass"]}
    for i in (1, 2, 3):
        expected[f"slider_{i}"] = e["slider_mass"]
        expected[f"rod_{i}"] = e["rod_mass"]
    for body, m in expected.items():
        check(abs(mass.get(body, -1) - m) <= MASS_TOL,
              f"{name} MuJoCo: body {body} mass {mass.get(body)}, expected {m}")
    for j in range(model.njnt):
        joint = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j)
        slide = joint.startswith("slider_")
        check(model.jnt_type[j] == (mujoco.mjtJoint.mjJNT_SLIDE if slide else mujoco.mjtJoint.mjJNT_HINGE),
              f"{name} MuJoCo: joint {joint} type {model.jnt_type[j]}")
        if slide:
            check(np.allclose(model.jnt_range[j], [e["slider_min"], e["slider_max"]], rtol=0, atol=1e-12),
                  f"{name} MuJoCo: joint {joint} range {model.jnt_range[j]}")
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    check(data.ncon == 0, f"{name} MuJoCo: {data.ncon} contacts at the home pose (collision shapes overlap)")
    return model


def check_pinocchio_tree(name, model, loops, e):
    expected = {}
    for i in (1, 2, 3):
        expected[f"slider_{i}_joint"] = ("universe", "JointModelPZ", e["slider_mass"])
        expected[f"rod_{i}_joint"] = (f"slider_{i}_joint", "JointModelRY", e["rod_mass"])
    expected["rod_1_sphere_x_joint"] = ("rod_1_joint", "JointModelRUBX", NEGLIGIBLE_MASS)
    expected["rod_1_sphere_y_joint"] = ("rod_1_sphere_x_joint", "JointModelRUBY", NEGLIGIBLE_MASS)
    expected["rod_1_sphere_z_joint"] = ("rod_1_sphere_y_joint", "JointModelRUBZ",
                                        NEGLIGIBLE_MASS + e["platform_mass"] + e["payload_mass"])
    names = list(model.names)[1:]
    check(sorted(names) == sorted(expected), f"{name} Pinocchio: joints {names}")
    for joint, (parent, kind, mass) in expected.items():
        if joint not in names:
            continue
        j = model.getJointId(joint)
        check(model.names[model.parents[j]] == parent,
              f"{name} Pinocchio: {joint} parent {model.names[model.parents[j]]}, expected {parent}")
        check(model.joints[j].shortname() == kind, f"{name} Pinocchio: {joint} is {model.joints[j].shortname()}")
        check(abs(model.inertias[j].mass - mass) <= MASS_TOL,
              f"{name} Pinocchio: {joint} body mass {model.inertias[j].mass}, expected {mass}")
    rod = model.inertias[model.getJointId("rod_2_joint")]
    rod_inertia = e["rod_inertia"].copy()
    rod_inertia[0, 0] = max(rod_inertia[0, 0], NEGLIGIBLE_INERTIA)  # the written axial moment
    check(np.abs(rod.lever - [e["rod_com"], 0, 0]).max() <= MASS_TOL, f"{name} Pinocchio: rod COM {rod.lever}")
    check(np.abs(rod.inertia - rod_inertia).max() <= MASS_TOL, f"{name} Pinocchio: rod inertia {rod.inertia}")
    total = 3 * (e["slider_mass"] + e["rod_mass"]) + e["platform_mass"] + e["payload_mass"] + 3 * NEGLIGIBLE_MASS
    # 1e-11 kg: rounding of a sum up to 1100 kg, and below the 3e-9 kg of negligible masses.
    check(abs(pin.computeTotalMass(model) - total) <= 1e-11,
          f"{name} Pinocchio: total mass {pin.computeTotalMass(model)}, expected {total}")
    for what, values in (("velocity", model.velocityLimit), ("effort", model.effortLimit)):
        check(np.all(values > 0) and np.all(np.isfinite(values)), f"{name} Pinocchio: {what} limits {values}")
    check(len(loops) == 2, f"{name} Pinocchio: {len(loops)} loop constraints, expected 2")


def mujoco_matches_pinocchio(mj_model, model, q):
    """Largest difference of MuJoCo's body poses from Pinocchio's joint frames
    at Pinocchio's configuration q (each MuJoCo body is the child link of the
    joint of the same name + '_joint'), and MuJoCo's number of contacts there."""
    mj_data = mujoco.MjData(mj_model)
    data = model.createData()
    pin.forwardKinematics(model, data, q)
    for j in range(mj_model.njnt):
        joint = model.joints[model.getJointId(mujoco.mj_id2name(mj_model, mujoco.mjtObj.mjOBJ_JOINT, j))]
        value = q[joint.idx_q] if joint.nq == 1 else math.atan2(q[joint.idx_q + 1], q[joint.idx_q])
        mj_data.qpos[mj_model.jnt_qposadr[j]] = value
    mujoco.mj_forward(mj_model, mj_data)
    worst = 0.0
    for b in range(1, mj_model.nbody):
        frame = data.oMi[model.getJointId(mujoco.mj_id2name(mj_model, mujoco.mjtObj.mjOBJ_BODY, b) + "_joint")]
        worst = max(worst, np.abs(mj_data.xpos[b] - frame.translation).max(),
                    np.abs(mj_data.xmat[b].reshape(3, 3) - frame.rotation).max())
    return worst, mj_data.ncon


def check_pinocchio_geometry(name, urdf):
    """The <visual> and <collision> shapes as Pinocchio's viewers get them."""
    _, collision, visual = pin.buildModelsFromUrdf(str(urdf))
    expected = {"base": ["Cylinder"] * 3, "platform": ["Cylinder"]}
    for i in (1, 2, 3):
        expected[f"slider_{i}"] = ["Box"]
        expected[f"rod_{i}"] = ["Cylinder"]
    for kind, geometry in (("visual", visual), ("collision", collision)):
        shapes = {}
        for g in geometry.geometryObjects:
            shapes.setdefault(g.name.rsplit("_", 1)[0], []).append(type(g.geometry).__name__)
        check(shapes == expected, f"{name} Pinocchio: {kind} shapes {shapes}")


def check_closed_loop(name, robot_path, pkm, model, loops, close_loops, e, work, mj_model):
    info = run(pkm, "info", "--robot", str(robot_path))
    z_home = float(re.search(r"home pose\s+z\s+(\S+)", info).group(1))
    poses = work / f"{name}-poses.csv"
    poses.write_text("z,alpha,beta\n" + "".join(f"{z_home + dz!r},{a!r},{b!r}\n" for dz, a, b in POSES))
    ik = work / f"{name}-ik.csv"
    run(pkm, "ik", "--robot", str(robot_path), "--in", str(poses), "--out", str(ik))
    rows = list(csv.DictReader(ik.open()))
    # Holding forces at rest from pkmcore's inverse dynamics (frictionless).
    trajectory = work / f"{name}-rest.csv"
    trajectory.write_text("z,alpha,beta,dz,dalpha,dbeta,ddz,ddalpha,ddbeta\n" +
                          "".join(f"{row['z']},{row['alpha']},{row['beta']},0,0,0,0,0,0\n" for row in rows))
    id_out = work / f"{name}-rest-id.csv"
    run(pkm, "id", "--robot", str(robot_path), "--in", str(trajectory), "--out", str(id_out), "--friction", "off")
    holding = [[float(r[f"F{i}"]) for i in (1, 2, 3)] for r in csv.DictReader(id_out.open())]
    sliders = [f"slider_{i}_joint" for i in (1, 2, 3)]
    data = model.createData()
    constraints = pin.StdVec_RigidConstraintModel()
    for c in loops:
        constraints.append(c)
    constraint_datas = pin.StdVec_RigidConstraintData()
    for c in loops:
        constraint_datas.append(c.createData())
    pin.initConstraintDynamics(model, data, constraints, constraint_datas)
    # The same model without the negligible inertia (docs/robot-format.md
    # §Negligible inertia): pkmcore's bodies only.
    stripped = pin.Model(model)
    for joint in ("rod_1_sphere_x_joint", "rod_1_sphere_y_joint", "rod_1_sphere_z_joint"):
        j = stripped.getJointId(joint)
        stripped.inertias[j] = stripped.inertias[j] - pin.Inertia(NEGLIGIBLE_MASS, np.zeros(3),
                                                                  NEGLIGIBLE_INERTIA * np.eye(3))
    for joint in sliders:
        j = stripped.getJointId(joint)
        stripped.inertias[j] = pin.Inertia(stripped.inertias[j].mass, stripped.inertias[j].lever, np.zeros((3, 3)))
    stripped_data = stripped.createData()
    pin.initConstraintDynamics(stripped, stripped_data, constraints, constraint_datas)
    worst_hold = worst_hold_negligible = 0.0
    platform = model.getFrameId("platform")
    worst = worst_mj = 0.0
    for row, forces in zip(rows, holding):
        check(row["reachable"] == "1", f"{name}: pose {row} unreachable for pkm ik")
        h = [float(row[f"h{i}"]) for i in (1, 2, 3)]
        # Start assembled: all sliders at their mean height is the home pose raised.
        q = pin.neutral(model)
        for joint, value in zip(sliders, [np.mean(h)] * 3):
            q[model.joints[model.getJointId(joint)].idx_q] = value
        q = close_loops(model, loops, q, sliders)
        for joint, value in zip(sliders, h):
            q[model.joints[model.getJointId(joint)].idx_q] = value
        q = close_loops(model, loops, q, sliders)
        pin.framesForwardKinematics(model, data, q)
        pose = data.oMf[platform]
        ours_p = np.array([float(row[k]) for k in ("x", "y", "z")])
        ours_R = rotation(e["chart"], float(row["alpha"]), float(row["beta"]), float(row["gamma"]))
        error = max(np.abs(pose.translation - ours_p).max(), np.abs(pose.rotation - ours_R).max())
        worst = max(worst, error)
        check(error <= KINEMATICS_TOL, f"{name}: Pinocchio's closed-loop platform pose differs from pkm ik's by "
                                       f"{error:.3g} at z,alpha,beta = {row['z']},{row['alpha']},{row['beta']}")
        # pkmcore's holding forces keep Pinocchio's closed-loop model at rest.
        tau = np.zeros(model.nv)
        for joint, force in zip(sliders, forces):
            tau[model.joints[model.getJointId(joint)].idx_v] = force
        at = f"z,alpha,beta = {row['z']},{row['alpha']},{row['beta']}"
        for m, d, tol, label in ((model, data, HOLD_ACCELERATION_NEGLIGIBLE_TOL, "as loaded"),
                                 (stripped, stripped_data, HOLD_ACCELERATION_TOL,
                                  "without the negligible inertia")):
            ddq = pin.constraintDynamics(m, d, q, np.zeros(m.nv), tau, constraints, constraint_datas,
                                         pin.ProximalSettings(1e-14, 1e-12, 20))
            hold = np.abs(ddq).max()
            check(hold <= tol, f"{name}: under pkm id's holding forces {forces} Pinocchio's model ({label}) "
                               f"accelerates by {hold:.3g} at {at}")
            if m is model:
                worst_hold_negligible = max(worst_hold_negligible, hold)
            else:
                worst_hold = max(worst_hold, hold)
        mj_error, contacts = mujoco_matches_pinocchio(mj_model, model, q)
        check(mj_error <= KINEMATICS_TOL, f"{name}: MuJoCo's body poses differ from Pinocchio's by {mj_error:.3g}")
        check(contacts == 0, f"{name}: {contacts} MuJoCo contacts at {at}")
        worst_mj = max(worst_mj, mj_error)
    return worst, worst_mj, worst_hold, worst_hold_negligible, len(rows)


def main():
    pkm, source, work = sys.argv[1], pathlib.Path(sys.argv[2]), pathlib.Path(sys.argv[3])
    work.mkdir(parents=True, exist_ok=True)
    snippet = doc_snippet(source / "docs/robot-format.md")
    robots = sorted(p for p in (source / "config/robots").glob("*.yaml")
                    if re.search(r"^mechanism:\s*prs3\b", p.read_text(), re.M))
    check(len(robots) >= 4, f"only {len(robots)} prs3 robots found in {source}/config/robots")
    print(f"mujoco {mujoco.__version__}, pinocchio {pin.__version__}")
    for robot_path in robots:
        name = robot_path.stem
        urdf = work / f"{name}.urdf"
        run(pkm, "urdf", "--robot", str(robot_path), "--out", str(urdf))
        e = expected_bodies(robot_path)
        mj_model = check_mujoco(name, urdf, e)
        model, loops = snippet["load_prs3_pinocchio"](str(urdf))
        check_pinocchio_tree(name, model, loops, e)
        check_pinocchio_geometry(name, urdf)
        worst, worst_mj, worst_hold, worst_hold_negligible, n = check_closed_loop(
            name, robot_path, pkm, model, loops, snippet["close_loops"], e, work, mj_model)
        print(f"{name}: MuJoCo and Pinocchio load it; {n} poses, max |error| of the closed-loop platform pose "
              f"vs pkm ik {worst:.3g}, of MuJoCo's body poses vs Pinocchio's {worst_mj:.3g}; Pinocchio's "
              f"acceleration under pkm id's holding forces {worst_hold:.3g} ({worst_hold_negligible:.3g} with "
              f"the negligible inertia)")
    error = check_doc_usage(source / "docs/robot-format.md", snippet, pkm, source / "config/robots/huang2025.yaml",
                            work)
    print(f"docs/robot-format.md's usage block on huang2025: platform pose vs pkm ik {error:.3g}")
    if failures:
        print(f"{len(failures)} check(s) failed")
        return 1
    print("all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
