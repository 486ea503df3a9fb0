//! The demo: every wired stabilizer on its plant after a push, the phase
//! portraits of Figs. 5.5, 5.9 A/B and 5.13, CSV logs and SVG plots.

use std::path::{Path, PathBuf};

use balance_core::{Vec2, Vec3};

use balance_core::robots::DataSet;

use super::controller::{ConstantCop, ReducedController};
use super::phase::{self, LabelledState, PhaseTrajectory};
use super::plant::{PlantModel, PlantSettings, PlantState};
use super::scenario::{self, FallCriterion, ReducedScenario, RunResult};
use crate::{Push, PushPoint, SimError, plot};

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
    pub scenario: ReducedScenario,
    /// The controller.
    pub controller: Box<dyn ReducedController>,
}

impl DemoOptions {
    /// The push of a run for a plant of model `model`, scaled by `scale`:
    /// the force `push_force` over `push_duration`, or the impulse `M dv`
    /// of the velocity change `dv = push` (the data set's mass `M`).
    #[must_use]
    pub fn push_for(&self, model: PlantModel, scale: f64) -> Option<Push> {
        let dir = if model.is_2d() {
            let a = self.push_angle.to_radians();
            Vec2::new(a.cos(), a.sin())
        } else {
            Vec2::new(1.0, 0.0)
        };
        match self.push_force {
            Some(f) => {
                let force = dir * (f * scale);
                Some(Push::force(
                    self.push_time,
                    self.push_duration,
                    Vec3::new(force.x, force.y, 0.0),
                    PushPoint::Com,
                ))
            }
            None if self.push * scale != 0.0 => {
                let dv = dir * (self.push * scale);
                Some(velocity_push(self.push_time, dv))
            }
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
    ) -> Result<ReducedScenario, SimError> {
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
        Ok(ReducedScenario {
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

/// The impulse `M dv` (at the CoM, the data set's mass `M`) that changes
/// the CoM velocity by `dv` (m/s) at `time`.
fn velocity_push(time: f64, dv: Vec2) -> Push {
    let m = DataSet::hoap2().mass;
    Push::impulse(time, Vec3::new(dv.x, dv.y, 0.0) * m, PushPoint::Com)
}

/// Push of the "beyond" pair: `dv = 0.65 m/s` puts the xCoM at
/// `0.65/omega = 0.110 m`, beyond the LIP region `l_f = 0.096 m` (5.2) but
/// inside the LRWP region `l_f + x_RW^max = 0.125 m` (5.62).
pub const BEYOND_PUSH: f64 = 0.65;

/// GRF lag `T_p` used by the lag runs when `--lag` is not given, in s.
pub const DEFAULT_LAG: f64 = 0.05;

/// ICP time span `dT` of the lag run, in s: above `dT_cr` (0.206 s for
/// `T_p = 0.05 s`), so the closed loop (5.54) is not oscillatory.
pub const LAG_ICP_DT: f64 = 0.3;

/// The demo's runs for the options: each wired stabilizer on its plant.
///
/// | run | stabilizer | plant |
/// |---|---|---|
/// | `open-loop-lip1d` | CoP held at the ankle (no stabilizer) | LIP |
/// | `ankle-pd-lip1d` | ankle PD (5.14) | LIP |
/// | `zmp-manipulation-ip1d` | ZMP manipulation (5.23) | nonlinear IP |
/// | `velocity-zmp-lip2d` | velocity-based ZMP (5.26) + velocity servo | 3D LIP |
/// | `best-com-zmp-lip1d` | best CoM-ZMP regulator, poles (-1, -0.2) | LIP |
/// | `grf-lag-lip1d` | GRF-lag stabilizer (5.34) | LIP with lag |
/// | `tpcc-lip2d` | TPCC (5.39)/(5.42) | 3D LIP |
/// | `icp-lip1d`, `icp-lip2d` | ICP (5.52)/(5.57) | LIP / 3D LIP |
/// | `icp-lag-lip1d` | ICP with `dT > dT_cr` | LIP with lag |
/// | `lrwp-lip1d`, `lrwp-lip2d` | ICP on the CMP with RW moment (5.61) | LRWP |
/// | `dcm-pm3d` | DCM/VRP (5.79) | 3D point mass |
/// | `moa-pm3d` | MOA regulator (5.80)/(5.81), 5 ms period | 3D point mass |
/// | `icp-beyond-lip1d` | ICP, push [`BEYOND_PUSH`] | LIP |
/// | `lrwp-beyond-lip1d` | LRWP-ICP, push [`BEYOND_PUSH`] | LRWP |
///
/// The 1D LIP runs use the nonlinear IP instead with `nonlinear_ip`.
///
/// # Errors
/// A stabilizer rejected its settings.
pub fn runs(opts: &DemoOptions) -> Result<Vec<DemoRun>, SimError> {
    use super::adapters::*;
    use balance_core::stabilizer::*;
    let data = DataSet::hoap2();
    let w = data.omega();
    let (lo, hi) = (-data.l_f, data.l_f);
    let bos2 = data.bos_2d()?;
    let lag = opts.lag.unwrap_or(DEFAULT_LAG);
    let mut v: Vec<DemoRun> = Vec::new();
    let mut add = |scenario: ReducedScenario, controller: Box<dyn ReducedController>| {
        v.push(DemoRun {
            scenario,
            controller,
        });
    };
    let l1 = PlantModel::Lip1d;
    let l2 = PlantModel::Lip2d;
    let pm = PlantModel::PointMass3d;
    // The 1D LIP with the GRF lag (5.32).
    let lagged = |name: &str| {
        let mut s = opts.scenario(name, l1, false, 1.0)?;
        s.plant.lag = Some(lag);
        Ok::<_, SimError>(s)
    };
    add(
        opts.scenario("open-loop-lip1d", l1, false, 1.0)?,
        Box::new(ConstantCop { cop: Vec2::zeros() }),
    );
    add(
        opts.scenario("ankle-pd-lip1d", l1, false, 1.0)?,
        Box::new(AnklePdController::new(AnklePdSettings {
            bos_min: lo,
            bos_max: hi,
            ..AnklePdSettings::default()
        })?),
    );
    let mut ip = opts.scenario("zmp-manipulation-ip1d", l1, false, 1.0)?;
    ip.plant.model = PlantModel::Ip1d;
    add(
        ip,
        Box::new(ZmpManipulationController::new(ZmpManipulationSettings {
            mass: data.mass,
            g: data.g,
            bos_min: lo,
            bos_max: hi,
            ..ZmpManipulationSettings::default()
        })?),
    );
    add(
        opts.scenario("velocity-zmp-lip2d", l2, false, 1.0)?,
        Box::new(VelocityZmpController::new(
            LipVelocityZmpSettings {
                z_g: data.z_g,
                g: data.g,
                bos: Some(bos2),
                ..LipVelocityZmpSettings::default()
            },
            // Servo gain with k_servo k_p / omega^2 = 1/2: the measured-ZMP
            // term of (5.26) closes an algebraic loop through the servo that
            // chatters for k_servo k_p > omega^2.
            0.5 * w * w / 3.0,
        )?),
    );
    add(
        opts.scenario("best-com-zmp-lip1d", l1, false, 1.0)?,
        Box::new(BestComZmpController::new(BestComZmpSettings {
            z_g: data.z_g,
            g: data.g,
            bos_min: lo,
            bos_max: hi,
            ..BestComZmpSettings::default()
        })?),
    );
    add(
        lagged("grf-lag-lip1d")?,
        Box::new(GrfLagController::new(GrfLagSettings {
            omega: w,
            t_p: lag,
            poles: [
                balance_core::math::linear::real_pole(-w),
                balance_core::math::linear::real_pole(-0.2 * w),
                balance_core::math::linear::real_pole(-1.0 / lag),
            ],
        })?),
    );
    add(
        opts.scenario("tpcc-lip2d", l2, false, 1.0)?,
        Box::new(TpccController::new(TpccSettings {
            dt: opts.dt,
            z_g: data.z_g,
            g: data.g,
            ..TpccSettings::default()
        })?),
    );
    let icp1 = Icp1dSettings {
        omega: w,
        x_min: lo,
        x_max: hi,
        ..Icp1dSettings::default()
    };
    add(
        opts.scenario("icp-lip1d", l1, false, 1.0)?,
        Box::new(Icp1dController::new(icp1)?),
    );
    add(
        opts.scenario("icp-lip2d", l2, false, 1.0)?,
        Box::new(Icp2dController::new(Icp2dSettings {
            omega: w,
            bos: bos2,
            ..Icp2dSettings::default()
        })?),
    );
    add(
        lagged("icp-lag-lip1d")?,
        Box::new(Icp1dController::new(Icp1dSettings {
            dt: LAG_ICP_DT,
            ..icp1
        })?),
    );
    let lrwp1 = Lrwp1dSettings {
        omega: w,
        x_min: lo,
        x_max: hi,
        mass: data.mass,
        g: data.g,
        m_c_max: data.moment_max,
        ..Lrwp1dSettings::default()
    };
    add(
        opts.scenario("lrwp-lip1d", l1, true, 1.0)?,
        Box::new(Lrwp1dController::new(lrwp1)?),
    );
    add(
        opts.scenario("lrwp-lip2d", l2, true, 1.0)?,
        Box::new(Lrwp2dController::new(Lrwp2dSettings {
            omega: w,
            bos: bos2,
            mass: data.mass,
            g: data.g,
            m_c_max: data.moment_max,
            ..Lrwp2dSettings::default()
        })?),
    );
    add(
        opts.scenario("dcm-pm3d", pm, false, 1.0)?,
        Box::new(DcmController::new(DcmSettings {
            z_vrp: data.z_g,
            mass: data.mass,
            g: data.g,
            ..DcmSettings::default()
        })?),
    );
    let mut moa = opts.scenario("moa-pm3d", pm, false, 1.0)?;
    let moa_settings = MoaRegulatorSettings {
        com_height: data.z_g,
        gravity: data.g,
        bos: bos2,
        ..MoaRegulatorSettings::default()
    };
    moa.control_dt = moa_settings.dt;
    add(
        moa,
        Box::new(MoaController::<256>::new(
            &moa_settings,
            &VerticalForceSettings {
                mass: data.mass,
                gravity: data.g,
                ..VerticalForceSettings::default()
            },
        )?),
    );
    let mut icp_b = opts.scenario("icp-beyond-lip1d", l1, false, 1.0)?;
    let mut lrwp_b = opts.scenario("lrwp-beyond-lip1d", l1, true, 1.0)?;
    for s in [&mut icp_b, &mut lrwp_b] {
        s.push = Some(velocity_push(opts.push_time, Vec2::new(BEYOND_PUSH, 0.0)));
    }
    add(icp_b, Box::new(Icp1dController::new(icp1)?));
    add(lrwp_b, Box::new(Lrwp1dController::new(lrwp1)?));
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

fn write_svg(path: &Path, svg: &str, files: &mut Vec<PathBuf>) -> Result<(), SimError> {
    std::fs::write(path, svg).map_err(SimError::io(path))?;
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
        &plot::phase::fig_5_5(&data)?,
        files,
    )?;
    for (panel, poles, file) in [
        ("A", (-0.2, -0.2), "fig_5_9a_regulator_intersecting.svg"),
        ("B", (-1.0, -0.2), "fig_5_9b_best_com_zmp_regulator.svg"),
    ] {
        use balance_core::math::linear::real_pole;
        use balance_core::stabilizer::{BestComZmp, BestComZmpSettings};
        let reg = BestComZmp::new(BestComZmpSettings {
            z_g: data.z_g,
            g: data.g,
            poles: [real_pole(poles.0), real_pole(poles.1)],
            bos_min: -data.l_f,
            bos_max: data.l_f,
        })?;
        let [k1, k2] = reg.gains();
        let trajs = regulator_trajectories(&data, &mut |x, v| reg.step(x, v, 0.0).map(|o| o.zmp))?;
        write_svg(
            &out.join(file),
            &plot::phase::fig_5_9(&data, panel, poles, (k1, k2), &trajs)?,
            files,
        )?;
    }
    // Fig. 5.13: states A (inside the LIP region), B (inside the LRWP region
    // only), C (outside both), simulated under the LRWP-ICP stabilizer whose
    // CMP `x_p + m_c/(M g)` drives the LIP (5.58).
    use balance_core::stabilizer::{Lrwp1d, Lrwp1dSettings};
    let mut lrwp = Lrwp1d::new(Lrwp1dSettings {
        omega: w,
        x_min: -data.l_f,
        x_max: data.l_f,
        mass: data.mass,
        g: data.g,
        m_c_max: data.moment_max,
        ..Lrwp1dSettings::default()
    })?;
    let states = [("A", (0.0, 0.35)), ("B", (0.0, 0.65)), ("C", (0.0, 0.9))];
    let seeds = states.map(|(_, s)| s);
    let trajectories = phase::lip_phase_trajectories(w, &seeds, 4.0, 1e-3, &mut |x, v| {
        lrwp.step(x + v / w, 0.0).map(|o| o.x_cmp_ref)
    })?;
    let labelled: Vec<LabelledState> = states
        .iter()
        .zip(trajectories)
        .map(|(&(label, state), trajectory)| LabelledState {
            label: label.to_owned(),
            state,
            trajectory,
        })
        .collect();
    write_svg(
        &out.join("fig_5_13_lrwp_phase_portrait.svg"),
        &plot::phase::fig_5_13(&data, &labelled)?,
        files,
    )?;
    Ok(())
}

/// Trajectories of the LIP under `law` from initial states spread over the
/// phase-plane window (on the `xdot_g = +-1.2 m/s` and `x_g = +-0.18 m`
/// lines, and just inside the stability strip at `|x_ex| = 0.9 l_f`), 10 s
/// each by [`phase::lip_phase_trajectories`].
///
/// # Errors
/// An error of the law.
pub fn regulator_trajectories(
    data: &DataSet,
    law: &mut dyn FnMut(f64, f64) -> Result<f64, balance_core::Error>,
) -> Result<Vec<PhaseTrajectory>, SimError> {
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
    phase::lip_phase_trajectories(w, &seeds, 10.0, 1e-3, law)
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
    std::fs::create_dir_all(&opts.out).map_err(SimError::io(&opts.out))?;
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
        return Err(SimError::UnknownName {
            what: "reduced-model run",
            name: name.to_owned(),
            expected: names.iter().map(|n| (*n).to_owned()).collect(),
        });
    }
    let selected: Vec<DemoRun> = all
        .into_iter()
        .filter(|r| only.is_none_or(|n| n == r.scenario.name))
        .collect();
    let bar = crate::progress::bar(selected.len() as u64, "reduced-model runs", true);
    for mut r in selected {
        let res = scenario::run(&r.scenario, r.controller.as_mut())?;
        bar.inc(1);
        let csv = opts.out.join(format!("{}.csv", r.scenario.name));
        res.write_csv(&csv)?;
        files.push(csv);
        write_svg(
            &opts.out.join(format!("{}.svg", r.scenario.name)),
            &plot::reduced::run_plot(&res, &r.scenario)?,
            &mut files,
        )?;
        results.push(res);
    }
    bar.finish_and_clear();
    let summary = opts.out.join("summary.txt");
    std::fs::write(&summary, scenario::summary_table(&results)).map_err(SimError::io(&summary))?;
    files.push(summary);
    Ok(DemoReport {
        out: opts.out.clone(),
        files,
        results,
    })
}
