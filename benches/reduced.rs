//! Criterion benches of the reduced-model layer: stability margins and
//! stabilizer steps (issue targets: margin to an 8-vertex polygon <= 100 ns,
//! each stabilizer step <= 50 ns, medians).

use balance_core::{Vec2, math::ConvexPolygon, stability::margin};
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

criterion_group!(benches, margins);
criterion_main!(benches);
