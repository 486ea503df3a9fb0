//! HOAP-2 foot contacts and contact sets, as the distribution, whole-body
//! and model tests use them.

use balance_core::Vec3;
use balance_core::contact::{Contact, ContactSet};
use balance_core::math::ConvexPolygon;
use balance_core::robots::hoap2_foot_bos;
use nalgebra::Matrix3;

/// Friction coefficient of the test feet.
pub const MU: f64 = 0.7;
/// Torsional friction coefficient (m) of the test feet (3.11).
pub const TORSION: f64 = 0.02;
/// Half the lateral distance of the two feet of [`feet`] in the
/// distribution tests (m): ankles 80 mm apart.
pub const HALF_STANCE: f64 = 0.04;

/// The HOAP-2 foot's BoS (58, -40, 31.5, -31.5) mm about the ankle.
pub fn foot_bos() -> ConvexPolygon {
    hoap2_foot_bos().expect("the HOAP-2 foot is a rectangle")
}

/// A HOAP-2 foot in plane contact at `position` (m, world) with contact
/// frame `rotation` (world from contact), friction [`MU`] and [`TORSION`].
pub fn foot_at(position: Vec3, rotation: Matrix3<f64>) -> Contact {
    Contact::plane(position, rotation, foot_bos(), MU, TORSION).expect("a valid foot contact")
}

/// A world-aligned HOAP-2 foot with its ankle at `(x, y, 0)` (m).
pub fn foot(x: f64, y: f64) -> Contact {
    foot_at(Vec3::new(x, y, 0.0), Matrix3::identity())
}

/// A point contact (a hand) at `position` (m, world), world-aligned,
/// friction 0.5.
pub fn hand(position: Vec3) -> Contact {
    Contact::point(position, Matrix3::identity(), 0.5).expect("a valid point contact")
}

/// The contacts in slots `0, 1, ...` of a set of capacity `N`.
pub fn contact_set<const N: usize>(contacts: impl IntoIterator<Item = Contact>) -> ContactSet<N> {
    let mut s = ContactSet::new();
    for c in contacts {
        s.insert(c).expect("capacity");
    }
    s
}

/// Two world-aligned feet `2 half_width` apart, ankles on the y axis: the
/// right foot (y = -half_width) in slot 0, the left in slot 1.
pub fn feet<const N: usize>(half_width: f64) -> ContactSet<N> {
    contact_set([foot(0.0, -half_width), foot(0.0, half_width)])
}
