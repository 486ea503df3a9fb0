"""humanoid_balance.sim: the multibody closed-loop runs and the push map."""

import math
import threading
import time

import numpy as np
import pytest

from humanoid_balance import sim


def test_scenarios_and_constants():
    names = [n for n, _ in sim.multibody_scenarios()]
    assert names == ["stand", "push-x", "push-mx", "push-y", "push-my", "demo"]
    assert sim.CONTROL_PERIOD == 0.001 and sim.PUSH_LINK == "torso"
    assert sim.ACCEPTANCE_IMPULSES[0] == (0.8, (1.0, 0.0))


def test_simple_balance_stands_with_the_cop_inside_the_support():
    r = sim.run_multibody("stand", duration=0.4)
    assert r.recovered and not r.fell and r.controller == "simple-balance" and r.push is None
    assert len(r) == 400 and r.steps == 400
    log = r.log
    assert log["com"].shape == (400, 3) and log["foot_force"].shape == (400, 2, 3)
    assert log["tau"].shape == (400, len(r.joint_names)) == (400, 25)
    # The CoM stays within 5 mm of its start; the CoP stays in the soles.
    assert np.abs(log["com"] - log["com"][0]).max() < 5e-3
    assert r.min_cop_margin > 0.0
    # Standing: the soles carry the weight (7 kg) after the first ticks.
    fz = log["foot_force"][100:, :, 2].sum(axis=1)
    np.testing.assert_allclose(fz, 7.0 * 9.81, rtol=0.05)
    assert r.summary()["recovered"] is True
    header, table = r.table()
    assert table.shape == (400, len(header)) and header[0] == "time"
    assert r.csv().count("\n") == 401


def test_controller_off_falls_within_1_5_s():
    r = sim.run_multibody("stand", controller="off", duration=1.5)
    assert r.fell and not r.recovered
    com_z = r.log["com"][:, 2]
    fallen = np.nonzero(com_z < 0.5 * com_z[0])[0]
    assert fallen.size and r.log["t"][fallen[0]] < 1.5
    np.testing.assert_array_equal(r.log["tau"], 0.0)


def test_push_defaults_and_errors():
    r = sim.run_multibody("push-mx", duration=0.0)
    j, d = r.push
    assert j == 0.5 and np.allclose(d, [-1.0, 0.0])
    assert sim.run_multibody("demo", duration=0.0).push[0] == sim.DEMO_IMPULSE
    assert sim.run_multibody("push-y", duration=0.0, impulse=0.1).push[0] == 0.1
    with pytest.raises(ValueError, match="unknown multibody scenario"):
        sim.run_multibody("nope")
    with pytest.raises(ValueError, match="expected one of simple-balance, hold, off"):
        sim.run_multibody("stand", controller="pid")
    with pytest.raises(ValueError, match="impulse: value is not finite"):
        sim.run_multibody("push-x", impulse=math.inf)


def test_push_map_bounds_are_5_2_and_small_pushes_survive(tmp_path):
    pm = sim.push_map(directions=2, bisections=0, max_impulse=0.2, duration=0.7)
    np.testing.assert_allclose(pm.angles, [0.0, math.pi])
    np.testing.assert_allclose(pm.directions, [[1, 0], [-1, 0]], atol=1e-12)
    np.testing.assert_array_equal(pm.survived, [0.2, 0.2])
    # (5.2): M omega s, larger forward (toes 58 mm) than backward (heel 40 mm).
    np.testing.assert_allclose(pm.bounds, [sim.push_bound(0.0), sim.push_bound(math.pi)])
    assert pm.bounds[0] == pytest.approx(2.41, abs=0.01) and pm.bounds[1] == pytest.approx(1.66, abs=0.01)
    # (5.62): the BoS enlarged by x_RW^max = m_c^max / (M g) (2 N m, Fig. 5.13).
    x_rw = 2.0 / (7.0 * 9.81)
    omega = pm.bounds[0] / (7.0 * 0.058)  # the CoM is over the ankles' midpoint
    np.testing.assert_allclose(pm.bounds_am, pm.bounds + 7.0 * omega * x_rw, rtol=1e-6)
    header = "angle_deg,survived_Ns,failed_Ns,bound_5_2_Ns,bound_5_62_Ns"
    assert pm.csv().splitlines()[0] == header
    files = pm.write(tmp_path / "pm")
    assert [f.name for f in files] == ["push_map.csv", "push_map.svg"]
    with pytest.raises(ValueError, match="directions"):
        sim.push_map(directions=0)


def test_run_writes_outputs(tmp_path):
    r = sim.run_multibody("stand", duration=0.05)
    files = r.write(tmp_path, "stand")
    assert {f.name for f in files} >= {"stand.csv", "stand_ground.svg", "stand_torques.svg"}
    assert "RECOVERED" in r.summary_text()
    assert r.support.contains(r.log["zmp"][-1])


def test_multibody_run_releases_the_gil():
    done = threading.Event()
    ticks = []

    def tick():
        while not done.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.005)

    t = threading.Thread(target=tick)
    t.start()
    try:
        sim.run_multibody("stand", duration=0.3)
    finally:
        done.set()
        t.join()
    assert len(ticks) >= 10
