//! Loops the conic (clarabel) contact-wrench backend along the control
//! sequences of `benches/wrench_qp.rs` and prints median/p99 per tick and
//! the mean iteration count (a quick A/B and `perf record` target).
//!
//! ```text
//! cargo run --release --example conic_probe -- [realistic|stress] [ticks] [passes]
//! ```

#[path = "../benches/support/wrench_sequence.rs"]
mod wrench_sequence;

use std::hint::black_box;
use std::time::Instant;

use balance_core::optimize::{ConicSettings, ConicWrenchQp, WrenchBackend, WrenchSettings};
use wrench_sequence::{drifting, problem, realistic};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let name = args.get(1).map_or("realistic", String::as_str);
    let ticks: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(20_000);
    let passes: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(1);
    let seq = if name == "stress" {
        drifting
    } else {
        realistic
    };
    let mut p = problem();
    let mut times = Vec::with_capacity(ticks * passes);
    let (mut iters, mut relaxed) = (0usize, 0usize);
    let reference = std::env::var("PROBE_REF").is_ok();
    let mut refs = ConicWrenchQp::<2>::new(
        WrenchSettings::default(),
        ConicSettings {
            tolerance: 1e-10,
            ..ConicSettings::default()
        },
    )
    .expect("settings");
    let mut err: f64 = 0.0;
    let mut it_bad = 0usize;
    for _ in 0..passes {
        let tol = std::env::var("PROBE_TOL")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(ConicSettings::default().tolerance);
        let mut s = ConicWrenchQp::<2>::new(
            WrenchSettings::default(),
            ConicSettings {
                tolerance: tol,
                ..ConicSettings::default()
            },
        )
        .expect("settings");
        for k in 0..ticks {
            let (w, c) = seq(k);
            p.body_wrench = w;
            p.reference_point = c;
            let t0 = Instant::now();
            let out = black_box(s.solve(black_box(&p)).expect("solve"));
            times.push(t0.elapsed().as_secs_f64() * 1e6);
            iters += out.iterations;
            if reference && k % 10 == 0 {
                let r = refs.solve(&p).expect("solve");
                for i in 0..2 {
                    err = err.max((r.wrenches[i] - out.wrenches[i]).amax());
                }
            }
            let bad = out.status != balance_core::optimize::WrenchStatus::Solved;
            if bad && name == "realistic" && relaxed < 5 {
                println!(
                    "  tick {k}: {:?} after {} iterations",
                    out.status, out.iterations
                );
            }
            relaxed += usize::from(bad);
            if bad {
                it_bad += out.iterations;
            }
        }
    }
    times.sort_by(f64::total_cmp);
    let q = |f: f64| times[((times.len() - 1) as f64 * f) as usize];
    println!(
        "{name}: median {:.2} us, p99 {:.2} us, max {:.1} us; mean iterations {:.2}, not solved {}",
        q(0.5),
        q(0.99),
        q(1.0),
        iters as f64 / times.len() as f64,
        relaxed
    );
    if relaxed > 0 {
        println!(
            "  mean iterations of the not-solved ticks {:.2}",
            it_bad as f64 / relaxed as f64
        );
    }
    if reference {
        println!("  max |F - F_ref(tol 1e-10)| = {err:.2e}");
    }
}
