//! The relaxed contact-wrench problem (5.181) on the dense backend, which
//! solves it as the strict QP with soft equalities (`DenseQp::solve_soft`,
//! the F_SD rows written about the world origin): it matches an explicitly
//! assembled penalty QP (`H + 2 C^T W C`, `g = -2 C^T W F_ref`, C about the
//! CoM), agrees with clarabel on the linearized problem, and reports the true
//! objective value `c_CW + c_CoP + c_SD` (constant term included, so never
//! negative).

use balance_core::contact::{ContactSet, Wrench, contact_map_block};
use balance_core::optimize::wrench::contact_cost_block;
use balance_core::optimize::{
    DenseQp, DenseQpSettings, QpProblem, QpStatus, TwoFootDenseWrenchQp, WrenchBackend,
    WrenchProblem, WrenchSettings, WrenchSolution, WrenchStatus,
};
use balance_core::{Vec2, Vec3};
use balance_testkit::Rng;
use balance_testkit::wrench_qp::{MASS_G, conic, dense, foot, random_rotation, warm_and_cold};
use nalgebra::{Matrix6, SMatrix, SVector};
use proptest::prelude::*;

/// Two rotated feet and a body wrench beyond what they can produce (lateral
/// force up to 2.5 mu f_n, a moment beyond the BoS): strict is infeasible.
fn infeasible_problem(seed: u64) -> WrenchProblem<2> {
    let mut r = Rng::new(seed);
    let mut s = ContactSet::<2>::new();
    for (y, x) in [(0.1, 0.0), (-0.1, 0.02)] {
        let rot = random_rotation(&mut r);
        s.insert(foot(Vec3::new(x, y, 0.01 * r.next()), rot, 0.6))
            .unwrap();
    }
    let fz = MASS_G * (1.0 + 0.2 * r.next());
    let lateral = 0.6 * fz * (1.2 + 1.3 * r.next().abs());
    let ang = 3.0 * r.next();
    let body = Wrench::new(
        lateral * ang.cos(),
        lateral * ang.sin(),
        fz,
        40.0 * r.next(),
        40.0 * r.next(),
        5.0 * r.next(),
    );
    let mut p = WrenchProblem::new(s, body, Vec3::new(0.02 * r.next(), 0.05 * r.next(), 0.6));
    p.cop_reference = [Vec2::new(0.01 * r.next(), 0.0), Vec2::zeros()];
    p
}

/// `c_CW + c_CoP + c_SD` of (5.180)/(5.181) evaluated from the wrenches.
fn true_objective(s: &WrenchSettings, p: &WrenchProblem<2>, sol: &WrenchSolution<2>) -> f64 {
    let mut c = 0.0;
    let mut err = -p.body_wrench;
    for (k, ct) in p.contacts.iter_active() {
        let q = contact_cost_block(s, &ct.rotation, &p.cop_reference[k]);
        let w = sol.wrenches[k];
        c += (w.transpose() * q * w)[0];
        err += contact_map_block(&ct.position, &p.reference_point) * w;
    }
    c + err
        .iter()
        .zip(s.sd_weight.iter())
        .map(|(e, w)| w * e * e)
        .sum::<f64>()
}

/// The relaxed QP assembled the direct way (about the CoM, no soft
/// equalities) and solved by a separate dense solver without equalities.
fn explicit_relaxed(qp: &TwoFootDenseWrenchQp, p: &WrenchProblem<2>) -> SVector<f64, 12> {
    let (h, strict) = qp.strict_qp();
    let w = Matrix6::from_diagonal(&WrenchSettings::default().sd_weight) * 2.0;
    let mut c = SMatrix::<f64, 6, 12>::zeros();
    for (k, ct) in p.contacts.iter_active() {
        c.fixed_view_mut::<6, 6>(0, 6 * k)
            .copy_from(&contact_map_block(&ct.position, &p.reference_point));
    }
    let hr = h + c.transpose() * w * c;
    let mut rp = QpProblem::<12, 0, 22>::zeros();
    rp.g = -(c.transpose() * w * p.body_wrench);
    rp.a_in = strict.a_in;
    rp.b_in = strict.b_in;
    let mut s = DenseQp::<12, 0, 22>::new(DenseQpSettings::default()).unwrap();
    s.set_hessian(&hr).unwrap();
    let info = s.solve(&rp).unwrap();
    assert_eq!(info.status, QpStatus::Solved);
    s.solution().unwrap()
}

proptest! {
    #[test]
    fn soft_equality_relaxation_matches_the_explicit_penalty_qp(seed in any::<u64>()) {
        let p = infeasible_problem(seed);
        let mut qp = dense();
        let s = qp.solve(&p).unwrap();
        prop_assert_eq!(s.status, WrenchStatus::Relaxed);
        let x = explicit_relaxed(&qp, &p);
        for k in 0..2 {
            let xk = SVector::<f64, 6>::from_fn(|i, _| x[6 * k + i]);
            // Forces of hundreds of N: 1e-7 relative.
            prop_assert!((s.wrenches[k] - xk).amax() < 1e-7 * (1.0 + xk.amax()),
                "{:?} vs {:?}", s.wrenches[k], xk);
        }
        let truth = true_objective(&WrenchSettings::default(), &p, &s);
        prop_assert!(truth > 0.0);
        prop_assert!((s.objective - truth).abs() <= 1e-9 * (1.0 + truth),
            "reported {} true {}", s.objective, truth);
    }

    #[test]
    fn relaxed_dense_agrees_with_clarabel_on_the_linearized_problem(seed in any::<u64>()) {
        let p = infeasible_problem(seed);
        let d = dense().solve(&p).unwrap();
        let c = conic(false, 1e-9).solve(&p).unwrap();
        prop_assert_eq!(d.status, WrenchStatus::Relaxed);
        prop_assert_eq!(c.status, WrenchStatus::Relaxed);
        let rel = (d.objective - c.objective).abs() / (1.0 + d.objective.abs());
        prop_assert!(rel < 1e-5, "objectives {} vs {}", d.objective, c.objective);
        let truth = true_objective(&WrenchSettings::default(), &p, &c);
        prop_assert!((c.objective - truth).abs() <= 1e-6 * (1.0 + truth),
            "clarabel reported {} true {}", c.objective, truth);
    }

    #[test]
    fn warm_and_cold_relaxed_solves_agree(seed in any::<u64>()) {
        let p0 = infeasible_problem(seed);
        for (a, b) in warm_and_cold(&p0, 10, 0.1, Vec3::new(0.01, -0.01, 0.0)) {
            prop_assert_eq!(a.status, b.status);
            for k in 0..2 {
                prop_assert!((a.wrenches[k] - b.wrenches[k]).amax() < 1e-7 * (1.0 + b.wrenches[k].amax()));
            }
        }
    }
}
