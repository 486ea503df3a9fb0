//! Bindings of `balance_core::stabilizer::crb`: CRB motion trajectory
//! tracking (section 5.8.7, (5.103)-(5.108)), the reference body wrench
//! `F_C^ref` that a body-wrench distribution (5.10) takes as input.
//! Re-exported by `humanoid_balance.stabilizers`.

use balance_core::stabilizer::crb::{
    self as crbmod, AngularLaw, CrbInput, CrbOutput, CrbSettings, CrbTracking,
};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use balance_core::{Vec3, Wrench};

use crate::conv::{
    self, ArrayLike, CoreResult, F64Array, Field, ToArray, ToPy, py_output, py_stabilizer,
};

/// The angular-momentum rate law of ``CrbTracking``: the virtual viscous
/// damper of the example of 5.10.4, ``ldot^ref = -D_omega omega_B``
/// (``AngularLaw.damping(d_omega)``, N m s), or the PD base-orientation law
/// (5.106), ``omegadot_B^ref = omegadot_B^des + K_omega e_omega + K_o
/// e_o``, ``ldot^ref = I_C omegadot_B^ref + b`` (``AngularLaw.pd(k_omega,
/// k_o)``, 1/s and 1/s^2). Gains must be finite and >= 0 (checked by
/// ``CrbTracking``).
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyclass(module = "humanoid_balance._native"))]
#[pyclass(name = "AngularLaw", module = "humanoid_balance", frozen, eq)]
#[derive(Clone, Copy, PartialEq)]
pub struct PyAngularLaw(pub AngularLaw);

crate::broadcast::py_methods! {
    impl PyAngularLaw {
        getters {
            /// ``"damping"`` or ``"pd"``.
            kind: &'static str = |s| match s.0 {
                AngularLaw::Damping { .. } => "damping",
                AngularLaw::Pd { .. } => "pd",
            };
            /// The gains as a dict (``d_omega``, or ``k_omega`` and ``k_o``).
            gains: std::collections::BTreeMap<&'static str, f64> = |s| match s.0 {
                AngularLaw::Damping { d_omega } => [("d_omega", d_omega)].into_iter().collect(),
                AngularLaw::Pd { k_omega, k_o } => {
                [("k_omega", k_omega), ("k_o", k_o)].into_iter().collect()
                }
            };
        }

        /// The damper ``ldot^ref = -D_omega omega_B`` (5.10.4), ``d_omega`` in
        /// N m s.
        #[staticmethod]
        fn damping(d_omega: f64) -> Self {
            Self(AngularLaw::Damping { d_omega })
        }

        /// The PD law (5.106) with gains ``k_omega`` (1/s) and ``k_o`` (1/s^2).
        #[staticmethod]
        fn pd(k_omega: f64, k_o: f64) -> Self {
            Self(AngularLaw::Pd { k_omega, k_o })
        }

        fn __hash__(&self) -> u64 {
            let (k, a, b) = match self.0 {
                AngularLaw::Damping { d_omega } => (0u64, d_omega, 0.0),
                AngularLaw::Pd { k_omega, k_o } => (1u64, k_omega, k_o),
            };
            k ^ a.to_bits().rotate_left(7) ^ b.to_bits().rotate_left(23)
        }

        fn __repr__(&self) -> String {
            match self.0 {
                AngularLaw::Damping { d_omega } => format!("AngularLaw.damping({d_omega:?})"),
                AngularLaw::Pd { k_omega, k_o } => format!("AngularLaw.pd({k_omega:?}, {k_o:?})"),
            }
        }
    }
}

impl ToPy for AngularLaw {
    type Stub = PyAngularLaw;
    fn to_py<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        Ok(Bound::new(py, PyAngularLaw(*self))?.into_any())
    }
}

impl Field<AngularLaw> for PyRef<'_, PyAngularLaw> {
    fn core(self) -> PyResult<AngularLaw> {
        Ok(self.0)
    }
}

py_output! {
    /// Output of one ``CrbTracking.step`` (world axes; wrenches ``(6,)``
    /// ``[force (N); moment about the CoM (N m)]``).
    PyCrbOutput(CrbOutput) as "CrbOutput" {
        /// The measured DCM ``r_X = r_C + rdot_C/omega_X`` (5.63), m, ``(3,)``.
        r_x: Vec3,
        /// ``vdot_C^ref = omega_X (rdot_X^des + k_X (r_X^des - r_X) -
        /// rdot_C)`` (5.107), m/s^2, ``(3,)``.
        vdot_c_ref: Vec3,
        /// ``omegadot_B^ref`` of (5.106) (zero under the damping law),
        /// rad/s^2, ``(3,)``.
        omegadot_b_ref: Vec3,
        /// ``[pdot^ref; ldot^ref]`` (5.104), ``(6,)``.
        momentum_rate_ref: Wrench,
        /// ``F_C^ref = Ldot_C^ref + G_C`` (5.108), ``(6,)``.
        body_wrench_ref: Wrench,
    }
}

py_stabilizer! {
    /// CRB motion trajectory tracking (section 5.8.7): the DCM law (5.107)
    /// ``vdot_C^ref = omega_X (rdot_X^des + k_X (r_X^des - r_X) -
    /// rdot_C)`` with ``r_X`` (5.63), ``pdot^ref = M vdot_C^ref``, an
    /// ``AngularLaw`` for ``ldot^ref``, and the reference body wrench
    /// ``F_C^ref = Ldot_C^ref + G_C`` (5.108), ``G_C = [M g e_z; 0]``
    /// (5.103). Stateless.
    ///
    /// Keyword arguments (defaults: the example of 5.10.4 and data set
    /// (5.17)): ``k_x`` (1/s, 300), ``z_vrp`` (m, 0.279), ``mass`` (kg, 7.0),
    /// ``g`` (9.81), ``angular`` (``AngularLaw.damping(50.0)``).
    PyCrbTracking(CrbTracking, CrbSettings) as "CrbTracking" {
        new(s) => CrbTracking::new(s),
        settings { k_x: f64, z_vrp: f64, mass: f64, g: f64, angular: PyRef<'_, PyAngularLaw> }
        getters {
            /// ``omega_X = sqrt(g/z_vrp)`` (1/s) of the DCM law (5.107).
            omega: f64 = |s| s.0.omega();
        }
        methods {

            /// ``G_C = [0, 0, M g, 0, 0, 0]`` (5.103), ``(6,)``.
            #[getter]
            fn gravity_wrench<'py>(&self, py: Python<'py>) -> F64Array<'py> {
                self.0.gravity_wrench().array(py)
            }

            /// One step from the CoM state ``(r_c, rdot_c)``, the desired
            /// DCM ``(r_x_des, rdot_x_des)`` and the base angular velocity
            /// ``omega_b`` (world axes), each ``(3,)``: (5.63), (5.107),
            /// (5.104), (5.108). The keyword inputs are used by the PD law
            /// (5.106) only: ``omega_b_des``, ``omegadot_b_des``, the
            /// orientation error ``e_o`` (see ``orientation_error``), the
            /// locked inertia ``I_C`` ``(3, 3)`` (default identity) and the
            /// bias ``b = Mdot_C V_M`` (default zero).
            #[pyo3(signature = (r_c, rdot_c, r_x_des, rdot_x_des, omega_b, *, omega_b_des = None, omegadot_b_des = None, e_o = None, locked_inertia = None, angular_bias = None))]
            #[allow(clippy::too_many_arguments)]
            fn step(
                &self,
                r_c: ArrayLike<'_>,
                rdot_c: ArrayLike<'_>,
                r_x_des: ArrayLike<'_>,
                rdot_x_des: ArrayLike<'_>,
                omega_b: ArrayLike<'_>,
                omega_b_des: Option<ArrayLike<'_>>,
                omegadot_b_des: Option<ArrayLike<'_>>,
                e_o: Option<ArrayLike<'_>>,
                locked_inertia: Option<ArrayLike<'_>>,
                angular_bias: Option<ArrayLike<'_>>,
            ) -> PyResult<PyCrbOutput> {
                let mut input = CrbInput::new(
                    conv::vec3("r_c", &r_c)?,
                    conv::vec3("rdot_c", &rdot_c)?,
                    conv::vec3("r_x_des", &r_x_des)?,
                    conv::vec3("rdot_x_des", &rdot_x_des)?,
                    conv::vec3("omega_b", &omega_b)?,
                );
                if let Some(x) = conv::opt_vec3("omega_b_des", omega_b_des)? {
                    input.omega_b_des = x;
                }
                if let Some(x) = conv::opt_vec3("omegadot_b_des", omegadot_b_des)? {
                    input.omegadot_b_des = x;
                }
                if let Some(x) = conv::opt_vec3("e_o", e_o)? {
                    input.e_o = x;
                }
                if let Some(x) = conv::opt_vec3("angular_bias", angular_bias)? {
                    input.angular_bias = x;
                }
                if let Some(m) = locked_inertia {
                    input.locked_inertia = conv::matrix::<3, 3>("locked_inertia", &m)?;
                }
                self.0.step(&input).py_err().map(PyCrbOutput)
            }
        }
    }
}

/// The orientation error ``e_o = 1/2 sum_i r_i x r_i^des`` (``r_i`` the
/// columns of the rotation matrices, world from base), ``(3,)`` rad: for a
/// small rotation ``R_des = exp([phi]x) R`` it is ``phi``; the ``e_o`` of the
/// PD law (5.106). ``ValueError`` for non-finite or non-``(3, 3)`` input.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
fn orientation_error<'py>(
    py: Python<'py>,
    r_des: ArrayLike<'py>,
    r: ArrayLike<'py>,
) -> PyResult<F64Array<'py>> {
    let a = conv::matrix::<3, 3>("r_des", &r_des)?;
    let b = conv::matrix::<3, 3>("r", &r)?;
    let e = crbmod::orientation_error(&a, &b);
    if !e.iter().all(|x| x.is_finite()) {
        return Err(PyValueError::new_err(
            "orientation_error: value is not finite",
        ));
    }
    Ok(e.array(py))
}

/// Registers the classes and functions.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    crate::add!(m; classes: PyAngularLaw, PyCrbTracking, PyCrbOutput; functions: orientation_error;);
    Ok(())
}
