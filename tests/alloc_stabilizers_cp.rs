//! The ICP, LRWP/CMP and DCM stabilizers allocate nothing per step.

mod common;

#[global_allocator]
static ALLOC: common::CountingAlloc = common::CountingAlloc;

use balance_core::stabilizer::cmp::{self, CmpMomentum, Lrwp1d, Lrwp2d};
use balance_core::stabilizer::dcm::{self, Dcm};
use balance_core::stabilizer::icp::{self, Icp1d, Icp2d};
use balance_core::{Vec2, Vec3};

#[test]
fn cp_stabilizer_steps_do_not_allocate() {
    let mut icp1 = Icp1d::new(Default::default()).unwrap();
    let mut icp2 = Icp2d::new(Default::default()).unwrap();
    let mut lrwp1 = Lrwp1d::new(Default::default()).unwrap();
    let mut lrwp2 = Lrwp2d::new(Default::default()).unwrap();
    let mut cmpm = CmpMomentum::new(Default::default()).unwrap();
    let mut dcm = Dcm::new(Default::default()).unwrap();
    let (n, acc) = common::allocations_in(|| {
        let mut acc = 0.0;
        for k in 0..2000 {
            let s = 1e-4 * k as f64 - 0.1;
            let r = Vec2::new(s, -0.5 * s);
            let v = Vec2::new(0.3 * s, 0.1);
            acc += icp1.step(s, 0.0).map(|o| o.x_p_ref).unwrap_or(0.0);
            acc += icp1
                .step_from_com(s, 0.1, 0.0)
                .map(|o| o.x_p_ref)
                .unwrap_or(0.0);
            acc += icp2
                .step(&r, &Vec2::zeros())
                .map(|o| o.r_p_ref.x)
                .unwrap_or(0.0);
            acc += icp2
                .step_from_com(&r, &v, &Vec2::zeros())
                .map(|o| o.r_p_ref.y)
                .unwrap_or(0.0);
            acc += lrwp1.step(s, 0.0).map(|o| o.m_c_ref).unwrap_or(0.0);
            acc += lrwp2
                .step(&r, &Vec2::zeros())
                .map(|o| o.m_t_ref.x)
                .unwrap_or(0.0);
            acc += cmpm
                .step(&r, &v, &Vec2::zeros(), &Vec2::zeros(), &r)
                .map(|o| o.pdot_t_ref.x + o.ldot_t_ref.y)
                .unwrap_or(0.0);
            let c = Vec3::new(s, 0.01, 0.27);
            let cd = Vec3::new(0.1, s, 0.0);
            let des = Vec3::new(0.0, 0.0, 0.279);
            acc += dcm
                .step(&c, &cd, &des, &Vec3::zeros())
                .map(|o| o.f_c_ref.z)
                .unwrap_or(0.0);
            acc += dcm
                .step_from_dcm(&c, &(c + cd), &des, &Vec3::zeros())
                .map(|o| o.r_vrp_ref.x)
                .unwrap_or(0.0);
            // Non-finite input is an error, also without allocating.
            acc += icp1.step(f64::NAN, 0.0).map(|o| o.x_p_ref).unwrap_or(0.0);
            acc += dcm
                .step(
                    &Vec3::new(f64::INFINITY, 0.0, 0.0),
                    &cd,
                    &des,
                    &Vec3::zeros(),
                )
                .map(|o| o.f_c_ref.z)
                .unwrap_or(0.0);
            // Analysis helpers and the CMP functions.
            let w = 5.93;
            acc += icp::lag_eigenvalues(w, 0.1 + 1e-4 * k as f64, 0.05)
                .map(|e| e.lambda1.0)
                .unwrap_or(0.0);
            acc += icp::critical_step_time(w, 0.05).unwrap_or(0.0);
            acc += icp::closed_loop_eigenvalues(w, 0.1)
                .map(|e| e[1])
                .unwrap_or(0.0);
            acc += cmp::cmp_2d(&r, &v, 7.0, 9.81).map(|c| c.x).unwrap_or(0.0);
            acc += cmp::cmp_1d(s, 1.0, 7.0, 9.81).unwrap_or(0.0);
            acc += dcm::closed_loop_matrices(w, 5.0)
                .map(|(a, b)| a[(3, 3)] + b[(3, 0)])
                .unwrap_or(0.0);
        }
        acc
    });
    assert!(acc.is_finite());
    assert_eq!(n, 0, "stabilizer steps allocated {n} times");
}
