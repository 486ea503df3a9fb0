//! The push map: for each horizontal direction, the largest push impulse
//! the robot survives (bisection), beside the bounds of the dynamic
//! stability region (5.2) and of the region enlarged by angular momentum
//! (5.62); its CSV and polar plot (`balance-sim push-map`).

use std::path::{Path, PathBuf};

use balance_core::Vec2;
use rayon::prelude::*;

use crate::SimError;
use crate::multibody::MultibodySim;
use crate::push_recovery::{self, ControllerKind, RunOptions, support_polygons, torso_push};

/// Largest impulse `J` in `[0, j_max]` for which `survives(J)` holds, by
/// bisection (`iterations` halvings) assuming survival is monotone in `J`.
/// Returns `(survived, failed)`: the bracket after the last halving
/// (`failed = j_max` and no bisection if `j_max` survives).
///
/// # Errors
/// The first error of `survives`.
pub fn bisect_push<F>(
    mut survives: F,
    j_max: f64,
    iterations: usize,
) -> Result<(f64, f64), SimError>
where
    F: FnMut(f64) -> Result<bool, SimError>,
{
    if survives(j_max)? {
        return Ok((j_max, j_max));
    }
    let (mut lo, mut hi) = (0.0, j_max);
    for _ in 0..iterations {
        let mid = 0.5 * (lo + hi);
        if survives(mid)? {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok((lo, hi))
}

/// Survival test of one push for the push map: run `controller` for
/// `duration` s with the torso push ([`torso_push`]) of impulse `j` toward
/// `dir`, unrecorded (as `balance-sim bench`): only the fall flag counts.
pub fn push_survival(
    controller: ControllerKind,
    duration: f64,
    solver_iterations: usize,
) -> impl Fn(f64, Vec2) -> Result<bool, SimError> + Sync {
    move |j, dir| {
        let s = push_recovery::bench(&RunOptions {
            controller,
            duration,
            push: Some(torso_push(j, dir)),
            solver_iterations,
            progress: false,
        })?;
        Ok(!s.fell)
    }
}

/// Largest centroidal moment `m_c^max` (N m) of the (5.62) bound by
/// default: the value of Fig. 5.13 for this robot class (data set (5.17)).
pub const DEFAULT_M_C_MAX: f64 = 2.0;

/// One direction of the push map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PushMapRow {
    /// Direction angle from +x (rad).
    pub angle: f64,
    /// Largest survived impulse found (N s).
    pub survived: f64,
    /// Smallest failed impulse found (N s).
    pub failed: f64,
    /// Bound of the dynamic stability region (5.2): `M omega s` with `s` the
    /// distance from the initial xCoM to the support polygon's boundary along
    /// the direction (N s), for an impulsive push.
    pub bound: f64,
    /// Bound of the region (5.62) enlarged by centroidal moments up to
    /// [`PushMapSettings::m_c_max`] per axis (`x_RW^max = m_c^max / (M g)`,
    /// `balance_core::stability::region::lrwp_region_2d`): `M omega s'`
    /// with `s'` the distance to that region's boundary (N s). The bound for
    /// a controller that can use angular momentum (a reaction-wheel-like
    /// moment sustained until the xCoM is back inside the BoS); the simple
    /// balance controller only damps the angular velocity, so (5.2) is its
    /// bound.
    pub bound_am: f64,
}

/// The theoretical bounds of one direction, `(bound (5.2), bound (5.62))`
/// (N s, impulsive push) from the initial state of the bundled robot; see
/// [`PushMapRow`].
///
/// # Errors
/// Invalid `m_c_max`.
pub fn push_bounds(angle: f64, m_c_max: f64) -> Result<(f64, f64), SimError> {
    use balance_core::stability::{margin, points, region};
    let sim = MultibodySim::hoap2(|_| {})?;
    let (_, support) = support_polygons(&sim)?;
    let c = sim.com();
    let omega = points::omega_lip(c.z, balance_core::GRAVITY)?;
    let dir = Vec2::new(angle.cos(), angle.sin());
    let x = Vec2::new(c.x, c.y);
    let m = sim.mass();
    let s = margin::margin_2d_along(&support, &x, &dir)?;
    let enlarged = region::lrwp_region_2d(&support, m_c_max, m, balance_core::GRAVITY)?;
    let s_am = margin::margin_2d_along(&enlarged, &x, &dir)?;
    Ok((
        margin::min_destabilizing_impulse(m, omega, s)?,
        margin::min_destabilizing_impulse(m, omega, s_am)?,
    ))
}

/// The theoretical bound (5.2) per direction: `M omega margin_2d_along`
/// from the initial state of the bundled robot (N s).
///
/// # Errors
/// As [`push_bounds`].
pub fn push_bound(angle: f64) -> Result<f64, SimError> {
    Ok(push_bounds(angle, 0.0)?.0)
}

/// How much larger an impulse `J = F T` spread as a constant force over `T`
/// can be than an impulsive one for the LIP with the CoP held at the BoS
/// boundary: from the xCoM dynamics (5.8) with the force, the xCoM stays
/// inside iff `J <= M omega s * omega T / (1 - exp(-omega T))`. This factor
/// (`> 1`, 1.33 for the push map's 0.1 s pushes on this robot) multiplies
/// both bounds of [`PushMapRow`] for the pushes actually applied.
pub fn finite_push_factor(omega: f64, duration: f64) -> f64 {
    let x = omega * duration;
    if x > 1e-9 {
        x / (1.0 - (-x).exp())
    } else {
        1.0
    }
}

/// `omega = sqrt(g / z_C)` of the bundled robot standing (1/s).
///
/// # Errors
/// The bundled model does not build (a bug).
pub fn hoap2_omega() -> Result<f64, SimError> {
    let sim = MultibodySim::hoap2(|_| {})?;
    Ok(balance_core::stability::points::omega_lip(
        sim.com().z,
        balance_core::GRAVITY,
    )?)
}

/// Settings of [`push_map`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PushMapSettings {
    /// Number of directions, evenly spaced from +x (>= 1).
    pub directions: usize,
    /// Largest impulse tried (N s).
    pub max_impulse: f64,
    /// Bisection halvings per direction: the bracket ends
    /// `max_impulse / 2^bisections` wide.
    pub bisections: usize,
    /// `m_c^max` of the (5.62) bound (N m). Default [`DEFAULT_M_C_MAX`].
    pub m_c_max: f64,
    /// Worker threads (a local rayon pool; directions run in parallel,
    /// results do not depend on it). Default 1.
    pub threads: usize,
}

impl Default for PushMapSettings {
    fn default() -> Self {
        Self {
            directions: 8,
            max_impulse: 6.0,
            bisections: 6,
            m_c_max: DEFAULT_M_C_MAX,
            threads: 1,
        }
    }
}

/// The push map: for each direction, bisection of the survived impulse with
/// `survives(j, dir)` up to `max_impulse`, beside the bounds (5.2) and
/// (5.62); directions in parallel on a pool of `settings.threads` threads,
/// with a progress bar on stderr if `progress` (hidden when stderr is not a
/// terminal).
///
/// # Errors
/// Invalid settings, the first error of a trial.
pub fn push_map<F>(
    survives: F,
    settings: &PushMapSettings,
    progress: bool,
) -> Result<Vec<PushMapRow>, SimError>
where
    F: Fn(f64, Vec2) -> Result<bool, SimError> + Sync,
{
    let n = settings.directions;
    if n == 0 || !(settings.max_impulse > 0.0 && settings.max_impulse.is_finite()) {
        return Err(SimError::Setting(
            "push map: directions >= 1 and max_impulse > 0".into(),
        ));
    }
    if !(settings.m_c_max >= 0.0 && settings.m_c_max.is_finite()) {
        return Err(SimError::Setting("push map: m_c_max must be >= 0".into()));
    }
    let bar = crate::progress::bar(n as u64, "push-map directions", progress);
    let one = |i: usize| -> Result<PushMapRow, SimError> {
        let angle = std::f64::consts::TAU * i as f64 / n as f64;
        let dir = Vec2::new(angle.cos(), angle.sin());
        let (survived, failed) = bisect_push(
            |j| survives(j, dir),
            settings.max_impulse,
            settings.bisections,
        )?;
        let (bound, bound_am) = push_bounds(angle, settings.m_c_max)?;
        bar.inc(1);
        Ok(PushMapRow {
            angle,
            survived,
            failed,
            bound,
            bound_am,
        })
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(settings.threads.clamp(1, n))
        .build()
        .map_err(|e| SimError::Setting(format!("push map: thread pool: {e}")))?;
    let rows = pool.install(|| (0..n).into_par_iter().map(one).collect());
    bar.finish_and_clear();
    rows
}

/// Columns of the push map's CSV: direction (degrees from +x), bisection
/// bracket, the bounds (5.2) and (5.62) for impulsive pushes (N s).
pub const PUSH_MAP_HEADER: [&str; 5] = [
    "angle_deg",
    "survived_Ns",
    "failed_Ns",
    "bound_5_2_Ns",
    "bound_5_62_Ns",
];

fn table_rows(rows: &[PushMapRow]) -> Vec<[f64; 5]> {
    rows.iter()
        .map(|r| {
            [
                r.angle.to_degrees(),
                r.survived,
                r.failed,
                r.bound,
                r.bound_am,
            ]
        })
        .collect()
}

/// The push map as CSV text ([`crate::table`]; columns [`PUSH_MAP_HEADER`]).
pub fn push_map_csv(rows: &[PushMapRow]) -> String {
    let t = table_rows(rows);
    // Every row has the header's 5 columns: writing cannot fail.
    crate::table::to_string(&PUSH_MAP_HEADER, t.iter().map(|r| &r[..])).unwrap_or_default()
}

/// Writes `push_map.csv` and its polar plot `push_map.svg` (titled with
/// `controller`) into `out` (created); returns both files. The one writer
/// of the CLI's `push-map` and of Python's `PushMap.write`.
///
/// # Errors
/// An I/O or drawing error.
pub fn write_push_map(
    rows: &[PushMapRow],
    controller: &str,
    out: &Path,
) -> Result<[PathBuf; 2], SimError> {
    std::fs::create_dir_all(out).map_err(SimError::io(out))?;
    let csv = out.join("push_map.csv");
    let t = table_rows(rows);
    crate::table::write_file(&csv, &PUSH_MAP_HEADER, t.iter().map(|r| &r[..]))?;
    let svg = out.join("push_map.svg");
    let text = crate::plot::push_map::polar(rows, &format!("push map: {controller}"))?;
    std::fs::write(&svg, text).map_err(SimError::io(&svg))?;
    Ok([csv, svg])
}
