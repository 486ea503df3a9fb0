//! Bindings of `balance_core::stabilizer` (sections 5.4-5.8). Re-exported
//! in Python by `humanoid_balance.stabilizers`.
//!
//! Every stabilizer class takes its settings as keyword-only constructor
//! arguments (omitted ones take the core's defaults, the chapter's values
//! where it gives them), exposes them as `settings` (a dict), and returns
//! a frozen result object from `step(...)` (fields as attributes,
//! `_asdict()`); `reset()` exists where the core stabilizer has state.

use balance_core::stabilizer::cmp::{
    self as cmpmod, CmpMomentum, CmpMomentumOutput, CmpMomentumSettings, Lrwp1d, Lrwp1dOutput,
    Lrwp1dSettings, Lrwp2d, Lrwp2dOutput, Lrwp2dSettings,
};
use balance_core::stabilizer::dcm::{self as dcmmod, Dcm, DcmOutput, DcmSettings};
use balance_core::stabilizer::icp::{
    self as icpmod, Icp1d, Icp1dOutput, Icp1dSettings, Icp2d, Icp2dOutput, Icp2dSettings,
    LagEigenvalues,
};
use balance_core::{GRAVITY, Vec2, Vec3};
use pyo3::prelude::*;
use pyo3::types::PyComplex;

use crate::broadcast as bc;
use crate::conv::{CoreResult, F64Array, ToArray, py_output, py_stabilizer};
use crate::polygon::PyConvexPolygon;

type Poly<'py> = PyRef<'py, PyConvexPolygon>;

// --- ICP (5.49)-(5.57) ----------------------------------------------------------

py_output! {
    /// Output of one ``Icp1d.step``: the CoP reference after the BoS limiter
    /// (Fig. 5.12), the unlimited demand of (5.52), and whether it saturated.
    broadcast PyIcp1dOutput(Icp1dOutput) as "Icp1dOutput" {
        /// CoP reference ``x_p^ref`` in ``[x_min, x_max]`` (m).
        x_p_ref: f64,
        /// CoP demanded by (5.52) before the limiter (m).
        x_p_unlimited: f64,
        /// Whether the limiter of Fig. 5.12 clipped the demand to ``[x_min, x_max]``.
        saturated: bool,
    }
}

py_stabilizer! {
    /// 1D ICP stabilizer (5.51)/(5.52) with the BoS limiter of Fig. 5.12:
    /// ``u = 1/(1-b) x_ex^des - b/(1-b) x_ex``, ``b = exp(omega dT)``.
    ///
    /// Keyword arguments (defaults: data set (5.17)): ``omega`` (1/s,
    /// ``sqrt(9.81/0.279)``), ``dt`` (``dT`` of (5.51), s, 0.1 - not from
    /// the chapter), ``x_min``, ``x_max`` (BoS, m, -0.096, 0.096).
    PyIcp1d(Icp1d, Icp1dSettings) as "Icp1d" {
        new(s) => Icp1d::new(s),
        settings { omega: f64, dt: f64, x_min: f64, x_max: f64 }
        getters {
            /// ``b = exp(omega dT)`` of (5.51), (5.52).
            b: f64 = |s| s.0.b();
            /// The stabilizing feedback gain ``b/(b-1) > 0`` on ``x_ex``
            /// (the text's ``b/(1-b)`` has the sign wrong; ERRATA).
            feedback_gain: f64 = |s| s.0.feedback_gain();
        }
        broadcast {
            /// One step of (5.52) from the xCoM/ICP ``x_ex`` and the desired
            /// CP ``x_ex_des`` (m).
            fn step(&mut self, x_ex: f64, x_ex_des: f64) -> Icp1dOutput = self.0.step(x_ex, x_ex_des);

            /// Like ``step`` from the gCoM state: ``x_ex = x_g + xdot_g/omega``
            /// (5.3).
            fn step_from_com(&mut self, x_g: f64, xdot_g: f64, x_ex_des: f64) -> Icp1dOutput =
                self.0.step_from_com(x_g, xdot_g, x_ex_des);
        }
        methods {

        }
    }
}

py_output! {
    /// Output of one ``Icp2d.step``: the CoP reference after projection onto
    /// the BoS, the unlimited demand of (5.57), and whether it saturated.
    broadcast PyIcp2dOutput(Icp2dOutput) as "Icp2dOutput" {
        /// CoP reference ``r_p^ref`` projected onto the BoS (m), ``(2,)``.
        r_p_ref: Vec2,
        /// CoP demanded by (5.57) before the projection (m), ``(2,)``.
        r_p_unlimited: Vec2,
        /// Whether the projection changed the demand.
        saturated: bool,
    }
}

py_stabilizer! {
    /// 2D ICP stabilizer (5.57), ``r_p^ref = 1/(1-b) r_ex^des - b/(1-b)
    /// r_ex``, followed by the Euclidean projection onto the BoS polygon.
    ///
    /// Keyword arguments: ``omega`` (1/s, data set (5.17)), ``dt`` (s, 0.1),
    /// ``bos`` (a ``ConvexPolygon``; default the HOAP-2 foot about the
    /// ankle, (58, -40, 31.5, -31.5) mm).
    PyIcp2d(Icp2d, Icp2dSettings) as "Icp2d" {
        new(s) => Icp2d::new(s),
        settings { omega: f64, dt: f64, bos: Poly<'_> }
        getters {
            /// ``b = exp(omega dT)`` of (5.57).
            b: f64 = |s| s.0.b();
        }
        broadcast {
            /// One step of (5.57) from the ICP ``r_ex`` and the desired CP
            /// ``r_ex_des`` (m), each ``(2,)``.
            fn step(&mut self, r_ex: Vec2, r_ex_des: Vec2) -> Icp2dOutput = self.0.step(&r_ex, &r_ex_des);

            /// Like ``step`` from the gCoM state: ``r_ex = r_g + rdot_g/omega``
            /// (5.55).
            fn step_from_com(&mut self, r_g: Vec2, rdot_g: Vec2, r_ex_des: Vec2) -> Icp2dOutput =
                self.0.step_from_com(&r_g, &rdot_g, &r_ex_des);
        }
        methods {

        }
    }
}

/// The closed-loop matrix of (5.53) for ``[x_g, x_ex]``:
/// ``[[-omega, omega], [0, omega/(1-b)]]``, ``b = exp(omega dT)``.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
fn icp_closed_loop_matrix(py: Python<'_>, omega: f64, dt: f64) -> PyResult<F64Array<'_>> {
    Ok(icpmod::closed_loop_matrix(omega, dt).py_err()?.array(py))
}

/// The input matrix of (5.53) (for ``x_ex^des``): ``[0, -omega/(1-b)]``.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
fn icp_closed_loop_input(py: Python<'_>, omega: f64, dt: f64) -> PyResult<F64Array<'_>> {
    Ok(icpmod::closed_loop_input(omega, dt).py_err()?.array(py))
}

/// The eigenvalues of (5.53), ``[-omega, omega/(1-b)]`` (1/s): both
/// negative for every ``dT > 0``.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
fn icp_closed_loop_eigenvalues(py: Python<'_>, omega: f64, dt: f64) -> PyResult<F64Array<'_>> {
    Ok(icpmod::closed_loop_eigenvalues(omega, dt)
        .py_err()?
        .array(py))
}

/// The closed-loop matrix of (5.54) for ``[x_g, x_ex, x_p]`` with the
/// first-order CoP lag (5.33) of time constant ``t_p`` (s).
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
fn icp_lag_closed_loop_matrix(
    py: Python<'_>,
    omega: f64,
    dt: f64,
    t_p: f64,
) -> PyResult<F64Array<'_>> {
    Ok(icpmod::lag_closed_loop_matrix(omega, dt, t_p)
        .py_err()?
        .array(py))
}

bc::functions! {
    /// The discriminant ``r = (1 + omega T_p)^2 + 4 omega T_p b/(1-b)`` of the
    /// eigenvalues of (5.54) (``r < 0``: oscillatory).
    fn icp_lag_discriminant(omega: f64, dt: f64, t_p: f64) -> f64 = icpmod::lag_discriminant(omega, dt, t_p);

    /// The critical step time of (5.54), ``dT_cr = (2/omega) ln((1 + omega
    /// T_p)/(1 - omega T_p))`` (s): ``r = 0``; ``dT > dT_cr`` avoids
    /// oscillation. ``ValueError`` unless ``omega T_p < 1`` (ERRATA).
    fn icp_critical_step_time(omega: f64, t_p: f64) -> f64 = icpmod::critical_step_time(omega, t_p);
}

/// The eigenvalues of (5.54) (1/s) as Python complex numbers:
/// ``lambda_{1,2} = (omega T_p - 1 +- sqrt(r))/(2 T_p)``,
/// ``lambda_3 = -omega``, and the discriminant ``r``.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyclass(module = "humanoid_balance._native"))]
#[pyclass(name = "LagEigenvalues", module = "humanoid_balance", frozen)]
#[derive(Clone, Copy)]
pub struct PyLagEigenvalues(LagEigenvalues);

crate::broadcast::py_methods! {
    impl PyLagEigenvalues {
        getters {
            /// The discriminant ``r``.
            r: f64 = |s| s.0.r;
        }

        /// ``lambda_1`` (the ``+sqrt(r)`` root), 1/s.
        #[getter]
        fn lambda1<'py>(&self, py: Python<'py>) -> Bound<'py, PyComplex> {
            PyComplex::from_doubles(py, self.0.lambda1.0, self.0.lambda1.1)
        }

        /// ``lambda_2`` (the ``-sqrt(r)`` root), 1/s.
        #[getter]
        fn lambda2<'py>(&self, py: Python<'py>) -> Bound<'py, PyComplex> {
            PyComplex::from_doubles(py, self.0.lambda2.0, self.0.lambda2.1)
        }

        /// ``lambda_3 = -omega``, 1/s.
        #[getter]
        fn lambda3<'py>(&self, py: Python<'py>) -> Bound<'py, PyComplex> {
            PyComplex::from_doubles(py, self.0.lambda3.0, self.0.lambda3.1)
        }

        /// Whether all three eigenvalues have negative real parts.
        fn is_stable(&self) -> bool {
            self.0.is_stable()
        }

        fn __repr__(&self) -> String {
            let c = |(re, im): (f64, f64)| format!("({re:?}{im:+?}j)");
            format!(
                "LagEigenvalues(lambda1={}, lambda2={}, lambda3={}, r={:?})",
                c(self.0.lambda1),
                c(self.0.lambda2),
                c(self.0.lambda3),
                self.0.r
            )
        }
    }
}

/// The eigenvalues of the ICP loop under a CoP lag, (5.54).
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
fn icp_lag_eigenvalues(omega: f64, dt: f64, t_p: f64) -> PyResult<PyLagEigenvalues> {
    icpmod::lag_eigenvalues(omega, dt, t_p)
        .py_err()
        .map(PyLagEigenvalues)
}

// --- DCM / VRP / eCMP (5.63)-(5.79) ----------------------------------------------

py_output! {
    /// The DCM (5.63) and the references of the DCM stabilizer (5.76)-(5.79),
    /// ``Dcm.step`` (all ``(3,)``, world frame).
    broadcast PyDcmOutput(DcmOutput) as "DcmOutput" {
        /// The measured DCM ``r_X`` (5.63), m.
        r_x: Vec3,
        /// The reference DCM velocity ``rdot_X^ref`` (5.76), m/s.
        rdot_x_ref: Vec3,
        /// The reference VRP ``r_vrp^ref`` (5.77), m.
        r_vrp_ref: Vec3,
        /// The reference eCMP ``r_vrp^ref - z_vrp e_z`` (5.71), m.
        r_ecmp_ref: Vec3,
        /// The reference GRF shifted to the CoM, ``f_C^ref`` (5.79), N.
        f_c_ref: Vec3,
    }
}

py_stabilizer! {
    /// The DCM stabilizer of section 5.6.3 (Fig. 5.15): ``rdot_X^ref =
    /// rdot_X^des - k_x (r_X - r_X^des)`` (5.76), ``r_vrp^ref = r_X -
    /// rdot_X^ref/omega_X`` (5.77), ``f_C^ref = M omega_X^2 (r_C -
    /// r_vrp^ref) + M g e_z`` (5.79).
    ///
    /// Keyword arguments: ``k_x`` (1/s, 5.0 - not from the chapter),
    /// ``z_vrp`` (m, 0.279, data set (5.17)), ``mass`` (kg, 7.0), ``g``
    /// (9.81).
    PyDcm(Dcm, DcmSettings) as "Dcm" {
        new(s) => Dcm::new(s),
        settings { k_x: f64, z_vrp: f64, mass: f64, g: f64 }
        getters {
            /// ``omega_X = sqrt(g/z_vrp)`` (1/s) of the VRP (5.71), (5.77).
            omega: f64 = |s| s.0.omega();
        }
        broadcast {
            /// One step from the CoM state ``(r_c, rdot_c)`` and the desired
            /// DCM ``(r_x_des, rdot_x_des)``, each ``(3,)``: (5.63), (5.76),
            /// (5.77), (5.71), (5.79).
            fn step(&mut self, r_c: Vec3, rdot_c: Vec3, r_x_des: Vec3, rdot_x_des: Vec3) -> DcmOutput =
                self.0.step(&r_c, &rdot_c, &r_x_des, &rdot_x_des);

            /// One step from the CoM position and the measured DCM ``r_x``
            /// (then ``rdot_C = -omega_X (r_C - r_X)``, (5.64)).
            fn step_from_dcm(&mut self, r_c: Vec3, r_x: Vec3, r_x_des: Vec3, rdot_x_des: Vec3) -> DcmOutput =
                self.0.step_from_dcm(&r_c, &r_x, &r_x_des, &rdot_x_des);
        }
        methods {

        }
    }
}

/// The closed-loop matrices ``(A, B)`` of (5.78), 6x6 each, for the state
/// ``[r_C; r_X]`` and input ``[r_X^des; rdot_X^des]`` (lower-left block of
/// ``B`` is ``+k_x E``; the text prints ``-k_x E``).
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
fn dcm_closed_loop_matrices(
    py: Python<'_>,
    omega_x: f64,
    k_x: f64,
) -> PyResult<(F64Array<'_>, F64Array<'_>)> {
    let (a, b) = dcmmod::closed_loop_matrices(omega_x, k_x).py_err()?;
    Ok((a.array(py), b.array(py)))
}

// --- CMP / LRWP (5.58)-(5.62), (5.101)-(5.102) -----------------------------------

bc::functions! {
    /// The sagittal CMP (5.59)/(5.60), ``x_cmp = x_p + m_c/(M g)`` (m).
    fn cmp_1d(x_p: f64, m_c: f64, mass: f64; g: f64 = GRAVITY) -> f64 = cmpmod::cmp_1d(x_p, m_c, mass, g);

    /// The ground-plane CMP (5.59), ``r_cmp = r_p + (m_y, -m_x)/(M g)`` (m),
    /// for the tangential centroidal moment ``m_t`` (N m).
    fn stabilizer_cmp_2d(r_p: Vec2, m_t: Vec2, mass: f64; g: f64 = GRAVITY) -> Vec2 =
        cmpmod::cmp_2d(&r_p, &m_t, mass, g);

    /// The tangential centroidal moment that moves the CMP by ``r_rw = r_cmp -
    /// r_p``: ``m_t = M g (-r_rw.y, r_rw.x)`` (N m), inverse of ``cmp_2d``
    /// (lower row of (5.83)).
    fn centroidal_moment_2d(r_rw: Vec2, mass: f64; g: f64 = GRAVITY) -> Vec2 =
        cmpmod::centroidal_moment_2d(&r_rw, mass, g);

    /// LRWP gCoM dynamics (5.58), ``xdd_g = omega^2 (x_g - x_cmp)`` (m/s^2);
    /// pure arithmetic (NaN in, NaN out).
    fn lrwp_gcom_acceleration(x_g: f64, x_cmp: f64, omega: f64) -> f64 =
        Ok(cmpmod::lrwp_gcom_acceleration(x_g, x_cmp, omega));

    /// LRWP xCoM dynamics (5.61), ``xdot_ex = omega (x_ex - x_cmp)`` (m/s);
    /// pure arithmetic (NaN in, NaN out).
    fn lrwp_xcom_rate(x_ex: f64, x_cmp: f64, omega: f64) -> f64 = Ok(cmpmod::lrwp_xcom_rate(x_ex, x_cmp, omega));
}

py_output! {
    /// The CMP demand of the LRWP ICP stabilizer and its split into a CoP
    /// and a centroidal moment (5.59)-(5.62), ``Lrwp1d.step``.
    broadcast PyLrwp1dOutput(Lrwp1dOutput) as "Lrwp1dOutput" {
        /// The CMP demanded by (5.52) (with the CMP as input), m.
        x_cmp_des: f64,
        /// CoP reference after the BoS limiter, m.
        x_p_ref: f64,
        /// Centroidal moment (RW torque) reference ``m_c`` (5.60), N m.
        m_c_ref: f64,
        /// The realized CMP ``x_p_ref + m_c_ref/(M g)``, m.
        x_cmp_ref: f64,
        /// Whether the BoS interval clipped the CoP.
        cop_saturated: bool,
        /// Whether the CMP demand needs more than ``|m_c| <= m_c_max``.
        saturated: bool,
    }
}

py_stabilizer! {
    /// LRWP-capable 1D ICP stabilizer (section 5.6.1): (5.52) with the CMP
    /// (5.59) as input; the CoP takes what the BoS allows, the centroidal
    /// moment (RW torque, ``|m_c| <= m_c_max``) the rest, (5.60)-(5.62).
    ///
    /// Keyword arguments: ``omega``, ``dt``, ``x_min``, ``x_max`` (as
    /// ``Icp1d``), ``mass`` (kg, 7.0), ``g``, ``m_c_max`` (N m, 2.0, Fig.
    /// 5.13).
    PyLrwp1d(Lrwp1d, Lrwp1dSettings) as "Lrwp1d" {
        new(s) => Lrwp1d::new(s),
        settings { omega: f64, dt: f64, x_min: f64, x_max: f64, mass: f64, g: f64, m_c_max: f64 }
        getters {
            /// ``x_RW^max = m_c^max/(M g)`` (m): the interval enlargement (5.62).
            x_rw_max: f64 = |s| s.0.x_rw_max();
            /// The enlarged stability region (5.62) for the xCoM,
            /// ``(x_min - x_RW^max, x_max + x_RW^max)`` (m).
            stability_region: (f64, f64) = |s| s.0.stability_region();
        }
        broadcast {
            /// One step from the xCoM ``x_ex`` and the desired CP
            /// ``x_ex_des`` (m).
            fn step(&mut self, x_ex: f64, x_ex_des: f64) -> Lrwp1dOutput = self.0.step(x_ex, x_ex_des);
        }
        methods {

        }
    }
}

py_output! {
    /// The 2D CMP demand (5.57) split into a CoP in the BoS polygon and
    /// per-axis centroidal moments, ``Lrwp2d.step`` (``(2,)``, ground frame).
    broadcast PyLrwp2dOutput(Lrwp2dOutput) as "Lrwp2dOutput" {
        /// The CMP demanded by (5.57), m.
        r_cmp_des: Vec2,
        /// CoP reference projected onto the BoS, m.
        r_p_ref: Vec2,
        /// Tangential centroidal moment reference ``m_t`` (N m).
        m_t_ref: Vec2,
        /// The realized CMP, m.
        r_cmp_ref: Vec2,
        /// Whether the projection onto the BoS polygon moved the CoP.
        cop_saturated: bool,
        /// Whether the CMP demand needs more than ``|m_x|, |m_y| <= m_c_max``.
        saturated: bool,
    }
}

py_stabilizer! {
    /// LRWP-capable 2D ICP stabilizer: (5.57) with the CMP as input, the CoP
    /// projected onto the BoS and the remainder realized by per-axis bounded
    /// centroidal moments ``|m_x|, |m_y| <= m_c_max``, (5.59)-(5.62).
    ///
    /// Keyword arguments: ``omega``, ``dt``, ``bos`` (as ``Icp2d``),
    /// ``mass`` (kg, 7.0), ``g``, ``m_c_max`` (N m, 2.0).
    PyLrwp2d(Lrwp2d, Lrwp2dSettings) as "Lrwp2d" {
        new(s) => Lrwp2d::new(s),
        settings { omega: f64, dt: f64, bos: Poly<'_>, mass: f64, g: f64, m_c_max: f64 }
        getters {
            /// ``x_RW^max = m_c^max/(M g)`` (m) per horizontal axis, (5.62).
            x_rw_max: f64 = |s| s.0.x_rw_max();
        }
        broadcast {
            /// One step from the ICP ``r_ex`` and the desired CP ``r_ex_des``
            /// (m), each ``(2,)``.
            fn step(&mut self, r_ex: Vec2, r_ex_des: Vec2) -> Lrwp2dOutput = self.0.step(&r_ex, &r_ex_des);
        }
        methods {

        }
    }
}

py_output! {
    /// The reference CMP (5.102) and momentum rates (5.101), (5.83) of
    /// ``CmpMomentum.step`` (ground frame).
    broadcast PyCmpMomentumOutput(CmpMomentumOutput) as "CmpMomentumOutput" {
        /// The xCoM/ICP ``r_ex`` (5.55), m, ``(2,)``.
        r_ex: Vec2,
        /// The reference CMP (5.102), m, ``(2,)``.
        r_cmp_ref: Vec2,
        /// The reference VRP ``[r_cmp^ref; z_g]`` (5.71), m, ``(3,)``.
        r_vrp_ref: Vec3,
        /// Reference rate of the tangential linear momentum
        /// ``M omega^2 (r_g - r_cmp^ref)`` (5.101), N, ``(2,)``.
        pdot_t_ref: Vec2,
        /// Implied rate of the tangential centroidal angular momentum
        /// ``-M g S (r_p - r_cmp^ref)`` (5.83), N m, ``(2,)``.
        ldot_t_ref: Vec2,
    }
}

py_stabilizer! {
    /// CMP momentum-rate stabilizer of section 5.8.6: ``r_cmp^ref = r_ex -
    /// rdot_ex^des/omega + k_x (r_ex - r_ex^des)`` (5.102), ``pdot_t^ref =
    /// M omega^2 (r_g - r_cmp^ref)`` (5.101).
    ///
    /// Keyword arguments: ``z_g`` (m, 0.279), ``g``, ``mass`` (kg, 7.0),
    /// ``k_x`` (dimensionless, 1.0; decay rate ``omega k_x``).
    PyCmpMomentum(CmpMomentum, CmpMomentumSettings) as "CmpMomentum" {
        new(s) => CmpMomentum::new(s),
        settings { z_g: f64, g: f64, mass: f64, k_x: f64 }
        getters {
            /// ``omega = sqrt(g/z_g)`` (1/s) of (5.101).
            omega: f64 = |s| s.0.omega();
        }
        broadcast {
            /// One step from the gCoM state ``(r_g, rdot_g)``, the desired ICP
            /// and its velocity ``(r_ex_des, rdot_ex_des)`` and the CoP ``r_p``
            /// (all ``(2,)``, m and m/s).
            fn step(&mut self, r_g: Vec2, rdot_g: Vec2, r_ex_des: Vec2, rdot_ex_des: Vec2, r_p: Vec2) -> CmpMomentumOutput =
                self.0.step(&r_g, &rdot_g, &r_ex_des, &rdot_ex_des, &r_p);
        }
        methods {

        }
    }
}

/// Registers the classes and functions.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    crate::add!(m;
        classes: PyIcp1d, PyIcp1dOutput, PyIcp2d, PyIcp2dOutput, PyLagEigenvalues, PyDcm, PyDcmOutput,
            PyLrwp1d, PyLrwp1dOutput, PyLrwp2d, PyLrwp2dOutput, PyCmpMomentum, PyCmpMomentumOutput;
        functions: icp_closed_loop_matrix, icp_closed_loop_input, icp_closed_loop_eigenvalues,
            icp_lag_closed_loop_matrix, icp_lag_discriminant, icp_lag_eigenvalues, icp_critical_step_time,
            dcm_closed_loop_matrices, cmp_1d, stabilizer_cmp_2d, centroidal_moment_2d,
            lrwp_gcom_acceleration, lrwp_xcom_rate;
    );
    Ok(())
}
