//! Bindings of the ZMP-family stabilizers of sections 5.4.1-5.4.5 (ankle
//! PD (5.14), ZMP manipulation (5.18)-(5.23), velocity-based ZMP
//! (5.24)-(5.26), best CoM-ZMP regulator (5.27)-(5.31), GRF-lag tracking
//! (5.32)-(5.34), TPCC (5.35)-(5.44)). Re-exported by
//! `humanoid_balance.stabilizers`.

use balance_core::stabilizer::ankle_pd::{AnklePd, AnklePdOutput, AnklePdSettings};
use balance_core::stabilizer::best_com_zmp::{
    self as bcz, BestComZmp, BestComZmpOutput, BestComZmpSettings, PhaseLine,
};
use balance_core::stabilizer::grf_lag::{
    self as gl, GrfLagFilter, GrfLagInput, GrfLagOutput, GrfLagSettings, GrfLagStabilizer,
};
use balance_core::stabilizer::tpcc::{Tpcc, TpccForm, TpccInput, TpccOutput, TpccSettings};
use balance_core::stabilizer::velocity_zmp::{
    LipVelocityZmp, LipVelocityZmpInput, LipVelocityZmpOutput, LipVelocityZmpSettings,
    ZmpPlannerManipulator, ZmpPlannerManipulatorInput, ZmpPlannerManipulatorOutput,
    ZmpPlannerManipulatorSettings,
};
use balance_core::stabilizer::zmp_manipulation::{
    VerticalOutput, ZmpManipulation, ZmpManipulationSettings, ZmpOutput,
};
use balance_core::{Vec2, Vec3};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::broadcast as bc;
use crate::conv::{
    self, ArrayLike, CoreResult, F64Array, Field, Pole, PyPole, ToArray, ToPy, py_output,
    py_stabilizer,
};
use crate::polygon::PyConvexPolygon;

type Poly<'py> = PyRef<'py, PyConvexPolygon>;

// --- ankle PD (5.14) -------------------------------------------------------------

py_output! {
    /// The ankle torque of the PD law (5.14) and the CoP it implies
    /// (``AnklePd.step``).
    broadcast PyAnklePdOutput(AnklePdOutput) as "AnklePdOutput" {
        /// Ankle torque ``m_y`` about ``+y`` (N m), (5.14).
        torque: f64,
        /// The CoP the torque implies, ``x_p = -m_y/f_z`` (m, about the ankle).
        cop: f64,
        /// Whether that CoP lies outside the BoS (the law does not saturate).
        cop_outside_bos: bool,
    }
}

py_stabilizer! {
    /// Ankle-torque PD controller (5.14), the chapter's negative example
    /// (section 5.4): ``m_y = -k_d xdot_g - k_p x_g``, no BoS limiter.
    /// Stabilizes the upright posture iff ``k_p > f_z`` and ``k_d > 0``.
    ///
    /// Keyword arguments: ``k_p`` (N m/m, 150), ``k_d`` (N m s/m, 20),
    /// ``bos_min``, ``bos_max`` (m, -0.096, 0.096).
    PyAnklePd(AnklePd, AnklePdSettings) as "AnklePd" {
        new(s) => AnklePd::new(s),
        settings { k_p: f64, k_d: f64, bos_min: f64, bos_max: f64 }
        broadcast {
            /// One step from the gCoM ``x_g`` (m, about the ankle), ``xdot_g``
            /// (m/s) and the vertical GRF ``f_z`` (N, ``BalanceError`` if
            /// ``<= 0``: no contact).
            fn step(&mut self, x_g: f64, xdot_g: f64, f_z: f64) -> AnklePdOutput = self.0.step(x_g, xdot_g, f_z);
        }
        methods {
        }
    }
}

// --- ZMP manipulation (5.18)-(5.23) ---------------------------------------------

py_output! {
    /// Output of the vertical law (5.18), (5.21).
    broadcast PyVerticalOutput(VerticalOutput) as "VerticalOutput" {
        /// Vertical force ``f_z`` (N), (5.18).
        f_z: f64,
        /// ``beta = M z / f_z`` (s^2), (5.21).
        beta: f64,
    }
}

py_output! {
    /// A ZMP reference after the BoS limiter (Fig. 5.6).
    broadcast PyZmpOutput(ZmpOutput) as "ZmpOutput" {
        /// ZMP reference in ``[bos_min, bos_max]`` (m).
        zmp: f64,
        /// The law's value before the limiter (m).
        zmp_unsaturated: f64,
        /// Whether the limiter of Fig. 5.6 clipped the law to the BoS.
        saturated: bool,
    }
}

py_stabilizer! {
    /// ZMP manipulation-type stabilizer (section 5.4.1, Fig. 5.6): the
    /// vertical law (5.18) ``f_z = k_z (z^des - z) - d_z zdot + M g``, the
    /// regulator (5.23) ``u = x_g + k_v xdot_g + k_x (x_g - x^des)`` and the
    /// tracker (5.22) ``u = x_g + k_v (xdot_g - v^des)``, BoS-limited. The
    /// printed unit gains are the defaults.
    ///
    /// Keyword arguments: ``mass`` (kg, 7), ``g``, ``k_z`` (N/m, 1),
    /// ``d_z`` (N s/m, 1), ``k_x`` (1), ``k_v`` (s, 1), ``bos_min``,
    /// ``bos_max`` (m, -0.096, 0.096).
    PyZmpManipulation(ZmpManipulation, ZmpManipulationSettings) as "ZmpManipulation" {
        new(s) => ZmpManipulation::new(s),
        settings { mass: f64, g: f64, k_z: f64, d_z: f64, k_x: f64, k_v: f64, bos_min: f64, bos_max: f64 }
        broadcast {
            /// The vertical law (5.18) and ``beta`` (5.21) from the height ``z``
            /// (m), ``zdot`` (m/s) and ``z_des`` (m); ``BalanceError`` if it
            /// asks for ``f_z <= 0``.
            fn vertical(&self, z: f64, zdot: f64, z_des: f64) -> VerticalOutput = self.0.vertical(z, zdot, z_des);

            /// The regulator (5.23), BoS-limited (m, m/s, m).
            fn regulate(&self, x_g: f64, xdot_g: f64, x_des: f64) -> ZmpOutput = self.0.regulate(x_g, xdot_g, x_des);

            /// The tracker (5.22), BoS-limited (m, m/s, m/s).
            fn track(&self, x_g: f64, xdot_g: f64, v_des: f64) -> ZmpOutput = self.0.track(x_g, xdot_g, v_des);

            /// One regulator step: the vertical law and (5.23); returns
            /// ``(VerticalOutput, ZmpOutput)``.
            fn step(&mut self, x_g: f64, xdot_g: f64, z: f64, zdot: f64, x_des: f64, z_des: f64) -> (VerticalOutput, ZmpOutput) =
                self.0.step(x_g, xdot_g, z, zdot, x_des, z_des);
        }
        methods {
        }
    }
}

// --- velocity-based ZMP (5.24)-(5.26) -------------------------------------------

py_output! {
    /// The commanded gCoM velocity (5.26) and the errors it feeds back
    /// (``LipVelocityZmp.step``; ground plane, ``(2,)`` each).
    broadcast PyLipVelocityZmpOutput(LipVelocityZmpOutput) as "LipVelocityZmpOutput" {
        /// Commanded gCoM velocity ``u`` (5.26), m/s.
        u: Vec2,
        /// Desired ZMP ``r_g^des - rddot_g^des/omega^2`` (5.11), m
        /// (BoS-clamped if a ``bos`` is set).
        r_p_des: Vec2,
        /// gCoM error ``r_g^des - r_g``, m.
        e_g: Vec2,
        /// ZMP error ``r_p^des - r_p``, m.
        e_p: Vec2,
        /// Whether the optional BoS clamp was active.
        saturated: bool,
    }
}

py_stabilizer! {
    /// LIP-constrained velocity-based ZMP stabilizer (section 5.4.2, Fig.
    /// 5.8), (5.26): ``u = rdot_g^des + K_g e_g - K_p e_p``. The ISS gain
    /// conditions ``k_g > omega > 1``, ``0 < k_p < omega - alpha^2/omega -
    /// gamma^2`` are checked at construction.
    ///
    /// Keyword arguments: ``z_g`` (m, 0.279), ``g``, ``k_g`` (pair, 1/s,
    /// (8, 8)), ``k_p`` (pair, 1/s, (3, 3)), ``iss_constants`` (optional
    /// ``(alpha, gamma)``), ``bos`` (optional ``ConvexPolygon`` to clamp the
    /// desired ZMP; none by default, as in the chapter).
    PyLipVelocityZmp(LipVelocityZmp, LipVelocityZmpSettings) as "LipVelocityZmp" {
        new(s) => LipVelocityZmp::new(s),
        settings { z_g: f64, g: f64, k_g: [f64; 2], k_p: [f64; 2], iss_constants: (f64, f64), bos: Poly<'_> }
        getters {
            /// ``omega = sqrt(g/z_g)`` (1/s) of (5.26).
            omega: f64 = |s| s.0.omega();
        }
        broadcast {
            /// One step from the desired gCoM position, velocity and
            /// acceleration, the measured gCoM ``r_g`` and ZMP ``r_p`` (all
            /// ``(2,)``).
            fn step(&mut self, r_g_des: Vec2, rdot_g_des: Vec2, rddot_g_des: Vec2, r_g: Vec2, r_p: Vec2) -> LipVelocityZmpOutput =
                self.0.step(&LipVelocityZmpInput { r_g_des, rdot_g_des, rddot_g_des, r_g, r_p });
        }
        methods {

        }
    }
}

py_output! {
    /// The integrated CoM references (5.24) and the planner ZMP of Fig. 5.7
    /// (``ZmpPlannerManipulator.step``).
    PyZmpPlannerManipulatorOutput(ZmpPlannerManipulatorOutput) as "ZmpPlannerManipulatorOutput" {
        /// CoM velocity reference ``rdot_C^ref`` (integrated), m/s, ``(3,)``.
        rdot_c_ref: Vec3,
        /// Reference CoM position (integrated), m, ``(3,)``.
        r_c_ref: Vec3,
        /// Planner ZMP ``u`` after the BoS limiter, m, ``(2,)``.
        zmp: Vec2,
        /// Whether the planner ZMP was clipped to the BoS (Fig. 5.7).
        saturated: bool,
    }
}

/// ZMP planner + ZMP manipulator of Fig. 5.7 with (5.24) (integrating
/// references, semi-implicit Euler); the planner is the tracker (5.22) per
/// axis, limited to the BoS.
///
/// ``ZmpPlannerManipulator(r_c0, *, bos=None, dt=1e-3, g=9.81, k_v=(1, 1),
/// k_z=10, z_p_ref=0)``: ``r_c0`` (m, ``(3,)``) is the initial reference CoM;
/// ``bos`` defaults to the HOAP-2 foot (58, -40, 31.5, -31.5) mm.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyclass(module = "humanoid_balance._native"))]
#[pyclass(name = "ZmpPlannerManipulator", module = "humanoid_balance")]
pub struct PyZmpPlannerManipulator(ZmpPlannerManipulator, ZmpPlannerManipulatorSettings);

#[cfg_attr(feature = "stub-gen", crate::gen_stub_pymethods)]
#[pymethods]
impl PyZmpPlannerManipulator {
    #[new]
    #[pyo3(signature = (r_c0, *, bos = None, dt = None, g = None, k_v = None, k_z = None, z_p_ref = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        r_c0: ArrayLike<'_>,
        bos: Option<Poly<'_>>,
        dt: Option<f64>,
        g: Option<f64>,
        k_v: Option<[f64; 2]>,
        k_z: Option<f64>,
        z_p_ref: Option<f64>,
    ) -> PyResult<Self> {
        let r_c0 = conv::vec3("r_c0", &r_c0)?;
        let bos = match bos {
            Some(b) => b.0,
            None => PyConvexPolygon::hoap2_foot()?,
        };
        let d = ZmpPlannerManipulatorSettings::with_bos(bos);
        let s = ZmpPlannerManipulatorSettings {
            dt: dt.unwrap_or(d.dt),
            g: g.unwrap_or(d.g),
            k_v: match k_v {
                Some(v) => v.core()?,
                None => d.k_v,
            },
            k_z: k_z.unwrap_or(d.k_z),
            z_p_ref: z_p_ref.unwrap_or(d.z_p_ref),
            bos,
        };
        Ok(Self(ZmpPlannerManipulator::new(s, r_c0).py_err()?, s))
    }

    /// The settings (without ``r_c0``) as a dict.
    #[getter]
    fn settings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
        let s = &self.1;
        conv::fields_dict(
            py,
            [
                ("bos", s.bos.to_py(py)?),
                ("dt", s.dt.to_py(py)?),
                ("g", s.g.to_py(py)?),
                ("k_v", s.k_v.to_py(py)?),
                ("k_z", s.k_z.to_py(py)?),
                ("z_p_ref", s.z_p_ref.to_py(py)?),
            ],
        )
    }

    /// Resets the integrated references to ``r_c0`` (m) and ``v0`` (m/s),
    /// each ``(3,)``.
    #[pyo3(signature = (r_c0, v0 = None))]
    fn reset(&mut self, r_c0: ArrayLike<'_>, v0: Option<ArrayLike<'_>>) -> PyResult<()> {
        let r = conv::vec3("r_c0", &r_c0)?;
        let v = match v0 {
            Some(v) => conv::vec3("v0", &v)?,
            None => Vec3::zeros(),
        };
        self.0.reset(r, v).py_err()
    }

    /// One step from the desired CoM velocity ``rdot_c_des`` and the measured
    /// CoM ``r_c``, ``rdot_c`` (``(3,)`` each); ``BalanceError`` if
    /// ``beta^ref`` is undefined (CoM below the ZMP or ``zdd + g <= 0``).
    fn step(
        &mut self,
        rdot_c_des: ArrayLike<'_>,
        r_c: ArrayLike<'_>,
        rdot_c: ArrayLike<'_>,
    ) -> PyResult<PyZmpPlannerManipulatorOutput> {
        let i = ZmpPlannerManipulatorInput {
            rdot_c_des: conv::vec3("rdot_c_des", &rdot_c_des)?,
            r_c: conv::vec3("r_c", &r_c)?,
            rdot_c: conv::vec3("rdot_c", &rdot_c)?,
        };
        self.0.step(&i).py_err().map(PyZmpPlannerManipulatorOutput)
    }
}

// --- best CoM-ZMP regulator (5.27)-(5.31) ----------------------------------------

py_output! {
    /// The ZMP reference of the best CoM-ZMP regulator (5.27), absolute and
    /// shifted, and where the state lies w.r.t. the strip (5.30)
    /// (``BestComZmp.step``).
    broadcast PyBestComZmpOutput(BestComZmpOutput) as "BestComZmpOutput" {
        /// ZMP reference ``x_p^ref`` (absolute, after the limiter), m.
        zmp: f64,
        /// The same in shifted coordinates, ``u = x_p^ref - x_g^des``, m.
        u_shifted: f64,
        /// The unsaturated law ``-k1 x* - k2 xdot*`` (shifted), m.
        u_unsaturated: f64,
        /// Whether the BoS limiter was active.
        saturated: bool,
        /// Shifted xCoM ``x* + xdot*/omega``, m.
        xcom_shifted: f64,
        /// Whether the state is strictly inside the strip (5.30).
        in_stability_region: bool,
    }
}

fn lines(l: [PhaseLine; 2]) -> [(f64, f64); 2] {
    l.map(|p| (p.slope, p.intercept))
}

py_stabilizer! {
    /// Regulator-type ZMP stabilizer, the "best CoM-ZMP regulator"
    /// (5.27)-(5.31), with the BoS limiter: ``u = -k1 x* - k2 xdot*`` (the
    /// ERRATA reading; (5.27) prints the gains swapped), gains from the poles
    /// ``omega q1``, ``omega q2``: ``k1 = -(q1 q2 + 1)``, ``k2 = (q1 +
    /// q2)/omega``. Poles ``(-1, q)`` make the constrained-control and
    /// dynamic-stability regions overlap (Fig. 5.9 B).
    ///
    /// Keyword arguments: ``z_g`` (m, 0.279), ``g``, ``poles`` (two
    /// dimensionless poles, complex or real; default ``(-1, -0.2)``),
    /// ``bos_min``, ``bos_max`` (m, -0.096, 0.096).
    PyBestComZmp(BestComZmp, BestComZmpSettings) as "BestComZmp" {
        new(s) => BestComZmp::new(s),
        settings { z_g: f64, g: f64, poles: Vec<PyPole>, bos_min: f64, bos_max: f64 }
        getters {
            /// ``omega = sqrt(g/z_g)`` (1/s) of (5.28).
            omega: f64 = |s| s.0.omega();
            /// Gains ``(k1, k2)`` (dimensionless, s) of ``u = -k1 x* - k2 xdot*``.
            gains: (f64, f64) = |s| {
                let [k1, k2] = s.0.gains();
                (k1, k2)
            };
        }
        broadcast {
            /// One step: ``u = sat(-k1 x* - k2 xdot*)`` on the shifted limits,
            /// returned as the absolute ZMP ``x_g^des + u`` (m, m/s, m).
            fn step(&mut self, x_g: f64, xdot_g: f64, x_des: f64) -> BestComZmpOutput = self.0.step(x_g, xdot_g, x_des);
        }
        methods {

            /// Closed-loop matrix of (5.28), ``[[0, 1], [omega^2 (k1 + 1),
            /// omega^2 k2]]`` (limiter inactive).
            fn closed_loop_matrix<'py>(&self, py: Python<'py>) -> F64Array<'py> {
                self.0.closed_loop_matrix().array(py)
            }

            /// Whether ``k2 = k1/omega``: the regions overlap (section 5.4.3).
            fn is_overlapping(&self) -> bool {
                self.0.is_overlapping()
            }

            /// Shifted BoS limits ``(bos_min - x_des, bos_max - x_des)``, m.
            fn shifted_limits(&self, x_des: f64) -> (f64, f64) {
                let [a, b] = self.0.shifted_limits(x_des);
                (a, b)
            }

            /// The two boundary lines of the strip (5.30) in the shifted
            /// phase plane, as ``(slope, intercept)`` pairs (1/s, m/s) for the
            /// lower and upper limit.
            fn stability_boundaries(&self, x_des: f64) -> [(f64, f64); 2] {
                lines(self.0.stability_boundaries(x_des))
            }

            /// The two constrained-control lines (5.31) as ``(slope,
            /// intercept)`` pairs, or None when ``k2 = 0`` (vertical lines).
            fn constrained_control_boundaries(&self, x_des: f64) -> Option<[(f64, f64); 2]> {
                self.0.constrained_control_boundaries(x_des).map(lines)
            }

        }
    }
}

/// Whether dimensionless poles satisfy the overlap condition ``(q1 + 1)(q2 +
/// 1) = 0`` of section 5.4.3, within ``tol``.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
#[pyo3(signature = (poles, *, tol = 1e-9))]
fn poles_overlap(poles: Vec<PyPole>, tol: f64) -> PyResult<bool> {
    let q: [Pole; 2] = poles.core()?;
    Ok(bcz::poles_overlap(&q, tol))
}

// --- GRF lag (5.32)-(5.34) ----------------------------------------------------------

py_output! {
    /// The commanded ZMP of the GRF-lag tracking law (5.34) and its
    /// tracking error (``GrfLagStabilizer.step``).
    broadcast PyGrfLagOutput(GrfLagOutput) as "GrfLagOutput" {
        /// Commanded ZMP ``u`` (m).
        u: f64,
        /// Tracking error ``e_x = x^des - x`` (m, m/s, m), ``(3,)``.
        error: Vec3,
    }
}

py_stabilizer! {
    /// ZMP tracking stabilizer with a first-order GRF/ZMP lag (5.32)-(5.34),
    /// gains ``K`` by Ackermann pole placement on ``(A, B)`` of (5.34):
    /// ``u = x_p^des + T_p xdot_p^des + K e_x``, ``e_x = x^des - x`` (the sign
    /// consistent with ``A - B K``; the text prints ``-K e_x``).
    ///
    /// Keyword arguments: ``omega`` (1/s, data set (5.17)), ``t_p`` (s, 0.05
    /// placeholder), ``poles`` (three poles in 1/s; default ``(-omega, -0.2
    /// omega, -1/T_p)``).
    PyGrfLagStabilizer(GrfLagStabilizer, GrfLagSettings) as "GrfLagStabilizer" {
        new(s) => GrfLagStabilizer::new(s),
        settings { omega: f64, t_p: f64, poles: Vec<PyPole> }
        methods {
            /// Gains ``K = [k1, k2, k3]`` (1, s, 1), ``(3,)``.
            #[getter]
            fn gains<'py>(&self, py: Python<'py>) -> F64Array<'py> {
                self.0.gains().array(py)
            }

            /// Closed-loop error matrix ``A - B K``, ``(3, 3)``.
            fn closed_loop_matrix<'py>(&self, py: Python<'py>) -> F64Array<'py> {
                self.0.closed_loop_matrix().array(py)
            }

            /// The model ``(A, B)`` of (5.34).
            fn model<'py>(&self, py: Python<'py>) -> (F64Array<'py>, F64Array<'py>) {
                let (a, b) = self.0.model();
                (a.array(py), b.array(py))
            }

            /// One step from the measured gCoM ``x_g``, ``xdot_g``, the lagged
            /// ZMP ``x_p`` and the desired ``x_g_des``, ``xdot_g_des``,
            /// ``x_p_des``, ``xdot_p_des`` (m, m/s).
            #[pyo3(signature = (x_g, xdot_g, x_p, x_g_des, xdot_g_des, x_p_des, xdot_p_des = None))]
            #[allow(clippy::too_many_arguments)]
            fn step<'py>(
                &mut self,
                py: Python<'py>,
                x_g: ArrayLike<'py>,
                xdot_g: ArrayLike<'py>,
                x_p: ArrayLike<'py>,
                x_g_des: ArrayLike<'py>,
                xdot_g_des: ArrayLike<'py>,
                x_p_des: ArrayLike<'py>,
                xdot_p_des: Option<ArrayLike<'py>>,
            ) -> PyResult<bc::Broadcast<'py, GrfLagOutput>> {
                let zero = pyo3::types::PyFloat::new(py, 0.0).into_any();
                let args = [
                    bc::scalar("x_g", &x_g)?,
                    bc::scalar("xdot_g", &xdot_g)?,
                    bc::scalar("x_p", &x_p)?,
                    bc::scalar("x_g_des", &x_g_des)?,
                    bc::scalar("xdot_g_des", &xdot_g_des)?,
                    bc::scalar("x_p_des", &x_p_des)?,
                    bc::scalar("xdot_p_des", xdot_p_des.as_deref().unwrap_or(&zero))?,
                ];
                bc::map(py, args, |e| {
                    let i = GrfLagInput {
                        x_g: e.s(0),
                        xdot_g: e.s(1),
                        x_p: e.s(2),
                        x_g_des: e.s(3),
                        xdot_g_des: e.s(4),
                        x_p_des: e.s(5),
                        xdot_p_des: e.s(6),
                    };
                    self.0.step(&i)
                })
            }
        }
    }
}

/// The pair ``(A, B)`` of (5.34) for ``omega`` (1/s) and ``t_p`` (s).
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
fn grf_lag_model(py: Python<'_>, omega: f64, t_p: f64) -> PyResult<(F64Array<'_>, F64Array<'_>)> {
    let omega = conv::finite("omega", omega)?;
    let t_p = conv::finite("t_p", t_p)?;
    let (a, b) = gl::grf_lag_model(omega, t_p);
    Ok((a.array(py), b.array(py)))
}

/// The first-order GRF/ZMP lag (5.32)/(5.33) discretized exactly for a
/// command held over ``dt`` (zero-order hold), for simulation:
/// ``GrfLagFilter(t_p, dt, x0=0.0)``.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyclass(module = "humanoid_balance._native"))]
#[pyclass(name = "GrfLagFilter", module = "humanoid_balance")]
pub struct PyGrfLagFilter(GrfLagFilter);

crate::broadcast::py_methods! {
    impl PyGrfLagFilter {
        getters {
            /// Current (lagged) ZMP, m.
            output: f64 = |s| s.0.output();
        }

        #[new]
        #[pyo3(signature = (t_p, dt, x0 = 0.0))]
        fn new(t_p: f64, dt: f64, x0: f64) -> PyResult<Self> {
            GrfLagFilter::new(t_p, dt, x0).py_err().map(Self)
        }

        /// Resets the output to ``x0`` (m).
        #[pyo3(signature = (x0 = 0.0))]
        fn reset(&mut self, x0: f64) -> PyResult<()> {
            self.0.reset(x0).py_err()
        }

        /// Advances one sample with the command ``x_p_des`` (m) held; returns
        /// the new output.
        fn step(&mut self, x_p_des: f64) -> PyResult<f64> {
            self.0.step(x_p_des).py_err()
        }
    }
}

// --- TPCC (5.35)-(5.44) --------------------------------------------------------------

impl Field<TpccForm> for String {
    fn core(self) -> PyResult<TpccForm> {
        match self.as_str() {
            "full" => Ok(TpccForm::Full),
            "simplified" => Ok(TpccForm::Simplified),
            other => Err(PyValueError::new_err(format!(
                "form: expected 'full' or 'simplified', got {other:?}"
            ))),
        }
    }
}

impl ToPy for TpccForm {
    type Stub = String;
    fn to_py<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let s = match self {
            TpccForm::Full => "full",
            TpccForm::Simplified => "simplified",
        };
        Ok(pyo3::types::PyString::new(py, s).into_any())
    }
}

py_output! {
    /// The LIP angle (5.35) and the ZMP/CoM deviations of TPCC (5.39)-(5.44)
    /// for the next sample (``Tpcc.step``; ground plane, ``(2,)`` each).
    PyTpccOutput(TpccOutput) as "TpccOutput" {
        /// LIP angle (5.35) ``[theta_y, -theta_x]``, rad.
        theta: Vec2,
        /// Desired ZMP deviation ``Delta r_p(t_{k+1})`` of (5.39)/(5.43), m.
        delta_zmp: Vec2,
        /// Desired ZMP for the next sample, ``r_p_ref + Delta r_p``, m.
        zmp_des: Vec2,
        /// ZMP tracking error used by (5.42)/(5.44), m.
        zmp_error: Vec2,
        /// CoM deviation ``Delta r_g(t_{k+1})`` of (5.42)/(5.44), m.
        delta_com: Vec2,
    }
}

py_stabilizer! {
    /// Torso position compliance control (TPCC), section 5.4.5,
    /// (5.35)-(5.44): the IP PD (5.37) in discrete form (5.39) (``form="full"``)
    /// or (5.43) (``"simplified"``) and the ZMP compensation (5.42)/(5.44).
    /// Construction checks (5.38): ``K > g``, ``T_D > 0``.
    ///
    /// Keyword arguments: ``dt`` (s, 1e-3), ``k`` (m/s^2, ``2 g``), ``t_d``
    /// (s, 0.1), ``z_g`` (m, 0.279), ``g``, ``form`` (``"full"``).
    PyTpcc(Tpcc, TpccSettings) as "Tpcc" {
        new(s) => Tpcc::new(s),
        settings { dt: f64, k: f64, t_d: f64, z_g: f64, g: f64, form: String }
        methods {
            /// Like the constructor but without the gain conditions (5.38),
            /// e.g. to show the instability with ``K < g``.
            #[staticmethod]
            #[pyo3(signature = (*, dt = None, k = None, t_d = None, z_g = None, g = None, form = None))]
            fn unchecked(
                dt: Option<f64>,
                k: Option<f64>,
                t_d: Option<f64>,
                z_g: Option<f64>,
                g: Option<f64>,
                form: Option<String>,
            ) -> PyResult<Self> {
                let s = conv::or_default!(d = TpccSettings { dt, k, t_d, z_g, g }, form: match form {
                    Some(f) => f.core()?,
                    None => d.form,
                });
                Ok(Self(Tpcc::unchecked(s).py_err()?, s))
            }

            /// Forgets the past samples (deviations back to zero).
            fn reset(&mut self) {
                self.0.reset();
            }

            /// LIP angle (5.35) ``(r_g - r_p)/z_g`` (rad), ``(2,)``.
            fn theta<'py>(&self, py: Python<'py>, r_g: ArrayLike<'py>, r_p: ArrayLike<'py>) -> PyResult<F64Array<'py>> {
                let r_g = conv::vec2("r_g", &r_g)?;
                let r_p = conv::vec2("r_p", &r_p)?;
                Ok(self.0.theta(&r_g, &r_p).array(py))
            }

            /// One sample ``t_k -> t_{k+1}`` from the gCoM ``r_g``, the measured
            /// ZMP ``r_p`` and the planned ZMP ``r_p_ref`` (m, ``(2,)``).
            fn step(&mut self, r_g: ArrayLike<'_>, r_p: ArrayLike<'_>, r_p_ref: ArrayLike<'_>) -> PyResult<PyTpccOutput> {
                let i = TpccInput {
                    r_g: conv::vec2("r_g", &r_g)?,
                    r_p: conv::vec2("r_p", &r_p)?,
                    r_p_ref: conv::vec2("r_p_ref", &r_p_ref)?,
                };
                self.0.step(&i).py_err().map(PyTpccOutput)
            }
        }
    }
}

/// Registers the classes and functions.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    crate::add!(m;
        classes: PyAnklePd, PyAnklePdOutput, PyZmpManipulation, PyVerticalOutput, PyZmpOutput,
            PyLipVelocityZmp, PyLipVelocityZmpOutput, PyZmpPlannerManipulator,
            PyZmpPlannerManipulatorOutput, PyBestComZmp, PyBestComZmpOutput, PyGrfLagStabilizer,
            PyGrfLagOutput, PyGrfLagFilter, PyTpcc, PyTpccOutput;
        functions: poles_overlap, grf_lag_model;
    );
    Ok(())
}
