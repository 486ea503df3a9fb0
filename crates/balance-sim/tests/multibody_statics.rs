//! Statics: the bundled robot standing at rest in the
//! nominal configuration, held by the position-mode servo; the measured
//! normal forces sum to m g within 0.1 % and the measured net CoP is within
//! 1 mm of the CoM's ground projection.

use balance_sim::multibody::{MultibodySim, Observation, run};
use balance_sim::push_recovery::ControllerKind;

fn stand(iterations: usize) -> (MultibodySim, Observation) {
    let mut sim = MultibodySim::hoap2(|s| s.solver_iterations = iterations).unwrap();
    // The position servo holding the nominal posture (kp 300, kd 10).
    let mut hold = ControllerKind::JointHold.build(&sim).unwrap();
    let summary = run(&mut sim, hold.as_mut(), 0.001, 1.0, None).unwrap();
    assert!(!summary.fell);
    let obs = sim.observe().unwrap();
    (sim, obs)
}

fn check(sim: &MultibodySim, obs: &Observation) {
    let mg = sim.mass() * balance_core::GRAVITY;
    let err = (obs.normal_force - mg).abs() / mg;
    let com = sim.com();
    let zmp = obs.zmp.unwrap();
    let d = ((zmp.x - com.x).powi(2) + (zmp.y - com.y).powi(2)).sqrt();
    println!(
        "normal force {:.6} N vs m g {:.6} N (rel. err {:.2e}); ZMP-CoM {:.3e} m; max |v| {:.2e}",
        obs.normal_force,
        mg,
        err,
        d,
        obs.v.amax()
    );
    assert!(err < 1e-3, "normal force error {err}");
    assert!(d < 1e-3, "CoP {zmp} vs CoM {com}");
    // Both feet carry load, the hands none.
    assert!(obs.contacts[0].force.z > 0.3 * mg && obs.contacts[1].force.z > 0.3 * mg);
    assert_eq!(obs.contacts[2].points + obs.contacts[3].points, 0);
    // Per-foot CoP inside the foot's BoS.
    for k in 0..2 {
        let c = obs.contacts[k].cop.unwrap();
        let o = obs.contacts[k].frame_origin;
        let [x0, x1, y0, y1] = balance_core::robots::HOAP2_FOOT_BOS;
        assert!(c.x - o.x > x0 && c.x - o.x < x1 && c.y - o.y > y0 && c.y - o.y < y1);
    }
}

#[test]
fn standing_at_rest_default_solver_settings() {
    let (sim, obs) = stand(1);
    check(&sim, &obs);
}

#[test]
fn standing_at_rest_four_iterations() {
    let (sim, obs) = stand(4);
    check(&sim, &obs);
}
