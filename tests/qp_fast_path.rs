//! The per-tick fast path of the dense contact-wrench QP (rows and Hessian
//! reused while the contacts are unchanged, only the equality rows refilled)
//! gives exactly the solutions of the full rebuild on every tick, along random
//! drifting sequences with contact changes (rotations, friction, a lifted
//! foot, CoP references) in between.

use balance_core::contact::{Contact, ContactSet, Wrench};
use balance_core::optimize::{WrenchBackend, WrenchProblem, WrenchStatus};
use balance_core::{Vec2, Vec3};
use balance_testkit::Rng;
use balance_testkit::wrench_qp::{dense, foot, random_rotation};
use proptest::prelude::*;

/// A foot with a random rotation at `(0, y, 0)`, friction `mu`.
fn random_foot(r: &mut Rng, y: f64, mu: f64) -> Contact {
    foot(Vec3::new(0.0, y, 0.0), random_rotation(r), mu)
}

proptest! {
    #[test]
    fn fast_path_equals_full_rebuild(seed in any::<u64>()) {
        let mut r = Rng::new(seed);
        let mut s = ContactSet::<2>::new();
        s.insert(random_foot(&mut r, 0.1, 0.6)).unwrap();
        s.insert(random_foot(&mut r, -0.1, 0.6)).unwrap();
        let mut p = WrenchProblem::new(
            s,
            Wrench::new(0.0, 0.0, 294.0, 0.0, 0.0, 0.0),
            Vec3::new(0.0, 0.0, 0.6),
        );
        let mut fast = dense();
        let mut full = fast.clone();
        let phase: [f64; 8] = core::array::from_fn(|_| 3.0 * r.next());
        let mut statuses = [0usize; 2];
        for k in 0..200 {
            // Contact changes every 40 ticks: new rotation, friction, a lifted
            // (inactive) foot, a CoP reference.
            match k {
                40 => p.contacts.replace(1, random_foot(&mut r, -0.1, 0.6)).unwrap(),
                80 => p.contacts.replace(0, random_foot(&mut r, 0.1, 0.4)).unwrap(),
                120 => p.contacts.set_active(1, false).unwrap(),
                150 => p.contacts.set_active(1, true).unwrap(),
                170 => p.cop_reference[0] = Vec2::new(0.01, -0.005),
                _ => {}
            }
            // The drift grows from the static stance (solved) to a sway that
            // loads one foot to its BoS edge and beyond (relaxed ticks).
            let t = k as f64 * 2e-3;
            let amp = k as f64 / 200.0;
            p.reference_point = Vec3::new(
                amp * 0.02 * (1.3 * t + phase[0]).sin(),
                amp * 0.08 * (0.7 * t + phase[1]).sin(),
                0.6,
            );
            p.body_wrench = Wrench::new(
                amp * 20.0 * (2.1 * t + phase[2]).sin(),
                amp * 15.0 * (1.7 * t + phase[3]).cos(),
                294.0 + amp * 30.0 * (3.0 * t + phase[4]).sin(),
                amp * 4.0 * (0.9 * t + phase[5]).sin(),
                amp * 6.0 * (1.1 * t + phase[6]).cos(),
                amp * 0.5 * (0.5 * t + phase[7]).sin(),
            );
            full.invalidate();
            let a = fast.solve(&p).unwrap();
            let b = full.solve(&p).unwrap();
            // Same data, same solver state: bitwise the same answer.
            prop_assert_eq!(a.status, b.status, "tick {}", k);
            prop_assert_eq!(a.wrenches, b.wrenches, "tick {}", k);
            prop_assert_eq!(a.iterations, b.iterations, "tick {}", k);
            prop_assert_eq!(a.active_inequalities, b.active_inequalities, "tick {}", k);
            statuses[usize::from(a.status == WrenchStatus::Solved)] += 1;
        }
        // The sequence exercises solved ticks.
        prop_assert!(statuses[1] > 0);
    }
}
