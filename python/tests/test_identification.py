"""pkmcore.Robot.identify, identify_logs, excitation (docs/python.md).

Bit for bit against the C++ helper (reference.cpp: ident::identify,
ident::optimise_excitation + sample_trajectory, as `pkm identify` and
`pkm excite`), and a recovery check: forces synthesised by the Newton-Euler
inverse dynamics of a robot with friction, plus Gaussian noise, give back its
friction coefficients within their sigma, and the identified robot predicts
the noise-free forces to within the noise.
"""

import subprocess

import numpy as np
import pytest

import pkmcore
from test_pkmcore import REFERENCE, ROBOTS, needs_reference, read_csv, write_csv

pytestmark = pytest.mark.skipif(not hasattr(pkmcore.Robot, "identify"), reason="built without pkm::ident")

NOISE_N = 0.05


@pytest.fixture(scope="module")
def robot(tmp_path_factory):
    """huang2025-friction with the slider friction the 'viscous' model identifies (Coulomb 6 N + viscous
    40 N s/m, no load-dependent part), so the synthesised forces lie in the identified model."""
    text = (ROBOTS / "huang2025-friction.yaml").read_text()
    line = next(l for l in text.splitlines() if l.strip().startswith("prismatic:"))
    text = text.replace(line, "  prismatic: {law: coulomb_viscous, coulomb: 6.0, viscous: 40.0, smooth: true, "
                              "smoothing_velocity: 0.001}")
    path = tmp_path_factory.mktemp("robot") / "huang2025-viscous.yaml"
    path.write_text(text)
    return pkmcore.load_robot(str(path))


@pytest.fixture(scope="module")
def excitation(robot):
    return robot.excitation(8.0, rate=250, iterations=60)


@pytest.fixture(scope="module")
def measured(robot, excitation):
    e = excitation
    true = robot.inverse_dynamics(e.q, e.qd, e.qdd).force
    noise = np.random.default_rng(7).normal(0.0, NOISE_N, true.shape)
    return true, true + noise


@needs_reference
def test_excitation_equals_cpp_bit_for_bit(robot, excitation, tmp_path):
    out = tmp_path / "excite.csv"
    lines = subprocess.run([REFERENCE, "excite", robot.source_path, "8.0", "250", "60", str(out)], check=True,
                           capture_output=True, text=True).stdout.split()
    ref = read_csv(out)
    assert excitation.names == list(ref)
    for name, values in ref.items():
        assert np.array_equal(excitation[name].view(np.uint64), values.view(np.uint64)), name
    s = excitation.summary
    assert float(lines[1]) == s["condition_number"]
    assert s["in_workspace"] and s["a"].shape == (3, 5) and len(excitation) == 2001


@needs_reference
def test_identify_equals_cpp_bit_for_bit(robot, excitation, measured, tmp_path):
    e = excitation
    F = measured[1]
    res = robot.identify(e.q, e.qd, e.qdd, force=F, friction="viscous")
    src = tmp_path / "ident.csv"
    write_csv(src, [f"c{k}" for k in range(12)], np.hstack([e.q, e.qd, e.qdd, F]))
    lines = subprocess.run([REFERENCE, "identify", robot.source_path, str(src), "viscous"], check=True,
                           capture_output=True, text=True).stdout.splitlines()
    ref = {l.split("\t")[0]: (float(l.split("\t")[1]), float(l.split("\t")[2])) for l in lines}
    assert list(ref) == list(res.parameters)
    for name, (value, sigma) in ref.items():
        assert res.parameters[name] == value, name
        assert res.sigma[name] == sigma or (np.isnan(sigma) and np.isnan(res.sigma[name])), name


def test_identify_recovers_friction_and_predicts_forces(robot, excitation, measured):
    e = excitation
    true, F = measured
    res = robot.identify(e.q, e.qd, e.qdd, force=F, friction="viscous")
    assert res.converged and res.samples == len(e)
    # The noise estimate is the noise put in (2001 samples: a few % either way).
    np.testing.assert_allclose(res.noise_sigma, NOISE_N, rtol=0.1)
    # The slider friction of the robot file (coulomb 6 N, viscous 40 N s/m) within 5 sigma.
    for name, nominal in (("prismatic.coulomb", 6.0), ("prismatic.viscous", 40.0)):
        assert abs(res.parameters[name] - nominal) < 5 * res.sigma[name], (name, res.parameters[name], res.sigma[name])
    assert {d["name"] for d in res.friction} >= {"prismatic.coulomb", "prismatic.viscous"}
    # The identified robot predicts the noise-free forces to within the noise.
    predicted = res.robot.inverse_dynamics(e.q, e.qd, e.qdd).force
    rms = np.sqrt(((predicted - true) ** 2).mean(axis=0))
    assert np.all(rms < NOISE_N), rms
    assert res.robot.name == "huang2025-viscous-identified"


def test_identify_logs_and_save(robot, excitation, measured, tmp_path):
    e = excitation
    F = measured[1]
    log = tmp_path / "log.csv"
    names = ["t", "h1", "h2", "h3", "dh1", "dh2", "dh3", "ddh1", "ddh2", "ddh3", "F1", "F2", "F3"]
    write_csv(log, names, np.column_stack([e.t, e.h, e.hd, e.hdd, F]))
    from_log = robot.identify_logs([str(log)], friction="viscous")
    from_arrays = robot.identify(e.q, e.qd, e.qdd, force=F, friction="viscous")
    # The log route recovers q, qd, qdd by forward kinematics: the same fit up to round-off.
    for name, value in from_arrays.parameters.items():
        assert abs(from_log.parameters[name] - value) < 1e-6 * max(1.0, abs(value)) + 1e-3 * from_arrays.sigma[name], name
    saved = tmp_path / "identified.yaml"
    from_log.robot.save(str(saved), "identified in test_identification.py")
    back = pkmcore.load_robot(str(saved))
    np.testing.assert_allclose(back.inverse_dynamics(e.q, e.qd, e.qdd).force,
                               from_log.robot.inverse_dynamics(e.q, e.qd, e.qdd).force, rtol=1e-12, atol=1e-12)


def test_identify_errors(robot, excitation):
    e = excitation
    still = np.tile(e.q[:1], (400, 1))
    zero = np.zeros_like(still)
    with pytest.raises(pkmcore.NotExcitingError):
        robot.identify(still, zero, zero, force=robot.holding_forces(still).force, friction="viscous")
    assert issubclass(pkmcore.NotExcitingError, pkmcore.Error)
    with pytest.raises(ValueError, match="exactly one of force"):
        robot.identify(e.q, e.qd, e.qdd)
    with pytest.raises(ValueError, match="friction"):
        robot.identify(e.q, e.qd, e.qdd, force=np.zeros_like(e.q), friction="magic")
    with pytest.raises(ValueError, match="same number of rows"):
        robot.identify(e.q, e.qd[:5], e.qdd, force=np.zeros_like(e.q))
    with pytest.raises(pkmcore.Error, match="no-such-log.csv"):
        robot.identify_logs(["/nonexistent/no-such-log.csv"])
    delta = pkmcore.load_robot(str(ROBOTS / "minh2020.yaml"))
    with pytest.raises(ValueError, match="prs3"):
        delta.excitation(1.0)
