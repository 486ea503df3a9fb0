//! The multibody demo: the bundled robot on the rapier simulator under a
//! whole-body controller (Fig. 5.25 by default), pushed; its recorded
//! trajectories (CoM, DCM, per-foot CoPs, net ZMP, GRFs, joint torques),
//! plots, summary, and the push map (largest survived impulse per direction
//! by bisection, beside the bound of the dynamic stability region (5.2)).

use crate::SimError;
use crate::multibody::{
    Command, Controller, JointHold, MultibodySim, Observation, Push, RunLog, RunSummary, run,
};
use crate::svg::{Axes, Document, Style};
use crate::wholebody::{Fig525, ZeroTorque};
use balance_core::math::ConvexPolygon;
use balance_core::model::{Data, Model};
use balance_core::robots::{HOAP2_FOOT_BOS, HOAP2_SOLE_FRAMES};
use balance_core::wholebody::SimpleBalanceSettings;
use balance_core::{Vec2, Vec3};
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

/// Push impulses (N s, direction) of the acceptance tests: about 70% of the
/// largest survived under [`ControllerKind::Fig525`] in +x, -x, +y, -y
/// (measured with `balance-sim push-map`, see the README).
/// Largest survived (`balance-sim push-map`: 6 halvings of [0, 6] N s,
/// 2.5 s runs, release build): +x 1.125, -x 0.75, +y 0.5625, -y 0.5625 N s
/// (bound (5.2): 2.41, 1.66, 3.13, 3.13 N s).
pub const ACCEPTANCE_IMPULSES: [(f64, [f64; 2]); 4] = [
    (0.8, [1.0, 0.0]),
    (0.5, [-1.0, 0.0]),
    (0.4, [0.0, 1.0]),
    (0.4, [0.0, -1.0]),
];

/// Which controller drives the robot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ControllerKind {
    /// Fig. 5.25 (5.128) with the chapter's gains (`k_X = 300`,
    /// `D_omega = 50` as the (5.106) velocity gain, the default of
    /// [`SimpleBalanceSettings`]).
    Fig525,
    /// Joint position servo holding the initial posture (kp 300, kd 10).
    JointHold,
    /// Zero joint torque (controller switched off).
    Off,
}

impl ControllerKind {
    /// Parses `fig525`, `hold`, `off`.
    pub fn parse(s: &str) -> Result<Self, SimError> {
        match s {
            "fig525" | "fig5.25" | "wholebody" => Ok(Self::Fig525),
            "hold" | "joint-hold" => Ok(Self::JointHold),
            "off" | "zero" => Ok(Self::Off),
            _ => Err(SimError::Setting(format!(
                "controller {s:?}: expected fig525, hold or off"
            ))),
        }
    }

    /// Short name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Fig525 => "fig525",
            Self::JointHold => "hold",
            Self::Off => "off",
        }
    }

    /// Builds the controller for `sim` at its current (initial) state.
    pub fn build(self, sim: &MultibodySim) -> Result<Box<dyn Controller>, SimError> {
        let (q0, _) = sim.state()?;
        Ok(match self {
            Self::Fig525 => {
                let s = SimpleBalanceSettings::<2>::default();
                let mu = sim.settings().contacts.first().map_or(1.0, |c| c.friction);
                Box::new(Fig525::new(sim.model(), q0.as_slice(), mu, s)?)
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

/// The multibody scenarios of `balance-sim run`.
pub const SCENARIOS: [(&str, &str); 6] = [
    ("stand", "stand still, no push"),
    ("push-x", "push along +x (forward)"),
    ("push-mx", "push along -x (backward)"),
    ("push-y", "push along +y (left)"),
    ("push-my", "push along -y (right)"),
    ("demo", "push along +x of the demo's size"),
];

/// Push direction (unit, world horizontal) of a named scenario; `None` for
/// `stand`; error for an unknown name.
pub fn scenario_direction(name: &str) -> Result<Option<Vec2>, SimError> {
    Ok(match name {
        "stand" => None,
        "push-x" | "demo" => Some(Vec2::x()),
        "push-mx" => Some(-Vec2::x()),
        "push-y" => Some(Vec2::y()),
        "push-my" => Some(-Vec2::y()),
        _ => {
            return Err(SimError::Setting(format!(
                "unknown multibody scenario {name:?}"
            )));
        }
    })
}

/// One multibody run.
#[derive(Debug, Clone)]
pub struct MbOptions {
    /// Controller.
    pub controller: ControllerKind,
    /// Simulated time (s).
    pub duration: f64,
    /// Push: impulse (N s) and horizontal direction (unit), `None` for none.
    pub push: Option<(f64, Vec2)>,
    /// Rapier solver iterations.
    pub solver_iterations: usize,
    /// Progress on stderr.
    pub progress: bool,
}

/// One recorded control tick (world frame, m, N, N m).
#[derive(Debug, Clone, PartialEq)]
pub struct MbRow {
    /// Time (s).
    pub t: f64,
    /// CoM.
    pub com: Vec3,
    /// DCM `r_C + rdot_C / omega` with `omega = sqrt(g / z_c0)`.
    pub dcm: Vec3,
    /// Net ZMP (NaN if no contact).
    pub zmp: Vec2,
    /// Per-foot CoP (NaN if unloaded).
    pub foot_cop: [Vec2; 2],
    /// Per-foot force.
    pub foot_force: [Vec3; 2],
    /// Applied joint torques of the previous period.
    pub tau: Vec<f64>,
}

/// Result of one multibody run.
#[derive(Debug, Clone)]
pub struct MbResult {
    /// Runner summary (real-time factor, fall flag).
    pub summary: RunSummary,
    /// Full CSV log of the runner.
    pub log: RunLog,
    /// Recorded rows.
    pub rows: Vec<MbRow>,
    /// Support polygon (convex hull of both soles, world, m).
    pub support: ConvexPolygon,
    /// Each sole's polygon (world, m).
    pub feet: [ConvexPolygon; 2],
    /// Largest horizontal distance of the net ZMP from the initial CoM
    /// ground projection (m), the ZMP of the static equilibrium (the first
    /// measured ZMP is itself part of the contact-settling transient).
    pub peak_cop_excursion: f64,
    /// Smallest signed distance (m, positive inside) of the net ZMP to the
    /// support polygon and of each foot's CoP to its foot polygon, over the
    /// loaded ticks.
    pub min_cop_margin: f64,
    /// Joint names.
    pub joint_names: Vec<String>,
    /// Controller name (from [`MbOptions::controller`]; callers of
    /// [`run_mb_with`] may rename it).
    pub controller: String,
}

impl MbResult {
    /// Recovered: did not fall.
    pub fn recovered(&self) -> bool {
        !self.summary.fell
    }
}

/// Convex hull (monotone chain) of points.
fn hull(points: &[Vec2]) -> Result<ConvexPolygon, SimError> {
    let mut p: Vec<Vec2> = points.to_vec();
    p.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    let cross = |o: &Vec2, a: &Vec2, b: &Vec2| (a - o).perp(&(b - o));
    let mut h: Vec<Vec2> = Vec::new();
    for pass in 0..2 {
        let start = h.len();
        let iter: Box<dyn Iterator<Item = &Vec2>> = if pass == 0 {
            Box::new(p.iter())
        } else {
            Box::new(p.iter().rev())
        };
        for q in iter {
            while h.len() >= start + 2 {
                let n = h.len();
                match (h.get(n - 2), h.get(n - 1)) {
                    (Some(a), Some(b)) if cross(a, b, q) <= 1e-15 => {
                        h.pop();
                    }
                    _ => break,
                }
            }
            h.push(*q);
        }
        h.pop();
    }
    Ok(ConvexPolygon::from_vertices(&h).map_err(balance_core::Error::Polygon)?)
}

/// The soles' polygons and their convex hull at the simulation's current
/// state (world, m).
pub fn support_polygons(
    sim: &MultibodySim,
) -> Result<([ConvexPolygon; 2], ConvexPolygon), SimError> {
    let [x0, x1, y0, y1] = HOAP2_FOOT_BOS;
    let mut feet =
        [ConvexPolygon::rectangle(x0, x1, y0, y1).map_err(balance_core::Error::Polygon)?; 2];
    let mut all = Vec::new();
    for (f, name) in feet.iter_mut().zip(HOAP2_SOLE_FRAMES) {
        let id = sim
            .model()
            .frame_id(name)
            .ok_or_else(|| SimError::Setting(format!("frame {name}")))?;
        let (r, p) = sim
            .frame_placement(id)
            .ok_or_else(|| SimError::Setting(format!("frame {name}")))?;
        let v: Vec<Vec2> = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
            .iter()
            .map(|&(x, y)| {
                let w = p + r * Vec3::new(x, y, 0.0);
                Vec2::new(w.x, w.y)
            })
            .collect();
        *f = ConvexPolygon::from_vertices(&v).map_err(balance_core::Error::Polygon)?;
        all.extend(v);
    }
    Ok((feet, hull(&all)?))
}

/// Records rows and prints progress around any controller.
struct Recorder<'a> {
    inner: &'a mut dyn Controller,
    model: Model,
    data: Data,
    omega: f64,
    rows: Vec<MbRow>,
    duration: f64,
    progress: bool,
    next_report: f64,
}

impl Controller for Recorder<'_> {
    fn step(&mut self, obs: &Observation, cmd: &mut Command) {
        self.inner.step(obs, cmd);
        let nan2 = Vec2::repeat(f64::NAN);
        // The controller's own CoM state (same observation) when it has one.
        let cv = self.inner.com_state().or_else(|| {
            balance_core::model::center_of_mass_velocity(
                &self.model,
                &mut self.data,
                obs.q.as_slice(),
                obs.v.as_slice(),
            )
            .ok()
            .copied()
            .map(|v| (self.data.com, v))
        });
        let (com, dcm) = match cv {
            Some((c, v)) => (c, c + v / self.omega),
            None => (Vec3::repeat(f64::NAN), Vec3::repeat(f64::NAN)),
        };
        let xy = |p: Option<Vec3>| p.map_or(nan2, |p| Vec2::new(p.x, p.y));
        let foot = |k: usize| obs.contacts.get(k);
        self.rows.push(MbRow {
            t: obs.time,
            com,
            dcm,
            zmp: xy(obs.zmp),
            foot_cop: [
                xy(foot(0).and_then(|c| c.cop)),
                xy(foot(1).and_then(|c| c.cop)),
            ],
            foot_force: [
                foot(0).map_or(Vec3::zeros(), |c| c.force),
                foot(1).map_or(Vec3::zeros(), |c| c.force),
            ],
            tau: obs.tau.iter().copied().collect(),
        });
        if self.progress && obs.time >= self.next_report {
            eprint!("\r  simulated {:.1} / {:.1} s", obs.time, self.duration);
            self.next_report += 1.0;
        }
    }
}

/// The bundled robot standing, with the push of `opts` scheduled: the
/// simulation [`run_mb`] runs.
pub fn scenario_sim(opts: &MbOptions) -> Result<MultibodySim, SimError> {
    scenario_sim_with(opts, |_| {})
}

/// [`scenario_sim`] with the simulator settings changed by `edit` (after
/// `opts.solver_iterations` is applied), e.g. for A/B timings.
pub fn scenario_sim_with(
    opts: &MbOptions,
    edit: impl FnOnce(&mut crate::multibody::MultibodySettings),
) -> Result<MultibodySim, SimError> {
    let mut sim = MultibodySim::hoap2(|s| {
        s.solver_iterations = opts.solver_iterations;
        edit(s);
    })?;
    if let Some((j, d)) = opts.push {
        let f = d * (j / PUSH_DURATION);
        sim.schedule_push(Push {
            start: PUSH_TIME,
            duration: PUSH_DURATION,
            link: PUSH_LINK.into(),
            point: Vec3::zeros(),
            force: Vec3::new(f.x, f.y, 0.0),
        })?;
    }
    Ok(sim)
}

/// Runs one multibody scenario on the bundled robot.
pub fn run_mb(opts: &MbOptions) -> Result<MbResult, SimError> {
    let sim = scenario_sim(opts)?;
    let mut ctrl = opts.controller.build(&sim)?;
    run_mb_with(sim, ctrl.as_mut(), opts)
}

/// [`run_mb`] with a controller of the caller's (`opts.controller` is not
/// used): the scenario of `opts` (duration, push) on `sim` (normally
/// [`scenario_sim`]), recorded the same way.
pub fn run_mb_with(
    mut sim: MultibodySim,
    ctrl: &mut dyn Controller,
    opts: &MbOptions,
) -> Result<MbResult, SimError> {
    let (feet, support) = support_polygons(&sim)?;
    let z0 = sim.com().z;
    let model = sim.model().clone();
    let mut rec = Recorder {
        inner: ctrl,
        data: model.create_data(),
        model,
        omega: (balance_core::GRAVITY / z0).sqrt(),
        rows: Vec::new(),
        duration: opts.duration,
        progress: opts.progress && opts.duration > 3.0,
        next_report: 1.0,
    };
    let mut log = RunLog::default();
    let summary = run(
        &mut sim,
        &mut rec,
        CONTROL_PERIOD,
        opts.duration,
        Some(&mut log),
    )?;
    if rec.progress {
        eprintln!();
    }
    let rows = rec.rows;
    let z_ref = rows
        .first()
        .map_or_else(Vec2::zeros, |r| Vec2::new(r.com.x, r.com.y));
    let mut peak: f64 = 0.0;
    let mut margin = f64::INFINITY;
    for r in &rows {
        if r.zmp.iter().all(|x| x.is_finite()) {
            peak = peak.max((r.zmp - z_ref).norm());
            margin = margin.min(support.signed_distance(&r.zmp));
        }
        for (c, f) in r.foot_cop.iter().zip(&feet) {
            if c.iter().all(|x| x.is_finite()) {
                margin = margin.min(f.signed_distance(c));
            }
        }
    }
    Ok(MbResult {
        summary,
        log,
        rows,
        support,
        feet,
        peak_cop_excursion: peak,
        min_cop_margin: margin,
        joint_names: sim.model().joint_names().map(str::to_owned).collect(),
        controller: opts.controller.name().to_owned(),
    })
}

/// The closed loop of [`run_mb`] (same robot, controller, push, control
/// period) timed without recording anything: the runner's summary with its
/// wall and CPU real-time factors and the physics / controller split
/// (`balance-sim bench`).
pub fn bench_mb(opts: &MbOptions) -> Result<RunSummary, SimError> {
    bench_mb_with(opts, |_| {})
}

/// [`bench_mb`] with the simulator settings changed by `edit`.
pub fn bench_mb_with(
    opts: &MbOptions,
    edit: impl FnOnce(&mut crate::multibody::MultibodySettings),
) -> Result<RunSummary, SimError> {
    let mut sim = scenario_sim_with(opts, edit)?;
    let mut ctrl = opts.controller.build(&sim)?;
    run(&mut sim, ctrl.as_mut(), CONTROL_PERIOD, opts.duration, None)
}

/// The short summary printed by the CLI.
pub fn summary_text(r: &MbResult, opts: &MbOptions, out: Option<&Path>) -> String {
    let mut s = String::new();
    let push = opts.push.map_or("no push".to_owned(), |(j, d)| {
        format!(
            "push {j:.3} N s toward ({:.2}, {:.2}) at {PUSH_TIME} s over {PUSH_DURATION} s on {PUSH_LINK}",
            d.x, d.y
        )
    });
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

fn series(rows: &[MbRow], f: impl Fn(&MbRow) -> f64) -> Vec<(f64, f64)> {
    rows.iter()
        .map(|r| (r.t, f(r)))
        .filter(|p| p.1.is_finite())
        .collect()
}

fn range(pts: impl Iterator<Item = f64>, pad: f64) -> (f64, f64) {
    let (lo, hi) = pts
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
    if lo.is_finite() && hi > lo {
        let p = pad * (hi - lo);
        (lo - p, hi + p)
    } else if lo.is_finite() {
        (lo - 1.0, lo + 1.0)
    } else {
        (0.0, 1.0)
    }
}

/// A named, coloured polyline.
type Series<'a> = (&'a str, &'a str, Vec<(f64, f64)>);

const COLORS: [&str; 8] = [
    "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf",
];

/// Ground-plane plot: support polygon, feet, CoM, DCM and net ZMP paths.
pub fn plot_ground(r: &MbResult, title: &str) -> Document {
    let mut doc = Document::new(620.0, 560.0);
    doc.text(310.0, 22.0, 15.0, "middle", title);
    let v = r.support.vertices();
    let xr = range(v.iter().map(|p| p.x), 0.25);
    let yr = range(v.iter().map(|p| p.y), 0.25);
    let mut ax =
        Axes::new((80.0, 50.0, 500.0, 450.0), xr, yr).labels("ground plane", "x (m)", "y (m)");
    let poly = |p: &ConvexPolygon| -> Vec<(f64, f64)> {
        p.vertices().iter().map(|q| (q.x, q.y)).collect()
    };
    ax.polygon(&poly(&r.support), &Style::filled("#cccccc", 0.4));
    for f in &r.feet {
        ax.polygon(&poly(f), &Style::line("#555555", 1.0));
    }
    let clip = |p: (f64, f64)| (p.0.clamp(xr.0, xr.1), p.1.clamp(yr.0, yr.1));
    let path = |f: &dyn Fn(&MbRow) -> (f64, f64)| -> Vec<(f64, f64)> {
        r.rows
            .iter()
            .map(f)
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .map(clip)
            .collect()
    };
    let items: [Series<'_>; 3] = [
        ("CoM", COLORS[0], path(&|w| (w.com.x, w.com.y))),
        ("DCM", COLORS[1], path(&|w| (w.dcm.x, w.dcm.y))),
        ("net ZMP", COLORS[2], path(&|w| (w.zmp.x, w.zmp.y))),
    ];
    for (name, c, pts) in items {
        let st = Style::line(c, 1.4);
        ax.polyline(&pts, &st);
        ax.legend(name, &st);
    }
    doc.add(ax);
    doc
}

/// Time plots: CoM, DCM and ZMP in x and y with the support interval, and
/// the CoM height.
pub fn plot_time(r: &MbResult, title: &str) -> Document {
    let mut doc = Document::new(1060.0, 420.0);
    doc.text(530.0, 22.0, 15.0, "middle", title);
    let t_end = r.rows.last().map_or(1.0, |w| w.t).max(1e-3);
    let v = r.support.vertices();
    for i in 0..2 {
        let name = if i == 0 { "x" } else { "y" };
        let lo = v.iter().map(|p| p[i]).fold(f64::INFINITY, f64::min);
        let hi = v.iter().map(|p| p[i]).fold(f64::NEG_INFINITY, f64::max);
        let yr = range([lo, hi].into_iter(), 0.4);
        let mut ax = Axes::new(
            (80.0 + 510.0 * i as f64, 50.0, 430.0, 300.0),
            (0.0, t_end),
            yr,
        )
        .labels(&format!("{name} vs time"), "t (s)", &format!("{name} (m)"));
        ax.hband(lo, hi, &Style::filled("#cccccc", 0.4));
        let clip = |p: (f64, f64)| (p.0, p.1.clamp(yr.0, yr.1));
        let items: [Series<'_>; 3] = [
            ("CoM", COLORS[0], series(&r.rows, |w| w.com[i])),
            ("DCM", COLORS[1], series(&r.rows, |w| w.dcm[i])),
            ("net ZMP", COLORS[2], series(&r.rows, |w| w.zmp[i])),
        ];
        for (n, c, pts) in items {
            let st = Style::line(c, 1.3);
            let pts: Vec<_> = pts.into_iter().map(clip).collect();
            ax.polyline(&pts, &st);
            ax.legend(n, &st);
        }
        doc.add(ax);
    }
    doc
}

/// Per-foot ground reaction forces vs time.
pub fn plot_grf(r: &MbResult, title: &str) -> Document {
    let mut doc = Document::new(620.0, 420.0);
    doc.text(310.0, 22.0, 15.0, "middle", title);
    let t_end = r.rows.last().map_or(1.0, |w| w.t).max(1e-3);
    let all = r
        .rows
        .iter()
        .flat_map(|w| w.foot_force.iter().flat_map(|f| f.iter().copied()));
    let mut ax = Axes::new((80.0, 50.0, 500.0, 300.0), (0.0, t_end), range(all, 0.1)).labels(
        "per-foot GRF",
        "t (s)",
        "force (N)",
    );
    for k in 0..2 {
        let foot = if k == 0 { "left" } else { "right" };
        for (i, c) in ["x", "y", "z"].iter().enumerate() {
            let st = if k == 0 {
                Style::line(COLORS[i], 1.2)
            } else {
                Style::dashed(COLORS[i], 1.2)
            };
            ax.polyline(&series(&r.rows, |w| w.foot_force[k][i]), &st);
            ax.legend(&format!("{foot} f{c}"), &st);
        }
    }
    doc.add(ax);
    doc
}

/// Joint torques vs time (the leg joints and the largest others).
pub fn plot_torques(r: &MbResult, title: &str) -> Document {
    let mut doc = Document::new(620.0, 420.0);
    doc.text(310.0, 22.0, 15.0, "middle", title);
    let t_end = r.rows.last().map_or(1.0, |w| w.t).max(1e-3);
    let n = r.joint_names.len();
    // The 8 joints with the largest peak torque.
    let mut peaks: Vec<(usize, f64)> = (0..n)
        .map(|k| {
            let p = r
                .rows
                .iter()
                .filter_map(|w| w.tau.get(k))
                .fold(0.0f64, |a, t| a.max(t.abs()));
            (k, p)
        })
        .collect();
    peaks.sort_by(|a, b| b.1.total_cmp(&a.1));
    peaks.truncate(8);
    let all = peaks
        .iter()
        .flat_map(|(k, _)| r.rows.iter().filter_map(move |w| w.tau.get(*k).copied()));
    let mut ax = Axes::new((80.0, 50.0, 500.0, 300.0), (0.0, t_end), range(all, 0.1)).labels(
        "joint torques (8 largest)",
        "t (s)",
        "torque (N m)",
    );
    for (i, (k, _)) in peaks.iter().enumerate() {
        let st = Style::line(COLORS.get(i).copied().unwrap_or("#000000"), 1.1);
        ax.polyline(
            &series(&r.rows, |w| w.tau.get(*k).copied().unwrap_or(f64::NAN)),
            &st,
        );
        ax.legend(r.joint_names.get(*k).map_or("?", String::as_str), &st);
    }
    doc.add(ax);
    doc
}

/// Writes the CSV log and the four SVG plots into `out`; returns the files.
pub fn write_outputs(r: &MbResult, out: &Path, stem: &str) -> Result<Vec<PathBuf>, SimError> {
    std::fs::create_dir_all(out).map_err(|e| SimError::Io(out.display().to_string(), e))?;
    let mut files = Vec::new();
    let csv = out.join(format!("{stem}.csv"));
    r.log.write_csv(&csv)?;
    files.push(csv);
    let outcome = if r.recovered() { "recovered" } else { "fell" };
    let docs = [
        (
            "ground",
            plot_ground(
                r,
                &format!("{stem}: CoM, DCM, ZMP, support polygon ({outcome})"),
            ),
        ),
        (
            "time",
            plot_time(r, &format!("{stem}: CoM, DCM, ZMP vs time ({outcome})")),
        ),
        (
            "grf",
            plot_grf(r, &format!("{stem}: ground reaction forces")),
        ),
        (
            "torques",
            plot_torques(r, &format!("{stem}: joint torques")),
        ),
    ];
    for (name, d) in docs {
        let p = out.join(format!("{stem}_{name}.svg"));
        std::fs::write(&p, d.render()).map_err(|e| SimError::Io(p.display().to_string(), e))?;
        files.push(p);
    }
    Ok(files)
}

/// Largest impulse `J` in `[0, j_max]` for which `survives(J)` holds, by
/// bisection (`iterations` halvings) assuming survival is monotone in `J`.
/// Returns `(survived, failed)`: the bracket after the last halving
/// (`failed = j_max` and no bisection if `j_max` survives).
pub fn bisect_push<F>(
    mut survives: F,
    j_max: f64,
    iterations: usize,
) -> Result<(f64, f64), SimError>
where
    F: FnMut(f64) -> Result<bool, SimError>,
{
    if survives(j_max)? {
        return Ok((j_max, j_max));
    }
    let (mut lo, mut hi) = (0.0, j_max);
    for _ in 0..iterations {
        let mid = 0.5 * (lo + hi);
        if survives(mid)? {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok((lo, hi))
}

/// Survival test of one push for the push map: run the controller for
/// `duration` with a push of impulse `j` toward `dir`.
pub fn push_survival(
    controller: ControllerKind,
    duration: f64,
    solver_iterations: usize,
) -> impl Fn(f64, Vec2) -> Result<bool, SimError> + Sync {
    move |j, dir| {
        // Unrecorded (as `balance-sim bench`): only the fall flag is needed.
        let s = bench_mb(&MbOptions {
            controller,
            duration,
            push: Some((j, dir)),
            solver_iterations,
            progress: false,
        })?;
        Ok(!s.fell)
    }
}

/// Largest centroidal moment `m_c^max` (N m) of the (5.62) bound by
/// default: the value of Fig. 5.13 for this robot class (data set (5.17)).
pub const DEFAULT_M_C_MAX: f64 = 2.0;

/// One direction of the push map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PushMapRow {
    /// Direction angle from +x (rad).
    pub angle: f64,
    /// Largest survived impulse found (N s).
    pub survived: f64,
    /// Smallest failed impulse found (N s).
    pub failed: f64,
    /// Bound of the dynamic stability region (5.2): `M omega s` with `s` the
    /// distance from the initial xCoM to the support polygon's boundary along
    /// the direction (N s), for an impulsive push.
    pub bound: f64,
    /// Bound of the region (5.62) enlarged by centroidal moments up to
    /// [`PushMapSettings::m_c_max`] per axis (`x_RW^max = m_c^max / (M g)`,
    /// `balance_core::stability::region::lrwp_region_2d`): `M omega s'`
    /// with `s'` the distance to that region's boundary (N s). The bound for
    /// a controller that can use angular momentum (a reaction-wheel-like
    /// moment sustained until the xCoM is back inside the BoS); the Fig. 5.25
    /// controller only damps the angular velocity, so (5.2) is its bound.
    pub bound_am: f64,
}

/// The theoretical bounds of one direction, `(bound (5.2), bound (5.62))`
/// (N s, impulsive push) from the initial state of the bundled robot; see
/// [`PushMapRow`].
pub fn push_bounds(angle: f64, m_c_max: f64) -> Result<(f64, f64), SimError> {
    use balance_core::stability::{margin, points, region};
    let sim = MultibodySim::hoap2(|_| {})?;
    let (_, support) = support_polygons(&sim)?;
    let c = sim.com();
    let omega = points::omega_lip(c.z, balance_core::GRAVITY)?;
    let dir = Vec2::new(angle.cos(), angle.sin());
    let x = Vec2::new(c.x, c.y);
    let m = sim.mass();
    let s = margin::margin_2d_along(&support, &x, &dir)?;
    let enlarged = region::lrwp_region_2d(&support, m_c_max, m, balance_core::GRAVITY)?;
    let s_am = margin::margin_2d_along(&enlarged, &x, &dir)?;
    Ok((
        margin::min_destabilizing_impulse(m, omega, s)?,
        margin::min_destabilizing_impulse(m, omega, s_am)?,
    ))
}

/// The theoretical bound (5.2) per direction: `M omega margin_2d_along`
/// from the initial state of the bundled robot (N s).
pub fn push_bound(angle: f64) -> Result<f64, SimError> {
    Ok(push_bounds(angle, 0.0)?.0)
}

/// How much larger an impulse `J = F T` spread as a constant force over `T`
/// can be than an impulsive one for the LIP with the CoP held at the BoS
/// boundary: from the xCoM dynamics (5.8) with the force, the xCoM stays
/// inside iff `J <= M omega s * omega T / (1 - exp(-omega T))`. This factor
/// (`> 1`, 1.33 for the push map's 0.1 s pushes on this robot) multiplies
/// both bounds of [`PushMapRow`] for the pushes actually applied.
pub fn finite_push_factor(omega: f64, duration: f64) -> f64 {
    let x = omega * duration;
    if x > 1e-9 {
        x / (1.0 - (-x).exp())
    } else {
        1.0
    }
}

/// `omega = sqrt(g / z_C)` of the bundled robot standing (1/s).
pub fn hoap2_omega() -> Result<f64, SimError> {
    let sim = MultibodySim::hoap2(|_| {})?;
    Ok(balance_core::stability::points::omega_lip(
        sim.com().z,
        balance_core::GRAVITY,
    )?)
}

/// Settings of [`push_map`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PushMapSettings {
    /// Number of directions, evenly spaced from +x (>= 1).
    pub directions: usize,
    /// Largest impulse tried (N s).
    pub max_impulse: f64,
    /// Bisection halvings per direction: the bracket ends
    /// `max_impulse / 2^bisections` wide.
    pub bisections: usize,
    /// `m_c^max` of the (5.62) bound (N m). Default [`DEFAULT_M_C_MAX`].
    pub m_c_max: f64,
    /// Worker threads (directions run in parallel; results do not depend
    /// on it). Default 1.
    pub threads: usize,
}

impl Default for PushMapSettings {
    fn default() -> Self {
        Self {
            directions: 8,
            max_impulse: 6.0,
            bisections: 6,
            m_c_max: DEFAULT_M_C_MAX,
            threads: 1,
        }
    }
}

/// The push map: for each direction, bisection of the survived impulse with
/// `survives(j, dir)` up to `max_impulse`, beside the bounds (5.2) and (5.62).
pub fn push_map<F>(
    survives: F,
    settings: &PushMapSettings,
    progress: bool,
) -> Result<Vec<PushMapRow>, SimError>
where
    F: Fn(f64, Vec2) -> Result<bool, SimError> + Sync,
{
    let n = settings.directions;
    if n == 0 || !(settings.max_impulse > 0.0 && settings.max_impulse.is_finite()) {
        return Err(SimError::Setting(
            "push map: directions >= 1 and max_impulse > 0".into(),
        ));
    }
    if !(settings.m_c_max >= 0.0 && settings.m_c_max.is_finite()) {
        return Err(SimError::Setting("push map: m_c_max must be >= 0".into()));
    }
    let one = |i: usize| -> Result<PushMapRow, SimError> {
        let angle = std::f64::consts::TAU * i as f64 / n as f64;
        let dir = Vec2::new(angle.cos(), angle.sin());
        let (survived, failed) = bisect_push(
            |j| survives(j, dir),
            settings.max_impulse,
            settings.bisections,
        )?;
        let (bound, bound_am) = push_bounds(angle, settings.m_c_max)?;
        if progress {
            eprint!("\r  direction {} of {n} done", i + 1);
        }
        Ok(PushMapRow {
            angle,
            survived,
            failed,
            bound,
            bound_am,
        })
    };
    let threads = settings.threads.clamp(1, n);
    let mut rows: Vec<Option<Result<PushMapRow, SimError>>> = (0..n).map(|_| None).collect();
    std::thread::scope(|sc| {
        let handles: Vec<_> = (0..threads)
            .map(|w| {
                let one = &one;
                sc.spawn(move || {
                    (w..n)
                        .step_by(threads)
                        .map(|i| (i, one(i)))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        for h in handles {
            match h.join() {
                Ok(v) => {
                    for (i, r) in v {
                        if let Some(slot) = rows.get_mut(i) {
                            *slot = Some(r);
                        }
                    }
                }
                Err(_) => {
                    if let Some(slot) = rows.iter_mut().find(|s| s.is_none()) {
                        *slot = Some(Err(SimError::Setting("push map worker panicked".into())));
                    }
                }
            }
        }
    });
    if progress {
        eprintln!();
    }
    rows.into_iter()
        .map(|r| r.unwrap_or_else(|| Err(SimError::Setting("push map: missing direction".into()))))
        .collect()
}

/// The push map as CSV: angle, bisection bracket, the bounds (5.2) and
/// (5.62) for impulsive pushes (N s).
pub fn push_map_csv(rows: &[PushMapRow]) -> String {
    let mut s = String::from("angle_deg,survived_Ns,failed_Ns,bound_5_2_Ns,bound_5_62_Ns\n");
    for r in rows {
        let _ = writeln!(
            s,
            "{:.3},{:.6},{:.6},{:.6},{:.6}",
            r.angle.to_degrees(),
            r.survived,
            r.failed,
            r.bound,
            r.bound_am
        );
    }
    s
}

/// Polar plot of the push map: survived impulse and the bounds (5.2) and
/// (5.62) vs direction, drawn as closed curves in the impulse plane (N s).
pub fn push_map_plot(rows: &[PushMapRow], title: &str) -> Document {
    let mut doc = Document::new(600.0, 580.0);
    doc.text(300.0, 22.0, 15.0, "middle", title);
    let m = rows
        .iter()
        .map(|r| r.survived.max(r.bound).max(r.failed).max(r.bound_am))
        .fold(1e-3, f64::max)
        * 1.15;
    let mut ax = Axes::new((80.0, 50.0, 460.0, 460.0), (-m, m), (-m, m)).labels(
        "push map (impulse toward direction)",
        "J_x (N s)",
        "J_y (N s)",
    );
    let curve = |f: &dyn Fn(&PushMapRow) -> f64| -> Vec<(f64, f64)> {
        let mut v: Vec<(f64, f64)> = rows
            .iter()
            .map(|r| (f(r) * r.angle.cos(), f(r) * r.angle.sin()))
            .collect();
        if let Some(p) = v.first().copied() {
            v.push(p);
        }
        v
    };
    let s1 = Style::line(COLORS[0], 1.8);
    ax.polyline(&curve(&|r| r.survived), &s1);
    ax.legend("largest survived", &s1);
    let s2 = Style::dashed(COLORS[1], 1.5);
    ax.polyline(&curve(&|r| r.bound), &s2);
    ax.legend("bound (5.2): M omega s", &s2);
    let s3 = Style::dashed(COLORS[2], 1.3);
    ax.polyline(&curve(&|r| r.bound_am), &s3);
    ax.legend("bound (5.62), angular momentum", &s3);
    for r in rows {
        ax.marker(
            (r.survived * r.angle.cos(), r.survived * r.angle.sin()),
            3.0,
            COLORS[0],
        );
    }
    doc.add(ax);
    doc
}
