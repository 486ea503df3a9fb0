//! Bindings of `balance_core::stabilizer` (sections 5.4-5.8). Re-exported
//! in Python by `humanoid_balance.stabilizers`.
//!
//! Every stabilizer class takes its settings as keyword-only constructor
//! arguments (omitted ones take the core's defaults, the chapter's values
//! where it gives them), exposes them as `settings` (a dict), and returns
//! a frozen result object from `step(...)` (fields as attributes,
//! `_asdict()`); `reset()` exists where the core stabilizer has state.

use balance_core::GRAVITY;
use balance_core::stabilizer::cmp::{
    self as cmpmod, CmpMomentum, CmpMomentumOutput, CmpMomentumSettings, Lrwp1d, Lrwp1dOutput,
    Lrwp1dSettings, Lrwp2d, Lrwp2dOutput, Lrwp2dSettings,
};
use balance_core::stabilizer::dcm::{self as dcmmod, Dcm, DcmOutput, DcmSettings};
use balance_core::stabilizer::icp::{
    self as icpmod, Icp1d, Icp1dOutput, Icp1dSettings, Icp2d, Icp2dOutput, Icp2dSettings,
    LagEigenvalues,
};
use pyo3::prelude::*;
use pyo3::types::PyComplex;

use crate::broadcast as bc;
use crate::conv::{CoreResult, ToPy, py_output, py_stabilizer};
use crate::polygon::PyConvexPolygon;

type Poly<'py> = PyRef<'py, PyConvexPolygon>;

// --- ICP (5.49)-(5.57) ----------------------------------------------------------

py_output! {
    /// Output of one ``Icp1d.step``: the CoP reference after the BoS limiter
    /// (Fig. 5.12), the unlimited demand of (5.52), and whether it saturated.
    broadcast PyIcp1dOutput(Icp1dOutput) as "Icp1dOutput" {
        /// CoP reference ``x_p^ref`` in ``[x_min, x_max]`` (m).
        x_p_ref,
        /// CoP demanded by (5.52) before the limiter (m).
        x_p_unlimited,
        /// Whether the limiter changed the demand.
        saturated,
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
        methods {
            /// ``b = exp(omega dT)`` of (5.52).
            #[getter]
            fn b(&self) -> f64 {
                self.0.b()
            }

            /// The stabilizing feedback gain ``b/(b-1) > 0`` on ``x_ex``
            /// (the text's ``b/(1-b)`` has the sign wrong; ERRATA).
            #[getter]
            fn feedback_gain(&self) -> f64 {
                self.0.feedback_gain()
            }

            /// One step of (5.52) from the xCoM/ICP ``x_ex`` and the desired
            /// CP ``x_ex_des`` (m).
            fn step<'py>(&mut self, py: Python<'py>, x_ex: &Bound<'py, PyAny>, x_ex_des: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
                bc::map(py, [bc::scalar("x_ex", x_ex)?, bc::scalar("x_ex_des", x_ex_des)?], |e| self.0.step(e.s(0), e.s(1)))
            }

            /// Like ``step`` from the gCoM state: ``x_ex = x_g + xdot_g/omega``
            /// (5.3).
            fn step_from_com<'py>(
                &mut self,
                py: Python<'py>,
                x_g: &Bound<'py, PyAny>,
                xdot_g: &Bound<'py, PyAny>,
                x_ex_des: &Bound<'py, PyAny>,
            ) -> PyResult<Bound<'py, PyAny>> {
                let args = [bc::scalar("x_g", x_g)?, bc::scalar("xdot_g", xdot_g)?, bc::scalar("x_ex_des", x_ex_des)?];
                bc::map(py, args, |e| self.0.step_from_com(e.s(0), e.s(1), e.s(2)))
            }
        }
    }
}

py_output! {
    /// Output of one ``Icp2d.step``: the CoP reference after projection onto
    /// the BoS, the unlimited demand of (5.57), and whether it saturated.
    broadcast PyIcp2dOutput(Icp2dOutput) as "Icp2dOutput" {
        /// CoP reference ``r_p^ref`` projected onto the BoS (m), ``(2,)``.
        r_p_ref,
        /// CoP demanded by (5.57) before the projection (m), ``(2,)``.
        r_p_unlimited,
        /// Whether the projection changed the demand.
        saturated,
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
        methods {
            /// ``b = exp(omega dT)`` of (5.52).
            #[getter]
            fn b(&self) -> f64 {
                self.0.b()
            }

            /// One step of (5.57) from the ICP ``r_ex`` and the desired CP
            /// ``r_ex_des`` (m), each ``(2,)``.
            fn step<'py>(&mut self, py: Python<'py>, r_ex: &Bound<'py, PyAny>, r_ex_des: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
                let args = [bc::vector("r_ex", r_ex, 2)?, bc::vector("r_ex_des", r_ex_des, 2)?];
                bc::map(py, args, |e| self.0.step(&e.v2(0), &e.v2(1)))
            }

            /// Like ``step`` from the gCoM state: ``r_ex = r_g + rdot_g/omega``
            /// (5.55).
            fn step_from_com<'py>(
                &mut self,
                py: Python<'py>,
                r_g: &Bound<'py, PyAny>,
                rdot_g: &Bound<'py, PyAny>,
                r_ex_des: &Bound<'py, PyAny>,
            ) -> PyResult<Bound<'py, PyAny>> {
                let args = [bc::vector("r_g", r_g, 2)?, bc::vector("rdot_g", rdot_g, 2)?, bc::vector("r_ex_des", r_ex_des, 2)?];
                bc::map(py, args, |e| self.0.step_from_com(&e.v2(0), &e.v2(1), &e.v2(2)))
            }
        }
    }
}

/// The closed-loop matrix of (5.53) for ``[x_g, x_ex]``:
/// ``[[-omega, omega], [0, omega/(1-b)]]``, ``b = exp(omega dT)``.
#[pyfunction]
fn icp_closed_loop_matrix<'py>(
    py: Python<'py>,
    omega: f64,
    dt: f64,
) -> PyResult<Bound<'py, PyAny>> {
    icpmod::closed_loop_matrix(omega, dt).py_err()?.to_py(py)
}

/// The input matrix of (5.53) (for ``x_ex^des``): ``[0, -omega/(1-b)]``.
#[pyfunction]
fn icp_closed_loop_input<'py>(py: Python<'py>, omega: f64, dt: f64) -> PyResult<Bound<'py, PyAny>> {
    icpmod::closed_loop_input(omega, dt).py_err()?.to_py(py)
}

/// The eigenvalues of (5.53), ``[-omega, omega/(1-b)]`` (1/s): both
/// negative for every ``dT > 0``.
#[pyfunction]
fn icp_closed_loop_eigenvalues<'py>(
    py: Python<'py>,
    omega: f64,
    dt: f64,
) -> PyResult<Bound<'py, PyAny>> {
    icpmod::closed_loop_eigenvalues(omega, dt)
        .py_err()?
        .to_py(py)
}

/// The closed-loop matrix of (5.54) for ``[x_g, x_ex, x_p]`` with the
/// first-order CoP lag (5.33) of time constant ``t_p`` (s).
#[pyfunction]
fn icp_lag_closed_loop_matrix<'py>(
    py: Python<'py>,
    omega: f64,
    dt: f64,
    t_p: f64,
) -> PyResult<Bound<'py, PyAny>> {
    icpmod::lag_closed_loop_matrix(omega, dt, t_p)
        .py_err()?
        .to_py(py)
}

/// The discriminant ``r = (1 + omega T_p)^2 + 4 omega T_p b/(1-b)`` of the
/// eigenvalues of (5.54) (``r < 0``: oscillatory).
#[pyfunction]
fn icp_lag_discriminant<'py>(
    py: Python<'py>,
    omega: &Bound<'py, PyAny>,
    dt: &Bound<'py, PyAny>,
    t_p: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    bc::map(
        py,
        [
            bc::scalar("omega", omega)?,
            bc::scalar("dt", dt)?,
            bc::scalar("t_p", t_p)?,
        ],
        |e| icpmod::lag_discriminant(e.s(0), e.s(1), e.s(2)),
    )
}

/// The eigenvalues of (5.54) (1/s) as Python complex numbers:
/// ``lambda_{1,2} = (omega T_p - 1 +- sqrt(r))/(2 T_p)``,
/// ``lambda_3 = -omega``, and the discriminant ``r``.
#[pyclass(name = "LagEigenvalues", module = "humanoid_balance", frozen)]
#[derive(Clone, Copy)]
pub struct PyLagEigenvalues(LagEigenvalues);

#[pymethods]
impl PyLagEigenvalues {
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

    /// The discriminant ``r``.
    #[getter]
    fn r(&self) -> f64 {
        self.0.r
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

/// The eigenvalues of the ICP loop under a CoP lag, (5.54).
#[pyfunction]
fn icp_lag_eigenvalues(omega: f64, dt: f64, t_p: f64) -> PyResult<PyLagEigenvalues> {
    icpmod::lag_eigenvalues(omega, dt, t_p)
        .py_err()
        .map(PyLagEigenvalues)
}

/// The critical step time of (5.54), ``dT_cr = (2/omega) ln((1 + omega
/// T_p)/(1 - omega T_p))`` (s): ``r = 0``; ``dT > dT_cr`` avoids
/// oscillation. ``ValueError`` unless ``omega T_p < 1`` (ERRATA).
#[pyfunction]
fn icp_critical_step_time<'py>(
    py: Python<'py>,
    omega: &Bound<'py, PyAny>,
    t_p: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    bc::map(
        py,
        [bc::scalar("omega", omega)?, bc::scalar("t_p", t_p)?],
        |e| icpmod::critical_step_time(e.s(0), e.s(1)),
    )
}

// --- DCM / VRP / eCMP (5.63)-(5.79) ----------------------------------------------

py_output! {
    /// Output of one ``Dcm.step`` (all ``(3,)``, world frame).
    broadcast PyDcmOutput(DcmOutput) as "DcmOutput" {
        /// The measured DCM ``r_X`` (5.63), m.
        r_x,
        /// The reference DCM velocity ``rdot_X^ref`` (5.76), m/s.
        rdot_x_ref,
        /// The reference VRP ``r_vrp^ref`` (5.77), m.
        r_vrp_ref,
        /// The reference eCMP ``r_vrp^ref - z_vrp e_z`` (5.71), m.
        r_ecmp_ref,
        /// The reference GRF shifted to the CoM, ``f_C^ref`` (5.79), N.
        f_c_ref,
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
        methods {
            /// ``omega_X = sqrt(g/z_vrp)``, 1/s.
            #[getter]
            fn omega(&self) -> f64 {
                self.0.omega()
            }

            /// One step from the CoM state ``(r_c, rdot_c)`` and the desired
            /// DCM ``(r_x_des, rdot_x_des)``, each ``(3,)``: (5.63), (5.76),
            /// (5.77), (5.71), (5.79).
            fn step<'py>(
                &mut self,
                py: Python<'py>,
                r_c: &Bound<'py, PyAny>,
                rdot_c: &Bound<'py, PyAny>,
                r_x_des: &Bound<'py, PyAny>,
                rdot_x_des: &Bound<'py, PyAny>,
            ) -> PyResult<Bound<'py, PyAny>> {
                let args = [
                    bc::vector("r_c", r_c, 3)?,
                    bc::vector("rdot_c", rdot_c, 3)?,
                    bc::vector("r_x_des", r_x_des, 3)?,
                    bc::vector("rdot_x_des", rdot_x_des, 3)?,
                ];
                bc::map(py, args, |e| self.0.step(&e.v3(0), &e.v3(1), &e.v3(2), &e.v3(3)))
            }

            /// One step from the CoM position and the measured DCM ``r_x``
            /// (then ``rdot_C = -omega_X (r_C - r_X)``, (5.64)).
            fn step_from_dcm<'py>(
                &mut self,
                py: Python<'py>,
                r_c: &Bound<'py, PyAny>,
                r_x: &Bound<'py, PyAny>,
                r_x_des: &Bound<'py, PyAny>,
                rdot_x_des: &Bound<'py, PyAny>,
            ) -> PyResult<Bound<'py, PyAny>> {
                let args = [
                    bc::vector("r_c", r_c, 3)?,
                    bc::vector("r_x", r_x, 3)?,
                    bc::vector("r_x_des", r_x_des, 3)?,
                    bc::vector("rdot_x_des", rdot_x_des, 3)?,
                ];
                bc::map(py, args, |e| self.0.step_from_dcm(&e.v3(0), &e.v3(1), &e.v3(2), &e.v3(3)))
            }
        }
    }
}

/// The closed-loop matrices ``(A, B)`` of (5.78), 6x6 each, for the state
/// ``[r_C; r_X]`` and input ``[r_X^des; rdot_X^des]`` (lower-left block of
/// ``B`` is ``+k_x E``; the text prints ``-k_x E``).
#[pyfunction]
fn dcm_closed_loop_matrices<'py>(
    py: Python<'py>,
    omega_x: f64,
    k_x: f64,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let (a, b) = dcmmod::closed_loop_matrices(omega_x, k_x).py_err()?;
    Ok((a.to_py(py)?, b.to_py(py)?))
}

// --- CMP / LRWP (5.58)-(5.62), (5.101)-(5.102) -----------------------------------

/// The sagittal CMP (5.59)/(5.60), ``x_cmp = x_p + m_c/(M g)`` (m).
#[pyfunction]
#[pyo3(signature = (x_p, m_c, mass, *, g = GRAVITY))]
fn cmp_1d<'py>(
    py: Python<'py>,
    x_p: &Bound<'py, PyAny>,
    m_c: &Bound<'py, PyAny>,
    mass: &Bound<'py, PyAny>,
    g: f64,
) -> PyResult<Bound<'py, PyAny>> {
    bc::map(
        py,
        [
            bc::scalar("x_p", x_p)?,
            bc::scalar("m_c", m_c)?,
            bc::scalar("mass", mass)?,
        ],
        |e| cmpmod::cmp_1d(e.s(0), e.s(1), e.s(2), g),
    )
}

/// The ground-plane CMP (5.59), ``r_cmp = r_p + (m_y, -m_x)/(M g)`` (m),
/// for the tangential centroidal moment ``m_t`` (N m).
#[pyfunction]
#[pyo3(signature = (r_p, m_t, mass, *, g = GRAVITY))]
fn stabilizer_cmp_2d<'py>(
    py: Python<'py>,
    r_p: &Bound<'py, PyAny>,
    m_t: &Bound<'py, PyAny>,
    mass: &Bound<'py, PyAny>,
    g: f64,
) -> PyResult<Bound<'py, PyAny>> {
    bc::map(
        py,
        [
            bc::vector("r_p", r_p, 2)?,
            bc::vector("m_t", m_t, 2)?,
            bc::scalar("mass", mass)?,
        ],
        |e| cmpmod::cmp_2d(&e.v2(0), &e.v2(1), e.s(2), g),
    )
}

/// The tangential centroidal moment that moves the CMP by ``r_rw = r_cmp -
/// r_p``: ``m_t = M g (-r_rw.y, r_rw.x)`` (N m), inverse of ``cmp_2d``
/// (lower row of (5.83)).
#[pyfunction]
#[pyo3(signature = (r_rw, mass, *, g = GRAVITY))]
fn centroidal_moment_2d<'py>(
    py: Python<'py>,
    r_rw: &Bound<'py, PyAny>,
    mass: &Bound<'py, PyAny>,
    g: f64,
) -> PyResult<Bound<'py, PyAny>> {
    bc::map(
        py,
        [bc::vector("r_rw", r_rw, 2)?, bc::scalar("mass", mass)?],
        |e| cmpmod::centroidal_moment_2d(&e.v2(0), e.s(1), g),
    )
}

/// LRWP gCoM dynamics (5.58), ``xdd_g = omega^2 (x_g - x_cmp)`` (m/s^2);
/// pure arithmetic (NaN in, NaN out).
#[pyfunction]
fn lrwp_gcom_acceleration<'py>(
    py: Python<'py>,
    x_g: &Bound<'py, PyAny>,
    x_cmp: &Bound<'py, PyAny>,
    omega: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    bc::map(
        py,
        [
            bc::scalar("x_g", x_g)?,
            bc::scalar("x_cmp", x_cmp)?,
            bc::scalar("omega", omega)?,
        ],
        |e| Ok(cmpmod::lrwp_gcom_acceleration(e.s(0), e.s(1), e.s(2))),
    )
}

/// LRWP xCoM dynamics (5.61), ``xdot_ex = omega (x_ex - x_cmp)`` (m/s);
/// pure arithmetic (NaN in, NaN out).
#[pyfunction]
fn lrwp_xcom_rate<'py>(
    py: Python<'py>,
    x_ex: &Bound<'py, PyAny>,
    x_cmp: &Bound<'py, PyAny>,
    omega: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    bc::map(
        py,
        [
            bc::scalar("x_ex", x_ex)?,
            bc::scalar("x_cmp", x_cmp)?,
            bc::scalar("omega", omega)?,
        ],
        |e| Ok(cmpmod::lrwp_xcom_rate(e.s(0), e.s(1), e.s(2))),
    )
}

py_output! {
    /// Output of one ``Lrwp1d.step``.
    broadcast PyLrwp1dOutput(Lrwp1dOutput) as "Lrwp1dOutput" {
        /// The CMP demanded by (5.52) (with the CMP as input), m.
        x_cmp_des,
        /// CoP reference after the BoS limiter, m.
        x_p_ref,
        /// Centroidal moment (RW torque) reference ``m_c`` (5.60), N m.
        m_c_ref,
        /// The realized CMP ``x_p_ref + m_c_ref/(M g)``, m.
        x_cmp_ref,
        /// Whether the CoP alone saturated.
        cop_saturated,
        /// Whether the CMP demand could not be realized.
        saturated,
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
        methods {
            /// ``x_RW^max = m_c^max/(M g)`` (m), (5.62).
            #[getter]
            fn x_rw_max(&self) -> f64 {
                self.0.x_rw_max()
            }

            /// The enlarged stability region (5.62) for the xCoM,
            /// ``(x_min - x_RW^max, x_max + x_RW^max)`` (m).
            #[getter]
            fn stability_region(&self) -> (f64, f64) {
                self.0.stability_region()
            }

            /// One step from the xCoM ``x_ex`` and the desired CP
            /// ``x_ex_des`` (m).
            fn step<'py>(&mut self, py: Python<'py>, x_ex: &Bound<'py, PyAny>, x_ex_des: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
                bc::map(py, [bc::scalar("x_ex", x_ex)?, bc::scalar("x_ex_des", x_ex_des)?], |e| self.0.step(e.s(0), e.s(1)))
            }
        }
    }
}

py_output! {
    /// Output of one ``Lrwp2d.step`` (vectors ``(2,)``, ground frame).
    broadcast PyLrwp2dOutput(Lrwp2dOutput) as "Lrwp2dOutput" {
        /// The CMP demanded by (5.57), m.
        r_cmp_des,
        /// CoP reference projected onto the BoS, m.
        r_p_ref,
        /// Tangential centroidal moment reference ``m_t`` (N m).
        m_t_ref,
        /// The realized CMP, m.
        r_cmp_ref,
        /// Whether the CoP alone saturated.
        cop_saturated,
        /// Whether the CMP demand could not be realized.
        saturated,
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
        methods {
            /// ``x_RW^max = m_c^max/(M g)`` (m), (5.62).
            #[getter]
            fn x_rw_max(&self) -> f64 {
                self.0.x_rw_max()
            }

            /// One step from the ICP ``r_ex`` and the desired CP ``r_ex_des``
            /// (m), each ``(2,)``.
            fn step<'py>(&mut self, py: Python<'py>, r_ex: &Bound<'py, PyAny>, r_ex_des: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
                let args = [bc::vector("r_ex", r_ex, 2)?, bc::vector("r_ex_des", r_ex_des, 2)?];
                bc::map(py, args, |e| self.0.step(&e.v2(0), &e.v2(1)))
            }
        }
    }
}

py_output! {
    /// Output of one ``CmpMomentum.step`` (ground frame).
    broadcast PyCmpMomentumOutput(CmpMomentumOutput) as "CmpMomentumOutput" {
        /// The xCoM/ICP ``r_ex`` (5.55), m, ``(2,)``.
        r_ex,
        /// The reference CMP (5.102), m, ``(2,)``.
        r_cmp_ref,
        /// The reference VRP ``[r_cmp^ref; z_g]`` (5.71), m, ``(3,)``.
        r_vrp_ref,
        /// Reference rate of the tangential linear momentum
        /// ``M omega^2 (r_g - r_cmp^ref)`` (5.101), N, ``(2,)``.
        pdot_t_ref,
        /// Implied rate of the tangential centroidal angular momentum
        /// ``-M g S (r_p - r_cmp^ref)`` (5.83), N m, ``(2,)``.
        ldot_t_ref,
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
        methods {
            /// ``omega = sqrt(g/z_g)``, 1/s.
            #[getter]
            fn omega(&self) -> f64 {
                self.0.omega()
            }

            /// One step from the gCoM state ``(r_g, rdot_g)``, the desired ICP
            /// and its velocity ``(r_ex_des, rdot_ex_des)`` and the CoP ``r_p``
            /// (all ``(2,)``, m and m/s).
            fn step<'py>(
                &mut self,
                py: Python<'py>,
                r_g: &Bound<'py, PyAny>,
                rdot_g: &Bound<'py, PyAny>,
                r_ex_des: &Bound<'py, PyAny>,
                rdot_ex_des: &Bound<'py, PyAny>,
                r_p: &Bound<'py, PyAny>,
            ) -> PyResult<Bound<'py, PyAny>> {
                let args = [
                    bc::vector("r_g", r_g, 2)?,
                    bc::vector("rdot_g", rdot_g, 2)?,
                    bc::vector("r_ex_des", r_ex_des, 2)?,
                    bc::vector("rdot_ex_des", rdot_ex_des, 2)?,
                    bc::vector("r_p", r_p, 2)?,
                ];
                bc::map(py, args, |e| self.0.step(&e.v2(0), &e.v2(1), &e.v2(2), &e.v2(3), &e.v2(4)))
            }
        }
    }
}

/// Registers the classes and functions.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyIcp1d>()?;
    m.add_class::<PyIcp1dOutput>()?;
    m.add_class::<PyIcp2d>()?;
    m.add_class::<PyIcp2dOutput>()?;
    m.add_class::<PyLagEigenvalues>()?;
    m.add_class::<PyDcm>()?;
    m.add_class::<PyDcmOutput>()?;
    m.add_class::<PyLrwp1d>()?;
    m.add_class::<PyLrwp1dOutput>()?;
    m.add_class::<PyLrwp2d>()?;
    m.add_class::<PyLrwp2dOutput>()?;
    m.add_class::<PyCmpMomentum>()?;
    m.add_class::<PyCmpMomentumOutput>()?;
    m.add_function(wrap_pyfunction!(icp_closed_loop_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(icp_closed_loop_input, m)?)?;
    m.add_function(wrap_pyfunction!(icp_closed_loop_eigenvalues, m)?)?;
    m.add_function(wrap_pyfunction!(icp_lag_closed_loop_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(icp_lag_discriminant, m)?)?;
    m.add_function(wrap_pyfunction!(icp_lag_eigenvalues, m)?)?;
    m.add_function(wrap_pyfunction!(icp_critical_step_time, m)?)?;
    m.add_function(wrap_pyfunction!(dcm_closed_loop_matrices, m)?)?;
    m.add_function(wrap_pyfunction!(cmp_1d, m)?)?;
    m.add_function(wrap_pyfunction!(stabilizer_cmp_2d, m)?)?;
    m.add_function(wrap_pyfunction!(centroidal_moment_2d, m)?)?;
    m.add_function(wrap_pyfunction!(lrwp_gcom_acceleration, m)?)?;
    m.add_function(wrap_pyfunction!(lrwp_xcom_rate, m)?)?;
    Ok(())
}
