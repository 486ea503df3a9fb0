//! The two-foot contact-wrench QP (the WD task of Table 5.3; 12 variables,
//! 6 equalities, 22 inequalities): dense Goldfarb-Idnani backend cold and
//! warm-started along a smoothly drifting control sequence, and the clarabel
//! SOCP backend (exact cones) re-solved with `update_*`. Criterion reports
//! medians; the maximum and p99 over a drifting sequence are printed beside.
//!
//! The drifting inputs are precomputed (no `sin` inside the timed loop). To
//! see where the time goes: `bare_dense_*` times the QP solver alone on
//! prebuilt problem data, `dense_rebuild_drifting` forces the full problem
//! build (rows, Hessian) every tick, as before the per-tick fast path.

#[path = "support/wrench_sequence.rs"]
mod wrench_sequence;

use std::hint::black_box;
use std::time::Instant;

use balance_core::Vec3;
use balance_core::contact::Wrench;
use balance_core::optimize::{
    ConicSettings, ConicWrenchQp, DenseQp, DenseQpSettings, QpProblem, TwoFootDenseWrenchQp,
    WrenchBackend, WrenchProblem, WrenchSettings,
};
use criterion::{Criterion, criterion_group, criterion_main};
use wrench_sequence::{drifting, problem};

fn percentiles(mut v: Vec<f64>) -> (f64, f64, f64) {
    v.sort_by(f64::total_cmp);
    let q = |f: f64| v[((v.len() - 1) as f64 * f) as usize];
    (q(0.5), q(0.99), v[v.len() - 1])
}

const TICKS: usize = 20_000;

fn sequence_stats(name: &str, mut solve: impl FnMut(&WrenchProblem<2>)) {
    let mut p = problem();
    let inputs: Vec<(Wrench, Vec3)> = (0..TICKS).map(drifting).collect();
    let mut times = Vec::with_capacity(TICKS);
    for &(w, c) in &inputs {
        p.body_wrench = w;
        p.reference_point = c;
        let t0 = Instant::now();
        solve(&p);
        times.push(t0.elapsed().as_secs_f64() * 1e6);
    }
    let (m, p99, max) = percentiles(times);
    println!("{name}: median {m:.3} us, p99 {p99:.3} us, max {max:.3} us ({TICKS} drifting ticks)");
}

/// The strict QP data of every tick of the drifting sequence.
type Qp = QpProblem<12, 6, 22>;
fn prebuilt() -> (nalgebra::SMatrix<f64, 12, 12>, Vec<Qp>) {
    let mut s =
        TwoFootDenseWrenchQp::new(WrenchSettings::default(), DenseQpSettings::default()).unwrap();
    let mut p = problem();
    let mut h = None;
    let mut qps = Vec::with_capacity(TICKS);
    for k in 0..TICKS {
        let (w, c) = drifting(k);
        p.body_wrench = w;
        p.reference_point = c;
        s.solve(&p).unwrap();
        let (hh, qp) = s.strict_qp();
        h.get_or_insert(*hh);
        qps.push(*qp);
    }
    (h.unwrap(), qps)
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

    let (h, qps) = prebuilt();
    let mut bare = DenseQp::<12, 6, 22>::new(DenseQpSettings::default()).unwrap();
    bare.set_hessian(&h).unwrap();
    {
        let mut times = Vec::with_capacity(TICKS);
        for qp in &qps {
            let t0 = Instant::now();
            black_box(bare.solve(black_box(qp)).unwrap());
            times.push(t0.elapsed().as_secs_f64() * 1e6);
        }
        let (m, p99, max) = percentiles(times);
        println!(
            "wrench_qp_2feet/bare_dense_warm: median {m:.3} us, p99 {p99:.3} us, max {max:.3} us ({TICKS} drifting ticks)"
        );
    }
    let mut dense_rebuild =
        TwoFootDenseWrenchQp::new(settings, DenseQpSettings::default()).unwrap();
    sequence_stats("wrench_qp_2feet/dense_rebuild_warm", |p| {
        dense_rebuild.invalidate();
        black_box(dense_rebuild.solve(p).unwrap());
    });
    sequence_stats("wrench_qp_2feet/dense_cold", |p| {
        black_box(dense_cold.solve(p).unwrap());
    });
    sequence_stats("wrench_qp_2feet/dense_warm", |p| {
        black_box(dense_warm.solve(p).unwrap());
    });
    sequence_stats("wrench_qp_2feet/conic", |p| {
        black_box(conic.solve(p).unwrap());
    });

    // The fixed static two-foot problem (tick 0), bare solver.
    let fixed = qps[0];
    c.bench_function("wrench_qp_2feet/bare_dense_fixed", |b| {
        b.iter(|| black_box(bare.solve(black_box(&fixed)).unwrap()))
    });
    let mut i = 0usize;
    c.bench_function("wrench_qp_2feet/bare_dense_warm_drifting", |b| {
        b.iter(|| {
            i = (i + 1) % qps.len();
            black_box(bare.solve(black_box(&qps[i])).unwrap())
        })
    });
    let inputs: Vec<(Wrench, Vec3)> = (0..TICKS).map(drifting).collect();
    let mut p = problem();
    let mut k = 0usize;
    let mut next = |p: &mut WrenchProblem<2>| {
        k = (k + 1) % TICKS;
        let (w, com) = inputs[k];
        p.body_wrench = w;
        p.reference_point = com;
    };
    c.bench_function("wrench_qp_2feet/dense_rebuild_drifting", |b| {
        b.iter(|| {
            next(&mut p);
            dense_rebuild.invalidate();
            black_box(dense_rebuild.solve(black_box(&p)).unwrap())
        })
    });
    c.bench_function("wrench_qp_2feet/dense_cold", |b| {
        b.iter(|| {
            next(&mut p);
            black_box(dense_cold.solve(black_box(&p)).unwrap())
        })
    });
    c.bench_function("wrench_qp_2feet/dense_warm_drifting", |b| {
        b.iter(|| {
            next(&mut p);
            black_box(dense_warm.solve(black_box(&p)).unwrap())
        })
    });
    c.bench_function("wrench_qp_2feet/conic_socp", |b| {
        b.iter(|| {
            next(&mut p);
            black_box(conic.solve(black_box(&p)).unwrap())
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
