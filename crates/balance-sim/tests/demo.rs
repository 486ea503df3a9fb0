//! The demo runs, is deterministic and writes well-formed files.

use std::path::PathBuf;

use balance_sim::demo::{self, DemoOptions};
use balance_sim::scenario;
use balance_sim::svg;

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("balance-sim-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn short(name: &str) -> DemoOptions {
    DemoOptions {
        out: temp_dir(name),
        duration: 1.5,
        ..DemoOptions::default()
    }
}

#[test]
fn demo_completes_and_writes_csv_and_well_formed_svg_per_run() {
    let opts = short("demo");
    let report = demo::run_demo(&opts).unwrap();
    assert!(!report.results.is_empty());
    for r in &report.results {
        let csv = std::fs::read_to_string(opts.out.join(format!("{}.csv", r.scenario))).unwrap();
        let mut lines = csv.lines();
        assert_eq!(lines.next(), Some(scenario::CSV_HEADER));
        let n_cols = scenario::CSV_HEADER.split(',').count();
        assert!(lines.clone().count() > 10, "{}: too few rows", r.scenario);
        assert!(lines.all(|l| l.split(',').count() == n_cols));
        let svg_text =
            std::fs::read_to_string(opts.out.join(format!("{}.svg", r.scenario))).unwrap();
        assert!(svg::check_well_formed(&svg_text).unwrap() > 20);
        assert!(svg_text.contains("<svg") && svg_text.contains("<polyline"));
    }
    for f in [
        "fig_5_5_lip_phase_portrait.svg",
        "fig_5_9a_regulator_intersecting.svg",
        "fig_5_9b_best_com_zmp_regulator.svg",
        "fig_5_13_lrwp_phase_portrait.svg",
    ] {
        let text = std::fs::read_to_string(opts.out.join(f)).unwrap();
        assert!(svg::check_well_formed(&text).unwrap() > 50, "{f}");
    }
    assert!(opts.out.join("summary.txt").exists());
    let _ = std::fs::remove_dir_all(&opts.out);
}

#[test]
fn same_run_twice_gives_identical_csv() {
    let opts = short("determinism");
    let mut a = demo::runs(&opts).unwrap();
    let mut b = demo::runs(&opts).unwrap();
    for (ra, rb) in a.iter_mut().zip(b.iter_mut()) {
        let x = scenario::run(&ra.scenario, ra.controller.as_mut()).unwrap();
        let y = scenario::run(&rb.scenario, rb.controller.as_mut()).unwrap();
        assert_eq!(x.csv(), y.csv(), "{}", ra.scenario.name);
        // And the same controller object run again after reset.
        let z = scenario::run(&ra.scenario, ra.controller.as_mut()).unwrap();
        assert_eq!(x.csv(), z.csv(), "{} after reset", ra.scenario.name);
    }
}

#[test]
fn unknown_scenario_is_an_error() {
    let opts = short("unknown");
    assert!(demo::run_selected(&opts, Some("no-such-run")).is_err());
    let _ = std::fs::remove_dir_all(&opts.out);
}
