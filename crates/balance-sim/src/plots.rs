//! Plots: the gCoM phase portraits of Figs. 5.5, 5.9 and 5.13, and a plot
//! per run (trajectories of CoM, xCoM and CoP with the BoS, and the run's
//! phase-plane path).
//!
//! Phase portraits are in the `(x_g, xdot_g)` plane of the sagittal LIP
//! (5.15) with the data set (5.17); the dynamic stability region (5.2),
//! `-l_f <= x_g + xdot_g/omega <= l_f`, is the strip between two lines of
//! slope `-omega`.

use crate::plant::DataSet;
use crate::scenario::{Push, RunResult, Scenario};
use crate::svg::{Axes, Document, Style};

/// Colors used throughout.
pub mod color {
    /// gCoM.
    pub const COM: &str = "#1f77b4";
    /// xCoM.
    pub const XCOM: &str = "#d62728";
    /// Actual CoP.
    pub const COP: &str = "#2ca02c";
    /// Commanded CoP.
    pub const COP_CMD: &str = "#98df8a";
    /// Centroidal moment / CMP.
    pub const CMP: &str = "#9467bd";
    /// Dynamic stability region (light blue, as in the chapter).
    pub const REGION: &str = "#9ecae1";
    /// Enlarged (LRWP) region.
    pub const REGION_LRWP: &str = "#deebf7";
    /// BoS.
    pub const BOS: &str = "#fdd0a2";
    /// Vector field.
    pub const FIELD: &str = "#9a9a9a";
}

/// Default phase-plane window `(x range in m, xdot range in m/s)`.
pub const PHASE_WINDOW: ((f64, f64), (f64, f64)) = ((-0.2, 0.2), (-1.5, 1.5));

/// A trajectory in the phase plane and whether it converged.
#[derive(Debug, Clone, PartialEq)]
pub struct PhaseTrajectory {
    /// `(x_g, xdot_g)` points, in m and m/s.
    pub points: Vec<(f64, f64)>,
    /// Whether it converged to the desired equilibrium.
    pub converged: bool,
}

/// Integrates the sagittal LIP `x'' = omega^2 (x - u)` (5.15) from `(x0, v0)`
/// for `t_end` seconds with RK4 steps `dt`, the input `u = law(x, v)` (a
/// CoP or CMP, m) held over each step, and records every tenth point.
/// Stops early when the state leaves `|x| <= 1 m`. It counts as converged
/// when the final xCoM (the unstable mode) is within 5 mm of the origin.
pub fn lip_phase_trajectory(
    omega: f64,
    (x0, v0): (f64, f64),
    t_end: f64,
    dt: f64,
    law: &mut dyn FnMut(f64, f64) -> f64,
) -> PhaseTrajectory {
    let w2 = omega * omega;
    let (mut x, mut v) = (x0, v0);
    let mut points = vec![(x, v)];
    let n = (t_end / dt).ceil() as usize;
    for i in 0..n {
        let u = law(x, v);
        let f = |x: f64, v: f64| (v, w2 * (x - u));
        let (a1, b1) = f(x, v);
        let (a2, b2) = f(x + 0.5 * dt * a1, v + 0.5 * dt * b1);
        let (a3, b3) = f(x + 0.5 * dt * a2, v + 0.5 * dt * b2);
        let (a4, b4) = f(x + dt * a3, v + dt * b3);
        x += dt / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
        v += dt / 6.0 * (b1 + 2.0 * b2 + 2.0 * b3 + b4);
        if i % 10 == 9 {
            points.push((x, v));
        }
        if x.abs() > 1.0 || !x.is_finite() {
            points.push((x, v));
            break;
        }
    }
    let converged = (x + v / omega).abs() < 0.005 && x.abs() < 0.05;
    PhaseTrajectory { points, converged }
}

fn phase_axes(rect: (f64, f64, f64, f64), title: &str) -> Axes {
    let (xr, vr) = PHASE_WINDOW;
    Axes::new(rect, xr, vr).labels(title, "gCoM x_g [m]", "gCoM velocity dx_g/dt [m/s]")
}

/// `xdot_g` on the boundary line `x_g + xdot_g/omega = c` of (5.2) at `x`
/// ([`balance_core::stability::region::boundary_velocity`]).
fn bv(c: f64, omega: f64, x: f64) -> f64 {
    balance_core::stability::region::boundary_velocity(c, omega, x).unwrap_or(f64::NAN)
}

/// Shades the strip `lo <= x + v/omega <= hi` of the phase plane.
fn strip(ax: &mut Axes, omega: f64, lo: f64, hi: f64, style: &Style) {
    let ((x0, x1), _) = ax.ranges();
    let (a, b) = (x0 - 1.0, x1 + 1.0);
    ax.polygon(
        &[
            (a, bv(lo, omega, a)),
            (b, bv(lo, omega, b)),
            (b, bv(hi, omega, b)),
            (a, bv(hi, omega, a)),
        ],
        style,
    );
}

/// The line `x + v/omega = c` (an xCoM isoline).
fn xcom_line(ax: &mut Axes, omega: f64, c: f64, style: &Style) {
    let ((x0, x1), _) = ax.ranges();
    let (a, b) = (x0 - 1.0, x1 + 1.0);
    ax.line((a, bv(c, omega, a)), (b, bv(c, omega, b)), style);
}

/// Gray arrows of the unforced LIP flow `(v, omega^2 x)` on a grid.
fn vector_field(ax: &mut Axes, omega: f64) {
    let ((x0, x1), (v0, v1)) = ax.ranges();
    let (nx, nv) = (17, 15);
    let st = Style::line(color::FIELD, 0.8);
    for i in 0..=nx {
        for j in 0..=nv {
            let x = x0 + (x1 - x0) * i as f64 / nx as f64;
            let v = v0 + (v1 - v0) * j as f64 / nv as f64;
            // Direction in pixel space, normalized to a fixed length.
            let (dx, dv) = (v, omega * omega * x);
            let (px, pv) = (
                ax.sx(x + dx * 1e-3) - ax.sx(x),
                ax.sy(v + dv * 1e-3) - ax.sy(v),
            );
            let len = px.hypot(pv);
            if len < 1e-12 {
                continue;
            }
            let s = 9.0 / len * 1e-3;
            ax.arrow((x, v), (x + dx * s, v + dv * s), &st);
        }
    }
}

/// Unforced LIP orbits (hyperbolas of constant orbital energy
/// `xdot^2 - omega^2 x^2`) through seeds on the window border, with arrows.
fn unforced_orbits(ax: &mut Axes, omega: f64) {
    let st = Style::line(color::COM, 1.0);
    let ((_, x1), (_, v1)) = ax.ranges();
    let mut seeds = Vec::new();
    for k in 1..=5 {
        let e = (v1 * k as f64 / 5.5).powi(2);
        seeds.push(e); // E > 0: crossing x = 0
        seeds.push(-(omega * x1 * k as f64 / 5.5).powi(2)); // E < 0: crossing v = 0
    }
    for e in seeds {
        let n = 200;
        for sign in [1.0, -1.0] {
            let mut pts = Vec::new();
            for i in 0..=n {
                let s = -3.0 + 6.0 * i as f64 / n as f64; // hyperbolic parameter
                let (x, v) = if e > 0.0 {
                    let a = e.sqrt();
                    (a / omega * s.sinh(), sign * a * s.cosh())
                } else {
                    let a = (-e).sqrt();
                    (sign * a / omega * s.cosh(), sign * a * s.sinh())
                };
                pts.push((x, v));
            }
            ax.polyline(&pts, &st);
            // Arrow at the point of the parameter s = 0.4 in the flow direction.
            if let (Some(&a), Some(&b)) = (pts.get(n / 2 + 10), pts.get(n / 2 + 14)) {
                ax.arrow(a, b, &Style::line(color::COM, 1.2));
            }
        }
    }
    // Asymptotes: the stable and unstable manifolds of the origin.
    let d = Style::dashed(color::COM, 0.8);
    ax.line((-1.0, omega), (1.0, -omega), &d);
    ax.line((-1.0, -omega), (1.0, omega), &d);
}

/// Fig. 5.5: the gCoM phase portrait of the LIP-on-cart with the dynamic
/// stability region (5.2) shaded light blue.
#[must_use]
pub fn fig_5_5(data: &DataSet) -> Document {
    let w = data.omega();
    let mut doc = Document::new(620.0, 520.0);
    let mut ax = phase_axes(
        (80.0, 40.0, 510.0, 420.0),
        "Fig. 5.5: LIP-on-cart phase portrait (HOAP-2, 5.17)",
    );
    strip(
        &mut ax,
        w,
        -data.l_f,
        data.l_f,
        &Style::filled(color::REGION, 0.55),
    );
    vector_field(&mut ax, w);
    unforced_orbits(&mut ax, w);
    let b = Style::line("#08519c", 1.6);
    xcom_line(&mut ax, w, data.l_f, &b);
    xcom_line(&mut ax, w, -data.l_f, &b);
    for x in [-data.l_f, data.l_f] {
        ax.line((x, -2.0), (x, 2.0), &Style::dashed("#e6550d", 1.0));
        ax.marker((x, 0.0), 3.5, "#e6550d");
    }
    ax.legend(
        "dynamic stability region (5.2)",
        &Style::filled(color::REGION, 0.55),
    );
    ax.legend("x_ex = +-l_f (x_p at the BoS boundary)", &b);
    ax.legend("BoS boundary x_g = +-l_f", &Style::dashed("#e6550d", 1.0));
    ax.legend(
        "unforced LIP orbits (x_p = 0)",
        &Style::line(color::COM, 1.0),
    );
    doc.add(ax);
    doc.text(
        310.0,
        508.0,
        11.0,
        "middle",
        &format!(
            "z_g = {} m, omega = sqrt(g/z_g) = {:.4} 1/s, l_f = {} m",
            data.z_g, w, data.l_f
        ),
    );
    doc
}

/// Fig. 5.9 A/B: trajectories of the saturated best CoM-ZMP regulator
/// (5.27)-(5.29) for the poles `(q1, q2)`, with the constrained-control lines
/// (5.31) `-k1 x - k2 xdot = +-l_f` dashed (ERRATA reading:
/// `u = -k1 x* - k2 xdot*`, `k1 = -(q1 q2 + 1)`, `k2 = (q1 + q2)/omega`) and
/// the stability strip (5.30) shaded.
#[must_use]
pub fn fig_5_9(
    data: &DataSet,
    panel: &str,
    poles: (f64, f64),
    gains: (f64, f64),
    trajectories: &[PhaseTrajectory],
) -> Document {
    let w = data.omega();
    let (k1, k2) = gains;
    let mut doc = Document::new(620.0, 520.0);
    let kind = if ((poles.0 + 1.0) * (poles.1 + 1.0)).abs() < 1e-12 {
        "overlapping: best CoM-ZMP regulator"
    } else {
        "intersecting"
    };
    let mut ax = phase_axes(
        (80.0, 40.0, 510.0, 420.0),
        &format!("Fig. 5.9{panel}: poles ({}, {}) ({kind})", poles.0, poles.1),
    );
    strip(
        &mut ax,
        w,
        -data.l_f,
        data.l_f,
        &Style::filled(color::REGION, 0.55),
    );
    let ((x0, x1), _) = ax.ranges();
    // -k1 x - k2 v = c  =>  v = -(c + k1 x)/k2.
    let dash = Style::dashed("black", 1.4);
    for c in [data.l_f, -data.l_f] {
        if k2.abs() > 1e-12 {
            let v = |x: f64| -(c + k1 * x) / k2;
            ax.line((x0 - 1.0, v(x0 - 1.0)), (x1 + 1.0, v(x1 + 1.0)), &dash);
        }
    }
    let ok = Style::line(color::COM, 1.1);
    let bad = Style::line(color::XCOM, 1.1);
    for t in trajectories {
        let st = if t.converged { &ok } else { &bad };
        ax.polyline(&t.points, st);
        if let Some(&p) = t.points.first() {
            ax.marker(p, 2.2, if t.converged { color::COM } else { color::XCOM });
        }
        let n = t.points.len();
        if let (Some(&a), Some(&b)) = (t.points.get(n / 8), t.points.get(n / 8 + 1)) {
            ax.arrow(a, b, st);
        }
    }
    ax.marker((0.0, 0.0), 3.0, "black");
    ax.legend(
        "stability strip (5.30)",
        &Style::filled(color::REGION, 0.55),
    );
    ax.legend("constrained-control lines (5.31)", &dash);
    ax.legend("converges to (0, 0)", &ok);
    ax.legend("diverges (falls)", &bad);
    doc.add(ax);
    doc.text(
        310.0,
        508.0,
        11.0,
        "middle",
        &format!("u = -k1 x* - k2 dx*/dt clamped to +-l_f; k1 = {k1:.3}, k2 = {k2:.4} s"),
    );
    doc
}

/// A labelled state of Fig. 5.13 with its simulated trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct LabelledState {
    /// Label (`"A"`, `"B"`, `"C"`).
    pub label: String,
    /// Initial `(x_g, xdot_g)`.
    pub state: (f64, f64),
    /// Trajectory under the LRWP controller.
    pub trajectory: PhaseTrajectory,
}

/// Fig. 5.13: LRWP phase portrait with `m_c^max` of the data set: the LIP
/// region (5.2) dashed, the enlarged region (5.62) shaded, states A/B/C.
#[must_use]
pub fn fig_5_13(data: &DataSet, states: &[LabelledState]) -> Document {
    let w = data.omega();
    let xr = data.x_rw_max();
    let mut doc = Document::new(620.0, 520.0);
    let mut ax = phase_axes(
        (80.0, 40.0, 510.0, 420.0),
        &format!(
            "Fig. 5.13: LRWP phase portrait, m_c^max = {} Nm",
            data.moment_max
        ),
    );
    strip(
        &mut ax,
        w,
        -data.l_f - xr,
        data.l_f + xr,
        &Style::filled(color::REGION_LRWP, 1.0),
    );
    strip(
        &mut ax,
        w,
        -data.l_f,
        data.l_f,
        &Style::filled(color::REGION, 0.55),
    );
    vector_field(&mut ax, w);
    let dash = Style::dashed("#08519c", 1.4);
    let solid = Style::line("#6baed6", 1.6);
    for s in [-1.0, 1.0] {
        xcom_line(&mut ax, w, s * data.l_f, &dash);
        xcom_line(&mut ax, w, s * (data.l_f + xr), &solid);
    }
    for s in states {
        let t = &s.trajectory;
        let c = if t.converged { color::COM } else { color::XCOM };
        ax.polyline(&t.points, &Style::line(c, 1.4));
        ax.marker(s.state, 4.0, c);
        ax.text(s.state, (8.0, -6.0), 14.0, "start", &s.label);
    }
    ax.legend("LIP region (5.2)", &dash);
    ax.legend("LRWP region (5.62)", &solid);
    ax.legend("trajectory: recovers", &Style::line(color::COM, 1.4));
    ax.legend("trajectory: falls", &Style::line(color::XCOM, 1.4));
    doc.add(ax);
    doc.text(
        310.0,
        508.0,
        11.0,
        "middle",
        &format!(
            "x_RW^max = m_c^max/(M g) = {:.1} mm: |x_ex| <= l_f + x_RW^max = {:.1} mm",
            xr * 1e3,
            (data.l_f + xr) * 1e3
        ),
    );
    doc
}

/// The plot of one run: positions over time per axis (gCoM, xCoM, actual
/// and commanded CoP; BoS shaded, the LRWP-enlarged region lighter; the
/// push marked), the sagittal phase-plane path over the stability strip,
/// and for 2D models the ground-plane paths over the BoS.
#[must_use]
pub fn run_plot(result: &RunResult, scenario: &Scenario) -> Document {
    let ps = &scenario.plant;
    let is_2d = ps.model.is_2d();
    let x_rw = ps.x_rw_max();
    let omega = ps.omega();
    let n_panels: usize = if is_2d { 4 } else { 2 };
    let (pw, ph) = (420.0, 300.0);
    let cols = 2;
    let rows = n_panels.div_ceil(cols);
    let mut doc = Document::new(
        cols as f64 * (pw + 110.0) + 20.0,
        rows as f64 * (ph + 90.0) + 50.0,
    );
    doc.text(
        (cols as f64 * (pw + 110.0) + 20.0) / 2.0,
        22.0,
        15.0,
        "middle",
        &format!(
            "{}: {} on {} -- {}",
            result.scenario,
            result.controller,
            result.model,
            match result.outcome {
                crate::scenario::Outcome::Recovered => "recovered".to_owned(),
                crate::scenario::Outcome::NotSettled => "not settled".to_owned(),
                crate::scenario::Outcome::Fell(t) => format!("fell at {t:.2} s"),
            }
        ),
    );
    let rect = |i: usize| {
        let (c, r) = (i % cols, i / cols);
        (
            90.0 + c as f64 * (pw + 110.0),
            60.0 + r as f64 * (ph + 90.0),
            pw,
            ph,
        )
    };
    let t_end = result
        .rows
        .last()
        .map_or(scenario.duration, |r| r.t)
        .max(1e-3);
    let verts = ps.bos.vertices();
    let axis_range = |i: usize| {
        let lo = verts.iter().map(|v| v[i]).fold(f64::INFINITY, f64::min);
        let hi = verts.iter().map(|v| v[i]).fold(f64::NEG_INFINITY, f64::max);
        (lo, hi)
    };
    let push_t = scenario.push.map(|p| match p {
        Push::Impulse { time, .. } | Push::Force { time, .. } => time,
    });
    let n_axes = if is_2d { 2 } else { 1 };
    for i in 0..n_axes {
        let name = if i == 0 { "x" } else { "y" };
        let (lo, hi) = axis_range(i);
        let get = |f: &dyn Fn(&crate::scenario::LogRow) -> f64| -> Vec<(f64, f64)> {
            result.rows.iter().map(|r| (r.t, f(r))).collect()
        };
        let series = [
            (
                get(&|r| r.com[i]),
                Style::line(color::COM, 1.6),
                format!("gCoM {name}_g"),
            ),
            (
                get(&|r| r.xcom[i]),
                Style::line(color::XCOM, 1.6),
                format!("xCoM {name}_ex"),
            ),
            (
                get(&|r| r.cop[i]),
                Style::line(color::COP, 1.6),
                format!("CoP {name}_p"),
            ),
            (
                get(&|r| r.cop_cmd[i]),
                Style::dashed(color::COP_CMD, 1.4),
                format!("CoP command {name}_p^cmd"),
            ),
        ];
        let all = series
            .iter()
            .flat_map(|(p, _, _)| p.iter().map(|q| q.1))
            .chain([lo - x_rw, hi + x_rw]);
        let (mut ymin, mut ymax) = all
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
        let pad = 0.1 * (ymax - ymin).max(1e-3);
        // A fall diverges exponentially: show at most 0.15 m beyond the BoS.
        ymin = (ymin - pad).max(lo - x_rw - 0.15);
        ymax = (ymax + pad).min(hi + x_rw + 0.15);
        let mut ax = Axes::new(rect(i), (0.0, t_end), (ymin, ymax)).labels(
            &format!("{name}: CoM, xCoM and CoP"),
            "time t [s]",
            &format!("{name} [m]"),
        );
        if x_rw > 0.0 {
            ax.hband(
                lo - x_rw,
                hi + x_rw,
                &Style::filled(color::REGION_LRWP, 1.0),
            );
            ax.legend(
                "BoS + x_RW^max (5.62)",
                &Style::filled(color::REGION_LRWP, 1.0),
            );
        }
        ax.hband(lo, hi, &Style::filled(color::BOS, 0.6));
        ax.legend("BoS", &Style::filled(color::BOS, 0.6));
        if let Some(tp) = push_t {
            ax.line((tp, -10.0), (tp, 10.0), &Style::dashed("#555555", 1.0));
        }
        for (pts, st, label) in &series {
            ax.polyline(pts, st);
            ax.legend(label, st);
        }
        doc.add(ax);
    }
    // Sagittal phase-plane path.
    let mut ax = phase_axes(rect(n_axes), "sagittal phase plane");
    let (lo, hi) = axis_range(0);
    if x_rw > 0.0 {
        strip(
            &mut ax,
            omega,
            lo - x_rw,
            hi + x_rw,
            &Style::filled(color::REGION_LRWP, 1.0),
        );
    }
    strip(&mut ax, omega, lo, hi, &Style::filled(color::REGION, 0.55));
    let path: Vec<(f64, f64)> = result.rows.iter().map(|r| (r.com.x, r.com_vel.x)).collect();
    ax.polyline(&path, &Style::line(color::COM, 1.6));
    if let Some(&p) = path.first() {
        ax.marker(p, 3.0, color::COM);
    }
    ax.legend(
        "stability region (5.2)",
        &Style::filled(color::REGION, 0.55),
    );
    ax.legend("(x_g, dx_g/dt)", &Style::line(color::COM, 1.6));
    doc.add(ax);
    if is_2d {
        let (xlo, xhi) = axis_range(0);
        let (ylo, yhi) = axis_range(1);
        let m = 0.04;
        let mut ax = Axes::new(rect(3), (xlo - m, xhi + m), (ylo - m, yhi + m)).labels(
            "ground plane",
            "x [m]",
            "y [m]",
        );
        let poly: Vec<(f64, f64)> = verts.iter().map(|v| (v.x, v.y)).collect();
        if x_rw > 0.0 {
            let big: Vec<(f64, f64)> = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
                .iter()
                .map(|&(sx, sy)| {
                    (
                        if sx > 0.0 { xhi + x_rw } else { xlo - x_rw },
                        if sy > 0.0 { yhi + x_rw } else { ylo - x_rw },
                    )
                })
                .collect();
            ax.polygon(&big, &Style::filled(color::REGION_LRWP, 1.0));
        }
        ax.polygon(
            &poly,
            &Style {
                fill: color::BOS.to_owned(),
                fill_opacity: 0.6,
                ..Style::line("#e6550d", 1.0)
            },
        );
        let path = |f: &dyn Fn(&crate::scenario::LogRow) -> (f64, f64)| -> Vec<(f64, f64)> {
            result.rows.iter().map(f).collect()
        };
        ax.polyline(
            &path(&|r| (r.com.x, r.com.y)),
            &Style::line(color::COM, 1.6),
        );
        ax.polyline(
            &path(&|r| (r.xcom.x, r.xcom.y)),
            &Style::line(color::XCOM, 1.6),
        );
        ax.polyline(
            &path(&|r| (r.cop.x, r.cop.y)),
            &Style::line(color::COP, 1.6),
        );
        ax.legend("BoS", &Style::filled(color::BOS, 0.6));
        ax.legend("gCoM", &Style::line(color::COM, 1.6));
        ax.legend("xCoM", &Style::line(color::XCOM, 1.6));
        ax.legend("CoP", &Style::line(color::COP, 1.6));
        doc.add(ax);
    }
    doc
}
