"""pkmcore.Robot.simulate: open-loop forward dynamics, as `pkm sim` (docs/python.md).

Bit for bit against the C++ helper (reference.cpp: sim::simulate_open_loop
with the options `pkm sim` sets), and physics checks that do not use the
integrators: the work-energy balance from the rows, the Newton-Euler inverse
dynamics of the simulated motion returning the applied forces, and the two
integrators (IDA on the DAE, RK4 on the minimal ODE) agreeing.
"""

import subprocess

import numpy as np
import pytest

import pkmcore
from test_pkmcore import REFERENCE, ROBOTS, needs_reference, read_csv, write_csv

SIM_COLUMNS = ["t", "z", "alpha", "beta", "x", "y", "gamma", "h1", "h2", "h3", "dh1", "dh2", "dh3",
               "constraint_residual", "kinetic_energy", "potential_energy", "work"]


@pytest.fixture(scope="module")
def huang():
    return pkmcore.load_robot("huang2025")


def start(robot):
    return np.array([robot.home_height, 0.05, -0.03])


def force_table(robot):
    hold = robot.holding_forces(start(robot)).force[0]
    times = np.array([0.0, 0.05, 0.12, 0.2])
    forces = np.array([hold * 1.05, hold * 0.97 + [2.0, -1.0, 0.5], hold, hold * 1.02])
    return times, forces


@needs_reference
@pytest.mark.parametrize("method,substeps", [("ida", 1), ("ode", 2)])
def test_simulate_equals_cpp_bit_for_bit(huang, tmp_path, method, substeps):
    times, forces = force_table(huang)
    s = huang.simulate(0.25, force=forces, force_times=times, start=start(huang), method=method, substeps=substeps)
    assert s.summary["ok"] and s.summary["periods"] == 250 and len(s) == 251
    src, out = tmp_path / "forces.csv", tmp_path / "sim.csv"
    write_csv(src, ["t", "F1", "F2", "F3"], np.column_stack([times, forces]))
    q0 = start(huang)
    lines = subprocess.run([REFERENCE, "sim", huang.source_path, str(src), str(out), method, "0.25", str(substeps),
                            repr(q0[0]), repr(q0[1]), repr(q0[2])], check=True, capture_output=True,
                           text=True).stdout.split()
    ref = read_csv(out)
    assert list(ref) == SIM_COLUMNS == s.names[:len(SIM_COLUMNS)]
    for name in SIM_COLUMNS:
        assert np.array_equal(s[name].view(np.uint64), ref[name].view(np.uint64)), name
    assert float(lines[3]) == s.summary["max_energy_drift_J"]


def test_constant_force_equals_a_one_sample_table(huang):
    F = huang.holding_forces(start(huang)).force[0] * 1.1
    a = huang.simulate(0.05, force=F, start=start(huang))
    b = huang.simulate(0.05, force=F[None, :], force_times=[0.3], start=start(huang))
    assert np.array_equal(a.stack(a.names), b.stack(b.names))


def test_holding_forces_hold_the_platform(huang):
    q0 = start(huang)
    s = huang.simulate(0.2, force=huang.holding_forces(q0).force[0], start=q0)
    assert s.summary["ok"]
    assert np.abs(s.q - q0).max() < 1e-9
    assert np.abs(s.qd).max() < 1e-8


def test_work_energy_balance_from_the_rows(huang):
    # Frictionless, no end stop: T + V - W stays constant (W = integral of F^T dh).
    times, forces = force_table(huang)
    for method in ("ida", "ode"):
        s = huang.simulate(0.2, force=forces[1], start=start(huang), method=method, substeps=4)
        E = s.kinetic_energy + s.potential_energy - s.work
        assert s.summary["conservative"]
        assert s.kinetic_energy.max() > 1e-3  # it moves
        assert np.abs(E - E[0]).max() < 1e-7 * s.kinetic_energy.max(), method  # measured 5e-9 (IDA), 3e-13 (RK4)
        # T from the rows equals 1/2 qd^T M qd of dynamics_terms at the rows' states.
        T = huang.dynamics_terms(s.q, s.qd).kinetic_energy
        np.testing.assert_allclose(s.kinetic_energy, T, rtol=1e-9, atol=1e-15)


def test_inverse_dynamics_of_the_simulated_motion_returns_the_forces(huang):
    # Forward simulation (IDA on the DAE) under a constant force, then the
    # Newton-Euler inverse dynamics of `pkm id` on the simulated motion, with
    # qdd from central differences of qd (O(dt^2)).
    F = huang.holding_forces(start(huang)).force[0] + np.array([3.0, -2.0, 1.0])
    s = huang.simulate(0.3, force=F, start=start(huang), dt=1e-3)
    dt = s.t[1] - s.t[0]
    qdd = (s.qd[2:] - s.qd[:-2]) / (2 * dt)
    idd = huang.inverse_dynamics(s.q[1:-1], s.qd[1:-1], qdd, friction=False)
    assert idd.reachable.all()
    assert np.abs(idd.force - F).max() < 2e-5 * np.abs(F).max()  # measured 6e-7: the O(dt^2) of the difference


def test_ida_and_rk4_agree(huang):
    times, forces = force_table(huang)
    a = huang.simulate(0.2, force=forces, force_times=times, start=start(huang), method="ida")
    b = huang.simulate(0.2, force=forces, force_times=times, start=start(huang), method="ode", substeps=8)
    assert np.abs(a.q - b.q).max() < 1e-9  # measured 2e-11
    assert np.abs(a.h - b.h).max() < 1e-9
    assert a.summary["ida"]["steps"] > 0 and "ida" not in b.summary


def test_simulate_errors(huang):
    delta = pkmcore.load_robot(str(ROBOTS / "minh2020.yaml"))
    with pytest.raises(ValueError, match="prs3"):
        delta.simulate(0.1)
    with pytest.raises(ValueError, match="method"):
        huang.simulate(0.1, method="euler")
    with pytest.raises(ValueError, match="sample 2: times must increase strictly"):
        huang.simulate(0.1, force=np.zeros((2, 3)), force_times=[0.1, 0.1])
    with pytest.raises(ValueError, match="2 times for 3 forces"):
        huang.simulate(0.1, force=np.zeros((3, 3)), force_times=[0.0, 0.1])
    with pytest.raises(ValueError, match="duration"):
        huang.simulate(-1.0)
    with pytest.raises(ValueError, match="3 values"):
        huang.simulate(0.1, force=np.zeros((2, 3)))
    # An unreachable start is a failed run (rows up to it), not an exception, as `pkm sim`.
    s = huang.simulate(0.1, start=[huang.home_height, 0.0, 2.5])
    assert not s.summary["ok"] and s.summary["status"] != "ok" and len(s) == 0


def test_gil_released_while_simulating(huang):
    # A simulation in another thread must leave this thread running: with the
    # GIL held for the whole call (about 0.5 s of RK4) this loop would stall
    # for its length.
    import threading
    import time

    q0 = start(huang)
    F = huang.holding_forces(q0).force[0]
    done = {}

    def work():
        t0 = time.perf_counter()
        done["sim"] = huang.simulate(10.0, force=F, start=q0, method="ode", substeps=8)
        done["seconds"] = time.perf_counter() - t0

    worker = threading.Thread(target=work)
    last, gaps = time.perf_counter(), []
    worker.start()
    while worker.is_alive():
        now = time.perf_counter()
        gaps.append(now - last)
        last = now
        time.sleep(0.001)
    worker.join()
    assert done["sim"].summary["ok"] and done["seconds"] > 0.1
    assert len(gaps) > 10
    assert max(gaps) < 0.5 * done["seconds"], (max(gaps), done["seconds"])
