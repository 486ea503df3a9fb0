//! Joint-torque-based contact wrench optimization (5.10.6, (5.129)-(5.134))
//! on the bundled HOAP-2-like robot, both feet in (plane) contact.
#![allow(clippy::needless_range_loop)]

use balance_core::contact::{ContactSet, Wrench};
use balance_core::distribution::joint_torque::{
    ContactWeight, JointTorqueOutput, JointTorqueWd, JointTorqueWeights,
};
use balance_core::model::{Data, Model, center_of_mass, rnea};
use balance_core::{Error, GRAVITY, Vec3};
use balance_testkit::robots::Hoap2Stance;
use nalgebra::{DMatrix, DVector, Matrix3};

// The chapter (5.10.6) claims that the quadratic minimizations split the
// vertical force evenly, inconsistently with statics; how far the weights
// used below move the split, and the sway posture's CoM, are this robot's
// and this implementation's: the `REGRESSION_PIN_` constants (measured
// 2026-12-19 at f138cbd).

/// Regression pin: the sway `setup(0.19)` puts the CoM at more than this
/// fraction of the way from the left to the right sole. Measured: 0.839.
const REGRESSION_PIN_SWAY_COM_FRACTION: f64 = 0.8;
/// Regression pin: ankle moments weighted 1e4 lower the left share by more
/// than this from the unit-weight split. Measured: 0.32 (0.499 to
/// 0.178).
const REGRESSION_PIN_MOMENT_WEIGHT_SHIFT: f64 = 0.2;
/// Regression pin: with ankle moments weighted 1e4 the left share is within
/// this of the static one (1 - CoM fraction). Measured: 0.017 (0.178 vs
/// 0.161).
const REGRESSION_PIN_NEAR_STATICS: f64 = 0.05;
/// Regression pin: the left foot's vertical force weighted 4 lowers the left
/// share by more than this. Measured: 0.30 (0.499 to 0.200).
const REGRESSION_PIN_VERTICAL_WEIGHT_SHIFT: f64 = 0.1;

struct Setup {
    model: Model,
    data: Data,
    q: DVector<f64>,
    set: ContactSet<2>,
    wd: JointTorqueWd<2>,
}

/// Slot 0 = left sole, slot 1 = right sole. `phi` (rad): hip roll `phi`,
/// ankle roll `-phi` on both legs (a parallelogram sway: feet stay flat,
/// the pelvis and CoM move sideways).
fn setup(phi: f64) -> Setup {
    let Hoap2Stance {
        model,
        mut data,
        q,
        frames,
        mut set,
    } = Hoap2Stance::with_joints(&[
        ("l_hip_roll", phi),
        ("r_hip_roll", phi),
        ("l_ankle_roll", -phi),
        ("r_ankle_roll", -phi),
    ]);
    let wd = JointTorqueWd::new(&model, frames).unwrap();
    wd.jacobians()
        .poses_from_kinematics(&model, &mut data, q.as_slice(), &mut set)
        .unwrap();
    Setup {
        model,
        data,
        q,
        set,
        wd,
    }
}

fn solve(s: &mut Setup, w: &JointTorqueWeights<2>) -> JointTorqueOutput<2> {
    let z = vec![0.0; s.model.nv];
    s.wd.solve(&s.model, &mut s.data, s.q.as_slice(), &z, &z, &s.set, w)
        .unwrap()
}

/// Lateral CoM offset from the left sole, as a fraction of the sole distance
/// (0 = over the left sole, 1 = over the right one).
fn com_fraction(s: &mut Setup) -> f64 {
    let c = *center_of_mass(&s.model, &mut s.data, s.q.as_slice()).unwrap();
    let (l, r) = (
        s.set.get(0).unwrap().position,
        s.set.get(1).unwrap().position,
    );
    (c.y - l.y) / (r.y - l.y)
}

/// Unit contact weights but 1e4 on the ankle moments of both feet.
fn expensive_moments() -> JointTorqueWeights<2> {
    let mut w = JointTorqueWeights::<2>::default();
    for k in 0..2 {
        for r in 3..6 {
            w.contact[k][r] = 1e4;
        }
    }
    w
}

fn share_left(o: &JointTorqueOutput<2>) -> f64 {
    o.wrenches[0][2] / (o.wrenches[0][2] + o.wrenches[1][2])
}

#[test]
fn torque_satisfies_the_dynamics_and_wrenches_are_recovered() {
    for phi in [0.0, 0.19] {
        let mut s = setup(phi);
        for kind in [ContactWeight::Diagonal, ContactWeight::Gauss] {
            let w = JointTorqueWeights {
                kind,
                ..JointTorqueWeights::default()
            };
            let o = solve(&mut s, &w);
            // V_r^T (M qdd + h - S^T tau) = 0: residual in range(J_c^T).
            assert!(
                o.dynamics_residual < 1e-9,
                "{phi} {kind:?} {}",
                o.dynamics_residual
            );
            for k in 0..2 {
                assert!((o.wrenches[k] - o.recovered[k]).norm() < 1e-8);
            }
            // Full dynamics: rnea - S^T tau = J_c^T F.
            let z = vec![0.0; s.model.nv];
            let u = rnea(&s.model, &mut s.data, s.q.as_slice(), &z, &z)
                .unwrap()
                .clone();
            let j = s.wd.jacobians().stack().clone();
            let mut f = DVector::zeros(12);
            for k in 0..2 {
                for r in 0..6 {
                    f[6 * k + r] = o.wrenches[k][r];
                }
            }
            let jtf = j.transpose() * f;
            for c in 0..s.model.nv {
                let st = if c < 6 { 0.0 } else { s.wd.torque()[c - 6] };
                assert!((u[c] - st - jtf[c]).abs() < 1e-9);
            }
            let mg = s.model.total_mass() * GRAVITY;
            assert!((o.wrenches[0][2] + o.wrenches[1][2] - mg).abs() < 1e-8);
        }
    }
}

#[test]
fn quadratic_minimization_splits_vertical_forces_evenly_even_off_center() {
    // The chapter's negative claim (5.10.6): the quadratic contact-wrench
    // minimizations "yield equal vertical force distribution that was shown
    // to be inconsistent with the static states". With the CoM far toward
    // the right sole, (5.134) with unit weights still splits almost evenly
    // (ankle moments carry the difference, cheap with lever arms << 1 m).
    let mut s = setup(0.0);
    let o = solve(&mut s, &JointTorqueWeights::default());
    let nominal = share_left(&o);
    println!(
        "nominal: CoM fraction {:.4}, left share {nominal:.6}",
        com_fraction(&mut s)
    );
    assert!((nominal - 0.5).abs() < 1e-3);
    let mut s = setup(0.19);
    let frac = com_fraction(&mut s);
    let o = solve(&mut s, &JointTorqueWeights::default());
    let left = share_left(&o);
    println!("shifted: CoM fraction {frac:.4}, left share {left:.6}");
    assert!(
        frac > REGRESSION_PIN_SWAY_COM_FRACTION,
        "CoM near the right sole: {frac}"
    );
    assert!((left - 0.5).abs() < 0.01, "almost even split: {left}");
    // Statics needs a left share of about 1 - frac; the split is far from it.
    assert!((left - (1.0 - frac)).abs() > 0.25);
}

#[test]
fn expensive_ankle_moments_move_the_split_toward_statics() {
    let mut s = setup(0.19);
    let frac = com_fraction(&mut s);
    let even = share_left(&solve(&mut s, &JointTorqueWeights::default()));
    let o = solve(&mut s, &expensive_moments());
    let left = share_left(&o);
    println!(
        "moments weighted 1e4: left share {left:.4} (unit weights {even:.4}), statics {:.4}",
        1.0 - frac
    );
    assert!(left < even - REGRESSION_PIN_MOMENT_WEIGHT_SHIFT);
    assert!((left - (1.0 - frac)).abs() < REGRESSION_PIN_NEAR_STATICS);
    // Penalizing the left foot's vertical force unloads it further.
    let mut w2 = JointTorqueWeights::<2>::default();
    w2.contact[0][2] = 4.0;
    let l2 = share_left(&solve(&mut s, &w2));
    println!("left vertical force weighted 4: left share {l2:.4}");
    assert!(
        l2 < even - REGRESSION_PIN_VERTICAL_WEIGHT_SHIFT,
        "{l2} vs {even}"
    );
}

#[test]
fn tracking_reproduces_a_dynamically_consistent_reference() {
    // Reference: a dynamically consistent wrench pair (the near-static split
    // of the previous test, exact base rows), tracked with unit W_t.
    let mut s = setup(0.19);
    let reference = solve(&mut s, &expensive_moments()).wrenches;
    let tau_ref = s.wd.torque().to_vec();
    for kind in [ContactWeight::Diagonal, ContactWeight::Gauss] {
        let t = JointTorqueWeights {
            kind,
            reference: Some(reference),
            ..JointTorqueWeights::default()
        };
        let o = solve(&mut s, &t);
        let mut err: f64 = 0.0;
        for k in 0..2 {
            err = err.max((o.wrenches[k] - reference[k]).amax());
            err = err.max((o.recovered[k] - reference[k]).amax());
        }
        let terr =
            s.wd.torque()
                .iter()
                .zip(&tau_ref)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
        println!("{kind:?}: wrench error {err:.2e}, torque error {terr:.2e}");
        assert!(err < 1e-8 && terr < 1e-8);
    }
}

#[test]
fn equals_the_literal_5_129_when_w_is_positive_definite() {
    // W_JT = E makes W of (5.131) positive definite; evaluate (5.129)
    // literally (SVD null space V_r, W^-1/2, pseudoinverse) and compare.
    let mut s = setup(0.1);
    let nj = s.model.nv - 6;
    let nv = s.model.nv;
    s.wd.set_joint_torque_weights(&vec![1.0; nj]).unwrap();
    let mut w = JointTorqueWeights::<2>::default();
    w.contact[1] = Wrench::new(2.0, 3.0, 1.0, 0.5, 7.0, 0.25);
    let o = solve(&mut s, &w);
    assert!(o.dynamics_residual < 1e-9);
    let tau = DVector::from_column_slice(s.wd.torque());
    let j = s.wd.jacobians().stack().clone(); // 12 x nv
    let z = vec![0.0; nv];
    let u = rnea(&s.model, &mut s.data, s.q.as_slice(), &z, &z)
        .unwrap()
        .clone();
    // W_CW (5.134).
    let mut wcw = DMatrix::zeros(12, 12);
    for k in 0..2 {
        let r = s.set.get(k).unwrap().rotation;
        let a = w.contact[k];
        let df = Matrix3::from_diagonal(&Vec3::new(a[0], a[1], a[2]));
        let dm = Matrix3::from_diagonal(&Vec3::new(a[3], a[4], a[5]));
        wcw.view_mut((6 * k, 6 * k), (3, 3))
            .copy_from(&(r * df * r.transpose()));
        wcw.view_mut((6 * k + 3, 6 * k + 3), (3, 3))
            .copy_from(&(r * dm * r.transpose()));
    }
    let p = j.transpose().pseudo_inverse(1e-12).unwrap(); // 12 x nv
    let wc = p.transpose() * &wcw * &p;
    let mut sel = DMatrix::zeros(nj, nv);
    for k in 0..nj {
        sel[(k, 6 + k)] = 1.0;
    }
    let wm = DMatrix::identity(nj, nj) + &sel * &wc * sel.transpose();
    let tau_a = &sel * &wc * &u;
    // V_r: null space of J_c (right singular vectors of zero singular value).
    let full = nalgebra::SVD::new(j.transpose() * &j, true, true);
    let uu = full.u.unwrap();
    let vr = uu.columns(12, nv - 12).into_owned(); // nv x r
    assert!((&j * &vr).amax() < 1e-10);
    let eig = wm.clone().symmetric_eigen();
    let wmh = &eig.eigenvectors
        * DMatrix::from_diagonal(&eig.eigenvalues.map(|x| 1.0 / x.sqrt()))
        * eig.eigenvectors.transpose();
    let a = vr.transpose() * sel.transpose();
    let vplus = &wmh * (&a * &wmh).pseudo_inverse(1e-12).unwrap();
    let winv = wm.clone().try_inverse().unwrap();
    let lit =
        &vplus * vr.transpose() * &u + (DMatrix::identity(nj, nj) - &vplus * &a) * winv * tau_a;
    let err = (&lit - &tau).amax();
    println!(
        "literal (5.129) vs workspace: {err:.2e} (|tau| {:.3})",
        tau.amax()
    );
    assert!(err < 1e-8);
}

#[test]
fn typed_errors_no_panic() {
    let mut s = setup(0.0);
    let nv = s.model.nv;
    let z = vec![0.0; nv];
    let w = JointTorqueWeights::<2>::default();
    let mut bad = z.clone();
    bad[7] = f64::NAN;
    let r =
        s.wd.solve(&s.model, &mut s.data, s.q.as_slice(), &z, &bad, &s.set, &w);
    assert!(matches!(r, Err(Error::NonFinite { .. })));
    let mut q = s.q.clone();
    q[10] = f64::INFINITY;
    let r =
        s.wd.solve(&s.model, &mut s.data, q.as_slice(), &z, &z, &s.set, &w);
    assert!(r.is_err());
    let mut wn = w;
    wn.contact[0][4] = f64::NAN;
    let r =
        s.wd.solve(&s.model, &mut s.data, s.q.as_slice(), &z, &z, &s.set, &wn);
    assert!(matches!(r, Err(Error::NonFinite { .. })));
    wn.contact[0][4] = 0.0;
    let r =
        s.wd.solve(&s.model, &mut s.data, s.q.as_slice(), &z, &z, &s.set, &wn);
    assert!(matches!(r, Err(Error::InvalidSetting { .. })));
    let mut wr = w;
    wr.reference = Some([Wrench::repeat(f64::NAN); 2]);
    let r =
        s.wd.solve(&s.model, &mut s.data, s.q.as_slice(), &z, &z, &s.set, &wr);
    assert!(matches!(r, Err(Error::NonFinite { .. })));
    let empty = ContactSet::<2>::new();
    let r =
        s.wd.solve(&s.model, &mut s.data, s.q.as_slice(), &z, &z, &empty, &w);
    assert!(matches!(r, Err(Error::Singular { .. })), "{r:?}");
    let r = s.wd.solve(
        &s.model,
        &mut s.data,
        s.q.as_slice(),
        &z[1..],
        &z,
        &s.set,
        &w,
    );
    assert!(matches!(r, Err(Error::DimensionMismatch { .. })));
}
