//! The push map's polar plot.

use super::{Panel, Stroke, color, svg};
use crate::SimError;
use crate::push_map::PushMapRow;

/// Polar plot of the push map: survived impulse and the bounds (5.2) and
/// (5.62) vs direction, drawn as closed curves in the impulse plane (N s).
///
/// # Errors
/// A drawing error.
pub fn polar(rows: &[PushMapRow], title: &str) -> Result<String, SimError> {
    let m = rows
        .iter()
        .map(|r| r.survived.max(r.bound).max(r.failed).max(r.bound_am))
        .fold(1e-3, f64::max)
        * 1.15;
    let curve = |f: &dyn Fn(&PushMapRow) -> f64| -> Vec<(f64, f64)> {
        let mut v: Vec<(f64, f64)> = rows
            .iter()
            .map(|r| (f(r) * r.angle.cos(), f(r) * r.angle.sin()))
            .collect();
        if let Some(p) = v.first().copied() {
            v.push(p);
        }
        v
    };
    svg((620, 620), title, |area| {
        let mut p = Panel::new(
            area,
            "push map (impulse toward direction)",
            ("J_x (N s)", "J_y (N s)"),
            (-m, m),
            (-m, m),
        )?;
        let s1 = Stroke::solid(color::SERIES[0], 2);
        p.line(&curve(&|r| r.survived), s1, Some("largest survived"))?;
        p.line(
            &curve(&|r| r.bound),
            Stroke::dashed(color::SERIES[1], 2),
            Some("bound (5.2): M omega s"),
        )?;
        p.line(
            &curve(&|r| r.bound_am),
            Stroke::dashed(color::SERIES[2], 1),
            Some("bound (5.62), angular momentum"),
        )?;
        for r in rows {
            p.marker(
                (r.survived * r.angle.cos(), r.survived * r.angle.sin()),
                3,
                color::SERIES[0],
            )?;
        }
        p.finish()
    })
}
