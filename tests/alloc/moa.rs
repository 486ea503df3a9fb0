//! The MOA set of section 5.7 allocates nothing: not the per-tick
//! regulator step and membership tests, not the LP solve, and (since the
//! `no_std` build has no allocator at all) not the construction either.

use balance_core::math::ConvexPolygon;
use balance_core::math::discrete::{Discretization, euler, zoh};
use balance_core::math::lp::{DenseLp, LpOutcome, LpSettings};
use balance_core::stability::moa::{
    MoaSet, MoaSettings, lip_omega, planar_gain_matrix, planar_lip_closed_loop, planar_lip_moa,
    planar_lip_state_space,
};
use balance_core::stabilizer::moa_regulator::{
    MoaRegulator, MoaRegulatorSettings, VerticalForceLaw, VerticalForceSettings,
};
use balance_testkit::allocations_in;
use nalgebra::Vector4;

#[test]
fn moa_construction_does_not_allocate() {
    let (n, ok) = allocations_in(|| {
        let w = lip_omega(0.279, 0.0, 9.81).unwrap();
        let (a, b) = planar_lip_state_space(w).unwrap();
        let _ = euler(&a, &b, 0.005).unwrap();
        let _ = zoh(&a, &b, 0.005).unwrap();
        let k = planar_gain_matrix(-7.0, -5.0 / w, -7.0, -5.0 / w);
        let bos = ConvexPolygon::rectangle(-0.040, 0.058, -0.0315, 0.0315).unwrap();
        let da = planar_lip_closed_loop(w, 0.005, &k, Discretization::Euler).unwrap();
        let set = MoaSet::<4, 128>::new(
            &da,
            &k,
            bos.normals(),
            bos.offsets(),
            &MoaSettings::default(),
        )
        .unwrap();
        let omegas = [w * 1.02, w * 1.01, w * 0.99, w];
        let tv = planar_lip_moa::<128, 8>(
            &omegas,
            w,
            0.005,
            &k,
            &bos,
            Discretization::Euler,
            &MoaSettings::default(),
        )
        .unwrap();
        let reg = MoaRegulator::<128>::new(&MoaRegulatorSettings::default()).unwrap();
        set.len() == 72 && !tv.is_empty() && reg.set().len() == 72
    });
    assert!(ok);
    assert_eq!(n, 0, "MOA construction allocated {n} times");
}

#[test]
fn moa_step_membership_and_lp_do_not_allocate() {
    let mut reg = MoaRegulator::<128>::new(&MoaRegulatorSettings::default()).unwrap();
    let law = VerticalForceLaw::new(&VerticalForceSettings::default()).unwrap();
    let mut lp = DenseLp::<4, 64>::new();
    for (s, a) in reg.set().rows().iter().zip(reg.set().offsets()).take(64) {
        lp.push(s, *a).unwrap();
    }
    let (n, acc) = allocations_in(|| {
        let mut acc = 0.0;
        for i in 0..1000 {
            let t = i as f64 * 1e-3;
            let x = Vector4::new(0.02 * t.sin(), 0.1 * t.cos(), -0.01 * t, 0.05 * t.sin());
            let out = reg.step(&x).unwrap();
            acc += out.margin + out.zmp.x + f64::from(u8::from(out.admissible));
            acc += reg.margin(&x).unwrap();
            acc += f64::from(u8::from(reg.is_admissible(&x).unwrap()));
            acc += f64::from(u8::from(reg.set().contains(&x).unwrap()));
            acc += law
                .force(0.279 + 0.01 * t, 0.0, 0.279, 0.0, 0.0)
                .unwrap()
                .force;
            if i % 50 == 0
                && let LpOutcome::Optimal { value, .. } =
                    lp.maximize(&x, &LpSettings::default()).unwrap()
            {
                acc += value;
            }
        }
        acc
    });
    assert!(acc.is_finite());
    assert_eq!(n, 0, "MOA step / membership / LP allocated {n} times");
}
