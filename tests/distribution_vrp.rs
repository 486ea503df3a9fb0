//! VRP-GI (section 5.10.5): no ground-reaction moments in the special state.
#![allow(clippy::needless_range_loop)]

use balance_core::contact::{ContactSet, moment, wrench};
use balance_core::distribution::{DcmGi, DcmGiSettings, vrp_gi};
use balance_core::{GRAVITY, Vec3};
use balance_testkit::contacts::{contact_set, foot};

/// Regression pin (N m): in the state below, with the DCM off the ankle
/// line, DCM-GI's two ankle moments sum to more than this. Measured
/// 2026-12-19 at f138cbd: 5.3 N m. The chapter (5.10.5) claims they are not
/// zero, VRP-GI's are.
const REGRESSION_PIN_DCM_GI_ANKLE_MOMENTS: f64 = 0.1;

#[test]
fn vrp_gi_has_no_ground_reaction_moments_in_the_special_state() {
    let s: ContactSet<4> = contact_set([foot(0.0, -0.05), foot(0.1, 0.05)]);
    let (m, z) = (7.0, 0.279);
    let omega = (GRAVITY / z).sqrt();
    // Double stance, zero rate of angular momentum: the force passes through
    // the CoM and the eCMP = net CoP, which lies on the ankle line (local
    // CoPs at the ankles); the VRP is the eCMP raised by g / omega^2.
    let cop = Vec3::new(0.03, -0.02, 0.0);
    let r_c = Vec3::new(0.05, 0.01, z);
    let r_vrp = cop + Vec3::new(0.0, 0.0, GRAVITY / (omega * omega));
    let f = m * omega * omega * (r_c - cop);
    let body = wrench(&f, &Vec3::zeros());
    let out = vrp_gi(&s, &body, &r_c, &r_vrp).unwrap();
    for k in 0..2 {
        assert!(
            moment(&out.wrenches[k]).norm() < 1e-12,
            "{:?}",
            out.wrenches[k]
        );
    }
    // The DCM of a moving CoM is off the ankle line: the DCM-GI needs ankle moments.
    let v = Vec3::new(0.2, 0.15, 0.0);
    let r_x = r_c + v / omega;
    let dcm = DcmGi::new(DcmGiSettings::default())
        .unwrap()
        .distribute(&s, &body, &r_c, &r_x)
        .unwrap();
    let m_dcm = moment(&dcm.wrenches[0]).norm() + moment(&dcm.wrenches[1]).norm();
    println!("DCM-GI ankle moments in the same state: {m_dcm:.3} N m");
    assert!(m_dcm > REGRESSION_PIN_DCM_GI_ANKLE_MOMENTS, "{m_dcm}");
}
