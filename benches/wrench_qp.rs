//! The two-foot contact-wrench QP (the WD task of Table 5.3; 12 variables,
//! 6 equalities, 22 inequalities): the dense Goldfarb-Idnani backend cold and
//! warm-started, and the clarabel SOCP backend (exact cones) re-solved with
//! `update_*`, along two 1 kHz control sequences of
//! `balance_testkit::wrench_qp` (`crates/balance-testkit/src/wrench_qp.rs`):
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

use std::hint::black_box;
use std::time::Instant;

use balance_core::Vec3;
use balance_core::contact::Wrench;
use balance_core::optimize::{
    ConicSettings, ConicWrenchQp, DenseQp, DenseQpSettings, TwoFootDenseWrenchQp, WrenchBackend,
    WrenchProblem, WrenchSettings, WrenchSolution, WrenchStatus,
};
use balance_testkit::timing::Summary;
use balance_testkit::wrench_qp::{
    SEQUENCES, Sequence as Seq, drifting, problem, realistic, strict_qps,
};
use criterion::{Criterion, criterion_group, criterion_main};

const TICKS: usize = 20_000;
const PASSES: usize = 5;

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
    // Tick 0 builds the rows and the solver's cache (the cost of a contact
    // change, timed by `dense_rebuild`); the worst tick is over the others.
    let worst = best.iter().skip(1).copied().fold(0.0, f64::max);
    let pct = |n: usize| 100.0 * n as f64 / TICKS as f64;
    println!(
        "{name}: {}; worst tick {worst:.3} us \
         ({passes} x {TICKS} ticks; solved {:.1}%, relaxed {:.1}%, active inequality {:.1}%)",
        Summary::of(all),
        pct(solved),
        pct(relaxed),
        pct(active),
    );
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

    for (seq_name, seq) in SEQUENCES {
        // The bare solver on the prebuilt strict QPs (generic `solve`, which
        // compares the matrices with its cache), as the peers see them.
        let (h, qps) = strict_qps(seq, 0..TICKS);
        let mut all = Vec::with_capacity(TICKS * PASSES);
        for _ in 0..PASSES {
            let mut bare = DenseQp::<12, 6, 22>::new(DenseQpSettings::default()).unwrap();
            bare.set_hessian(&h).unwrap();
            for (qp, _) in &qps {
                let t0 = Instant::now();
                black_box(bare.solve(black_box(qp)).unwrap());
                all.push(t0.elapsed().as_secs_f64() * 1e6);
            }
        }
        println!(
            "{seq_name}/bare_dense_warm (strict QP only): {}",
            Summary::of(all)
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

    // The first tick's QP of `realistic` under the Hessian of `stress` (the
    // same: the weights are constant).
    let (_, qps) = strict_qps(realistic, 0..1);
    let (h, _) = strict_qps(drifting, 0..1);
    let mut bare = DenseQp::<12, 6, 22>::new(DenseQpSettings::default()).unwrap();
    bare.set_hessian(&h).unwrap();
    let fixed = qps[0].0;
    c.bench_function("wrench_qp_2feet/bare_dense_fixed", |b| {
        b.iter(|| black_box(bare.solve(black_box(&fixed)).unwrap()))
    });
    for (seq_name, seq) in SEQUENCES {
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
