//! A tiny closed loop without a simulator: the Fig. 5.25 controller (5.128)
//! on the bundled robot with both feet held by bilateral contacts, the
//! constrained forward dynamics integrated for 1 s (semi-implicit Euler,
//! Baumgarte terms against drift). After an initial CoM velocity the DCM
//! error decays.

use balance_core::Vec3;
use balance_core::contact::Wrench;
use balance_core::model::{
    ReferenceFrame, center_of_mass_velocity, frame_placement, frame_velocity, integrate,
};
use balance_core::stabilizer::crb::AngularLaw;
use balance_core::wholebody::{BalanceTarget, ConstrainedDynamics, SimpleBalanceSettings};
use balance_testkit::robots::Hoap2Stance;
use nalgebra::{DMatrix, DVector};

/// Regression pin (m): the initial velocity below (projected onto the
/// contact constraints) puts the DCM more than this from its target, so that
/// the decay is measurable. Measured 2026-12-19 at f138cbd: 7.8 mm.
const REGRESSION_PIN_INITIAL_DCM_ERROR: f64 = 0.004;

/// The literal damper of 5.10.4, `ldot_B^ref = -D_omega omega_B` (N m s).
fn moment(d_omega: f64) -> AngularLaw {
    AngularLaw::Damping { d_omega }
}

/// Runs the loop for `duration` s with step `dt`; returns the initial DCM
/// error and the error at every tenth of the run.
fn run(k_x: f64, angular: AngularLaw, dt: f64, duration: f64) -> (f64, Vec<f64>) {
    let mut settings = SimpleBalanceSettings::default();
    settings.crb.k_x = k_x;
    settings.crb.angular = angular;
    let mut stance = Hoap2Stance::nominal();
    let mut ctrl = stance.balance_controller(settings);
    let r_x_des = stance.com();
    let Hoap2Stance {
        model,
        mut data,
        mut q,
        frames,
        set,
    } = stance;
    let nv = model.nv;
    let soles: Vec<_> = frames
        .iter()
        .map(|&f| *frame_placement(&model, &mut data, q.as_slice(), f).unwrap())
        .collect();
    let target = BalanceTarget::dcm(r_x_des);
    let mut cd = ConstrainedDynamics::<2>::new(&model, frames).unwrap();

    // Initial velocity: base moving 0.05 m/s forward and 0.03 m/s left, plus
    // some arm motion, projected onto the contact constraints J_c v = 0.
    ctrl.step(q.as_slice(), &vec![0.0; nv], &set, &target)
        .unwrap();
    let j: DMatrix<f64> = ctrl.jacobians().stack().clone();
    let mut v0 = DVector::zeros(nv);
    v0[0] = 0.05;
    v0[1] = 0.03;
    for i in 18..nv {
        v0[i] = 0.2 * ((i as f64) * 0.7).sin();
    }
    // Keep the base velocity, correct the joint rates only (the legs follow).
    let jt = j.columns(6, nv - 6).into_owned();
    let jjt = &jt * jt.transpose();
    let corr = jt.transpose() * jjt.cholesky().unwrap().solve(&(&j * &v0));
    let mut v = v0.clone();
    for i in 6..nv {
        v[i] -= corr[i - 6];
    }
    assert!((&j * &v).norm() < 1e-9);

    let omega = ctrl.crb().omega();
    let dcm_err = |rc: Vec3, vc: Vec3| (rc + vc / omega - r_x_des).norm();
    let vc0 = *center_of_mass_velocity(&model, &mut data, q.as_slice(), v.as_slice()).unwrap();
    let e0 = dcm_err(data.com, vc0);
    assert!(
        e0 > REGRESSION_PIN_INITIAL_DCM_ERROR,
        "initial DCM error {e0}"
    );

    let n_steps = (duration / dt).round() as usize;
    let every = n_steps / 10;
    let (kp, kd) = (400.0_f64 * 400.0, 2.0 * 400.0);
    let mut q_next = q.clone();
    let mut errs = Vec::new();
    for step in 0..n_steps {
        if ctrl
            .step(q.as_slice(), v.as_slice(), &set, &target)
            .is_err()
        {
            // Diverged (non-finite or singular): report an infinite error.
            errs.resize(10, f64::INFINITY);
            return (e0, errs);
        }
        // Baumgarte: b_k = -kp e_k - kd (J_k v) (position/orientation errors of the soles).
        let mut b = [Wrench::zeros(); 2];
        for (k, &f) in frames.iter().enumerate() {
            let p = *frame_placement(&model, &mut data, q.as_slice(), f).unwrap();
            let ep = p.translation - soles[k].translation;
            let eo =
                balance_core::stabilizer::crb::orientation_error(&soles[k].rotation, &p.rotation);
            let tw = frame_velocity(
                &model,
                &mut data,
                q.as_slice(),
                v.as_slice(),
                f,
                ReferenceFrame::LocalWorldAligned,
            )
            .unwrap();
            let bl = -kp * ep - kd * tw.linear;
            let ba = kp * eo - kd * tw.angular;
            b[k] = Wrench::new(bl.x, bl.y, bl.z, ba.x, ba.y, ba.z);
        }
        if cd
            .solve(
                &model,
                &mut data,
                q.as_slice(),
                v.as_slice(),
                ctrl.torque(),
                &set,
                &b,
            )
            .is_err()
        {
            errs.resize(10, f64::INFINITY);
            return (e0, errs);
        }
        for (vi, ai) in v.iter_mut().zip(cd.acceleration()) {
            *vi += ai * dt;
        }
        integrate(
            &model,
            q.as_slice(),
            v.as_slice(),
            dt,
            q_next.as_mut_slice(),
        )
        .unwrap();
        q.copy_from(&q_next);
        if step % every == every - 1 {
            let vc =
                *center_of_mass_velocity(&model, &mut data, q.as_slice(), v.as_slice()).unwrap();
            errs.push(dcm_err(data.com, vc));
        }
    }
    (e0, errs)
}

#[test]
fn dcm_error_decays_with_the_chapter_gains() {
    // k_X = 300, D_omega = 50 (example of 5.10.4). The angular damper is a
    // very fast mode on this 7 kg robot (the pelvis alone is light), so the
    // explicit integration needs a step below ~0.15 ms (1e-4 s here); 0.1 s
    // suffice (k_X = 300).
    let (e0, errs) = run(300.0, moment(50.0), 1e-4, 0.1);
    println!("k_X 300, D_omega 50, dt 0.1 ms: initial {e0:.3e} m, every 0.01 s: {errs:?}");
    let e_end = *errs.last().unwrap();
    assert!(errs.iter().all(|e| e.is_finite()));
    assert!(
        e_end < 1e-3 * e0,
        "DCM error at 0.1 s {e_end} vs initial {e0}"
    );
}

#[test]
fn regression_pin_literal_angular_damper_is_too_stiff_for_a_1khz_explicit_loop() {
    // Not a claim of the chapter: a fact about the gains on this robot that a
    // 1 kHz loop must respect, measured 2026-12-19 at f138cbd. D_omega = 50
    // N m s diverges at dt = 1 ms (explicit Euler, i.e. a zero-order hold on
    // the torque; measured: the state is no longer finite within the first
    // 10 ms), D_omega = 1 N m s keeps the DCM error decaying over 1 s.
    let (_, errs) = run(300.0, moment(50.0), 1e-3, 0.1);
    println!("k_X 300, D_omega 50 N m s, dt 1 ms: every 0.01 s: {errs:?}");
    assert!(!errs.last().unwrap().is_finite() || *errs.last().unwrap() > 1.0);
    let (e0, errs) = run(300.0, moment(1.0), 1e-3, 1.0);
    println!("k_X 300, D_omega 1, dt 1 ms: initial {e0:.3e} m, every 0.1 s: {errs:?}");
    assert!(errs.iter().all(|e| e.is_finite()));
    assert!(*errs.last().unwrap() < 1e-3 * e0);
}

#[test]
fn chapter_damper_as_the_5_106_velocity_gain_is_stable_at_1khz() {
    // The default of SimpleBalanceSettings: D_omega = 50 read as the
    // angular-velocity gain of (5.106) (1/s), mapped to a moment by the
    // locked inertia I_C. Unlike the literal moment law above, it keeps the
    // DCM error decaying at dt = 1 ms with the chapter's numbers.
    let default = SimpleBalanceSettings::<2>::default().crb.angular;
    assert_eq!(
        default,
        AngularLaw::Pd {
            k_omega: 50.0,
            k_o: 0.0
        }
    );
    let (e0, errs) = run(300.0, default, 1e-3, 1.0);
    println!("k_X 300, D_omega 50 1/s, dt 1 ms: initial {e0:.3e} m, every 0.1 s: {errs:?}");
    assert!(errs.iter().all(|e| e.is_finite()));
    assert!(*errs.last().unwrap() < 1e-3 * e0);
}
