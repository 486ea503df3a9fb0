//! LIP phase-plane trajectories (5.15) under a law `u = law(x_g, xdot_g)`,
//! the data of the phase portraits of Figs. 5.9 and 5.13.

/// A trajectory in the phase plane and whether it converged.
#[derive(Debug, Clone, PartialEq)]
pub struct PhaseTrajectory {
    /// `(x_g, xdot_g)` points, in m and m/s.
    pub points: Vec<(f64, f64)>,
    /// Whether it converged to the desired equilibrium.
    pub converged: bool,
}

/// Integrates the sagittal LIP `x'' = omega^2 (x - u)` (5.15) from `(x0, v0)`
/// for `t_end` seconds with RK4 steps `dt`, the input `u = law(x, v)` (a
/// CoP or CMP, m) held over each step, and records every tenth point.
/// Stops early when the state leaves `|x| <= 1 m`. It counts as converged
/// when the final xCoM (the unstable mode) is within 5 mm of the origin.
pub fn lip_phase_trajectory(
    omega: f64,
    (x0, v0): (f64, f64),
    t_end: f64,
    dt: f64,
    law: &mut dyn FnMut(f64, f64) -> f64,
) -> PhaseTrajectory {
    let w2 = omega * omega;
    let (mut x, mut v) = (x0, v0);
    let mut points = vec![(x, v)];
    let n = (t_end / dt).ceil() as usize;
    for i in 0..n {
        let u = law(x, v);
        let f = |x: f64, v: f64| (v, w2 * (x - u));
        let (a1, b1) = f(x, v);
        let (a2, b2) = f(x + 0.5 * dt * a1, v + 0.5 * dt * b1);
        let (a3, b3) = f(x + 0.5 * dt * a2, v + 0.5 * dt * b2);
        let (a4, b4) = f(x + dt * a3, v + dt * b3);
        x += dt / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
        v += dt / 6.0 * (b1 + 2.0 * b2 + 2.0 * b3 + b4);
        if i % 10 == 9 {
            points.push((x, v));
        }
        if x.abs() > 1.0 || !x.is_finite() {
            points.push((x, v));
            break;
        }
    }
    let converged = (x + v / omega).abs() < 0.005 && x.abs() < 0.05;
    PhaseTrajectory { points, converged }
}

/// A labelled state of Fig. 5.13 with its simulated trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct LabelledState {
    /// Label (`"A"`, `"B"`, `"C"`).
    pub label: String,
    /// Initial `(x_g, xdot_g)`.
    pub state: (f64, f64),
    /// Trajectory under the LRWP controller.
    pub trajectory: PhaseTrajectory,
}
