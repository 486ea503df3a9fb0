//! The two-foot contact-wrench problem (5.180)/(5.181) of 5.14.3 as the
//! tests, benches and examples pose it:
//!
//! - [`problem`] and its 1 kHz sequences [`drifting`] (`stress`) and
//!   [`realistic`], shared by `benches/wrench_qp.rs`,
//!   `examples/export_wrench_qp.rs` and `examples/conic_probe.rs`, so that
//!   the peers' timings (`benches/qp_peers.py`) use the very data the
//!   criterion bench times;
//! - [`random_problem`]: seeded random feasible problems of the property
//!   tests (`tests/qp_wrench.rs`) and of `examples/scan_conic_seeds.rs`;
//! - the checks the tests assert between the dense backend and clarabel
//!   ([`linearized_agreement`], [`exact_not_worse`]) and the warm/cold
//!   comparison along a drift ([`warm_and_cold`]).

use balance_core::contact::{Contact, ContactSet, Wrench, contact_map_block};
use balance_core::optimize::{
    ConicSettings, ConicWrenchQp, DenseQpSettings, QpProblem, TwoFootDenseWrenchQp, WrenchBackend,
    WrenchProblem, WrenchSettings, WrenchSolution, WrenchStatus,
};
use balance_core::{Vec2, Vec3};
use nalgebra::{Matrix3, Rotation3, SMatrix};

use crate::Rng;
use crate::contacts::{TORSION, foot_bos};

/// The weight of the 30 kg robot of the property tests (N).
pub const MASS_G: f64 = 30.0 * 9.81;

/// A foot of the wrench problems: HOAP-2 BoS at `position` (m, world),
/// contact frame `rotation`, friction `mu`, torsion [`TORSION`], minimum
/// normal force 5 N.
pub fn foot(position: Vec3, rotation: Matrix3<f64>, mu: f64) -> Contact {
    Contact::plane(position, rotation, foot_bos(), mu, TORSION)
        .and_then(|c| c.with_min_normal_force(5.0))
        .expect("a valid foot contact")
}

/// Two world-aligned HOAP-2 feet 0.2 m apart (left in slot 0) under a
/// 294 N body wrench, CoM 0.6 m above the midpoint.
pub fn problem() -> WrenchProblem<2> {
    let mut s = ContactSet::<2>::new();
    for y in [0.1, -0.1] {
        s.insert(foot(Vec3::new(0.0, y, 0.0), Matrix3::identity(), 0.6))
            .expect("capacity");
    }
    WrenchProblem::new(
        s,
        Wrench::new(0.0, 0.0, 294.0, 0.0, 0.0, 0.0),
        Vec3::new(0.0, 0.0, 0.6),
    )
}

/// A 1 kHz sequence: the body wrench and CoM of tick `k`.
pub type Sequence = fn(usize) -> (Wrench, Vec3);

/// The sequences by name: `realistic` ([`realistic`]) and `stress`
/// ([`drifting`]).
pub const SEQUENCES: [(&str, Sequence); 2] = [("realistic", realistic), ("stress", drifting)];

/// The sequence named `name` (see [`SEQUENCES`]).
pub fn sequence(name: &str) -> Option<Sequence> {
    SEQUENCES.iter().find(|(n, _)| *n == name).map(|&(_, s)| s)
}

/// A smooth 1 kHz sway (`stress`): CoM drifting over the feet, push-like
/// lateral force, often loading one foot to its BoS edge and beyond (62% of
/// ticks with an active inequality, 18% outside the pyramid wrench cone).
pub fn drifting(k: usize) -> (Wrench, Vec3) {
    let t = k as f64 * 1e-3;
    let com = Vec3::new(0.02 * (1.3 * t).sin(), 0.09 * (0.7 * t).sin(), 0.6);
    let w = Wrench::new(
        20.0 * (2.1 * t).sin(),
        15.0 * (1.7 * t).cos(),
        294.0 + 30.0 * (3.0 * t).sin(),
        4.0 * (0.9 * t).sin(),
        6.0 * (1.1 * t).cos(),
        0.5 * (0.5 * t).sin(),
    );
    (w, com)
}

/// A milder, realistic 1 kHz sequence: the body wrench a DCM/ZMP tracker of
/// a 30 kg robot (CoM 0.6 m high, `omega = sqrt(g / 0.6)`) commands while it
/// sways over its feet. The CoM sways 5 cm sideways at 0.5 Hz (the ZMP
/// leads it to 8 cm, 2 cm inside one ankle) and 0.5 cm fore-aft at 0.2 Hz;
/// the ZMP wanders up to 1.4 cm fore-aft (feedback terms at 0.23 and
/// 1.3 Hz). The force is `m omega^2 (c - p)` horizontally and `m (g + a_z)`
/// vertically, the moment about the CoM a small angular-momentum regulation
/// term. Near the extremes of the sway, with the ZMP behind or ahead of the
/// ankles, the unloaded foot's CoP reaches its heel (-4 cm) and that BoS row
/// becomes active (about 3% of ticks); it stays feasible throughout.
pub fn realistic(k: usize) -> (Wrench, Vec3) {
    use core::f64::consts::TAU;
    let t = k as f64 * 1e-3;
    let m = 294.0 / 9.81;
    let w2 = 9.81 / 0.6;
    let com = Vec3::new(
        0.005 * (TAU * 0.2 * t).sin(),
        0.05 * (TAU * 0.5 * t).sin(),
        0.6,
    );
    // The ZMP a tracker commands for that sway (LIPM: p = c - c''/omega^2)
    // plus a slow sagittal excursion.
    let acc_y = -(TAU * 0.5).powi(2) * com.y;
    let acc_x = -(TAU * 0.2).powi(2) * com.x;
    let px = com.x - acc_x / w2 - 0.006 * (TAU * 0.23 * t).sin() - 0.002 * (TAU * 1.3 * t).sin();
    let py = com.y - acc_y / w2;
    let w = Wrench::new(
        m * w2 * (com.x - px),
        m * w2 * (com.y - py),
        294.0 + 6.0 * (TAU * 1.0 * t).sin(),
        0.3 * (TAU * 0.7 * t).sin(),
        0.4 * (TAU * 0.9 * t).sin(),
        0.1 * (TAU * 0.4 * t).sin(),
    );
    (w, com)
}

/// The strict QP of the two-foot problem: 12 variables, 6 equalities, 22
/// inequalities.
pub type StrictQp = QpProblem<12, 6, 22>;

/// The strict QPs the dense backend builds for [`problem`] at `ticks` of
/// `seq` (solved in that order by one warm-started solver), with its
/// solutions, and their common Hessian: the data the peers and the bare
/// solver are timed on.
pub fn strict_qps(
    seq: Sequence,
    ticks: impl IntoIterator<Item = usize>,
) -> (SMatrix<f64, 12, 12>, Vec<(StrictQp, WrenchSolution<2>)>) {
    let mut solver = dense();
    let mut p = problem();
    let mut h = None;
    let qps = ticks
        .into_iter()
        .map(|k| {
            (p.body_wrench, p.reference_point) = seq(k);
            let s = solver.solve(&p).expect("a finite problem");
            let (hh, qp) = solver.strict_qp();
            h.get_or_insert(*hh);
            (*qp, s)
        })
        .collect();
    (h.expect("at least one tick"), qps)
}

/// A random foot orientation: roll and pitch within 0.1 rad, yaw within
/// 0.3 rad (three draws of `r`).
pub fn random_rotation(r: &mut Rng) -> Matrix3<f64> {
    Rotation3::from_euler_angles(0.1 * r.next(), 0.1 * r.next(), 0.3 * r.next()).into_inner()
}

/// The feet of [`random_problem`]: left at (0, 0.1, 0) m in slot 0, right
/// at (0.02, -0.1, 0.01) m, friction 0.6.
pub fn random_feet(rot_l: Matrix3<f64>, rot_r: Matrix3<f64>) -> ContactSet<2> {
    let mut s = ContactSet::<2>::new();
    s.insert(foot(Vec3::new(0.0, 0.1, 0.0), rot_l, 0.6))
        .expect("capacity");
    s.insert(foot(Vec3::new(0.02, -0.1, 0.01), rot_r, 0.6))
        .expect("capacity");
    s
}

/// A body wrench that some admissible pair of pyramid wrenches produces, on
/// randomly rotated [`random_feet`] with a random CoM and CoP reference: the
/// strict problem is feasible for both backends. The same seed gives the
/// same problem (the seeds the tests name depend on it).
pub fn random_problem(seed: u64) -> WrenchProblem<2> {
    let mut r = Rng::new(seed);
    let rl = random_rotation(&mut r);
    let rr = random_rotation(&mut r);
    let contacts = random_feet(rl, rr);
    let com = Vec3::new(0.01 * r.next(), 0.05 * r.next(), 0.6);
    let mut body = Wrench::zeros();
    let share = 0.5 + 0.45 * r.next();
    for (k, c) in contacts.iter_active() {
        let fz = 5.0 + MASS_G * if k == 0 { share } else { 1.0 - share };
        // Inside the 4-facet inscribed pyramid (|f_t| <= mu cos(pi/4) f_n /
        // sqrt(2) is a safe inner square), BoS and torsion.
        let a = 0.6 * 0.5 * 0.7;
        let local = Wrench::new(
            a * fz * r.next(),
            a * fz * r.next(),
            fz,
            0.9 * 0.0315 * fz * r.next(),
            -fz * (0.009 + 0.048 * r.next()),
            0.9 * 0.02 * fz * r.next(),
        );
        body += contact_map_block(&c.position, &com) * c.to_world(&local);
    }
    let mut p = WrenchProblem::new(contacts, body, com);
    p.cop_reference = [Vec2::new(0.01 * r.next(), 0.0), Vec2::zeros()];
    p
}

/// The dense backend with default settings.
pub fn dense() -> TwoFootDenseWrenchQp {
    TwoFootDenseWrenchQp::new(WrenchSettings::default(), DenseQpSettings::default())
        .expect("default settings")
}

/// The clarabel backend with the exact cone or the linearized one (the
/// dense backend's 4-facet pyramid, 11 rows per contact) at `tolerance`.
pub fn conic(exact: bool, tolerance: f64) -> ConicWrenchQp<2> {
    ConicWrenchQp::new(
        WrenchSettings::default(),
        ConicSettings {
            exact_cone: exact,
            tolerance,
            rows_per_contact: if exact { 7 } else { 11 },
            ..ConicSettings::default()
        },
    )
    .expect("valid settings")
}

/// The agreement of the dense backend `d` with clarabel on the linearized
/// problem `c`: both solved, objectives within 1e-5 relative, wrenches
/// within 1e-3 (forces in N, moments in N m: clarabel's tolerance).
///
/// # Errors
/// What disagrees, with the numbers.
pub fn linearized_agreement(d: &WrenchSolution<2>, c: &WrenchSolution<2>) -> Result<(), String> {
    if d.status != WrenchStatus::Solved || c.status != WrenchStatus::Solved {
        return Err(format!(
            "statuses: dense {:?}, linearized {:?} ({} iterations)",
            d.status, c.status, c.iterations
        ));
    }
    let rel = (d.objective - c.objective).abs() / (1.0 + d.objective.abs());
    if rel >= 1e-5 {
        return Err(format!(
            "objectives {} vs {} (rel {rel:.2e})",
            d.objective, c.objective
        ));
    }
    for k in 0..2 {
        let dw = (d.wrenches[k] - c.wrenches[k]).amax();
        if dw >= 1e-3 {
            return Err(format!(
                "slot {k}: |dw| {dw:.2e}: {:?} vs {:?}",
                d.wrenches[k], c.wrenches[k]
            ));
        }
    }
    Ok(())
}

/// The exact cone is never worse than the inscribed pyramid: the exact
/// solution `e` of `p` is solved, its objective at most the dense one `d`
/// (relative 1e-6, absolute 1e-9), the body wrench reproduced within 1e-5
/// and every wrench admissible (1e-6).
///
/// # Errors
/// What fails, with the numbers.
pub fn exact_not_worse(
    p: &WrenchProblem<2>,
    d: &WrenchSolution<2>,
    e: &WrenchSolution<2>,
) -> Result<(), String> {
    if e.status != WrenchStatus::Solved {
        return Err(format!(
            "exact: {:?} ({} iterations)",
            e.status, e.iterations
        ));
    }
    if e.objective > d.objective * (1.0 + 1e-6) + 1e-9 {
        return Err(format!("cone {} > pyramid {}", e.objective, d.objective));
    }
    let err = e.body_wrench_error.amax();
    if err >= 1e-5 {
        return Err(format!("exact: body wrench error {err:.2e}"));
    }
    for (k, c) in p.contacts.iter_active() {
        if !c.is_admissible(&e.wrenches[k], 1e-6) {
            return Err(format!(
                "exact: slot {k} not admissible: {:?}",
                e.wrenches[k]
            ));
        }
    }
    Ok(())
}

/// Drifts `p0` along `t = 0, dt, ..., (steps - 1) dt`: body wrench
/// `+ t (3, -2, 5, 0.5, -0.4, 0.1)`, reference point `+ t reference_rate`,
/// and solves each step with one warm-started dense solver and with a
/// fresh (cold) one. Returns the `(warm, cold)` pairs.
pub fn warm_and_cold(
    p0: &WrenchProblem<2>,
    steps: usize,
    dt: f64,
    reference_rate: Vec3,
) -> Vec<(WrenchSolution<2>, WrenchSolution<2>)> {
    let mut warm = dense();
    let mut p = *p0;
    (0..steps)
        .map(|step| {
            let t = step as f64 * dt;
            p.body_wrench = p0.body_wrench + Wrench::new(3.0, -2.0, 5.0, 0.5, -0.4, 0.1) * t;
            p.reference_point = p0.reference_point + reference_rate * t;
            let w = warm.solve(&p).expect("finite problem");
            let c = dense().solve(&p).expect("finite problem");
            (w, c)
        })
        .collect()
}
