//! The gCoM phase portraits of Figs. 5.5, 5.9 and 5.13.
//!
//! Phase portraits are in the `(x_g, xdot_g)` plane of the sagittal LIP
//! (5.15) with the data set (5.17); the dynamic stability region (5.2),
//! `-l_f <= x_g + xdot_g/omega <= l_f`, is the strip between two lines of
//! slope `-omega`.

use super::{Panel, Stroke, color, svg};
use crate::SimError;
use crate::reduced::phase::{LabelledState, PhaseTrajectory};
use balance_core::robots::DataSet;
use plotters::style::{BLACK, RGBColor};

/// Default phase-plane window `(x range in m, xdot range in m/s)`.
pub const PHASE_WINDOW: ((f64, f64), (f64, f64)) = ((-0.2, 0.2), (-1.5, 1.5));

const SIZE: (u32, u32) = (640, 560);
const AXES: (&str, &str) = ("gCoM x_g [m]", "gCoM velocity dx_g/dt [m/s]");

/// A panel over [`PHASE_WINDOW`].
pub(super) fn phase_panel<'a, 'b: 'a>(
    area: &'a super::Area<'b>,
    caption: &str,
) -> Result<Panel<'a, 'b>, SimError> {
    let (xr, vr) = PHASE_WINDOW;
    Panel::new(area, caption, AXES, xr, vr)
}

/// `xdot_g` on the boundary line `x_g + xdot_g/omega = c` of (5.2) at `x`
/// ([`balance_core::stability::region::boundary_velocity`]).
fn bv(c: f64, omega: f64, x: f64) -> f64 {
    balance_core::stability::region::boundary_velocity(c, omega, x).unwrap_or(f64::NAN)
}

/// Shades the LIP's dynamic stability strip `|x_g + xdot_g/omega| <= l_f`
/// of (5.2), (5.30) for the data set, with the legend `label`.
fn lip_strip<'a, 'b: 'a>(
    p: &mut Panel<'a, 'b>,
    data: &DataSet,
    label: Option<&str>,
) -> Result<(), SimError> {
    strip(
        p,
        data.omega(),
        (-data.l_f, data.l_f),
        (color::REGION, 0.55),
        label,
    )
}

/// Shades the strip `lo <= x + v/omega <= hi` of the phase plane.
pub(super) fn strip<'a, 'b: 'a>(
    p: &mut Panel<'a, 'b>,
    omega: f64,
    (lo, hi): (f64, f64),
    fill: (RGBColor, f64),
    label: Option<&str>,
) -> Result<(), SimError> {
    let ((x0, x1), _) = p.ranges();
    let (a, b) = (x0 - 1.0, x1 + 1.0);
    p.fill(
        &[
            (a, bv(lo, omega, a)),
            (b, bv(lo, omega, b)),
            (b, bv(hi, omega, b)),
            (a, bv(hi, omega, a)),
        ],
        fill.0,
        fill.1,
        None,
        label,
    )
}

/// The line `x + v/omega = c` (an xCoM isoline).
fn xcom_line<'a, 'b: 'a>(
    p: &mut Panel<'a, 'b>,
    omega: f64,
    c: f64,
    stroke: Stroke,
    label: Option<&str>,
) -> Result<(), SimError> {
    let ((x0, x1), _) = p.ranges();
    let (a, b) = (x0 - 1.0, x1 + 1.0);
    p.line(&[(a, bv(c, omega, a)), (b, bv(c, omega, b))], stroke, label)
}

/// Gray arrows of the unforced LIP flow `(v, omega^2 x)` on a grid, all of
/// the same length on screen.
fn vector_field<'a, 'b: 'a>(p: &mut Panel<'a, 'b>, omega: f64) -> Result<(), SimError> {
    let ((x0, x1), (v0, v1)) = p.ranges();
    let (nx, nv) = (17, 15);
    let st = Stroke::solid(color::FIELD, 1);
    for i in 0..=nx {
        for j in 0..=nv {
            let x = x0 + (x1 - x0) * f64::from(i) / f64::from(nx);
            let v = v0 + (v1 - v0) * f64::from(j) / f64::from(nv);
            let (dx, dv) = (v, omega * omega * x);
            // Direction in pixel space, normalized to a fixed length.
            let (a, b) = (p.pixel((x, v)), p.pixel((x + dx * 1e-3, v + dv * 1e-3)));
            let len = f64::from(b.0 - a.0).hypot(f64::from(b.1 - a.1));
            if len < 1e-12 {
                continue;
            }
            let s = 9.0 / len * 1e-3;
            p.arrow((x, v), (x + dx * s, v + dv * s), st)?;
        }
    }
    Ok(())
}

/// Unforced LIP orbits (hyperbolas of constant orbital energy
/// `xdot^2 - omega^2 x^2`) through seeds on the window border, with arrows.
fn unforced_orbits<'a, 'b: 'a>(p: &mut Panel<'a, 'b>, omega: f64) -> Result<(), SimError> {
    let st = Stroke::solid(color::COM, 1);
    let ((_, x1), (_, v1)) = p.ranges();
    let mut seeds = Vec::new();
    for k in 1..=5 {
        let e = (v1 * f64::from(k) / 5.5).powi(2);
        seeds.push(e); // E > 0: crossing x = 0
        seeds.push(-(omega * x1 * f64::from(k) / 5.5).powi(2)); // E < 0: crossing v = 0
    }
    let mut first = true;
    for e in seeds {
        let n = 200;
        for sign in [1.0, -1.0] {
            let pts: Vec<(f64, f64)> = (0..=n)
                .map(|i| {
                    let s = -3.0 + 6.0 * f64::from(i) / f64::from(n); // hyperbolic parameter
                    if e > 0.0 {
                        let a = e.sqrt();
                        (a / omega * s.sinh(), sign * a * s.cosh())
                    } else {
                        let a = (-e).sqrt();
                        (sign * a / omega * s.cosh(), sign * a * s.sinh())
                    }
                })
                .collect();
            let label = first.then_some("unforced LIP orbits (x_p = 0)");
            first = false;
            p.line(&pts, st, label)?;
            // Arrow at the point of the parameter s = 0.3 in the flow direction.
            let i = n as usize / 2 + 10;
            if let (Some(&a), Some(&b)) = (pts.get(i), pts.get(i + 4)) {
                p.arrow(a, b, Stroke::solid(color::COM, 1))?;
            }
        }
    }
    // Asymptotes: the stable and unstable manifolds of the origin.
    let d = Stroke::dashed(color::COM, 1);
    p.segment((-1.0, omega), (1.0, -omega), d)?;
    p.segment((-1.0, -omega), (1.0, omega), d)
}

/// Fig. 5.5: the gCoM phase portrait of the LIP-on-cart with the dynamic
/// stability region (5.2) shaded light blue.
///
/// # Errors
/// A drawing error.
pub fn fig_5_5(data: &DataSet) -> Result<String, SimError> {
    let w = data.omega();
    let caption = format!(
        "z_g = {} m, omega = sqrt(g/z_g) = {:.4} 1/s, l_f = {} m",
        data.z_g, w, data.l_f
    );
    svg(
        SIZE,
        "Fig. 5.5: LIP-on-cart phase portrait (HOAP-2, 5.17)",
        |area| {
            let mut p = phase_panel(area, &caption)?;
            lip_strip(&mut p, data, Some("dynamic stability region (5.2)"))?;
            vector_field(&mut p, w)?;
            unforced_orbits(&mut p, w)?;
            let b = Stroke::solid(color::BOUNDARY, 2);
            xcom_line(
                &mut p,
                w,
                data.l_f,
                b,
                Some("x_ex = +-l_f (x_p at the BoS boundary)"),
            )?;
            xcom_line(&mut p, w, -data.l_f, b, None)?;
            let edge = Stroke::dashed(color::EDGE, 1);
            for (k, x) in [-data.l_f, data.l_f].into_iter().enumerate() {
                p.line(
                    &[(x, -2.0), (x, 2.0)],
                    edge,
                    (k == 0).then_some("BoS boundary x_g = +-l_f"),
                )?;
                p.marker((x, 0.0), 4, color::EDGE)?;
            }
            p.finish()
        },
    )
}

/// Fig. 5.9 A/B: trajectories of the saturated best CoM-ZMP regulator
/// (5.27)-(5.29) for the poles `(q1, q2)`, with the constrained-control lines
/// (5.31) `-k1 x - k2 xdot = +-l_f` dashed (errata reading:
/// `u = -k1 x* - k2 xdot*`, `k1 = -(q1 q2 + 1)`, `k2 = (q1 + q2)/omega`) and
/// the stability strip (5.30) shaded.
///
/// # Errors
/// A drawing error.
pub fn fig_5_9(
    data: &DataSet,
    panel: &str,
    poles: (f64, f64),
    gains: (f64, f64),
    trajectories: &[PhaseTrajectory],
) -> Result<String, SimError> {
    let (k1, k2) = gains;
    let kind = if ((poles.0 + 1.0) * (poles.1 + 1.0)).abs() < 1e-12 {
        "overlapping: best CoM-ZMP regulator"
    } else {
        "intersecting"
    };
    let title = format!("Fig. 5.9{panel}: poles ({}, {}) ({kind})", poles.0, poles.1);
    let caption = format!("u = -k1 x* - k2 dx*/dt clamped to +-l_f; k1 = {k1:.3}, k2 = {k2:.4} s");
    svg(SIZE, &title, |area| {
        let mut p = phase_panel(area, &caption)?;
        lip_strip(&mut p, data, Some("stability strip (5.30)"))?;
        let ((x0, x1), _) = p.ranges();
        // -k1 x - k2 v = c  =>  v = -(c + k1 x)/k2.
        let dash = Stroke::dashed(BLACK, 1);
        for (i, c) in [data.l_f, -data.l_f].into_iter().enumerate() {
            if k2.abs() > 1e-12 {
                let v = |x: f64| -(c + k1 * x) / k2;
                p.line(
                    &[(x0 - 1.0, v(x0 - 1.0)), (x1 + 1.0, v(x1 + 1.0))],
                    dash,
                    (i == 0).then_some("constrained-control lines (5.31)"),
                )?;
            }
        }
        let ok = Stroke::solid(color::COM, 1);
        let bad = Stroke::solid(color::XCOM, 1);
        let (mut ok_labelled, mut bad_labelled) = (false, false);
        for t in trajectories {
            let (st, label) = if t.converged {
                let l = (!ok_labelled).then_some("converges to (0, 0)");
                ok_labelled = true;
                (ok, l)
            } else {
                let l = (!bad_labelled).then_some("diverges (falls)");
                bad_labelled = true;
                (bad, l)
            };
            p.line(&t.points, st, label)?;
            if let Some(&q) = t.points.first() {
                p.marker(q, 2, st.color)?;
            }
            let n = t.points.len();
            if let (Some(&a), Some(&b)) = (t.points.get(n / 8), t.points.get(n / 8 + 1)) {
                p.arrow(a, b, st)?;
            }
        }
        p.marker((0.0, 0.0), 3, BLACK)?;
        p.finish()
    })
}

/// Fig. 5.13: LRWP phase portrait with `m_c^max` of the data set: the LIP
/// region (5.2) dashed, the enlarged region (5.62) shaded, states A/B/C.
///
/// # Errors
/// A drawing error.
pub fn fig_5_13(data: &DataSet, states: &[LabelledState]) -> Result<String, SimError> {
    let w = data.omega();
    let xr = data.x_rw_max();
    let title = format!(
        "Fig. 5.13: LRWP phase portrait, m_c^max = {} Nm",
        data.moment_max
    );
    let caption = format!(
        "x_RW^max = m_c^max/(M g) = {:.1} mm: |x_ex| <= l_f + x_RW^max = {:.1} mm",
        xr * 1e3,
        (data.l_f + xr) * 1e3
    );
    svg(SIZE, &title, |area| {
        let mut p = phase_panel(area, &caption)?;
        strip(
            &mut p,
            w,
            (-data.l_f - xr, data.l_f + xr),
            (color::REGION_LRWP, 1.0),
            None,
        )?;
        lip_strip(&mut p, data, None)?;
        vector_field(&mut p, w)?;
        let dash = Stroke::dashed(color::BOUNDARY, 2);
        let solid = Stroke::solid(color::BOUNDARY_LIGHT, 2);
        for (i, s) in [-1.0, 1.0].into_iter().enumerate() {
            let first = i == 0;
            xcom_line(
                &mut p,
                w,
                s * data.l_f,
                dash,
                first.then_some("LIP region (5.2)"),
            )?;
            xcom_line(
                &mut p,
                w,
                s * (data.l_f + xr),
                solid,
                first.then_some("LRWP region (5.62)"),
            )?;
        }
        let (mut ok_labelled, mut bad_labelled) = (false, false);
        for s in states {
            let t = &s.trajectory;
            let (c, label) = if t.converged {
                let l = (!ok_labelled).then_some("trajectory: recovers");
                ok_labelled = true;
                (color::COM, l)
            } else {
                let l = (!bad_labelled).then_some("trajectory: falls");
                bad_labelled = true;
                (color::XCOM, l)
            };
            p.line(&t.points, Stroke::solid(c, 2), label)?;
            p.marker(s.state, 4, c)?;
            p.text(s.state, (8, -16), 14, &s.label)?;
        }
        p.finish()
    })
}
