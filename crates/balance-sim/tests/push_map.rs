//! The push map of the simple balance controller of Fig. 5.25 on the bundled robot:
//! 8 horizontal directions, bisection of the largest survived push, beside
//! the bounds of the dynamic stability region (5.2) and of the region
//! enlarged by angular momentum (5.62).
//!
//! Coarse (3 halvings of [0, 1.6] N s, 2 s runs: 32 runs, about a minute
//! in the debug build on two threads); `balance-sim push-map` runs the fine
//! one (see docs/benchmarks.md).

use balance_sim::push_map::{
    PushMapSettings, finite_push_factor, hoap2_omega, push_map, push_survival,
};
use balance_sim::push_recovery::{ControllerKind, PUSH_DURATION};

/// Regression pin (N s): the push map's range. Every direction survives some
/// trial (a bracket above 0) and fails below this, the largest trial
/// impulse; the chapter bounds the survived push by (5.2) from above
/// (asserted below), not from below. Measured 2026-12-19 at f138cbd:
/// survived 1.0 N s toward +x (0 deg), 0.8 N s at 135 and 225 deg, 0.6 N s
/// in the other directions; failed 0.2 N s above each.
const REGRESSION_PIN_PUSH_MAP_RANGE: f64 = 1.6;

#[test]
fn simple_balance_push_map_below_the_bounds_and_mirror_symmetric() {
    let settings = PushMapSettings {
        directions: 8,
        max_impulse: REGRESSION_PIN_PUSH_MAP_RANGE,
        bisections: 3,
        threads: 2,
        ..PushMapSettings::default()
    };
    let tol = settings.max_impulse / f64::powi(2.0, settings.bisections as i32);
    let rows = push_map(
        push_survival(ControllerKind::SimpleBalance, 2.0, 1),
        &settings,
        false,
    )
    .unwrap();
    let k = finite_push_factor(hoap2_omega().unwrap(), PUSH_DURATION);
    assert!(k > 1.2 && k < 1.4, "{k}");
    for r in &rows {
        println!(
            "{:5.1} deg: survived {:.3}, failed {:.3}, bound (5.2) {:.3}, (5.62) {:.3} N s",
            r.angle.to_degrees(),
            r.survived,
            r.failed,
            r.bound,
            r.bound_am
        );
        // The bracket is a real one: something survived, something fell.
        assert!(r.survived > 0.0 && r.failed < REGRESSION_PIN_PUSH_MAP_RANGE);
        assert!((r.failed - r.survived - tol).abs() < 1e-12);
        // Below the theoretical bound (5.2) of the applied (0.1 s) push in
        // every direction: no controller keeping the CoP in the BoS can do
        // better on the LIP; and below the (5.62) one a fortiori.
        assert!(r.survived <= k * r.bound, "{r:?}");
        assert!(r.bound_am > r.bound);
    }
    // The robot and its stance are mirror-symmetric about the x axis:
    // directions theta and -theta survive the same push within the
    // bisection tolerance.
    for (a, b) in [(1, 7), (2, 6), (3, 5)] {
        let d = (rows[a].survived - rows[b].survived).abs();
        assert!(d <= tol + 1e-12, "{:?} vs {:?}", rows[a], rows[b]);
    }
}
