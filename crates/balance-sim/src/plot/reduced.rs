//! The plot of one reduced-model run.

use super::phase::{phase_panel, strip};
use super::{Panel, Stroke, color, svg};
use crate::SimError;
use crate::reduced::scenario::{LogRow, Outcome, ReducedScenario, RunResult};

/// The plot of one run: positions over time per axis (gCoM, xCoM, actual
/// and commanded CoP; BoS shaded, the LRWP-enlarged region (5.62) lighter;
/// the push marked), the sagittal phase-plane path over the stability strip
/// (5.2), and for 2D models the ground-plane paths over the BoS.
///
/// # Errors
/// A drawing error.
pub fn run_plot(result: &RunResult, scenario: &ReducedScenario) -> Result<String, SimError> {
    let ps = &scenario.plant;
    let is_2d = ps.model.is_2d();
    let x_rw = ps.x_rw_max();
    let omega = ps.omega();
    let rows = if is_2d { 2 } else { 1 };
    let title = format!(
        "{}: {} on {} -- {}",
        result.scenario,
        result.controller,
        result.model,
        match result.outcome {
            Outcome::Recovered => "recovered".to_owned(),
            Outcome::NotSettled => "not settled".to_owned(),
            Outcome::Fell(t) => format!("fell at {t:.2} s"),
        }
    );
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
    let push_t = scenario.push.as_ref().map(|p| p.start);
    let size = (1080, 420 * rows as u32 + 40);
    svg(size, &title, |area| {
        let panels = area.split_evenly((rows, 2));
        let n_axes = if is_2d { 2 } else { 1 };
        for (i, panel_area) in panels.iter().enumerate().take(n_axes) {
            let name = if i == 0 { "x" } else { "y" };
            let (lo, hi) = axis_range(i);
            let get = |f: &dyn Fn(&LogRow) -> f64| -> Vec<(f64, f64)> {
                result.rows.iter().map(|r| (r.t, f(r))).collect()
            };
            let series = [
                (
                    get(&|r| r.com[i]),
                    Stroke::solid(color::COM, 2),
                    format!("gCoM {name}_g"),
                ),
                (
                    get(&|r| r.xcom[i]),
                    Stroke::solid(color::XCOM, 2),
                    format!("xCoM {name}_ex"),
                ),
                (
                    get(&|r| r.cop[i]),
                    Stroke::solid(color::COP, 2),
                    format!("CoP {name}_p"),
                ),
                (
                    get(&|r| r.cop_cmd[i]),
                    Stroke::dashed(color::COP_CMD, 1),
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
            let mut p = Panel::new(
                panel_area,
                &format!("{name}: CoM, xCoM and CoP"),
                ("time t [s]", &format!("{name} [m]")),
                (0.0, t_end),
                (ymin, ymax),
            )?;
            if x_rw > 0.0 {
                p.hband(
                    lo - x_rw,
                    hi + x_rw,
                    color::REGION_LRWP,
                    1.0,
                    Some("BoS + x_RW^max (5.62)"),
                )?;
            }
            p.hband(lo, hi, color::BOS, 0.6, Some("BoS"))?;
            if let Some(tp) = push_t {
                p.segment((tp, -10.0), (tp, 10.0), Stroke::dashed(color::GRAY, 1))?;
            }
            for (pts, st, label) in &series {
                p.line(pts, *st, Some(label))?;
            }
            p.finish()?;
        }
        // Sagittal phase-plane path.
        if let Some(a) = panels.get(n_axes) {
            let mut p = phase_panel(a, "sagittal phase plane")?;
            let (lo, hi) = axis_range(0);
            if x_rw > 0.0 {
                strip(
                    &mut p,
                    omega,
                    (lo - x_rw, hi + x_rw),
                    (color::REGION_LRWP, 1.0),
                    None,
                )?;
            }
            strip(
                &mut p,
                omega,
                (lo, hi),
                (color::REGION, 0.55),
                Some("stability region (5.2)"),
            )?;
            let path: Vec<(f64, f64)> =
                result.rows.iter().map(|r| (r.com.x, r.com_vel.x)).collect();
            p.line(&path, Stroke::solid(color::COM, 2), Some("(x_g, dx_g/dt)"))?;
            if let Some(&q) = path.first() {
                p.marker(q, 3, color::COM)?;
            }
            p.finish()?;
        }
        if is_2d && let Some(a) = panels.get(3) {
            let (xlo, xhi) = axis_range(0);
            let (ylo, yhi) = axis_range(1);
            let m = 0.04;
            let mut p = Panel::new(
                a,
                "ground plane",
                ("x [m]", "y [m]"),
                (xlo - m, xhi + m),
                (ylo - m, yhi + m),
            )?;
            if x_rw > 0.0 {
                let big = [
                    (xlo - x_rw, ylo - x_rw),
                    (xhi + x_rw, ylo - x_rw),
                    (xhi + x_rw, yhi + x_rw),
                    (xlo - x_rw, yhi + x_rw),
                ];
                p.fill(&big, color::REGION_LRWP, 1.0, None, None)?;
            }
            let poly: Vec<(f64, f64)> = verts.iter().map(|v| (v.x, v.y)).collect();
            p.fill(
                &poly,
                color::BOS,
                0.6,
                Some(Stroke::solid(color::EDGE, 1)),
                Some("BoS"),
            )?;
            let path = |f: &dyn Fn(&LogRow) -> (f64, f64)| -> Vec<(f64, f64)> {
                result.rows.iter().map(f).collect()
            };
            p.line(
                &path(&|r| (r.com.x, r.com.y)),
                Stroke::solid(color::COM, 2),
                Some("gCoM"),
            )?;
            p.line(
                &path(&|r| (r.xcom.x, r.xcom.y)),
                Stroke::solid(color::XCOM, 2),
                Some("xCoM"),
            )?;
            p.line(
                &path(&|r| (r.cop.x, r.cop.y)),
                Stroke::solid(color::COP, 2),
                Some("CoP"),
            )?;
            p.finish()?;
        }
        Ok(())
    })
}
