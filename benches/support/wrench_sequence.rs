//! The two-foot contact-wrench problem and its drifting 1 kHz sequence,
//! shared by `benches/wrench_qp.rs` and `examples/export_wrench_qp.rs` so
//! that the peers' timings (benches/qp_peers.py) use the very data the
//! criterion bench times.

use balance_core::Vec3;
use balance_core::contact::{Contact, ContactSet, Wrench};
use balance_core::math::ConvexPolygon;
use balance_core::optimize::WrenchProblem;
use nalgebra::Matrix3;

/// Two HOAP-2 feet 0.2 m apart under a 294 N body wrench.
pub fn problem() -> WrenchProblem<2> {
    let bos = ConvexPolygon::rectangle(-0.040, 0.058, -0.0315, 0.0315).unwrap();
    let mut s = ContactSet::<2>::new();
    for y in [0.1, -0.1] {
        s.insert(
            Contact::plane(Vec3::new(0.0, y, 0.0), Matrix3::identity(), bos, 0.6, 0.02)
                .unwrap()
                .with_min_normal_force(5.0)
                .unwrap(),
        )
        .unwrap();
    }
    WrenchProblem::new(
        s,
        Wrench::new(0.0, 0.0, 294.0, 0.0, 0.0, 0.0),
        Vec3::new(0.0, 0.0, 0.6),
    )
}

/// A smooth 1 kHz sway: CoM drifting over the feet, push-like lateral force,
/// occasionally loading one foot to its BoS edge (active inequalities).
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
