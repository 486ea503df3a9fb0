//! `balance-sim`: command-line front of the simulators.
//!
//! `balance-sim demo` runs the bundled robot on the rapier multibody
//! simulator under the simple balance controller of Fig. 5.25 (5.128): it
//! stands, is pushed, recovers; prints a summary and writes a CSV log and
//! SVG plots. `balance-sim demo --reduced` (or `run reduced-demo`) runs
//! every wired stabilizer of sections 5.4-5.7 on the reduced models (HOAP-2
//! data set (5.17)). `balance-sim run <scenario>` runs one scenario
//! (multibody: stand, push-x, push-mx, push-y, push-my, demo; reduced: see
//! `list`); `balance-sim push-map` maps the largest survived push per
//! direction; `balance-sim bench` times the closed loop.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use balance_sim::SimError;
use balance_sim::multibody::{JointHold, MultibodySim, RunLog, run as run_loop};
use balance_sim::push_map::{self, PushMapSettings};
use balance_sim::push_recovery::{self, ControllerKind, RunOptions, Scenario};
use balance_sim::reduced::demo::{self, DemoOptions};
use balance_sim::reduced::scenario;
use clap::{Args, Parser, Subcommand};

/// Balance simulators: the bundled robot on rapier (multibody) and the
/// reduced models (LIP, IP, 3D LIP, point mass, LRWP).
#[derive(Parser, Debug)]
#[command(name = "balance-sim", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// The bundled robot under the simple balance controller of Fig. 5.25
    /// stands, is pushed along +x, recovers: prints a summary, writes a CSV
    /// log and SVG plots. With --reduced: the reduced-model demo (every
    /// stabilizer of sections 5.4-5.7, phase portraits of Figs. 5.5, 5.9
    /// A/B, 5.13).
    Demo {
        /// Run the reduced-model demo instead.
        #[arg(long)]
        reduced: bool,
        #[command(flatten)]
        args: RunArgs,
    },
    /// Run one scenario. Multibody: stand, push-x, push-mx, push-y, push-my,
    /// demo. Reduced models: reduced-demo (all of them) or a name from
    /// `balance-sim list`.
    Run {
        /// Scenario name, e.g. `push-x` or `icp-lip1d`.
        #[arg(value_parser = parse_target)]
        scenario: Target,
        #[command(flatten)]
        args: RunArgs,
    },
    /// Largest push impulse survived per horizontal direction (bisection)
    /// beside the bounds of the dynamic stability region (5.2) and of the
    /// region enlarged by angular momentum (5.62); writes push_map.csv and
    /// push_map.svg (polar plot).
    PushMap {
        /// Controller.
        #[arg(long, value_enum, default_value_t = ControllerKind::SimpleBalance)]
        controller: ControllerKind,
        /// Number of directions (evenly spaced from +x).
        #[arg(long, default_value_t = 8)]
        directions: usize,
        /// Largest impulse tried, in N s.
        #[arg(long, default_value_t = 6.0)]
        max_impulse: f64,
        /// Bisection halvings per direction.
        #[arg(long, default_value_t = 6)]
        bisections: usize,
        /// Simulated time per trial, in s (the push starts at 0.5 s).
        #[arg(long, default_value_t = 2.5)]
        duration: f64,
        /// Rapier solver iterations.
        #[arg(long, default_value_t = 1)]
        iterations: usize,
        /// Largest centroidal moment m_c^max of the (5.62) bound, in N m
        /// (Fig. 5.13's 2 N m).
        #[arg(long, default_value_t = push_map::DEFAULT_M_C_MAX)]
        m_c_max: f64,
        /// Worker threads (default: the available cores); results do not
        /// depend on it.
        #[arg(long)]
        threads: Option<usize>,
        /// Output folder.
        #[arg(long, default_value = "out/push-map")]
        out: PathBuf,
    },
    /// Times the closed loop (bundled robot, controller at 1 kHz, the demo's
    /// push) without logging: wall and CPU real-time factors per repeat,
    /// their median and worst, and the physics / controller split.
    Bench {
        /// Controller.
        #[arg(long, value_enum, default_value_t = ControllerKind::SimpleBalance)]
        controller: ControllerKind,
        /// Simulated time per repeat, in s.
        #[arg(long, default_value_t = 4.0)]
        duration: f64,
        /// Number of repeats.
        #[arg(long, default_value_t = 5)]
        repeats: usize,
        /// Push impulse in N s along +x (0 for none).
        #[arg(long, default_value_t = push_recovery::DEMO_IMPULSE)]
        impulse: f64,
        /// Rapier solver iterations.
        #[arg(long, default_value_t = 1)]
        iterations: usize,
        /// Time `balance-sim demo`'s run instead (recording ticks and the
        /// CSV log in memory, nothing written).
        #[arg(long)]
        with_log: bool,
    },
    /// List the scenarios of `balance-sim run`.
    List,
    /// The bundled robot standing on the rapier multibody simulator, held by
    /// the joint position servo: prints the statics check (sum of normal
    /// forces vs m g, net CoP vs CoM projection) and the cost per physics step.
    MultibodyStand {
        /// Simulated time, in s.
        #[arg(long, default_value_t = 2.0)]
        duration: f64,
        /// Rapier solver iterations.
        #[arg(long, default_value_t = 1)]
        iterations: usize,
        /// Write the CSV log to this file.
        #[arg(long)]
        csv: Option<PathBuf>,
    },
}

/// What `balance-sim run` runs.
#[derive(Debug, Clone)]
enum Target {
    /// A multibody scenario.
    Multibody(Scenario),
    /// Every reduced-model run.
    ReducedDemo,
    /// One reduced-model run.
    Reduced(String),
}

fn parse_target(s: &str) -> Result<Target, String> {
    if let Ok(sc) = Scenario::from_name(s) {
        return Ok(Target::Multibody(sc));
    }
    if s == "reduced-demo" {
        return Ok(Target::ReducedDemo);
    }
    let runs = demo::runs(&DemoOptions::default()).map_err(|e| e.chain())?;
    if runs.iter().any(|r| r.scenario.name == s) {
        return Ok(Target::Reduced(s.to_owned()));
    }
    let mut names: Vec<&str> = Scenario::ALL.iter().map(|s| s.name()).collect();
    names.push("reduced-demo");
    names.extend(runs.iter().map(|r| r.scenario.name.as_str()));
    Err(format!("expected one of {}", names.join(", ")))
}

/// The options of `demo` and `run`.
#[derive(Args, Debug)]
struct RunArgs {
    #[command(flatten)]
    common: CommonArgs,
    #[command(flatten)]
    multibody: MultibodyArgs,
    #[command(flatten)]
    reduced: ReducedArgs,
}

impl RunArgs {
    /// A multibody scenario into `--out` (default: out/demo for `demo`,
    /// out/multibody for the others).
    fn multibody(self, scenario: Scenario) -> Result<(), SimError> {
        let default = if scenario == Scenario::Demo {
            "out/demo"
        } else {
            "out/multibody"
        };
        let out = self.common.out.unwrap_or_else(|| default.into());
        multibody_run(scenario, &self.multibody, self.common.duration, &out)
    }

    /// The reduced-model runs (`only`: one of them) into `--out` (default
    /// out/demo).
    fn reduced(self, only: Option<&str>) -> Result<(), SimError> {
        let out = self.common.out.unwrap_or_else(|| "out/demo".into());
        reduced_run(&self.reduced.options(out, self.common.duration), only)
    }
}

/// Options of every run.
#[derive(Args, Debug)]
struct CommonArgs {
    /// Output folder (default: out/multibody for the multibody scenarios
    /// other than `demo`, out/demo otherwise).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Simulated time per run, in s (multibody and reduced).
    #[arg(long, default_value_t = 4.0)]
    duration: f64,
}

/// Options of the multibody runs.
#[derive(Args, Debug)]
struct MultibodyArgs {
    /// Multibody controller.
    #[arg(long, value_enum, default_value_t = ControllerKind::SimpleBalance)]
    controller: ControllerKind,
    /// Multibody push impulse in N s (force over 0.1 s at 0.5 s on the
    /// torso); default: the scenario's (the demo's 0.8 N s; the acceptance
    /// size of each push-* direction).
    #[arg(long, allow_negative_numbers = true)]
    impulse: Option<f64>,
    /// Rapier solver iterations (multibody).
    #[arg(long, default_value_t = 1)]
    iterations: usize,
}

/// Options of the reduced-model runs.
#[derive(Args, Debug)]
struct ReducedArgs {
    /// Reduced models: push size, velocity change in m/s (impulse M dv) along x (1D) or along --push-angle (2D).
    #[arg(long, default_value_t = 0.3, allow_negative_numbers = true)]
    push: f64,
    /// Push direction for the 2D plants, degrees from x.
    #[arg(long, default_value_t = 30.0, allow_negative_numbers = true)]
    push_angle: f64,
    /// Push with a force in N over --push-duration instead of a velocity impulse.
    #[arg(long, allow_negative_numbers = true)]
    push_force: Option<f64>,
    /// Duration of a force push, in s.
    #[arg(long, default_value_t = 0.1)]
    push_duration: f64,
    /// Time of the push, in s.
    #[arg(long, default_value_t = 0.5)]
    push_time: f64,
    /// GRF lag time constant T_p in s (5.32) between commanded and actual CoP (default: none).
    #[arg(long)]
    lag: Option<f64>,
    /// Control period, in s.
    #[arg(long, default_value_t = 0.001)]
    dt: f64,
    /// Largest physics (RK4) step, in s.
    #[arg(long, default_value_t = 0.0005)]
    physics_dt: f64,
    /// Use the nonlinear constant-length IP instead of the LIP for the 1D runs.
    #[arg(long)]
    nonlinear_ip: bool,
}

impl ReducedArgs {
    fn options(&self, out: PathBuf, duration: f64) -> DemoOptions {
        DemoOptions {
            out,
            push: self.push,
            push_angle: self.push_angle,
            push_force: self.push_force,
            push_duration: self.push_duration,
            push_time: self.push_time,
            duration,
            lag: self.lag,
            dt: self.dt,
            physics_dt: self.physics_dt,
            nonlinear_ip: self.nonlinear_ip,
        }
    }
}

/// A multibody scenario: run, write, print the summary.
fn multibody_run(
    scenario: Scenario,
    mb: &MultibodyArgs,
    duration: f64,
    out: &Path,
) -> Result<(), SimError> {
    let o = RunOptions {
        controller: mb.controller,
        duration,
        push: scenario.push(mb.impulse),
        solver_iterations: mb.iterations,
        progress: true,
    };
    let r = push_recovery::run(&o)?;
    let stem = format!("{}_{}", scenario.name(), mb.controller.name());
    let files = push_recovery::write_outputs(&r, out, &stem)?;
    print!("{}", push_recovery::summary_text(&r, &o, Some(out)));
    println!("wrote {} files", files.len());
    Ok(())
}

/// Reduced-model runs (`only`: one of them): run, write, print the table.
fn reduced_run(opts: &DemoOptions, only: Option<&str>) -> Result<(), SimError> {
    let report = demo::run_selected(opts, only)?;
    print!("{}", scenario::summary_table(&report.results));
    println!(
        "wrote {} files to {}",
        report.files.len(),
        report.out.display()
    );
    Ok(())
}

fn push_map_cmd(
    controller: ControllerKind,
    settings: &PushMapSettings,
    duration: f64,
    iterations: usize,
    out: &Path,
) -> Result<(), SimError> {
    let f = push_map::push_survival(controller, duration, iterations);
    let rows = push_map::push_map(f, settings, true)?;
    let files = push_map::write_push_map(&rows, controller.name(), out)?;
    print!("{}", push_map::push_map_csv(&rows));
    let k = push_map::finite_push_factor(push_map::hoap2_omega()?, push_recovery::PUSH_DURATION);
    println!(
        "bounds for impulsive pushes; for the {} s pushes applied both are {k:.3} times larger (LIP, CoP held at the boundary); (5.62) with m_c^max = {} N m",
        push_recovery::PUSH_DURATION,
        settings.m_c_max
    );
    println!("wrote {} and {}", files[0].display(), files[1].display());
    Ok(())
}

fn bench_cmd(
    controller: ControllerKind,
    duration: f64,
    repeats: usize,
    impulse: f64,
    iterations: usize,
    with_log: bool,
) -> Result<(), SimError> {
    let o = RunOptions {
        controller,
        duration,
        push: (impulse != 0.0).then(|| push_recovery::torso_push(impulse, balance_core::Vec2::x())),
        solver_iterations: iterations,
        progress: false,
    };
    println!(
        "closed loop: controller {}, {duration} s simulated, push {impulse} N s +x, 1 ms physics step, control 1 kHz, {iterations} solver iteration(s){}",
        controller.name(),
        if with_log { ", recording (demo)" } else { "" }
    );
    let repeats = repeats.max(1);
    let bar = indicatif::ProgressBar::with_draw_target(
        Some(repeats as u64),
        indicatif::ProgressDrawTarget::stderr(),
    );
    let (mut wall, mut cpu) = (Vec::new(), Vec::new());
    for i in 0..repeats {
        let s = if with_log {
            push_recovery::run(&o)?.summary
        } else {
            push_recovery::bench(&o)?
        };
        let steps = s.steps.max(1) as f64;
        bar.suspend(|| {
            println!(
                "  run {}: wall RTF {:.2}, CPU RTF {:.2}; per 1 ms: physics {:.1} us, observe+controller {:.1} us, total {:.1} us wall; {}",
                i + 1,
                s.real_time_factor,
                s.cpu_real_time_factor,
                1e6 * s.physics_time / steps,
                1e6 * s.controller_time / steps,
                1e6 * s.wall_time / steps,
                if s.fell { "FELL" } else { "recovered" }
            );
        });
        bar.inc(1);
        wall.push(s.real_time_factor);
        cpu.push(s.cpu_real_time_factor);
    }
    bar.finish_and_clear();
    let med = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        (
            v.get(v.len() / 2).copied().unwrap_or(f64::NAN),
            v.first().copied().unwrap_or(f64::NAN),
        )
    };
    let (wm, ww) = med(&mut wall);
    let (cm, cw) = med(&mut cpu);
    println!(
        "real-time factor: wall median {wm:.2} (worst {ww:.2}); CPU median {cm:.2} (worst {cw:.2})"
    );
    Ok(())
}

fn multibody_stand(duration: f64, iterations: usize, csv: Option<&Path>) -> Result<(), SimError> {
    let mut sim = MultibodySim::hoap2(|s| s.solver_iterations = iterations)?;
    let (q0, _) = sim.state()?;
    let mut hold = JointHold {
        q_ref: q0.rows(7, sim.num_joints()).into_owned(),
        kp: 300.0,
        kd: 10.0,
    };
    let mut log = RunLog::default();
    let s = run_loop(&mut sim, &mut hold, 0.001, duration, csv.map(|_| &mut log))?;
    let obs = sim.observe()?;
    let mg = sim.mass() * balance_core::GRAVITY;
    let com = sim.com();
    let zmp = obs.zmp.unwrap_or(com);
    println!(
        "solver iterations {iterations}, dt {} s: {} steps, {:.1} us/step, real-time factor {:.2}",
        sim.settings().dt,
        s.steps,
        1e6 * s.wall_time / s.steps.max(1) as f64,
        s.real_time_factor
    );
    println!(
        "normal force {:.4} N vs m g {:.4} N (rel. err {:.2e}); net CoP - CoM projection {:.2e} m; fell: {}",
        obs.normal_force,
        mg,
        (obs.normal_force - mg).abs() / mg,
        ((zmp.x - com.x).powi(2) + (zmp.y - com.y).powi(2)).sqrt(),
        s.fell
    );
    if let Some(p) = csv {
        log.write_csv(p)?;
        println!("wrote {}", p.display());
    }
    Ok(())
}

fn list() -> Result<(), SimError> {
    for s in Scenario::ALL {
        println!("{:<28} multibody: {}", s.name(), s.description());
    }
    println!("{:<28} reduced models: every run below", "reduced-demo");
    for r in demo::runs(&DemoOptions::default())? {
        println!("{:<28} {}", r.scenario.name, r.controller.name());
    }
    Ok(())
}

impl Command {
    fn run(self) -> Result<(), SimError> {
        match self {
            Command::Demo {
                reduced: false,
                args,
            } => args.multibody(Scenario::Demo),
            Command::Demo {
                reduced: true,
                args,
            } => args.reduced(None),
            Command::Run { scenario, args } => match scenario {
                Target::Multibody(s) => args.multibody(s),
                Target::ReducedDemo => args.reduced(None),
                Target::Reduced(name) => args.reduced(Some(&name)),
            },
            Command::PushMap {
                controller,
                directions,
                max_impulse,
                bisections,
                duration,
                iterations,
                m_c_max,
                threads,
                out,
            } => {
                let settings = PushMapSettings {
                    directions,
                    max_impulse,
                    bisections,
                    m_c_max,
                    threads: threads.unwrap_or_else(|| {
                        std::thread::available_parallelism().map_or(1, |n| n.get())
                    }),
                };
                push_map_cmd(controller, &settings, duration, iterations, &out)
            }
            Command::Bench {
                controller,
                duration,
                repeats,
                impulse,
                iterations,
                with_log,
            } => bench_cmd(controller, duration, repeats, impulse, iterations, with_log),
            Command::List => list(),
            Command::MultibodyStand {
                duration,
                iterations,
                csv,
            } => multibody_stand(duration, iterations, csv.as_deref()),
        }
    }
}

fn main() -> ExitCode {
    match Cli::parse().command.run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", e.chain());
            ExitCode::FAILURE
        }
    }
}
