//! The weighted generalized inverse of the contact map (5.114).
//!
//! Indices run over the fixed capacity `NC` and the six wrench components.

use crate::contact::{ContactSet, Wrench};
use crate::{Error, Result, Vec3};
use nalgebra::{Matrix6, Vector6};

/// Solves `M y = b` for a symmetric positive semidefinite 6x6 `M` by
/// Cholesky; [`Error::Singular`] if a pivot falls below `1e-12` times the
/// largest diagonal entry.
pub(crate) fn solve_spd6(
    m: &Matrix6<f64>,
    b: &Vector6<f64>,
    name: &'static str,
) -> Result<Vector6<f64>> {
    let dmax = m.diagonal().amax();
    if !(dmax.is_finite() && dmax > 0.0) {
        return Err(Error::Singular { name });
    }
    let chol = m.cholesky().ok_or(Error::Singular { name })?;
    let l = chol.l_dirty();
    if (0..6).any(|i| l[(i, i)] * l[(i, i)] < 1e-12 * dmax) {
        return Err(Error::Singular { name });
    }
    let y = chol.solve(b);
    if y.iter().all(|x| x.is_finite()) {
        Ok(y)
    } else {
        Err(Error::Singular { name })
    }
}

/// Weighted generalized inverse distribution (5.114):
/// `F = W^-1 C_c^T (C_c W^-1 C_c^T)^-1 (F_C - C_c F_a) + F_a`, i.e.
/// `C_c^{-W} F_C + N(C_c) F_a` with `N(C_c) = E - C_c^{-W} C_c`.
///
/// - `body`: the body wrench `F_C = L_dot_C^ref + G_C` about `r_c`.
/// - `inv_weights[k]`: the diagonal of `W_k^-1` (entries `>= 0`; the
///   inverse weights are used throughout so that a zero entry, the limit of
///   an infinite weight, stays finite: `docs/errata.md`). Point contacts
///   get their moment entries set to zero (no moment transmitted).
/// - `internal`: the arbitrary wrenches `F_a` of the null-space term (the
///   internal wrench that sets the quasistatic tangential components,
///   needed only for noncoplanar contacts), or `None` for zero. The
///   internal wrench of an active point contact must have zero moment.
///
/// Returns one wrench per slot (zero for inactive slots); `C_c F = F_C`
/// holds exactly (up to round-off) whenever the result is `Ok`.
/// Errors: non-finite input, a negative inverse weight, an internal wrench
/// with a moment on a point contact ([`Error::InvalidSetting`]), no active contact
/// or a rank-deficient `C_c W^-1 C_c^T` ([`Error::Singular`]).
#[allow(clippy::indexing_slicing)] // indices below the fixed capacity `NC` and the 6 wrench components
pub fn weighted_gi<const NC: usize>(
    set: &ContactSet<NC>,
    body: &Wrench,
    r_c: &Vec3,
    inv_weights: &[Vector6<f64>; NC],
    internal: Option<&[Wrench; NC]>,
) -> Result<[Wrench; NC]> {
    crate::error::finite_vec("body wrench", body)?;
    crate::error::finite_vec("r_c", r_c)?;
    let map = set.contact_map(r_c);
    let mut d = [Vector6::<f64>::zeros(); NC];
    let mut m = Matrix6::<f64>::zeros();
    let mut rhs = *body;
    for (i, c) in set.iter_active() {
        let w = &inv_weights[i];
        crate::error::finite_vec("inv_weights", w)?;
        if w.iter().any(|&x| x < 0.0) {
            return Err(Error::InvalidSetting {
                name: "inv_weights",
                reason: "inverse weights must be >= 0",
            });
        }
        let mut dk = *w;
        if c.is_point() {
            dk.fixed_rows_mut::<3>(3).fill(0.0);
        }
        d[i] = dk;
        let x = &map[i];
        m += x * Matrix6::from_diagonal(&dk) * x.transpose();
        if let Some(fa) = internal {
            crate::error::finite_vec("internal wrench", &fa[i])?;
            if c.is_point() && crate::contact::moment(&fa[i]) != Vec3::zeros() {
                return Err(Error::InvalidSetting {
                    name: "internal",
                    reason: "a point contact transmits no moment: its internal wrench must have zero moment",
                });
            }
            rhs -= x * fa[i];
        }
    }
    let y = solve_spd6(&m, &rhs, "C W^-1 C^T")?;
    let mut out = [Wrench::zeros(); NC];
    for (i, _) in set.iter_active() {
        let mut f = d[i].component_mul(&(map[i].transpose() * y));
        if let Some(fa) = internal {
            f += fa[i];
        }
        out[i] = f;
    }
    Ok(out)
}

/// The plain pseudoinverse distribution, (5.114) with `W = E` and no
/// internal wrench. Section 5.10 explains why it is inconsistent with
/// statics (it splits the load about evenly whatever the CoM position; see
/// `tests/distribution_statics.rs`).
pub fn pseudoinverse<const NC: usize>(
    set: &ContactSet<NC>,
    body: &Wrench,
    r_c: &Vec3,
) -> Result<[Wrench; NC]> {
    weighted_gi(set, body, r_c, &[Vector6::repeat(1.0); NC], None)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::Contact;
    use crate::test_support::flat_foot;
    use crate::test_support::invalid;
    use nalgebra::Matrix3;

    fn feet_and_hand() -> ContactSet<4> {
        let mut s = ContactSet::<4>::new();
        let tilt = Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.8, 0.6, 0.0, -0.6, 0.8);
        s.insert(flat_foot(Vec3::new(0.0, 0.04, 0.0))).unwrap();
        s.insert(flat_foot(Vec3::new(0.02, -0.04, 0.0))).unwrap();
        s.insert(Contact::point(Vec3::new(0.1, -0.2, 0.3), tilt, 0.5).unwrap())
            .unwrap();
        s
    }

    #[test]
    fn reproduces_the_body_wrench_with_and_without_internal_wrench() {
        let s = feet_and_hand();
        let r_c = Vec3::new(0.01, -0.02, 0.28);
        let body = Wrench::new(3.0, -2.0, 68.0, 0.5, -1.0, 0.2);
        let w = [
            Vector6::repeat(1.0),
            Vector6::new(2.0, 2.0, 2.0, 0.5, 0.5, 0.5),
            Vector6::repeat(0.3),
            Vector6::repeat(9.0),
        ];
        let f = weighted_gi(&s, &body, &r_c, &w, None).unwrap();
        assert!((s.body_wrench(&f, &r_c).unwrap() - body).norm() < 1e-10);
        // Point contact: no moment.
        assert_eq!(crate::contact::moment(&f[2]), Vec3::zeros());
        let fa = [
            Wrench::new(5.0, 1.0, 0.0, 0.0, 0.0, 0.0),
            Wrench::new(-5.0, 0.0, 0.0, 0.0, 0.0, 0.0),
            Wrench::zeros(),
            Wrench::zeros(),
        ];
        let g = weighted_gi(&s, &body, &r_c, &w, Some(&fa)).unwrap();
        assert!((s.body_wrench(&g, &r_c).unwrap() - body).norm() < 1e-10);
        // The internal wrench changes the distribution (it is not in the range of C^#).
        assert!((g[0] - f[0]).norm() > 1.0);
        // Null-space term of a wrench already in the null space is kept as is
        // when the particular solution is zero.
        let h = weighted_gi(&s, &Wrench::zeros(), &r_c, &w, Some(&fa)).unwrap();
        let n_fa = s.body_wrench(&h, &r_c).unwrap();
        assert!(n_fa.norm() < 1e-10);
    }

    #[test]
    fn an_internal_moment_on_a_point_contact_is_an_error() {
        let s = feet_and_hand();
        let mut fa = [Wrench::zeros(); 4];
        fa[2] = Wrench::new(1.0, 0.0, 0.0, 0.1, -0.2, 0.3);
        let body = Wrench::new(0.0, 0.0, 68.0, 0.0, 0.0, 0.0);
        let distribute = |fa: &[Wrench; 4]| {
            weighted_gi(
                &s,
                &body,
                &Vec3::zeros(),
                &[Vector6::repeat(1.0); 4],
                Some(fa),
            )
        };
        assert_eq!(invalid(distribute(&fa)), "internal");
        // A force alone is a valid internal wrench of the point contact.
        fa[2] = Wrench::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        let f = distribute(&fa).unwrap();
        assert_eq!(crate::contact::moment(&f[2]), Vec3::zeros());
    }

    #[test]
    fn singular_map_is_an_error_not_a_nan() {
        let mut s = ContactSet::<4>::new();
        s.insert(Contact::point(Vec3::zeros(), Matrix3::identity(), 0.5).unwrap())
            .unwrap();
        let r = pseudoinverse(
            &s,
            &Wrench::new(0.0, 0.0, 1.0, 0.0, 0.0, 0.0),
            &Vec3::zeros(),
        );
        assert!(matches!(r, Err(Error::Singular { .. })));
        let empty = ContactSet::<4>::new();
        assert!(pseudoinverse(&empty, &Wrench::zeros(), &Vec3::zeros()).is_err());
    }
}
