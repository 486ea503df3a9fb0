//! Phase-plane trajectories of the LIP (5.15) under a feedback law, for
//! many initial states at once (phase portraits such as Figs. 5.5, 5.9 and
//! 5.13, regions of attraction).
//!
//! The gCoM state `(x_g, xdot_g)` (m, m/s) follows
//! `xddot_g = omega^2 (x_g - u)` with the input `u` (a CoP, ZMP or CMP, m)
//! given by a law `u = law(x_g, xdot_g)`. The integration is classical RK4
//! with step `dt`; the last step is shortened so that the final state is at
//! exactly `t_end`. The law is evaluated in one of two ways
//! ([`LawSampling`]):
//!
//! - [`LawSampling::Held`]: once per step and held over it (zero-order
//!   hold): the sampled-data loop of a digital controller with period `dt`;
//! - [`LawSampling::Continuous`]: at every RK4 stage: the continuous loop,
//!   e.g. (5.28) for the best CoM-ZMP regulator and (5.29) while its
//!   limiter is active, integrated to RK4 accuracy.
//!
//! A state whose `|x_g|` exceeds [`PhaseSettings::x_limit`] (it has fallen,
//! for any practical window) is no longer integrated: it keeps its state at
//! the end of that step and records the time ([`LipPhaseBatch::t_exit`]).
//!
//! The batch owns its buffers (allocated once in [`LipPhaseBatch::new`]),
//! hence the `alloc` feature; a step allocates nothing.

use alloc::vec;
use alloc::vec::Vec;

use crate::{Error, Result};

/// Where the law is evaluated (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LawSampling {
    /// Once per step, held over it (zero-order hold).
    #[default]
    Held,
    /// At every RK4 stage (the continuous loop).
    Continuous,
}

/// Settings of a [`LipPhaseBatch`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhaseSettings {
    /// `omega = sqrt(g/z_g)` of (5.15), 1/s.
    pub omega: f64,
    /// RK4 step (and hold period for [`LawSampling::Held`]), s.
    pub dt: f64,
    /// Final time, s (`>= 0`).
    pub t_end: f64,
    /// Where the law is evaluated.
    pub sampling: LawSampling,
    /// A state with `|x_g| > x_limit` (m) stops being integrated.
    pub x_limit: f64,
}

impl Default for PhaseSettings {
    /// Data set (5.17) (`omega = sqrt(9.81/0.279)`), `dt = 1 ms`,
    /// `t_end = 10 s`, the held law, `x_limit = 1 m`.
    fn default() -> Self {
        Self {
            omega: crate::math::float::sqrt(crate::GRAVITY / 0.279),
            dt: 1e-3,
            t_end: 10.0,
            sampling: LawSampling::Held,
            x_limit: 1.0,
        }
    }
}

/// A batch of LIP phase-plane trajectories integrated in lockstep: every
/// step calls the law once (held) or four times (continuous) with all
/// states, so that a law written for arrays (e.g. in Python) is called once
/// per evaluation for the whole batch.
#[derive(Debug, Clone, PartialEq)]
pub struct LipPhaseBatch {
    s: PhaseSettings,
    n_steps: usize,
    step: usize,
    x: Vec<f64>,
    v: Vec<f64>,
    t_exit: Vec<f64>,
    // RK4 stage states, the law's output and the accumulated increments.
    sx: Vec<f64>,
    sv: Vec<f64>,
    u: Vec<f64>,
    ax: Vec<f64>,
    av: Vec<f64>,
}

impl LipPhaseBatch {
    /// A batch starting at `(x0[i], v0[i])` at `t = 0`.
    ///
    /// Errors: `omega`, `dt` or `x_limit` not finite and positive, `t_end`
    /// negative or not finite, non-finite initial states,
    /// `x0.len() != v0.len()`.
    pub fn new(settings: PhaseSettings, x0: &[f64], v0: &[f64]) -> Result<Self> {
        crate::error::positive("omega", settings.omega)?;
        crate::error::positive("dt", settings.dt)?;
        crate::error::positive("x_limit", settings.x_limit)?;
        crate::error::nonnegative("t_end", settings.t_end)?;
        crate::error::length("v0", v0.len(), x0.len())?;
        for (&x, &v) in x0.iter().zip(v0) {
            crate::error::finite("x0", x)?;
            crate::error::finite("v0", v)?;
        }
        // Steps of dt, the last one shortened to end at t_end; a ratio
        // within 1e-9 of an integer is that integer (t_end = 10, dt = 1e-3
        // is 10000 steps, not 10001 with a round-off sliver).
        let ratio = settings.t_end / settings.dt - 1e-9;
        if ratio.is_nan() || ratio >= 1e12 {
            return Err(Error::InvalidSetting {
                name: "t_end / dt",
                reason: "too many steps (at most 1e12)",
            });
        }
        let n = if ratio <= 0.0 {
            0
        } else {
            // ceil for 0 < ratio < 1e12 (no float `ceil` in `core`).
            let k = ratio as u64;
            if (k as f64) < ratio { k + 1 } else { k }
        };
        let len = x0.len();
        Ok(Self {
            s: settings,
            n_steps: usize::try_from(n).unwrap_or(usize::MAX),
            step: 0,
            x: x0.to_vec(),
            v: v0.to_vec(),
            t_exit: vec![f64::INFINITY; len],
            sx: vec![0.0; len],
            sv: vec![0.0; len],
            u: vec![0.0; len],
            ax: vec![0.0; len],
            av: vec![0.0; len],
        })
    }

    /// The number of steps to `t_end`: `ceil(t_end / dt)`.
    #[must_use]
    pub fn n_steps(&self) -> usize {
        self.n_steps
    }

    /// Steps done so far.
    #[must_use]
    pub fn steps_done(&self) -> usize {
        self.step
    }

    /// Whether the final time is reached.
    #[must_use]
    pub fn is_done(&self) -> bool {
        self.step >= self.n_steps
    }

    /// The current time, s (exactly `t_end` when done).
    #[must_use]
    pub fn t(&self) -> f64 {
        if self.is_done() {
            self.s.t_end
        } else {
            self.step as f64 * self.s.dt
        }
    }

    /// The current gCoM positions `x_g` (m).
    #[must_use]
    pub fn x(&self) -> &[f64] {
        &self.x
    }

    /// The current gCoM velocities `xdot_g` (m/s).
    #[must_use]
    pub fn v(&self) -> &[f64] {
        &self.v
    }

    /// For each state, the time (s) at the end of the step in which
    /// `|x_g|` first exceeded `x_limit`; `inf` if it never did.
    #[must_use]
    pub fn t_exit(&self) -> &[f64] {
        &self.t_exit
    }

    /// The settings.
    #[must_use]
    pub fn settings(&self) -> &PhaseSettings {
        &self.s
    }

    /// Advances every state that is still inside `x_limit` by one step.
    /// `law(x, v, u)` writes the input `u[i]` (m) for the states
    /// `(x[i], v[i])`; it is called once (held) or four times (continuous).
    /// Returns `Ok(false)` (and does nothing) once done.
    ///
    /// Errors: the law's error; a non-finite input `u` is reported as
    /// [`Error::NonFinite`] through `From`.
    pub fn step<E: From<Error>>(
        &mut self,
        law: &mut impl FnMut(&[f64], &[f64], &mut [f64]) -> core::result::Result<(), E>,
    ) -> core::result::Result<bool, E> {
        if self.is_done() {
            return Ok(false);
        }
        let last = self.step + 1 == self.n_steps;
        let h = if last {
            self.s.t_end - self.step as f64 * self.s.dt
        } else {
            self.s.dt
        };
        let w2 = self.s.omega * self.s.omega;
        let continuous = self.s.sampling == LawSampling::Continuous;
        // Stage 1 at the current state.
        eval_law(law, &self.x, &self.v, &mut self.u)?;
        for (((ax, av), (x, v)), u) in self
            .ax
            .iter_mut()
            .zip(self.av.iter_mut())
            .zip(self.x.iter().zip(&self.v))
            .zip(&self.u)
        {
            *ax = *v;
            *av = w2 * (x - u);
        }
        // Stages 2-4: k_j at x + c_j h k_{j-1}, weights 2, 2, 1.
        // `sx`, `sv` hold the previous stage's derivative (k_{j-1}).
        self.sx.copy_from_slice(&self.ax);
        self.sv.copy_from_slice(&self.av);
        for (c, weight) in [(0.5, 2.0), (0.5, 2.0), (1.0, 1.0)] {
            for ((sx, sv), (x, v)) in self
                .sx
                .iter_mut()
                .zip(self.sv.iter_mut())
                .zip(self.x.iter().zip(&self.v))
            {
                // Stage state from the previous derivative.
                let (kx, kv) = (*sx, *sv);
                *sx = x + c * h * kx;
                *sv = v + c * h * kv;
            }
            if continuous {
                eval_law(law, &self.sx, &self.sv, &mut self.u)?;
            }
            for (((ax, av), (sx, sv)), u) in self
                .ax
                .iter_mut()
                .zip(self.av.iter_mut())
                .zip(self.sx.iter_mut().zip(self.sv.iter_mut()))
                .zip(&self.u)
            {
                // The derivative at the stage state, kept for the next stage.
                let (kx, kv) = (*sv, w2 * (*sx - u));
                *ax += weight * kx;
                *av += weight * kv;
                *sx = kx;
                *sv = kv;
            }
        }
        let t_next = if last {
            self.s.t_end
        } else {
            (self.step + 1) as f64 * self.s.dt
        };
        for (((x, v), (ax, av)), t_exit) in self
            .x
            .iter_mut()
            .zip(self.v.iter_mut())
            .zip(self.ax.iter().zip(&self.av))
            .zip(self.t_exit.iter_mut())
        {
            if t_exit.is_finite() {
                continue;
            }
            *x += h / 6.0 * ax;
            *v += h / 6.0 * av;
            if x.is_nan() || x.abs() > self.s.x_limit {
                *t_exit = t_next;
            }
        }
        self.step += 1;
        Ok(true)
    }
}

/// `law(x, v, u)`, then [`Error::NonFinite`] unless every `u[i]` is finite.
fn eval_law<E: From<Error>>(
    law: &mut impl FnMut(&[f64], &[f64], &mut [f64]) -> core::result::Result<(), E>,
    x: &[f64],
    v: &[f64],
    u: &mut [f64],
) -> core::result::Result<(), E> {
    law(x, v, u)?;
    if u.iter().all(|u| u.is_finite()) {
        Ok(())
    } else {
        Err(Error::NonFinite {
            name: "law output u",
        }
        .into())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::float::{cosh, exp, sinh};

    fn settings(sampling: LawSampling, dt: f64, t_end: f64) -> PhaseSettings {
        PhaseSettings {
            omega: 5.0,
            dt,
            t_end,
            sampling,
            x_limit: 1.0,
        }
    }

    fn run(b: &mut LipPhaseBatch, law: impl Fn(f64, f64) -> f64) {
        let mut f = |x: &[f64], v: &[f64], u: &mut [f64]| -> Result<()> {
            for ((u, x), v) in u.iter_mut().zip(x).zip(v) {
                *u = law(*x, *v);
            }
            Ok(())
        };
        while b.step(&mut f).unwrap() {}
    }

    #[test]
    fn constant_cop_matches_the_closed_form_5_16() {
        // u = x_p held: the LIP solution (5.16), to RK4 accuracy.
        let (w, x_p, t) = (5.0, 0.02, 0.5);
        for sampling in [LawSampling::Held, LawSampling::Continuous] {
            let mut b =
                LipPhaseBatch::new(settings(sampling, 1e-3, t), &[0.01, -0.03], &[0.0, 0.1])
                    .unwrap();
            run(&mut b, |_, _| x_p);
            for i in 0..2 {
                let (x0, v0) = ([0.01, -0.03][i], [0.0, 0.1][i]);
                let x = cosh(w * t) * (x0 - x_p) + sinh(w * t) * v0 / w + x_p;
                let v = w * sinh(w * t) * (x0 - x_p) + cosh(w * t) * v0;
                assert!(
                    (b.x()[i] - x).abs() < 1e-9 * x.abs().max(1.0),
                    "{sampling:?}"
                );
                assert!(
                    (b.v()[i] - v).abs() < 1e-8 * v.abs().max(1.0),
                    "{sampling:?}"
                );
            }
        }
    }

    #[test]
    fn final_time_is_exact_for_every_ratio() {
        for (t_end, n) in [
            (0.0, 0),
            (0.0005, 1),
            (0.001, 1),
            (0.0105, 11),
            (0.01, 10),
            (10.0, 10_000),
        ] {
            let mut b =
                LipPhaseBatch::new(settings(LawSampling::Held, 1e-3, t_end), &[0.0], &[0.0])
                    .unwrap();
            assert_eq!(b.n_steps(), n, "{t_end}");
            run(&mut b, |_, _| 0.0);
            assert_eq!(b.t(), t_end);
            assert_eq!(b.steps_done(), n);
        }
    }

    #[test]
    fn held_law_is_first_order_continuous_is_rk4() {
        // The best CoM-ZMP regulator u = (1 - q) x_ex (poles (-1, q)) in the
        // unsaturated region: x_ex(t) = x_ex0 e^{q omega t} (5.28).
        let (w, q, t) = (5.0, -0.2, 2.0);
        let law = |x: f64, v: f64| (1.0 - q) * (x + v / w);
        let err = |sampling, dt| {
            let mut b = LipPhaseBatch::new(settings(sampling, dt, t), &[0.01], &[0.0]).unwrap();
            run(&mut b, law);
            (b.x()[0] + b.v()[0] / w - 0.01 * exp(q * w * t)).abs()
        };
        let (c1, c2) = (
            err(LawSampling::Continuous, 2e-3),
            err(LawSampling::Continuous, 1e-3),
        );
        assert!(c1 < 1e-10 && c2 < c1 / 10.0, "{c1} {c2}");
        let (h1, h2) = (err(LawSampling::Held, 2e-3), err(LawSampling::Held, 1e-3));
        assert!(h1 > 1e-6 && (h1 / h2 - 2.0).abs() < 0.2, "{h1} {h2}");
    }

    #[test]
    fn states_beyond_the_limit_stop_and_report_the_time() {
        let mut b = LipPhaseBatch::new(
            settings(LawSampling::Held, 1e-3, 3.0),
            &[0.05, 0.0],
            &[0.0, 0.0],
        )
        .unwrap();
        run(&mut b, |_, _| 0.0);
        // x(t) = 0.05 cosh(5 t) reaches 1 m at t = acosh(20)/5 = 0.7378 s.
        assert!((b.t_exit()[0] - 0.7378).abs() < 1.5e-3, "{}", b.t_exit()[0]);
        assert!(b.x()[0] > 1.0 && b.x()[0] < 1.01);
        assert_eq!(b.t_exit()[1], f64::INFINITY);
        assert_eq!((b.x()[1], b.v()[1]), (0.0, 0.0));
    }

    #[test]
    fn bad_input_is_an_error() {
        let s = settings(LawSampling::Held, 1e-3, 1.0);
        assert!(LipPhaseBatch::new(PhaseSettings { dt: 0.0, ..s }, &[0.0], &[0.0]).is_err());
        assert!(LipPhaseBatch::new(PhaseSettings { t_end: -1.0, ..s }, &[0.0], &[0.0]).is_err());
        assert!(LipPhaseBatch::new(s, &[0.0], &[0.0, 1.0]).is_err());
        assert!(LipPhaseBatch::new(s, &[f64::NAN], &[0.0]).is_err());
        let mut b = LipPhaseBatch::new(s, &[0.0], &[0.0]).unwrap();
        let r = b.step(&mut |_: &[f64], _: &[f64], u: &mut [f64]| -> Result<()> {
            u.fill(f64::NAN);
            Ok(())
        });
        assert_eq!(
            r,
            Err(Error::NonFinite {
                name: "law output u"
            })
        );
    }
}
