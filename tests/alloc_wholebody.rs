//! The whole-body per-tick functions allocate nothing.

mod common;

#[global_allocator]
static ALLOC: common::CountingAlloc = common::CountingAlloc;

use balance_core::Vec3;
use balance_core::contact::{Contact, ContactSet, Wrench};
use balance_core::robots::{HOAP2_SOLE_FRAMES, hoap2, hoap2_foot_bos, hoap2_nominal_q};
use balance_core::stabilizer::crb::{CrbInput, CrbSettings, CrbTracking};
use balance_core::wholebody::{
    BalanceTarget, ConstrainedDynamics, Jsid, SimpleBalanceController, SimpleBalanceSettings,
};
use nalgebra::Matrix3;

#[test]
fn wholebody_step_does_not_allocate() {
    let model = hoap2().unwrap();
    let mut data = model.create_data();
    let q = hoap2_nominal_q(&model).unwrap();
    let frames = HOAP2_SOLE_FRAMES.map(|n| model.frame_id(n).unwrap());
    let bos = hoap2_foot_bos().unwrap();
    let mut set = ContactSet::<2>::new();
    for _ in 0..2 {
        set.insert(Contact::plane(Vec3::zeros(), Matrix3::identity(), bos, 0.7, 0.02).unwrap())
            .unwrap();
    }
    let mut ctrl =
        SimpleBalanceController::new(&model, frames, SimpleBalanceSettings::default()).unwrap();
    ctrl.poses_from_kinematics(q.as_slice(), &mut set).unwrap();
    let mut cd = ConstrainedDynamics::<2>::new(&model, frames).unwrap();
    let mut jsid = Jsid::<2>::new(&model, frames).unwrap();
    let crb = CrbTracking::new(CrbSettings::default()).unwrap();
    let v: Vec<f64> = (0..model.nv).map(|i| 0.01 * (i as f64).sin()).collect();
    let a = vec![0.0; model.nv];
    let target = BalanceTarget::dcm(Vec3::new(0.003, 0.0, 0.279));
    let tau = vec![0.0; model.nv - 6];
    let (n, ok) = common::allocations_in(|| {
        let mut ok = true;
        for k in 0..50 {
            let out = ctrl.step(q.as_slice(), &v, &set, &target);
            ok &= out.is_ok();
            ok &= cd
                .solve(
                    &model,
                    &mut data,
                    q.as_slice(),
                    &v,
                    ctrl.torque(),
                    &set,
                    &[Wrench::zeros(); 2],
                )
                .is_ok();
            ok &= jsid
                .compute(
                    &model,
                    &mut data,
                    q.as_slice(),
                    &v,
                    &a,
                    &set,
                    &[Wrench::zeros(); 2],
                )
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
            ok &= cd
                .solve(
                    &model,
                    &mut data,
                    q.as_slice(),
                    &v,
                    &tau[1..],
                    &set,
                    &[Wrench::zeros(); 2],
                )
                .is_err();
        }
        ok
    });
    assert!(ok);
    assert_eq!(n, 0, "allocations per 50 ticks");
}
