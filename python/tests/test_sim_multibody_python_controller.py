"""humanoid_balance.sim: custom multibody controllers written in Python.

A callable ``obs -> tau`` drives the rapier multibody simulation of the
bundled robot through ``run_multibody(..., controller=callable)`` and
``MultibodySim.run``: a joint PD controller in numpy holds the robot up, a
zero-torque callable lets it fall.
"""

import threading

import numpy as np
import pytest

import humanoid_balance as hb

from humanoid_balance import sim

# Explicit PD at the 1 kHz control rate: the damping must stay below the
# explicit-Euler limit of the lightest joints (fingers, ~1e-4 kg m^2 with
# the 1e-4 armature): kd dt / I < 2.
KP, KD = 40.0, 0.05


def pd_controller(q0):
    calls = []

    def pd(obs):
        calls.append(obs["time"])
        q, v = obs["q"], obs["v"]
        return KP * (q0 - q[7:]) - KD * v[6:]

    return pd, calls


def initial_joints():
    q, _ = sim.MultibodySim.hoap2().state()
    return q[7:].copy()


def test_python_pd_controller_holds_the_robot_up_for_1_s():
    pd, calls = pd_controller(initial_joints())
    r = sim.run_multibody("stand", controller=pd, duration=1.0)
    assert r.controller == "pd" and r.recovered and not r.fell
    # Called once per 1 kHz tick, with increasing times from 0.
    assert len(calls) == 1000 and calls[0] == 0.0
    assert np.all(np.diff(calls) > 0)
    com = r.log["com"]
    assert np.abs(com[:, 2] - com[0, 2]).max() < 0.01, com[:, 2].min()
    # The applied torques are the controller's (logged one tick later).
    assert np.abs(r.log["tau"]).max() > 0.1
    # The soles carry the weight at the end.
    fz = r.log["foot_force"][-100:, :, 2].sum(axis=1)
    np.testing.assert_allclose(fz, 7.0 * 9.81, rtol=0.05)


def test_zero_torque_callable_falls():
    def zero(obs):
        return np.zeros(25)

    r = sim.run_multibody("stand", controller=zero, duration=1.5)
    assert r.fell and not r.recovered and r.controller == "zero"
    np.testing.assert_array_equal(r.log["tau"], 0.0)


def test_multibody_sim_run_with_a_python_controller_and_a_push():
    s = sim.MultibodySim.hoap2()
    q0 = s.state()[0][7:].copy()
    pd, calls = pd_controller(q0)
    s.schedule_push(sim.Push.force(0.2, 0.1, [2.0, 0.0, 0.0], link="torso"))
    out = s.run(pd, duration=0.5, control_period=0.002)
    assert not out["fell"] and out["steps"] == 500 and len(calls) == 250
    assert abs(s.time - 0.5) < 1e-9
    assert out["real_time_factor"] > 0.0
    # Continuing on the same simulation without the controller: it falls.
    out = s.run(lambda obs: np.zeros(25), duration=1.5)
    assert out["fell"]


def test_controller_errors_are_raised_after_the_run():
    def bad_shape(obs):
        return np.zeros(3)

    with pytest.raises(ValueError, match="tau"):
        sim.run_multibody("stand", controller=bad_shape, duration=0.05)

    class Boom(Exception):
        pass

    def boom(obs):
        if obs["time"] > 0.01:
            raise Boom("controller failed")
        return np.zeros(25)

    with pytest.raises(Boom):
        sim.run_multibody("stand", controller=boom, duration=0.05)
    with pytest.raises(TypeError, match="callable"):
        sim.run_multibody("stand", controller=3.0)
    with pytest.raises(TypeError, match="callable"):
        sim.MultibodySim.hoap2().run(3.0, duration=0.1)


def test_gil_is_released_between_controller_calls():
    # A Python thread keeps running while the simulation steps.
    ticks = []
    stop = threading.Event()

    def spin():
        while not stop.is_set():
            ticks.append(1)

    t = threading.Thread(target=spin)
    t.start()
    try:
        sim.run_multibody("stand", controller=lambda obs: np.zeros(25), duration=0.3)
    finally:
        stop.set()
        t.join()
    assert len(ticks) > 100


def _momentum_after_steps(push, steps=2):
    # The push acts on the first physics step; the state shows it from the
    # second on.
    s = sim.MultibodySim.hoap2()
    if push is not None:
        s.schedule_push(push)
    for _ in range(steps):
        s.step_torque(np.zeros(s.num_joints))
    return s.momentum()


def test_a_push_delivers_its_impulse_at_its_point():
    # The same standing robot with and without a push of impulse J: the
    # linear momentum changes by J (less the little the foot friction takes
    # back in a step); an impulse and a force J/dt over one step are the same
    # push; moved from the CoM to a point r of the torso, the push adds the
    # angular impulse (r - c) x J.
    p0, _ = _momentum_after_steps(None)
    j = np.array([0.5, -0.3, 0.0])
    p_imp, l_imp = _momentum_after_steps(sim.Push.impulse(0.0, j))
    np.testing.assert_allclose(p_imp - p0, j, atol=0.05)
    dt = sim.MultibodySim.hoap2().dt
    p_force, l_force = _momentum_after_steps(sim.Push.force(0.0, dt, j / dt))
    np.testing.assert_allclose(p_force, p_imp, atol=1e-9)
    np.testing.assert_allclose(l_force, l_imp, atol=1e-9)
    s = sim.MultibodySim.hoap2()
    q, _ = s.state()
    r = hb.Robot.hoap2().frame_placement(q, "torso")[:3, 3]
    moment = np.cross(r - s.com(), j)
    assert np.linalg.norm(moment) > 0.01
    p_torso, l_torso = _momentum_after_steps(sim.Push.impulse(0.0, j, link="torso"))
    np.testing.assert_allclose(l_torso - l_imp, moment, atol=0.1 * np.linalg.norm(moment))
    np.testing.assert_allclose(p_torso[:2] - p0[:2], j[:2], atol=0.05)


def test_push_objects():
    p = sim.Push.impulse(0.2, [1.0, 2.0, 0.0])
    assert p.kind == "impulse" and p.start == 0.2 and p.duration == 0.0
    assert p.link is None and p.point is None
    np.testing.assert_array_equal(p.total_impulse, [1.0, 2.0, 0.0])
    f = sim.Push.force(0.1, 0.1, [3.0, 0.0, 0.0], link="torso", point=[0.0, 0.0, 0.05])
    assert f.kind == "force" and f.link == "torso"
    np.testing.assert_allclose(f.total_impulse, [0.3, 0.0, 0.0])
    np.testing.assert_array_equal(f.point, [0.0, 0.0, 0.05])
    assert "impulse" in repr(p) and "torso" in repr(f)
    with pytest.raises(ValueError, match="duration"):
        sim.Push.force(0.0, -1.0, [1.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="point"):
        sim.Push.impulse(0.0, [1.0, 0.0, 0.0], point=[0.0, 0.0, 0.1])
    with pytest.raises(ValueError, match="impulse: value is not finite"):
        sim.Push.impulse(0.0, [np.nan, 0.0, 0.0])
    with pytest.raises(ValueError, match="no_such_link"):
        sim.MultibodySim.hoap2().schedule_push(sim.Push.impulse(0.0, [1.0, 0.0, 0.0], link="no_such_link"))
