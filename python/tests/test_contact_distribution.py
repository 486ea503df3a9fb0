"""Contacts (3.9), (3.11), (4.32), (5.117), (5.118) and distribution (section 5.10)."""

import numpy as np
import pytest

from humanoid_balance import BalanceError, ConvexPolygon
from humanoid_balance import contact as ct
from humanoid_balance import distribution as ds

M, G = 7.0, 9.81
FOOT = ConvexPolygon.rectangle(-0.040, 0.058, -0.0315, 0.0315)
R_ANKLE, L_ANKLE = np.array([0.0, -0.04, 0.0]), np.array([0.0, 0.04, 0.0])


@pytest.fixture
def feet():
    r = ct.Contact.plane(R_ANKLE, np.eye(3), FOOT, 0.8, 0.01)
    l = ct.Contact.plane(L_ANKLE, np.eye(3), FOOT, 0.8, 0.01)  # noqa: E741
    return r, l, ct.ContactSet([r, l])


def weight_at(r_c):
    return np.array([0.0, 0.0, M * G, 0.0, 0.0, 0.0]), np.asarray(r_c, float)


def test_contact_constraints(feet):
    r, _, _ = feet
    assert r.bos == FOOT and not r.is_point
    np.testing.assert_allclose(r.normal, [0, 0, 1])
    w = np.array([10.0, 0.0, 50.0, 0.0, 0.0, 0.0])
    assert r.friction_cone_margin(w) == pytest.approx(0.8 * 50.0 - 10.0)  # (3.9)
    assert r.in_friction_cone(w) and not r.in_friction_cone([45.0, 0, 50.0, 0, 0, 0])
    assert r.satisfies_torsion([0, 0, 50.0, 0, 0, 0.4]) and not r.satisfies_torsion([0, 0, 50.0, 0, 0, 0.6])  # (3.11)
    # Local CoP (-m_y/f_n, m_x/f_n) (4.32): m_y = -1 N m at 50 N -> x = 0.02 m.
    np.testing.assert_allclose(r.cop_local([0, 0, 50.0, 0.0, -1.0, 0.0]), [0.02, 0.0])
    assert r.cop_local([0, 0, -1.0, 0, 0, 0]) is None
    assert r.is_admissible([0, 0, 50.0, 0.0, -1.0, 0.0])
    assert not r.is_admissible([0, 0, 50.0, 0.0, -5.0, 0.0])  # CoP 0.1 m: outside the foot
    A, b = r.linear_constraints(facets=4)
    assert A.shape[1] == 6 and A.shape[0] == b.shape[0]
    assert np.all(A @ w <= b + 1e-9)  # rows act on the world-axes wrench
    assert np.any(A @ np.array([0, 0, 50.0, 0, -5.0, 0]) > b)
    p = ct.Contact.point([0, 0, 0], np.eye(3), 0.5)
    assert p.is_point and p.bos is None
    assert not p.is_admissible([0, 0, 10.0, 0.1, 0, 0])  # a point transmits no moment
    np.testing.assert_allclose(r.to_world(r.to_local(w)), w)


def test_contact_map_and_net_wrench_5_117_5_118(feet):
    r, l, s = feet
    r_c = np.array([0.01, -0.01, 0.279])
    X = s.contact_map(r_c)
    assert X.shape == (2, 6, 6)
    np.testing.assert_allclose(X[0], ct.contact_map_block(R_ANKLE, r_c))
    np.testing.assert_allclose(X[0][3:, :3], ct.skew(R_ANKLE - r_c))
    F = np.array([[1.0, 2.0, 30.0, 0.1, -0.2, 0.0], [-1.0, 0.5, 40.0, 0.0, 0.3, 0.05]])
    body = s.body_wrench(F, r_c)
    np.testing.assert_allclose(body, X[0] @ F[0] + X[1] @ F[1])
    # docs/errata.md: sign of (5.118): the net moment is the sum of the contact moments.
    net = s.net_wrench(body, r_c, F[:, :3])
    np.testing.assert_allclose(net[3:], F[0, 3:] + F[1, 3:], atol=1e-12)
    np.testing.assert_allclose(ct.shift_wrench(F[0], R_ANKLE, r_c), X[0] @ F[0])
    cop = s.net_cop(F)
    assert cop[2] == 0.0
    np.testing.assert_allclose(ct.cop_of_wrench(body, r_c)[:2], cop[:2], atol=1e-12)


def test_dcm_gi_is_consistent_with_statics_pseudoinverse_is_not(feet):
    _, _, s = feet
    body, r_c = weight_at([0.0, -0.02, 0.279])  # CoM 3/4 of the way to the right ankle
    o = ds.DcmGi().distribute(s, body, r_c, r_c)  # at rest: DCM = CoM
    np.testing.assert_allclose(o.shares, [0.75, 0.25])
    np.testing.assert_allclose(o.wrenches[:, 2], [0.75 * M * G, 0.25 * M * G])
    np.testing.assert_allclose(o.wrenches[:, 3:], 0.0, atol=1e-9)  # statics: no ankle moments needed
    eta, saturated = ds.eta_lever(s, r_c)
    assert eta == pytest.approx(0.75) and not saturated
    pinv = ds.pseudoinverse(s, body, r_c)
    share_r = pinv[0, 2] / (M * G)
    assert abs(share_r - 0.5) < 0.01  # about even, whatever the CoM (section 5.10)
    for F in (o.wrenches, pinv):
        np.testing.assert_allclose(s.body_wrench(F, r_c), body, atol=1e-9)


def test_weighted_gi_inverse_weights(feet):
    _, _, s = feet
    body, r_c = weight_at([0.0, 0.0, 0.279])
    w = np.ones((2, 6))
    w[1] = 0.0  # infinite weight on the left foot: it takes nothing
    F = ds.weighted_gi(s, body, r_c, w)
    np.testing.assert_allclose(F[1], 0.0, atol=1e-12)
    np.testing.assert_allclose(s.body_wrench(F, r_c), body, atol=1e-9)
    with pytest.raises(ValueError, match=r"inv_weights: expected shape \(2, 6\)"):
        ds.weighted_gi(s, body, r_c, np.ones((3, 6)))


def test_proportional_and_zmp_distributor(feet):
    r, l, s = feet
    body, r_c = weight_at([0.005, -0.01, 0.279])
    lo, hi = ds.proportional_eta_bounds(s, body, r_c)
    eta, saturated = ds.eta_lever(s, r_c)
    assert lo <= eta <= hi and not saturated
    F = ds.proportional(s, body, r_c, eta)
    np.testing.assert_allclose(F[:, :3], [eta * body[:3], (1 - eta) * body[:3]])  # (5.116)
    np.testing.assert_allclose(s.body_wrench(F, r_c), body, atol=1e-9)
    z = ds.zmp_distributor(s, body, r_c)
    assert 0.0 <= z.alpha <= 1.0 and not z.single_support
    np.testing.assert_allclose(s.body_wrench(z.wrenches, r_c), body, atol=1e-9)
    body2, r_c2 = weight_at([0.01, -0.04, 0.279])  # over the right ankle (first contact)
    z2 = ds.zmp_distributor(s, body2, r_c2)
    assert z2.single_support and z2.alpha == pytest.approx(1.0)
    assert z2.wrenches.shape == (2, 6) and z2.local_cops.shape == (2, 3)
    with pytest.raises(ValueError, match="eta"):
        ds.proportional(s, body, r_c, 1.5)


def test_one_contact_order_and_clear_errors(feet):
    r, l, s = feet
    body, r_c = weight_at([0.0, -0.01, 0.279])
    # The set's order decides: swapping the contacts swaps the rows.
    swapped = ct.ContactSet([l, r])
    F = ds.proportional(s, body, r_c, 0.7)
    np.testing.assert_allclose(ds.proportional(swapped, body, r_c, 0.3), F[::-1], atol=1e-12)
    np.testing.assert_allclose(ds.zmp_distributor(swapped, body, r_c).wrenches, ds.zmp_distributor(s, body, r_c).wrenches[::-1], atol=1e-12)
    # A point contact transmits no moment: the two-contact distributors refuse it.
    hand = ct.Contact.point([0.1, -0.2, 0.3], np.eye(3), 0.5)
    with pytest.raises(ValueError, match="point contact"):
        ds.proportional(ct.ContactSet([r, hand]), body, r_c, 0.5)
    with pytest.raises(ValueError, match="point contact"):
        ds.zmp_distributor(ct.ContactSet([r, hand]), body, r_c)
    # eta_lever reports the clamp instead of hiding it.
    eta, saturated = ds.eta_lever(s, [0.0, -0.08, 0.3])
    assert eta == 1.0 and saturated
    # weighted_gi: an internal wrench with a moment on a point contact is an error.
    three = ct.ContactSet([r, l, hand])
    fa = np.zeros((3, 6))
    fa[2] = [0.0, 0.0, 0.0, 0.1, -0.2, 0.3]
    with pytest.raises(ValueError, match="internal"):
        ds.weighted_gi(three, body, r_c, np.ones((3, 6)), internal=fa)
    fa[2] = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    F3 = ds.weighted_gi(three, body, r_c, np.ones((3, 6)), internal=fa)
    np.testing.assert_allclose(F3[2, 3:], 0.0)


def test_dcm_gi_offsets_belong_to_the_slots_of_the_set(feet):
    r, l, s = feet
    body, r_c = weight_at([0.0, -0.01, 0.279])
    with pytest.raises(ValueError, match="ds_offsets"):
        ds.DcmGi(ds_offsets=np.zeros(2))  # not (n, 2)
    gi = ds.DcmGi(ds_offsets=[[0.01, 0.0], [0.0, 0.0]])
    assert gi.distribute(s, body, r_c, r_c).shares.shape == (2,)
    # A set with another number of contacts (e.g. rebuilt after a lift-off)
    # would move the offsets to other contacts: an error, not a silent shift.
    with pytest.raises(ValueError, match="ds_offsets"):
        gi.distribute(ct.ContactSet([l]), body, r_c, r_c)
    with pytest.raises(ValueError, match="ds_offsets"):
        gi.shares(ct.ContactSet([r, l, r]), r_c)
    # Lifting off is deactivating: the offsets stay with their contacts.
    s.set_active(1, False)
    o = gi.distribute(s, body, r_c, r_c)
    np.testing.assert_allclose(o.shares, [1.0, 0.0])


def test_dcm_gi_output_arrays_are_built_once(feet):
    _, _, s = feet
    body, r_c = weight_at([0.0, -0.01, 0.279])
    o = ds.DcmGi().distribute(s, body, r_c, r_c)
    assert o.wrenches is o.wrenches and o.shares is o.shares and o.net is o.net
    with pytest.raises(ValueError):
        o.wrenches[0, 0] = 1.0  # shared and read-only


def test_multi_point_pseudoinverse_reproduces_force_and_cop():
    pts = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 1.0, 0.0]])
    f = ds.multi_point_pseudoinverse(pts, [0.5, 0.5], [1.0, -2.0, 40.0])
    np.testing.assert_allclose(f, np.tile([0.25, -0.5, 10.0], (4, 1)), atol=1e-12)  # centroid: equal
    f = ds.multi_point_pseudoinverse(pts, [0.7, 0.2], [0.0, 0.0, 40.0])
    np.testing.assert_allclose(f.sum(axis=0), [0, 0, 40.0], atol=1e-12)
    np.testing.assert_allclose((pts[:, :2] * f[:, 2:3]).sum(axis=0) / 40.0, [0.7, 0.2], atol=1e-12)
    with pytest.raises(BalanceError):
        ds.multi_point_pseudoinverse(pts[:2], [0.5, 0.0], [0, 0, 10.0])  # collinear


def test_vrp_gi_has_no_ground_reaction_moments(feet):
    # Section 5.10.5: double stance, zero angular-momentum rate, net CoP at
    # the ground projection of the VRP on the ankle line: no GRMs.
    _, _, s = feet
    r_c = np.array([0.0, -0.01, 0.279])
    body, _ = weight_at(r_c)
    o = ds.vrp_gi(s, body, r_c, r_c)
    np.testing.assert_allclose(o.wrenches[:, 3:], 0.0, atol=1e-9)
    np.testing.assert_allclose(s.body_wrench(o.wrenches, r_c), body, atol=1e-9)


def test_replay_of_section_5_10_4():
    # The left-foot force vanishes at 7 s and the hand force at 9 s.
    assert (ds.REPLAY_T0, ds.REPLAY_T1, ds.REPLAY_T2) == (3.0, 7.0, 9.0)
    at7 = ds.replay_sample(7.0)
    np.testing.assert_allclose(at7["forces"][0], 0.0, atol=1e-9)
    at9 = ds.replay_sample(9.0)
    np.testing.assert_allclose(at9["forces"][2], 0.0, atol=1e-9)
    d = ds.sample_replay(0.0, 12.0, 121)
    assert d["t"].shape == (121,) and d["forces"].shape == (121, 3, 3)
    assert d["moments"].shape == (121, 3, 3)
    np.testing.assert_allclose(d["shares"].sum(axis=1), 1.0, atol=1e-9)
    # Every sample carries the weight; the hand (a point contact) no moment.
    np.testing.assert_allclose(d["forces"][:, :, 2].sum(axis=1), M * G, rtol=1e-9)
    np.testing.assert_allclose(d["moments"][:, 2], 0.0)


def test_replay_geometry_is_configurable():
    g = ds.ReplayGeometry()
    assert g.mass == 7.0 and g.body_wrench == "quasi_static" and g.distributor == "dcm_gi"
    heavy = ds.ReplayGeometry(mass=14.0, hand=[0.05, -0.215, 0.35])
    d = ds.sample_replay(3.0, 9.0, 61, geometry=heavy)
    np.testing.assert_allclose(d["forces"][:, :, 2].sum(axis=1), 14.0 * G, rtol=1e-9)
    # The inertial body wrench carries the CoM's acceleration along the DCM
    # spline: at t = 4 s (a quarter of the first quintic, 3 s to 7 s) the
    # horizontal force is m (b - a) 60 s (1 - s) (1 - 2 s) / T^2, s = 1/4, T = 4 s.
    q = ds.replay_sample(4.0, geometry=ds.ReplayGeometry(body_wrench="inertial"))
    acc = 60 * 0.25 * 0.75 * 0.5 / 16.0 * np.array([0.030, -0.075])
    np.testing.assert_allclose(q["forces"][:, :2].sum(axis=0), M * acc, rtol=1e-9)
    np.testing.assert_allclose(ds.replay_sample(4.0)["forces"][:, :2], 0.0, atol=1e-12)
    # VRP-GI differs from DCM-GI while the DCM moves, agrees at rest.
    vrp = ds.ReplayGeometry(distributor="vrp_gi")
    assert not np.allclose(ds.replay_sample(5.0, geometry=vrp)["shares"], ds.replay_sample(5.0)["shares"])
    np.testing.assert_allclose(ds.replay_sample(2.0, geometry=vrp)["shares"], ds.replay_sample(2.0)["shares"])
    with pytest.raises(ValueError, match="distributor"):
        ds.ReplayGeometry(distributor="pinv")
    with pytest.raises(ValueError, match="mass"):
        ds.ReplayGeometry(mass=-1.0)


def test_consistency_check_and_capacity(feet):
    r, l, s = feet
    body, r_c = weight_at([0.0, 0.0, 0.279])
    c = s.check_consistency(body, r_c)
    assert c["consistent"] and c["margin"] > 0
    np.testing.assert_allclose(s.body_wrench(c["wrenches"], r_c), body, atol=1e-8)
    far, r_far = weight_at([0.5, 0.0, 0.279])  # CoM far ahead of both feet
    assert not s.check_consistency(far, r_far)["consistent"]
    with pytest.raises(BalanceError) as info:
        ct.ContactSet([r, l, r, l, r])
    assert info.value.kind == "capacity_exceeded"
    s.set_active(1, False)
    assert s.active_count == 1 and not s.is_active(1)
    with pytest.raises(ValueError, match="mu"):
        ct.Contact.plane(R_ANKLE, np.eye(3), FOOT, -0.1)
    with pytest.raises(ValueError, match="rotation"):
        ct.Contact.plane(R_ANKLE, 2 * np.eye(3), FOOT, 0.5)
