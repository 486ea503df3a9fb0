//! The dense QP backend and the dense contact-wrench solver allocate nothing
//! per call (cold, warm and relaxed-fallback solves).

use balance_core::contact::Wrench;
use balance_core::optimize::{DenseQp, DenseQpSettings, QpProblem, WrenchBackend, WrenchStatus};
use balance_testkit::allocations_in;
use balance_testkit::wrench_qp::{dense, problem};
use nalgebra::{SMatrix, SVector};

#[test]
fn dense_qp_solve_does_not_allocate() {
    let mut qp = DenseQp::<4, 1, 6>::new(DenseQpSettings::default()).unwrap();
    qp.set_hessian(&(SMatrix::<f64, 4, 4>::identity() * 2.0))
        .unwrap();
    let mut p = QpProblem::<4, 1, 6>::zeros();
    p.a_eq = SMatrix::from_fn(|_, j| 1.0 + j as f64);
    p.b_eq = SVector::from([1.0]);
    p.a_in = SMatrix::from_fn(|i, j| if i % 4 == j { 1.0 } else { 0.0 });
    p.b_in = SVector::from_fn(|i, _| 0.1 * i as f64);
    let (n, acc) = allocations_in(|| {
        let mut acc = 0.0;
        for k in 0..1000 {
            p.g = SVector::from_fn(|i, _| (k as f64 * 0.01 + i as f64).sin());
            let info = qp.solve(&p).unwrap();
            acc += info.objective + qp.solution().map(|x| x[0]).unwrap_or(0.0);
        }
        acc
    });
    assert!(acc.is_finite());
    assert_eq!(n, 0, "dense QP allocated {n} times");
}

#[test]
fn dense_wrench_solve_does_not_allocate() {
    let mut solver = dense();
    let mut p = problem();
    let (n, count) = allocations_in(|| {
        let mut relaxed = 0;
        for k in 0..1000 {
            let t = k as f64 * 1e-3;
            p.body_wrench = Wrench::new(
                10.0 * t.sin(),
                5.0 * t.cos(),
                294.0,
                2.0 * t.sin(),
                3.0 * t,
                0.1,
            );
            if k % 100 == 0 {
                // Infeasible request: exercises the relaxed fallback.
                p.body_wrench[0] = 1000.0;
            }
            let s = solver.solve(&p).unwrap();
            if s.status == WrenchStatus::Relaxed {
                relaxed += 1;
            }
        }
        relaxed
    });
    assert_eq!(count, 10);
    assert_eq!(n, 0, "dense wrench QP allocated {n} times");
}
