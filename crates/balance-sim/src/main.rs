//! `balance-sim`: command-line front of the simulators.
//!
//! `balance-sim demo` runs the bundled robot on the rapier multibody
//! simulator under the torque controller of Fig. 5.25 (5.128): it stands, is
//! pushed, recovers; prints a summary and writes a CSV log and SVG plots.
//! `balance-sim demo --reduced` (or `run reduced-demo`) runs every wired
//! stabilizer of sections 5.4-5.7 on the reduced models (HOAP-2 data set
//! (5.17)). `balance-sim run <scenario>` runs one scenario (multibody:
//! stand, push-x, push-mx, push-y, push-my; reduced: see `list`);
//! `balance-sim push-map` maps the largest survived push per direction.

use std::path::PathBuf;
use std::process::ExitCode;

use balance_sim::demo::{self, DemoOptions};
use balance_sim::mbdemo::{self, ControllerKind, MbOptions};
use balance_sim::scenario;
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
    /// The bundled robot under the Fig. 5.25 torque controller stands, is
    /// pushed along +x, recovers: prints a summary, writes a CSV log and SVG
    /// plots. With --reduced: the reduced-model demo (every stabilizer of
    /// sections 5.4-5.7, phase portraits of Figs. 5.5, 5.9 A/B, 5.13).
    Demo {
        /// Run the reduced-model demo instead.
        #[arg(long)]
        reduced: bool,
        #[command(flatten)]
        mb: MbArgs,
        #[command(flatten)]
        opts: Opts,
    },
    /// Run one scenario. Multibody: stand, push-x, push-mx, push-y, push-my,
    /// demo. Reduced models: reduced-demo (all of them) or a name from
    /// `balance-sim list`.
    Run {
        /// Scenario name, e.g. `push-x` or `icp-lip1d`.
        scenario: String,
        #[command(flatten)]
        mb: MbArgs,
        #[command(flatten)]
        opts: Opts,
    },
    /// Largest push impulse survived per horizontal direction (bisection)
    /// beside the bounds of the dynamic stability region (5.2) and of the
    /// region enlarged by angular momentum (5.62); writes push_map.csv and
    /// push_map.svg (polar plot).
    PushMap {
        /// Controller: fig525, hold (joint position servo) or off.
        #[arg(long, default_value = "fig525")]
        controller: String,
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
        /// (default: Fig. 5.13's 2 N m).
        #[arg(long, default_value_t = mbdemo::DEFAULT_M_C_MAX)]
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
        /// Controller: fig525, hold or off.
        #[arg(long, default_value = "fig525")]
        controller: String,
        /// Simulated time per repeat, in s.
        #[arg(long, default_value_t = 4.0)]
        duration: f64,
        /// Number of repeats.
        #[arg(long, default_value_t = 5)]
        repeats: usize,
        /// Push impulse in N s along +x (0 for none).
        #[arg(long, default_value_t = balance_sim::mbdemo::DEMO_IMPULSE)]
        impulse: f64,
        /// Rapier solver iterations.
        #[arg(long, default_value_t = 1)]
        iterations: usize,
        /// Time `balance-sim demo`'s run instead (recording rows and the CSV
        /// log in memory, nothing written).
        #[arg(long)]
        with_log: bool,
        /// A/B: also time, interleaved with the default, the simulator
        /// without the trunk/leg/head colliders and with rapier's joint
        /// stops on all the time (the build before these changes).
        #[arg(long)]
        ab: bool,
    },
    /// List the demo's scenarios.
    List(Opts),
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

fn multibody_stand(
    duration: f64,
    iterations: usize,
    csv: Option<&PathBuf>,
) -> Result<(), balance_sim::SimError> {
    use balance_sim::multibody::{JointHold, MultibodySim, RunLog, run};
    let mut sim = MultibodySim::hoap2(|s| s.solver_iterations = iterations)?;
    let q0 = balance_core::robots::hoap2_nominal_q(sim.model())?;
    let mut hold = JointHold {
        q_ref: q0.rows(7, sim.num_joints()).into_owned(),
        kp: 300.0,
        kd: 10.0,
    };
    let mut log = RunLog::default();
    let s = run(&mut sim, &mut hold, 0.001, duration, csv.map(|_| &mut log))?;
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

/// Options of the multibody runs.
#[derive(Args, Debug)]
struct MbArgs {
    /// Multibody controller: fig525 (Fig. 5.25 torque control), hold (joint
    /// position servo) or off (zero torque).
    #[arg(long, default_value = "fig525")]
    controller: String,
    /// Multibody push impulse in N s (force over 0.1 s at 0.5 s on the
    /// torso); default: the demo's documented size.
    #[arg(long, allow_negative_numbers = true)]
    impulse: Option<f64>,
    /// Rapier solver iterations (multibody).
    #[arg(long, default_value_t = 1)]
    iterations: usize,
}

#[derive(Args, Debug)]
struct Opts {
    /// Output folder.
    #[arg(long, default_value = "out/demo")]
    out: PathBuf,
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
    /// Simulated time per run, in s (multibody and reduced).
    #[arg(long, default_value_t = 4.0)]
    duration: f64,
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

impl Opts {
    fn demo(&self) -> DemoOptions {
        DemoOptions {
            out: self.out.clone(),
            push: self.push,
            push_angle: self.push_angle,
            push_force: self.push_force,
            push_duration: self.push_duration,
            push_time: self.push_time,
            duration: self.duration,
            lag: self.lag,
            dt: self.dt,
            physics_dt: self.physics_dt,
            nonlinear_ip: self.nonlinear_ip,
        }
    }
}

fn exit(r: Result<(), balance_sim::SimError>) -> ExitCode {
    match r {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn multibody_run(scenario: &str, mb: &MbArgs, opts: &Opts) -> Result<(), balance_sim::SimError> {
    let controller = ControllerKind::parse(&mb.controller)?;
    let dir = mbdemo::scenario_direction(scenario)?;
    let j = mb.impulse.unwrap_or(mbdemo::DEMO_IMPULSE);
    let o = MbOptions {
        controller,
        duration: opts.duration,
        push: dir.map(|d| (j, d)),
        solver_iterations: mb.iterations,
        progress: true,
    };
    let out = if scenario != "demo" && opts.out == std::path::Path::new("out/demo") {
        PathBuf::from("out/multibody")
    } else {
        opts.out.clone()
    };
    let r = mbdemo::run_mb(&o)?;
    let stem = format!("{scenario}_{}", controller.name());
    let files = mbdemo::write_outputs(&r, &out, &stem)?;
    print!("{}", mbdemo::summary_text(&r, &o, Some(&out)));
    println!("wrote {} files", files.len());
    Ok(())
}

fn push_map_cmd(
    controller: &str,
    settings: &mbdemo::PushMapSettings,
    duration: f64,
    iterations: usize,
    out: &std::path::Path,
) -> Result<(), balance_sim::SimError> {
    let c = ControllerKind::parse(controller)?;
    let f = mbdemo::push_survival(c, duration, iterations);
    let rows = mbdemo::push_map(f, settings, true)?;
    std::fs::create_dir_all(out)
        .map_err(|e| balance_sim::SimError::Io(out.display().to_string(), e))?;
    let csv = out.join("push_map.csv");
    std::fs::write(&csv, mbdemo::push_map_csv(&rows))
        .map_err(|e| balance_sim::SimError::Io(csv.display().to_string(), e))?;
    let svg = out.join("push_map.svg");
    let doc = mbdemo::push_map_plot(&rows, &format!("push map: {}", c.name()));
    std::fs::write(&svg, doc.render())
        .map_err(|e| balance_sim::SimError::Io(svg.display().to_string(), e))?;
    print!("{}", mbdemo::push_map_csv(&rows));
    let k = mbdemo::finite_push_factor(mbdemo::hoap2_omega()?, mbdemo::PUSH_DURATION);
    println!(
        "bounds for impulsive pushes; for the {} s pushes applied both are {k:.3} times larger (LIP, CoP held at the boundary); (5.62) with m_c^max = {} N m",
        mbdemo::PUSH_DURATION,
        settings.m_c_max
    );
    println!("wrote {} and {}", csv.display(), svg.display());
    Ok(())
}

fn bench_cmd(
    controller: &str,
    duration: f64,
    repeats: usize,
    impulse: f64,
    iterations: usize,
    with_log: bool,
    ab: bool,
) -> Result<(), balance_sim::SimError> {
    let c = ControllerKind::parse(controller)?;
    let o = MbOptions {
        controller: c,
        duration,
        push: (impulse != 0.0).then(|| (impulse, balance_core::Vec2::x())),
        solver_iterations: iterations,
        progress: false,
    };
    println!(
        "closed loop: controller {}, {duration} s simulated, push {impulse} N s +x, 1 ms physics step, control 1 kHz, {iterations} solver iteration(s){}",
        c.name(),
        if with_log { ", recording (demo)" } else { "" }
    );
    type Variant = (
        &'static str,
        fn(&mut balance_sim::multibody::MultibodySettings),
    );
    let mut variants: Vec<Variant> = vec![("default", |_| {})];
    if ab {
        variants.push(("limits always on", |s| s.limit_activation_margin = None));
        variants.push(("no trunk/leg/head colliders", |s| {
            s.visual_colliders.clear()
        }));
        variants.push(("both (the previous build)", |s| {
            s.limit_activation_margin = None;
            s.visual_colliders.clear();
        }));
    }
    let mut stats: Vec<(Vec<f64>, Vec<f64>)> = vec![(Vec::new(), Vec::new()); variants.len()];
    for i in 0..repeats.max(1) {
        for ((name, edit), (wall, cpu)) in variants.iter().zip(stats.iter_mut()) {
            let s = if with_log {
                mbdemo::run_mb(&o)?.summary
            } else {
                mbdemo::bench_mb_with(&o, edit)?
            };
            let steps = s.steps.max(1) as f64;
            println!(
                "  run {} [{name}]: wall RTF {:.2}, CPU RTF {:.2}; per 1 ms: physics {:.1} us, observe+controller {:.1} us, total {:.1} us wall; {}",
                i + 1,
                s.real_time_factor,
                s.cpu_real_time_factor,
                1e6 * s.physics_time / steps,
                1e6 * s.controller_time / steps,
                1e6 * s.wall_time / steps,
                if s.fell { "FELL" } else { "recovered" }
            );
            wall.push(s.real_time_factor);
            cpu.push(s.cpu_real_time_factor);
        }
    }
    let med = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        (
            v.get(v.len() / 2).copied().unwrap_or(f64::NAN),
            v.first().copied().unwrap_or(f64::NAN),
        )
    };
    for ((name, _), (wall, cpu)) in variants.iter().zip(stats.iter_mut()) {
        let (wm, ww) = med(wall);
        let (cm, cw) = med(cpu);
        println!(
            "[{name}] real-time factor: wall median {wm:.2} (worst {ww:.2}); CPU median {cm:.2} (worst {cw:.2})"
        );
    }
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    if let Command::MultibodyStand {
        duration,
        iterations,
        csv,
    } = &cli.command
    {
        return match multibody_stand(*duration, *iterations, csv.as_ref()) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::FAILURE
            }
        };
    }
    let result = match &cli.command {
        Command::Demo { reduced, mb, opts } => {
            if *reduced {
                demo::run_selected(&opts.demo(), None)
            } else {
                return exit(multibody_run("demo", mb, opts));
            }
        }
        Command::Run { scenario, mb, opts } => {
            if scenario == "reduced-demo" {
                demo::run_selected(&opts.demo(), None)
            } else if mbdemo::scenario_direction(scenario).is_ok() {
                return exit(multibody_run(scenario, mb, opts));
            } else {
                demo::run_selected(&opts.demo(), Some(scenario))
            }
        }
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
            let settings = mbdemo::PushMapSettings {
                directions: *directions,
                max_impulse: *max_impulse,
                bisections: *bisections,
                m_c_max: *m_c_max,
                threads: threads
                    .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get())),
            };
            return exit(push_map_cmd(
                controller,
                &settings,
                *duration,
                *iterations,
                out,
            ));
        }
        Command::Bench {
            controller,
            duration,
            repeats,
            impulse,
            iterations,
            with_log,
            ab,
        } => {
            return exit(bench_cmd(
                controller,
                *duration,
                *repeats,
                *impulse,
                *iterations,
                *with_log,
                *ab,
            ));
        }
        Command::List(o) => {
            for (n, d) in mbdemo::SCENARIOS {
                println!("{n:<28} multibody: {d}");
            }
            println!("{:<28} reduced models: every run below", "reduced-demo");
            return match demo::runs(&o.demo()) {
                Ok(runs) => {
                    for r in runs {
                        println!("{:<28} {}", r.scenario.name, r.controller.name());
                    }
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::FAILURE
                }
            };
        }
        Command::MultibodyStand { .. } => return ExitCode::SUCCESS,
    };
    match result {
        Ok(report) => {
            print!("{}", scenario::summary_table(&report.results));
            println!(
                "wrote {} files to {}",
                report.files.len(),
                report.out.display()
            );
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
