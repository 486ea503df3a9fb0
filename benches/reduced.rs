//! Criterion benches of the reduced-model layer: stability margins and
//! stabilizer steps (issue targets: margin to an 8-vertex polygon <= 100 ns,
//! each stabilizer step <= 50 ns, medians).

use balance_core::stabilizer::{
    AnklePd, AnklePdSettings, BestComZmp, BestComZmpSettings, Dcm, DcmSettings, GrfLagInput,
    GrfLagSettings, GrfLagStabilizer, Icp1d, Icp1dSettings, Icp2d, Icp2dSettings, LipVelocityZmp,
    LipVelocityZmpInput, LipVelocityZmpSettings, Lrwp2d, Lrwp2dSettings, MoaRegulator,
    MoaRegulatorSettings, Tpcc, TpccInput, TpccSettings, ZmpManipulation, ZmpManipulationSettings,
};
use balance_core::{Vec2, Vec3, math::ConvexPolygon, stability::margin};
use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Vector4;
use std::hint::black_box;

fn octagon() -> ConvexPolygon {
    let v: [Vec2; 8] = core::array::from_fn(|k| {
        let a = core::f64::consts::TAU * k as f64 / 8.0;
        Vec2::new(0.05 * a.cos() + 0.009, 0.03 * a.sin())
    });
    ConvexPolygon::from_vertices(&v).expect("octagon is convex")
}

fn margins(c: &mut Criterion) {
    let p = octagon();
    let inside = Vec2::new(0.01, 0.005);
    let outside = Vec2::new(0.08, 0.04);
    c.bench_function("signed_distance_8gon_inside", |b| {
        b.iter(|| p.signed_distance(black_box(&inside)))
    });
    c.bench_function("signed_distance_8gon_outside", |b| {
        b.iter(|| p.signed_distance(black_box(&outside)))
    });
    c.bench_function("project_8gon_outside", |b| {
        b.iter(|| p.project(black_box(&outside)))
    });
    c.bench_function("margin_2d_8gon_inside", |b| {
        b.iter(|| margin::margin_2d(black_box(&p), black_box(&inside)))
    });
    c.bench_function("margin_2d_8gon_outside", |b| {
        b.iter(|| margin::margin_2d(black_box(&p), black_box(&outside)))
    });
}

fn stabilizers_cp(c: &mut Criterion) {
    let mut icp1 = Icp1d::new(Icp1dSettings::default()).expect("default settings");
    c.bench_function("icp1d_step", |b| {
        b.iter(|| icp1.step(black_box(0.03), black_box(0.0)))
    });
    let mut icp2 = Icp2d::new(Icp2dSettings::default()).expect("default settings");
    let (r_ex, r_des) = (Vec2::new(0.07, 0.02), Vec2::new(0.0, 0.0));
    c.bench_function("icp2d_step_projected", |b| {
        b.iter(|| icp2.step(black_box(&r_ex), black_box(&r_des)))
    });
    let mut dcm = Dcm::new(DcmSettings::default()).expect("default settings");
    let (r_c, v_c) = (Vec3::new(0.01, 0.0, 0.279), Vec3::new(0.1, -0.05, 0.0));
    let (r_xd, v_xd) = (Vec3::new(0.0, 0.0, 0.279), Vec3::zeros());
    c.bench_function("dcm_step", |b| {
        b.iter(|| {
            dcm.step(
                black_box(&r_c),
                black_box(&v_c),
                black_box(&r_xd),
                black_box(&v_xd),
            )
        })
    });
    let mut lrwp = Lrwp2d::new(Lrwp2dSettings::default()).expect("default settings");
    c.bench_function("lrwp2d_step", |b| {
        b.iter(|| lrwp.step(black_box(&r_ex), black_box(&r_des)))
    });
}

fn stabilizers_zmp(c: &mut Criterion) {
    let ankle = AnklePd::new(AnklePdSettings::default()).expect("default settings");
    c.bench_function("ankle_pd_step", |b| {
        b.iter(|| ankle.step(black_box(0.02), black_box(0.1), black_box(68.67)))
    });
    let zmp = ZmpManipulation::new(ZmpManipulationSettings::default()).expect("default settings");
    c.bench_function("zmp_manipulation_step", |b| {
        b.iter(|| {
            zmp.step(
                black_box(0.02),
                black_box(0.1),
                black_box(0.279),
                black_box(0.0),
                black_box(0.0),
                black_box(0.279),
            )
        })
    });
    let vel = LipVelocityZmp::new(LipVelocityZmpSettings::default()).expect("default settings");
    let vin = LipVelocityZmpInput {
        r_g_des: Vec2::zeros(),
        rdot_g_des: Vec2::zeros(),
        rddot_g_des: Vec2::zeros(),
        r_g: Vec2::new(0.01, 0.0),
        r_p: Vec2::new(0.0, 0.005),
    };
    c.bench_function("velocity_zmp_step", |b| {
        b.iter(|| vel.step(black_box(&vin)))
    });
    let best = BestComZmp::new(BestComZmpSettings::default()).expect("default settings");
    c.bench_function("best_com_zmp_step", |b| {
        b.iter(|| best.step(black_box(0.02), black_box(0.1), black_box(0.0)))
    });
    let lag = GrfLagStabilizer::new(GrfLagSettings::default()).expect("default settings");
    let lin = GrfLagInput {
        x_g: 0.01,
        xdot_g: 0.05,
        x_p: 0.0,
        x_g_des: 0.0,
        xdot_g_des: 0.0,
        x_p_des: 0.0,
        xdot_p_des: 0.0,
    };
    c.bench_function("grf_lag_step", |b| b.iter(|| lag.step(black_box(&lin))));
    let mut tpcc = Tpcc::new(TpccSettings::default()).expect("default settings");
    let tin = TpccInput {
        r_g: Vec2::new(0.01, 0.0),
        r_p: Vec2::new(0.0, 0.002),
        r_p_ref: Vec2::zeros(),
    };
    c.bench_function("tpcc_step", |b| b.iter(|| tpcc.step(black_box(&tin))));
    let mut moa: MoaRegulator<512> =
        MoaRegulator::new(&MoaRegulatorSettings::default()).expect("default settings");
    let x = Vector4::new(0.01, 0.05, -0.005, 0.0);
    c.bench_function("moa_regulator_step", |b| b.iter(|| moa.step(black_box(&x))));
}

criterion_group!(benches, margins, stabilizers_cp, stabilizers_zmp);
criterion_main!(benches);
