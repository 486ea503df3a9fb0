//! Loops the conic (clarabel) contact-wrench backend along the control
//! sequences of `benches/wrench_qp.rs` (`balance_testkit::wrench_qp`) and
//! prints median/p99 per tick and the mean iteration count (a quick A/B and
//! `perf record` target).
//!
//! ```text
//! cargo run --release --example conic_probe -- [realistic|stress] [ticks] [passes]
//! ```
//!
//! `PROBE_REF=1` compares every tenth tick with a solve at tolerance 1e-10;
//! `PROBE_TOL` sets the probed solver's tolerance.

use std::hint::black_box;
use std::time::Instant;

use balance_core::optimize::{ConicSettings, ConicWrenchQp, WrenchBackend, WrenchSettings};
use balance_testkit::timing::Summary;
use balance_testkit::wrench_qp::{problem, realistic, sequence};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let name = args.get(1).map_or("realistic", String::as_str);
    let ticks: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(20_000);
    let passes: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(1);
    let seq = sequence(name).unwrap_or(realistic);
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
    let n = times.len();
    println!(
        "{name}: {}; mean iterations {:.2}, not solved {relaxed}",
        Summary::of(times),
        iters as f64 / n as f64,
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
