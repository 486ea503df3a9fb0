//! Reduced-model plants: LIP/IP-on-cart (1D), the nonlinear constant-length
//! IP, the 3D LIP (2D ground-plane CoM at constant height), a 3D point mass
//! with vertical dynamics, each optionally with a reaction-wheel (LRWP)
//! centroidal moment and the GRF lag (5.32)-(5.33).
//!
//! All models share one physical picture: a point mass `M` at the CoM
//! `r_C = (x_g, y_g, z_g)` (ground at `z = 0`, ankle at the origin), pushed
//! by a ground reaction force whose line of action passes through the CMP
//! `r_cmp = r_p + (m_y, -m_x) / f_z` (5.59)-(5.60), where `r_p` is the actual
//! CoP and `m_c = (m_x, m_y)` the horizontal centroidal moment (the sign
//! convention of [`balance_core::stability::points::cmp_2d`]; in 1D the
//! sagittal `m_c` of (5.60) is `m_y`). Hence `f = lambda (r_C - r_cmp)` with
//! `lambda = f_z / z_g`, and
//!
//! - LIP (5.5), (5.11), (5.58): `z_g` constant, `lambda = M g / z_g`, so
//!   `r_g'' = omega^2 (r_g - r_cmp)`;
//! - nonlinear IP: `|r_C| = L` (pendulum about the ankle), `lambda` follows
//!   from the length constraint; linearized it is the LIP;
//! - point mass 3D: `f_z` is commanded (e.g. (5.79)), `z_g'' = f_z/M - g`.
//!
//! The plant enforces physics: the actual CoP is always inside the BoS (a
//! foot cannot push its CoP outside), `|m_c| <= m_c^max` per axis, and
//! `f_z >= 0` (a unilateral contact).

use balance_core::math::ConvexPolygon;
use balance_core::robots::DataSet;
use balance_core::{Vec2, Vec3};

use crate::SimError;

/// Which equations of motion a [`Plant`] integrates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlantModel {
    /// LIP-on-cart in the sagittal plane (5.5), (5.15): `x` only.
    Lip1d,
    /// Nonlinear constant-length IP about the ankle (sagittal plane), with
    /// the CoP as input; its linearization is [`PlantModel::Lip1d`].
    Ip1d,
    /// 3D LIP (5.11): 2D ground-plane CoM at constant height.
    Lip2d,
    /// 3D point mass with vertical dynamics, `f_z` commanded (5.79).
    PointMass3d,
}

impl PlantModel {
    /// Whether the model moves in `y` too.
    #[must_use]
    pub fn is_2d(self) -> bool {
        matches!(self, Self::Lip2d | Self::PointMass3d)
    }

    /// Short name used in file names and the summary.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Lip1d => "lip1d",
            Self::Ip1d => "ip1d",
            Self::Lip2d => "lip2d",
            Self::PointMass3d => "pm3d",
        }
    }
}

/// Settings of a [`Plant`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantSettings {
    /// Equations of motion.
    pub model: PlantModel,
    /// Nominal CoM height (LIP height, IP length), in m.
    pub z_g: f64,
    /// Mass `M`, in kg.
    pub mass: f64,
    /// Gravity `g`, in m/s^2.
    pub g: f64,
    /// Base of support about the ankle (ground frame), in m.
    pub bos: ConvexPolygon,
    /// GRF lag time constant `T_p` of (5.32), in s (`None`: the actual CoP
    /// is the commanded one).
    pub lag: Option<f64>,
    /// Maximal centroidal (reaction-wheel) moment per axis `m_c^max`, in
    /// N m (0: no LRWP).
    pub moment_max: f64,
}

impl PlantSettings {
    /// Settings for `model` with the data set, the 1D or 2D BoS, no lag and
    /// no reaction wheel.
    ///
    /// # Errors
    /// An invalid BoS from the data set.
    pub fn from_data(model: PlantModel, data: &DataSet) -> Result<Self, SimError> {
        let bos = if model.is_2d() {
            data.bos_2d()?
        } else {
            data.bos_1d()?
        };
        Ok(Self {
            model,
            z_g: data.z_g,
            mass: data.mass,
            g: data.g,
            bos,
            lag: None,
            moment_max: 0.0,
        })
    }

    /// `omega = sqrt(g / z_g)`, in 1/s (NaN for invalid settings, which
    /// [`Plant::new`] rejects).
    #[must_use]
    pub fn omega(&self) -> f64 {
        balance_core::stability::points::omega_lip(self.z_g, self.g).unwrap_or(f64::NAN)
    }

    /// `x_RW^max = m_c^max / (M g)`, in m (5.62).
    #[must_use]
    pub fn x_rw_max(&self) -> f64 {
        balance_core::stability::region::x_rw_max(self.moment_max, self.mass, self.g)
            .unwrap_or(f64::NAN)
    }

    fn validate(&self) -> Result<(), SimError> {
        let pos = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(SimError::Setting(format!(
                    "{name} must be positive and finite, got {v}"
                )))
            }
        };
        pos("z_g", self.z_g)?;
        pos("mass", self.mass)?;
        pos("g", self.g)?;
        if let Some(tp) = self.lag {
            pos("lag T_p", tp)?;
        }
        if !(self.moment_max.is_finite() && self.moment_max >= 0.0) {
            return Err(SimError::Setting(format!(
                "moment_max must be >= 0, got {}",
                self.moment_max
            )));
        }
        Ok(())
    }
}

/// The command a controller sends to the plant (held over a control period).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReducedCommand {
    /// Desired CoP `r_p^des` (ground frame, about the ankle), in m. The plant
    /// projects it onto the BoS before the lag.
    pub cop: Vec2,
    /// Horizontal centroidal (reaction-wheel) moment `(m_x, m_y)` about the
    /// CoM, in N m: the CMP is `r_p + (m_y, -m_x)/f_z` (5.59), (5.60), so the
    /// sagittal `m_c` of (5.60) is `m_y`. Clamped to `m_c^max` per axis; 1D
    /// plants use `m_y` only.
    pub moment: Vec2,
    /// Vertical GRF `f_z` in N for [`PlantModel::PointMass3d`] (`None`:
    /// `M g`). Ignored by the other models (they fix it by their constraint).
    pub vertical_force: Option<f64>,
}

impl Default for ReducedCommand {
    fn default() -> Self {
        Self {
            cop: Vec2::zeros(),
            moment: Vec2::zeros(),
            vertical_force: None,
        }
    }
}

/// The physical state of a [`Plant`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantState {
    /// CoM position `r_C` (world, ankle at the origin), in m.
    pub com: Vec3,
    /// CoM velocity, in m/s.
    pub com_vel: Vec3,
    /// Actual CoP `r_p` (the lag state of (5.33)), in m.
    pub cop: Vec2,
}

/// What the plant actually applied during the last step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Applied {
    /// Commanded CoP after the BoS projection, in m.
    pub cop_cmd: Vec2,
    /// Whether the CoP command had to be projected onto the BoS.
    pub cop_saturated: bool,
    /// Centroidal moment after the `m_c^max` clamp, in N m.
    pub moment: Vec2,
    /// Vertical GRF, in N (after `f_z >= 0`).
    pub vertical_force: f64,
    /// The nonlinear IP (or point mass) lost contact (`lambda < 0`).
    pub lost_contact: bool,
}

/// A reduced-model plant integrated with RK4.
#[derive(Debug, Clone)]
pub struct Plant {
    settings: PlantSettings,
    state: PlantState,
    applied: Applied,
}

type Deriv = (Vec3, Vec3, Vec2);

/// `f_z (r_cmp - r_p) = (m_y, -m_x)` (see [`balance_core::stability::points::cmp_2d`]).
fn cmp_offset(m: &Vec2) -> Vec2 {
    Vec2::new(m.y, -m.x)
}

impl Plant {
    /// A plant at rest with the CoM above the ankle at the nominal height.
    ///
    /// # Errors
    /// Non-positive height, mass, gravity or lag; negative `moment_max`.
    pub fn new(settings: PlantSettings) -> Result<Self, SimError> {
        settings.validate()?;
        let mut p = Self {
            settings,
            state: PlantState {
                com: Vec3::new(0.0, 0.0, settings.z_g),
                com_vel: Vec3::zeros(),
                cop: Vec2::zeros(),
            },
            applied: Applied {
                cop_cmd: Vec2::zeros(),
                cop_saturated: false,
                moment: Vec2::zeros(),
                vertical_force: settings.mass * settings.g,
                lost_contact: false,
            },
        };
        p.set_state(p.state);
        Ok(p)
    }

    /// The settings.
    #[must_use]
    pub fn settings(&self) -> &PlantSettings {
        &self.settings
    }

    /// The current state.
    #[must_use]
    pub fn state(&self) -> &PlantState {
        &self.state
    }

    /// What was applied in the last step.
    #[must_use]
    pub fn applied(&self) -> &Applied {
        &self.applied
    }

    /// Replaces the state, enforcing the model's constraints (1D: `y = 0`;
    /// LIP: `z = z_g`; IP: `|r_C| = L` with the velocity tangent; CoP in the
    /// BoS).
    pub fn set_state(&mut self, s: PlantState) {
        self.state = s;
        self.state.cop = self.settings.bos.project(&s.cop);
        self.constrain();
    }

    /// An instantaneous CoM velocity change (a push impulse `M dv`), in m/s.
    pub fn apply_impulse(&mut self, dv: Vec3) {
        self.state.com_vel += dv;
        self.constrain();
    }

    /// The xCoM/ICP (5.12) with the nominal `omega`, in m.
    #[must_use]
    pub fn xcom(&self) -> Vec2 {
        let w = self.settings.omega();
        Vec2::new(
            self.state.com.x + self.state.com_vel.x / w,
            self.state.com.y + self.state.com_vel.y / w,
        )
    }

    /// Sets the command held during the next steps; returns what is applied.
    pub fn set_command(&mut self, cmd: &ReducedCommand) -> Applied {
        let s = &self.settings;
        let raw = if self.is_1d() {
            Vec2::new(cmd.cop.x, 0.0)
        } else {
            cmd.cop
        };
        let cop_cmd = s.bos.project(&raw);
        let cop_saturated =
            (cop_cmd - raw).norm() > 1e-12 || !raw.x.is_finite() || !raw.y.is_finite();
        let clamp = |v: f64| {
            if v.is_finite() {
                v.clamp(-s.moment_max, s.moment_max)
            } else {
                0.0
            }
        };
        let mut moment = Vec2::new(clamp(cmd.moment.x), clamp(cmd.moment.y));
        if self.is_1d() {
            moment.x = 0.0;
        }
        let fz = match (s.model, cmd.vertical_force) {
            (PlantModel::PointMass3d, Some(f)) if f.is_finite() => f.max(0.0),
            _ => s.mass * s.g,
        };
        self.applied = Applied {
            cop_cmd,
            cop_saturated,
            moment,
            vertical_force: fz,
            lost_contact: false,
        };
        if s.lag.is_none() {
            self.state.cop = cop_cmd;
        }
        self.applied
    }

    fn is_1d(&self) -> bool {
        !self.settings.model.is_2d()
    }

    /// Derivatives `(r_C', v', r_p')` of the state with an external force
    /// `f_ext` (N) acting on the CoM.
    fn deriv(&mut self, com: &Vec3, vel: &Vec3, cop: &Vec2, f_ext: &Vec3) -> Deriv {
        let s = self.settings;
        let a = self.applied;
        let m = s.mass;
        let acc = match s.model {
            PlantModel::Lip1d | PlantModel::Lip2d => {
                // r_g'' = omega^2 (r_g - r_p - m_c/(M g)) + f_ext/M (5.58)-(5.60).
                let w2 = s.g / s.z_g;
                let cmp = cop + cmp_offset(&a.moment) / (m * s.g);
                Vec3::new(
                    w2 * (com.x - cmp.x) + f_ext.x / m,
                    w2 * (com.y - cmp.y) + f_ext.y / m,
                    0.0,
                )
            }
            PlantModel::PointMass3d => {
                let fz = a.vertical_force;
                let z = com.z.max(1e-6);
                let lam = fz / z;
                let cmp = if fz > 0.0 {
                    cop + cmp_offset(&a.moment) / fz
                } else {
                    *cop
                };
                Vec3::new(
                    (lam * (com.x - cmp.x) + f_ext.x) / m,
                    (lam * (com.y - cmp.y) + f_ext.y) / m,
                    fz / m - s.g + f_ext.z / m,
                )
            }
            PlantModel::Ip1d => {
                // f = lambda (r_C - r_cmp), lambda from d^2/dt^2 |r_C|^2 = 0:
                // lambda/M (x (x - x_cmp) + z^2) - g z + |v|^2 + r.f_ext/M = 0.
                let cmp = cop.x + a.moment.y / (m * s.g);
                let den = com.x * (com.x - cmp) + com.z * com.z;
                let num = s.g * com.z
                    - vel.x * vel.x
                    - vel.z * vel.z
                    - (com.x * f_ext.x + com.z * f_ext.z) / m;
                let lam_m = if den.abs() > 1e-9 { num / den } else { 0.0 };
                if lam_m < 0.0 {
                    self.applied.lost_contact = true;
                }
                let lam_m = lam_m.max(0.0);
                Vec3::new(
                    lam_m * (com.x - cmp) + f_ext.x / m,
                    0.0,
                    lam_m * com.z - s.g + f_ext.z / m,
                )
            }
        };
        let cop_rate = match s.lag {
            // (5.33): x_p' = -(x_p - x_p^des) / T_p.
            Some(tp) => (a.cop_cmd - cop) / tp,
            None => Vec2::zeros(),
        };
        (*vel, acc, cop_rate)
    }

    /// Advances the state by `dt` seconds (one RK4 step) with the held
    /// command and an external force `f_ext` (N) on the CoM.
    pub fn step(&mut self, dt: f64, f_ext: &Vec3) {
        let PlantState { com, com_vel, cop } = self.state;
        let k1 = self.deriv(&com, &com_vel, &cop, f_ext);
        let h = 0.5 * dt;
        let k2 = self.deriv(
            &(com + k1.0 * h),
            &(com_vel + k1.1 * h),
            &(cop + k1.2 * h),
            f_ext,
        );
        let k3 = self.deriv(
            &(com + k2.0 * h),
            &(com_vel + k2.1 * h),
            &(cop + k2.2 * h),
            f_ext,
        );
        let k4 = self.deriv(
            &(com + k3.0 * dt),
            &(com_vel + k3.1 * dt),
            &(cop + k3.2 * dt),
            f_ext,
        );
        let c = dt / 6.0;
        self.state.com += (k1.0 + k2.0 * 2.0 + k3.0 * 2.0 + k4.0) * c;
        self.state.com_vel += (k1.1 + k2.1 * 2.0 + k3.1 * 2.0 + k4.1) * c;
        self.state.cop += (k1.2 + k2.2 * 2.0 + k3.2 * 2.0 + k4.2) * c;
        // Convex combinations of BoS points stay in the BoS; this only removes
        // round-off.
        self.state.cop = self.settings.bos.project(&self.state.cop);
        self.constrain();
    }

    fn constrain(&mut self) {
        let s = self.settings;
        let st = &mut self.state;
        if !s.model.is_2d() {
            st.com.y = 0.0;
            st.com_vel.y = 0.0;
            st.cop.y = 0.0;
        }
        match s.model {
            PlantModel::Lip1d | PlantModel::Lip2d => {
                st.com.z = s.z_g;
                st.com_vel.z = 0.0;
            }
            PlantModel::Ip1d => {
                // Back onto the circle |r_C| = L, velocity tangent to it.
                let r = Vec2::new(st.com.x, st.com.z);
                let n = r.norm();
                if n > 1e-9 {
                    let u = r / n;
                    let p = u * s.z_g;
                    st.com.x = p.x;
                    st.com.z = p.y;
                    let v = Vec2::new(st.com_vel.x, st.com_vel.z);
                    let vt = v - u * u.dot(&v);
                    st.com_vel.x = vt.x;
                    st.com_vel.z = vt.y;
                }
            }
            PlantModel::PointMass3d => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use balance_core::stability::points::lip_closed_form;

    #[test]
    fn lip_matches_the_closed_form_5_16() {
        let data = DataSet::hoap2();
        let mut p =
            Plant::new(PlantSettings::from_data(PlantModel::Lip1d, &data).unwrap()).unwrap();
        p.set_state(PlantState {
            com: Vec3::new(0.01, 0.0, data.z_g),
            com_vel: Vec3::new(0.2, 0.0, 0.0),
            cop: Vec2::zeros(),
        });
        let xp = 0.05;
        p.set_command(&ReducedCommand {
            cop: Vec2::new(xp, 0.0),
            ..ReducedCommand::default()
        });
        let dt = 1e-3;
        for _ in 0..1000 {
            p.step(dt, &Vec3::zeros());
        }
        let (x, v) = lip_closed_form(0.01, 0.2, xp, data.omega(), 1.0).unwrap();
        assert!(
            (p.state().com.x - x).abs() < 1e-9 * x.abs().max(1.0),
            "{} vs {x}",
            p.state().com.x
        );
        assert!((p.state().com_vel.x - v).abs() < 1e-8 * v.abs().max(1.0));
    }

    #[test]
    fn cop_command_is_limited_to_the_bos_and_lag_is_first_order() {
        let data = DataSet::hoap2();
        let mut st = PlantSettings::from_data(PlantModel::Lip2d, &data).unwrap();
        st.lag = Some(0.02);
        let mut p = Plant::new(st).unwrap();
        let a = p.set_command(&ReducedCommand {
            cop: Vec2::new(0.5, 0.0),
            ..ReducedCommand::default()
        });
        assert!(a.cop_saturated);
        assert!((a.cop_cmd.x - 0.058).abs() < 1e-12);
        for _ in 0..20 {
            p.step(1e-3, &Vec3::zeros());
        }
        // After one time constant the lag reached 1 - 1/e of the step.
        // (RK4 error ~1e-9 here; forward Euler would be off by ~1e-3.)
        let expect = 0.058 * (1.0 - (-1.0f64).exp());
        assert!(
            (p.state().cop.x - expect).abs() < 1e-7,
            "{}",
            p.state().cop.x
        );
    }

    #[test]
    fn ip_linearizes_to_the_lip_and_keeps_its_length() {
        let data = DataSet::hoap2();
        let mk = |m| {
            let mut p = Plant::new(PlantSettings::from_data(m, &data).unwrap()).unwrap();
            p.set_state(PlantState {
                com: Vec3::new(0.001, 0.0, data.z_g),
                com_vel: Vec3::zeros(),
                cop: Vec2::zeros(),
            });
            p
        };
        let (mut ip, mut lip) = (mk(PlantModel::Ip1d), mk(PlantModel::Lip1d));
        for _ in 0..300 {
            ip.step(1e-3, &Vec3::zeros());
            lip.step(1e-3, &Vec3::zeros());
        }
        let (xi, xl) = (ip.state().com.x, lip.state().com.x);
        // Small angles: within a few percent of the LIP, and slower (gravity
        // torque ~ sin, and the CoM drops).
        assert!(xi > 0.0 && (xi - xl).abs() < 0.05 * xl, "{xi} vs {xl}");
        let r = (ip.state().com.x.powi(2) + ip.state().com.z.powi(2)).sqrt();
        assert!((r - data.z_g).abs() < 1e-12);
    }

    #[test]
    fn reaction_wheel_moment_shifts_the_cmp_and_is_bounded() {
        let data = DataSet::hoap2();
        let mut st = PlantSettings::from_data(PlantModel::Lip1d, &data).unwrap();
        st.moment_max = data.moment_max;
        let mut p = Plant::new(st).unwrap();
        let a = p.set_command(&ReducedCommand {
            moment: Vec2::new(0.0, 10.0),
            ..ReducedCommand::default()
        });
        assert_eq!(a.moment, Vec2::new(0.0, 2.0));
        p.step(1e-4, &Vec3::zeros());
        // x_g'' = -omega^2 x_RW^max (5.58)-(5.60).
        let acc = p.state().com_vel.x / 1e-4;
        let expect = -data.omega().powi(2) * data.x_rw_max();
        assert!((acc - expect).abs() < 1e-6 * expect.abs());
    }
}
