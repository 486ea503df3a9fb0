//! `balance-sim`: command-line front of the reduced-model simulators.
//!
//! `balance-sim demo` runs every wired stabilizer of sections 5.4-5.7 on the
//! HOAP-2 data set (5.17) after a push, writes a CSV and an SVG per run and
//! the phase portraits of Figs. 5.5, 5.9 A/B and 5.13, prints a summary
//! table and the output folder. `balance-sim run <scenario>` runs one.

use std::path::PathBuf;
use std::process::ExitCode;

use balance_sim::demo::{self, DemoOptions};
use balance_sim::scenario;
use clap::{Args, Parser, Subcommand};

/// Reduced-model balance simulators (LIP, IP, 3D LIP, point mass, LRWP).
#[derive(Parser, Debug)]
#[command(name = "balance-sim", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run every stabilizer after a push and write CSV logs, SVG plots and
    /// the phase portraits (Figs. 5.5, 5.9 A/B, 5.13) into the output folder.
    Demo(Opts),
    /// Run one scenario of the demo (see `balance-sim list`).
    Run {
        /// Scenario name, e.g. `icp-lip1d`.
        scenario: String,
        #[command(flatten)]
        opts: Opts,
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
    let q0 = balance_core::models::hoap2_nominal_q(sim.model())?;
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

#[derive(Args, Debug)]
struct Opts {
    /// Output folder.
    #[arg(long, default_value = "out/demo")]
    out: PathBuf,
    /// Push size: velocity change in m/s (impulse M dv) along x (1D) or along --push-angle (2D).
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
    /// Simulated time per run, in s.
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
        Command::Demo(o) => demo::run_selected(&o.demo(), None),
        Command::Run { scenario, opts } => demo::run_selected(&opts.demo(), Some(scenario)),
        Command::List(o) => {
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
