//! The fixed-period closed-loop runner of the multibody simulation and its
//! CSV log.

use super::controller::{Command, CommandMode, Controller};
use super::sensing::Observation;
use super::sim::MultibodySim;
use crate::SimError;
use std::time::Instant;

/// One row per control tick; columns named in `header`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RunLog {
    /// Column names.
    pub header: Vec<String>,
    /// Rows (same length as `header`).
    pub rows: Vec<Vec<f64>>,
}

impl RunLog {
    fn header(&self) -> Vec<&str> {
        self.header.iter().map(String::as_str).collect()
    }

    /// The log as CSV text ([`crate::table`]: every number parses back to
    /// the same bits).
    ///
    /// # Errors
    /// A row whose length differs from the header's.
    pub fn to_csv(&self) -> Result<String, SimError> {
        crate::table::to_string(&self.header(), self.rows.iter().map(Vec::as_slice)).map_err(
            |source| SimError::Csv {
                path: "(in memory)".into(),
                source,
            },
        )
    }

    /// Writes the CSV to `path`.
    ///
    /// # Errors
    /// An I/O error, a row whose length differs from the header's.
    pub fn write_csv(&self, path: &std::path::Path) -> Result<(), SimError> {
        crate::table::write_file(path, &self.header(), self.rows.iter().map(Vec::as_slice))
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
        return Err(super::setting(
            "control period must be > 0 and duration >= 0",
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
