"""humanoid_balance.stability: chapter numbers (sections 5.3, 5.5, 5.6) and bad input."""

import math
import pickle

import numpy as np
import pytest

import humanoid_balance as hb
from humanoid_balance import ConvexPolygon
from humanoid_balance import plot as hp
from humanoid_balance import stability as st
from humanoid_balance.stability import Bound, DiscreteState, Interval, MotionDirection

# Data set (5.17).
Z_G, L_F = 0.279, 0.096
OMEGA = math.sqrt(hb.GRAVITY / Z_G)


@pytest.fixture
def bos() -> Interval:
    return Interval.symmetric(L_F)


def test_omega_of_data_set_5_17_is_computed_not_printed():
    # The text prints 5.94 1/s; sqrt(9.81/0.279) = 5.9297 (docs/errata.md).
    assert st.omega_lip(Z_G) == pytest.approx(5.9297, abs=1e-4)
    assert st.omega_lip(Z_G) == pytest.approx(OMEGA, rel=1e-15)
    assert abs(st.omega_lip(Z_G) - 5.94) > 0.01
    assert st.omega_ip(1.0) == pytest.approx(3.1321, abs=1e-4)
    assert st.omega_lip(1.0, g=4.0) == pytest.approx(2.0)
    assert st.omega_time_varying(Z_G, 0.0) == pytest.approx(OMEGA, rel=1e-15)


def test_xcom_capture_point_and_rate():
    assert st.xcom(0.01, 0.2, 5.0) == pytest.approx(0.05)
    assert st.capture_point(0.01, 0.2, 5.0) == pytest.approx(0.05)  # (5.48) == (5.3)
    assert st.xcom_rate(0.05, 0.01, 5.0) == pytest.approx(0.2)  # (5.8)
    np.testing.assert_allclose(st.xcom_2d([0.01, -0.02], [0.2, 0.1], 5.0), [0.05, 0.0], atol=1e-15)


def test_dcm_vrp_ecmp_round_trip():
    w = OMEGA
    r_c, rdot_c = np.array([0.02, 0.01, Z_G]), np.array([0.1, -0.05, 0.0])
    r_x = st.dcm(r_c, rdot_c, w)
    np.testing.assert_allclose(r_x, r_c + rdot_c / w)
    # (5.72): rdot_x = omega (r_x - r_vrp).
    rdot_x = np.array([0.3, 0.0, 0.0])
    np.testing.assert_allclose(w * (r_x - st.vrp_from_dcm(r_x, rdot_x, w)), rdot_x, atol=1e-15)
    # (5.71): the eCMP of a VRP at height z_vrp = g/omega^2 = z_g lies on the ground.
    assert st.z_vrp(w) == pytest.approx(Z_G, rel=1e-14)
    np.testing.assert_allclose(st.ecmp_from_vrp([0.02, 0.01, Z_G], w), [0.02, 0.01, 0.0], atol=1e-12)


def test_cmp_offsets_by_moment_over_weight():
    # (5.59), (5.60): x_cmp = x_p + m_c/(M g).
    assert st.cmp(0.01, 2.0, 7.0) == pytest.approx(0.01 + 2.0 / (7.0 * 9.81))
    np.testing.assert_allclose(st.cmp_2d([0.0, 0.0], [1.0, 2.0], 1.0, g=10.0), [0.2, -0.1], atol=1e-15)


def test_rust_closed_form_agrees_with_pure_python_flow():
    # (5.16) in Rust vs humanoid_balance.plot.lip_flow; (5.50) for the xCoM.
    for t in (0.0, 0.1, 0.37):
        x, v = st.lip_closed_form(0.01, 0.05, 0.02, OMEGA, t)
        xs, vs = hp.lip_flow(OMEGA, 0.01, 0.05, [t], x_p=0.02)
        assert (x, v) == pytest.approx((xs[0], vs[0]), rel=1e-12)
        assert st.xcom(x, v, OMEGA) == pytest.approx(
            st.xcom_closed_form(st.xcom(0.01, 0.05, OMEGA), 0.02, OMEGA, t), rel=1e-12
        )


def test_margins_1d_and_hoap2_foot_2d(bos, foot):
    # (5.4) with l_f = 0.096 m.
    assert st.margin(bos, 0.05) == pytest.approx(0.046)
    assert st.margin(bos, 0.1) == pytest.approx(-0.004)
    assert st.margin((-0.040, 0.058), 0.03) == pytest.approx(0.028)
    assert st.margin_toward((-0.040, 0.058), 0.03, -1.0) == pytest.approx(0.070)
    assert st.margin_lrwp(bos, 0.05, 0.004) == pytest.approx(0.050)
    # Fig. 5.4 on the HOAP-2 foot.
    assert st.margin_2d(foot, [0.05, 0.0]) == pytest.approx(0.008)
    assert st.margin_2d(foot, [0.068, 0.0]) == pytest.approx(-0.010)
    assert st.margin_2d_along(foot, [0.0, 0.0], [1.0, 1.0]) == pytest.approx(0.0315 * math.sqrt(2))
    assert st.margin_2d_along(foot, [0.0, 0.0], [0.0, 1.0]) >= st.margin_2d(foot, [0.0, 0.0])
    assert st.min_destabilizing_impulse(7.0, 5.93, 0.0215) == pytest.approx(7.0 * 5.93 * 0.0215)
    assert st.min_destabilizing_impulse(7.0, 5.93, -0.01) == 0.0


def test_critical_times_printed_exact_first_order(bos):
    t = st.critical_time_printed(bos, 0.046, 0.1)
    assert t.kind == "reaches" and t.bound == Bound.MAX
    assert t.time == pytest.approx(0.5)
    assert st.critical_time_exact(bos, 0.048, 0.0, 5.0).time == pytest.approx(math.log(2) / 5)
    assert st.critical_time_first_order(bos, 0.048, 0.0, 5.0).time == pytest.approx(0.2)
    back = st.critical_time_exact(bos, -0.048, 0.0, 5.0)
    assert back.bound == Bound.MIN and back.time == pytest.approx(math.log(2) / 5)


def test_printed_critical_time_overestimates_by_about_3_7():
    # docs/errata.md: at x_g = 0.02 m, xdot_g = 0.1 m/s, x_p = 0, data set
    # (5.17), (5.10) is about 3.7 times the exact time from (5.50).
    bos = Interval.symmetric(L_F)
    x_ex = st.xcom(0.02, 0.1, OMEGA)
    printed = st.critical_time_printed(bos, x_ex, 0.1).time
    exact = st.critical_time_exact(bos, x_ex, 0.0, OMEGA).time
    first = st.critical_time_first_order(bos, x_ex, 0.0, OMEGA).time
    assert printed / exact == pytest.approx(3.66, abs=0.01)
    assert first >= exact
    # The exact time is when the closed-form xCoM (5.50) hits l_f.
    assert st.xcom_closed_form(x_ex, 0.0, OMEGA, exact) == pytest.approx(L_F, rel=1e-12)


def test_critical_time_kinds(bos):
    out = st.critical_time_exact(bos, 0.1, 0.0, OMEGA)
    assert out.kind == "already_outside" and out.time == 0.0 and out.bound is None
    never = st.critical_time_exact(bos, 0.03, 0.03, OMEGA)
    assert never.kind == "never" and never.time == math.inf
    assert "reaches" in repr(st.critical_time_printed(bos, 0.046, 0.1))


def test_lrwp_critical_times(bos):
    assert st.critical_time_printed_lrwp(bos, 0.004, 0.05, 0.1).time == pytest.approx(0.5)
    assert st.critical_time_exact_lrwp(bos, 0.004, 0.05, 0.0, 5.0).time == pytest.approx(math.log(2) / 5)
    assert st.critical_time_first_order_lrwp(bos, 0.004, 0.05, 0.0, 5.0).time == pytest.approx(0.2)


def test_discrete_states_a_to_d(bos):
    c = lambda g, e, p: st.classify(bos, g, e, p)  # noqa: E731
    assert c(0.0, 0.02, 0.03).state == DiscreteState.A
    assert c(0.0, 0.04, 0.03).state == DiscreteState.B
    assert c(0.04, 0.06, 0.03).state == DiscreteState.C
    assert c(0.05, 0.1, 0.096).state == DiscreteState.D
    assert c(0.05, 0.1, 0.05).state == DiscreteState.BEYOND
    eq = c(0.0, 0.0, 0.0)
    assert eq.state == DiscreteState.EQUILIBRIUM and eq.direction == MotionDirection.NONE
    mirrored = c(-0.04, -0.06, -0.03)
    assert (mirrored.state, mirrored.direction) == (DiscreteState.C, MotionDirection.NEGATIVE)
    assert repr(mirrored) == "Classification(state=DiscreteState.C, direction=MotionDirection.NEGATIVE)"


def test_classify_along_direction(foot):
    c = st.classify_along(foot, [0.0, 0.0], [0.0, 0.04], [0.0, 0.0315], [0.0, 1.0])
    assert c.state == DiscreteState.D
    assert c.direction == MotionDirection.POSITIVE


def test_stability_regions(bos, foot):
    # (5.2) with data set (5.17): xdot_g = 0.5 m/s at x_g = 0 gives x_ex = 0.084 m.
    assert st.in_stability_region(bos, 0.0, 0.5, OMEGA) is True
    assert st.in_stability_region(bos, 0.0, 0.6, OMEGA) is False
    # (5.30): the boundary is excluded.
    assert not st.in_stability_region_strict_shifted(bos, 0.02, 0.096, 0.0, OMEGA)
    assert st.in_stability_region_strict_shifted(bos, 0.02, 0.095, 0.0, OMEGA)
    assert st.in_stability_region_2d(foot, [0.05, 0.03]) is True
    assert st.in_stability_region_2d(foot, [0.06, 0.0]) is False
    assert st.boundary_velocity(0.096, 5.0, 0.0) == pytest.approx(0.48)
    lo, hi = st.region_boundary_velocities(bos, 5.0, 0.01)
    assert (lo, hi) == pytest.approx((-0.53, 0.43))
    # Same lines as the pure-Python plotting helper.
    plo, phi = hp.stability_strip_bounds(5.0, L_F, [0.01])
    assert (lo, hi) == pytest.approx((plo[0], phi[0]))


def test_lrwp_enlargement_is_moment_over_weight(bos, foot):
    # (5.60), (5.62), Fig. 5.13: m_c^max = 2 N m, M = 7 kg.
    x_rw = st.x_rw_max(2.0, 7.0)
    assert x_rw == pytest.approx(2.0 / (7.0 * 9.81), rel=1e-15)
    assert x_rw == pytest.approx(0.029125, abs=1e-6)
    r = st.lrwp_region(bos, 2.0, 7.0)
    assert isinstance(r, Interval)
    assert (r.min, r.max) == pytest.approx((-L_F - x_rw, L_F + x_rw))
    r2 = st.lrwp_region_2d(foot, 2.0, 7.0)
    assert r2.support([1.0, 0.0]) == pytest.approx(0.058 + x_rw)
    assert r2.support([0.0, -1.0]) == pytest.approx(0.0315 + x_rw)
    np.testing.assert_allclose(r2.vertices, foot.enlarged(x_rw).vertices, atol=1e-12)
    assert st.lrwp_region_2d(foot, 0.0, 7.0) == foot


def test_capture_regions():
    c = st.capture_region(0.01, 2.0, 7.0)
    assert c.contains(0.035) and not c.contains(0.045)
    c2 = st.capture_region_2d([0.01, 0.0], 2.0, 7.0)
    assert c2.contains([0.035, -0.02])
    with pytest.raises(ValueError, match="m_c_max"):
        st.capture_region_2d([0.0, 0.0], 0.0, 7.0)


def test_interval_class(bos):
    assert (bos.min, bos.max, bos.length, bos.center) == (-L_F, L_F, 2 * L_F, 0.0)
    assert bos.contains(L_F) and not bos.contains_strict(L_F)
    assert bos.signed_distance(0.05) == pytest.approx(0.046)
    assert bos.enlarged(0.004) == Interval(-0.1, 0.1)
    assert bos.shifted(0.01).max == pytest.approx(0.106)
    assert repr(bos) == "Interval(-0.096, 0.096)"
    assert pickle.loads(pickle.dumps(bos)) == bos
    assert eval(repr(bos), {"Interval": Interval}) == bos


def test_docstrings_cite_equations():
    assert "(5.3)" in st.xcom.__doc__
    assert "(5.10)" in st.critical_time_printed.__doc__
    assert "(5.50)" in st.critical_time_exact.__doc__
    assert "(5.62)" in st.lrwp_region.__doc__
    assert "(5.17)" in st.omega_lip.__doc__


# --- bad input -------------------------------------------------------------


def test_input_errors_name_the_parameter(bos, foot):
    with pytest.raises(ValueError, match="z_g: must be > 0"):
        st.omega_lip(0.0)
    with pytest.raises(ValueError, match="x_g: value is not finite"):
        st.xcom(math.nan, 0.0, OMEGA)
    with pytest.raises(ValueError, match="omega"):
        st.xcom(0.0, 0.0, -1.0)
    with pytest.raises(ValueError, match="direction"):
        st.margin_toward(bos, 0.0, 0.0)
    with pytest.raises(ValueError, match="zdd_g|omega"):
        st.omega_time_varying(Z_G, -9.81)
    with pytest.raises(ValueError, match="m_c_max: must be >= 0"):
        st.x_rw_max(-1.0, 7.0)
    with pytest.raises(ValueError, match=r"r_ex: expected shape \(2,\) or \(\.\.\., 2\), got \(3,\)"):
        st.margin_2d(foot, [0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="r_ex: value is not finite"):
        st.margin_2d(foot, [math.inf, 0.0])
    with pytest.raises(ValueError, match=r"r_c: expected shape \(3,\) or \(\.\.\., 3\), got \(2,\)"):
        st.dcm([0.0, 0.0], [0.0, 0.0, 0.0], OMEGA)
    with pytest.raises(ValueError, match="dir"):
        st.classify_along(foot, [0, 0], [0, 0], [0, 0], [0, 0])


def test_bos_argument_validation(bos):
    with pytest.raises(ValueError, match="interval"):
        Interval(0.1, 0.0)
    with pytest.raises(ValueError, match="l_f"):
        Interval.symmetric(-1.0)
    with pytest.raises(ValueError, match="bos: invalid interval"):
        st.margin((0.1, 0.0), 0.0)
    with pytest.raises(ValueError, match="bos: value is not finite"):
        st.margin((math.nan, 0.1), 0.0)
    with pytest.raises(TypeError, match=r"bos: expected an Interval or a pair \(min, max\)"):
        st.margin("front", 0.0)
    with pytest.raises(TypeError, match="bos"):
        st.margin((1.0, 2.0, 3.0), 0.0)


def test_keyword_only_gravity():
    with pytest.raises(TypeError):
        st.omega_lip(Z_G, 9.81)  # g is keyword-only
