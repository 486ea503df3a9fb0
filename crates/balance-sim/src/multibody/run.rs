//! Controllers of the multibody simulation, the fixed-period runner and its
//! CSV log.

use super::world::{MultibodySim, Observation};
use crate::SimError;
use nalgebra::DVector;
use std::fmt::Write as _;
use std::time::Instant;

/// How a [`Command`] actuates the joints.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CommandMode {
    /// `tau` applied exactly (clipped to the torque limits).
    Torque,
    /// Joint PD servo at the physics rate: `kp (q_ref - q) + kd (v_ref - v) +
    /// tau` (clipped to the torque limits).
    Position,
}

/// A joint command, joint order (`Model::joint_names`), held constant over a
/// control period.
#[derive(Debug, Clone, PartialEq)]
pub struct Command {
    /// Actuation mode.
    pub mode: CommandMode,
    /// Joint torques (N m), or feedforward torques in position mode.
    pub tau: DVector<f64>,
    /// Position references (rad), position mode.
    pub q_ref: DVector<f64>,
    /// Velocity references (rad/s), position mode.
    pub v_ref: DVector<f64>,
    /// Proportional gains (N m/rad), position mode.
    pub kp: DVector<f64>,
    /// Derivative gains (N m s/rad), position mode.
    pub kd: DVector<f64>,
}

impl Command {
    /// A zero torque command for `n` joints.
    pub fn zeros(n: usize) -> Self {
        Self {
            mode: CommandMode::Torque,
            tau: DVector::zeros(n),
            q_ref: DVector::zeros(n),
            v_ref: DVector::zeros(n),
            kp: DVector::zeros(n),
            kd: DVector::zeros(n),
        }
    }
}

/// A controller of the multibody simulation, called once per control period.
pub trait Controller {
    /// Writes the command for the next control period from the observation.
    fn step(&mut self, obs: &Observation, cmd: &mut Command);

    /// CoM (m) and CoM velocity (m/s), world, as the controller computed
    /// them from the observation of its last step, if it did (lets loggers
    /// skip recomputing them). Default `None`.
    fn com_state(&self) -> Option<(balance_core::Vec3, balance_core::Vec3)> {
        None
    }
}

/// One row per control tick; columns named in `header`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RunLog {
    /// Column names.
    pub header: Vec<String>,
    /// Rows (same length as `header`).
    pub rows: Vec<Vec<f64>>,
}

impl RunLog {
    /// The log as CSV text (full precision: `{:e}` round-trips f64).
    pub fn to_csv(&self) -> String {
        let mut s = self.header.join(",");
        s.push('\n');
        for r in &self.rows {
            for (i, x) in r.iter().enumerate() {
                if i > 0 {
                    s.push(',');
                }
                let _ = write!(s, "{x:e}");
            }
            s.push('\n');
        }
        s
    }

    /// Writes the CSV to `path`.
    pub fn write_csv(&self, path: &std::path::Path) -> Result<(), SimError> {
        std::fs::write(path, self.to_csv()).map_err(|e| SimError::Io(path.display().to_string(), e))
    }
}

/// Outcome of [`run`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSummary {
    /// Physics steps taken.
    pub steps: u64,
    /// Wall-clock time (s).
    pub wall_time: f64,
    /// Simulated time / wall time.
    pub real_time_factor: f64,
    /// Whether the robot fell: CoM below half its initial height.
    pub fell: bool,
    /// Lowest CoM height seen (m, world z).
    pub min_com_height: f64,
    /// CPU time of the running thread (s) over the run, from
    /// `/proc/thread-self/schedstat` (Linux); NaN where unavailable. Unlike
    /// the wall time it does not grow when other processes share the core.
    pub cpu_time: f64,
    /// Simulated time / CPU time: the real-time factor on one dedicated core
    /// (NaN where the CPU time is unavailable).
    pub cpu_real_time_factor: f64,
    /// Wall time spent in the physics steps (s).
    pub physics_time: f64,
    /// Wall time spent observing and in the controller (s).
    pub controller_time: f64,
}

/// CPU time (s) the calling thread has run, from
/// `/proc/thread-self/schedstat` (Linux); `None` where unavailable.
pub fn thread_cpu_time() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: u64 = s.split_whitespace().next()?.parse().ok()?;
    Some(ns as f64 * 1e-9)
}

fn header(sim: &MultibodySim) -> Vec<String> {
    let model = sim.model();
    let mut h = vec!["time".to_string()];
    h.extend((0..model.nq).map(|i| format!("q{i}")));
    h.extend((0..model.nv).map(|i| format!("v{i}")));
    h.extend(model.joint_names().map(|n| format!("tau_{n}")));
    for c in &sim.settings().contacts {
        for s in ["fx", "fy", "fz", "mx", "my", "mz", "cop_x", "cop_y"] {
            h.push(format!("{}_{s}", c.link));
        }
    }
    h.extend(
        ["zmp_x", "zmp_y", "normal_force", "com_x", "com_y", "com_z"]
            .iter()
            .map(|s| s.to_string()),
    );
    h
}

fn row(obs: &Observation, com: &balance_core::Vec3) -> Vec<f64> {
    let mut r = vec![obs.time];
    r.extend(obs.q.iter());
    r.extend(obs.v.iter());
    r.extend(obs.tau.iter());
    for c in &obs.contacts {
        r.extend(c.force.iter());
        r.extend(c.moment.iter());
        let p = c.cop.unwrap_or(balance_core::Vec3::repeat(f64::NAN));
        r.extend([p.x, p.y]);
    }
    let z = obs.zmp.unwrap_or(balance_core::Vec3::repeat(f64::NAN));
    r.extend([z.x, z.y, obs.normal_force, com.x, com.y, com.z]);
    r
}

/// Runs `controller` on `sim` for `duration` (s) with a control period of
/// `control_period` (s, rounded to a whole number >= 1 of physics steps),
/// logging one row per control tick into `log` if given.
pub fn run(
    sim: &mut MultibodySim,
    controller: &mut dyn Controller,
    control_period: f64,
    duration: f64,
    mut log: Option<&mut RunLog>,
) -> Result<RunSummary, SimError> {
    if !(control_period > 0.0 && duration >= 0.0 && duration.is_finite()) {
        return Err(SimError::Setting(
            "control period must be > 0 and duration >= 0".into(),
        ));
    }
    let dt = sim.settings().dt;
    let per = ((control_period / dt).round() as u64).max(1);
    let total = (duration / dt).round() as u64;
    let n = sim.num_joints();
    let mut cmd = Command::zeros(n);
    if let Some(l) = log.as_deref_mut() {
        l.header = header(sim);
        l.rows.clear();
    }
    let z0 = sim.com().z;
    let mut zmin = z0;
    let mut obs = Observation::empty();
    let (mut t_phys, mut t_ctrl) = (0.0, 0.0);
    let cpu0 = thread_cpu_time();
    let t0 = Instant::now();
    let mut k = 0;
    while k < total {
        let ta = Instant::now();
        sim.observe_into(&mut obs)?;
        controller.step(&obs, &mut cmd);
        let tb = Instant::now();
        t_ctrl += (tb - ta).as_secs_f64();
        let com = sim.com();
        zmin = zmin.min(com.z);
        if let Some(l) = log.as_deref_mut() {
            l.rows.push(row(&obs, &com));
        }
        let tc = Instant::now();
        for _ in 0..per.min(total - k) {
            match cmd.mode {
                CommandMode::Torque => sim.step_torque(cmd.tau.as_slice())?,
                CommandMode::Position => sim.step_position(
                    cmd.q_ref.as_slice(),
                    cmd.v_ref.as_slice(),
                    cmd.kp.as_slice(),
                    cmd.kd.as_slice(),
                    cmd.tau.as_slice(),
                )?,
            }
            k += 1;
        }
        t_phys += tc.elapsed().as_secs_f64();
    }
    let wall = t0.elapsed().as_secs_f64();
    let cpu = match (cpu0, thread_cpu_time()) {
        (Some(a), Some(b)) => b - a,
        _ => f64::NAN,
    };
    let zend = sim.com().z;
    zmin = zmin.min(zend);
    let simulated = total as f64 * dt;
    let rtf = |t: f64| {
        if t > 0.0 {
            simulated / t
        } else if t.is_nan() {
            f64::NAN
        } else {
            f64::INFINITY
        }
    };
    Ok(RunSummary {
        steps: total,
        wall_time: wall,
        real_time_factor: rtf(wall),
        fell: zmin < 0.5 * z0,
        min_com_height: zmin,
        cpu_time: cpu,
        cpu_real_time_factor: rtf(cpu),
        physics_time: t_phys,
        controller_time: t_ctrl,
    })
}

/// A position-mode controller holding fixed joint references with fixed PD
/// gains (the servo of the statics test).
#[derive(Debug, Clone, PartialEq)]
pub struct JointHold {
    /// Joint references (rad), joint order.
    pub q_ref: DVector<f64>,
    /// Proportional gain (N m/rad), every joint.
    pub kp: f64,
    /// Derivative gain (N m s/rad), every joint.
    pub kd: f64,
}

impl Controller for JointHold {
    fn step(&mut self, _obs: &Observation, cmd: &mut Command) {
        cmd.mode = CommandMode::Position;
        cmd.q_ref.copy_from(&self.q_ref);
        cmd.v_ref.fill(0.0);
        cmd.tau.fill(0.0);
        cmd.kp.fill(self.kp);
        cmd.kd.fill(self.kd);
    }
}
