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
    for _ in 0..passes {
        let mut s = ConicWrenchQp::<2>::new(WrenchSettings::default(), ConicSettings::default())
            .expect("settings");
        for k in 0..ticks {
            let (w, c) = seq(k);
            p.body_wrench = w;
            p.reference_point = c;
            let t0 = Instant::now();
            let out = black_box(s.solve(black_box(&p)).expect("solve"));
            times.push(t0.elapsed().as_secs_f64() * 1e6);
            iters += out.iterations;
            relaxed += usize::from(out.status != balance_core::optimize::WrenchStatus::Solved);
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
}
