"""Tests of the Python module pkmcore (docs/python.md).

Run by ctest (python_pkmcore) with PYTHONPATH at the built module,
PKM_SOURCE_DIR at the source tree and PKMCORE_REFERENCE at the C++ reference
helper (python/tests/reference.cpp), which makes the same library calls as the
bindings and prints its results so that every double reads back bit for bit.
"""

import csv
import math
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import pkmcore

SOURCE = Path(os.environ.get("PKM_SOURCE_DIR", Path(__file__).resolve().parents[2]))
REFERENCE = os.environ.get("PKMCORE_REFERENCE")
ROBOTS = SOURCE / "config" / "robots"
RUNS = SOURCE / "config" / "runs"

needs_reference = pytest.mark.skipif(not REFERENCE, reason="PKMCORE_REFERENCE (the C++ helper) not set")


def write_csv(path, names, rows):
    with open(path, "w", newline="") as f:
        f.write(",".join(names) + "\n")
        for row in rows:
            f.write(",".join(repr(float(v)) for v in row) + "\n")  # repr: shortest round trip


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    names = rows[0]
    data = np.array([[float(v) for v in r] for r in rows[1:]], dtype=np.float64)
    return {n: data[:, k] for k, n in enumerate(names)}


def reference_table(tmp_path, what, robot_file, names, rows):
    src, out = tmp_path / f"{what}-in.csv", tmp_path / f"{what}-out.csv"
    write_csv(src, names, rows)
    subprocess.run([REFERENCE, what, str(robot_file), str(src), str(out)], check=True)
    return read_csv(out)


def assert_bitwise(table, ref):
    """Same columns in the same order; every value the same bits (NaN where the reference has NaN)."""
    assert table.names == list(ref)
    for name, expected in ref.items():
        got = table.columns[name]
        nan = np.isnan(expected)
        assert np.array_equal(np.isnan(got), nan), name
        assert np.array_equal(got[~nan].view(np.uint64), expected[~nan].view(np.uint64)), name


def k1_poses():
    data = read_csv(SOURCE / "test" / "data" / "K1.csv")
    return np.column_stack([data["z"], data["alpha"], data["beta"]])


@pytest.fixture(scope="module")
def huang():
    return pkmcore.load_robot("huang2025")


@pytest.fixture(scope="module")
def delta():
    return pkmcore.load_robot(str(ROBOTS / "minh2020.yaml"))


def delta_positions(robot):
    z0 = robot.home_height
    xs = np.linspace(-0.05, 0.05, 5)
    return np.array([[x, y, z0 + dz] for x in xs for y in xs for dz in (-0.02, 0.0, 0.02)])


def huang_poses(robot):
    q = k1_poses().copy()
    q[:, 0] += robot.home_height  # K1's z is about a different origin; keep most rows reachable
    return q


# ---- robots -----------------------------------------------------------------


def test_load_robot_by_name_and_path(huang, delta):
    assert huang.name == "huang2025"
    assert huang.mechanism == "prs3"
    assert huang.axes == ["z", "alpha", "beta"]
    lo, hi = huang.stroke
    assert lo < hi
    assert math.isfinite(huang.home_height)
    assert delta.mechanism == "linear_delta3"
    assert delta.axes == ["x", "y", "z"]
    assert pkmcore.load_robot(str(ROBOTS / "huang2025.yaml")).source_path.endswith("huang2025.yaml")


def test_missing_robot_file_raises_with_the_file():
    missing = "/nonexistent/dir/robot.yaml"
    with pytest.raises(pkmcore.Error, match="/nonexistent/dir/robot.yaml"):
        pkmcore.load_robot(missing)
    with pytest.raises(pkmcore.RobotFileError):
        pkmcore.load_robot(missing)
    assert issubclass(pkmcore.RobotFileError, pkmcore.Error)


def test_unknown_robot_name_suggests_and_lists_the_shipped_ones():
    # As `pkm --robot huang2052` (issue #16): the closest name and the shipped list.
    with pytest.raises(pkmcore.RobotFileError,
                       match=r"'huang2052' is neither a file nor a shipped robot; did you mean 'huang2025'.*"
                             r"shipped robots: .*minh2020.*wang2016"):
        pkmcore.load_robot("huang2052")


def test_malformed_robot_file_raises_library_message(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("mechanism: prs3\ngeometry: {base_radius: -1}\n")
    with pytest.raises(pkmcore.RobotFileError, match="bad.yaml"):
        pkmcore.load_robot(str(bad))


# ---- kinematics -------------------------------------------------------------


@needs_reference
def test_ik_equals_cpp_bit_for_bit_prs3(huang, tmp_path):
    q = huang_poses(huang)
    res = huang.inverse_kinematics(q)
    ref = reference_table(tmp_path, "ik", huang.source_path, ["z", "alpha", "beta"], q)
    assert_bitwise(res, ref)
    assert res.h.shape == (len(q), 3)
    assert res.theta.shape == (len(q), 3)
    assert res.x.shape == (len(q),)
    assert res.reachable.dtype == np.bool_
    assert res.reachable.sum() > len(q) // 2


@needs_reference
def test_ik_equals_cpp_bit_for_bit_delta(delta, tmp_path):
    p = delta_positions(delta)
    res = delta.inverse_kinematics(p)
    ref = reference_table(tmp_path, "ik", delta.source_path, ["x", "y", "z"], p)
    assert_bitwise(res, ref)
    assert res.reachable.all()


@needs_reference
def test_fk_equals_cpp_bit_for_bit(huang, tmp_path):
    h = huang.inverse_kinematics(huang_poses(huang)).h
    h = h[~np.isnan(h).any(axis=1)]
    res = huang.forward_kinematics(h)
    ref = reference_table(tmp_path, "fk", huang.source_path, ["h1", "h2", "h3"], h)
    assert_bitwise(res, ref)


def test_angle_grids_in_degrees_by_mistake_are_refused(huang):
    # -45..45 as if degrees: more than a full turn in rad, refused as `pkm workspace` refuses it.
    with pytest.raises(ValueError, match=r"workspace: first \(alpha\): -45.* more than a full turn"):
        huang.workspace(first=(-45, 45, 3), second=(0, 0, 1))
    with pytest.raises(ValueError, match="ici: beta: 45.* more than a full turn"):
        huang.ici(alpha=(0, 0, 1), beta=(0, 45, 2), z=(0, 0, 1))
    assert huang.workspace(first=(-0.5, 0.5, 3), second=(0, 0, 1)).reachable.any()


def test_fk_guess_picks_the_assembly(huang, delta):
    # Issue #16: the heights of (0.25, 1.2, 0) on huang2025 have another assembly, the one Newton
    # reaches from the cold start; a start near the pose returns the pose (docs/kinematics.md §6).
    pose = np.array([[0.25, 1.2, 0.0]])
    h = huang.inverse_kinematics(pose).h
    cold = huang.forward_kinematics(h)
    assert cold.reachable.all()
    assert np.abs(cold.q - pose).max() > 0.1
    np.testing.assert_allclose(huang.inverse_kinematics(cold.q).h, h, rtol=0, atol=1e-12)
    guided = huang.forward_kinematics(np.vstack([h, h]), guess=(0.24, 1.1, 0.05))
    assert guided.reachable.all()
    np.testing.assert_allclose(guided.q, np.vstack([pose, pose]), rtol=0, atol=1e-9)
    with pytest.raises(ValueError, match="closed form"):
        delta.forward_kinematics(delta.inverse_kinematics(delta_positions(delta)).h, guess=(0, 0, 0))
    with pytest.raises(ValueError, match="finite"):
        huang.forward_kinematics(h, guess=(0.25, float("nan"), 0))


def test_fk_of_ik_returns_q(huang, delta):
    q = huang_poses(huang)
    ik = huang.inverse_kinematics(q)
    ok = ik.reachable
    fk = huang.forward_kinematics(ik.h[ok])
    assert fk.reachable.all()
    np.testing.assert_allclose(fk.q, q[ok], rtol=0, atol=1e-12)

    p = delta_positions(delta)
    fk = delta.forward_kinematics(delta.inverse_kinematics(p).h)
    assert fk.reachable.all()
    np.testing.assert_allclose(fk.q, p, rtol=0, atol=1e-12)


def test_unreachable_pose_gives_reason(huang, delta):
    res = huang.inverse_kinematics([[5.0, 0.0, 0.0]])
    assert res.reachable.tolist() == [False]
    assert "slider above stroke" in res.reason[0]
    assert np.isnan(res.h).all()
    res = delta.inverse_kinematics(np.array([[10.0, 0.0, delta.home_height]]))
    assert not res.reachable[0]
    assert res.reason[0] != ""


def test_wrong_shape_raises_value_error(huang):
    with pytest.raises(ValueError, match=r"shape \(N, 3\)"):
        huang.inverse_kinematics(np.zeros((4, 2)))
    with pytest.raises(ValueError):
        huang.forward_kinematics(np.zeros((2, 3, 1)))
    with pytest.raises(ValueError):
        huang.jacobian(np.zeros(4))


def test_one_row_and_lists_accepted(huang):
    q = [huang.home_height, 0.05, -0.02]
    one = huang.inverse_kinematics(q)
    assert one.h.shape == (1, 3)
    assert np.array_equal(one.h, huang.inverse_kinematics(np.array([q])).h)


def test_jacobian_matches_finite_differences(huang, delta):
    for robot, q0 in ((huang, [huang.home_height, 0.1, -0.05]), (delta, [0.01, -0.02, delta.home_height])):
        J, ok, status = robot.jacobian(q0)
        assert J.shape == (1, 3, 3) and ok.tolist() == [True] and status == ["ok"]
        eps = 1e-6
        for k in range(3):
            dq = np.zeros(3)
            dq[k] = eps
            plus = robot.inverse_kinematics(np.array(q0) + dq).h[0]
            minus = robot.inverse_kinematics(np.array(q0) - dq).h[0]
            np.testing.assert_allclose(J[0, :, k], (plus - minus) / (2 * eps), atol=1e-6)


def test_workspace_map(huang, delta):
    w = huang.workspace(first=(-0.6, 0.6, 7), second=(-0.6, 0.6, 7))
    assert len(w) == 49
    assert w.names[:3] == ["z", "alpha", "beta"]
    assert w.reachable.any()
    codes = w["reason"]
    assert all((r == "") == (c == 0) for r, c in zip(w.reason, codes))
    d = delta.workspace(first=(-0.1, 0.1, 3), second=(-0.1, 0.1, 3))
    assert len(d) == 9 and d.names[:3] == ["z", "x", "y"]
    with pytest.raises(ValueError):
        huang.workspace(first=(0, 1, 0))


# ---- dynamics ---------------------------------------------------------------


def id1_trajectory(robot, n=101):
    t = np.linspace(0, 5, n)
    w, v = math.pi, 0.4 * math.pi
    q = np.column_stack([robot.home_height + 0.02 * np.sin(w * t), 0.1 * np.sin(v * t), 0.1 * np.cos(v * t) - 0.1])
    qd = np.column_stack([0.02 * w * np.cos(w * t), 0.1 * v * np.cos(v * t), -0.1 * v * np.sin(v * t)])
    qdd = np.column_stack([-0.02 * w * w * np.sin(w * t), -0.1 * v * v * np.sin(v * t), -0.1 * v * v * np.cos(v * t)])
    return q, qd, qdd


@needs_reference
def test_inverse_dynamics_equals_cpp_bit_for_bit(tmp_path):
    robot = pkmcore.load_robot("huang2025-friction")
    q, qd, qdd = id1_trajectory(robot)
    res = robot.inverse_dynamics(q, qd, qdd)
    names = ["z", "alpha", "beta", "dz", "dalpha", "dbeta", "ddz", "ddalpha", "ddbeta"]
    ref = reference_table(tmp_path, "id", robot.source_path, names, np.hstack([q, qd, qdd]))
    assert_bitwise(res, ref)
    assert res.force.shape == (len(q), 3) and res.torque.shape == (len(q), 3)
    assert res.reachable.all() and res.friction_converged.all()


def test_inverse_dynamics_friction_off_and_errors(huang, delta):
    q, qd, qdd = id1_trajectory(huang, 11)
    off = huang.inverse_dynamics(q, qd, qdd, friction=False)
    assert np.all(off["fricP1"] == 0)
    heavier = huang.inverse_dynamics(q, qd, qdd, payload_mass=5.0)
    assert np.all(np.abs(heavier.force).sum(axis=1) > np.abs(off.force).sum(axis=1))
    with pytest.raises(ValueError, match="same number of rows"):
        huang.inverse_dynamics(q, qd[:5], qdd)
    with pytest.raises(ValueError, match="prs3"):
        delta.inverse_dynamics(q, qd, qdd)


def test_ici_map(huang):
    m = huang.ici(alpha=(-0.2, 0.2, 3), beta=(-0.2, 0.2, 3), z=(huang.home_height, huang.home_height, 1))
    assert len(m) == 9 and m.ici.shape == (9, 3)
    assert np.all(m.ici[m.reachable] >= 0)


# ---- closed-loop run --------------------------------------------------------


def test_run_huang2025_smc():
    out = pkmcore.run(str(RUNS / "huang2025-smc.yaml"))
    rec, s = out["records"], out["summary"]
    assert s["cycles"] == 3001
    assert len(rec["t"]) == 3001
    assert list(rec)[:4] == ["t", "z_ref", "alpha_ref", "beta_ref"]
    assert list(rec)[-1] == "cycle"
    assert np.array_equal(rec["cycle"], np.arange(3001))
    assert s["stop_reason"] == 0 and s["stop_reasons"] == []
    # The summary is over the records: RMS of truth - reference.
    e = np.column_stack([rec["z_true"] - rec["z_ref"], rec["alpha_true"] - rec["alpha_ref"],
                         rec["beta_true"] - rec["beta_ref"]])
    np.testing.assert_allclose(s["rms"], np.sqrt((e * e).mean(axis=0)), rtol=1e-12)
    # z still creeps into its band at 3 s (as `pkm run` says: pkm_cli.run_not_settled): no settling
    # time, NaN; alpha and beta settle inside the run.
    assert s["settled"] == [False, True, True]
    assert math.isnan(s["settling_time_s"][0])
    assert 0 < s["settling_time_s"][1] < 3 and 0 < s["settling_time_s"][2] < 3
    if REFERENCE:
        lines = subprocess.run([REFERENCE, "run", str(RUNS / "huang2025-smc.yaml")], check=True,
                               capture_output=True, text=True).stdout.splitlines()
        ref = {l.split()[0]: [float(v) for v in l.split()[1:]] for l in lines}
        assert ref["cycles"] == [3001.0]
        assert s["rms"].tolist() == ref["rms"]  # exact
        assert s["max_abs"].tolist() == ref["max_abs"]
        assert s["peak_force_N"] == ref["peak_force"][0]


def test_run_duration_and_delta():
    out = pkmcore.run(str(RUNS / "minh2020-pd.yaml"), duration=0.2)
    assert out["summary"]["axes"] == ["x", "y", "z"]
    assert out["summary"]["cycles"] == len(out["records"]["t"])
    assert "x_ref" in out["records"]
    with pytest.raises(ValueError):
        pkmcore.run(str(RUNS / "huang2025-smc.yaml"), duration=-1)
    with pytest.raises(ValueError, match="plant"):
        pkmcore.run(str(RUNS / "huang2025-smc.yaml"), plant="can")


def test_run_file_errors():
    with pytest.raises(pkmcore.Error, match="no-such-run.yaml"):
        pkmcore.run("/nonexistent/no-such-run.yaml")
