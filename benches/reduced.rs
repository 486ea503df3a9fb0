//! Criterion benches of the reduced-model layer: stability margins and
//! stabilizer steps (issue targets: margin to an 8-vertex polygon <= 100 ns,
//! each stabilizer step <= 50 ns, medians).

use balance_core::stabilizer::{
    Dcm, DcmSettings, Icp1d, Icp1dSettings, Icp2d, Icp2dSettings, Lrwp2d, Lrwp2dSettings,
};
use balance_core::{Vec2, Vec3, math::ConvexPolygon, stability::margin};
use criterion::{Criterion, criterion_group, criterion_main};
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

criterion_group!(benches, margins, stabilizers_cp);
criterion_main!(benches);
