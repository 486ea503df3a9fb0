//! The contact-wrench problem (5.180)/(5.181) of 5.14.3 on both backends:
//! constraints and body wrench hold, dense agrees with clarabel on the
//! linearized problem, the exact cone is never worse than the inscribed
//! pyramid, warm and cold solves agree, infeasible requests fall back to the
//! relaxed form with that status.
//!
//! Property tests run 256 cases each (proptest's default) so the debug suite
//! stays fast; every case is a fresh random feasible problem.

use balance_core::contact::{Contact, ContactSet, Wrench};
use balance_core::math::ConvexPolygon;
use balance_core::optimize::{
    ConicSettings, ConicWrenchQp, DenseQpSettings, Relaxation, TwoFootDenseWrenchQp, WrenchBackend,
    WrenchProblem, WrenchSettings, WrenchStatus, kkt_residual,
};
use balance_core::{Vec2, Vec3};
use nalgebra::{Matrix3, Rotation3};
use proptest::prelude::*;

mod random;
use random::Rng;

const MASS_G: f64 = 30.0 * 9.81;

/// HOAP-2-like foot BoS (58, -40, 31.5, -31.5) mm about the ankle.
fn foot() -> ConvexPolygon {
    ConvexPolygon::rectangle(-0.040, 0.058, -0.0315, 0.0315).unwrap()
}

fn feet(rot_l: Matrix3<f64>, rot_r: Matrix3<f64>) -> ContactSet<2> {
    let mut s = ContactSet::<2>::new();
    s.insert(
        Contact::plane(Vec3::new(0.0, 0.1, 0.0), rot_l, foot(), 0.6, 0.02)
            .unwrap()
            .with_min_normal_force(5.0)
            .unwrap(),
    )
    .unwrap();
    s.insert(
        Contact::plane(Vec3::new(0.02, -0.1, 0.01), rot_r, foot(), 0.6, 0.02)
            .unwrap()
            .with_min_normal_force(5.0)
            .unwrap(),
    )
    .unwrap();
    s
}

/// A body wrench that some admissible pair of pyramid wrenches produces:
/// the strict problem is feasible for both backends.
fn random_problem(seed: u64) -> WrenchProblem<2> {
    let mut r = Rng::new(seed);
    let rl =
        Rotation3::from_euler_angles(0.1 * r.next(), 0.1 * r.next(), 0.3 * r.next()).into_inner();
    let rr =
        Rotation3::from_euler_angles(0.1 * r.next(), 0.1 * r.next(), 0.3 * r.next()).into_inner();
    let contacts = feet(rl, rr);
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
        let w = c.to_world(&local);
        body += balance_core::contact::contact_map_block(&c.position, &com) * w;
    }
    let mut p = WrenchProblem::new(contacts, body, com);
    p.cop_reference = [Vec2::new(0.01 * r.next(), 0.0), Vec2::zeros()];
    p
}

fn dense() -> TwoFootDenseWrenchQp {
    TwoFootDenseWrenchQp::new(WrenchSettings::default(), DenseQpSettings::default()).unwrap()
}

fn conic(exact: bool) -> ConicWrenchQp<2> {
    ConicWrenchQp::new(
        WrenchSettings::default(),
        ConicSettings {
            exact_cone: exact,
            // 1e-10: at 1e-9 about 1 random problem in 10000 ends within the
            // gap tolerance but 1.3-2.8e-3 N from the dense optimum along a
            // flat direction of the cost (objectives equal to 5e-10), beyond
            // the 1e-3 N agreement asserted below (`scan_conic_seeds`).
            tolerance: 1e-10,
            rows_per_contact: if exact { 7 } else { 11 },
            ..ConicSettings::default()
        },
    )
    .unwrap()
}

#[test]
fn static_double_support_is_solved_and_admissible() {
    let p = WrenchProblem::new(
        feet(Matrix3::identity(), Matrix3::identity()),
        Wrench::new(0.0, 0.0, MASS_G, 0.0, 0.0, 0.0),
        Vec3::new(0.01, 0.0, 0.6),
    );
    let s = dense().solve(&p).unwrap();
    assert_eq!(s.status, WrenchStatus::Solved);
    assert!(s.body_wrench_error.amax() < 1e-8);
    for (k, c) in p.contacts.iter_active() {
        assert!(c.is_admissible(&s.wrenches[k], 1e-9));
    }
    // Symmetric feet about the CoM's y: both feet carry weight.
    assert!(s.wrenches[0][2] > 50.0 && s.wrenches[1][2] > 50.0);
}

/// A foot and a hand on a tilted plate (normal 60 degrees from the
/// vertical): both backends return world-axes wrenches with the moment about
/// each contact origin. The body wrench is reproduced through the world-axes
/// contact map (5.117) and each wrench is admissible as a world wrench; the
/// same numbers read as contact-frame wrenches would miss the body wrench by
/// far, so this fails if the output axes were the contact frames.
#[test]
fn solved_wrenches_are_in_world_axes_on_a_tilted_hand_plate() {
    let plate = Rotation3::from_euler_angles(-std::f64::consts::FRAC_PI_3, 0.0, 0.4).into_inner();
    let hand_bos = ConvexPolygon::rectangle(-0.03, 0.03, -0.03, 0.03).unwrap();
    let mut set = ContactSet::<2>::new();
    set.insert(
        Contact::plane(
            Vec3::new(0.0, -0.1, 0.0),
            Matrix3::identity(),
            foot(),
            0.6,
            0.02,
        )
        .unwrap()
        .with_min_normal_force(5.0)
        .unwrap(),
    )
    .unwrap();
    set.insert(Contact::plane(Vec3::new(0.3, 0.25, 0.8), plate, hand_bos, 0.6, 0.01).unwrap())
        .unwrap();
    assert!(set.get(1).unwrap().normal().z < 0.6);
    let com = Vec3::new(0.05, 0.0, 0.6);
    let local = [
        Wrench::new(3.0, -2.0, 200.0, 0.5, -1.5, 0.2),
        Wrench::new(1.0, -1.5, 40.0, 0.1, 0.2, 0.05),
    ];
    let mut body = Wrench::zeros();
    for (k, c) in set.iter_active() {
        body += balance_core::contact::contact_map_block(&c.position, &com) * c.to_world(&local[k]);
    }
    let p = WrenchProblem::new(set, body, com);
    let solutions = [dense().solve(&p).unwrap(), conic(true).solve(&p).unwrap()];
    for s in solutions {
        assert_eq!(s.status, WrenchStatus::Solved);
        let back = p.contacts.body_wrench(&s.wrenches, &com).unwrap();
        assert!((back - body).amax() < 1e-5, "{:?}", back - body);
        for (k, c) in p.contacts.iter_active() {
            assert!(c.is_admissible(&s.wrenches[k], 1e-6), "slot {k}");
        }
        let hand = p.contacts.get(1).unwrap();
        assert!(hand.to_local(&s.wrenches[1])[2] > 1.0, "the hand pushes");
        let as_local = [
            p.contacts.get(0).unwrap().to_world(&s.wrenches[0]),
            hand.to_world(&s.wrenches[1]),
        ];
        let wrong = p.contacts.body_wrench(&as_local, &com).unwrap();
        assert!((wrong - body).amax() > 1.0);
    }
}

proptest! {
    #[test]
    fn dense_solutions_satisfy_constraints_and_kkt(seed in any::<u64>()) {
        let p = random_problem(seed);
        let mut qp = dense();
        let s = qp.solve(&p).unwrap();
        prop_assert_eq!(s.status, WrenchStatus::Solved);
        prop_assert!(s.body_wrench_error.amax() < 1e-7, "{:?}", s.body_wrench_error);
        prop_assert!(s.max_violation < 1e-7);
        for (k, c) in p.contacts.iter_active() {
            prop_assert!(c.is_admissible(&s.wrenches[k], 1e-7));
            let rows = c.linear_constraints(4).unwrap();
            prop_assert!(rows.max_violation(&s.wrenches[k]) < 1e-7);
        }
        // KKT of the underlying QP, with the solver's multipliers.
        let (h, qpdata) = qp.strict_qp();
        let x = nalgebra::SVector::<f64, 12>::from_fn(|i, _| s.wrenches[i / 6][i % 6]);
        let mut inner = balance_core::optimize::DenseQp::<12, 6, 22>::new(DenseQpSettings::default()).unwrap();
        inner.set_hessian(h).unwrap();
        inner.solve(qpdata).unwrap();
        let (le, li) = inner.multipliers().unwrap();
        prop_assert!((inner.solution().unwrap() - x).amax() < 1e-9);
        let k = kkt_residual(h, qpdata, &x, &le, &li);
        let scale = 1.0 + le.amax() + li.amax();
        prop_assert!(k.stationarity < 1e-8 * scale && k.dual <= 0.0 && k.complementarity < 1e-7 * scale, "{:?}", k);
    }

    #[test]
    fn dense_agrees_with_clarabel_on_the_linearized_problem(seed in any::<u64>()) {
        let p = random_problem(seed);
        let d = dense().solve(&p).unwrap();
        let c = conic(false).solve(&p).unwrap();
        prop_assert_eq!(d.status, WrenchStatus::Solved);
        prop_assert_eq!(c.status, WrenchStatus::Solved);
        let rel = (d.objective - c.objective).abs() / (1.0 + d.objective.abs());
        prop_assert!(rel < 1e-5, "objectives {} vs {}", d.objective, c.objective);
        for k in 0..2 {
            // Forces to 1e-3 N and moments to 1e-4 N m (clarabel's tolerance).
            prop_assert!((d.wrenches[k] - c.wrenches[k]).amax() < 1e-3,
                "{:?} vs {:?}", d.wrenches[k], c.wrenches[k]);
        }
    }

    #[test]
    fn exact_cone_is_never_worse_than_inscribed_pyramid(seed in any::<u64>()) {
        let p = random_problem(seed);
        let d = dense().solve(&p).unwrap();
        let c = conic(true).solve(&p).unwrap();
        prop_assert_eq!(c.status, WrenchStatus::Solved);
        prop_assert!(c.objective <= d.objective * (1.0 + 1e-6) + 1e-9,
            "cone {} > pyramid {}", c.objective, d.objective);
        prop_assert!(c.body_wrench_error.amax() < 1e-5);
        for (k, ct) in p.contacts.iter_active() {
            prop_assert!(ct.is_admissible(&c.wrenches[k], 1e-6));
        }
    }

    #[test]
    fn warm_and_cold_agree_along_a_drifting_sequence(seed in any::<u64>()) {
        let p0 = random_problem(seed);
        let mut warm = dense();
        let mut p = p0;
        for step in 0..20 {
            let t = step as f64 * 0.05;
            p.body_wrench = p0.body_wrench + Wrench::new(3.0 * t, -2.0 * t, 5.0 * t, 0.5 * t, -0.4 * t, 0.1 * t);
            let sw = warm.solve(&p).unwrap();
            let mut cold = dense();
            let sc = cold.solve(&p).unwrap();
            prop_assert_eq!(sw.status, sc.status);
            if sw.status == WrenchStatus::Solved {
                for k in 0..2 {
                    prop_assert!((sw.wrenches[k] - sc.wrenches[k]).amax() < 1e-8);
                }
            }
        }
    }
}

fn assert_relaxed(s: &balance_core::optimize::WrenchSolution<2>, p: &WrenchProblem<2>, tol: f64) {
    assert_eq!(s.status, WrenchStatus::Relaxed);
    for (k, c) in p.contacts.iter_active() {
        assert!(
            c.is_admissible(&s.wrenches[k], tol),
            "{k}: {:?}",
            s.wrenches[k]
        );
    }
    assert!(
        s.body_wrench_error.amax() > 1e-3,
        "relaxed solution claims to reproduce the wrench"
    );
}

#[test]
fn wrench_outside_the_cone_falls_back_to_relaxed() {
    // Lateral force 2x the friction limit.
    let p = WrenchProblem::new(
        feet(Matrix3::identity(), Matrix3::identity()),
        Wrench::new(1.2 * MASS_G, 0.0, MASS_G, 0.0, 0.0, 0.0),
        Vec3::new(0.0, 0.0, 0.6),
    );
    assert_relaxed(&dense().solve(&p).unwrap(), &p, 1e-7);
    assert_relaxed(&conic(true).solve(&p).unwrap(), &p, 1e-5);
    let mut strict_only = TwoFootDenseWrenchQp::new(
        WrenchSettings {
            relaxation: Relaxation::Never,
            ..WrenchSettings::default()
        },
        DenseQpSettings::default(),
    )
    .unwrap();
    let s = strict_only.solve(&p).unwrap();
    assert_eq!(s.status, WrenchStatus::Infeasible);
    assert!(s.wrenches.iter().all(|w| w.amax() == 0.0));
}

#[test]
fn zero_total_normal_force_falls_back_to_relaxed() {
    // f_min = 5 N per foot but zero total normal force requested.
    let p = WrenchProblem::new(
        feet(Matrix3::identity(), Matrix3::identity()),
        Wrench::new(0.0, 0.0, 0.0, 1.0, 0.0, 0.0),
        Vec3::new(0.0, 0.0, 0.6),
    );
    let d = dense().solve(&p).unwrap();
    assert_relaxed(&d, &p, 1e-7);
    let c = conic(true).solve(&p).unwrap();
    assert_relaxed(&c, &p, 1e-5);
    // Both feet at their minimum: the relaxed optimum pulls f_n down to it.
    for w in &d.wrenches {
        assert!((w[2] - 5.0).abs() < 1e-6, "{w:?}");
    }
}

#[test]
fn relaxed_form_on_request_approaches_strict_for_feasible_wrench() {
    let p = random_problem(42);
    let mut rel = TwoFootDenseWrenchQp::new(
        WrenchSettings {
            relaxation: Relaxation::Always,
            sd_weight: Wrench::repeat(1e6),
            ..WrenchSettings::default()
        },
        DenseQpSettings::default(),
    )
    .unwrap();
    let s = rel.solve(&p).unwrap();
    assert_eq!(s.status, WrenchStatus::Relaxed);
    // With a stiff W_SD the relaxed wrench error is small but not zero.
    assert!(
        s.body_wrench_error.amax() < 0.05,
        "{:?}",
        s.body_wrench_error
    );
}

#[test]
fn inactive_contact_carries_no_wrench() {
    let mut p = WrenchProblem::new(
        feet(Matrix3::identity(), Matrix3::identity()),
        Wrench::new(0.0, 0.0, MASS_G, 0.0, 0.0, 0.0),
        Vec3::new(0.0, 0.1, 0.6),
    );
    p.contacts.set_active(1, false).unwrap();
    // Body moment about the CoM over the left ankle: zero.
    for s in [dense().solve(&p).unwrap(), conic(true).solve(&p).unwrap()] {
        assert_eq!(s.status, WrenchStatus::Solved);
        assert!(s.wrenches[1].amax() < 1e-6, "{:?}", s.wrenches[1]);
        assert!((s.wrenches[0][2] - MASS_G).abs() < 1e-4);
    }
}

#[test]
fn conic_reuses_its_setup_across_updates() {
    let mut c = conic(true);
    for seed in 0..20 {
        let p = random_problem(seed);
        let s = c.solve(&p).unwrap();
        assert_eq!(s.status, WrenchStatus::Solved);
        // Same answer as a freshly set-up solver.
        let f = conic(true).solve(&p).unwrap();
        for k in 0..2 {
            assert!((s.wrenches[k] - f.wrenches[k]).amax() < 1e-4);
        }
    }
}

#[test]
fn non_finite_body_wrench_is_an_error() {
    let mut p = random_problem(3);
    p.body_wrench[2] = f64::NAN;
    assert!(dense().solve(&p).is_err());
    assert!(conic(true).solve(&p).is_err());
}

#[test]
fn random_problems_exercise_active_inequalities() {
    // The properties above would be weak if no inequality were ever active.
    let mut qp = dense();
    let active = (0..300u64)
        .filter(|&s| qp.solve(&random_problem(s)).unwrap().active_inequalities > 0)
        .count();
    assert!(
        active > 30,
        "only {active} of 300 problems had an active inequality"
    );
}

#[test]
fn stalled_interior_point_runs_are_retried_and_solved() {
    // Seeds of `random_problem` on which clarabel's homogeneous embedding
    // stalled at the backend's 0.999 step fraction (gap stuck near 1e-3 for
    // 200 iterations, status IterationLimit, wrenches 260 N off); the
    // backend retries once with clarabel's default 0.99 (found by
    // `scan_conic_seeds` over 20000 seeds: 3 stalls, none after the retry).
    for (seed, exact) in [
        (12354711474016694571, false),
        (3559784311035703172, false),
        (4608448956280015584, true),
    ] {
        let p = random_problem(seed);
        let d = dense().solve(&p).unwrap();
        let c = conic(exact).solve(&p).unwrap();
        assert_eq!(c.status, WrenchStatus::Solved, "seed {seed}");
        assert!(
            c.objective <= d.objective * (1.0 + 1e-6) + 1e-9,
            "seed {seed}"
        );
        if !exact {
            for k in 0..2 {
                assert!((d.wrenches[k] - c.wrenches[k]).amax() < 1e-3, "seed {seed}");
            }
        }
    }
}

/// Not a test: scans `SCAN` seeds (default 2000) of `random_problem`, or the
/// comma-separated `SEEDS`, through the three property checks of the conic
/// backend at tolerance `TOL` (default the tests' 1e-10) and prints every
/// case that would fail one. `SCAN=20000 cargo test --release --test
/// qp_wrench scan_conic_seeds -- --ignored --nocapture`.
#[test]
#[ignore]
fn scan_conic_seeds() {
    let n: u64 = std::env::var("SCAN")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(2000);
    let seeds: Vec<u64> = match std::env::var("SEEDS") {
        Ok(v) => v.split(',').map(|x| x.parse().unwrap()).collect(),
        Err(_) => (0..n)
            .map(|s: u64| s.wrapping_mul(0x9E3779B97F4A7C15))
            .collect(),
    };
    let tol: f64 = std::env::var("TOL")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1e-10);
    let conic = |exact: bool| {
        ConicWrenchQp::<2>::new(
            WrenchSettings::default(),
            ConicSettings {
                exact_cone: exact,
                tolerance: tol,
                rows_per_contact: if exact { 7 } else { 11 },
                ..ConicSettings::default()
            },
        )
        .unwrap()
    };
    let mut failures = 0;
    for seed in seeds {
        let p = random_problem(seed);
        let d = dense().solve(&p).unwrap();
        let c = conic(false).solve(&p).unwrap();
        let e = conic(true).solve(&p).unwrap();
        let dw = (0..2)
            .map(|k| (d.wrenches[k] - c.wrenches[k]).amax())
            .fold(0.0, f64::max);
        let rel = (d.objective - c.objective).abs() / (1.0 + d.objective.abs());
        let worse = e.objective > d.objective * (1.0 + 1e-6) + 1e-9;
        if c.status != WrenchStatus::Solved
            || e.status != WrenchStatus::Solved
            || dw >= 1e-3
            || rel >= 1e-5
            || worse
            || e.body_wrench_error.amax() >= 1e-5
        {
            failures += 1;
            println!(
                "seed {seed}: linearized {:?} ({} it), |dw| {dw:.2e}, rel {rel:.2e}; exact {:?}, worse {worse}, body error {:.2e}",
                c.status,
                c.iterations,
                e.status,
                e.body_wrench_error.amax()
            );
        }
    }
    println!("{failures} failing cases");
}
