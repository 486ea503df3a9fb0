//! Dynamics: a one-joint pendulum swings with the
//! analytic small-angle period within 1 %; in free flight without gravity the
//! bundled robot's linear and angular momentum are conserved while its joints
//! move under internal torques; torque limits are enforced and reported;
//! identical scenarios give identical logs.

use balance_core::model::Model;
use balance_sim::multibody::{
    MomentImpulse, MultibodySettings, MultibodySim, NoiseSettings, Observation, RunLog, run,
};
use balance_sim::push_recovery::ControllerKind;
use balance_sim::{Push, PushPoint};
use nalgebra::{DVector, Vector3};

// Regression pins: how well rapier's first-order step in reduced
// coordinates conserves momentum on the bundled robot (measured 2026-12-19
// at f138cbd; the exact dynamics conserve it, rapier to O(dt)).

/// Regression pin: passive free flight (0.5 s at 1 ms, no gravity) keeps
/// the linear and angular momentum within this fraction of their initial
/// norms. Measured: 1.5e-5 of |p|, 1.1e-5 of |L|.
const REGRESSION_PIN_PASSIVE_DRIFT: f64 = 1e-4;
/// Regression pin: the same flight with internal sinusoidal joint torques
/// (amplitude 0.005 N m) at 1 ms. Measured: 1.2e-4 of |p|, 3.8e-5 of |L|
/// (at 0.5 ms: 6.0e-5, 1.9e-5).
const REGRESSION_PIN_DRIVEN_DRIFT: f64 = 1e-3;
/// Regression pin (rad/s): in each of these flights some joint moves faster
/// than this (the drift is measured on a moving robot). Measured: 1.17 rad/s
/// passive, 7.1 rad/s driven.
const REGRESSION_PIN_JOINT_RATE: f64 = 1.0;
/// Regression pin (N s): after a 0.15 N s push at the CoM and a 0.2 N s
/// one-step kick at the torso the linear momentum is their sum within this.
/// Measured: 8e-5 N s (0.04% of the kick).
const REGRESSION_PIN_KICK_MOMENTUM_ERROR: f64 = 5e-4;

const L: f64 = 0.5;
const M: f64 = 2.0;
const IC: f64 = 0.01; // rotational inertia about the CoM (kg m^2), y axis

fn pendulum_urdf() -> String {
    format!(
        r#"<robot name="pendulum">
  <link name="base"/>
  <link name="bob">
    <inertial><origin xyz="0 0 -{L}"/><mass value="{M}"/>
      <inertia ixx="{IC}" ixy="0" ixz="0" iyy="{IC}" iyz="0" izz="{IC}"/></inertial>
  </link>
  <joint name="hinge" type="continuous">
    <parent link="base"/><child link="bob"/><axis xyz="0 1 0"/>
  </joint>
</robot>"#
    )
}

#[test]
fn pendulum_small_angle_period_within_one_percent() {
    let urdf = pendulum_urdf();
    let model = Model::from_urdf_str(&urdf, false).unwrap();
    let settings = MultibodySettings {
        ground: false,
        armature: 0.0,
        ..MultibodySettings::default()
    };
    let mut sim = MultibodySim::new(model, &urdf, settings).unwrap();
    let a0: f64 = 0.02;
    sim.set_state(&[a0.cos(), a0.sin()], &[0.0]).unwrap();
    let g = balance_core::GRAVITY;
    let period = 2.0 * std::f64::consts::PI * ((IC + M * L * L) / (M * g * L)).sqrt();
    // Upward zero crossings of the angle, interpolated.
    let mut crossings = Vec::new();
    let mut prev = a0;
    let mut t_prev = 0.0;
    while crossings.len() < 4 {
        sim.step_torque(&[0.0]).unwrap();
        let (q, _) = sim.state().unwrap();
        let a = q[1].atan2(q[0]);
        if prev < 0.0 && a >= 0.0 {
            crossings.push(t_prev + (sim.time() - t_prev) * (-prev) / (a - prev));
        }
        prev = a;
        t_prev = sim.time();
        assert!(sim.time() < 10.0 * period, "no oscillation");
    }
    let measured = (crossings[3] - crossings[0]) / 3.0;
    let rel = (measured - period).abs() / period;
    println!("pendulum period {measured:.5} s vs analytic {period:.5} s ({rel:.2e})");
    assert!(rel < 0.01, "period {measured} vs {period}");
}

/// Free flight of the bundled robot without gravity for 0.5 s, its joints
/// driven by internal sinusoidal torques; returns the largest drifts of the
/// linear and angular momentum (about the world origin) relative to their
/// initial norms, computed from the simulated state through balance-core's
/// centroidal momentum matrix.
fn free_flight_drift(dt: f64, amplitude: f64) -> (f64, f64) {
    let mut sim = MultibodySim::hoap2(|s| {
        s.gravity = Vector3::zeros();
        s.ground = false;
        s.position_limits = false;
        s.dt = dt;
    })
    .unwrap();
    let model = sim.model().clone();
    let mut q = balance_core::robots::hoap2_nominal_q(&model).unwrap();
    q[2] += 0.5;
    let mut v = DVector::zeros(model.nv);
    v.as_mut_slice()[..6].copy_from_slice(&[0.3, 0.0, -0.1, 0.5, -0.4, 0.7]);
    sim.set_state(q.as_slice(), v.as_slice()).unwrap();
    let n = sim.num_joints();
    let mut data = model.create_data();
    let mut momentum = |sim: &MultibodySim| {
        let (q, v) = sim.state().unwrap();
        let h = balance_core::model::centroidal_momentum_matrix(&model, &mut data, q.as_slice())
            .unwrap()
            * &v;
        let p = Vector3::new(h[0], h[1], h[2]);
        (p, Vector3::new(h[3], h[4], h[5]) + data.com.cross(&p))
    };
    // One free step: rapier writes its bodies' velocities during a step.
    sim.step_torque(&vec![0.0; n]).unwrap();
    let (p0, l0) = momentum(&sim);
    // Rapier's own bodies agree with the state read back (same momentum).
    let (p0r, l0r) = sim.momentum();
    assert!((p0 - p0r).norm() < 1e-6 && (l0 - l0r).norm() < 1e-5);
    let (mut dp, mut dl) = (0.0f64, 0.0f64);
    let mut tau = vec![0.0; n];
    let steps = (0.5 / dt).round() as usize;
    let mut max_rate = 0.0f64;
    for k in 0..steps {
        let t = k as f64 * dt;
        for (i, x) in tau.iter_mut().enumerate() {
            *x = amplitude * (10.0 * t + i as f64).sin();
        }
        sim.step_torque(&tau).unwrap();
        let (p, l) = momentum(&sim);
        dp = dp.max((p - p0).norm());
        dl = dl.max((l - l0).norm());
        max_rate = max_rate.max(sim.state().unwrap().1.rows(6, n).amax());
    }
    println!(
        "free flight dt {dt}: |p0| {:.4}, drift {:.2e}; |L0| {:.4}, drift {:.2e}; peak joint rate {max_rate:.2} rad/s",
        p0.norm(),
        dp / p0.norm(),
        l0.norm(),
        dl / l0.norm()
    );
    assert!(
        max_rate > REGRESSION_PIN_JOINT_RATE,
        "the joints must really move: {max_rate}"
    );
    (dp / p0.norm(), dl / l0.norm())
}

#[test]
fn free_flight_conserves_momentum() {
    // Passive tumbling.
    let (p, l) = free_flight_drift(1e-3, 0.0);
    assert!(
        p < REGRESSION_PIN_PASSIVE_DRIFT && l < REGRESSION_PIN_PASSIVE_DRIFT,
        "passive drift {p} {l}"
    );
    // With internal torques, rapier's first-order integrator in reduced
    // coordinates conserves momentum only to O(dt): the drift is small and
    // halves with the step (first order: ratio 0.5, asserted below 0.7).
    let (p1, l1) = free_flight_drift(1e-3, 0.005);
    let (p2, l2) = free_flight_drift(5e-4, 0.005);
    assert!(
        p1 < REGRESSION_PIN_DRIVEN_DRIFT && l1 < REGRESSION_PIN_DRIVEN_DRIFT,
        "drift {p1} {l1}"
    );
    assert!(
        p2 < 0.7 * p1 && l2 < 0.7 * l1,
        "drift does not shrink with dt"
    );
}

#[test]
fn torque_limits_are_enforced_and_reported() {
    let mut sim = MultibodySim::hoap2(|_| {}).unwrap();
    let n = sim.num_joints();
    sim.set_torque_limit(0, 0.5).unwrap();
    let mut tau = vec![0.0; n];
    tau[0] = 3.0;
    tau[1] = 0.1;
    sim.step_torque(&tau).unwrap();
    let o = sim.observe().unwrap();
    assert_eq!(o.tau[0], 0.5);
    assert!(o.saturated[0]);
    assert_eq!(o.tau[1], 0.1);
    assert!(!o.saturated[1]);
}

fn scenario() -> RunLog {
    let mut sim = MultibodySim::hoap2(|s| {
        s.grf_lag = 0.01;
        s.noise = Some(NoiseSettings {
            seed: 42,
            joint_position: 1e-4,
            joint_velocity: 1e-3,
            base_angular_velocity: 1e-3,
            contact_force: 0.1,
        });
    })
    .unwrap();
    sim.schedule_push(Push::force(
        0.05,
        0.05,
        Vector3::new(5.0, 2.0, 0.0),
        PushPoint::link("torso"),
    ))
    .unwrap();
    sim.schedule_moment_impulse(MomentImpulse {
        time: 0.12,
        link: "pelvis".into(),
        impulse: Vector3::new(0.0, 0.0, 0.01),
    })
    .unwrap();
    // The position servo holding the nominal posture.
    let mut c = ControllerKind::JointHold.build(&sim).unwrap();
    let mut log = RunLog::default();
    let s = run(&mut sim, c.as_mut(), 0.004, 0.2, Some(&mut log)).unwrap();
    assert!(!s.fell);
    log
}

#[test]
fn identical_scenarios_give_identical_logs() {
    let a = scenario();
    let b = scenario();
    assert_eq!(a.rows.len(), 50);
    assert_eq!(a.to_csv().unwrap(), b.to_csv().unwrap());
}

/// Sample standard deviation and the fraction within one sigma.
fn spread(x: &[f64], sigma: f64) -> (f64, f64, f64) {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let sd = (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    let within = x.iter().filter(|v| v.abs() < sigma).count() as f64 / n;
    (mean, sd, within)
}

#[test]
fn sensor_noise_is_gaussian_with_the_given_standard_deviations() {
    let sig = NoiseSettings {
        seed: 3,
        joint_position: 0.01,
        joint_velocity: 0.02,
        base_angular_velocity: 0.03,
        contact_force: 0.5,
    };
    let mut sim = MultibodySim::hoap2(|s| s.noise = Some(sig)).unwrap();
    let (q, v) = sim.state().unwrap();
    let (mut dq, mut dv, mut dw, mut df) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut obs = Observation::empty();
    // No step between observations: the state is fixed and the contact
    // wrenches are zero, so every difference is injected noise.
    for _ in 0..400 {
        sim.observe_into(&mut obs).unwrap();
        dq.extend((7..q.len()).map(|i| obs.q[i] - q[i]));
        dv.extend((6..v.len()).map(|i| obs.v[i] - v[i]));
        dw.extend((3..6).map(|i| obs.v[i] - v[i]));
        df.extend(obs.contacts.iter().flat_map(|c| c.force.iter().copied()));
    }
    for (name, x, sigma, tol) in [
        ("joint position", &dq, sig.joint_position, 0.03),
        ("joint velocity", &dv, sig.joint_velocity, 0.03),
        (
            "base angular velocity",
            &dw,
            sig.base_angular_velocity,
            0.06,
        ),
        ("contact force", &df, sig.contact_force, 0.04),
    ] {
        let (mean, sd, within) = spread(x, sigma);
        println!(
            "{name}: {} samples, mean {mean:.2e}, sd {sd:.4e} (sigma {sigma}), within 1 sigma {within:.3}",
            x.len()
        );
        assert!((sd / sigma - 1.0).abs() < tol, "{name}: sd {sd} vs {sigma}");
        assert!(
            mean.abs() < 4.0 * sigma / (x.len() as f64).sqrt(),
            "{name}: mean {mean}"
        );
        // Normal: 68.3% within one sigma (a uniform law of that sigma: 57.7%).
        assert!(
            (within - 0.6827).abs() < 0.04,
            "{name}: {within} within one sigma"
        );
    }
    // Seeded: the same seed draws the same noise.
    let mut again = MultibodySim::hoap2(|s| s.noise = Some(sig)).unwrap();
    let mut o2 = Observation::empty();
    again.observe_into(&mut o2).unwrap();
    let mut first = MultibodySim::hoap2(|s| s.noise = Some(sig)).unwrap();
    let mut o1 = Observation::empty();
    first.observe_into(&mut o1).unwrap();
    assert_eq!(o1, o2);
}

#[test]
fn pushes_deliver_their_impulse_at_their_point() {
    // Free flight, no gravity, at rest: momentum changes only by the pushes.
    let mut sim = MultibodySim::hoap2(|s| {
        s.gravity = Vector3::zeros();
        s.ground = false;
    })
    .unwrap();
    let n = sim.num_joints();
    let zero = vec![0.0; n];
    // At the CoM: a constant force over 0.05 s (50 steps), spread over the
    // bodies by mass, so no moment about the CoM.
    let j1 = Vector3::new(0.15, 0.0, 0.05);
    sim.schedule_push(Push::force(0.0, 0.05, j1 / 0.05, PushPoint::Com))
        .unwrap();
    // At the torso: an impulse at t = 0.1 s (one step of impulse / dt).
    let j2 = Vector3::new(0.0, 0.2, 0.0);
    sim.schedule_push(Push::impulse(0.1, j2, PushPoint::link("torso")))
        .unwrap();
    let about_com = |sim: &MultibodySim| {
        let (p, l) = sim.momentum();
        (p, l - sim.com().cross(&p))
    };
    for _ in 0..100 {
        sim.step_torque(&zero).unwrap();
    }
    assert!((sim.time() - 0.1).abs() < 1e-12);
    let (p, l) = about_com(&sim);
    assert!((p - j1).norm() < 1e-6, "{p} vs {j1}");
    assert!(l.norm() < 1e-5, "a push at the CoM turned the robot: {l}");
    let torso = sim.model().frame_id("torso").unwrap();
    let arm = sim.frame_placement(torso).unwrap().1 - sim.com();
    // The impulse acts over the step from 0.1 s; rapier's body velocities
    // (read by `momentum`) show a step's forces after the next step.
    sim.step_torque(&zero).unwrap();
    sim.step_torque(&zero).unwrap();
    let (p, l) = about_com(&sim);
    // The 200 N one-step kick jerks the joints: rapier's first-order
    // reduced-coordinate step then conserves momentum only to O(dt).
    println!(
        "momentum after both pushes off by {:.2e} N s",
        (p - j1 - j2).norm()
    );
    assert!(
        (p - j1 - j2).norm() < REGRESSION_PIN_KICK_MOMENTUM_ERROR,
        "{p}"
    );
    let expected = arm.cross(&j2);
    assert!(
        (l - expected).norm() < 0.05 * expected.norm(),
        "{l} vs {expected}"
    );
}
