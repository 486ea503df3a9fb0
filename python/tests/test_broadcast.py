"""numpy broadcasting of the closed forms and the per-sample laws: shapes
follow numpy's rules, every element equals the scalar call, scalars give
scalars, and errors name the argument (and the element)."""

import itertools
import math

import numpy as np
import pytest

import humanoid_balance as hb
from humanoid_balance import stability as st
from humanoid_balance import stabilizers as sb

W = math.sqrt(hb.GRAVITY / 0.279)
BOS = st.Interval(-0.040, 0.058)
RNG = np.random.default_rng(11)


def _grid(lo, hi, shape):
    return RNG.uniform(lo, hi, size=shape)


# (function, [(low, high) per broadcast argument], leading fixed args)
SCALAR_FUNCTIONS = [
    (st.omega_ip, [(0.1, 1.0)], ()),
    (st.omega_lip, [(0.1, 1.0)], ()),
    (st.omega_time_varying, [(0.2, 0.4), (-2.0, 2.0)], ()),
    (st.xcom, [(-0.1, 0.1), (-0.5, 0.5), (3.0, 8.0)], ()),
    (st.capture_point, [(-0.1, 0.1), (-0.5, 0.5), (3.0, 8.0)], ()),
    (st.xcom_rate, [(-0.1, 0.1), (-0.05, 0.05), (3.0, 8.0)], ()),
    (st.z_vrp, [(3.0, 8.0)], ()),
    (st.cmp, [(-0.05, 0.05), (-2.0, 2.0), (5.0, 10.0)], ()),
    (st.lip_closed_form, [(-0.1, 0.1), (-0.5, 0.5), (-0.05, 0.05), (3.0, 8.0), (0.0, 1.0)], ()),
    (st.xcom_closed_form, [(-0.1, 0.1), (-0.05, 0.05), (3.0, 8.0), (0.0, 1.0)], ()),
    (st.margin, [(-0.1, 0.1)], (BOS,)),
    (st.margin_toward, [(-0.1, 0.1), (-1.0, 1.0)], (BOS,)),
    (st.margin_lrwp, [(-0.1, 0.1), (0.0, 0.03)], (BOS,)),
    (st.min_destabilizing_impulse, [(5.0, 10.0), (3.0, 8.0), (-0.05, 0.05)], ()),
    (st.critical_time_printed, [(-0.1, 0.1), (-0.5, 0.5)], (BOS,)),
    (st.critical_time_exact, [(-0.1, 0.1), (-0.03, 0.03), (3.0, 8.0)], (BOS,)),
    (st.critical_time_first_order, [(-0.1, 0.1), (-0.03, 0.03), (3.0, 8.0)], (BOS,)),
    (st.critical_time_printed_lrwp, [(0.0, 0.03), (-0.1, 0.1), (-0.5, 0.5)], (BOS,)),
    (st.critical_time_exact_lrwp, [(0.0, 0.03), (-0.1, 0.1), (-0.03, 0.03), (3.0, 8.0)], (BOS,)),
    (st.classify, [(-0.1, 0.1), (-0.1, 0.1), (-0.03, 0.03)], (BOS,)),
    (st.in_stability_region, [(-0.1, 0.1), (-0.5, 0.5), (3.0, 8.0)], (BOS,)),
    (st.in_stability_region_strict_shifted, [(-0.01, 0.01), (-0.1, 0.1), (-0.5, 0.5), (3.0, 8.0)], (BOS,)),
    (st.boundary_velocity, [(-0.1, 0.1), (3.0, 8.0), (-0.1, 0.1)], ()),
    (st.region_boundary_velocities, [(3.0, 8.0), (-0.1, 0.1)], (BOS,)),
    (st.x_rw_max, [(0.0, 3.0), (5.0, 10.0)], ()),
    (st.lip_omega, [(0.2, 0.4), (-2.0, 2.0)], ()),
    (sb.cmp_1d, [(-0.05, 0.05), (-2.0, 2.0), (5.0, 10.0)], ()),
    (sb.lrwp_gcom_acceleration, [(-0.1, 0.1), (-0.05, 0.05), (3.0, 8.0)], ()),
    (sb.lrwp_xcom_rate, [(-0.1, 0.1), (-0.05, 0.05), (3.0, 8.0)], ()),
    (sb.icp_lag_discriminant, [(3.0, 8.0), (0.05, 0.5), (0.01, 0.1)], ()),
    (sb.icp_critical_step_time, [(3.0, 8.0), (0.01, 0.1)], ()),
]


def _scalar_value(r):
    """The element of a scalar result as it appears in the array form."""
    if isinstance(r, st.CriticalTime):
        return r.time
    if isinstance(r, st.Classification):
        return int(r.state)
    return r


@pytest.mark.parametrize("f, ranges, fixed", SCALAR_FUNCTIONS, ids=lambda p: getattr(p, "__name__", ""))
def test_scalar_functions_broadcast_and_equal_the_scalar_calls(f, ranges, fixed):
    # Argument k gets shape (3, 1) for k = 0, (4,) for k = 1, () beyond: the
    # broadcast shape is (3, 4) for two or more arguments.
    shapes = [(3, 1), (4,)] + [()] * 5
    args = [_grid(lo, hi, shapes[k]) for k, (lo, hi) in enumerate(ranges)]
    out = f(*fixed, *args)
    want_shape = np.broadcast_shapes(*[np.shape(a) for a in args])
    outs = out if isinstance(out, tuple) else (out,)
    for o in outs:
        assert isinstance(o, np.ndarray) and o.shape == want_shape, f.__name__
    for idx in itertools.product(*[range(n) for n in want_shape]):
        elem = [np.broadcast_to(a, want_shape)[idx] for a in args]
        one = f(*fixed, *[float(e) for e in elem])
        ones = one if isinstance(one, tuple) else (one,)
        for o, s in zip(outs, ones):
            assert not isinstance(s, np.ndarray), f.__name__  # scalars give scalars
            assert o[idx] == _scalar_value(s), (f.__name__, idx)


def test_scalars_give_python_scalars_and_0d_arrays_count_as_scalars():
    assert type(st.xcom(0.01, 0.1, W)) is float
    assert type(st.in_stability_region(BOS, 0.0, 0.0, W)) is bool
    assert isinstance(st.critical_time_exact(BOS, 0.01, 0.0, W), st.CriticalTime)
    assert isinstance(st.classify(BOS, 0.0, 0.01, 0.0), st.Classification)
    assert type(st.xcom(np.float64(0.01), np.array(0.1), 1 * W)) is float
    assert st.xcom(np.array([0.01]), 0.1, W).shape == (1,)
    assert st.xcom(np.zeros((0, 3)), 0.1, W).shape == (0, 3)


def test_array_forms_of_critical_times_and_classifications():
    t = st.critical_time_exact(BOS, np.array([0.01, 0.0, 0.07]), 0.0, W)
    assert t[0] == st.critical_time_exact(BOS, 0.01, 0.0, W).time
    assert t[1] == math.inf  # at rest on the CoP: "never"
    assert t[2] == 0.0  # already outside
    c = st.classify(BOS, np.array([0.0, 0.02]), np.array([0.01, 0.03]), 0.005)
    assert c.dtype == np.uint8
    assert list(c) == [int(st.DiscreteState.B), int(st.DiscreteState.C)]


def test_vector_arguments_have_their_components_on_the_last_axis(foot):
    r_g = _grid(-0.05, 0.05, (5, 2))
    rdot_g = _grid(-0.3, 0.3, (5, 2))
    omega = _grid(3.0, 8.0, (5,))
    out = st.xcom_2d(r_g, rdot_g, omega)
    assert out.shape == (5, 2)
    for i in range(5):
        np.testing.assert_array_equal(out[i], st.xcom_2d(r_g[i], rdot_g[i], float(omega[i])))
    # A (3, 1, 2) batch against a (4, 2) one: shape (3, 4, 2).
    a, b = _grid(-0.05, 0.05, (3, 1, 2)), _grid(-0.3, 0.3, (4, 2))
    assert st.xcom_2d(a, b, W).shape == (3, 4, 2)
    assert st.dcm(_grid(0, 1, (6, 3)), [0.0, 0.0, 0.1], W).shape == (6, 3)
    m = st.margin_2d(foot, _grid(-0.06, 0.06, (7, 2)))
    assert m.shape == (7,)
    pts = _grid(-0.06, 0.06, (7, 2))
    np.testing.assert_array_equal(st.margin_2d(foot, pts), [st.margin_2d(foot, p) for p in pts])
    np.testing.assert_array_equal(st.in_stability_region_2d(foot, pts), [st.in_stability_region_2d(foot, p) for p in pts])
    assert type(st.margin_2d(foot, [0.0, 0.0])) is float
    c = st.classify_along(foot, pts, pts + 0.01, [0.0, 0.0], [1.0, 0.0])
    assert c.shape == (7,)
    assert [int(x) for x in c] == [int(st.classify_along(foot, p, p + 0.01, [0.0, 0.0], [1.0, 0.0]).state) for p in pts]
    np.testing.assert_array_equal(
        sb.centroidal_moment_2d(pts, 7.0), [sb.centroidal_moment_2d(p, 7.0) for p in pts]
    )


def test_interval_methods_broadcast():
    x = np.linspace(-0.1, 0.1, 9).reshape(3, 3)
    np.testing.assert_array_equal(BOS.signed_distance(x), np.vectorize(BOS.signed_distance)(x))
    np.testing.assert_array_equal(BOS.contains(x), np.vectorize(BOS.contains)(x))
    np.testing.assert_array_equal(BOS.contains_strict(x), np.vectorize(BOS.contains_strict)(x))


def test_stabilizer_laws_broadcast_into_output_objects():
    reg = sb.BestComZmp()
    x = _grid(-0.1, 0.1, (4, 1))
    v = _grid(-0.5, 0.5, (6,))
    out = reg.step(x, v, 0.0)
    assert type(out) is sb.BestComZmpOutput
    for name in ("zmp", "u_shifted", "u_unsaturated", "saturated", "xcom_shifted", "in_stability_region"):
        col = getattr(out, name)
        assert col.shape == (4, 6), name
        for i, j in [(0, 0), (3, 5), (2, 1)]:
            assert col[i, j] == getattr(reg.step(float(x[i, 0]), float(v[j]), 0.0), name)
    assert set(out._asdict()) == {"zmp", "u_shifted", "u_unsaturated", "saturated", "xcom_shifted", "in_stability_region"}
    assert out.saturated.dtype == np.bool_ and out.saturated.any() and not out.saturated.all()
    # The same object type holds scalars for a scalar call.
    one = reg.step(0.01, 0.0, 0.0)
    assert type(one.zmp) is float and type(one.saturated) is bool
    # Vector laws: the components stay on the last axis.
    icp = sb.Icp2d(dt=0.1)
    r_ex = _grid(-0.05, 0.05, (5, 2))
    o = icp.step(r_ex, [0.0, 0.0])
    assert o.r_p_ref.shape == (5, 2) and o.saturated.shape == (5,)
    for i in range(5):
        np.testing.assert_array_equal(o.r_p_ref[i], icp.step(r_ex[i], [0.0, 0.0]).r_p_ref)
    # Two outputs per element: a pair of output objects of arrays.
    zm = sb.ZmpManipulation()
    vert, zmp = zm.step(x, v, 0.279, 0.0, 0.0, 0.279)
    assert vert.f_z.shape == (4, 6) and zmp.zmp.shape == (4, 6)
    # The MOA regulator over a batch of states.
    moa = sb.MoaRegulator()
    states = _grid(-0.01, 0.01, (8, 4))
    r = moa.step(states)
    assert r.zmp.shape == (8, 2) and r.admissible.shape == (8,)
    np.testing.assert_array_equal(moa.margin(states), [moa.margin(s) for s in states])
    np.testing.assert_array_equal(r.admissible, moa.is_admissible(states))


def test_grids_in_one_call_equal_python_loops():
    # The 5.10.4-style use: a phase-plane grid of xCoM margins in one call.
    xs, vs = np.meshgrid(np.linspace(-0.1, 0.1, 21), np.linspace(-0.6, 0.6, 31))
    grid = st.margin(BOS, st.xcom(xs, vs, W))
    loop = np.array([[st.margin(BOS, st.xcom(float(a), float(b), W)) for a, b in zip(r1, r2)] for r1, r2 in zip(xs, vs)])
    np.testing.assert_array_equal(grid, loop)
    assert np.all(np.isfinite(grid))


def test_errors_name_the_argument_and_the_element():
    with pytest.raises(ValueError, match=r"x_g, xdot_g: shapes \(3,\) and \(4,\) do not broadcast"):
        st.xcom(np.zeros(3), np.zeros(4), W)
    with pytest.raises(ValueError, match=r"x_g: value is not finite \(at index \(1,\)\)"):
        st.xcom(np.array([0.0, np.nan]), 0.0, W)
    with pytest.raises(ValueError, match=r"omega: must be > 0 \(at index \(0, 2\)\)"):
        st.xcom(0.0, 0.0, np.array([[1.0, 2.0, -1.0]]))
    with pytest.raises(ValueError, match=r"r_g: expected shape \(2,\) or \(\.\.\., 2\), got \(4, 3\)"):
        st.xcom_2d(np.zeros((4, 3)), [0.0, 0.0], W)
    with pytest.raises(TypeError, match="x_g"):
        st.xcom("a", 0.0, W)
    with pytest.raises(hb.InfeasibleError, match=r"f_z.*\(at index \(1,\)\)"):
        sb.AnklePd().step(0.0, 0.0, np.array([68.0, 0.0]))
