//! The contact and distribution per-tick functions, and the joint-torque
//! based contact wrench optimization (5.129).

use balance_core::contact::Wrench;
use balance_core::distribution::joint_torque::{ContactWeight, JointTorqueWd, JointTorqueWeights};
use balance_core::distribution::{
    DcmGi, DcmGiSettings, ReplayBodyWrench, ReplayDistributor, ReplayGeometry, eta_lever,
    multi_point_pseudoinverse, proportional, proportional_eta_bounds, replay_sample, sample_replay,
    vrp_gi, weighted_gi, zmp_distributor,
};
use balance_core::{Vec2, Vec3};
use balance_testkit::allocations_in;
use balance_testkit::contacts::{self, HALF_STANCE, hand};
use balance_testkit::robots::Hoap2Stance;
use nalgebra::Vector6;

#[test]
fn distribution_does_not_allocate() {
    let mut s = contacts::feet::<4>(HALF_STANCE);
    s.insert(hand(Vec3::new(0.05, -0.2, 0.3))).unwrap();
    let gi = DcmGi::new(DcmGiSettings::default()).unwrap();
    let g = ReplayGeometry::default();
    let g_vrp = ReplayGeometry {
        body_wrench: ReplayBodyWrench::Inertial,
        distributor: ReplayDistributor::VrpGi,
        ..ReplayGeometry::default()
    };
    let mut buf = [replay_sample(&g, 0.0).unwrap(); 16];
    let r = *s.get(0).unwrap();
    let feet = contacts::feet::<2>(HALF_STANCE);
    let (n, acc) = allocations_in(|| {
        let mut acc = 0.0;
        for k in 0..200 {
            let e = f64::from(k) * 1e-4;
            let body = Wrench::new(e, -e, 68.0, 0.1 * e, 0.0, 0.0);
            let r_c = Vec3::new(e, 0.0, 0.28);
            let r_x = Vec3::new(2.0 * e, -e, 0.0);
            acc += gi
                .distribute(&s, &body, &r_c, &r_x)
                .map(|o| o.wrenches[0][2])
                .unwrap_or(0.0);
            acc += gi
                .distribute_full_map(&s, &body, &r_c, &r_x, None)
                .map(|o| o[0][2])
                .unwrap_or(0.0);
            acc += vrp_gi(&s, &body, &r_c, &r_x)
                .map(|o| o.shares[0])
                .unwrap_or(0.0);
            acc += weighted_gi(
                &s,
                &body,
                &r_c,
                &[Vector6::repeat(1.0); 4],
                Some(&[body; 4]),
            )
            .map(|o| o[1][2])
            .unwrap_or(0.0);
            acc += proportional(&feet, &body, &r_c, 0.3)
                .map(|o| o[0][2])
                .unwrap_or(0.0);
            acc += proportional_eta_bounds(&feet, &body, &r_c)
                .map(|b| b.0)
                .unwrap_or(0.0);
            acc += zmp_distributor(&feet, &body, &r_c)
                .map(|z| z.alpha)
                .unwrap_or(0.0);
            acc += eta_lever(&feet, &r_c).map(|e| e.0).unwrap_or(0.0);
            acc += proportional(&s, &body, &r_c, 0.3)
                .map(|o| o[0][2])
                .unwrap_or(1.0);
            let pts = [
                Vec3::new(0.05, 0.03, 0.0),
                Vec3::new(-0.04, 0.03, 0.0),
                Vec3::new(0.0, -0.03, 0.0),
            ];
            acc += multi_point_pseudoinverse(
                &pts,
                &Vec2::new(e, 0.0),
                &Vec3::new(0.0, 0.0, 60.0),
                None,
            )
            .map(|f| f[0].z)
            .unwrap_or(0.0);
            acc += s.body_wrench(&[body; 4], &r_c).map(|w| w[2]).unwrap_or(0.0);
            acc += s.net_cop(&[body; 4], 0.0).map(|p| p.x).unwrap_or(0.0);
            acc += s
                .check_consistency(&body, &r_c, 4)
                .map(|c| c.margin)
                .unwrap_or(0.0);
            acc += r
                .linear_constraints(8)
                .map(|rows| rows.max_violation(&body))
                .unwrap_or(0.0);
            acc += sample_replay(&g, 3.0, 9.0, &mut buf)
                .map(|n| n as f64)
                .unwrap_or(0.0);
            acc += sample_replay(&g_vrp, 3.0, 9.0, &mut buf)
                .map(|n| buf[n - 1].moments[1].x)
                .unwrap_or(0.0);
        }
        acc
    });
    assert!(acc.is_finite());
    assert_eq!(n, 0, "distribution allocated {n} times");
}

#[test]
fn joint_torque_wd_does_not_allocate() {
    let Hoap2Stance {
        model,
        mut data,
        q,
        frames,
        mut set,
    } = Hoap2Stance::nominal();
    let mut wd = JointTorqueWd::new(&model, frames).unwrap();
    wd.jacobians()
        .poses_from_kinematics(&model, &mut data, q.as_slice(), &mut set)
        .unwrap();
    let v = vec![0.01; model.nv];
    let a = vec![0.0; model.nv];
    let w_jt = vec![1e-3; model.nv - 6];
    let reference = [Wrench::new(0.0, 0.0, 30.0, 0.0, 0.0, 0.0); 2];
    let (n, acc) = allocations_in(|| {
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
