//! The plots of a push-recovery run on the multibody simulator.

use super::{Panel, Stroke, color, padded_range, svg};
use crate::SimError;
use crate::push_recovery::{Recording, Tick};
use balance_core::math::ConvexPolygon;

/// `(t, f(tick))` of the ticks where `f` is finite.
fn series(ticks: &[Tick], f: impl Fn(&Tick) -> f64) -> Vec<(f64, f64)> {
    ticks
        .iter()
        .map(|r| (r.t, f(r)))
        .filter(|p| p.1.is_finite())
        .collect()
}

fn t_end(r: &Recording) -> f64 {
    r.ticks.last().map_or(1.0, |w| w.t).max(1e-3)
}

/// Ground-plane plot: support polygon, feet, CoM, DCM and net ZMP paths.
///
/// # Errors
/// A drawing error.
pub fn ground(r: &Recording, title: &str) -> Result<String, SimError> {
    let v = r.support.vertices();
    let xr = padded_range(v.iter().map(|p| p.x), 0.25);
    let yr = padded_range(v.iter().map(|p| p.y), 0.25);
    let poly = |p: &ConvexPolygon| -> Vec<(f64, f64)> {
        p.vertices().iter().map(|q| (q.x, q.y)).collect()
    };
    svg((640, 600), title, |area| {
        let mut p = Panel::new(area, "ground plane", ("x (m)", "y (m)"), xr, yr)?;
        p.fill(
            &poly(&r.support),
            color::LIGHT_GRAY,
            0.4,
            None,
            Some("support polygon"),
        )?;
        for f in &r.feet {
            let mut ring = poly(f);
            if let Some(&q) = ring.first() {
                ring.push(q);
            }
            p.line(&ring, Stroke::solid(color::GRAY, 1), None)?;
        }
        let path = |f: &dyn Fn(&Tick) -> (f64, f64)| -> Vec<(f64, f64)> {
            r.ticks.iter().map(f).collect()
        };
        let items = [
            ("CoM", color::SERIES[0], path(&|w| (w.com.x, w.com.y))),
            ("DCM", color::SERIES[1], path(&|w| (w.dcm.x, w.dcm.y))),
            ("net ZMP", color::SERIES[2], path(&|w| (w.zmp.x, w.zmp.y))),
        ];
        for (name, c, pts) in items {
            p.line(&pts, Stroke::solid(c, 1), Some(name))?;
        }
        p.finish()
    })
}

/// Time plots: CoM, DCM and net ZMP in x and y with the support interval.
///
/// # Errors
/// A drawing error.
pub fn time(r: &Recording, title: &str) -> Result<String, SimError> {
    let t_end = t_end(r);
    let v = r.support.vertices();
    svg((1080, 460), title, |area| {
        for (i, a) in area.split_evenly((1, 2)).iter().enumerate() {
            let name = if i == 0 { "x" } else { "y" };
            let lo = v.iter().map(|p| p[i]).fold(f64::INFINITY, f64::min);
            let hi = v.iter().map(|p| p[i]).fold(f64::NEG_INFINITY, f64::max);
            let yr = padded_range([lo, hi].into_iter(), 0.4);
            let mut p = Panel::new(
                a,
                &format!("{name} vs time"),
                ("t (s)", &format!("{name} (m)")),
                (0.0, t_end),
                yr,
            )?;
            p.hband(lo, hi, color::LIGHT_GRAY, 0.4, Some("support interval"))?;
            let items = [
                ("CoM", color::SERIES[0], series(&r.ticks, |w| w.com[i])),
                ("DCM", color::SERIES[1], series(&r.ticks, |w| w.dcm[i])),
                ("net ZMP", color::SERIES[2], series(&r.ticks, |w| w.zmp[i])),
            ];
            for (n, c, pts) in items {
                p.line(&pts, Stroke::solid(c, 1), Some(n))?;
            }
            p.finish()?;
        }
        Ok(())
    })
}

/// A line of a plot: points, stroke and legend label.
type Line = (Vec<(f64, f64)>, Stroke, String);

/// A time plot of `lines` over the run, the `y` range padded around their
/// values.
fn time_lines(
    r: &Recording,
    title: &str,
    caption: &str,
    y_label: &str,
    lines: &[Line],
) -> Result<String, SimError> {
    let all = lines.iter().flat_map(|(pts, _, _)| pts.iter().map(|q| q.1));
    let yr = padded_range(all, 0.1);
    svg((640, 460), title, |area| {
        let mut p = Panel::new(area, caption, ("t (s)", y_label), (0.0, t_end(r)), yr)?;
        for (pts, stroke, label) in lines {
            p.line(pts, *stroke, Some(label))?;
        }
        p.finish()
    })
}

/// Per-foot ground reaction forces vs time (left solid, right dashed).
///
/// # Errors
/// A drawing error.
pub fn grf(r: &Recording, title: &str) -> Result<String, SimError> {
    let mut lines = Vec::new();
    for (k, foot) in ["left", "right"].into_iter().enumerate() {
        for (i, c) in ["x", "y", "z"].iter().enumerate() {
            let stroke = if k == 0 {
                Stroke::solid(color::SERIES[i], 1)
            } else {
                Stroke::dashed(color::SERIES[i], 1)
            };
            let pts = series(&r.ticks, |w| w.foot_force[k][i]);
            lines.push((pts, stroke, format!("{foot} f{c}")));
        }
    }
    time_lines(r, title, "per-foot GRF", "force (N)", &lines)
}

/// Joint torques vs time: the 8 joints with the largest peak torque.
///
/// # Errors
/// A drawing error.
pub fn torques(r: &Recording, title: &str) -> Result<String, SimError> {
    let n = r.joint_names.len();
    let mut peaks: Vec<(usize, f64)> = (0..n)
        .map(|k| {
            let p = r
                .ticks
                .iter()
                .filter_map(|w| w.tau.get(k))
                .fold(0.0f64, |a, t| a.max(t.abs()));
            (k, p)
        })
        .collect();
    peaks.sort_by(|a, b| b.1.total_cmp(&a.1));
    peaks.truncate(color::SERIES.len());
    let lines: Vec<Line> = peaks
        .iter()
        .zip(color::SERIES)
        .map(|(&(k, _), c)| {
            (
                series(&r.ticks, |w| w.tau.get(k).copied().unwrap_or(f64::NAN)),
                Stroke::solid(c, 1),
                r.joint_names.get(k).map_or("?", String::as_str).to_owned(),
            )
        })
        .collect();
    time_lines(
        r,
        title,
        "joint torques (8 largest)",
        "torque (N m)",
        &lines,
    )
}
