//! Scans seeds of the random feasible contact-wrench problems of
//! `tests/qp_wrench.rs` (`balance_testkit::wrench_qp::random_problem`)
//! through the property checks the tests assert on the clarabel backend,
//! and prints every problem on which one would fail:
//!
//! - the linearized cone agrees with the dense backend (both solved,
//!   objectives within 1e-5 relative, wrenches within 1e-3);
//! - the exact cone is never worse than the inscribed pyramid (solved,
//!   objective at most the dense one, body wrench within 1e-5, admissible).
//!
//! The property tests draw 256 seeds per run; this is the tool that looks at
//! tens of thousands (docs/benchmarks.md, "Contact-wrench QP"). It exits
//! with a failure status if any case fails.
//!
//! ```text
//! cargo run --release --example scan_conic_seeds -- [COUNT] [--tol TOL] [--seeds S1,S2,...]
//! ```
//!
//! - `COUNT`: how many seeds (default 2000): `0, 1, ...` spread over `u64`
//!   by the golden-ratio multiplier `0x9E3779B97F4A7C15`;
//! - `--tol TOL`: clarabel's tolerance (default 1e-10, the tests' value);
//! - `--seeds S1,S2,...`: these seeds instead (e.g. the ones a proptest
//!   failure printed).

use std::process::ExitCode;

use balance_core::optimize::WrenchBackend;
use balance_testkit::wrench_qp::{
    conic, dense, exact_not_worse, linearized_agreement, random_problem,
};

struct Args {
    seeds: Vec<u64>,
    tolerance: f64,
}

fn parse() -> Result<Args, String> {
    let mut count: u64 = 2000;
    let mut tolerance = 1e-10;
    let mut seeds = None;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = |name: &str| args.next().ok_or(format!("{name} needs a value"));
        match a.as_str() {
            "--tol" => {
                let v = value("--tol")?;
                tolerance = v.parse().map_err(|e| format!("--tol {v}: {e}"))?;
            }
            "--seeds" => {
                let v = value("--seeds")?;
                let list: Result<Vec<u64>, _> = v.split(',').map(str::parse).collect();
                seeds = Some(list.map_err(|e| format!("--seeds {v}: {e}"))?);
            }
            n => count = n.parse().map_err(|e| format!("COUNT {n}: {e}"))?,
        }
    }
    let seeds = seeds.unwrap_or_else(|| {
        (0..count)
            .map(|s| s.wrapping_mul(0x9E37_79B9_7F4A_7C15))
            .collect()
    });
    Ok(Args { seeds, tolerance })
}

fn main() -> ExitCode {
    let args = match parse() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("{e}\nusage: scan_conic_seeds [COUNT] [--tol TOL] [--seeds S1,S2,...]");
            return ExitCode::FAILURE;
        }
    };
    let mut failures = 0usize;
    for &seed in &args.seeds {
        // Fresh solvers per problem, as the property tests use them.
        let p = random_problem(seed);
        let d = dense().solve(&p).expect("a finite problem");
        let c = conic(false, args.tolerance)
            .solve(&p)
            .expect("a finite problem");
        let e = conic(true, args.tolerance)
            .solve(&p)
            .expect("a finite problem");
        for (cone, check) in [
            ("linearized", linearized_agreement(&d, &c)),
            ("exact", exact_not_worse(&p, &d, &e)),
        ] {
            if let Err(why) = check {
                failures += 1;
                println!("seed {seed}: {cone} cone: {why}");
            }
        }
    }
    println!(
        "{failures} failing checks over {} seeds (tolerance {:e})",
        args.seeds.len(),
        args.tolerance
    );
    if failures == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}
