//! Allocation freedom of the closed loop's per-tick code on our side:
//! `MultibodySim::observe_into` (after the first call sized the buffers)
//! and the step of the simple balance controller of Fig. 5.25. Rapier's own physics step allocates
//! (its solver rebuilds per-step vectors); that count is printed, not
//! asserted (it is not ours to change).

use balance_core::Vec2;
use balance_sim::Push;
use balance_sim::multibody::{Command, MultibodySim, Observation};
use balance_sim::push_recovery::{ControllerKind, torso_push};
use balance_testkit::allocations_in;

#[test]
fn observe_into_and_simple_balance_step_do_not_allocate() {
    let mut sim = MultibodySim::hoap2(|_| {}).unwrap();
    // The scenarios' torso push (0.5 N s toward +x: 5 N for 0.1 s), from
    // 0.05 s so that it acts during the counted ticks.
    sim.schedule_push(Push {
        start: 0.05,
        ..torso_push(0.5, Vec2::x())
    })
    .unwrap();
    let mut ctrl = ControllerKind::SimpleBalance.build(&sim).unwrap();
    let mut obs = Observation::empty();
    let mut cmd = Command::zeros(sim.num_joints());
    // Warm-up tick: sizes the observation's buffers.
    sim.observe_into(&mut obs).unwrap();
    ctrl.step(&obs, &mut cmd);
    sim.step_torque(cmd.tau.as_slice()).unwrap();
    let (mut a_obs, mut a_ctrl, mut a_step) = (0, 0, 0);
    for _ in 0..200 {
        a_obs += allocations_in(|| sim.observe_into(&mut obs).unwrap()).0;
        a_ctrl += allocations_in(|| ctrl.step(&obs, &mut cmd)).0;
        a_step += allocations_in(|| sim.step_torque(cmd.tau.as_slice()).unwrap()).0;
    }
    println!(
        "allocations in 200 ticks: observe_into {a_obs}, controller {a_ctrl}, physics step (rapier) {a_step}"
    );
    assert_eq!(a_obs, 0);
    assert_eq!(a_ctrl, 0);
    // The push was active during the ticks (the disturbance path is counted too).
    assert!(sim.time() > 0.15);
}
