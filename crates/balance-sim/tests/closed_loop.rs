//! Closed-loop checks: every wired stabilizer recovers from the documented
//! push (0.3 m/s at t = 0.5 s; 30 degrees from x for the 2D plants), the
//! plain ICP falls from a push beyond the LIP region (5.2) while the LRWP
//! variant recovers (5.62), and the documented exceptions behave as stated.

use balance_sim::reduced::demo::{self, DemoOptions};
use balance_sim::reduced::scenario::{self, Outcome, RunResult};

fn results() -> Vec<RunResult> {
    let opts = DemoOptions {
        duration: 3.0,
        ..DemoOptions::default()
    };
    demo::runs(&opts)
        .unwrap()
        .into_iter()
        .map(|mut r| scenario::run(&r.scenario, r.controller.as_mut()).unwrap())
        .collect()
}

#[test]
fn stabilizers_recover_and_the_documented_exceptions_fall() {
    let res = results();
    let by = |name: &str| res.iter().find(|r| r.scenario == name).unwrap();
    for r in &res {
        assert!(r.error.is_none(), "{}: {:?}", r.scenario, r.error);
        match r.scenario.as_str() {
            // No stabilizer: the LIP diverges from the push.
            "open-loop-lip1d" => assert!(r.fell(), "{}", r.scenario),
            // TPCC's IP control (5.37) stabilizes the angle theta of (5.38)
            // but not the CoM position: with the ZMP realized directly, the
            // gCoM velocity tends to K/(K - g) times the push (2x for K = 2g)
            // and the xCoM leaves the foot.
            "tpcc-lip2d" => assert!(r.fell(), "{}", r.scenario),
            // xCoM 0.110 m > l_f = 0.096 m: no CoP can capture it (5.2).
            "icp-beyond-lip1d" => assert!(matches!(r.outcome, Outcome::Fell(t) if t < 0.6)),
            _ => {
                assert!(
                    r.recovered(),
                    "{} did not recover: {:?}",
                    r.scenario,
                    r.outcome
                );
                // The actual CoP never leaves the foot (the plant's physics),
                // and the CoM comes back to rest above the ankle.
                let last = r.rows.last().unwrap();
                assert!(
                    last.com.x.abs() < 0.01 && last.com.y.abs() < 0.01,
                    "{}",
                    r.scenario
                );
            }
        }
        for row in &r.rows {
            assert!(row.cop.x <= 0.096 + 1e-12 && row.cop.x >= -0.096 - 1e-12);
        }
    }
    // The beyond-the-LIP-region push is recovered only with the reaction
    // wheel, which must actually be used (|m_c| up to m_c^max = 2 N m).
    let lrwp = by("lrwp-beyond-lip1d");
    assert!(lrwp.recovered());
    let peak_m = lrwp
        .rows
        .iter()
        .map(|r| r.moment.y.abs())
        .fold(0.0, f64::max);
    assert!(peak_m > 1.0 && peak_m <= 2.0 + 1e-12, "peak m_c = {peak_m}");
    // The lag runs see a lagged CoP: it differs from the command.
    let lag = by("icp-lag-lip1d");
    assert!(
        lag.rows
            .iter()
            .any(|r| (r.cop.x - r.cop_cmd.x).abs() > 1e-3)
    );
    // The DCM run moves vertically only slightly around the nominal height.
    let dcm = by("dcm-pm3d");
    assert!(dcm.rows.iter().all(|r| (r.com.z - 0.279).abs() < 0.01));
}
