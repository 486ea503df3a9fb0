"""humanoid_balance.sim: the balance-sim scenarios from Python."""

import math
import threading
import time

import numpy as np
import pytest

from humanoid_balance import Robot, sim
from humanoid_balance import stability as st

SHORT = sim.DemoOptions(duration=2.0)


def test_scenario_names_cover_every_stabilizer():
    names = sim.scenario_names()
    for n in ["ankle-pd-lip1d", "zmp-manipulation-ip1d", "velocity-zmp-lip2d", "best-com-zmp-lip1d",
              "grf-lag-lip1d", "tpcc-lip2d", "icp-lip1d", "icp-lip2d", "icp-lag-lip1d", "lrwp-lip1d",
              "lrwp-lip2d", "dcm-pm3d", "moa-pm3d", "icp-beyond-lip1d", "lrwp-beyond-lip1d"]:
        assert n in names


def test_icp_recovers_and_log_arrays_are_consistent():
    r = sim.run_scenario("icp-lip1d", options=SHORT)
    assert r.recovered and r.outcome == "recovered" and not r.fell and r.fall_time is None
    log = r.log
    n = len(r)
    assert log["t"].shape == (n,) and log["com"].shape == (n, 3) and log["xcom"].shape == (n, 2)
    assert log["saturated"].dtype == np.bool_
    # The logged xCoM is (5.12) of the logged CoM state.
    w = Robot.hoap2_data_set()["omega"]
    np.testing.assert_allclose(log["xcom"], log["com"][:, :2] + log["com_vel"][:, :2] / w, atol=1e-12)
    # The actual CoP stays in the BoS [-l_f, l_f].
    assert np.all(np.abs(log["cop"][:, 0]) <= 0.096 + 1e-12)
    assert r.peak_cop <= 0.096 + 1e-12
    assert r.csv().splitlines()[0].startswith("t,x_g,xdot_g,x_ex")
    assert len(r.csv().splitlines()) == n + 1


def test_lrwp_extends_the_capturable_region_5_62():
    # BEYOND_PUSH puts the xCoM at 0.65/omega = 0.110 m: beyond l_f = 0.096 m
    # (5.2) but inside l_f + x_RW^max = 0.125 m (5.62).
    data = Robot.hoap2_data_set()
    x_ex = sim.BEYOND_PUSH / data["omega"]
    assert data["l_f"] < x_ex < data["l_f"] + data["x_rw_max"]
    assert data["x_rw_max"] == pytest.approx(st.x_rw_max(2.0, 7.0))
    icp, lrwp = sim.run_scenarios(["icp-beyond-lip1d", "lrwp-beyond-lip1d"], options=SHORT)
    assert icp.fell and icp.fall_time is not None
    assert lrwp.recovered
    # The wheel was used, up to its bound m_c^max = 2 N m; the sagittal
    # moment of (5.60) is m_y (log column 1, world axes).
    m = lrwp.log["moment"]
    assert np.max(np.abs(m[:, 1])) == pytest.approx(data["moment_max"])
    np.testing.assert_array_equal(m[:, 0], 0.0)


def test_open_loop_falls():
    assert sim.run_scenario("open-loop-lip1d", options=SHORT).fell


def test_options_change_the_push():
    big = sim.DemoOptions(push=0.0, duration=1.0)
    r = sim.run_scenario("icp-lip1d", options=big)
    np.testing.assert_allclose(r.log["com"][:, 0], 0.0, atol=1e-12)  # no push: at rest
    assert big.settings["push"] == 0.0 and "push=0.0" in repr(big)
    with pytest.raises(ValueError, match="lag: value is not finite"):
        sim.DemoOptions(lag=math.nan)
    with pytest.raises(TypeError):
        sim.DemoOptions(0.3)


def test_unknown_scenario_is_a_value_error():
    with pytest.raises(ValueError, match="unknown scenario"):
        sim.run_scenario("no-such-run")


def test_simulation_releases_the_gil():
    done = threading.Event()
    out = []

    def work():
        out.append(sim.run_scenarios(options=sim.DemoOptions(duration=1.0)))
        done.set()

    t = threading.Thread(target=work)
    t.start()
    time.sleep(0.002)
    count = 0
    while not done.is_set():
        count += 1
    t.join()
    assert len(out[0]) == len(sim.scenario_names())
    # With the GIL held for the whole run, this loop could not have advanced.
    assert count > 1000


def test_run_demo_writes_files(tmp_path):
    files, results = sim.run_demo(tmp_path, only="icp-lip1d", options=SHORT)
    names = {p.name for p in files}
    assert {"icp-lip1d.csv", "icp-lip1d.svg", "summary.txt"} <= names
    assert len(results) == 1 and results[0].recovered
    portraits = sim.write_portraits(tmp_path)
    assert portraits and all(p.exists() and p.suffix == ".svg" for p in portraits)


def test_python_controller_icp_law_recovers():
    # The ICP law (5.52) written in Python, on the icp-lip1d plant and push.
    b = math.exp(Robot.hoap2_data_set()["omega"] * 0.1)
    calls = []

    class Icp:
        def reset(self):
            calls.append("reset")

        def __call__(self, obs):
            x_ex = obs["xcom"]
            return {"cop": b / (b - 1.0) * x_ex, "moment": [0.0, 0.0]}

    r = sim.run_with_controller("icp-lip1d", Icp(), options=SHORT)
    assert calls == ["reset"]
    assert r.recovered
    # Same law as the Rust stabilizer: the logs agree.
    ref = sim.run_scenario("icp-lip1d", options=SHORT)
    np.testing.assert_allclose(r.log["com"], ref.log["com"], atol=1e-9)


def test_python_controller_errors_propagate():
    def bad(obs):
        raise RuntimeError("boom")

    with pytest.raises(RuntimeError, match="boom"):
        sim.run_with_controller("icp-lip1d", bad, options=SHORT)
    with pytest.raises(ValueError, match=r"cop: expected shape \(2,\)"):
        sim.run_with_controller("icp-lip1d", lambda obs: [0.0, 0.0, 0.0], options=SHORT)
    with pytest.raises(ValueError, match="unknown command key"):
        sim.run_with_controller("icp-lip1d", lambda obs: {"zmp": [0, 0]}, options=SHORT)
    # Holding the CoP at the ankle is the open loop: it falls.
    assert sim.run_with_controller("icp-lip1d", lambda obs: [0.0, 0.0], options=SHORT).fell


def test_multibody_hoap2_stands_and_carries_its_weight():
    from humanoid_balance import Robot

    s = sim.MultibodySim.hoap2()
    assert s.mass == pytest.approx(7.0) and s.num_joints == 25
    q0 = Robot.hoap2().hoap2_nominal_q()
    n = s.num_joints
    for _ in range(300):
        s.step_position(q0[7:], np.zeros(n), np.full(n, 50.0), np.full(n, 1.0), np.zeros(n))
    assert s.time == pytest.approx(0.3)
    o = s.observe()
    assert o["normal_force"] == pytest.approx(7.0 * 9.81, rel=0.02)  # statics
    assert abs(s.com()[2] - 0.279) < 0.01  # data set (5.17), still standing
    q, v = s.state()
    assert q.shape == (32,) and v.shape == (31,)
    with pytest.raises(ValueError, match=r"tau: expected shape \(25,\)"):
        s.step_torque(np.zeros(3))
