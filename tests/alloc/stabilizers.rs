//! The per-tick `step` functions of the ZMP-type stabilizers (5.14)-(5.44)
//! and of the ICP, LRWP/CMP and DCM stabilizers (5.49)-(5.79), (5.101).

use balance_core::stabilizer::cmp::{self, CmpMomentum, Lrwp1d, Lrwp2d};
use balance_core::stabilizer::dcm::{self, Dcm};
use balance_core::stabilizer::icp::{self, Icp1d, Icp2d};
use balance_core::stabilizer::{
    ankle_pd, best_com_zmp, grf_lag, tpcc, velocity_zmp, zmp_manipulation,
};
use balance_core::{Vec2, Vec3};
use balance_testkit::allocations_in;
use balance_testkit::contacts::foot_bos;

#[test]
fn zmp_stabilizer_steps_do_not_allocate() {
    let ank = ankle_pd::AnklePd::new(Default::default()).unwrap();
    let zm = zmp_manipulation::ZmpManipulation::new(Default::default()).unwrap();
    let best = best_com_zmp::BestComZmp::new(Default::default()).unwrap();
    let lag = grf_lag::GrfLagStabilizer::new(Default::default()).unwrap();
    let mut filt = grf_lag::GrfLagFilter::new(0.05, 1e-3, 0.0).unwrap();
    let mut tp = tpcc::Tpcc::new(Default::default()).unwrap();
    let mut tps = tpcc::Tpcc::new(tpcc::TpccSettings {
        form: tpcc::TpccForm::Simplified,
        ..Default::default()
    })
    .unwrap();
    let bos = foot_bos();
    let lip = velocity_zmp::LipVelocityZmp::new(velocity_zmp::LipVelocityZmpSettings {
        bos: Some(bos),
        ..Default::default()
    })
    .unwrap();
    let mut pm = velocity_zmp::ZmpPlannerManipulator::new(
        velocity_zmp::ZmpPlannerManipulatorSettings::with_bos(bos),
        Vec3::new(0.0, 0.0, 0.279),
    )
    .unwrap();
    let (n, acc) = allocations_in(|| {
        let mut acc = 0.0;
        for k in 0..1000 {
            let x = 0.0002 * k as f64 - 0.1;
            let v = 0.001 * k as f64 - 0.5;
            acc += ank.step(x, v, 68.0).map(|o| o.cop).unwrap_or(0.0);
            acc += zm
                .step(x, v, 0.27, 0.0, 0.0, 0.279)
                .map(|o| o.1.zmp)
                .unwrap_or(0.0);
            acc += zm.track(x, v, 0.1).map(|o| o.zmp).unwrap_or(0.0);
            acc += best.step(x, v, 0.0).map(|o| o.zmp).unwrap_or(0.0);
            let i = grf_lag::GrfLagInput {
                x_g: x,
                xdot_g: v,
                ..Default::default()
            };
            acc += lag.step(&i).map(|o| o.u).unwrap_or(0.0);
            acc += filt.step(x).unwrap_or(0.0);
            let ti = tpcc::TpccInput {
                r_g: Vec2::new(x, -x),
                r_p: Vec2::new(0.5 * x, 0.0),
                r_p_ref: Vec2::zeros(),
            };
            acc += tp.step(&ti).map(|o| o.delta_com.x).unwrap_or(0.0);
            acc += tps.step(&ti).map(|o| o.delta_zmp.x).unwrap_or(0.0);
            let li = velocity_zmp::LipVelocityZmpInput {
                r_g_des: Vec2::zeros(),
                rdot_g_des: Vec2::new(v, 0.0),
                rddot_g_des: Vec2::new(x, 0.0),
                r_g: Vec2::new(x, 0.01),
                r_p: Vec2::zeros(),
            };
            acc += lip.step(&li).map(|o| o.u.x).unwrap_or(0.0);
            let pi = velocity_zmp::ZmpPlannerManipulatorInput {
                rdot_c_des: Vec3::new(0.01, 0.0, 0.0),
                r_c: Vec3::new(x, 0.0, 0.279),
                rdot_c: Vec3::new(v, 0.0, 0.0),
            };
            acc += pm.step(&pi).map(|o| o.rdot_c_ref.x).unwrap_or(0.0);
            // Error paths allocate nothing either.
            acc += best.step(f64::NAN, v, 0.0).map(|o| o.zmp).unwrap_or(0.0);
        }
        acc
    });
    assert!(acc.is_finite());
    assert_eq!(n, 0, "ZMP stabilizer steps allocated {n} times");
}

#[test]
fn cp_stabilizer_steps_do_not_allocate() {
    let mut icp1 = Icp1d::new(Default::default()).unwrap();
    let mut icp2 = Icp2d::new(Default::default()).unwrap();
    let mut lrwp1 = Lrwp1d::new(Default::default()).unwrap();
    let mut lrwp2 = Lrwp2d::new(Default::default()).unwrap();
    let mut cmpm = CmpMomentum::new(Default::default()).unwrap();
    let mut dcm = Dcm::new(Default::default()).unwrap();
    let (n, acc) = allocations_in(|| {
        let mut acc = 0.0;
        for k in 0..2000 {
            let s = 1e-4 * k as f64 - 0.1;
            let r = Vec2::new(s, -0.5 * s);
            let v = Vec2::new(0.3 * s, 0.1);
            acc += icp1.step(s, 0.0).map(|o| o.x_p_ref).unwrap_or(0.0);
            acc += icp1
                .step_from_com(s, 0.1, 0.0)
                .map(|o| o.x_p_ref)
                .unwrap_or(0.0);
            acc += icp2
                .step(&r, &Vec2::zeros())
                .map(|o| o.r_p_ref.x)
                .unwrap_or(0.0);
            acc += icp2
                .step_from_com(&r, &v, &Vec2::zeros())
                .map(|o| o.r_p_ref.y)
                .unwrap_or(0.0);
            acc += lrwp1.step(s, 0.0).map(|o| o.m_c_ref).unwrap_or(0.0);
            acc += lrwp2
                .step(&r, &Vec2::zeros())
                .map(|o| o.m_t_ref.x)
                .unwrap_or(0.0);
            acc += cmpm
                .step(&r, &v, &Vec2::zeros(), &Vec2::zeros(), &r)
                .map(|o| o.pdot_t_ref.x + o.ldot_t_ref.y)
                .unwrap_or(0.0);
            let c = Vec3::new(s, 0.01, 0.27);
            let cd = Vec3::new(0.1, s, 0.0);
            let des = Vec3::new(0.0, 0.0, 0.279);
            acc += dcm
                .step(&c, &cd, &des, &Vec3::zeros())
                .map(|o| o.f_c_ref.z)
                .unwrap_or(0.0);
            acc += dcm
                .step_from_dcm(&c, &(c + cd), &des, &Vec3::zeros())
                .map(|o| o.r_vrp_ref.x)
                .unwrap_or(0.0);
            // Non-finite input is an error, also without allocating.
            acc += icp1.step(f64::NAN, 0.0).map(|o| o.x_p_ref).unwrap_or(0.0);
            acc += dcm
                .step(
                    &Vec3::new(f64::INFINITY, 0.0, 0.0),
                    &cd,
                    &des,
                    &Vec3::zeros(),
                )
                .map(|o| o.f_c_ref.z)
                .unwrap_or(0.0);
            // Analysis helpers and the CMP functions.
            let w = 5.93;
            acc += icp::lag_eigenvalues(w, 0.1 + 1e-4 * k as f64, 0.05)
                .map(|e| e.lambda1.0)
                .unwrap_or(0.0);
            acc += icp::critical_step_time(w, 0.05).unwrap_or(0.0);
            acc += icp::closed_loop_eigenvalues(w, 0.1)
                .map(|e| e[1])
                .unwrap_or(0.0);
            acc += cmp::cmp_2d(&r, &v, 7.0, 9.81).map(|c| c.x).unwrap_or(0.0);
            acc += cmp::cmp_1d(s, 1.0, 7.0, 9.81).unwrap_or(0.0);
            acc += dcm::closed_loop_matrices(w, 5.0)
                .map(|(a, b)| a[(3, 3)] + b[(3, 0)])
                .unwrap_or(0.0);
        }
        acc
    });
    assert!(acc.is_finite());
    assert_eq!(n, 0, "stabilizer steps allocated {n} times");
}
