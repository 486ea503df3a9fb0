//! The joint-torque-based contact wrench optimization (5.129) allocates
//! nothing per call.

mod common;

#[global_allocator]
static ALLOC: common::CountingAlloc = common::CountingAlloc;

use balance_core::Vec3;
use balance_core::contact::{Contact, ContactSet, Wrench};
use balance_core::distribution::joint_torque::{ContactWeight, JointTorqueWd, JointTorqueWeights};
use balance_core::robots::{HOAP2_SOLE_FRAMES, hoap2, hoap2_foot_bos, hoap2_nominal_q};
use nalgebra::Matrix3;

#[test]
fn joint_torque_wd_does_not_allocate() {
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
    let mut wd = JointTorqueWd::new(&model, frames).unwrap();
    wd.poses_from_kinematics(&model, &mut data, q.as_slice(), &mut set)
        .unwrap();
    let v = vec![0.01; model.nv];
    let a = vec![0.0; model.nv];
    let w_jt = vec![1e-3; model.nv - 6];
    let reference = [Wrench::new(0.0, 0.0, 30.0, 0.0, 0.0, 0.0); 2];
    let (n, acc) = common::allocations_in(|| {
        let mut acc = 0.0;
        for k in 0..50 {
            let kind = if k % 2 == 0 {
                ContactWeight::Diagonal
            } else {
                ContactWeight::Gauss
            };
            let w = JointTorqueWeights {
                kind,
                reference: if k % 3 == 0 { Some(reference) } else { None },
                ..JointTorqueWeights::default()
            };
            if k == 25 {
                acc += f64::from(u8::from(wd.set_joint_torque_weights(&w_jt).is_ok()));
            }
            if let Ok(o) = wd.solve(&model, &mut data, q.as_slice(), &v, &a, &set, &w) {
                acc += o.wrenches[0][2] + o.dynamics_residual;
            }
            acc += wd.torque().first().copied().unwrap_or(0.0);
        }
        acc
    });
    assert!(acc.is_finite());
    assert_eq!(n, 0, "joint-torque WD allocated {n} times");
}
