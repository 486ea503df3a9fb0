//! Dynamics identities on hand-written URDFs, the bundled robot and real
//! humanoids: M symmetric positive definite, `rnea = M a + h`, `h = rnea(q, v, 0)`,
//! `g = rnea(q, 0, 0)`, finite differences of placements, CoM, momentum and
//! `J v` against the Jacobians, `A_G_dot v`, energy as the sum of the links'
//! energies, momentum conservation in free flight, forward dynamics as the
//! inverse of RNEA, analytic double pendulum, (5.91).

use balance_core::model::{self as m, Data, Model, ReferenceFrame};
use balance_testkit::Rng;
use balance_testkit::dynamics::{max_abs, step};
use balance_testkit::robots::{all_models, each_model, floating_models, small_tree};
use balance_testkit::urdf::{double_pendulum_urdf, pendulum_urdf};
use nalgebra::{DMatrix, DVector, Vector3};

fn dv(x: &DVector<f64>) -> &[f64] {
    x.as_slice()
}

#[test]
fn mass_matrix_is_symmetric_positive_definite() {
    for (name, model, mut d, mut rng) in each_model(all_models(), 7) {
        for _ in 0..3 {
            let q = rng.config(&model);
            let mm = m::crba(&model, &mut d, dv(&q)).unwrap().clone();
            assert!(
                (&mm - mm.transpose()).amax() < 1e-12,
                "{name}: M not symmetric"
            );
            let eig = mm.clone().symmetric_eigen().eigenvalues;
            assert!(
                eig.min() > 0.0,
                "{name}: M not positive definite, min eig {}",
                eig.min()
            );
        }
    }
}

#[test]
fn rnea_equals_mass_matrix_times_a_plus_nonlinear_effects() {
    for (name, model, mut d, mut rng) in each_model(all_models(), 11) {
        for _ in 0..3 {
            let (q, v) = rng.state(&model, 2.0);
            let a = rng.vector(model.nv, 3.0);
            let tau = m::rnea(&model, &mut d, dv(&q), dv(&v), dv(&a))
                .unwrap()
                .clone();
            let mm = m::crba(&model, &mut d, dv(&q)).unwrap().clone();
            let h = m::nonlinear_effects(&model, &mut d, dv(&q), dv(&v))
                .unwrap()
                .clone();
            let scale = 1.0 + tau.amax();
            assert!(
                (&tau - (&mm * &a + &h)).amax() < 1e-11 * scale,
                "{name}: rnea != M a + h"
            );
            let zero = DVector::zeros(model.nv);
            let h2 = m::rnea(&model, &mut d, dv(&q), dv(&v), dv(&zero))
                .unwrap()
                .clone();
            assert!(
                (&h - &h2).amax() < 1e-12 * scale,
                "{name}: h != rnea(q, v, 0)"
            );
            let g = m::gravity_torques(&model, &mut d, dv(&q)).unwrap().clone();
            let g2 = m::rnea(&model, &mut d, dv(&q), dv(&zero), dv(&zero))
                .unwrap()
                .clone();
            assert!(
                (&g - &g2).amax() < 1e-12 * scale,
                "{name}: g != rnea(q, 0, 0)"
            );
            assert!(g.amax() > 0.0, "{name}: gravity torques vanish");
            // Forward dynamics inverts RNEA.
            let ddq = m::forward_dynamics(&model, &mut d, dv(&q), dv(&v), dv(&tau))
                .unwrap()
                .clone();
            assert!(
                (&ddq - &a).amax() < 1e-8 * (1.0 + a.amax()),
                "{name}: FD(RNEA(a)) != a"
            );
        }
    }
}

#[test]
fn double_pendulum_matches_its_analytic_mass_matrix_and_gravity() {
    let (m1, m2, l1, lc1, lc2, i1, i2) = (1.3, 0.7, 0.5, 0.2, 0.3, 0.011, 0.023);
    let model =
        Model::from_urdf_str(&double_pendulum_urdf(m1, m2, l1, lc1, lc2, i1, i2), false).unwrap();
    assert_eq!((model.nq, model.nv), (2, 2));
    assert_eq!(
        model.joint_names().collect::<Vec<_>>(),
        ["shoulder", "elbow"]
    );
    let mut d = model.create_data();
    for (t1, t2) in [(0.0, 0.0), (0.4, -1.1), (2.0, 0.7)] {
        let q = [t1, t2];
        let mm = m::crba(&model, &mut d, &q).unwrap();
        let c2 = f64::cos(t2);
        let m11 = i1 + i2 + m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2.0 * l1 * lc2 * c2);
        let m12 = i2 + m2 * (lc2 * lc2 + l1 * lc2 * c2);
        let m22 = i2 + m2 * lc2 * lc2;
        assert!(
            (mm[(0, 0)] - m11).abs() < 1e-12,
            "M11 {} vs {m11}",
            mm[(0, 0)]
        );
        assert!((mm[(0, 1)] - m12).abs() < 1e-12);
        assert!((mm[(1, 1)] - m22).abs() < 1e-12);
        // Hanging down along -z, rotation about +y: potential
        // V = -g (m1 lc1 cos t1 + m2 (l1 cos t1 + lc2 cos(t1 + t2))), g = dV/dq.
        let g = m::gravity_torques(&model, &mut d, &q).unwrap();
        let gr = 9.81;
        let g1 =
            gr * (m1 * lc1 * f64::sin(t1) + m2 * (l1 * f64::sin(t1) + lc2 * f64::sin(t1 + t2)));
        let g2 = gr * m2 * lc2 * f64::sin(t1 + t2);
        assert!(
            (g[0] - g1).abs() < 1e-12 && (g[1] - g2).abs() < 1e-12,
            "g {g} vs {g1} {g2}"
        );
    }
}

#[test]
fn pendulum_period_constant_and_tip_frame() {
    let (mass, l, ic) = (2.0, 0.8, 0.01);
    let model = Model::from_urdf_str(&pendulum_urdf(mass, l, ic), false).unwrap();
    let mut d = model.create_data();
    let mm = m::crba(&model, &mut d, &[0.3]).unwrap()[(0, 0)];
    assert!((mm - (ic + mass * l * l)).abs() < 1e-14);
    // Pendulum dynamics: ddq = -(m g l / I) sin q.
    let q = 1e-4;
    let ddq = m::forward_dynamics(&model, &mut d, &[q], &[0.0], &[0.0]).unwrap()[0];
    let expected = -(mass * 9.81 * l / (ic + mass * l * l)) * f64::sin(q);
    assert!((ddq - expected).abs() < 1e-9 * expected.abs());
    let arm = model.frame_id("arm").unwrap();
    let c = *m::center_of_mass(&model, &mut d, &[std::f64::consts::FRAC_PI_2]).unwrap();
    // Rotating +90 deg about y moves the CoM from -z to -x.
    assert!((c - Vector3::new(-l, 0.0, 0.0)).norm() < 1e-12, "{c}");
    let x = m::frame_placement(&model, &mut d, &[0.0], arm).unwrap();
    assert!(x.translation.norm() < 1e-15);
}

/// Finite difference of frame placements along `integrate` vs the frame
/// Jacobian (world-aligned and local), and of `J v` for `J_dot v`.
#[test]
fn frame_jacobians_match_finite_differences() {
    for (name, model, mut d, mut rng) in each_model(all_models(), 23) {
        let (q, v) = rng.state(&model, 1.0);
        let h = 1e-6;
        for fid in (0..model.frames.len()).step_by(1 + model.frames.len() / 7) {
            let x0 = *m::frame_placement(&model, &mut d, dv(&q), fid).unwrap();
            let qp = step(&model, &q, &v, h);
            let qm = step(&model, &q, &v, -h);
            let xp = *m::frame_placement(&model, &mut d, dv(&qp), fid).unwrap();
            let xm = *m::frame_placement(&model, &mut d, dv(&qm), fid).unwrap();
            let pdot = (xp.translation - xm.translation) / (2.0 * h);
            let rdot = (xp.rotation - xm.rotation) / (2.0 * h);
            let w = rdot * x0.rotation.transpose(); // [omega]x
            let omega = Vector3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)]);
            let j = m::frame_jacobian(
                &model,
                &mut d,
                dv(&q),
                fid,
                ReferenceFrame::LocalWorldAligned,
            )
            .unwrap()
            .clone();
            let jv = &j * &v;
            let tol = 1e-6 * (1.0 + jv.amax());
            assert!(
                (jv.fixed_rows::<3>(0) - pdot).amax() < tol,
                "{name} frame {fid}: linear"
            );
            assert!(
                (jv.fixed_rows::<3>(3) - omega).amax() < tol,
                "{name} frame {fid}: angular"
            );
            let jl = m::frame_jacobian(&model, &mut d, dv(&q), fid, ReferenceFrame::Local)
                .unwrap()
                .clone();
            let jlv = &jl * &v;
            let rt = x0.rotation.transpose();
            assert!(
                (jlv.fixed_rows::<3>(0) - rt * pdot).amax() < tol,
                "{name}: local linear"
            );
            assert!(
                (jlv.fixed_rows::<3>(3) - rt * omega).amax() < tol,
                "{name}: local angular"
            );
            let tw = m::frame_velocity(
                &model,
                &mut d,
                dv(&q),
                dv(&v),
                fid,
                ReferenceFrame::LocalWorldAligned,
            )
            .unwrap();
            assert!((tw.linear - jv.fixed_rows::<3>(0)).amax() < 1e-12 * (1.0 + jv.amax()));
            // J_dot v: d/dt (J(q) v) along q(t) = q (+) v t with v constant.
            let jp = m::frame_jacobian(
                &model,
                &mut d,
                dv(&qp),
                fid,
                ReferenceFrame::LocalWorldAligned,
            )
            .unwrap()
            .clone();
            let jm = m::frame_jacobian(
                &model,
                &mut d,
                dv(&qm),
                fid,
                ReferenceFrame::LocalWorldAligned,
            )
            .unwrap()
            .clone();
            let fd = (&jp * &v - &jm * &v) / (2.0 * h);
            let jdv = m::frame_jdot_v(&model, &mut d, dv(&q), dv(&v), fid).unwrap();
            let err = (fd - DVector::from_column_slice(jdv.as_slice())).amax();
            assert!(
                err < 1e-5 * (1.0 + jdv.amax()),
                "{name} frame {fid}: J_dot v off by {err}"
            );
        }
    }
}

#[test]
fn com_jacobian_and_velocity_match_finite_differences() {
    for (name, model, mut d, mut rng) in each_model(all_models(), 5) {
        let (q, v) = rng.state(&model, 1.0);
        let h = 1e-6;
        let cp = *m::center_of_mass(&model, &mut d, dv(&step(&model, &q, &v, h))).unwrap();
        let cm = *m::center_of_mass(&model, &mut d, dv(&step(&model, &q, &v, -h))).unwrap();
        let fd = (cp - cm) / (2.0 * h);
        let jc = m::com_jacobian(&model, &mut d, dv(&q)).unwrap().clone();
        let jv = &jc * &v;
        assert!(
            (jv - DVector::from_column_slice(fd.as_slice())).amax() < 1e-7,
            "{name}: Jcom"
        );
        let vc = *m::center_of_mass_velocity(&model, &mut d, dv(&q), dv(&v)).unwrap();
        assert!((vc - fd).amax() < 1e-7, "{name}: vcom");
    }
}

/// Link momenta and energies from the kinematics alone (world frame).
fn link_sums(
    model: &Model,
    d: &mut Data,
    q: &DVector<f64>,
    v: &DVector<f64>,
) -> (Vector3<f64>, Vector3<f64>, f64) {
    // Twist of each joint frame in world-aligned axes at its origin, via
    // frame_velocity on a frame of that joint.
    let mut lin = Vector3::zeros();
    let mut ang = Vector3::zeros();
    let mut e = 0.0;
    m::forward_kinematics(model, d, dv(q)).unwrap();
    for (fid, f) in model.frames.iter().enumerate() {
        // One frame per joint: the first frame attached to it.
        if model
            .frames
            .iter()
            .position(|g| g.parent_joint == f.parent_joint)
            != Some(fid)
            || f.parent_joint == 0
        {
            continue;
        }
        let j = &model.joints[f.parent_joint];
        let tw = m::frame_velocity(model, d, dv(q), dv(v), fid, ReferenceFrame::Local).unwrap();
        // Body twist at the joint frame in local axes.
        let vj = f.placement.act_motion(&tw);
        let xj = d.world_from_joint[f.parent_joint];
        let c_local = j.inertia.com;
        let vcom = xj.rotation * (vj.linear + vj.angular.cross(&c_local));
        let w = xj.rotation * vj.angular;
        let c = xj.act_point(&c_local);
        let iw = xj.rotation * j.inertia.rotational * xj.rotation.transpose();
        lin += vcom * j.inertia.mass;
        ang += c.cross(&(vcom * j.inertia.mass)) + iw * w;
        e += 0.5 * j.inertia.mass * vcom.norm_squared() + 0.5 * w.dot(&(iw * w));
    }
    (lin, ang, e)
}

#[test]
fn kinetic_energy_and_momentum_equal_sums_over_links() {
    for (name, model, mut d, mut rng) in each_model(all_models(), 99) {
        let (q, v) = rng.state(&model, 1.5);
        let (lin, ang_o, e_links) = link_sums(&model, &mut d, &q, &v);
        let mm = m::crba(&model, &mut d, dv(&q)).unwrap().clone();
        let e_m = 0.5 * v.dot(&(&mm * &v));
        let e = m::kinetic_energy(&model, &mut d, dv(&q), dv(&v)).unwrap();
        assert!(
            (e - e_m).abs() < 1e-11 * (1.0 + e),
            "{name}: KE {e} vs v'Mv/2 {e_m}"
        );
        assert!(
            (e - e_links).abs() < 1e-11 * (1.0 + e),
            "{name}: KE {e} vs links {e_links}"
        );
        let ag = m::centroidal_momentum_matrix(&model, &mut d, dv(&q))
            .unwrap()
            .clone();
        let com = d.com;
        let hg = &ag * &v;
        let ang_c = ang_o - com.cross(&lin);
        assert!(
            (hg.fixed_rows::<3>(0) - lin).amax() < 1e-11 * (1.0 + lin.amax()),
            "{name}: linear momentum"
        );
        assert!(
            (hg.fixed_rows::<3>(3) - ang_c).amax() < 1e-11 * (1.0 + ang_c.amax()),
            "{name}: angular momentum"
        );
        let c = m::centroidal_dynamics(&model, &mut d, dv(&q), dv(&v)).unwrap();
        assert!((c.momentum.linear - lin).amax() < 1e-11 * (1.0 + lin.amax()));
        assert!((c.momentum.angular - ang_c).amax() < 1e-11 * (1.0 + ang_c.amax()));
    }
}

/// `A_G` vs the time derivative of the momentum along a trajectory and
/// `A_G_dot v` by finite differences (v held constant in Pinocchio's
/// coordinates, so d/dt (A_G v) = A_G_dot v).
#[test]
fn centroidal_momentum_rate_matches_finite_differences() {
    for (name, model, mut d, mut rng) in each_model(floating_models(), 31) {
        let (q, v) = rng.state(&model, 1.0);
        let h = 1e-6;
        let agp = m::centroidal_momentum_matrix(&model, &mut d, dv(&step(&model, &q, &v, h)))
            .unwrap()
            * &v;
        let agm = m::centroidal_momentum_matrix(&model, &mut d, dv(&step(&model, &q, &v, -h)))
            .unwrap()
            * &v;
        let fd = (agp - agm) / (2.0 * h);
        let c = m::centroidal_dynamics(&model, &mut d, dv(&q), dv(&v)).unwrap();
        let bias = DVector::from_column_slice(c.momentum_bias.to_vector().as_slice());
        assert!(
            (&fd - &bias).amax() < 1e-5 * (1.0 + bias.amax()),
            "{name}: A_G_dot v {fd} vs {bias}"
        );
        // The rate of the momentum equals the external wrench: with gravity and
        // no contact, h_dot = [m g; 0] about the CoM. rnea's base wrench is the
        // external wrench needed: check d/dt (A_G v) = A_G a + A_G_dot v = [m g; 0]
        // for the free-fall acceleration a = FD(q, v, 0).
        let a = m::forward_dynamics(&model, &mut d, dv(&q), dv(&v), &vec![0.0; model.nv])
            .unwrap()
            .clone();
        let ag = m::centroidal_momentum_matrix(&model, &mut d, dv(&q))
            .unwrap()
            .clone();
        let rate = &ag * &a + &bias;
        let mg = c.mass * -9.81;
        let want = DVector::from_column_slice(&[0.0, 0.0, mg, 0.0, 0.0, 0.0]);
        assert!(
            (&rate - want).amax() < 1e-8 * c.mass * 9.81,
            "{name}: free-fall momentum rate {rate}"
        );
    }
}

/// Free flight, no gravity, zero torque: RK4 on forward dynamics conserves
/// the momentum about the CoM (and its linear part), computed from the links.
#[test]
fn free_flight_conserves_momentum() {
    // The small tree, the bundled robot and the first humanoid (G1): RK4 is
    // costly in the debug build.
    for (name, mut model) in floating_models().into_iter().take(3) {
        model.gravity = Vector3::zeros();
        let mut d = model.create_data();
        let mut rng = Rng::new(3);
        let mut q = rng.config(&model);
        let mut v = rng.vector(model.nv, 1.0);
        let tau = vec![0.0; model.nv];
        let momentum = |q: &DVector<f64>, v: &DVector<f64>, d: &mut Data| {
            let (lin, ang_o, _) = link_sums(&model, d, q, v);
            // Angular momentum about the world origin is conserved too.
            (lin, ang_o)
        };
        let (l0, a0) = momentum(&q, &v, &mut d);
        let e0 = m::kinetic_energy(&model, &mut d, dv(&q), dv(&v)).unwrap();
        let dt = 1e-3;
        let mut fd = |q: &DVector<f64>, v: &DVector<f64>| {
            m::forward_dynamics(&model, &mut d, dv(q), dv(v), &tau)
                .unwrap()
                .clone()
        };
        for _ in 0..200 {
            // RK4 on (q, v) with q advanced on the manifold.
            let k1v = fd(&q, &v);
            let k1q = v.clone();
            let q2 = step(&model, &q, &k1q, dt / 2.0);
            let k2q = &v + &k1v * (dt / 2.0);
            let k2v = fd(&q2, &k2q);
            let q3 = step(&model, &q, &k2q, dt / 2.0);
            let k3q = &v + &k2v * (dt / 2.0);
            let k3v = fd(&q3, &k3q);
            let q4 = step(&model, &q, &k3q, dt);
            let k4q = &v + &k3v * dt;
            let k4v = fd(&q4, &k4q);
            let dq = (&k1q + &k2q * 2.0 + &k3q * 2.0 + &k4q) / 6.0;
            q = step(&model, &q, &dq, dt);
            v = &v + (&k1v + &k2v * 2.0 + &k3v * 2.0 + &k4v) * (dt / 6.0);
        }
        let mut d2 = model.create_data();
        let (l1, a1) = momentum(&q, &v, &mut d2);
        let e1 = m::kinetic_energy(&model, &mut d2, dv(&q), dv(&v)).unwrap();
        let s = 1.0 + l0.norm() + a0.norm();
        eprintln!(
            "{name}: |dL| {:.2e}, |dH| {:.2e}, dE {:.2e}",
            (l1 - l0).norm(),
            (a1 - a0).norm(),
            e1 - e0
        );
        assert!(
            (l1 - l0).norm() < 1e-6 * s,
            "{name}: linear momentum drift {}",
            (l1 - l0).norm()
        );
        assert!(
            (a1 - a0).norm() < 1e-6 * s,
            "{name}: angular momentum drift {}",
            (a1 - a0).norm()
        );
        assert!(
            (e1 - e0).abs() < 1e-6 * (1.0 + e0),
            "{name}: energy drift {}",
            e1 - e0
        );
        assert!(
            l0.norm() > 1e-3 && a0.norm() > 1e-3,
            "{name}: trivial momentum"
        );
    }
}

/// (5.91) and the CRB inertia: `L_C = I_C omega_B + H_C theta_dot`, so
/// `J_omega theta_dot = omega_C - omega_B`; a rigid rotation of the locked
/// robot has `L_C = I_C omega`.
#[test]
fn coupling_inertia_and_system_angular_velocity() {
    for (name, model, mut d, mut rng) in each_model(floating_models(), 77) {
        let (q, v) = rng.state(&model, 1.0);
        let nj = model.nv - 6;
        let mut hc = DMatrix::zeros(3, nj);
        let mut jw = DMatrix::zeros(3, nj);
        let ic = m::coupling_inertia(&model, &mut d, dv(&q), &mut hc, &mut jw).unwrap();
        let c = m::centroidal_dynamics(&model, &mut d, dv(&q), dv(&v)).unwrap();
        assert!((c.locked_inertia - ic).amax() < 1e-12);
        // Base angular velocity in the world: R_B * v[3..6].
        let rb = d.world_from_joint[1].rotation;
        let omega_b = rb * Vector3::new(v[3], v[4], v[5]);
        let theta_dot = v.rows(6, nj).into_owned();
        let lhs = &jw * &theta_dot;
        let rhs = c.system_angular_velocity - omega_b;
        assert!(
            (lhs - DVector::from_column_slice(rhs.as_slice())).amax() < 1e-10 * (1.0 + rhs.amax()),
            "{name}: (5.91)"
        );
        // Rigid rotation (theta_dot = 0, base origin velocity arbitrary).
        let mut vr = v.clone();
        vr.rows_mut(6, nj).fill(0.0);
        let cr = m::centroidal_dynamics(&model, &mut d, dv(&q), dv(&vr)).unwrap();
        let wr = rb * Vector3::new(vr[3], vr[4], vr[5]);
        assert!(
            (cr.momentum.angular - ic * wr).amax() < 1e-10 * (1.0 + cr.momentum.angular.amax()),
            "{name}: L_C = I_C w"
        );
        assert!(
            (cr.system_angular_velocity - wr).amax() < 1e-10,
            "{name}: omega_C of a rigid body"
        );
    }
}

#[test]
fn integrate_and_difference_are_inverse() {
    for (name, model, _, mut rng) in each_model(all_models(), 13) {
        let (q, v) = rng.state(&model, 0.8);
        let q1 = step(&model, &q, &v, 1.0);
        let mut back = vec![0.0; model.nv];
        m::difference(&model, dv(&q), dv(&q1), &mut back).unwrap();
        assert!(
            max_abs(back.iter(), v.iter()) < 1e-10,
            "{name}: difference(integrate) != v"
        );
    }
}

#[test]
fn fixed_joints_merge_inertia_but_keep_frames() {
    let model = small_tree(true);
    // 8 links, 5 moving joints + root: universe, root_joint, hip, knee, ankle, slide, wheel.
    assert_eq!(model.frames.len(), 8);
    assert_eq!(model.njoints(), 7);
    assert_eq!(model.nq, 7 + 3 + 1 + 2);
    assert_eq!(model.nv, 6 + 3 + 1 + 1);
    assert_eq!(
        model.joint_names().collect::<Vec<_>>(),
        ["hip", "knee", "ankle", "slide", "wheel_joint"]
    );
    let total: f64 = 3.0 + 1.2 + 0.8 + 0.4 + 0.3 + 0.5 + 0.2;
    assert!((model.total_mass() - total).abs() < 1e-12);
    let slide = model.joint_id("slide").unwrap();
    assert!(
        (model.joints[slide].inertia.mass - 0.7).abs() < 1e-12,
        "camera merged into slider"
    );
    let sole = model.frame_id("sole").unwrap();
    assert_eq!(
        model.frames[sole].parent_joint,
        model.joint_id("ankle").unwrap()
    );
    assert_eq!(model.velocity_limit[6], 5.0);
    assert_eq!(model.effort_limit[6], 10.0);
    assert_eq!(
        (model.lower_position_limit[7], model.upper_position_limit[7]),
        (-2.0, 2.0)
    );
}
