//! LIP phase-plane trajectories (5.15) under a law `u = law(x_g, xdot_g)`,
//! the data of the phase portraits of Figs. 5.9 and 5.13, integrated by
//! [`balance_core::stability::phase`].

use balance_core::stability::phase::{LawSampling, LipPhaseBatch, PhaseSettings};

use crate::SimError;

/// A trajectory in the phase plane and whether it converged.
#[derive(Debug, Clone, PartialEq)]
pub struct PhaseTrajectory {
    /// `(x_g, xdot_g)` points, in m and m/s.
    pub points: Vec<(f64, f64)>,
    /// Whether it converged to the desired equilibrium.
    pub converged: bool,
}

/// A state with `|x_g|` beyond this (m) has fallen: it is no longer
/// integrated ([`PhaseSettings::x_limit`]).
const X_LIMIT: f64 = 1.0;

/// Every how many steps a point is recorded.
const RECORD_EVERY: usize = 10;

/// Integrates the sagittal LIP `x'' = omega^2 (x - u)` (5.15) from each of
/// the initial states `seeds` (`(x_g, xdot_g)`, m and m/s) for `t_end`
/// seconds with RK4 steps `dt`, the input `u = law(x, v)` (a CoP or CMP, m)
/// held over each step (the sampled-data loop of
/// [`LawSampling::Held`]); the last step ends at exactly `t_end`. Records
/// the initial state, every tenth step and the final state. A state stops
/// (with its last point recorded) when it leaves `|x| <= 1 m`. A trajectory
/// counts as converged when its final xCoM (the unstable mode) is within
/// 5 mm of the origin and `|x_g| < 5 cm`.
///
/// # Errors
/// Invalid `omega`, `dt`, `t_end` or seeds; an error of the law.
pub fn lip_phase_trajectories(
    omega: f64,
    seeds: &[(f64, f64)],
    t_end: f64,
    dt: f64,
    law: &mut dyn FnMut(f64, f64) -> Result<f64, balance_core::Error>,
) -> Result<Vec<PhaseTrajectory>, SimError> {
    let settings = PhaseSettings {
        omega,
        dt,
        t_end,
        sampling: LawSampling::Held,
        x_limit: X_LIMIT,
    };
    let (x0, v0): (Vec<f64>, Vec<f64>) = seeds.iter().copied().unzip();
    let mut batch = LipPhaseBatch::new(settings, &x0, &v0)?;
    let mut points: Vec<Vec<(f64, f64)>> = seeds.iter().map(|&s| vec![s]).collect();
    // A fallen state (beyond the limit) is frozen: the law is not asked.
    let mut batch_law = |x: &[f64], v: &[f64], u: &mut [f64]| {
        for ((u, &x), &v) in u.iter_mut().zip(x).zip(v) {
            *u = if x.abs() > X_LIMIT { 0.0 } else { law(x, v)? };
        }
        Ok::<(), balance_core::Error>(())
    };
    let mut running = vec![true; seeds.len()];
    while batch.step(&mut batch_law)? {
        let record = batch.steps_done().is_multiple_of(RECORD_EVERY) || batch.is_done();
        for (i, (pts, run)) in points.iter_mut().zip(&mut running).enumerate() {
            if !*run {
                continue;
            }
            *run = batch.t_exit()[i].is_infinite();
            if record || !*run {
                pts.push((batch.x()[i], batch.v()[i]));
            }
        }
    }
    Ok(points
        .into_iter()
        .zip(batch.x().iter().zip(batch.v()))
        .map(|(points, (&x, &v))| PhaseTrajectory {
            points,
            converged: (x + v / omega).abs() < 0.005 && x.abs() < 0.05,
        })
        .collect())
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn records_every_tenth_step_the_final_state_and_the_fall() {
        // u = 0 (CoP at the ankle): from rest at x = 0 the state stays; from
        // x = 0.05 it falls, x(t) = 0.05 cosh(omega t) passes 1 m at
        // t = acosh(20) / omega = 0.62 s for omega = 5.93.
        let w = balance_core::robots::DataSet::hoap2().omega();
        let t = lip_phase_trajectories(w, &[(0.0, 0.0), (0.05, 0.0)], 1.0, 1e-3, &mut |_, _| {
            Ok(0.0)
        })
        .unwrap();
        assert_eq!(t[0].points.len(), 1 + 100);
        assert_eq!(t[0].points.last(), Some(&(0.0, 0.0)));
        assert!(t[0].converged && !t[1].converged);
        let fall = (20.0f64).acosh() / w;
        let n = t[1].points.len();
        assert_eq!(n, 1 + (fall / 1e-2) as usize + 1, "{n}");
        let (x, _) = t[1].points[n - 1];
        assert!(x > 1.0 && x < 1.01, "{x}");
    }

    #[test]
    fn a_law_error_is_returned() {
        let r = lip_phase_trajectories(5.0, &[(0.0, 0.0)], 1.0, 1e-3, &mut |_, _| {
            Err(balance_core::Error::NonFinite { name: "u" })
        });
        assert!(matches!(r, Err(SimError::Core(_))));
    }
}
