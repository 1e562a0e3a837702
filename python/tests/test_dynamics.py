"""pkmcore.Robot.dynamics_terms, forward_dynamics, holding_forces (docs/python.md).

Bit for bit against the C++ helper (reference.cpp: the same library calls),
and checked against independent parts of the library: the Newton-Euler
inverse dynamics of `pkm id`, the ICI map of `pkm ici`.
"""

import numpy as np
import pytest

import pkmcore
from test_pkmcore import REFERENCE, ROBOTS, id1_trajectory, needs_reference, read_csv, write_csv

import subprocess


def reference_rows(tmp_path, what, robot, rows):
    src, out = tmp_path / f"{what}-in.csv", tmp_path / f"{what}-out.csv"
    write_csv(src, [f"c{k}" for k in range(len(rows[0]))], rows)
    subprocess.run([REFERENCE, what, robot.source_path, str(src), str(out)], check=True)
    return read_csv(out)


def assert_result_bitwise(result, ref, keys):
    """Every key of the result, flattened row-major, equals the reference columns <key>_<k> bit for bit."""
    for key in keys:
        got = np.asarray(result[key], dtype=np.float64).reshape(len(result.ok), -1)
        for k in range(got.shape[1]):
            expected = ref[f"{key}_{k}"]
            nan = np.isnan(expected)
            assert np.array_equal(np.isnan(got[:, k]), nan), (key, k)
            assert np.array_equal(got[~nan, k].view(np.uint64), expected[~nan].view(np.uint64)), (key, k)


@pytest.fixture(scope="module")
def huang():
    return pkmcore.load_robot("huang2025")


@pytest.fixture(scope="module")
def delta():
    return pkmcore.load_robot(str(ROBOTS / "minh2020.yaml"))


def states(robot, n=41):
    q, qd, qdd = id1_trajectory(robot, n)
    q = np.vstack([q, [[robot.home_height, 0.0, 2.5]]])  # one row IK cannot solve (rod too short)
    qd = np.vstack([qd, [[0.0, 0.0, 0.0]]])
    qdd = np.vstack([qdd, [[0.0, 0.0, 0.0]]])
    return q, qd, qdd


def delta_states(robot):
    z0 = robot.home_height
    p = np.array([[x, y, z0 + dz] for x in (-0.04, 0.0, 0.03) for y in (-0.02, 0.05) for dz in (-0.01, 0.01)])
    pd = np.column_stack([0.1 * np.sin(np.arange(len(p))), 0.05 * np.cos(np.arange(len(p))), 0.02 * np.ones(len(p))])
    return p, pd


@needs_reference
def test_terms_equal_cpp_bit_for_bit(huang, delta, tmp_path):
    q, qd, _ = states(huang)
    t = huang.dynamics_terms(q, qd)
    assert t.M.shape == (len(q), 3, 3) and t.C_qd.shape == (len(q), 3) and t.kinetic_energy.shape == (len(q),)
    assert t.ok.tolist() == [True] * (len(q) - 1) + [False]
    assert t.status[-1] != "ok" and np.isnan(t.M[-1]).all()
    ref = reference_rows(tmp_path, "terms", huang, np.hstack([q, qd]))
    assert_result_bitwise(t, ref, ["M", "C_qd", "G", "J_h", "M_h", "M_I", "kinetic_energy", "potential_energy"])

    p, pd = delta_states(delta)
    d = delta.dynamics_terms(p, pd)
    assert d.ok.all()
    ref = reference_rows(tmp_path, "terms", delta, np.hstack([p, pd]))
    assert_result_bitwise(d, ref, ["M_bar", "C_bar", "C_bar_hd", "g_bar", "M_x", "c_x", "g_x", "J_h"])


@needs_reference
def test_forward_dynamics_and_holding_forces_equal_cpp_bit_for_bit(huang, tmp_path):
    q, qd, _ = states(huang)
    F = huang.holding_forces(q).force
    F[-1] = 0.0
    F = F + np.array([3.0, -2.0, 1.0])
    fd = huang.forward_dynamics(q, qd, F)
    assert_result_bitwise(fd, reference_rows(tmp_path, "forward", huang, np.hstack([q, qd, F])), ["qdd"])
    hold = huang.holding_forces(q)
    assert_result_bitwise(hold, reference_rows(tmp_path, "holding", huang, q), ["force"])


def test_terms_agree_with_newton_euler_inverse_dynamics(huang):
    # Virtual power (dynamics_terms) against the Newton-Euler reactions of `pkm id`:
    # J_h^T F = M qdd + C qd + G, two derivations of the same model (docs/dynamics.md).
    q, qd, qdd = id1_trajectory(huang, 51)
    t = huang.dynamics_terms(q, qd)
    ne = huang.inverse_dynamics(q, qd, qdd, friction=False)
    lhs = np.einsum("nki,nk->ni", t.J_h, ne.force)  # J_h^T F
    rhs = np.einsum("nij,nj->ni", t.M, qdd) + t.C_qd + t.G
    scale = np.abs(rhs).max()
    assert np.abs(lhs - rhs).max() < 1e-12 * scale  # measured 2e-16
    # Forward dynamics of those forces gives the accelerations back.
    fd = huang.forward_dynamics(q, qd, ne.force)
    assert np.abs(fd.qdd - qdd).max() < 1e-11 * np.abs(qdd).max()  # measured 2e-13
    # At rest: C q' = 0 exactly, and the holding forces are the inverse dynamics at rest.
    rest = huang.dynamics_terms(q)
    assert np.all(rest.C_qd == 0) and np.all(rest.kinetic_energy == 0)
    zero = np.zeros_like(q)
    np.testing.assert_allclose(huang.holding_forces(q).force, huang.inverse_dynamics(q, zero, zero, friction=False).force,
                               rtol=1e-10, atol=1e-9)


def test_terms_structure(huang, delta):
    q, qd, _ = id1_trajectory(huang, 21)
    t = huang.dynamics_terms(q, qd)
    for M in t.M:
        np.testing.assert_allclose(M, M.T, rtol=0, atol=1e-14 * np.abs(M).max())
        assert np.linalg.eigvalsh(M).min() > 0
    np.testing.assert_allclose(t.kinetic_energy, 0.5 * np.einsum("ni,nij,nj->n", qd, t.M, qd), rtol=1e-13)
    Jinv = np.linalg.inv(t.J_h)
    np.testing.assert_allclose(t.M_h, np.transpose(Jinv, (0, 2, 1)) @ t.M @ Jinv, rtol=1e-9, atol=1e-12)
    # The ICI map of `pkm ici` is the off-diagonal row sums of M_I (Wang 2016 eq. (27)).
    z0 = huang.home_height
    m = huang.ici(alpha=(-0.1, 0.1, 3), beta=(-0.1, 0.1, 3), z=(z0, z0, 1))
    MI = huang.dynamics_terms(np.column_stack([m.z, m.alpha, m.beta])).M_I
    ici = np.abs(MI).sum(axis=2) - np.abs(np.diagonal(MI, axis1=1, axis2=2))
    np.testing.assert_allclose(ici, m.ici, rtol=1e-12, atol=1e-15)

    p, pd = delta_states(delta)
    d = delta.dynamics_terms(p, pd)
    assert all(np.linalg.eigvalsh(M).min() > 0 for M in d.M_bar)
    np.testing.assert_allclose(delta.holding_forces(p).force, delta.dynamics_terms(p).g_bar, rtol=0, atol=0)
    two = delta.dynamics_terms(p, pd, model="point_masses")
    assert two.ok.all() and not np.array_equal(two.M_bar, d.M_bar)


def test_dynamics_errors(huang, delta):
    with pytest.raises(ValueError, match="q, qd and force must have the same number of rows"):
        huang.forward_dynamics(np.zeros((3, 3)), np.zeros((2, 3)), np.zeros((3, 3)))
    with pytest.raises(ValueError, match="prs3"):
        delta.forward_dynamics([0, 0, 0.5], [0, 0, 0], [0, 0, 0])
    with pytest.raises(ValueError, match="rigid_bars"):
        delta.dynamics_terms([0, 0, delta.home_height], model="nonsense")
    with pytest.raises(ValueError, match=r"shape \(N, 3\)"):
        huang.dynamics_terms(np.zeros((2, 4)))
    with pytest.raises(AttributeError):
        huang.dynamics_terms([huang.home_height, 0, 0]).nonexistent
