//! The demos run, are deterministic and write well-formed files: the
//! reduced-model demo (CSV and SVG per run, the phase portraits), a
//! push-recovery run on the multibody simulator (CSV and four plots) and
//! the push map (CSV and polar plot); CSV numbers parse back exactly.

use std::path::PathBuf;

use balance_sim::push_map::{PushMapRow, write_push_map};
use balance_sim::push_recovery::{self, ControllerKind, RunOptions, Scenario};
use balance_sim::reduced::demo::{self, DemoOptions};
use balance_sim::reduced::scenario;

/// A minimal well-formedness check of XML text: balanced start/end tags,
/// properly closed comments and declarations, balanced quotes, a single
/// root. Returns the number of elements, or the first structural error.
fn check_well_formed(text: &str) -> Result<usize, String> {
    let mut stack: Vec<String> = Vec::new();
    let mut rest = text;
    let mut count = 0usize;
    let mut roots = 0usize;
    while let Some(i) = rest.find('<') {
        let (between, tail) = rest.split_at(i);
        if between.contains('>') {
            return Err("stray '>' in text".to_owned());
        }
        let end = tail.find('>').ok_or("unterminated tag")?;
        let (tag, after) = tail.split_at(end + 1);
        rest = after;
        let inner = tag.get(1..tag.len() - 1).ok_or("empty tag")?;
        if inner.starts_with('?') || inner.starts_with('!') {
            continue;
        }
        if let Some(name) = inner.strip_prefix('/') {
            let open = stack.pop().ok_or_else(|| format!("unmatched </{name}>"))?;
            if open != name.trim() {
                return Err(format!("<{open}> closed by </{name}>"));
            }
            continue;
        }
        let name: String = inner
            .chars()
            .take_while(|c| !c.is_whitespace() && *c != '/')
            .collect();
        if name.is_empty() {
            return Err("tag without name".to_owned());
        }
        if inner.matches('"').count() % 2 != 0 {
            return Err(format!("unbalanced quotes in <{name}>"));
        }
        count += 1;
        if stack.is_empty() {
            roots += 1;
        }
        if !inner.ends_with('/') {
            stack.push(name);
        }
    }
    if let Some(open) = stack.pop() {
        return Err(format!("<{open}> never closed"));
    }
    if roots != 1 {
        return Err(format!("{roots} root elements"));
    }
    Ok(count)
}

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
        assert!(check_well_formed(&svg_text).unwrap() > 20);
        assert!(svg_text.contains("<svg") && svg_text.contains("<polyline"));
    }
    for f in [
        "fig_5_5_lip_phase_portrait.svg",
        "fig_5_9a_regulator_intersecting.svg",
        "fig_5_9b_best_com_zmp_regulator.svg",
        "fig_5_13_lrwp_phase_portrait.svg",
    ] {
        let text = std::fs::read_to_string(opts.out.join(f)).unwrap();
        assert!(check_well_formed(&text).unwrap() > 50, "{f}");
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

#[test]
fn checker_rejects_broken_xml() {
    assert!(check_well_formed("<svg><g></g></svg>").is_ok());
    assert!(check_well_formed("<svg><g></svg>").is_err());
    assert!(check_well_formed("<svg></svg><svg></svg>").is_err());
    assert!(check_well_formed("<svg><text x=\"1>a</text></svg>").is_err());
}

#[test]
fn push_recovery_writes_its_log_and_four_well_formed_plots() {
    let out = temp_dir("multibody");
    let opts = RunOptions {
        controller: ControllerKind::SimpleBalance,
        duration: 0.05,
        push: Scenario::Demo.push(None),
        solver_iterations: 1,
        progress: false,
    };
    let r = push_recovery::run(&opts).unwrap();
    let files = push_recovery::write_outputs(&r, &out, "a<b&c").unwrap();
    assert_eq!(files.len(), 5);
    let csv = std::fs::read_to_string(&files[0]).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header, r.log.header);
    // Every number parses back to the bits of the log (NaN stays NaN).
    for (line, row) in lines.zip(&r.log.rows) {
        let vals: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        assert_eq!(vals.len(), row.len());
        for (a, b) in vals.iter().zip(row) {
            assert!(
                a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
                "{a} vs {b}"
            );
        }
    }
    for f in &files[1..] {
        let text = std::fs::read_to_string(f).unwrap();
        assert!(check_well_formed(&text).unwrap() > 20, "{}", f.display());
        assert!(
            text.contains("<polyline") || text.contains("<path"),
            "{}",
            f.display()
        );
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn push_map_writes_csv_and_polar_plot() {
    let out = temp_dir("push-map");
    let rows: Vec<PushMapRow> = (0..4)
        .map(|i| PushMapRow {
            angle: std::f64::consts::FRAC_PI_2 * f64::from(i),
            survived: 0.5 + 0.1 * f64::from(i),
            failed: 0.6 + 0.1 * f64::from(i),
            bound: 2.0,
            bound_am: 3.0,
        })
        .collect();
    let [csv, svg] = write_push_map(&rows, "simple-balance", &out).unwrap();
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("angle_deg,survived_Ns,failed_Ns,bound_5_2_Ns,bound_5_62_Ns")
    );
    for (line, r) in lines.zip(&rows) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        assert_eq!(
            v,
            [
                r.angle.to_degrees(),
                r.survived,
                r.failed,
                r.bound,
                r.bound_am
            ]
        );
    }
    let plot = std::fs::read_to_string(&svg).unwrap();
    assert!(check_well_formed(&plot).unwrap() > 20);
    assert!(plot.contains("push map: simple-balance"));
    let _ = std::fs::remove_dir_all(&out);
}
