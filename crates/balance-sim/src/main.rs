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
