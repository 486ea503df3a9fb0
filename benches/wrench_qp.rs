//! The two-foot contact-wrench QP (the WD task of Table 5.3; 12 variables,
//! 6 equalities, 22 inequalities): dense Goldfarb-Idnani backend cold and
//! warm-started along a smoothly drifting control sequence, and the clarabel
//! SOCP backend (exact cones) re-solved with `update_*`. Criterion reports
//! medians; the maximum and p99 over a drifting sequence are printed beside.

use std::hint::black_box;
use std::time::Instant;

use balance_core::Vec3;
use balance_core::contact::{Contact, ContactSet, Wrench};
use balance_core::math::ConvexPolygon;
use balance_core::optimize::{
    ConicSettings, ConicWrenchQp, DenseQpSettings, TwoFootDenseWrenchQp, WrenchBackend,
    WrenchProblem, WrenchSettings,
};
use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Matrix3;

fn problem() -> WrenchProblem<2> {
    let bos = ConvexPolygon::rectangle(-0.040, 0.058, -0.0315, 0.0315).unwrap();
    let mut s = ContactSet::<2>::new();
    for y in [0.1, -0.1] {
        s.insert(
            Contact::plane(Vec3::new(0.0, y, 0.0), Matrix3::identity(), bos, 0.6, 0.02)
                .unwrap()
                .with_min_normal_force(5.0)
                .unwrap(),
        )
        .unwrap();
    }
    WrenchProblem::new(
        s,
        Wrench::new(0.0, 0.0, 294.0, 0.0, 0.0, 0.0),
        Vec3::new(0.0, 0.0, 0.6),
    )
}

/// A smooth 1 kHz sway: CoM drifting over the feet, push-like lateral force,
/// occasionally loading one foot to its BoS edge (active inequalities).
fn drifting(k: usize) -> (Wrench, Vec3) {
    let t = k as f64 * 1e-3;
    let com = Vec3::new(0.02 * (1.3 * t).sin(), 0.09 * (0.7 * t).sin(), 0.6);
    let w = Wrench::new(
        20.0 * (2.1 * t).sin(),
        15.0 * (1.7 * t).cos(),
        294.0 + 30.0 * (3.0 * t).sin(),
        4.0 * (0.9 * t).sin(),
        6.0 * (1.1 * t).cos(),
        0.5 * (0.5 * t).sin(),
    );
    (w, com)
}

fn percentiles(mut v: Vec<f64>) -> (f64, f64, f64) {
    v.sort_by(f64::total_cmp);
    let q = |f: f64| v[((v.len() - 1) as f64 * f) as usize];
    (q(0.5), q(0.99), v[v.len() - 1])
}

fn sequence_stats(name: &str, mut solve: impl FnMut(&WrenchProblem<2>)) {
    let mut p = problem();
    let mut times = Vec::with_capacity(20_000);
    for k in 0..20_000 {
        let (w, c) = drifting(k);
        p.body_wrench = w;
        p.reference_point = c;
        let t0 = Instant::now();
        solve(&p);
        times.push(t0.elapsed().as_secs_f64() * 1e6);
    }
    let (m, p99, max) = percentiles(times);
    println!("{name}: median {m:.3} us, p99 {p99:.3} us, max {max:.3} us (20000 drifting ticks)");
}

fn bench(c: &mut Criterion) {
    let settings = WrenchSettings::default();
    let cold_qp = DenseQpSettings {
        warm_start: false,
        ..DenseQpSettings::default()
    };
    let mut dense_cold = TwoFootDenseWrenchQp::new(settings, cold_qp).unwrap();
    let mut dense_warm = TwoFootDenseWrenchQp::new(settings, DenseQpSettings::default()).unwrap();
    let mut conic = ConicWrenchQp::<2>::new(settings, ConicSettings::default()).unwrap();

    sequence_stats("wrench_qp_2feet/dense_cold", |p| {
        black_box(dense_cold.solve(p).unwrap());
    });
    sequence_stats("wrench_qp_2feet/dense_warm", |p| {
        black_box(dense_warm.solve(p).unwrap());
    });
    sequence_stats("wrench_qp_2feet/conic", |p| {
        black_box(conic.solve(p).unwrap());
    });

    let mut p = problem();
    let mut k = 0usize;
    c.bench_function("wrench_qp_2feet/dense_cold", |b| {
        b.iter(|| {
            k += 1;
            let (w, com) = drifting(k);
            p.body_wrench = w;
            p.reference_point = com;
            black_box(dense_cold.solve(black_box(&p)).unwrap())
        })
    });
    c.bench_function("wrench_qp_2feet/dense_warm_drifting", |b| {
        b.iter(|| {
            k += 1;
            let (w, com) = drifting(k);
            p.body_wrench = w;
            p.reference_point = com;
            black_box(dense_warm.solve(black_box(&p)).unwrap())
        })
    });
    c.bench_function("wrench_qp_2feet/conic_socp", |b| {
        b.iter(|| {
            k += 1;
            let (w, com) = drifting(k);
            p.body_wrench = w;
            p.reference_point = com;
            black_box(conic.solve(black_box(&p)).unwrap())
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
