//! Closed-loop checks: every wired stabilizer recovers from the documented
//! push (0.3 m/s at t = 0.5 s; 30 degrees from x for the 2D plants), the
//! plain ICP falls from a push beyond the LIP region (5.2) while the LRWP
//! variant recovers (5.62), and the documented exceptions behave as stated.

use balance_sim::reduced::demo::{self, DemoOptions};
use balance_sim::reduced::scenario::{self, Outcome, RunResult};

// What the chapter claims here is recovery, the falls and the saturation of
// the reaction wheel; how fast and how far is this implementation's, pinned
// by the `REGRESSION_PIN_` constants (measured 2026-12-19 at f138cbd with the
// demo's default gains, 3 s runs).

/// Regression pin (s): the plain ICP stabilizer falls from the push beyond
/// the LIP region (pushed at 0.5 s) before this time. Measured: 0.501 s
/// (the first step after the push). The chapter claims the fall (5.2), not
/// its time.
const REGRESSION_PIN_ICP_BEYOND_FALL_TIME: f64 = 0.6;
/// Regression pin (m): 2.5 s after the push every recovering plant's CoM is
/// back within this of the ankle in x and y. Measured: at most 4.5 mm
/// (grf-lag-lip1d; best-com-zmp-lip1d 3.3 mm, zmp-manipulation-ip1d 1.4 mm,
/// the others below 1 mm).
const REGRESSION_PIN_REST_OFFSET: f64 = 0.01;
/// Regression pin (N m): the reaction wheel recovering the beyond-the-LIP
/// push peaks above this moment (it is really used; its limit is m_c^max =
/// 2 N m). Measured: 2.000 N m (it saturates).
const REGRESSION_PIN_LRWP_PEAK_MOMENT: f64 = 1.0;
/// Regression pin (m): with the GRF lag (5.32) the realized CoP differs from
/// the command by more than this on some tick. Measured: 61 mm.
const REGRESSION_PIN_LAG_COP_DIFFERENCE: f64 = 1e-3;
/// Regression pin (m): the DCM stabilizer's CoM stays within this of the
/// nominal height 0.279 m. Measured: 0 (the height does not move under
/// this horizontal push).
const REGRESSION_PIN_DCM_HEIGHT_BAND: f64 = 0.01;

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

/// TPCC (5.35)-(5.44) with the ZMP realized directly: (5.36) and the IP
/// control (5.37) give (5.38), which drives the lean `theta = (r_g - r_p)/z_g`
/// to zero, but nothing drives the CoM back to `r_p_ref`. After a push `v0`,
/// `rddot_g = omega^2 (r_g - r_p) = g theta`, so `rdot_g -> v0 + g int theta
/// = v0 K/(K - g)` (integrating (5.38) from `theta(0) = 0`, `thetadot(0) =
/// v0/z_g` gives `int theta = v0/(K - g)`): for `K = 2 g` the CoM drifts at
/// twice the push speed and the xCoM `r_g + rdot_g/omega` leaves every
/// bounded BoS, so by (5.2) the robot must fall. This checks the fall and
/// that the CoM, until then, accelerates along the push (the first lobe of
/// `theta > 0` lasts `pi/omega_d = 0.65 s` for the defaults), between `v0`
/// and the drift speed.
fn tpcc_falls_as_5_38_predicts(r: &RunResult) {
    let opts = DemoOptions::default();
    let Outcome::Fell(t_fall) = r.outcome else {
        panic!("tpcc-lip2d: (5.38) predicts a fall, got {:?}", r.outcome);
    };
    let v0 = opts.push;
    let k_over = {
        let s = balance_core::stabilizer::tpcc::TpccSettings::default();
        s.k / (s.k - s.g)
    };
    let dir = opts.push_angle.to_radians();
    let after: Vec<_> = r
        .rows
        .iter()
        .filter(|row| row.t > opts.push_time + opts.dt && row.t <= t_fall)
        .collect();
    assert!(!after.is_empty() && t_fall < opts.push_time + 0.65);
    for row in &after {
        let v = row.com_vel.xy();
        let speed = v.norm();
        assert!(
            speed >= v0 - 1e-9 && speed <= k_over * v0,
            "t = {}: |v| = {speed}",
            row.t
        );
        assert!((v.y.atan2(v.x) - dir).abs() < 1e-6, "t = {}", row.t);
    }
    // The fall is the xCoM leaving the foot (5.2).
    let last = after.last().unwrap();
    let foot = balance_core::robots::hoap2_foot_bos().unwrap();
    assert!(!foot.contains(&last.xcom), "xcom {:?}", last.xcom);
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
            "tpcc-lip2d" => tpcc_falls_as_5_38_predicts(r),
            // xCoM 0.110 m > l_f = 0.096 m: no CoP can capture it (5.2).
            "icp-beyond-lip1d" => {
                println!("{}: {:?}", r.scenario, r.outcome);
                assert!(
                    matches!(r.outcome, Outcome::Fell(t) if t < REGRESSION_PIN_ICP_BEYOND_FALL_TIME),
                    "{:?}",
                    r.outcome
                );
            }
            _ => {
                assert!(
                    r.recovered(),
                    "{} did not recover: {:?}",
                    r.scenario,
                    r.outcome
                );
                // The CoM comes back to rest above the ankle.
                let last = r.rows.last().unwrap();
                println!(
                    "{}: final CoM ({:.2e}, {:.2e}) m",
                    r.scenario, last.com.x, last.com.y
                );
                assert!(
                    last.com.x.abs() < REGRESSION_PIN_REST_OFFSET
                        && last.com.y.abs() < REGRESSION_PIN_REST_OFFSET,
                    "{}",
                    r.scenario
                );
            }
        }
        // The actual CoP never leaves the foot (the plant's physics).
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
    println!("lrwp-beyond-lip1d: peak m_c {peak_m:.3} N m");
    assert!(peak_m <= 2.0 + 1e-12, "peak m_c = {peak_m}");
    assert!(
        peak_m > REGRESSION_PIN_LRWP_PEAK_MOMENT,
        "peak m_c = {peak_m}"
    );
    // The lag runs see a lagged CoP: it differs from the command.
    let lag = by("icp-lag-lip1d")
        .rows
        .iter()
        .map(|r| (r.cop.x - r.cop_cmd.x).abs())
        .fold(0.0, f64::max);
    println!("icp-lag-lip1d: largest |CoP - command| {lag:.2e} m");
    assert!(lag > REGRESSION_PIN_LAG_COP_DIFFERENCE, "{lag}");
    // The DCM run moves vertically only slightly around the nominal height.
    let dz = by("dcm-pm3d")
        .rows
        .iter()
        .map(|r| (r.com.z - 0.279).abs())
        .fold(0.0, f64::max);
    println!("dcm-pm3d: largest |z - 0.279| {dz:.2e} m");
    assert!(dz < REGRESSION_PIN_DCM_HEIGHT_BAND, "{dz}");
}
