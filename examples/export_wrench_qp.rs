//! Exports the two-foot contact-wrench QP (the WD task of Table 5.3: 12
//! variables, 6 equalities, 22 inequalities) along one of the control
//! sequences of `benches/wrench_qp.rs` (`realistic`: a DCM tracker's sway;
//! `stress`: the hard drift), for `benches/qp_peers.py`, and prints native
//! timings of the dense solver on exactly those problems.
//!
//! ```text
//! cargo run --release --example export_wrench_qp -- [out/wrench_qp.bin] [problems] [realistic|stress]
//! ```
//!
//! File layout (all little-endian `f64`): header `[count, N, ME, MI]`, then
//! `H` (N x N, row-major), then per problem `g` (N), `A_eq` (ME x N,
//! row-major), `b_eq` (ME), `A_in` (MI x N, row-major), `b_in` (MI) and our
//! solution `x` (N). The QP is `min 1/2 x^T H x + g^T x` s.t.
//! `A_eq x = b_eq`, `A_in x <= b_in`.

use std::hint::black_box;
use std::io::Write;
use std::time::Instant;

use balance_core::Vec3;
use balance_core::contact::Wrench;
use balance_core::optimize::{DenseQp, DenseQpSettings, QpProblem, WrenchBackend};
use balance_testkit::timing::Summary;
use balance_testkit::wrench_qp::{dense, problem, sequence, strict_qps};

const N: usize = 12;
const ME: usize = 6;
const MI: usize = 22;
/// Ticks between exported problems (the sequence runs at 1 kHz).
const STRIDE: usize = 10;

fn stats(name: &str, v: Vec<f64>) {
    let s = Summary::of(v);
    println!("{name:<34} {s} (n = {})", s.n);
}

fn main() {
    let mut args = std::env::args().skip(1);
    let path = args.next().unwrap_or_else(|| "out/wrench_qp.bin".into());
    let count: usize = args.next().map(|s| s.parse().unwrap()).unwrap_or(2000);
    let seq_name = args.next().unwrap_or_else(|| "stress".into());
    let seq = sequence(&seq_name)
        .unwrap_or_else(|| panic!("unknown sequence {seq_name:?} (realistic or stress)"));

    // Build the problems with the wrench backend (this is also its solution).
    let (h, built) = strict_qps(seq, (0..count).map(|i| i * STRIDE));
    let active = built
        .iter()
        .filter(|(_, s)| s.active_inequalities > 0)
        .count();
    let qps: Vec<QpProblem<N, ME, MI>> = built.into_iter().map(|(qp, _)| qp).collect();

    // Native timings of the bare solver on exactly these problems.
    let mut warm = DenseQp::<N, ME, MI>::new(DenseQpSettings::default()).unwrap();
    let mut cold = DenseQp::<N, ME, MI>::new(DenseQpSettings {
        warm_start: false,
        ..DenseQpSettings::default()
    })
    .unwrap();
    warm.set_hessian(&h).unwrap();
    cold.set_hessian(&h).unwrap();
    let mut xs = Vec::with_capacity(count);
    let mut statuses = std::collections::BTreeMap::new();
    for qp in &qps {
        let info = cold.solve(qp).unwrap();
        *statuses
            .entry(format!("{:?}", info.status))
            .or_insert(0usize) += 1;
        xs.push(
            cold.solution()
                .unwrap_or_else(|| nalgebra::SVector::repeat(f64::NAN)),
        );
    }
    for (name, qp_solver) in [
        ("bare dense, cold", &mut cold),
        ("bare dense, warm", &mut warm),
    ] {
        let mut t = Vec::with_capacity(count * 5);
        for _ in 0..5 {
            for qp in &qps {
                let t0 = Instant::now();
                black_box(qp_solver.solve(black_box(qp)).unwrap());
                t.push(t0.elapsed().as_secs_f64() * 1e6);
            }
        }
        stats(name, t);
    }
    // Warm solve time by category (status and active inequalities).
    let mut cats = std::collections::BTreeMap::<String, Vec<f64>>::new();
    for _ in 0..5 {
        for qp in &qps {
            let t0 = Instant::now();
            let info = black_box(warm.solve(black_box(qp)).unwrap());
            let dt = t0.elapsed().as_secs_f64() * 1e6;
            let key = format!(
                "  {:?}, {} active, {} it",
                info.status,
                info.active_inequalities.min(3),
                info.iterations.min(5)
            );
            cats.entry(key).or_default().push(dt);
        }
    }
    for (k, v) in cats {
        stats(&k, v);
    }
    // The whole per-tick path (problem build + solve), inputs precomputed.
    let inputs: Vec<(Wrench, Vec3)> = (0..20_000).map(seq).collect();
    let mut full = dense();
    let mut p = problem();
    let mut t = Vec::with_capacity(inputs.len());
    for (w, c) in &inputs {
        p.body_wrench = *w;
        p.reference_point = *c;
        let t0 = Instant::now();
        black_box(full.solve(black_box(&p)).unwrap());
        t.push(t0.elapsed().as_secs_f64() * 1e6);
    }
    stats("wrench QP (build + warm solve)", t);
    // Empty timer overhead (subtract from the numbers above if it matters).
    let mut t = Vec::with_capacity(count);
    for _ in 0..count {
        let t0 = Instant::now();
        t.push(t0.elapsed().as_secs_f64() * 1e6);
    }
    stats("timer overhead", t);
    println!(
        "{count} problems (every {STRIDE}th tick of the {seq_name} sequence), {active} with an active inequality; strict statuses {statuses:?}"
    );

    if let Some(dir) = std::path::Path::new(&path).parent() {
        std::fs::create_dir_all(dir).unwrap();
    }
    let mut out = Vec::<f64>::new();
    out.extend([count as f64, N as f64, ME as f64, MI as f64]);
    for i in 0..N {
        for j in 0..N {
            out.push(h[(i, j)]);
        }
    }
    for (qp, x) in qps.iter().zip(&xs) {
        out.extend(qp.g.iter());
        for i in 0..ME {
            for j in 0..N {
                out.push(qp.a_eq[(i, j)]);
            }
        }
        out.extend(qp.b_eq.iter());
        for i in 0..MI {
            for j in 0..N {
                out.push(qp.a_in[(i, j)]);
            }
        }
        out.extend(qp.b_in.iter());
        out.extend(x.iter());
    }
    let bytes: Vec<u8> = out.iter().flat_map(|v| v.to_le_bytes()).collect();
    std::fs::File::create(&path)
        .unwrap()
        .write_all(&bytes)
        .unwrap();
    println!("wrote {path}");
}
