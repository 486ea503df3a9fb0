//! Resolved momentum control (5.85)-(5.87) on the bundled robot: the
//! controlled momentum components and the foot twists are met exactly
//! (measured with the centroidal momentum matrix and the foot Jacobians),
//! and the flaw of 5.8.2/5.8.3: with the whole momentum controlled a swift
//! base twist is not followed, while RAM/V follows it.

use balance_core::Vec3;
use balance_core::math::spatial::SpatialVector;
use balance_core::wholebody::{
    RamV, RamVSettings, RamVTarget, ResolvedMomentum, ResolvedMomentumSettings,
};
use balance_testkit::robots::Hoap2Stance;
use nalgebra::DVector;

/// The base reference `[V_B; theta_dot_free]`: a 0.5 rad/s twist about the
/// vertical (the base frame of the nominal stance is level), free joints
/// still.
fn twist_reference(rm: &ResolvedMomentum) -> Vec<f64> {
    let mut r = vec![0.0; 6 + rm.free_joints().len()];
    r[5] = 0.5;
    r
}

/// One step at the stance's configuration: `v`, or the error.
fn rm_step(
    rm: &mut ResolvedMomentum,
    stance: &mut Hoap2Stance,
    l: &SpatialVector,
    twists: &[SpatialVector],
    reference: &[f64],
) -> balance_core::Result<DVector<f64>> {
    let (model, data, q) = (&stance.model, &mut stance.data, stance.q.as_slice());
    rm.step(model, data, q, l, twists, reference)
        .map(DVector::from_column_slice)
}

#[test]
fn controlled_momentum_and_foot_twists_are_met() {
    let mut stance = Hoap2Stance::nominal();
    let feet = stance.frames;
    let mut rm =
        ResolvedMomentum::new(&stance.model, &feet, ResolvedMomentumSettings::default()).unwrap();
    assert_eq!(rm.legs().len(), 2);
    assert_eq!(rm.free_joints().len(), stance.model.nv - 6 - 12);
    // Double stance, CoM moving forward at 2 cm/s: P = M v_C.
    let mass = stance.model.total_mass();
    let l_ref = SpatialVector::new(0.02 * mass, 0.0, 0.0, 0.0, 0.0, 0.0);
    let still = [SpatialVector::zeros(); 2];
    let base_ref = twist_reference(&rm);
    let v = rm_step(&mut rm, &mut stance, &l_ref, &still, &base_ref).unwrap();
    assert!((stance.momentum(&v) - l_ref).amax() < 1e-10);
    for f in feet {
        assert!(
            stance.frame_twist(f, &v).amax() < 1e-10,
            "a stance foot moves"
        );
    }
    // Single support: the right foot lifts at 5 cm/s while the left stays.
    let lift = SpatialVector::new(0.0, 0.0, 0.05, 0.0, 0.0, 0.0);
    let v = rm_step(
        &mut rm,
        &mut stance,
        &l_ref,
        &[SpatialVector::zeros(), lift],
        &base_ref,
    )
    .unwrap();
    assert!(stance.frame_twist(feet[0], &v).amax() < 1e-10);
    assert!((stance.frame_twist(feet[1], &v) - lift).amax() < 1e-10);
    assert!((stance.momentum(&v) - l_ref).amax() < 1e-10);
    // Errors: one foot twist for two feet, a non-finite reference.
    assert!(rm_step(&mut rm, &mut stance, &l_ref, &still[..1], &base_ref).is_err());
    let nan = SpatialVector::repeat(f64::NAN);
    assert!(rm_step(&mut rm, &mut stance, &nan, &still, &base_ref).is_err());
}

#[test]
fn a_swift_base_twist_is_lost_under_resolved_momentum_but_kept_by_ramv() {
    let mut stance = Hoap2Stance::nominal();
    let feet = stance.frames;
    let still = [SpatialVector::zeros(); 2];
    let zero = SpatialVector::zeros();
    // The base angular velocity about z of v (base axes = world axes here,
    // the nominal base being level up to rounding).
    let yaw_error = |rm: &mut ResolvedMomentum, stance: &mut Hoap2Stance| {
        let r = twist_reference(rm);
        let v = rm_step(rm, stance, &zero, &still, &r).unwrap();
        (v[5] - 0.5).abs()
    };
    let mut all =
        ResolvedMomentum::new(&stance.model, &feet, ResolvedMomentumSettings::default()).unwrap();
    let relaxed_settings = ResolvedMomentumSettings {
        controlled: [true, true, true, true, true, false],
        ..ResolvedMomentumSettings::default()
    };
    let mut relaxed = ResolvedMomentum::new(&stance.model, &feet, relaxed_settings).unwrap();
    let e_all = yaw_error(&mut all, &mut stance);
    let e_relaxed = yaw_error(&mut relaxed, &mut stance);
    // With L_C = 0 held, the base reference only acts in N(T_B): the twist
    // is not followed (5.8.2); relaxing L_z lets it through.
    // Measured: 0.28 rad/s of the 0.5 lost, against 5e-5 relaxed.
    assert!(
        e_all > 0.1,
        "tracking error with the whole momentum controlled: {e_all}"
    );
    assert!(e_relaxed < 1e-3, "relaxed: {e_relaxed}");
    // RAM/V with (5.98) keeps L_C = 0 and still turns the base as asked.
    let mut ramv = RamV::new(
        &stance.model,
        &feet,
        &[],
        RamVSettings {
            k_com: 0.0,
            k_base: 0.0,
            ..RamVSettings::default()
        },
    )
    .unwrap();
    let target = RamVTarget {
        base_angular_velocity: Vec3::new(0.0, 0.0, 0.5),
        ..RamVTarget::new(Vec3::zeros())
    };
    ramv.step(
        &stance.model,
        &mut stance.data,
        stance.q.as_slice(),
        &target,
    )
    .unwrap();
    let v = DVector::from_column_slice(ramv.base_velocity());
    assert!(stance.momentum(&v).fixed_rows::<3>(3).amax() < 1e-10);
    let w = stance.base_rotation() * Vec3::new(v[3], v[4], v[5]);
    assert!(
        (w - Vec3::new(0.0, 0.0, 0.5)).amax() < 1e-10,
        "RAM/V base angular velocity {w}"
    );
}
