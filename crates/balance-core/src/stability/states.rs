//! The discrete states (A)-(D) of section 5.3.3 (Fig. 5.3), from the
//! relative positions of the gCoM `x_g`, the xCoM `x_ex` and the CoP `x_p`
//! within the BoS.
//!
//! The chapter defines the states for a positive gCoM velocity (`x_g <
//! x_ex`), with `l_f` the front boundary:
//!
//! - (A) `x_g < x_ex < x_p < l_f`: the gCoM never reaches the CoP;
//! - (B) `x_g < x_p < x_ex < l_f`: not time-critical;
//! - (C) `x_p < x_g < x_ex < l_f`: time-critical (critical time (5.10));
//! - (D) `x_p = l_f < x_ex`: the foot rolls about its front edge.
//!
//! States with a negative velocity are classified as the mirror images
//! (`x -> -x`, the rear boundary becomes the front one), and the result
//! carries the [`MotionDirection`]. The classes are a partition of all
//! inputs; the chapter's strict inequalities are completed as follows
//! (documented per variant): ties `x_ex = x_p` go to (A) (the xCoM is at
//! rest at the CoP), ties `x_g = x_p` to (C) (no deceleration left), an xCoM
//! exactly on the front boundary still counts as inside ((5.2) is closed),
//! and an xCoM beyond the front boundary while the CoP has not reached it
//! is [`DiscreteState::Beyond`] (the transition from (C) to (D)). With zero
//! velocity the direction is that of the acceleration (5.5), `x_g - x_p`;
//! with zero velocity at the CoP the state is
//! [`DiscreteState::Equilibrium`].

use crate::error::check_finite;
use crate::math::ConvexPolygon;
use crate::stability::region::Interval;
use crate::{Error, Result, Vec2};

/// Direction of the gCoM motion along the analysed axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MotionDirection {
    /// Toward the front end (`x_max`, `+l_f`): the chapter's `xdot_g > 0`.
    Positive,
    /// Toward the rear end: the mirror image of the chapter's states.
    Negative,
    /// At rest at the CoP (only with [`DiscreteState::Equilibrium`]).
    None,
}

/// The discrete states of Fig. 5.3 (in the direction of motion).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DiscreteState {
    /// (A) `x_g < x_ex <= x_p`, xCoM inside: the gCoM stops before the CoP
    /// and reverses.
    A,
    /// (B) `x_g < x_p < x_ex`, xCoM inside: the gCoM will pass the CoP;
    /// action not time-critical.
    B,
    /// (C) `x_p <= x_g < x_ex`, xCoM inside: accelerating toward the
    /// boundary; a time-critical action is needed.
    C,
    /// (D) `x_p >= l_f`, `x_ex > l_f`: CoP on the front boundary and xCoM
    /// beyond it (the foot rolls); only angular momentum or a change of BoS
    /// helps.
    D,
    /// xCoM beyond the front boundary while the CoP is still inside: the CoP
    /// has not yet reached the edge (transition (C) -> (D)). Not named in the
    /// chapter.
    Beyond,
    /// At rest at the CoP (`x_g = x_ex = x_p`).
    Equilibrium,
}

/// A classification: the state in the direction of motion, and that
/// direction.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Classification {
    /// The discrete state, as in Fig. 5.3 after mirroring to positive motion.
    pub state: DiscreteState,
    /// The direction of motion the state refers to.
    pub direction: MotionDirection,
}

/// Classifies `(x_g, x_ex, x_p)` (m) with respect to the BoS `[x_min,
/// x_max]` into the states of section 5.3.3 (see the module docs for the
/// handling of ties and of negative velocity).
///
/// ```
/// use balance_core::stability::{region::Interval, states::{classify, DiscreteState, MotionDirection}};
/// let bos = Interval::symmetric(0.096).unwrap();
/// assert_eq!(classify(&bos, 0.0, 0.02, 0.03).unwrap().state, DiscreteState::A);
/// assert_eq!(classify(&bos, 0.0, 0.04, 0.03).unwrap().state, DiscreteState::B);
/// assert_eq!(classify(&bos, 0.04, 0.06, 0.03).unwrap().state, DiscreteState::C);
/// assert_eq!(classify(&bos, 0.05, 0.1, 0.096).unwrap().state, DiscreteState::D);
/// // Mirror image of (C), moving backward.
/// let c = classify(&bos, -0.04, -0.06, -0.03).unwrap();
/// assert_eq!((c.state, c.direction), (DiscreteState::C, MotionDirection::Negative));
/// ```
pub fn classify(bos: &Interval, x_g: f64, x_ex: f64, x_p: f64) -> Result<Classification> {
    check_finite!(x_g, x_ex, x_p);
    let direction = if x_ex > x_g {
        MotionDirection::Positive
    } else if x_ex < x_g {
        MotionDirection::Negative
    } else if x_g > x_p {
        // At rest: the acceleration omega^2 (x_g - x_p) of (5.5) sets the
        // direction the gCoM starts to move in.
        MotionDirection::Positive
    } else if x_g < x_p {
        MotionDirection::Negative
    } else {
        return Ok(Classification {
            state: DiscreteState::Equilibrium,
            direction: MotionDirection::None,
        });
    };
    // Mirror to positive motion: x -> -x, front boundary -x_min.
    let (g, e, p, front) = match direction {
        MotionDirection::Negative => (-x_g, -x_ex, -x_p, -bos.min()),
        _ => (x_g, x_ex, x_p, bos.max()),
    };
    let state = if e > front {
        if p >= front {
            DiscreteState::D
        } else {
            DiscreteState::Beyond
        }
    } else if e <= p {
        DiscreteState::A
    } else if g < p {
        DiscreteState::B
    } else {
        DiscreteState::C
    };
    Ok(Classification { state, direction })
}

/// Classifies a 2D state along the direction `dir` (any nonzero length;
/// typically the gCoM velocity or the push direction): the points `r_g`,
/// `r_ex`, `r_p` (m) are projected onto the unit direction `u`, and the BoS
/// extent along it is `[-h(-u), h(u)]` with the polygon's support function
/// `h`. Then as [`classify`].
///
/// ```
/// use balance_core::{math::ConvexPolygon, stability::states::{classify_along, DiscreteState}, Vec2};
/// let foot = ConvexPolygon::rectangle(-0.040, 0.058, -0.0315, 0.0315).unwrap();
/// let c = classify_along(&foot, &Vec2::new(0.0, 0.0), &Vec2::new(0.0, 0.04),
///                        &Vec2::new(0.0, 0.0315), &Vec2::y()).unwrap();
/// assert_eq!(c.state, DiscreteState::D);
/// ```
pub fn classify_along(
    bos: &ConvexPolygon,
    r_g: &Vec2,
    r_ex: &Vec2,
    r_p: &Vec2,
    dir: &Vec2,
) -> Result<Classification> {
    check_finite!(r_g, r_ex, r_p, dir);
    let len = dir.norm();
    if !(len.is_finite() && len > 0.0) {
        return Err(Error::InvalidSetting {
            name: "dir",
            reason: "must be nonzero and of finite length",
        });
    }
    let u = dir / len;
    let extent = Interval::new(-bos.support(&-u), bos.support(&u))?;
    classify(&extent, u.dot(r_g), u.dot(r_ex), u.dot(r_p))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stability::points::{lip_closed_form, xcom};
    use proptest::prelude::*;

    fn bos() -> Interval {
        Interval::symmetric(0.096).unwrap()
    }

    /// [`classify`] on the symmetric BoS of (5.17).
    fn c(x_g: f64, x_ex: f64, x_p: f64) -> Classification {
        classify(&bos(), x_g, x_ex, x_p).unwrap()
    }

    #[test]
    fn chapter_states_with_positive_velocity() {
        for ((g, e, p), state) in [
            ((0.0, 0.02, 0.03), DiscreteState::A),
            ((0.0, 0.04, 0.03), DiscreteState::B),
            ((0.04, 0.06, 0.03), DiscreteState::C),
            ((0.05, 0.1, 0.096), DiscreteState::D),
            ((0.05, 0.1, 0.05), DiscreteState::Beyond),
        ] {
            let s = c(g, e, p);
            assert_eq!(s.state, state, "{g} {e} {p}");
            assert_eq!(s.direction, MotionDirection::Positive, "{g} {e} {p}");
        }
    }

    #[test]
    fn mirrored_states_use_the_rear_boundary() {
        let b = Interval::new(-0.040, 0.058).unwrap();
        let c = |g, e, p| classify(&b, g, e, p).unwrap();
        let d = c(-0.03, -0.05, -0.040);
        assert_eq!(d.state, DiscreteState::D);
        assert_eq!(d.direction, MotionDirection::Negative);
        // -0.05 would be inside for the front bound 0.058, but not the rear.
        assert_eq!(c(-0.03, -0.05, -0.02).state, DiscreteState::Beyond);
        assert_eq!(c(0.0, -0.01, -0.02).state, DiscreteState::A);
    }

    #[test]
    fn ties_and_rest() {
        assert_eq!(c(0.0, 0.0, 0.0).state, DiscreteState::Equilibrium);
        assert_eq!(c(0.0, 0.0, 0.0).direction, MotionDirection::None);
        // At rest ahead of the CoP: about to accelerate forward, (C).
        let r = c(0.02, 0.02, 0.0);
        assert_eq!(
            (r.state, r.direction),
            (DiscreteState::C, MotionDirection::Positive)
        );
        // At the CP: (A).
        assert_eq!(c(0.0, 0.03, 0.03).state, DiscreteState::A);
        // xCoM on the front boundary counts as inside.
        assert_eq!(c(0.05, 0.096, 0.03).state, DiscreteState::C);
    }

    #[test]
    fn transitions_a_to_b_to_c_along_a_trajectory() {
        // Chapter: from (A) the gCoM reverses and invokes (B) (in the mirrored
        // sense), and from (B) the gCoM passes the CoP into (C). Follow a
        // trajectory with constant CoP from a (B) state and check it enters (C).
        let w = 5.93;
        let (x0, v0, x_p) = (0.0, 0.2, 0.02);
        let first = classify(&bos(), x0, xcom(x0, v0, w).unwrap(), x_p).unwrap();
        assert_eq!(first.state, DiscreteState::B);
        let mut seen_c = false;
        for k in 1..200 {
            let (x, v) = lip_closed_form(x0, v0, x_p, w, 0.005 * k as f64).unwrap();
            let s = classify(&bos(), x, xcom(x, v, w).unwrap(), x_p)
                .unwrap()
                .state;
            assert!(matches!(
                s,
                DiscreteState::B | DiscreteState::C | DiscreteState::Beyond
            ));
            seen_c |= s == DiscreteState::C;
        }
        assert!(seen_c);
        // From (A) (CP ahead of the xCoM): the motion reverses; mirrored it
        // is a backward-moving state.
        let (x0, v0, x_p) = (0.0, 0.1, 0.05);
        assert_eq!(
            classify(&bos(), x0, xcom(x0, v0, w).unwrap(), x_p)
                .unwrap()
                .state,
            DiscreteState::A
        );
        let (x, v) = lip_closed_form(x0, v0, x_p, w, 1.0).unwrap();
        let later = classify(&bos(), x, xcom(x, v, w).unwrap(), x_p).unwrap();
        assert_eq!(later.direction, MotionDirection::Negative);
    }

    #[test]
    fn along_direction_projects_onto_support_extent() {
        let foot = ConvexPolygon::rectangle(-0.040, 0.058, -0.0315, 0.0315).unwrap();
        let v = |x, y| Vec2::new(x, y);
        // Along -x: the rear edge at 0.040 is the front boundary.
        let c = classify_along(
            &foot,
            &v(-0.01, 0.0),
            &v(-0.045, 0.0),
            &v(-0.04, 0.0),
            &v(-2.0, 0.0),
        )
        .unwrap();
        assert_eq!(
            (c.state, c.direction),
            (DiscreteState::D, MotionDirection::Positive)
        );
        // Diagonal: extent along (1,1)/sqrt2 is (0.058 + 0.0315)/sqrt2.
        let u = v(1.0, 1.0);
        let h = (0.058 + 0.0315) / 2f64.sqrt();
        let r_ex = u.normalize() * (h - 1e-4);
        let c = classify_along(&foot, &v(0.0, 0.0), &r_ex, &v(-0.01, 0.0), &u).unwrap();
        assert_eq!(c.state, DiscreteState::C);
        let r_ex = u.normalize() * (h + 1e-4);
        let c = classify_along(&foot, &v(0.0, 0.0), &r_ex, &v(-0.01, 0.0), &u).unwrap();
        assert_eq!(c.state, DiscreteState::Beyond);
        assert!(classify_along(&foot, &v(0.0, 0.0), &r_ex, &v(0.0, 0.0), &v(0.0, 0.0)).is_err());
    }

    proptest! {
        #[test]
        fn no_panic_on_any_input(
            a in prop::num::f64::ANY, b in prop::num::f64::ANY,
            c in prop::num::f64::ANY, d in prop::num::f64::ANY,
        ) {
            let _ = classify(&bos(), a, b, c);
            let foot = ConvexPolygon::rectangle(-0.040, 0.058, -0.0315, 0.0315).unwrap();
            let _ = classify_along(&foot, &Vec2::new(a, b), &Vec2::new(c, d), &Vec2::new(d, a), &Vec2::new(b, c));
        }

        #[test]
        fn mirror_symmetry(g in -0.2..0.2f64, e in -0.2..0.2f64, p in -0.096..0.096f64) {
            let s = classify(&bos(), g, e, p).unwrap();
            let m = classify(&bos(), -g, -e, -p).unwrap();
            prop_assert_eq!(s.state, m.state);
        }
    }
}
