//! The demo: every wired stabilizer on its plant after a push, the phase
//! portraits of Figs. 5.5, 5.9 A/B and 5.13, CSV logs and SVG plots.

use std::path::{Path, PathBuf};

use balance_core::{Vec2, Vec3};

use crate::SimError;
use crate::controller::{ConstantCop, Controller};
use crate::plant::{DataSet, PlantModel, PlantSettings, PlantState};
use crate::plots::{self, LabelledState, PhaseTrajectory};
use crate::scenario::{self, FallCriterion, Push, RunResult, Scenario};
use crate::svg::{self, Document};

/// Options of the demo (the CLI flags of `balance-sim demo`).
#[derive(Debug, Clone, PartialEq)]
pub struct DemoOptions {
    /// Output folder.
    pub out: PathBuf,
    /// Push size: velocity change `dv` in m/s (an impulse `M dv`), along
    /// `x` for 1D plants and along `push_angle` for 2D ones.
    pub push: f64,
    /// Push direction in the ground plane for 2D plants, in degrees from `x`.
    pub push_angle: f64,
    /// If set, push with this force (N) over `push_duration` instead of an impulse.
    pub push_force: Option<f64>,
    /// Duration of a force push, in s.
    pub push_duration: f64,
    /// When the push starts, in s.
    pub push_time: f64,
    /// Simulated time per run, in s.
    pub duration: f64,
    /// GRF lag `T_p` (5.32) between commanded and actual CoP, in s (`None`: no lag).
    pub lag: Option<f64>,
    /// Control period, in s.
    pub dt: f64,
    /// Largest physics (RK4) step, in s.
    pub physics_dt: f64,
    /// Use the nonlinear constant-length IP instead of the LIP for the 1D runs.
    pub nonlinear_ip: bool,
}

impl Default for DemoOptions {
    fn default() -> Self {
        Self {
            out: PathBuf::from("out/demo"),
            push: 0.3,
            push_angle: 30.0,
            push_force: None,
            push_duration: 0.1,
            push_time: 0.5,
            duration: 4.0,
            lag: None,
            dt: 0.001,
            physics_dt: 0.0005,
            nonlinear_ip: false,
        }
    }
}

/// A named run of the demo: a scenario and the controller it runs.
pub struct DemoRun {
    /// The scenario.
    pub scenario: Scenario,
    /// The controller.
    pub controller: Box<dyn Controller>,
}

impl DemoOptions {
    /// The push of a run for a plant of model `model`, scaled by `scale`.
    #[must_use]
    pub fn push_for(&self, model: PlantModel, scale: f64) -> Option<Push> {
        let dir = if model.is_2d() {
            let a = self.push_angle.to_radians();
            Vec2::new(a.cos(), a.sin())
        } else {
            Vec2::new(1.0, 0.0)
        };
        match self.push_force {
            Some(f) => Some(Push::Force {
                time: self.push_time,
                duration: self.push_duration,
                force: dir * (f * scale),
            }),
            None if self.push * scale != 0.0 => Some(Push::Impulse {
                time: self.push_time,
                dv: dir * (self.push * scale),
            }),
            None => None,
        }
    }

    /// A scenario on `model` (the 1D model is the IP when `nonlinear_ip`),
    /// at rest above the ankle, with the lag and the push of the options.
    ///
    /// # Errors
    /// Invalid data-set values.
    pub fn scenario(
        &self,
        name: &str,
        model: PlantModel,
        lrwp: bool,
        push_scale: f64,
    ) -> Result<Scenario, SimError> {
        let data = DataSet::hoap2();
        let model = if model == PlantModel::Lip1d && self.nonlinear_ip {
            PlantModel::Ip1d
        } else {
            model
        };
        let mut plant = PlantSettings::from_data(model, &data)?;
        plant.lag = self.lag;
        if lrwp {
            plant.moment_max = data.moment_max;
        }
        Ok(Scenario {
            name: name.to_owned(),
            plant,
            initial: PlantState {
                com: Vec3::new(0.0, 0.0, data.z_g),
                com_vel: Vec3::zeros(),
                cop: Vec2::zeros(),
            },
            push: self.push_for(model, push_scale),
            duration: self.duration,
            control_dt: self.dt,
            physics_dt: self.physics_dt,
            com_des: Vec2::zeros(),
            fall: FallCriterion::default(),
        })
    }
}

/// The demo's runs for the options: each wired stabilizer on its plant.
///
/// # Errors
/// A stabilizer rejected its settings.
pub fn runs(opts: &DemoOptions) -> Result<Vec<DemoRun>, SimError> {
    let v = vec![DemoRun {
        scenario: opts.scenario("open-loop", PlantModel::Lip1d, false, 1.0)?,
        controller: Box::new(ConstantCop { cop: Vec2::zeros() }),
    }];
    Ok(v)
}

/// What the demo wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct DemoReport {
    /// The output folder.
    pub out: PathBuf,
    /// Every file written.
    pub files: Vec<PathBuf>,
    /// The run results.
    pub results: Vec<RunResult>,
}

fn write_svg(path: &Path, doc: &Document, files: &mut Vec<PathBuf>) -> Result<(), SimError> {
    let text = doc.render();
    svg::check_well_formed(&text)
        .map_err(|e| SimError::Setting(format!("{}: {e}", path.display())))?;
    std::fs::write(path, text).map_err(|e| SimError::Io(path.display().to_string(), e))?;
    files.push(path.to_path_buf());
    Ok(())
}

/// Writes the phase portraits (Figs. 5.5, 5.9 A/B, 5.13) into `out`.
///
/// # Errors
/// An I/O error.
pub fn write_portraits(out: &Path, files: &mut Vec<PathBuf>) -> Result<(), SimError> {
    let data = DataSet::hoap2();
    let w = data.omega();
    write_svg(
        &out.join("fig_5_5_lip_phase_portrait.svg"),
        &plots::fig_5_5(&data),
        files,
    )?;
    for (panel, poles, file) in [
        ("A", (-0.2, -0.2), "fig_5_9a_regulator_intersecting.svg"),
        ("B", (-1.0, -0.2), "fig_5_9b_best_com_zmp_regulator.svg"),
    ] {
        let (k1, k2) = best_regulator_gains(w, poles);
        let trajs = regulator_trajectories(&data, &mut |x, v| {
            (-k1 * x - k2 * v).clamp(-data.l_f, data.l_f)
        });
        write_svg(
            &out.join(file),
            &plots::fig_5_9(&data, panel, poles, (k1, k2), &trajs),
            files,
        )?;
    }
    let states = [("A", (0.0, 0.35)), ("B", (0.0, 0.65)), ("C", (0.0, 0.9))];
    let labelled: Vec<LabelledState> = states
        .iter()
        .map(|&(label, s)| LabelledState {
            label: label.to_owned(),
            state: s,
            trajectory: PhaseTrajectory {
                points: vec![s],
                converged: (s.0 + s.1 / w).abs() <= data.l_f + data.x_rw_max(),
            },
        })
        .collect();
    write_svg(
        &out.join("fig_5_13_lrwp_phase_portrait.svg"),
        &plots::fig_5_13(&data, &labelled),
        files,
    )?;
    Ok(())
}

/// Gains `(k1, k2)` of the best CoM-ZMP regulator for the poles
/// `omega (q1, q2)`: `k1 = -(q1 q2 + 1)`, `k2 = (q1 + q2)/omega` with
/// `u = -k1 x* - k2 xdot*` (the ERRATA reading of (5.27), (5.28)).
#[must_use]
pub fn best_regulator_gains(omega: f64, (q1, q2): (f64, f64)) -> (f64, f64) {
    (-(q1 * q2 + 1.0), (q1 + q2) / omega)
}

/// Trajectories of the LIP under `law` from initial states spread over the
/// phase-plane window (on the `xdot_g = +-1.2 m/s` and `x_g = +-0.18 m`
/// lines, and just inside the stability strip at `|x_ex| = 0.9 l_f`).
pub fn regulator_trajectories(
    data: &DataSet,
    law: &mut dyn FnMut(f64, f64) -> f64,
) -> Vec<PhaseTrajectory> {
    let w = data.omega();
    let mut seeds = Vec::new();
    for i in 0..=6 {
        let x = -0.15 + 0.05 * i as f64;
        seeds.push((x, 1.2));
        seeds.push((-x, -1.2));
    }
    for i in 0..=4 {
        let v = -0.8 + 0.4 * i as f64;
        seeds.push((0.18, v));
        seeds.push((-0.18, -v));
    }
    // Just inside the stability strip, |x_ex| = 0.9 l_f.
    for i in 0..=4 {
        let x = -0.12 + 0.06 * i as f64;
        seeds.push((x, w * (0.9 * data.l_f - x)));
        seeds.push((-x, w * (-0.9 * data.l_f + x)));
    }
    seeds
        .into_iter()
        .map(|s| plots::lip_phase_trajectory(w, s, 10.0, 1e-3, law))
        .collect()
}

/// Runs the demo: every run of [`runs`], a CSV and an SVG per run, and the
/// phase portraits, into `opts.out` (created).
///
/// # Errors
/// Invalid options, a stabilizer rejecting its settings, an I/O error.
pub fn run_demo(opts: &DemoOptions) -> Result<DemoReport, SimError> {
    run_selected(opts, None)
}

/// Like [`run_demo`] but only the run named `only` (and no portraits) when given.
///
/// # Errors
/// As [`run_demo`]; an unknown run name.
pub fn run_selected(opts: &DemoOptions, only: Option<&str>) -> Result<DemoReport, SimError> {
    std::fs::create_dir_all(&opts.out)
        .map_err(|e| SimError::Io(opts.out.display().to_string(), e))?;
    let mut files = Vec::new();
    if only.is_none() {
        write_portraits(&opts.out, &mut files)?;
    }
    let mut results = Vec::new();
    let all = runs(opts)?;
    if let Some(name) = only
        && !all.iter().any(|r| r.scenario.name == name)
    {
        let names: Vec<&str> = all.iter().map(|r| r.scenario.name.as_str()).collect();
        return Err(SimError::Setting(format!(
            "unknown scenario {name:?}; known: {}",
            names.join(", ")
        )));
    }
    for mut r in all {
        if only.is_some_and(|n| n != r.scenario.name) {
            continue;
        }
        let res = scenario::run(&r.scenario, r.controller.as_mut())?;
        let csv = opts.out.join(format!("{}.csv", r.scenario.name));
        res.write_csv(&csv)?;
        files.push(csv);
        write_svg(
            &opts.out.join(format!("{}.svg", r.scenario.name)),
            &plots::run_plot(&res, &r.scenario),
            &mut files,
        )?;
        results.push(res);
    }
    let summary = opts.out.join("summary.txt");
    std::fs::write(&summary, scenario::summary_table(&results))
        .map_err(|e| SimError::Io(summary.display().to_string(), e))?;
    files.push(summary);
    Ok(DemoReport {
        out: opts.out.clone(),
        files,
        results,
    })
}
