//! The whole-body per-tick functions allocate nothing.

use balance_core::Vec3;
use balance_core::contact::Wrench;
use balance_core::stabilizer::crb::{CrbInput, CrbSettings, CrbTracking};
use balance_core::wholebody::{BalanceTarget, ConstrainedDynamics, Jsid, SimpleBalanceSettings};
use balance_testkit::allocations_in;
use balance_testkit::robots::Hoap2Stance;

#[test]
fn wholebody_step_does_not_allocate() {
    let mut stance = Hoap2Stance::nominal();
    let mut ctrl = stance.balance_controller(SimpleBalanceSettings::default());
    let Hoap2Stance {
        model,
        mut data,
        q,
        frames,
        set,
    } = stance;
    let mut cd = ConstrainedDynamics::<2>::new(&model, frames).unwrap();
    let mut jsid = Jsid::<2>::new(&model, frames).unwrap();
    let crb = CrbTracking::new(CrbSettings::default()).unwrap();
    let v: Vec<f64> = (0..model.nv).map(|i| 0.01 * (i as f64).sin()).collect();
    let a = vec![0.0; model.nv];
    let target = BalanceTarget::dcm(Vec3::new(0.003, 0.0, 0.279));
    let short_tau = vec![0.0; model.nv - 7];
    let no_bias = [Wrench::zeros(); 2];
    let (n, ok) = allocations_in(|| {
        let mut ok = true;
        for k in 0..50 {
            let out = ctrl.step(q.as_slice(), &v, &set, &target);
            ok &= out.is_ok();
            // The controller's torque, and a wrong-sized one (an error path).
            for (tau, valid) in [(ctrl.torque(), true), (&short_tau[..], false)] {
                let f = cd.solve(&model, &mut data, q.as_slice(), &v, tau, &set, &no_bias);
                ok &= f.is_ok() == valid;
            }
            ok &= jsid
                .compute(&model, &mut data, q.as_slice(), &v, &a, &set, &no_bias)
                .is_ok();
            let r = Vec3::new(0.0, 0.001 * k as f64, 0.279);
            ok &= crb
                .step(&CrbInput::new(
                    r,
                    Vec3::zeros(),
                    r,
                    Vec3::zeros(),
                    Vec3::zeros(),
                ))
                .is_ok();
            // Error paths allocate nothing either.
            ok &= ctrl.step(&q.as_slice()[1..], &v, &set, &target).is_err();
        }
        ok
    });
    assert!(ok);
    assert_eq!(n, 0, "allocations per 50 ticks");
}
