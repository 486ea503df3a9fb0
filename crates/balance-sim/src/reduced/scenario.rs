//! Scenarios: a plant, an initial state, a push, a fall criterion and the
//! timing; [`run`] closes the loop with a [`ReducedController`] and logs every
//! control tick.

use std::fmt::Write as _;
use std::path::Path;

use balance_core::{Vec2, Vec3};

use super::controller::{ReducedController, ReducedObservation};
use super::plant::ReducedCommand;
use super::plant::{Plant, PlantSettings, PlantState};
use crate::{Push, PushPoint, PushProfile, SimError};

/// When a run counts as a fall.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FallCriterion {
    /// Tolerated excursion of the xCoM beyond the capturable region (the BoS
    /// enlarged by `x_RW^max` (5.62)), in m.
    pub xcom_margin: f64,
    /// How long the xCoM must stay beyond it, in s.
    pub hold: f64,
    /// The gCoM leaving the BoS by more than this is a fall at once, in m.
    pub com_limit: f64,
}

impl Default for FallCriterion {
    fn default() -> Self {
        Self {
            xcom_margin: 0.002,
            hold: 0.1,
            com_limit: 0.1,
        }
    }
}

/// A simulation set-up.
#[derive(Debug, Clone, PartialEq)]
pub struct ReducedScenario {
    /// Name (file stem of its outputs).
    pub name: String,
    /// Plant settings.
    pub plant: PlantSettings,
    /// Initial state.
    pub initial: PlantState,
    /// Disturbance, at the CoM ([`PushPoint::Com`]): a force over a
    /// duration (applied on the RK4 steps whose midpoint falls within it) or
    /// an impulse `J` (the CoM velocity changes by `J / M` at the first
    /// physics step at or after its start).
    pub push: Option<Push>,
    /// Simulated time, in s.
    pub duration: f64,
    /// Control period, in s.
    pub control_dt: f64,
    /// Largest physics (RK4) step, in s; the control period is split into
    /// an integer number of equal physics steps.
    pub physics_dt: f64,
    /// Desired gCoM (and xCoM) position, in m.
    pub com_des: Vec2,
    /// Fall criterion.
    pub fall: FallCriterion,
}

/// One logged control tick (state at the tick, command computed at it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LogRow {
    /// Time, in s.
    pub t: f64,
    /// CoM position, in m.
    pub com: Vec3,
    /// CoM velocity, in m/s.
    pub com_vel: Vec3,
    /// xCoM (5.12), in m.
    pub xcom: Vec2,
    /// CoP command after the BoS projection, in m.
    pub cop_cmd: Vec2,
    /// Actual CoP, in m.
    pub cop: Vec2,
    /// Applied centroidal moment, in N m.
    pub moment: Vec2,
    /// Vertical GRF, in N.
    pub f_z: f64,
    /// Whether the CoP command was projected onto the BoS.
    pub saturated: bool,
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Outcome {
    /// No fall and the xCoM settled within 5 mm of its target.
    Recovered,
    /// No fall, but the xCoM had not settled at the end.
    NotSettled,
    /// A fall was detected at this time (s).
    Fell(f64),
}

/// The log and the summary of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunResult {
    /// ReducedScenario name.
    pub scenario: String,
    /// ReducedController name.
    pub controller: String,
    /// Plant model name.
    pub model: &'static str,
    /// Every control tick.
    pub rows: Vec<LogRow>,
    /// How it ended.
    pub outcome: Outcome,
    /// Peak `|r_p|` of the actual CoP about the ankle, in m.
    pub peak_cop: f64,
    /// Final `|r_ex - r_ex^des|`, in m.
    pub final_xcom_error: f64,
    /// A controller error that stopped the run, if any.
    pub error: Option<String>,
}

impl RunResult {
    /// Whether the run ended without a fall and settled.
    #[must_use]
    pub fn recovered(&self) -> bool {
        self.outcome == Outcome::Recovered
    }

    /// Whether a fall was detected.
    #[must_use]
    pub fn fell(&self) -> bool {
        matches!(self.outcome, Outcome::Fell(_))
    }

    /// One row of numbers per tick, in [`CSV_HEADER`] order (the flag
    /// `saturated` as 0 or 1).
    fn table_rows(&self) -> Vec<[f64; 17]> {
        self.rows
            .iter()
            .map(|r| {
                [
                    r.t,
                    r.com.x,
                    r.com_vel.x,
                    r.xcom.x,
                    r.cop_cmd.x,
                    r.cop.x,
                    r.moment.x,
                    r.com.y,
                    r.com_vel.y,
                    r.xcom.y,
                    r.cop_cmd.y,
                    r.cop.y,
                    r.moment.y,
                    r.com.z,
                    r.com_vel.z,
                    r.f_z,
                    f64::from(u8::from(r.saturated)),
                ]
            })
            .collect()
    }

    /// The CSV text of the log ([`crate::table`]): one header line, then
    /// one line per tick.
    #[must_use]
    pub fn csv(&self) -> String {
        let header: Vec<&str> = CSV_HEADER.split(',').collect();
        let rows = self.table_rows();
        // Every row has the header's 17 columns: writing cannot fail.
        crate::table::to_string(&header, rows.iter().map(|r| &r[..])).unwrap_or_default()
    }

    /// Writes [`RunResult::csv`] to `path`.
    ///
    /// # Errors
    /// An I/O error.
    pub fn write_csv(&self, path: &Path) -> Result<(), SimError> {
        let header: Vec<&str> = CSV_HEADER.split(',').collect();
        let rows = self.table_rows();
        crate::table::write_file(path, &header, rows.iter().map(|r| &r[..]))
    }
}

/// Columns of [`RunResult::csv`]: time (s); sagittal gCoM, its velocity, the
/// xCoM, the commanded and actual CoP (m, m/s) and the centroidal moment
/// (N m); the same for `y`; CoM height and vertical velocity; `f_z` (N); the
/// saturation flag.
pub const CSV_HEADER: &str =
    "t,x_g,xdot_g,x_ex,x_p_cmd,x_p,m_cx,y_g,ydot_g,y_ex,y_p_cmd,y_p,m_cy,z_g,zdot_g,f_z,saturated";

/// Runs `scenario` with `controller` (reset first). Deterministic: the same
/// inputs give bit-identical logs.
///
/// # Errors
/// Invalid timing or plant settings. A controller error does not fail the
/// run: it stops it and is reported in [`RunResult::error`] (as a fall).
pub fn run(
    scenario: &ReducedScenario,
    controller: &mut dyn ReducedController,
) -> Result<RunResult, SimError> {
    let sc = scenario;
    for (name, v) in [
        ("duration", sc.duration),
        ("control_dt", sc.control_dt),
        ("physics_dt", sc.physics_dt),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(SimError::Setting(format!(
                "{name} must be positive, got {v}"
            )));
        }
    }
    if let Some(p) = &sc.push {
        p.validate()?;
        if p.at != PushPoint::Com {
            return Err(SimError::Setting(
                "a reduced model is pushed at its CoM (PushPoint::Com)".into(),
            ));
        }
    }
    let mut plant = Plant::new(sc.plant)?;
    plant.set_state(sc.initial);
    controller.reset();
    let ps = *plant.settings();
    let n_sub = (sc.control_dt / sc.physics_dt).ceil().max(1.0) as usize;
    let h = sc.control_dt / n_sub as f64;
    let n_ticks = (sc.duration / sc.control_dt).round() as usize;
    let capturable =
        balance_core::stability::region::lrwp_region_2d(&ps.bos, ps.moment_max, ps.mass, ps.g)?
            .enlarged(sc.fall.xcom_margin)
            .map_err(balance_core::Error::Polygon)?;
    let com_region = ps
        .bos
        .enlarged(sc.fall.com_limit)
        .map_err(balance_core::Error::Polygon)?;

    let mut cmd = ReducedCommand {
        cop: sc.initial.cop,
        ..ReducedCommand::default()
    };
    let mut applied = plant.set_command(&cmd);
    let mut rows = Vec::with_capacity(n_ticks + 1);
    let mut impulse_done = false;
    let mut outside_since: Option<f64> = None;
    let mut fell: Option<f64> = None;
    let mut stop_at = f64::INFINITY;
    let mut error = None;
    let mut peak_cop = 0.0_f64;

    for k in 0..=n_ticks {
        let t = k as f64 * sc.control_dt;
        let st = *plant.state();
        let obs = ReducedObservation {
            t,
            dt: sc.control_dt,
            com: st.com,
            com_vel: st.com_vel,
            cop: st.cop,
            cop_cmd_prev: applied.cop_cmd,
            omega: ps.omega(),
            z_g: ps.z_g,
            mass: ps.mass,
            g: ps.g,
            bos: ps.bos,
            moment_max: ps.moment_max,
            com_des: sc.com_des,
        };
        let xcom = obs.xcom();
        // Fall detection on the state at this tick.
        if fell.is_none() {
            if capturable.contains(&xcom) {
                outside_since = None;
            } else if outside_since.is_none() {
                outside_since = Some(t);
            }
            let since = outside_since.unwrap_or(f64::INFINITY);
            let gone = !com_region.contains(&obs.gcom()) || applied.lost_contact;
            if gone || t - since >= sc.fall.hold {
                let tf = if gone { t } else { since };
                fell = Some(tf);
                stop_at = t + 0.3;
            }
        }
        if t > stop_at
            || !com_region
                .enlarged(0.2)
                .is_ok_and(|r| r.contains(&obs.gcom()))
        {
            break;
        }
        if let Err(e) = controller.step(&obs, &mut cmd) {
            error = Some(format!("{e:?}"));
            fell.get_or_insert(t);
            break;
        }
        applied = plant.set_command(&cmd);
        peak_cop = peak_cop.max(plant.state().cop.norm());
        rows.push(LogRow {
            t,
            com: st.com,
            com_vel: st.com_vel,
            xcom,
            cop_cmd: applied.cop_cmd,
            cop: plant.state().cop,
            moment: applied.moment,
            f_z: applied.vertical_force,
            saturated: applied.cop_saturated,
        });
        if k == n_ticks {
            break;
        }
        for j in 0..n_sub {
            let ts = t + j as f64 * h;
            let mut f_ext = Vec3::zeros();
            match sc.push.as_ref().map(|p| (p.start, p.profile)) {
                Some((start, PushProfile::Impulse { impulse }))
                    if !impulse_done && ts + 1e-12 >= start =>
                {
                    plant.apply_impulse(impulse / ps.mass);
                    impulse_done = true;
                }
                Some((start, PushProfile::Force { force, duration })) => {
                    let mid = ts + 0.5 * h;
                    if mid >= start && mid < start + duration {
                        f_ext = force;
                    }
                }
                _ => {}
            }
            plant.step(h, &f_ext);
            peak_cop = peak_cop.max(plant.state().cop.norm());
        }
    }
    let last = rows.last().copied();
    let final_xcom_error = last.map_or(f64::NAN, |r| (r.xcom - sc.com_des).norm());
    let outcome = match fell {
        Some(tf) => Outcome::Fell(tf),
        None if final_xcom_error < 0.005 => Outcome::Recovered,
        None => Outcome::NotSettled,
    };
    Ok(RunResult {
        scenario: sc.name.clone(),
        controller: controller.name(),
        model: ps.model.name(),
        rows,
        outcome,
        peak_cop,
        final_xcom_error,
        error,
    })
}

/// The summary table of several runs (fixed-width text).
#[must_use]
pub fn summary_table(results: &[RunResult]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{:<28} {:<22} {:<6} {:<16} {:>13} {:>16}",
        "run", "stabilizer", "plant", "outcome", "peak|CoP| mm", "final xCoM err mm"
    );
    let _ = writeln!(s, "{}", "-".repeat(106));
    for r in results {
        let outcome = match (&r.outcome, &r.error) {
            (_, Some(e)) => format!("error: {e}"),
            (Outcome::Recovered, _) => "recovered".to_owned(),
            (Outcome::NotSettled, _) => "not settled".to_owned(),
            (Outcome::Fell(t), _) => format!("fell at {t:.2} s"),
        };
        let _ = writeln!(
            s,
            "{:<28} {:<22} {:<6} {:<16} {:>13.1} {:>16.2}",
            r.scenario,
            r.controller,
            r.model,
            outcome,
            r.peak_cop * 1e3,
            r.final_xcom_error * 1e3
        );
    }
    s
}
