//! The whole-body per-tick functions allocate nothing.

use balance_core::Vec3;
use balance_core::contact::Wrench;
use balance_core::stabilizer::crb::{CrbInput, CrbSettings, CrbTracking};
use balance_core::wholebody::{BalanceTarget, ConstrainedDynamics, Jsid, SimpleBalanceSettings};
use balance_testkit::allocations_in;
use balance_testkit::robots::Hoap2Stance;

#[test]
fn wholebody_step_does_not_allocate() {
    let mut stance = Hoap2Stance::nominal();
    let mut ctrl = stance.balance_controller(SimpleBalanceSettings::default());
    let Hoap2Stance {
        model,
        mut data,
        q,
        frames,
        set,
    } = stance;
    let mut cd = ConstrainedDynamics::<2>::new(&model, frames).unwrap();
    let mut jsid = Jsid::<2>::new(&model, frames).unwrap();
    let crb = CrbTracking::new(CrbSettings::default()).unwrap();
    let v: Vec<f64> = (0..model.nv).map(|i| 0.01 * (i as f64).sin()).collect();
    let a = vec![0.0; model.nv];
    let target = BalanceTarget::dcm(Vec3::new(0.003, 0.0, 0.279));
    let short_tau = vec![0.0; model.nv - 7];
    let no_bias = [Wrench::zeros(); 2];
    let (n, ok) = allocations_in(|| {
        let mut ok = true;
        for k in 0..50 {
            let out = ctrl.step(q.as_slice(), &v, &set, &target);
            ok &= out.is_ok();
            // The controller's torque, and a wrong-sized one (an error path).
            for (tau, valid) in [(ctrl.torque(), true), (&short_tau[..], false)] {
                let f = cd.solve(&model, &mut data, q.as_slice(), &v, tau, &set, &no_bias);
                ok &= f.is_ok() == valid;
            }
            ok &= jsid
                .compute(&model, &mut data, q.as_slice(), &v, &a, &set, &no_bias)
                .is_ok();
            let r = Vec3::new(0.0, 0.001 * k as f64, 0.279);
            ok &= crb
                .step(&CrbInput::new(
                    r,
                    Vec3::zeros(),
                    r,
                    Vec3::zeros(),
                    Vec3::zeros(),
                ))
                .is_ok();
            // Error paths allocate nothing either.
            ok &= ctrl.step(&q.as_slice()[1..], &v, &set, &target).is_err();
        }
        ok
    });
    assert!(ok);
    assert_eq!(n, 0, "allocations per 50 ticks");
}

#[test]
fn ramv_and_task_priority_do_not_allocate() {
    use balance_core::wholebody::{
        AngularReference, LinkTarget, PinvSettings, RamV, RamVSettings, RamVTarget, Task,
        TaskPriority,
    };
    use nalgebra::DMatrix;
    let Hoap2Stance {
        model,
        mut data,
        q,
        frames: [left, right],
        ..
    } = Hoap2Stance::nominal();
    let mut ramv = RamV::new(&model, &[left], &[right], RamVSettings::default()).unwrap();
    let x = *balance_core::model::frame_placement(&model, &mut data, q.as_slice(), right).unwrap();
    let links = [LinkTarget {
        position: x.translation,
        rotation: x.rotation,
        twist: balance_core::math::spatial::SpatialVector::zeros(),
    }];
    let u = vec![0.01; model.nv - 6];
    let modes = [
        AngularReference::Conserve,
        AngularReference::ReactionNullSpace,
        AngularReference::RollingFoot {
            gain: 10.0,
            error: Vec3::new(0.0, 0.02, 0.0),
        },
        AngularReference::Free,
    ];
    let n = 12;
    let j1 = DMatrix::from_fn(6, n, |r, c| ((r * n + c) as f64).sin());
    let j2 = DMatrix::from_fn(3, n, |r, c| ((r + 2 * c) as f64).cos());
    let x1 = [0.1; 6];
    let x2 = [0.2; 3];
    let mut tp = TaskPriority::new(n, &[6, 3], PinvSettings::default()).unwrap();
    let (count, ok) = allocations_in(|| {
        let mut ok = true;
        for (k, &angular) in modes.iter().cycle().take(20).enumerate() {
            let target = RamVTarget {
                base_angular_velocity: Vec3::new(0.0, 0.0, 0.3),
                links: &links,
                angular,
                joint_velocity: (k % 2 == 0).then_some(&u[..]),
                ..RamVTarget::new(Vec3::new(0.0, 0.001 * k as f64, 0.25))
            };
            ok &= ramv.step(&model, &mut data, q.as_slice(), &target).is_ok();
            // An error path: no link target.
            let bad = RamVTarget {
                links: &[],
                ..target
            };
            ok &= ramv.step(&model, &mut data, q.as_slice(), &bad).is_err();
            let tasks = [
                Task {
                    jacobian: &j1,
                    velocity: &x1,
                },
                Task {
                    jacobian: &j2,
                    velocity: &x2,
                },
            ];
            ok &= tp.solve(&tasks, None).is_ok();
            ok &= tp.solve(&tasks[..1], None).is_err();
        }
        ok
    });
    assert!(ok);
    assert_eq!(count, 0, "allocations per 20 RAM/V and task-priority ticks");
}

#[test]
fn resolved_momentum_does_not_allocate() {
    use balance_core::math::spatial::SpatialVector;
    use balance_core::wholebody::{ResolvedMomentum, ResolvedMomentumSettings};
    let Hoap2Stance {
        model,
        mut data,
        q,
        frames,
        ..
    } = Hoap2Stance::nominal();
    let mut rm =
        ResolvedMomentum::new(&model, &frames, ResolvedMomentumSettings::default()).unwrap();
    let reference = vec![0.01; 6 + rm.free_joints().len()];
    let twists = [
        SpatialVector::zeros(),
        SpatialVector::new(0.0, 0.0, 0.05, 0.0, 0.0, 0.0),
    ];
    let (count, ok) = allocations_in(|| {
        let mut ok = true;
        for k in 0..20 {
            let l = SpatialVector::new(0.01 * k as f64, 0.0, 0.0, 0.0, 0.0, 0.02);
            ok &= rm
                .step(&model, &mut data, q.as_slice(), &l, &twists, &reference)
                .is_ok();
            ok &= rm
                .step(
                    &model,
                    &mut data,
                    q.as_slice(),
                    &l,
                    &twists[..1],
                    &reference,
                )
                .is_err();
        }
        ok
    });
    assert!(ok);
    assert_eq!(count, 0, "allocations per 20 resolved-momentum ticks");
}
