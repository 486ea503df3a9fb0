//! Which reading of the angular damping `D_omega` of the 5.10.4 example
//! (`k_X = 300`, `D_omega = 50`) the bundled robot tolerates at 1 kHz:
//!
//! - "moment": `ldot_B^ref = -D_omega omega_B` literally (D in N m s), the
//!   simulator's `AngularLaw::Damping`;
//! - "acceleration": `D_omega` as the angular-velocity gain of (5.106)
//!   (1/s): `omegadot_B^ref = -D_omega omega_B`, mapped to a moment by the
//!   locked (CRB) inertia through (5.104), `AngularLaw::Pd { k_omega:
//!   D_omega, k_o: 0 }`.
//!
//! Each reading runs the demo's +x push (0.8 N s) for 3 s and reports the
//! outcome. `cargo run --release -p balance-sim --example d_omega`.

use balance_core::Vec2;
use balance_core::stabilizer::crb::AngularLaw;
use balance_core::wholebody::SimpleBalanceSettings;
use balance_sim::SimError;
use balance_sim::multibody::DoubleSupportBalance;
use balance_sim::push_recovery::{ControllerKind, RunOptions, run_with, scenario_sim, torso_push};

fn main() -> Result<(), SimError> {
    let opts = RunOptions {
        controller: ControllerKind::SimpleBalance,
        duration: 3.0,
        push: Some(torso_push(0.8, Vec2::x())),
        solver_iterations: 1,
        progress: false,
    };
    let cases: [(&str, AngularLaw); 6] = [
        ("moment, D = 1 N m s", AngularLaw::Damping { d_omega: 1.0 }),
        ("moment, D = 5 N m s", AngularLaw::Damping { d_omega: 5.0 }),
        (
            "moment, D = 50 N m s (chapter, literal)",
            AngularLaw::Damping { d_omega: 50.0 },
        ),
        (
            "acceleration, D = 10 1/s",
            AngularLaw::Pd {
                k_omega: 10.0,
                k_o: 0.0,
            },
        ),
        (
            "acceleration, D = 50 1/s (chapter, default)",
            AngularLaw::Pd {
                k_omega: 50.0,
                k_o: 0.0,
            },
        ),
        (
            "acceleration, D = 200 1/s",
            AngularLaw::Pd {
                k_omega: 200.0,
                k_o: 0.0,
            },
        ),
    ];
    for (name, law) in cases {
        let sim = scenario_sim(&opts)?;
        let (q0, _) = sim.state()?;
        let mut s = SimpleBalanceSettings::<2>::default();
        s.crb.angular = law;
        let mut c = DoubleSupportBalance::new(sim.model(), q0.as_slice(), 1.0, s)?;
        let r = run_with(sim, &mut c, &opts)?;
        let w = r
            .ticks
            .iter()
            .map(|row| row.tau.iter().fold(0.0f64, |a, t| a.max(t.abs())))
            .fold(0.0f64, f64::max);
        println!(
            "{name:<42} {}: lowest CoM {:.3} m, peak ZMP excursion {:.1} mm, peak |tau| {w:.2} N m, controller errors {}",
            if r.recovered() { "RECOVERED" } else { "FELL" },
            r.summary.min_com_height,
            1e3 * r.peak_cop_excursion,
            c.errors()
        );
    }
    Ok(())
}
