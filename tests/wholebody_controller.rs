//! The controller of Fig. 5.25 (5.128) on the bundled HOAP-2-like robot,
//! without a simulator: statics, the null-space property of the damping,
//! the DCM law (5.107), and a one-step constrained-forward-dynamics check.

use balance_core::contact::{ContactSet, Wrench};
use balance_core::model::{Data, Model, com_jacobian, forward_dynamics, gravity_torques, rnea};
use balance_core::stabilizer::crb::{AngularLaw, CrbSettings};
use balance_core::wholebody::{
    BalanceTarget, ConstrainedDynamics, Jsid, SimpleBalanceController, SimpleBalanceOutput,
    SimpleBalanceSettings,
};
use balance_core::{Error, Vec3};
use balance_testkit::robots::Hoap2Stance;
use nalgebra::DVector;

// Regression pins: magnitudes on the bundled robot that the chapter does
// not state (it states the structure: statics, null-space damping, the DCM
// law), measured 2026-12-19 at f138cbd.

/// Regression pin (N m): at the nominal stance the gravity compensation
/// `g_theta` has a joint torque above this (it is not trivial). Measured:
/// 0.18 N m.
const REGRESSION_PIN_GRAVITY_TORQUE: f64 = 0.1;
/// Regression pin (N m): the statics torque has a joint torque above this
/// (the knees carry load). Measured: 0.93 N m.
const REGRESSION_PIN_STATICS_TORQUE: f64 = 0.05;
/// Regression pin (m/s^2 in contact space): the damping torque without the
/// null-space projector accelerates the contacts by more than this (so the
/// projector's zero effect is a real cancellation). Measured: 4.5 (projected:
/// 1.6e-14).
const REGRESSION_PIN_UNPROJECTED_EFFECT: f64 = 1.0;
/// Regression pin: one step of the constrained dynamics realizes this range
/// of the commanded CoM acceleration along a 2 mm DCM offset (the chapter
/// claims only its direction). Measured: 1.102 in x, 1.104 in y.
const REGRESSION_PIN_REALIZED_RATIO: std::ops::Range<f64> = 0.8..1.25;

struct Setup {
    model: Model,
    data: Data,
    q: DVector<f64>,
    frames: [usize; 2],
    set: ContactSet<2>,
    ctrl: SimpleBalanceController<2>,
}

fn setup_with(settings: SimpleBalanceSettings<2>) -> Setup {
    let mut stance = Hoap2Stance::nominal();
    let ctrl = stance.balance_controller(settings);
    let Hoap2Stance {
        model,
        data,
        q,
        frames,
        set,
    } = stance;
    Setup {
        model,
        data,
        q,
        frames,
        set,
        ctrl,
    }
}

fn setup() -> Setup {
    setup_with(SimpleBalanceSettings::default())
}

impl Setup {
    /// The CoM (m, world) at the nominal configuration.
    fn com(&mut self) -> Vec3 {
        *balance_core::model::center_of_mass(&self.model, &mut self.data, self.q.as_slice())
            .unwrap()
    }

    /// Case (a), statics: one step at rest toward the desired DCM at the
    /// CoM. Returns the zero velocity, the CoM and the output.
    fn statics(&mut self) -> (Vec<f64>, Vec3, SimpleBalanceOutput<2>) {
        let v = vec![0.0; self.model.nv];
        let com = self.com();
        let out = self.step(&v, com);
        (v, com, out)
    }

    /// One controller step at velocity `v` toward the desired DCM `r_x_des`.
    fn step(&mut self, v: &[f64], r_x_des: Vec3) -> SimpleBalanceOutput<2> {
        self.ctrl
            .step(
                self.q.as_slice(),
                v,
                &self.set,
                &BalanceTarget::dcm(r_x_des),
            )
            .unwrap()
    }

    /// The constrained forward dynamics (bolted soles, no Baumgarte terms)
    /// under the controller's last torque at velocity `v`: the contact
    /// wrenches, the acceleration left in `cd`.
    fn constrained(&mut self, cd: &mut ConstrainedDynamics<2>, v: &[f64]) -> [Wrench; 2] {
        cd.solve(
            &self.model,
            &mut self.data,
            self.q.as_slice(),
            v,
            self.ctrl.torque(),
            &self.set,
            &[Wrench::zeros(); 2],
        )
        .unwrap()
    }
}

/// `J_c^T F` (nv) from the controller's Jacobian stack.
fn jt_f(s: &Setup, w: &[Wrench; 2]) -> DVector<f64> {
    let j = s.ctrl.jacobians().stack();
    let mut f = DVector::zeros(12);
    for k in 0..2 {
        for r in 0..6 {
            f[6 * k + r] = w[k][r];
        }
    }
    j.transpose() * f
}

#[test]
fn sole_poses_are_the_nominal_stance() {
    let s = setup();
    let l = s.set.get(0).unwrap().position;
    let r = s.set.get(1).unwrap().position;
    assert!((l - Vec3::new(0.0, 0.044, 0.0)).norm() < 1e-6, "{l}");
    assert!((r - Vec3::new(0.0, -0.044, 0.0)).norm() < 1e-6, "{r}");
}

#[test]
fn statics_full_body_equilibrium_at_nominal_stance() {
    // (a): v = 0, desired DCM = CoM. Then M*0 + h = g(q) = S^T tau + J_c^T F.
    let mut s = setup();
    let nv = s.model.nv;
    let (v, _, out) = s.statics();
    // Body wrench = gravity only (5.108).
    let fb = out.crb.body_wrench_ref;
    assert!((fb - Wrench::new(0.0, 0.0, 7.0 * 9.81, 0.0, 0.0, 0.0)).norm() < 1e-9);
    // Symmetric stance: equal shares.
    assert!((out.distribution.shares[0] - 0.5).abs() < 1e-6);
    let w = out.distribution.wrenches;
    let h = rnea(&s.model, &mut s.data, s.q.as_slice(), &v, &v)
        .unwrap()
        .clone();
    let jtf = jt_f(&s, &w);
    let tau = s.ctrl.torque();
    let mut worst_base: f64 = 0.0;
    let mut worst_joint: f64 = 0.0;
    for i in 0..nv {
        let st = if i < 6 { 0.0 } else { tau[i - 6] };
        let r = (h[i] - st - jtf[i]).abs();
        if i < 6 {
            worst_base = worst_base.max(r);
        } else {
            worst_joint = worst_joint.max(r);
        }
    }
    println!("statics residual: base rows {worst_base:.3e}, joint rows {worst_joint:.3e}");
    assert!(worst_base < 1e-8, "base rows {worst_base}");
    assert!(worst_joint < 1e-8, "joint rows {worst_joint}");
    // The damping term vanishes at rest; gravity compensation is not trivial.
    assert!(s.ctrl.damping_torque().iter().all(|t| t.abs() < 1e-14));
    let gmax = s
        .ctrl
        .gravity_torque()
        .iter()
        .fold(0.0f64, |a, t| a.max(t.abs()));
    let tau_max = tau.iter().fold(0.0f64, |a, t| a.max(t.abs()));
    println!("statics: largest |g_theta| {gmax:.3} N m, largest |tau| {tau_max:.3} N m");
    assert!(gmax > REGRESSION_PIN_GRAVITY_TORQUE, "g_theta {gmax}");
    // The knees carry load: the torque is not the zero vector.
    assert!(tau_max > REGRESSION_PIN_STATICS_TORQUE, "tau {tau_max}");
}

#[test]
fn statics_constrained_dynamics_holds_still() {
    // Under the statics torque the bolted robot does not accelerate and the
    // contact wrenches are the distributed ones.
    let mut s = setup();
    let (v, _, out) = s.statics();
    let mut cd = ConstrainedDynamics::<2>::new(&s.model, s.frames).unwrap();
    let f = s.constrained(&mut cd, &v);
    let amax = cd.acceleration().iter().fold(0.0f64, |a, x| a.max(x.abs()));
    assert!(amax < 1e-7, "a {amax}");
    for (fk, wk) in f.iter().zip(&out.distribution.wrenches) {
        assert!((fk - wk).norm() < 1e-7);
    }
}

#[test]
fn jsid_statics_matches_controller_and_flags_inconsistent_wrenches() {
    let mut s = setup();
    let (z, _, out) = s.statics();
    let mut jsid = Jsid::<2>::new(&s.model, s.frames).unwrap();
    let r = jsid
        .compute(
            &s.model,
            &mut s.data,
            s.q.as_slice(),
            &z,
            &z,
            &s.set,
            &out.distribution.wrenches,
        )
        .unwrap();
    assert!(r.base_residual.norm() < 1e-8);
    for (a, b) in jsid.torque().iter().zip(s.ctrl.torque()) {
        assert!((a - b).abs() < 1e-10);
    }
    // Half the weight: the spatial dynamics are violated and the residual says so.
    let half = [
        out.distribution.wrenches[0] * 0.5,
        out.distribution.wrenches[1] * 0.5,
    ];
    let r = jsid
        .compute(&s.model, &mut s.data, s.q.as_slice(), &z, &z, &s.set, &half)
        .unwrap();
    assert!((r.base_residual.norm() - 0.5 * 7.0 * 9.81).abs() < 0.5 * 7.0 * 9.81 * 0.2);
}

fn some_velocity(nv: usize) -> Vec<f64> {
    (0..nv)
        .map(|i| 0.3 * ((i as f64) * 1.7).sin() + 0.05 * (i % 3) as f64)
        .collect()
}

#[test]
fn null_space_damping_has_no_contact_space_effect() {
    // (b): J_c M^-1 S^T tau_D = 0, while the undamped M_thetaM K theta_dot
    // would accelerate the contacts; and tau_D dissipates: theta_dot . tau_D < 0.
    let mut s = setup();
    let nv = s.model.nv;
    let v = some_velocity(nv);
    let com = s.com();
    s.step(&v, com);
    let td: Vec<f64> = s.ctrl.damping_torque().to_vec();
    let z = vec![0.0; nv];
    let mut full = vec![0.0; nv];
    full[6..].copy_from_slice(&td);
    let a1 = forward_dynamics(&s.model, &mut s.data, s.q.as_slice(), &z, &full)
        .unwrap()
        .clone();
    let a0 = forward_dynamics(&s.model, &mut s.data, s.q.as_slice(), &z, &z)
        .unwrap()
        .clone();
    let j = s.ctrl.jacobians().stack().clone();
    let eff = &j * (a1 - &a0);
    // The same torque without the projector (-Mbar K theta_dot).
    let m = balance_core::model::crba(&s.model, &mut s.data, s.q.as_slice())
        .unwrap()
        .clone();
    let mbb = m.view((0, 0), (6, 6)).into_owned();
    let mbt = m.view((0, 6), (6, nv - 6)).into_owned();
    let mtt = m.view((6, 6), (nv - 6, nv - 6)).into_owned();
    let mbar = &mtt - mbt.transpose() * mbb.try_inverse().unwrap() * &mbt;
    let u = DVector::from_iterator(nv - 6, v[6..].iter().map(|x| 10.0 * x));
    let raw = -(&mbar * &u);
    let mut full_raw = vec![0.0; nv];
    full_raw[6..].copy_from_slice(raw.as_slice());
    let a2 = forward_dynamics(&s.model, &mut s.data, s.q.as_slice(), &z, &full_raw)
        .unwrap()
        .clone();
    let eff_raw = &j * (a2 - &a0);
    println!(
        "contact-space effect: projected {:.3e}, unprojected {:.3e}",
        eff.norm(),
        eff_raw.norm()
    );
    assert!(eff_raw.norm() > REGRESSION_PIN_UNPROJECTED_EFFECT);
    assert!(eff.norm() < 1e-9 * eff_raw.norm().max(1.0));
    let power: f64 = td.iter().zip(&v[6..]).map(|(t, w)| t * w).sum();
    assert!(power < 0.0, "damping power {power}");
}

#[test]
fn dcm_offset_gives_the_5_107_body_wrench() {
    // (c): r_X^des = r_X + 5 mm in x, at rest.
    let mut s = setup();
    let v = vec![0.0; s.model.nv];
    let com = s.com();
    let des = com + Vec3::new(0.005, -0.002, 0.0);
    let out = s.step(&v, des);
    let w = s.ctrl.crb().omega();
    let expect = w * 300.0 * (des - com);
    assert!((out.crb.vdot_c_ref - expect).norm() < 1e-9);
    let m = s.model.total_mass();
    let f = out.crb.body_wrench_ref.fixed_rows::<3>(0).into_owned();
    assert!((f - m * expect - Vec3::new(0.0, 0.0, m * 9.81)).norm() < 1e-9);
    // The distributed wrenches reproduce the body wrench about the CoM.
    let body = s.set.body_wrench(&out.distribution.wrenches, &com).unwrap();
    assert!((body - out.crb.body_wrench_ref).norm() < 1e-9);
}

#[test]
fn one_step_closed_loop_accelerates_com_toward_desired_dcm() {
    // (d): constrained forward dynamics [M -J^T; J 0][a; F] = [S^T tau - h; -Jdot v]
    // under the commanded torque: the CoM accelerates toward r_X^des.
    let mut s = setup();
    let v = vec![0.0; s.model.nv];
    let com = s.com();
    let mut cd = ConstrainedDynamics::<2>::new(&s.model, s.frames).unwrap();
    for d in [
        Vec3::new(0.002, 0.0, 0.0),
        Vec3::new(-0.002, 0.0, 0.0),
        Vec3::new(0.0, 0.002, 0.0),
        Vec3::new(0.0, -0.002, 0.0),
    ] {
        let out = s.step(&v, com + d);
        let f = s.constrained(&mut cd, &v);
        let jc = com_jacobian(&s.model, &mut s.data, s.q.as_slice()).unwrap();
        let a = DVector::from_column_slice(cd.acceleration());
        let cdd = jc * a;
        let cdd = Vec3::new(cdd[0], cdd[1], cdd[2]);
        let want = out.crb.vdot_c_ref;
        let ratio = cdd.dot(&d) / want.dot(&d);
        // Realized body wrench from the constrained solution.
        let body = s.set.body_wrench(&f, &com).unwrap();
        println!(
            "offset {d:?}: commanded {:.3} m/s^2, realized {:.3} m/s^2 (ratio {ratio:.3}), \
             off-axis {:.3}, realized f_h {:?}",
            want.norm(),
            cdd.dot(&d) / d.norm(),
            (cdd - d * (cdd.dot(&d) / d.norm_squared())).norm(),
            (body[0], body[1])
        );
        assert!(cdd.dot(&d) > 0.0, "CoM accelerates toward the desired DCM");
        // The bolted mechanism realizes about 10% more horizontal force than
        // F_C^ref (the torque is not an exact inverse).
        assert!(
            REGRESSION_PIN_REALIZED_RATIO.contains(&ratio),
            "rough magnitude: ratio {ratio}"
        );
    }
}

#[test]
fn pd_angular_law_runs_and_rejects_bad_input() {
    let settings = SimpleBalanceSettings {
        crb: CrbSettings {
            angular: AngularLaw::Pd {
                k_omega: 20.0,
                k_o: 100.0,
            },
            ..CrbSettings::default()
        },
        ..SimpleBalanceSettings::default()
    };
    let mut s = setup_with(settings);
    let (v, com, out) = s.statics();
    assert!(out.crb.body_wrench_ref.fixed_rows::<3>(3).norm() < 1e-9);
    // Bad inputs are typed errors.
    assert!(matches!(
        s.ctrl
            .step(&s.q.as_slice()[1..], &v, &s.set, &BalanceTarget::dcm(com)),
        Err(Error::DimensionMismatch { .. })
    ));
    let mut bad = v.clone();
    bad[7] = f64::NAN;
    assert!(matches!(
        s.ctrl
            .step(s.q.as_slice(), &bad, &s.set, &BalanceTarget::dcm(com)),
        Err(Error::NonFinite { .. })
    ));
    assert!(
        s.ctrl
            .step(
                s.q.as_slice(),
                &v,
                &s.set,
                &BalanceTarget::dcm(Vec3::new(f64::INFINITY, 0.0, 0.0))
            )
            .is_err()
    );
    let empty = ContactSet::<2>::new();
    assert!(
        s.ctrl
            .step(s.q.as_slice(), &v, &empty, &BalanceTarget::dcm(com))
            .is_err()
    );
}

#[test]
fn single_stance_statics_balances_with_one_foot() {
    // Left foot only, CoM shifted over the left sole by moving the base:
    // the equilibrium still holds (the DCM-GI gives the whole load to it).
    let mut s = setup();
    let nv = s.model.nv;
    s.set.set_active(1, false).unwrap();
    let (_, _, out) = s.statics();
    assert!((out.distribution.shares[0] - 1.0).abs() < 1e-12);
    let h = gravity_torques(&s.model, &mut s.data, s.q.as_slice())
        .unwrap()
        .clone();
    let jtf = jt_f(&s, &out.distribution.wrenches);
    let tau = s.ctrl.torque();
    for i in 0..nv {
        let st = if i < 6 { 0.0 } else { tau[i - 6] };
        assert!((h[i] - st - jtf[i]).abs() < 1e-8);
    }
}
