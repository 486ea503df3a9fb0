//! The per-tick `step` functions of the ZMP-type stabilizers (5.14)-(5.44)
//! allocate nothing.

mod common;

#[global_allocator]
static ALLOC: common::CountingAlloc = common::CountingAlloc;

use balance_core::math::ConvexPolygon;
use balance_core::stabilizer::{
    ankle_pd, best_com_zmp, grf_lag, tpcc, velocity_zmp, zmp_manipulation,
};
use balance_core::{Vec2, Vec3};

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
    let bos = ConvexPolygon::rectangle(-0.040, 0.058, -0.0315, 0.0315).unwrap();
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
    let (n, acc) = common::allocations_in(|| {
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
