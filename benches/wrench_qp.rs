//! The two-foot contact-wrench QP (the WD task of Table 5.3; 12 variables,
//! 6 equalities, 22 inequalities): the dense Goldfarb-Idnani backend cold and
//! warm-started, and the clarabel SOCP backend (exact cones) re-solved with
//! `update_*`, along two 1 kHz control sequences of
//! `support/wrench_sequence.rs`:
//!
//! - `realistic`: the body wrench a DCM/ZMP tracker commands while the robot
//!   sways over its feet (an unloaded foot's CoP occasionally at its heel);
//!   the median/p99 targets refer to such a smoothly drifting
//!   sequence;
//! - `stress`: a harder drift (62% of ticks with an active inequality, 18%
//!   infeasible and solved relaxed).
//!
//! Each sequence is replayed `PASSES` times with a fresh solver (identical
//! warm-start history per pass). Printed: median, p99 and maximum over all
//! timed ticks (raw, including the machine's interrupts and preemption), and
//! the worst tick's minimum over the passes (the solver's own worst case,
//! which a real-time core would see; tick 0, the setup, excluded), with the share of solved, relaxed and
//! active-inequality ticks. Criterion then reports medians of a few paths.
//! `dense_rebuild` forces the full problem build (rows, Hessian, solver
//! cache) every tick, the cost of a contact change.

#[path = "support/wrench_sequence.rs"]
mod wrench_sequence;

use std::hint::black_box;
use std::time::Instant;

use balance_core::Vec3;
use balance_core::contact::Wrench;
use balance_core::optimize::{
    ConicSettings, ConicWrenchQp, DenseQp, DenseQpSettings, QpProblem, TwoFootDenseWrenchQp,
    WrenchBackend, WrenchProblem, WrenchSettings, WrenchSolution, WrenchStatus,
};
use criterion::{Criterion, criterion_group, criterion_main};
use wrench_sequence::{drifting, problem, realistic};

const TICKS: usize = 20_000;
const PASSES: usize = 5;

fn quantile(v: &[f64], f: f64) -> f64 {
    v[((v.len() - 1) as f64 * f) as usize]
}

type Seq = fn(usize) -> (Wrench, Vec3);

fn sequences() -> [(&'static str, Seq); 2] {
    [("realistic", realistic), ("stress", drifting)]
}

/// Replays `seq` `passes` times on fresh solvers and prints the statistics.
fn sequence_stats<S>(
    name: &str,
    seq: Seq,
    passes: usize,
    mut make: impl FnMut() -> S,
    mut solve: impl FnMut(&mut S, &WrenchProblem<2>) -> WrenchSolution<2>,
) {
    let inputs: Vec<(Wrench, Vec3)> = (0..TICKS).map(seq).collect();
    let mut p = problem();
    let mut all = Vec::with_capacity(TICKS * passes);
    let mut best = vec![f64::INFINITY; TICKS];
    let (mut solved, mut relaxed, mut active) = (0usize, 0usize, 0usize);
    for pass in 0..passes {
        let mut s = make();
        for (k, &(w, c)) in inputs.iter().enumerate() {
            p.body_wrench = w;
            p.reference_point = c;
            let t0 = Instant::now();
            let out = black_box(solve(&mut s, black_box(&p)));
            let dt = t0.elapsed().as_secs_f64() * 1e6;
            all.push(dt);
            best[k] = best[k].min(dt);
            if pass == 0 {
                solved += usize::from(out.status == WrenchStatus::Solved);
                relaxed += usize::from(out.status == WrenchStatus::Relaxed);
                active += usize::from(out.active_inequalities > 0);
            }
        }
    }
    all.sort_by(f64::total_cmp);
    // Tick 0 builds the rows and the solver's cache (the cost of a contact
    // change, timed by `dense_rebuild`); the worst tick is over the others.
    let worst = best.iter().skip(1).copied().fold(0.0, f64::max);
    let pct = |n: usize| 100.0 * n as f64 / TICKS as f64;
    println!(
        "{name}: median {:.3} us, p99 {:.3} us, max {:.3} us; worst tick {worst:.3} us \
         ({passes} x {TICKS} ticks; solved {:.1}%, relaxed {:.1}%, active inequality {:.1}%)",
        quantile(&all, 0.5),
        quantile(&all, 0.99),
        all[all.len() - 1],
        pct(solved),
        pct(relaxed),
        pct(active),
    );
}

/// The strict QP data of every tick of a sequence.
type Qp = QpProblem<12, 6, 22>;
fn prebuilt(seq: Seq) -> (nalgebra::SMatrix<f64, 12, 12>, Vec<Qp>) {
    let mut s =
        TwoFootDenseWrenchQp::new(WrenchSettings::default(), DenseQpSettings::default()).unwrap();
    let mut p = problem();
    let mut h = None;
    let mut qps = Vec::with_capacity(TICKS);
    for k in 0..TICKS {
        let (w, c) = seq(k);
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
    let dense = move || TwoFootDenseWrenchQp::new(settings, DenseQpSettings::default()).unwrap();
    let dense_cold = move || TwoFootDenseWrenchQp::new(settings, cold_qp).unwrap();
    let conic = move || ConicWrenchQp::<2>::new(settings, ConicSettings::default()).unwrap();
    let run = |s: &mut TwoFootDenseWrenchQp, p: &WrenchProblem<2>| s.solve(p).unwrap();

    for (seq_name, seq) in sequences() {
        // The bare solver on the prebuilt strict QPs (generic `solve`, which
        // compares the matrices with its cache), as the peers see them.
        let (h, qps) = prebuilt(seq);
        let mut all = Vec::with_capacity(TICKS * PASSES);
        for _ in 0..PASSES {
            let mut bare = DenseQp::<12, 6, 22>::new(DenseQpSettings::default()).unwrap();
            bare.set_hessian(&h).unwrap();
            for qp in &qps {
                let t0 = Instant::now();
                black_box(bare.solve(black_box(qp)).unwrap());
                all.push(t0.elapsed().as_secs_f64() * 1e6);
            }
        }
        all.sort_by(f64::total_cmp);
        println!(
            "{seq_name}/bare_dense_warm (strict QP only): median {:.3} us, p99 {:.3} us, max {:.3} us",
            quantile(&all, 0.5),
            quantile(&all, 0.99),
            all[all.len() - 1]
        );
        sequence_stats(&format!("{seq_name}/dense_warm"), seq, PASSES, dense, run);
        sequence_stats(
            &format!("{seq_name}/dense_cold"),
            seq,
            PASSES,
            dense_cold,
            run,
        );
        sequence_stats(
            &format!("{seq_name}/dense_rebuild"),
            seq,
            1,
            dense,
            |s, p| {
                s.invalidate();
                s.solve(p).unwrap()
            },
        );
        sequence_stats(&format!("{seq_name}/conic"), seq, PASSES, conic, |s, p| {
            s.solve(p).unwrap()
        });
    }

    let (_, qps) = prebuilt(realistic);
    let (h, _) = prebuilt(drifting);
    let mut bare = DenseQp::<12, 6, 22>::new(DenseQpSettings::default()).unwrap();
    bare.set_hessian(&h).unwrap();
    let fixed = qps[0];
    c.bench_function("wrench_qp_2feet/bare_dense_fixed", |b| {
        b.iter(|| black_box(bare.solve(black_box(&fixed)).unwrap()))
    });
    for (seq_name, seq) in sequences() {
        let inputs: Vec<(Wrench, Vec3)> = (0..TICKS).map(seq).collect();
        let mut p = problem();
        let mut k = 0usize;
        let mut next = move |p: &mut WrenchProblem<2>| {
            k = (k + 1) % TICKS;
            let (w, com) = inputs[k];
            p.body_wrench = w;
            p.reference_point = com;
        };
        let mut warm = dense();
        c.bench_function(&format!("wrench_qp_2feet/dense_warm_{seq_name}"), |b| {
            b.iter(|| {
                next(&mut p);
                black_box(warm.solve(black_box(&p)).unwrap())
            })
        });
        let mut cs = conic();
        c.bench_function(&format!("wrench_qp_2feet/conic_socp_{seq_name}"), |b| {
            b.iter(|| {
                next(&mut p);
                black_box(cs.solve(black_box(&p)).unwrap())
            })
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
