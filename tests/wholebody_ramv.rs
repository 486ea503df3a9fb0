//! RAM/V (5.92)-(5.100) on the bundled robot: the commanded motion keeps the
//! stance soles still, gives the CoM and the base their references (5.93),
//! (5.94), and the centroidal angular momentum the mode asks for, measured
//! independently with the centroidal momentum matrix and the mixed
//! dynamics' locked inertia.

use balance_core::Vec3;
use balance_core::math::spatial::SpatialVector;
use balance_core::model::{self as m, MixedDynamics};
use balance_core::wholebody::{
    AngularReference, LinkTarget, RamV, RamVOutput, RamVSettings, RamVTarget,
};
use balance_testkit::robots::Hoap2Stance;
use nalgebra::{DVector, Matrix3, Rotation3};

struct Measured {
    /// Twists of the two soles (left, right), world axes.
    soles: [SpatialVector; 2],
    com_velocity: Vec3,
    /// Centroidal angular momentum `l_C` (A_G v).
    angular_momentum: Vec3,
    /// Base angular velocity, world axes.
    base_angular_velocity: Vec3,
    /// Locked inertia `I_C`.
    locked: Matrix3<f64>,
}

fn measure(stance: &mut Hoap2Stance, v: &[f64]) -> Measured {
    let v = DVector::from_column_slice(v);
    let soles = stance.frames.map(|f| stance.frame_twist(f, &v));
    let (model, data, q) = (&stance.model, &mut stance.data, stance.q.as_slice());
    let com_velocity =
        Vec3::from_column_slice((m::com_jacobian(model, data, q).unwrap() * &v).as_slice());
    let mut md = MixedDynamics::new(model).unwrap();
    md.compute(model, data, q, v.as_slice()).unwrap();
    let locked = md.locked_inertia();
    let base = stance.base_rotation();
    Measured {
        soles,
        com_velocity,
        angular_momentum: stance.momentum(&v).fixed_rows::<3>(3).into_owned(),
        base_angular_velocity: base * Vec3::new(v[3], v[4], v[5]),
        locked,
    }
}

/// One RAM/V step at the stance's configuration and what its command does.
fn step(
    stance: &mut Hoap2Stance,
    ramv: &mut RamV,
    target: &RamVTarget<'_>,
) -> (RamVOutput, Measured) {
    let out = ramv
        .step(&stance.model, &mut stance.data, stance.q.as_slice(), target)
        .unwrap();
    let v = ramv.base_velocity().to_vec();
    (out, measure(stance, &v))
}

fn twist_target(angular: AngularReference) -> (RamVTarget<'static>, Vec3) {
    // The torso twist of 5.8.3 at its swiftest: 0.5 rad/s about the vertical.
    let w = Vec3::new(0.0, 0.0, 0.5);
    (
        RamVTarget {
            base_angular_velocity: w,
            angular,
            ..RamVTarget::new(Vec3::zeros())
        },
        w,
    )
}

/// Feedback off, so that the references are the desired values exactly.
fn no_feedback() -> RamVSettings {
    RamVSettings {
        k_com: 0.0,
        k_base: 0.0,
        k_swing: 0.0,
        ..RamVSettings::default()
    }
}

#[test]
fn double_stance_twist_conserving_the_system_angular_momentum() {
    let mut stance = Hoap2Stance::nominal();
    let mut ramv = RamV::new(&stance.model, &stance.frames, &[], no_feedback()).unwrap();
    let (mut target, w) = twist_target(AngularReference::Conserve);
    target.com_velocity = Vec3::new(0.01, -0.02, 0.0);
    let (out, got) = step(&mut stance, &mut ramv, &target);
    for s in &got.soles {
        assert!(s.amax() < 1e-10, "a stance sole moves: {s}");
    }
    assert!((got.com_velocity - target.com_velocity).amax() < 1e-10);
    assert!((got.base_angular_velocity - w).amax() < 1e-10);
    // (5.98): omega_C = 0, so l_C = 0 although the base twists.
    assert!(
        got.angular_momentum.amax() < 1e-10,
        "l_C = {}",
        got.angular_momentum
    );
    assert!(out.system_angular_velocity.amax() < 1e-10);
    assert_eq!(out.delta_omega, -w);
}

#[test]
fn double_stance_twist_in_the_reaction_null_space() {
    let mut stance = Hoap2Stance::nominal();
    let mut ramv = RamV::new(&stance.model, &stance.frames, &[], no_feedback()).unwrap();
    let (target, w) = twist_target(AngularReference::ReactionNullSpace);
    let (out, got) = step(&mut stance, &mut ramv, &target);
    for s in &got.soles {
        assert!(s.amax() < 1e-10);
    }
    // (5.99): the coupling momentum H_C theta_dot is zero, so l_C = I_C
    // omega_B: the system turns with the base.
    let l_crb = got.locked * w;
    assert!(
        (got.angular_momentum - l_crb).amax() < 1e-10,
        "{} vs {l_crb}",
        got.angular_momentum
    );
    assert!((out.system_angular_velocity - w).amax() < 1e-10);
}

#[test]
fn feedback_references_and_the_rolling_foot_term() {
    let mut stance = Hoap2Stance::nominal();
    let settings = RamVSettings::default();
    let mut ramv = RamV::new(&stance.model, &stance.frames, &[], settings).unwrap();
    let com = stance.com();
    let tilt = Rotation3::from_euler_angles(0.0, 0.05, 0.0).into_inner();
    let e = Vec3::new(0.0, -0.04, 0.0); // a rolled stance foot (5.100)
    let target = RamVTarget {
        base_rotation: tilt,
        angular: AngularReference::RollingFoot {
            gain: 20.0,
            error: e,
        },
        ..RamVTarget::new(com + Vec3::new(0.01, 0.0, 0.0))
    };
    let (out, _) = step(&mut stance, &mut ramv, &target);
    // (5.93): K_pC e_pC; (5.94): K_oB log(R_des R^T) (the base starts level
    // in the nominal stance up to the URDF's rounding).
    assert!((out.com_velocity - Vec3::new(0.1, 0.0, 0.0)).amax() < 1e-9);
    let base = stance.base_rotation();
    let e_ob = balance_core::math::spatial::log3(&(tilt * base.transpose()));
    assert!((out.base_angular_velocity - 10.0 * e_ob).amax() < 1e-12);
    // (5.100): omega_C - omega_B = -K_FST e_oST, met by level 3.
    assert!((out.delta_omega + 20.0 * e).amax() < 1e-12);
    let rel = out.system_angular_velocity - out.base_angular_velocity;
    assert!(
        (rel - out.delta_omega).amax() < 1e-10,
        "{rel} vs {}",
        out.delta_omega
    );
}

#[test]
fn single_stance_swing_foot_task_below_the_stance() {
    let mut stance = Hoap2Stance::nominal();
    let [left, right] = stance.frames;
    let mut ramv = RamV::new(&stance.model, &[left], &[right], no_feedback()).unwrap();
    let lift = SpatialVector::new(0.0, 0.0, 0.05, 0.0, 0.1, 0.0);
    let x =
        *m::frame_placement(&stance.model, &mut stance.data, stance.q.as_slice(), right).unwrap();
    let links = [LinkTarget {
        position: x.translation,
        rotation: x.rotation,
        twist: lift,
    }];
    let target = RamVTarget {
        links: &links,
        ..twist_target(AngularReference::Conserve).0
    };
    let (_, got) = step(&mut stance, &mut ramv, &target);
    assert!(got.soles[0].amax() < 1e-10, "the stance sole moves");
    assert!(
        (got.soles[1] - lift).amax() < 1e-10,
        "swing sole {}",
        got.soles[1]
    );
    assert!(got.angular_momentum.amax() < 1e-10);
    // Errors: a missing link target, a non-finite reference.
    let bad = RamVTarget {
        links: &[],
        ..target
    };
    assert!(
        ramv.step(&stance.model, &mut stance.data, stance.q.as_slice(), &bad)
            .is_err()
    );
    let nan = RamVTarget {
        com: Vec3::new(f64::NAN, 0.0, 0.0),
        ..target
    };
    assert!(
        ramv.step(&stance.model, &mut stance.data, stance.q.as_slice(), &nan)
            .is_err()
    );
}
