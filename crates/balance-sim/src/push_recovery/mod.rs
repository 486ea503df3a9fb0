//! Push recovery of the bundled robot on the multibody simulator: it stands
//! in double support, is pushed on the torso, and a chosen controller
//! ([`ControllerKind`]; the simple balance controller of Fig. 5.25 by
//! default) keeps it up or not. The runs of `balance-sim demo` and
//! `balance-sim run <scenario>` ([`Scenario`]), recorded ([`Recording`]:
//! CoM, DCM, per-foot CoPs, net ZMP, GRFs, joint torques), summarized and
//! written as a CSV log and SVG plots.

mod record;

pub use record::{Recording, Tick, support_polygons};

use crate::multibody::{
    Controller, DoubleSupportBalance, JointHold, MultibodySim, RunLog, RunSummary, ZeroTorque,
    run as run_loop,
};
use crate::{Push, PushPoint, SimError};
use balance_core::wholebody::SimpleBalanceSettings;
use balance_core::{Vec2, Vec3};
use record::Recorder;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Control period of the closed loop (s): 1 kHz.
pub const CONTROL_PERIOD: f64 = 0.001;
/// Push duration (s); a push of impulse `J` is a force `J / PUSH_DURATION`.
pub const PUSH_DURATION: f64 = 0.1;
/// Push start time (s).
pub const PUSH_TIME: f64 = 0.5;
/// Link pushed (at its origin).
pub const PUSH_LINK: &str = "torso";
/// Push impulse (N s) of `balance-sim demo` along +x (about 70% of the
/// largest survived, 1.125 N s, see [`ACCEPTANCE_IMPULSES`]).
pub const DEMO_IMPULSE: f64 = 0.8;

/// Push impulses (N s, direction) of the acceptance tests and the default
/// sizes of the `push-*` scenarios: about 70% of the largest survived under
/// [`ControllerKind::SimpleBalance`] in +x, -x, +y, -y (measured with
/// `balance-sim push-map`, see docs/benchmarks.md). Largest survived (6
/// halvings of [0, 6] N s, 2.5 s runs, release build): +x 1.125, -x 0.75,
/// +y 0.5625, -y 0.5625 N s (bound (5.2): 2.41, 1.66, 3.13, 3.13 N s).
pub const ACCEPTANCE_IMPULSES: [(f64, [f64; 2]); 4] = [
    (0.8, [1.0, 0.0]),
    (0.5, [-1.0, 0.0]),
    (0.4, [0.0, 1.0]),
    (0.4, [0.0, -1.0]),
];

/// Which controller drives the robot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ControllerKind {
    /// The simple balance controller of Fig. 5.25 (5.128) in double support
    /// ([`DoubleSupportBalance`]) with the chapter's gains (`k_X = 300`,
    /// `D_omega = 50` as the (5.106) velocity gain, the default of
    /// [`SimpleBalanceSettings`]).
    SimpleBalance,
    /// Joint position servo holding the initial posture (kp 300, kd 10).
    #[value(name = "hold")]
    JointHold,
    /// Zero joint torque (controller switched off).
    Off,
}

impl ControllerKind {
    /// The name on the command line and in file names: `simple-balance`,
    /// `hold`, `off`.
    pub fn name(self) -> &'static str {
        match self {
            Self::SimpleBalance => "simple-balance",
            Self::JointHold => "hold",
            Self::Off => "off",
        }
    }

    /// The kind named `name` (see [`Self::name`]).
    ///
    /// # Errors
    /// [`SimError::UnknownName`] listing the names.
    pub fn from_name(name: &str) -> Result<Self, SimError> {
        from_name("controller", name)
    }

    /// Builds the controller for `sim` at its current (initial) state.
    ///
    /// # Errors
    /// The controller rejects the model (e.g. no sole frames).
    pub fn build(self, sim: &MultibodySim) -> Result<Box<dyn Controller>, SimError> {
        let (q0, _) = sim.state()?;
        Ok(match self {
            Self::SimpleBalance => {
                let s = SimpleBalanceSettings::<2>::default();
                let mu = sim.settings().contacts.first().map_or(1.0, |c| c.friction);
                Box::new(DoubleSupportBalance::new(
                    sim.model(),
                    q0.as_slice(),
                    mu,
                    s,
                )?)
            }
            Self::JointHold => Box::new(JointHold {
                q_ref: q0.rows(7, sim.num_joints()).into_owned(),
                kp: 300.0,
                kd: 10.0,
            }),
            Self::Off => Box::new(ZeroTorque),
        })
    }
}

/// The named multibody scenarios of `balance-sim run`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Scenario {
    /// Stand still, no push.
    Stand,
    /// Push along +x (forward).
    PushX,
    /// Push along -x (backward).
    PushMx,
    /// Push along +y (left).
    PushY,
    /// Push along -y (right).
    PushMy,
    /// Push along +x of the demo's size ([`DEMO_IMPULSE`]).
    Demo,
}

impl Scenario {
    /// Every scenario.
    pub const ALL: [Self; 6] = [
        Self::Stand,
        Self::PushX,
        Self::PushMx,
        Self::PushY,
        Self::PushMy,
        Self::Demo,
    ];

    /// The name on the command line (`stand`, `push-x`, ...).
    pub fn name(self) -> &'static str {
        match self {
            Self::Stand => "stand",
            Self::PushX => "push-x",
            Self::PushMx => "push-mx",
            Self::PushY => "push-y",
            Self::PushMy => "push-my",
            Self::Demo => "demo",
        }
    }

    /// One line saying what it does.
    pub fn description(self) -> &'static str {
        match self {
            Self::Stand => "stand still, no push",
            Self::PushX => "push along +x (forward)",
            Self::PushMx => "push along -x (backward)",
            Self::PushY => "push along +y (left)",
            Self::PushMy => "push along -y (right)",
            Self::Demo => "push along +x of the demo's size",
        }
    }

    /// The scenario named `name` (see [`Self::name`]).
    ///
    /// # Errors
    /// [`SimError::UnknownName`] listing the names.
    pub fn from_name(name: &str) -> Result<Self, SimError> {
        from_name("multibody scenario", name)
    }

    /// Push direction (unit, world horizontal); `None` for `stand`.
    pub fn direction(self) -> Option<Vec2> {
        match self {
            Self::Stand => None,
            Self::PushX | Self::Demo => Some(Vec2::x()),
            Self::PushMx => Some(-Vec2::x()),
            Self::PushY => Some(Vec2::y()),
            Self::PushMy => Some(-Vec2::y()),
        }
    }

    /// The default push impulse (N s): [`DEMO_IMPULSE`] for `demo`, the
    /// acceptance size of the direction ([`ACCEPTANCE_IMPULSES`]) for the
    /// `push-*` scenarios, 0 for `stand`.
    pub fn default_impulse(self) -> f64 {
        let Some(d) = self.direction() else {
            return 0.0;
        };
        if self == Self::Demo {
            return DEMO_IMPULSE;
        }
        ACCEPTANCE_IMPULSES
            .iter()
            .find(|(_, u)| Vec2::new(u[0], u[1]) == d)
            .map_or(DEMO_IMPULSE, |(j, _)| *j)
    }

    /// The scenario's push of impulse `impulse` (N s; default
    /// [`Self::default_impulse`]) along its direction, `None` for `stand`.
    pub fn push(self, impulse: Option<f64>) -> Option<Push> {
        let j = impulse.unwrap_or_else(|| self.default_impulse());
        self.direction().map(|d| torso_push(j, d))
    }
}

/// The kind of a [`clap::ValueEnum`] named `name`.
fn from_name<T: clap::ValueEnum>(what: &'static str, name: &str) -> Result<T, SimError> {
    T::from_str(name, false).map_err(|_| SimError::UnknownName {
        what,
        name: name.to_owned(),
        expected: T::value_variants()
            .iter()
            .filter_map(|v| v.to_possible_value())
            .map(|v| v.get_name().to_owned())
            .collect(),
    })
}

/// The push of the scenarios: impulse `impulse` (N s) toward the unit
/// horizontal `direction` as the constant force `impulse / PUSH_DURATION`
/// on [`PUSH_LINK`]'s origin from [`PUSH_TIME`] for [`PUSH_DURATION`].
pub fn torso_push(impulse: f64, direction: Vec2) -> Push {
    let f = direction * (impulse / PUSH_DURATION);
    Push::force(
        PUSH_TIME,
        PUSH_DURATION,
        Vec3::new(f.x, f.y, 0.0),
        PushPoint::link(PUSH_LINK),
    )
}

/// One push-recovery run.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Controller.
    pub controller: ControllerKind,
    /// Simulated time (s).
    pub duration: f64,
    /// Push (e.g. [`Scenario::push`]), `None` for none.
    pub push: Option<Push>,
    /// Rapier solver iterations.
    pub solver_iterations: usize,
    /// A progress bar of simulated time on stderr (hidden when stderr is
    /// not a terminal).
    pub progress: bool,
}

/// The bundled robot standing, with the push of `opts` scheduled: the
/// simulation [`run`] runs.
///
/// # Errors
/// Invalid settings or push.
pub fn scenario_sim(opts: &RunOptions) -> Result<MultibodySim, SimError> {
    let mut sim = MultibodySim::hoap2(|s| s.solver_iterations = opts.solver_iterations)?;
    if let Some(p) = &opts.push {
        sim.schedule_push(p.clone())?;
    }
    Ok(sim)
}

/// Runs one push-recovery run on the bundled robot, recorded.
///
/// # Errors
/// Invalid settings, a controller that rejects the model.
pub fn run(opts: &RunOptions) -> Result<Recording, SimError> {
    let sim = scenario_sim(opts)?;
    let mut ctrl = opts.controller.build(&sim)?;
    let mut r = run_with(sim, ctrl.as_mut(), opts)?;
    r.controller = opts.controller.name().to_owned();
    Ok(r)
}

/// [`run`] with a controller of the caller's (`opts.controller` is not
/// used; the recording's controller name is `"custom"`): the duration of
/// `opts` on `sim` (normally [`scenario_sim`]), recorded the same way.
///
/// # Errors
/// A simulator error during the run.
pub fn run_with(
    mut sim: MultibodySim,
    ctrl: &mut dyn Controller,
    opts: &RunOptions,
) -> Result<Recording, SimError> {
    let polygons = support_polygons(&sim)?;
    let z0 = sim.com().z;
    let model = sim.model().clone();
    let progress = crate::progress::bar(
        (opts.duration * 100.0).round() as u64,
        "simulated (10 ms)",
        opts.progress,
    );
    let mut rec = Recorder {
        inner: ctrl,
        data: model.create_data(),
        model,
        omega: (balance_core::GRAVITY / z0).sqrt(),
        ticks: Vec::new(),
        progress,
    };
    let mut log = RunLog::default();
    let summary = run_loop(
        &mut sim,
        &mut rec,
        CONTROL_PERIOD,
        opts.duration,
        Some(&mut log),
    )?;
    rec.progress.finish_and_clear();
    Ok(Recording::new(
        summary,
        log,
        rec.ticks,
        polygons,
        sim.model().joint_names().map(str::to_owned).collect(),
        "custom".to_owned(),
    ))
}

/// The closed loop of [`run`] (same robot, controller, push, control
/// period) timed without recording anything: the runner's summary with its
/// wall and CPU real-time factors and the physics / controller split
/// (`balance-sim bench`).
///
/// # Errors
/// As [`run`].
pub fn bench(opts: &RunOptions) -> Result<RunSummary, SimError> {
    let mut sim = scenario_sim(opts)?;
    let mut ctrl = opts.controller.build(&sim)?;
    run_loop(&mut sim, ctrl.as_mut(), CONTROL_PERIOD, opts.duration, None)
}

/// The short summary printed by the CLI.
pub fn summary_text(r: &Recording, opts: &RunOptions, out: Option<&Path>) -> String {
    let mut s = String::new();
    let push = opts.push.as_ref().map_or("no push".to_owned(), push_text);
    let _ = writeln!(
        s,
        "controller {}, {}, {:.1} s simulated",
        r.controller, push, opts.duration
    );
    let _ = writeln!(
        s,
        "outcome: {} (lowest CoM {:.3} m)",
        if r.recovered() { "RECOVERED" } else { "FELL" },
        r.summary.min_com_height
    );
    let _ = writeln!(
        s,
        "peak CoP (net ZMP) excursion {:.1} mm; min CoP margin to BoS {:.1} mm",
        1e3 * r.peak_cop_excursion,
        1e3 * r.min_cop_margin
    );
    let _ = writeln!(
        s,
        "real-time factor {:.2} ({} physics steps of 1 ms, {} solver iteration(s), control at 1 kHz)",
        r.summary.real_time_factor, r.summary.steps, opts.solver_iterations
    );
    if let Some(o) = out {
        let _ = writeln!(s, "output folder {}", o.display());
    }
    s
}

/// `push J N s toward (dx, dy) at T s over D s on LINK`.
fn push_text(p: &Push) -> String {
    let j = p.total_impulse();
    let (n, d) = (j.xy().norm(), j.xy().normalize());
    let (what, duration) = match p.profile {
        crate::PushProfile::Force { duration, .. } => ("push", format!(" over {duration} s")),
        crate::PushProfile::Impulse { .. } => ("impulse", String::new()),
    };
    let at = match &p.at {
        PushPoint::Com => "the CoM".to_owned(),
        PushPoint::Link { link, .. } => link.clone(),
    };
    format!(
        "{what} {n:.3} N s toward ({:.2}, {:.2}) at {} s{duration} on {at}",
        d.x, d.y, p.start
    )
}

/// Writes the CSV log and the four SVG plots (ground plane, time series,
/// GRFs, joint torques) into `out` (created) as `<stem>.csv` and
/// `<stem>_<plot>.svg`; returns the files.
///
/// # Errors
/// An I/O or drawing error.
pub fn write_outputs(r: &Recording, out: &Path, stem: &str) -> Result<Vec<PathBuf>, SimError> {
    use crate::plot::multibody as plots;
    std::fs::create_dir_all(out).map_err(SimError::io(out))?;
    let mut files = Vec::new();
    let csv = out.join(format!("{stem}.csv"));
    r.log.write_csv(&csv)?;
    files.push(csv);
    let outcome = if r.recovered() { "recovered" } else { "fell" };
    let docs = [
        (
            "ground",
            plots::ground(
                r,
                &format!("{stem}: CoM, DCM, ZMP, support polygon ({outcome})"),
            )?,
        ),
        (
            "time",
            plots::time(r, &format!("{stem}: CoM, DCM, ZMP vs time ({outcome})"))?,
        ),
        (
            "grf",
            plots::grf(r, &format!("{stem}: ground reaction forces"))?,
        ),
        (
            "torques",
            plots::torques(r, &format!("{stem}: joint torques"))?,
        ),
    ];
    for (name, svg) in docs {
        let p = out.join(format!("{stem}_{name}.svg"));
        std::fs::write(&p, svg).map_err(SimError::io(&p))?;
        files.push(p);
    }
    Ok(files)
}
