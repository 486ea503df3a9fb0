//! The centroidal moment pivot (CMP) in balance control: the LRWP model
//! (5.58)-(5.62), an LRWP-capable ICP stabilizer that adds a centroidal
//! moment (reaction-wheel torque) when the CoP alone cannot realize the
//! demanded CMP, and the CMP momentum-rate stabilizer (5.101)-(5.102).
//!
//! ## Sign convention of the centroidal moment
//!
//! `m_C` is the moment of the GRF about the CoM (= the rate of change of
//! the centroidal angular momentum, ground-plane components `m_t = (m_x,
//! m_y)`, N m, world axes, `z` up). With the LIP constraint `M omega^2 z_g =
//! M g`, (5.83) gives `m_t = -M g S (r_p - r_cmp)`, `S = [[0, -1], [1, 0]]`
//! (`S v = e_z x v`), so
//!
//! `r_cmp = r_p + r_RW`, `r_RW = (m_y, -m_x)/(M g)`.
//!
//! In the sagittal (`x`-`z`) plane this is (5.59)/(5.60),
//! `x_cmp = x_p + x_RW`, `x_RW = m_c/(M g)` with `m_c = m_y`.

use crate::error::{check_finite, finite, finite_vec, nonnegative, ordered, positive};
use crate::math::ConvexPolygon;
use crate::math::float::sqrt;
use crate::{GRAVITY, Result, Vec2, Vec3};

use super::{LipConstants, weight};

/// The sagittal-plane CMP (5.59)/(5.60): `x_cmp = x_p + m_c/(M g)`, m.
///
/// `x_p`: CoP (m); `m_c`: centroidal moment about `+y` (N m, see the
/// module docs); `mass` (kg) and `g` (m/s^2) must be `> 0`.
pub fn cmp_1d(x_p: f64, m_c: f64, mass: f64, g: f64) -> Result<f64> {
    let mg = weight(mass, g)?;
    check_finite!(x_p, m_c);
    finite("x_cmp", x_p + m_c / mg)
}

/// The CMP in the ground plane, (5.59) in 2D:
/// `r_cmp = r_p + (m_y, -m_x)/(M g)`, m (see the module docs for the sign).
pub fn cmp_2d(r_p: &Vec2, m_t: &Vec2, mass: f64, g: f64) -> Result<Vec2> {
    let mg = weight(mass, g)?;
    check_finite!(r_p, m_t);
    let r = r_p + Vec2::new(m_t.y, -m_t.x) / mg;
    finite_vec("r_cmp", &r)?;
    Ok(r)
}

/// The horizontal centroidal moment that moves the CMP by `r_rw = r_cmp -
/// r_p` from the CoP: `m_t = M g S r_rw = M g (-r_rw.y, r_rw.x)`, N m
/// (inverse of [`cmp_2d`]; lower row of (5.83)).
pub fn centroidal_moment_2d(r_rw: &Vec2, mass: f64, g: f64) -> Result<Vec2> {
    let mg = weight(mass, g)?;
    finite_vec("r_rw", r_rw)?;
    let m = Vec2::new(-r_rw.y, r_rw.x) * mg;
    finite_vec("m_t", &m)?;
    Ok(m)
}

/// LRWP gCoM dynamics (5.58): `xdd_g = omega^2 (x_g - x_cmp)`, m/s^2.
/// Pure arithmetic (NaN in, NaN out).
#[must_use]
pub fn lrwp_gcom_acceleration(x_g: f64, x_cmp: f64, omega: f64) -> f64 {
    omega * omega * (x_g - x_cmp)
}

/// LRWP xCoM dynamics (5.61): `xdot_ex = omega (x_ex - x_cmp)`, m/s.
/// Pure arithmetic (NaN in, NaN out).
#[must_use]
pub fn lrwp_xcom_rate(x_ex: f64, x_cmp: f64, omega: f64) -> f64 {
    omega * (x_ex - x_cmp)
}

/// The coefficients `(1/(1-b), b/(b-1))` of (5.52), validated as in the ICP stabilizer.
fn icp_coefficients(omega: f64, dt: f64) -> Result<(f64, f64)> {
    let b = super::icp::b_of(omega, dt)?;
    Ok((1.0 / (1.0 - b), b / (b - 1.0)))
}

/// Settings of [`Lrwp1d`], the LRWP-capable 1D ICP stabilizer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lrwp1dSettings {
    /// `omega = sqrt(g/z_g)` of the LIP, 1/s (> 0).
    pub omega: f64,
    /// Time span `dT` of (5.52), s (> 0).
    pub dt: f64,
    /// Rear BoS boundary, m.
    pub x_min: f64,
    /// Front BoS boundary, m (> `x_min`).
    pub x_max: f64,
    /// Total mass `M`, kg (> 0).
    pub mass: f64,
    /// Gravity `g`, m/s^2 (> 0).
    pub g: f64,
    /// Maximal RW torque `m_c^max` (centroidal moment bound), N m (>= 0).
    pub m_c_max: f64,
}

impl Default for Lrwp1dSettings {
    /// Data set (5.17) (`z = 0.279 m`, `l_f = 0.096 m`) with `m_c^max = 2
    /// N m` (Fig. 5.13) and `M = 7 kg`; `dT = 0.1 s` is not from the chapter.
    fn default() -> Self {
        Self {
            omega: sqrt(GRAVITY / 0.279),
            dt: 0.1,
            x_min: -0.096,
            x_max: 0.096,
            mass: 7.0,
            g: GRAVITY,
            m_c_max: 2.0,
        }
    }
}

/// Output of one step of [`Lrwp1d`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lrwp1dOutput {
    /// The CMP demanded by (5.52) with `x_cmp` in place of `x_p` (5.61), m.
    pub x_cmp_des: f64,
    /// The CoP reference, clamped to the BoS, m.
    pub x_p_ref: f64,
    /// The centroidal moment (RW torque) reference, `|m_c| <= m_c^max`, N m.
    pub m_c_ref: f64,
    /// The CMP that `x_p_ref` and `m_c_ref` realize (5.59), m.
    pub x_cmp_ref: f64,
    /// Whether the CoP alone could not realize the demand (moment used).
    pub cop_saturated: bool,
    /// Whether the demand lies beyond the enlarged region (5.62) as well.
    pub saturated: bool,
}

/// LRWP-capable 1D ICP stabilizer: the law (5.52) applied to the CMP
/// (the LRWP xCoM dynamics (5.61)), realized by the CoP first and by the
/// centroidal moment `m_c = M g (x_cmp - x_p)` (5.60) for the remainder,
/// bounded by `m_c^max`. The CMP can thus be placed anywhere in
/// `[x_min - x_RW^max, x_max + x_RW^max]`, `x_RW^max = m_c^max/(M g)`, and
/// every xCoM strictly inside that enlarged region (5.62) is recovered.
///
/// ```
/// use balance_core::stabilizer::cmp::{Lrwp1d, Lrwp1dSettings};
/// let mut s = Lrwp1d::new(Lrwp1dSettings::default()).unwrap();
/// let out = s.step(0.11, 0.0).unwrap(); // outside [-0.096, 0.096]
/// assert_eq!(out.x_p_ref, 0.096);
/// assert!(out.m_c_ref > 0.0 && out.x_cmp_ref > 0.11);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lrwp1d {
    settings: Lrwp1dSettings,
    k_des: f64,
    k_fb: f64,
    mg: f64,
    x_rw_max: f64,
}

impl Lrwp1d {
    /// Validates the settings (`omega, dt, M, g > 0`, `m_c^max >= 0`,
    /// `x_min < x_max`, all finite).
    pub fn new(settings: Lrwp1dSettings) -> Result<Self> {
        let (k_des, k_fb) = icp_coefficients(settings.omega, settings.dt)?;
        ordered(
            ("x_min", settings.x_min),
            ("x_max", settings.x_max),
            ("x_max", "BoS interval must satisfy x_min < x_max"),
        )?;
        let mg = weight(settings.mass, settings.g)?;
        nonnegative("m_c_max", settings.m_c_max)?;
        let x_rw_max = settings.m_c_max / mg;
        Ok(Self {
            settings,
            k_des,
            k_fb,
            mg,
            x_rw_max,
        })
    }

    /// The validated settings.
    #[must_use]
    pub fn settings(&self) -> &Lrwp1dSettings {
        &self.settings
    }

    /// `x_RW^max = m_c^max/(M g)`, m (5.62).
    #[must_use]
    pub fn x_rw_max(&self) -> f64 {
        self.x_rw_max
    }

    /// The enlarged dynamic stability region (5.62) for the xCoM:
    /// `(x_min - x_RW^max, x_max + x_RW^max)`, m.
    #[must_use]
    pub fn stability_region(&self) -> (f64, f64) {
        (
            self.settings.x_min - self.x_rw_max,
            self.settings.x_max + self.x_rw_max,
        )
    }

    /// One step from the xCoM `x_ex` and the desired CP `x_ex_des` (m).
    pub fn step(&mut self, x_ex: f64, x_ex_des: f64) -> Result<Lrwp1dOutput> {
        check_finite!(x_ex, x_ex_des);
        let u = finite("x_cmp_des", self.k_des * x_ex_des + self.k_fb * x_ex)?;
        let x_p = u.clamp(self.settings.x_min, self.settings.x_max);
        let x_rw = (u - x_p).clamp(-self.x_rw_max, self.x_rw_max);
        let x_cmp = x_p + x_rw;
        Ok(Lrwp1dOutput {
            x_cmp_des: u,
            x_p_ref: x_p,
            m_c_ref: x_rw * self.mg,
            x_cmp_ref: x_cmp,
            cop_saturated: x_p != u,
            saturated: x_cmp != u,
        })
    }
}

/// Settings of [`Lrwp2d`], the LRWP-capable 2D ICP stabilizer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lrwp2dSettings {
    /// `omega = sqrt(g/z_g)`, 1/s (> 0).
    pub omega: f64,
    /// Time span `dT` of (5.57), s (> 0).
    pub dt: f64,
    /// The base of support (ground frame), m.
    pub bos: ConvexPolygon,
    /// Total mass `M`, kg (> 0).
    pub mass: f64,
    /// Gravity `g`, m/s^2 (> 0).
    pub g: f64,
    /// Bound on each horizontal centroidal-moment component,
    /// `|m_x|, |m_y| <= m_c^max`, N m (>= 0).
    pub m_c_max: f64,
}

impl Default for Lrwp2dSettings {
    /// `omega` of (5.17), `dT = 0.1 s`, the HOAP-2 foot, `M = 7 kg`,
    /// `m_c^max = 2 N m` (Fig. 5.13).
    fn default() -> Self {
        Self {
            omega: sqrt(GRAVITY / 0.279),
            dt: 0.1,
            bos: super::icp::hoap2_foot(),
            mass: 7.0,
            g: GRAVITY,
            m_c_max: 2.0,
        }
    }
}

/// Output of one step of [`Lrwp2d`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lrwp2dOutput {
    /// The CMP demanded by (5.57) applied to the CMP, m.
    pub r_cmp_des: Vec2,
    /// The CoP reference: the projection of the demand onto the BoS, m.
    pub r_p_ref: Vec2,
    /// The horizontal centroidal moment reference `(m_x, m_y)`, N m.
    pub m_t_ref: Vec2,
    /// The CMP realized by `r_p_ref` and `m_t_ref` ([`cmp_2d`]), m.
    pub r_cmp_ref: Vec2,
    /// Whether the CoP alone could not realize the demand.
    pub cop_saturated: bool,
    /// Whether the moment bound was hit too.
    pub saturated: bool,
}

/// LRWP-capable 2D ICP stabilizer: (5.57) for the CMP, CoP = projection of
/// the demand onto the BoS, the remainder `r_RW` (clamped per axis to
/// `x_RW^max = m_c^max/(M g)`) produced by the centroidal moment
/// `m_t = M g S r_RW`. The realizable CMPs form `BoS + [-x_RW^max,
/// x_RW^max]^2`; for a rectangular BoS this is the rectangle enlarged by
/// `x_RW^max` (the 2D form of (5.62)) and the realized CMP is the exact
/// projection of the demand onto it, so the axes decouple as in [`Lrwp1d`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lrwp2d {
    settings: Lrwp2dSettings,
    k_des: f64,
    k_fb: f64,
    mg: f64,
    x_rw_max: f64,
}

impl Lrwp2d {
    /// Validates the settings (`omega, dt, M, g > 0`, `m_c^max >= 0`).
    pub fn new(settings: Lrwp2dSettings) -> Result<Self> {
        let (k_des, k_fb) = icp_coefficients(settings.omega, settings.dt)?;
        let mg = weight(settings.mass, settings.g)?;
        nonnegative("m_c_max", settings.m_c_max)?;
        Ok(Self {
            settings,
            k_des,
            k_fb,
            mg,
            x_rw_max: settings.m_c_max / mg,
        })
    }

    /// The validated settings.
    #[must_use]
    pub fn settings(&self) -> &Lrwp2dSettings {
        &self.settings
    }

    /// `x_RW^max = m_c^max/(M g)`, m.
    #[must_use]
    pub fn x_rw_max(&self) -> f64 {
        self.x_rw_max
    }

    /// One step from the ICP `r_ex` (5.55) and the desired CP `r_ex_des`, m.
    pub fn step(&mut self, r_ex: &Vec2, r_ex_des: &Vec2) -> Result<Lrwp2dOutput> {
        check_finite!(r_ex, r_ex_des);
        let u = r_ex_des * self.k_des + r_ex * self.k_fb;
        finite_vec("r_cmp_des", &u)?;
        let p = self.settings.bos.project(&u);
        let d = u - p;
        let l = self.x_rw_max;
        let r_rw = Vec2::new(d.x.clamp(-l, l), d.y.clamp(-l, l));
        let r_cmp = p + r_rw;
        Ok(Lrwp2dOutput {
            r_cmp_des: u,
            r_p_ref: p,
            m_t_ref: Vec2::new(-r_rw.y, r_rw.x) * self.mg,
            r_cmp_ref: r_cmp,
            cop_saturated: p != u,
            saturated: r_cmp != u,
        })
    }
}

/// Settings of the CMP momentum-rate stabilizer [`CmpMomentum`]
/// (5.101)-(5.102).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CmpMomentumSettings {
    /// Constant CoM height `z_g` of the LIP mode, m (> 0);
    /// `omega = sqrt(g/z_g)`.
    pub z_g: f64,
    /// Gravity `g`, m/s^2 (> 0).
    pub g: f64,
    /// Total mass `M`, kg (> 0).
    pub mass: f64,
    /// Feedback gain `k_x` of (5.102), dimensionless (> 0). As printed,
    /// (5.102) inserted into (5.61) gives the error dynamics
    /// `edot = -omega k_x e`: the decay rate is `omega k_x` (1/s), so this
    /// `k_x` equals `k_x/omega` of (5.76).
    pub k_x: f64,
}

impl Default for CmpMomentumSettings {
    /// `z_g = 0.279 m` (5.17), `M = 7 kg`; `k_x = 1` (not from the chapter).
    fn default() -> Self {
        Self {
            z_g: 0.279,
            g: GRAVITY,
            mass: 7.0,
            k_x: 1.0,
        }
    }
}

/// Output of one step of [`CmpMomentum`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CmpMomentumOutput {
    /// The xCoM/ICP `r_ex = r_g + rdot_g/omega` (5.55), m.
    pub r_ex: Vec2,
    /// The reference CMP (5.102), m (ground frame).
    pub r_cmp_ref: Vec2,
    /// The reference VRP for flat ground, `[r_cmp^ref; z_g]` (5.71), m.
    pub r_vrp_ref: Vec3,
    /// The reference rate of change of the tangential linear momentum
    /// `pdot_t^ref = M omega^2 (r_g - r_cmp^ref)` (5.101), N.
    pub pdot_t_ref: Vec2,
    /// The rate of change of the tangential centroidal angular momentum
    /// implied by the coupling (lower row of (5.83)) when the CoP is at the
    /// given `r_p`: `ldot_t = -M g S (r_p - r_cmp^ref)`, N m.
    pub ldot_t_ref: Vec2,
}

/// CMP momentum-rate stabilizer of section 5.8.6: the reference CMP
///
/// `r_cmp^ref = r_ex - rdot_ex^des/omega + k_x (r_ex - r_ex^des)` (5.102)
///
/// inserted into the upper row of (5.83),
/// `pdot_t^ref = M omega^2 (r_g - r_cmp^ref)` (5.101). The angular
/// component follows from the coupling (5.83) and is returned for the CoP
/// `r_p` the caller's contact distribution realizes (e.g. the projection
/// of `r_cmp^ref` onto the BoS); it is zero when the CoP is at the CMP.
///
/// ```
/// use balance_core::{stabilizer::cmp::{CmpMomentum, CmpMomentumSettings}, Vec2};
/// let mut s = CmpMomentum::new(CmpMomentumSettings::default()).unwrap();
/// let z = Vec2::zeros();
/// let o = s.step(&z, &z, &z, &z, &z).unwrap();
/// assert_eq!(o.pdot_t_ref, z);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CmpMomentum {
    settings: CmpMomentumSettings,
    lip: LipConstants,
}

impl CmpMomentum {
    /// Validates the settings (`z_g, g, M, k_x > 0`, finite).
    pub fn new(settings: CmpMomentumSettings) -> Result<Self> {
        let lip = LipConstants::new("z_g", settings.z_g, settings.mass, settings.g)?;
        positive("k_x", settings.k_x)?;
        Ok(Self { settings, lip })
    }

    /// The validated settings.
    #[must_use]
    pub fn settings(&self) -> &CmpMomentumSettings {
        &self.settings
    }

    /// `omega = sqrt(g/z_g)`, 1/s.
    #[must_use]
    pub fn omega(&self) -> f64 {
        self.lip.omega
    }

    /// One step from the gCoM state `(r_g, rdot_g)`, the desired ICP and its
    /// velocity `(r_ex_des, rdot_ex_des)`, and the CoP `r_p` (for the
    /// implied angular momentum rate), all in the ground frame (m, m/s).
    pub fn step(
        &mut self,
        r_g: &Vec2,
        rdot_g: &Vec2,
        r_ex_des: &Vec2,
        rdot_ex_des: &Vec2,
        r_p: &Vec2,
    ) -> Result<CmpMomentumOutput> {
        check_finite!(r_g, rdot_g, r_ex_des, rdot_ex_des, r_p);
        let r_ex = r_g + rdot_g * self.lip.inv_omega; // (5.55)
        let r_cmp = r_ex - rdot_ex_des * self.lip.inv_omega + (r_ex - r_ex_des) * self.settings.k_x; // (5.102)
        let pdot = (r_g - r_cmp) * self.lip.m_w2; // (5.101)
        let d = r_p - r_cmp;
        let ldot = Vec2::new(d.y, -d.x) * self.lip.m_g; // -M g S (r_p - r_cmp), (5.83)
        finite_vec("r_ex", &r_ex)?;
        finite_vec("r_cmp_ref", &r_cmp)?;
        finite_vec("pdot_t_ref", &pdot)?;
        finite_vec("ldot_t_ref", &ldot)?;
        Ok(CmpMomentumOutput {
            r_ex,
            r_cmp_ref: r_cmp,
            r_vrp_ref: Vec3::new(r_cmp.x, r_cmp.y, self.settings.z_g),
            pdot_t_ref: pdot,
            ldot_t_ref: ldot,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Error;
    use crate::stabilizer::dcm::{Dcm, DcmSettings};
    use crate::stabilizer::icp::{Icp1d, Icp1dSettings, Icp2d, Icp2dSettings};
    use crate::test_support::{invalid, non_finite};
    use crate::test_support::{omega, rk4};
    use proptest::prelude::*;

    #[test]
    fn cmp_and_moment_are_inverse_and_match_5_60() {
        let (m, g) = (7.0, 9.81);
        assert!((cmp_1d(0.01, 2.0, m, g).unwrap() - (0.01 + 2.0 / 68.67)).abs() < 1e-15);
        let rp = Vec2::new(0.02, -0.01);
        let mt = Vec2::new(-0.5, 1.5);
        let c = cmp_2d(&rp, &mt, m, g).unwrap();
        // Sagittal component agrees with (5.60) with m_c = m_y.
        assert!((c.x - cmp_1d(rp.x, mt.y, m, g).unwrap()).abs() < 1e-15);
        let back = centroidal_moment_2d(&(c - rp), m, g).unwrap();
        assert!((back - mt).norm() < 1e-12);
        assert_eq!(invalid(cmp_1d(0.0, 1.0, 0.0, g)), "mass");
    }

    #[test]
    fn moment_sign_is_the_grf_moment_about_the_com() {
        // A GRF through the CoP r_p whose line of action passes through the
        // CMP: f = M omega^2 (r_C - r_cmp_3d) with r_cmp on the ground. Its
        // moment about the CoM, (r_p - r_C) x f, must equal m_t of cmp_2d.
        let (m, w) = (7.0, omega());
        let z = 9.81 / (w * w);
        let rc = nalgebra::Vector3::new(0.01, 0.02, z);
        let rp = Vec2::new(0.03, -0.01);
        let rcmp = Vec2::new(0.05, 0.015);
        let f = (rc - nalgebra::Vector3::new(rcmp.x, rcmp.y, 0.0)) * (m * w * w);
        let mom = (nalgebra::Vector3::new(rp.x, rp.y, 0.0) - rc).cross(&f);
        let c = cmp_2d(&rp, &Vec2::new(mom.x, mom.y), m, 9.81).unwrap();
        assert!((c - rcmp).norm() < 1e-12, "{c:?}");
    }

    #[test]
    fn lrwp_dynamics_are_5_58_and_5_61() {
        let w = omega();
        assert_eq!(lrwp_gcom_acceleration(0.1, 0.04, w), w * w * 0.06);
        assert_eq!(lrwp_xcom_rate(0.1, 0.04, w), w * (0.1 - 0.04));
    }

    #[test]
    fn enlarged_region_is_5_62() {
        let s = Lrwp1d::new(Lrwp1dSettings::default()).unwrap();
        let x_rw = 2.0 / (7.0 * 9.81);
        assert!((s.x_rw_max() - x_rw).abs() < 1e-15);
        let (lo, hi) = s.stability_region();
        assert!((hi - (0.096 + x_rw)).abs() < 1e-15 && (lo + 0.096 + x_rw).abs() < 1e-15);
    }

    #[test]
    fn cop_used_first_moment_only_for_the_remainder() {
        let mut s = Lrwp1d::new(Lrwp1dSettings::default()).unwrap();
        let o = s.step(0.01, 0.0).unwrap();
        assert_eq!(o.m_c_ref, 0.0);
        assert!(!o.cop_saturated && o.x_p_ref == o.x_cmp_des);
        let o = s.step(0.09, 0.0).unwrap();
        assert!(o.cop_saturated && o.x_p_ref == 0.096);
        assert!(o.m_c_ref > 0.0 && o.m_c_ref <= 2.0);
        assert!((o.x_cmp_ref - (o.x_p_ref + o.m_c_ref / (7.0 * 9.81))).abs() < 1e-15);
    }

    /// LRWP gCoM simulation (5.58) with the CMP from `ctrl` (continuous).
    fn sim_1d(mut ctrl: impl FnMut(f64) -> f64, x_ex0: f64, t_end: f64) -> f64 {
        let w = omega();
        let mut x = [0.0, x_ex0 * w];
        let mut f = |s: &[f64; 2]| {
            let cmp = ctrl(s[0] + s[1] / w);
            [s[1], lrwp_gcom_acceleration(s[0], cmp, w)]
        };
        for _ in 0..(t_end / 1e-3) as usize {
            x = rk4(x, 1e-3, &mut f);
            if (x[0] + x[1] / w).abs() > 10.0 {
                break;
            }
        }
        x[0] + x[1] / w
    }

    #[test]
    fn lrwp_recovers_state_outside_lip_region_inside_5_62() {
        let mut lrwp = Lrwp1d::new(Lrwp1dSettings::default()).unwrap();
        let mut icp = Icp1d::new(Icp1dSettings::default()).unwrap();
        let (_, hi) = lrwp.stability_region(); // 0.1251 m
        for x0 in [0.1, 0.11, 0.12, hi - 1e-3] {
            assert!(x0 > 0.096 && x0 < hi);
            let e_lrwp = sim_1d(|x| lrwp.step(x, 0.0).unwrap().x_cmp_ref, x0, 3.0);
            let e_icp = sim_1d(|x| icp.step(x, 0.0).unwrap().x_p_ref, x0, 3.0);
            assert!(e_lrwp.abs() < 1e-6, "x0={x0}: LRWP ends at {e_lrwp}");
            assert!(e_icp > 1.0, "x0={x0}: plain ICP ends at {e_icp}");
        }
        // Beyond (5.62) neither recovers (a change of BoS is needed, state C).
        let e = sim_1d(|x| lrwp.step(x, 0.0).unwrap().x_cmp_ref, hi + 1e-3, 3.0);
        assert!(e > 1.0);
        // The torque stays within m_c^max throughout.
        for k in 0..200 {
            let o = lrwp.step(-0.2 + 0.002 * k as f64, 0.0).unwrap();
            assert!(o.m_c_ref.abs() <= 2.0 + 1e-12);
        }
    }

    #[test]
    fn lrwp2d_recovers_where_icp2d_cannot() {
        let w = omega();
        let mut lrwp = Lrwp2d::new(Lrwp2dSettings::default()).unwrap();
        let mut icp = Icp2d::new(Icp2dSettings::default()).unwrap();
        let x_rw = lrwp.x_rw_max();
        let ex0 = Vec2::new(0.058 + 0.8 * x_rw, -0.0315 - 0.5 * x_rw);
        let sim = |ctrl: &mut dyn FnMut(&Vec2) -> Vec2| {
            let mut x = [0.0, 0.0, ex0.x * w, ex0.y * w];
            let mut f = |s: &[f64; 4]| {
                let c = ctrl(&Vec2::new(s[0] + s[2] / w, s[1] + s[3] / w));
                [s[2], s[3], w * w * (s[0] - c.x), w * w * (s[1] - c.y)]
            };
            for _ in 0..3000 {
                x = rk4(x, 1e-3, &mut f);
            }
            Vec2::new(x[0] + x[2] / w, x[1] + x[3] / w)
        };
        let e1 = sim(&mut |e| {
            let o = lrwp.step(e, &Vec2::zeros()).unwrap();
            assert!(o.m_t_ref.x.abs() <= 2.0 + 1e-12 && o.m_t_ref.y.abs() <= 2.0 + 1e-12);
            o.r_cmp_ref
        });
        let e2 = sim(&mut |e| icp.step(e, &Vec2::zeros()).unwrap().r_p_ref);
        assert!(e1.norm() < 1e-6, "{e1:?}");
        assert!(e2.norm() > 1.0, "{e2:?}");
    }

    #[test]
    fn cmp_momentum_error_decays_at_omega_k_x() {
        let w = omega();
        for k in [0.5, 1.0, 3.0] {
            let mut s = CmpMomentum::new(CmpMomentumSettings {
                k_x: k,
                ..Default::default()
            })
            .unwrap();
            let des = Vec2::new(0.01, -0.02);
            // M rdd_g = pdot_t^ref (flat ground, LIP mode).
            let mut f = |st: &[f64; 4]| {
                let g = Vec2::new(st[0], st[1]);
                let v = Vec2::new(st[2], st[3]);
                let o = s.step(&g, &v, &des, &Vec2::zeros(), &g).unwrap();
                let a = o.pdot_t_ref / 7.0;
                [st[2], st[3], a.x, a.y]
            };
            let mut x = [0.0, 0.0, 0.1, 0.05];
            let e0 = Vec2::new(x[2], x[3]) / w - des;
            let n = 300;
            for _ in 0..n {
                x = rk4(x, 1e-3, &mut f);
            }
            let e = Vec2::new(x[0] + x[2] / w, x[1] + x[3] / w) - des;
            for i in 0..2 {
                let rate = (e[i] / e0[i]).ln() / (n as f64 * 1e-3);
                assert!((rate + w * k).abs() < 1e-6, "k={k}: {rate} vs {}", -w * k);
            }
        }
    }

    #[test]
    fn cmp_law_matches_dcm_vrp_law_with_scaled_gain() {
        // (5.102) has the form of (5.77): with k_x(5.76) = omega k_x(5.102)
        // the horizontal VRP of the DCM stabilizer equals the reference CMP.
        let k = 1.7;
        let mut c = CmpMomentum::new(CmpMomentumSettings {
            k_x: k,
            ..Default::default()
        })
        .unwrap();
        let w = c.omega();
        let mut d = Dcm::new(DcmSettings {
            k_x: w * k,
            z_vrp: 0.279,
            mass: 7.0,
            g: 9.81,
        })
        .unwrap();
        let (g, v) = (Vec2::new(0.01, 0.03), Vec2::new(-0.2, 0.1));
        let (xd, xdd) = (Vec2::new(0.02, 0.0), Vec2::new(0.05, -0.1));
        let o = c.step(&g, &v, &xd, &xdd, &g).unwrap();
        let od = d
            .step(
                &Vec3::new(g.x, g.y, 0.279),
                &Vec3::new(v.x, v.y, 0.0),
                &Vec3::new(xd.x, xd.y, 0.279),
                &Vec3::new(xdd.x, xdd.y, 0.0),
            )
            .unwrap();
        assert!((od.r_vrp_ref - o.r_vrp_ref).norm() < 1e-12);
        // And the linear momentum rate equals the horizontal f_C^ref.
        assert!((od.f_c_ref.xy() - o.pdot_t_ref).norm() < 1e-9);
    }

    #[test]
    fn angular_rate_consistent_with_cmp_definition() {
        let mut s = CmpMomentum::new(CmpMomentumSettings::default()).unwrap();
        let rp = Vec2::new(0.058, 0.0);
        let o = s
            .step(
                &Vec2::new(0.05, 0.0),
                &Vec2::new(0.3, 0.1),
                &Vec2::zeros(),
                &Vec2::zeros(),
                &rp,
            )
            .unwrap();
        // The CoP plus the implied moment reproduces the reference CMP (5.59).
        let c = cmp_2d(&rp, &o.ldot_t_ref, 7.0, 9.81).unwrap();
        assert!((c - o.r_cmp_ref).norm() < 1e-12);
        // CoP at the CMP: no angular momentum rate.
        let o2 = s
            .step(
                &Vec2::new(0.05, 0.0),
                &Vec2::new(0.3, 0.1),
                &Vec2::zeros(),
                &Vec2::zeros(),
                &o.r_cmp_ref,
            )
            .unwrap();
        assert!(o2.ldot_t_ref.norm() < 1e-12);
    }

    #[test]
    fn settings_validated() {
        let d = Lrwp1dSettings::default();
        for (s, name) in [
            (Lrwp1dSettings { m_c_max: -1.0, ..d }, "m_c_max"),
            (Lrwp1dSettings { mass: 0.0, ..d }, "mass"),
            (Lrwp1dSettings { x_max: -0.2, ..d }, "x_max"),
            (Lrwp1dSettings { dt: 0.0, ..d }, "dt"),
        ] {
            assert_eq!(invalid(Lrwp1d::new(s)), name);
        }
        let nan_moment = Lrwp1dSettings {
            m_c_max: f64::NAN,
            ..d
        };
        assert_eq!(non_finite(Lrwp1d::new(nan_moment)), "m_c_max");
        let d2 = Lrwp2dSettings::default();
        assert_eq!(
            invalid(Lrwp2d::new(Lrwp2dSettings { omega: -1.0, ..d2 })),
            "omega"
        );
        let c = CmpMomentumSettings::default();
        for k_x in [0.0, -2.0] {
            assert_eq!(
                invalid(CmpMomentum::new(CmpMomentumSettings { k_x, ..c })),
                "k_x"
            );
        }
        let z_inf = CmpMomentumSettings {
            z_g: f64::INFINITY,
            ..c
        };
        assert_eq!(non_finite(CmpMomentum::new(z_inf)), "z_g");
        // m_c^max = 0 reduces to the plain ICP stabilizer.
        let mut s0 = Lrwp1d::new(Lrwp1dSettings { m_c_max: 0.0, ..d }).unwrap();
        let mut icp = Icp1d::new(Icp1dSettings::default()).unwrap();
        assert_eq!(
            s0.step(0.11, 0.0).unwrap().x_cmp_ref,
            icp.step(0.11, 0.0).unwrap().x_p_ref
        );
    }

    proptest! {
        #[test]
        fn steps_never_panic(a in proptest::num::f64::ANY, b in proptest::num::f64::ANY,
                             c in proptest::num::f64::ANY, d in proptest::num::f64::ANY) {
            let mut l1 = Lrwp1d::new(Lrwp1dSettings::default()).unwrap();
            let mut l2 = Lrwp2d::new(Lrwp2dSettings::default()).unwrap();
            let mut cm = CmpMomentum::new(CmpMomentumSettings::default()).unwrap();
            let (u, v) = (Vec2::new(a, b), Vec2::new(c, d));
            if let Ok(o) = l1.step(a, b) {
                prop_assert!(o.m_c_ref.abs() <= 2.0 + 1e-12);
                prop_assert!((-0.096..=0.096).contains(&o.x_p_ref));
            }
            if let Ok(o) = l2.step(&u, &v) {
                prop_assert!(o.m_t_ref.x.abs() <= 2.0 + 1e-12 && o.m_t_ref.y.abs() <= 2.0 + 1e-12);
                prop_assert!(Lrwp2dSettings::default().bos.signed_distance(&o.r_p_ref) >= -1e-12);
            }
            let _ = cm.step(&u, &v, &v, &u, &u);
            let _ = cmp_1d(a, b, c, d);
            let _ = cmp_2d(&u, &v, a, b);
            let _ = centroidal_moment_2d(&u, c, d);
            if !(a.is_finite()) { prop_assert!(l1.step(a, 0.0).is_err()); }
        }

        #[test]
        fn invalid_settings_typed(w in proptest::num::f64::ANY, dt in proptest::num::f64::ANY,
                                  m in proptest::num::f64::ANY, mc in proptest::num::f64::ANY) {
            let r = Lrwp1d::new(Lrwp1dSettings { omega: w, dt, mass: m, m_c_max: mc, ..Default::default() });
            if let Err(e) = r {
                let typed = matches!(e, Error::InvalidSetting { .. } | Error::NonFinite { .. });
                prop_assert!(typed);
            } else {
                prop_assert!(w > 0.0 && dt > 0.0 && m > 0.0 && mc >= 0.0);
            }
        }
    }
}
