//! What a push-recovery run records per control tick ([`Tick`]), the
//! recorder wrapped around any controller, and the support polygon.

use crate::SimError;
use crate::multibody::{Command, Controller, MultibodySim, Observation, RunLog, RunSummary};
use balance_core::math::ConvexPolygon;
use balance_core::model::{Data, Model};
use balance_core::robots::{HOAP2_FOOT_BOS, HOAP2_SOLE_FRAMES};
use balance_core::{Vec2, Vec3};
use indicatif::ProgressBar;

/// One recorded control tick (world frame, m, N, N m).
#[derive(Debug, Clone, PartialEq)]
pub struct Tick {
    /// Time (s).
    pub t: f64,
    /// CoM.
    pub com: Vec3,
    /// DCM `r_C + rdot_C / omega` (5.63) with `omega = sqrt(g / z_c0)`.
    pub dcm: Vec3,
    /// Net ZMP (NaN if no contact).
    pub zmp: Vec2,
    /// Per-foot CoP, `[left, right]` (NaN if unloaded).
    pub foot_cop: [Vec2; 2],
    /// Per-foot force, `[left, right]`.
    pub foot_force: [Vec3; 2],
    /// Applied joint torques of the previous period.
    pub tau: Vec<f64>,
}

/// A recorded push-recovery run.
#[derive(Debug, Clone)]
pub struct Recording {
    /// Runner summary (real-time factor, fall flag).
    pub summary: RunSummary,
    /// Full log of the runner (`balance-sim`'s CSV columns).
    pub log: RunLog,
    /// Recorded ticks.
    pub ticks: Vec<Tick>,
    /// Support polygon (convex hull of both soles, world, m).
    pub support: ConvexPolygon,
    /// Each sole's polygon (world, m), `[left, right]`.
    pub feet: [ConvexPolygon; 2],
    /// Largest horizontal distance of the net ZMP from the initial CoM
    /// ground projection (m), the ZMP of the static equilibrium (the first
    /// measured ZMP is itself part of the contact-settling transient).
    pub peak_cop_excursion: f64,
    /// Smallest signed distance (m, positive inside) of the net ZMP to the
    /// support polygon and of each foot's CoP to its foot polygon, over the
    /// loaded ticks.
    pub min_cop_margin: f64,
    /// Joint names.
    pub joint_names: Vec<String>,
    /// Controller name ([`super::ControllerKind::name`], or the caller's
    /// for [`super::run_with`]).
    pub controller: String,
}

impl Recording {
    /// Recovered: did not fall.
    pub fn recovered(&self) -> bool {
        !self.summary.fell
    }

    /// Computes the CoP statistics of `ticks` against the polygons.
    pub(super) fn new(
        summary: RunSummary,
        log: RunLog,
        ticks: Vec<Tick>,
        (feet, support): ([ConvexPolygon; 2], ConvexPolygon),
        joint_names: Vec<String>,
        controller: String,
    ) -> Self {
        let z_ref = ticks
            .first()
            .map_or_else(Vec2::zeros, |r| Vec2::new(r.com.x, r.com.y));
        let mut peak: f64 = 0.0;
        let mut margin = f64::INFINITY;
        for r in &ticks {
            if r.zmp.iter().all(|x| x.is_finite()) {
                peak = peak.max((r.zmp - z_ref).norm());
                margin = margin.min(support.signed_distance(&r.zmp));
            }
            for (c, f) in r.foot_cop.iter().zip(&feet) {
                if c.iter().all(|x| x.is_finite()) {
                    margin = margin.min(f.signed_distance(c));
                }
            }
        }
        Self {
            summary,
            log,
            ticks,
            support,
            feet,
            peak_cop_excursion: peak,
            min_cop_margin: margin,
            joint_names,
            controller,
        }
    }
}

/// The soles' polygons `[left, right]` and their convex hull at the
/// simulation's current state (world, m).
///
/// # Errors
/// A sole frame the model lacks.
pub fn support_polygons(
    sim: &MultibodySim,
) -> Result<([ConvexPolygon; 2], ConvexPolygon), SimError> {
    let [x0, x1, y0, y1] = HOAP2_FOOT_BOS;
    let mut feet =
        [ConvexPolygon::rectangle(x0, x1, y0, y1).map_err(balance_core::Error::Polygon)?; 2];
    let mut corners = [Vec2::zeros(); 8];
    for ((f, name), c) in feet
        .iter_mut()
        .zip(HOAP2_SOLE_FRAMES)
        .zip(corners.chunks_exact_mut(4))
    {
        let (r, p) = sim
            .model()
            .frame_id(name)
            .and_then(|id| sim.frame_placement(id))
            .ok_or_else(|| SimError::unknown("sole frame", name))?;
        for (v, (x, y)) in c.iter_mut().zip([(x0, y0), (x1, y0), (x1, y1), (x0, y1)]) {
            let w = p + r * Vec3::new(x, y, 0.0);
            *v = Vec2::new(w.x, w.y);
        }
        *f = ConvexPolygon::from_vertices(c).map_err(balance_core::Error::Polygon)?;
    }
    Ok((feet, ConvexPolygon::convex_hull(&corners)?))
}

/// Records a [`Tick`] per control tick around any controller and advances
/// a progress bar of simulated time.
pub(super) struct Recorder<'a> {
    pub(super) inner: &'a mut dyn Controller,
    pub(super) model: Model,
    pub(super) data: Data,
    pub(super) omega: f64,
    pub(super) ticks: Vec<Tick>,
    /// Simulated time in 10 ms steps.
    pub(super) progress: ProgressBar,
}

impl Controller for Recorder<'_> {
    fn step(&mut self, obs: &Observation, cmd: &mut Command) {
        self.inner.step(obs, cmd);
        let nan2 = Vec2::repeat(f64::NAN);
        // The controller's own CoM state (same observation) when it has one.
        let cv = self.inner.com_state().or_else(|| {
            balance_core::model::center_of_mass_velocity(
                &self.model,
                &mut self.data,
                obs.q.as_slice(),
                obs.v.as_slice(),
            )
            .ok()
            .copied()
            .map(|v| (self.data.com, v))
        });
        let (com, dcm) = match cv {
            Some((c, v)) => (c, c + v / self.omega),
            None => (Vec3::repeat(f64::NAN), Vec3::repeat(f64::NAN)),
        };
        let xy = |p: Option<Vec3>| p.map_or(nan2, |p| Vec2::new(p.x, p.y));
        let foot = |k: usize| obs.contacts.get(k);
        self.ticks.push(Tick {
            t: obs.time,
            com,
            dcm,
            zmp: xy(obs.zmp),
            foot_cop: [
                xy(foot(0).and_then(|c| c.cop)),
                xy(foot(1).and_then(|c| c.cop)),
            ],
            foot_force: [
                foot(0).map_or(Vec3::zeros(), |c| c.force),
                foot(1).map_or(Vec3::zeros(), |c| c.force),
            ],
            tau: obs.tau.iter().copied().collect(),
        });
        if self.ticks.len().is_multiple_of(10) {
            self.progress.inc(1);
        }
    }
}
