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
