//! Bindings of `balance_core::stability` (sections 5.3, 5.5, 5.6): points,
//! margins, critical times, discrete states, regions. Re-exported in Python
//! by `humanoid_balance.stability`.
//!
//! The closed forms broadcast over their numeric arguments
//! ([`crate::broadcast`]); the BoS (`bos`) and `g` are one value per call.
//! With arrays, a critical time is returned as the array of its `time`
//! (`inf` for "never", `0` for "already outside") and a classification as
//! the integer array of its `DiscreteState` (after mirroring to positive
//! motion).

use balance_core::stability::{
    self as st, Bound as CoreBound, Classification, CriticalTime, DiscreteState, Interval,
    MotionDirection,
};
use balance_core::{GRAVITY, Vec2};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;

use crate::broadcast::{self as bc, Out};
use crate::conv::{self, CoreResult};
use crate::polygon::PyConvexPolygon;

// --- Interval ----------------------------------------------------------------

/// A 1D base of support ``[min, max]`` (m) in the sagittal (or frontal)
/// plane: the BoS of (5.2), ``[-l_f, l_f]`` for ``Interval.symmetric(l_f)``
/// (data set (5.17): ``l_f = 0.096`` m). Functions taking ``bos`` also accept
/// a pair ``(min, max)``. Raises ``ValueError`` unless ``min < max``, both
/// finite.
#[pyclass(name = "Interval", module = "humanoid_balance", frozen, eq)]
#[derive(Clone, Copy, PartialEq)]
pub struct PyInterval(pub Interval);

#[pymethods]
impl PyInterval {
    #[new]
    fn new(min: f64, max: f64) -> PyResult<Self> {
        Interval::new(min, max).py_err().map(Self)
    }

    /// The symmetric BoS ``[-l_f, l_f]`` of (5.2), ``l_f > 0`` (m).
    #[staticmethod]
    fn symmetric(l_f: f64) -> PyResult<Self> {
        Interval::symmetric(l_f).py_err().map(Self)
    }

    /// Rear (lower) end, m.
    #[getter]
    fn min(&self) -> f64 {
        self.0.min()
    }

    /// Front (upper) end, m.
    #[getter]
    fn max(&self) -> f64 {
        self.0.max()
    }

    /// ``max - min``, m.
    #[getter]
    fn length(&self) -> f64 {
        self.0.length()
    }

    /// Midpoint, m.
    #[getter]
    fn center(&self) -> f64 {
        self.0.center()
    }

    /// Whether ``min <= x <= max`` (the closed region (5.2)); broadcasts
    /// over ``x``.
    fn contains<'py>(&self, py: Python<'py>, x: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        bc::map(py, [bc::scalar("x", x)?], |e| Ok(self.0.contains(e.s(0))))
    }

    /// Whether ``min < x < max`` (the open region (5.30)); broadcasts over
    /// ``x``.
    fn contains_strict<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        bc::map(py, [bc::scalar("x", x)?], |e| {
            Ok(self.0.contains_strict(e.s(0)))
        })
    }

    /// Signed distance (m) to the nearer end: the 1D margin (5.4), positive
    /// inside; broadcasts over ``x``.
    fn signed_distance<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        bc::map(py, [bc::scalar("x", x)?], |e| {
            Ok(self.0.signed_distance(e.s(0)))
        })
    }

    /// Both ends moved outward by ``margin`` (m), e.g. the LRWP enlargement
    /// (5.62) by ``x_RW^max``.
    fn enlarged(&self, margin: f64) -> PyResult<Self> {
        self.0.enlarged(margin).py_err().map(Self)
    }

    /// The interval moved by ``d`` (m).
    fn shifted(&self, d: f64) -> PyResult<Self> {
        self.0.shifted(d).py_err().map(Self)
    }

    fn __repr__(&self) -> String {
        format!("Interval({:?}, {:?})", self.0.min(), self.0.max())
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> (Bound<'py, PyAny>, (f64, f64)) {
        let i = slf.get().0;
        (slf.get_type().into_any(), (i.min(), i.max()))
    }
}

/// `bos` as an [`Interval`]: an `Interval` or a pair `(min, max)`.
pub(crate) fn interval(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Interval> {
    if let Ok(i) = obj.cast::<PyInterval>() {
        return Ok(i.get().0);
    }
    let (a, b): (f64, f64) = obj.extract().map_err(|_| {
        PyTypeError::new_err(format!(
            "{name}: expected an Interval or a pair (min, max) of floats"
        ))
    })?;
    conv::finite(name, a)?;
    conv::finite(name, b)?;
    Interval::new(a, b).map_err(|e| {
        conv::polygon_err(
            name,
            format_args!("invalid interval ({e}): min must be < max"),
        )
    })
}

// --- enums and results ---------------------------------------------------------

/// Which end of a BoS interval is reached (critical time (5.10)).
#[pyclass(name = "Bound", module = "humanoid_balance", frozen, eq, eq_int)]
#[derive(Clone, Copy, PartialEq)]
#[allow(clippy::upper_case_acronyms)] // Python enum members are upper case
pub enum PyBound {
    /// The rear end ``min`` (``-l_f``).
    MIN,
    /// The front end ``max`` (``l_f``).
    MAX,
}

impl From<CoreBound> for PyBound {
    fn from(b: CoreBound) -> Self {
        match b {
            CoreBound::Min => PyBound::MIN,
            CoreBound::Max => PyBound::MAX,
        }
    }
}

/// The discrete states of Fig. 5.3 (section 5.3.3), in the direction of
/// motion: ``A`` ``x_g < x_ex <= x_p``; ``B`` ``x_g < x_p < x_ex``; ``C``
/// ``x_p <= x_g < x_ex`` (time-critical); ``D`` CoP on the front boundary,
/// xCoM beyond it; ``BEYOND`` xCoM beyond the boundary while the CoP is still
/// inside (transition C -> D, not named in the chapter); ``EQUILIBRIUM`` at
/// rest at the CoP.
#[pyclass(
    name = "DiscreteState",
    module = "humanoid_balance",
    frozen,
    eq,
    eq_int
)]
#[derive(Clone, Copy, PartialEq)]
#[allow(clippy::upper_case_acronyms)] // Python enum members are upper case
pub enum PyDiscreteState {
    /// (A): the gCoM stops before the CoP and reverses.
    A,
    /// (B): the gCoM will pass the CoP; not time-critical.
    B,
    /// (C): accelerating toward the boundary; time-critical.
    C,
    /// (D): CoP on the front boundary, xCoM beyond it (the foot rolls).
    D,
    /// xCoM beyond the front boundary, CoP still inside.
    BEYOND,
    /// At rest at the CoP.
    EQUILIBRIUM,
}

/// Direction of the gCoM motion along the analysed axis.
#[pyclass(
    name = "MotionDirection",
    module = "humanoid_balance",
    frozen,
    eq,
    eq_int
)]
#[derive(Clone, Copy, PartialEq)]
#[allow(clippy::upper_case_acronyms)] // Python enum members are upper case
pub enum PyMotionDirection {
    /// Toward the front end (``max``, ``+l_f``): ``xdot_g > 0``.
    POSITIVE,
    /// Toward the rear end (the mirror image of the chapter's states).
    NEGATIVE,
    /// At rest at the CoP (only with ``DiscreteState.EQUILIBRIUM``).
    NONE,
}

/// The state and direction of a classification (section 5.3.3).
#[pyclass(name = "Classification", module = "humanoid_balance", frozen, eq)]
#[derive(Clone, Copy, PartialEq)]
pub struct PyClassification {
    /// The discrete state (Fig. 5.3), after mirroring to positive motion.
    #[pyo3(get)]
    state: PyDiscreteState,
    /// The direction of motion the state refers to.
    #[pyo3(get)]
    direction: PyMotionDirection,
}

#[pymethods]
impl PyClassification {
    fn __repr__(&self) -> String {
        let s = match self.state {
            PyDiscreteState::A => "A",
            PyDiscreteState::B => "B",
            PyDiscreteState::C => "C",
            PyDiscreteState::D => "D",
            PyDiscreteState::BEYOND => "BEYOND",
            PyDiscreteState::EQUILIBRIUM => "EQUILIBRIUM",
        };
        let d = match self.direction {
            PyMotionDirection::POSITIVE => "POSITIVE",
            PyMotionDirection::NEGATIVE => "NEGATIVE",
            PyMotionDirection::NONE => "NONE",
        };
        format!("Classification(state=DiscreteState.{s}, direction=MotionDirection.{d})")
    }
}

fn classification(c: Classification) -> PyResult<PyClassification> {
    let state = match c.state {
        DiscreteState::A => PyDiscreteState::A,
        DiscreteState::B => PyDiscreteState::B,
        DiscreteState::C => PyDiscreteState::C,
        DiscreteState::D => PyDiscreteState::D,
        DiscreteState::Beyond => PyDiscreteState::BEYOND,
        DiscreteState::Equilibrium => PyDiscreteState::EQUILIBRIUM,
    };
    let direction = match c.direction {
        MotionDirection::Positive => PyMotionDirection::POSITIVE,
        MotionDirection::Negative => PyMotionDirection::NEGATIVE,
        MotionDirection::None => PyMotionDirection::NONE,
    };
    Ok(PyClassification { state, direction })
}

impl Out for Classification {
    type Acc = Vec<u8>;
    fn acc(n: usize) -> Vec<u8> {
        Vec::with_capacity(n)
    }
    fn push(&self, acc: &mut Vec<u8>) {
        let state = classification(*self).map_or(PyDiscreteState::EQUILIBRIUM, |c| c.state);
        acc.push(state as u8);
    }
    fn one<'py>(self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        Ok(Bound::new(py, classification(self)?)?.into_any())
    }
    fn many<'py>(acc: Vec<u8>, py: Python<'py>, shape: &[usize]) -> PyResult<Bound<'py, PyAny>> {
        bc::array_of(py, acc, shape, 0)
    }
}

/// Outcome of a critical-time computation (section 5.3.3): ``kind`` is
/// ``"reaches"`` (the xCoM reaches ``bound`` after ``time`` s),
/// ``"never"`` (at rest; ``time`` is ``inf``) or ``"already_outside"``
/// (``time == 0.0``, State (D) or the transition to it).
#[pyclass(name = "CriticalTime", module = "humanoid_balance", frozen, eq)]
#[derive(Clone, Copy, PartialEq)]
pub struct PyCriticalTime(pub CriticalTime);

#[pymethods]
impl PyCriticalTime {
    /// ``"reaches"``, ``"never"`` or ``"already_outside"``.
    #[getter]
    fn kind(&self) -> &'static str {
        match self.0 {
            CriticalTime::Reaches { .. } => "reaches",
            CriticalTime::Never => "never",
            CriticalTime::AlreadyOutside => "already_outside",
        }
    }

    /// The time in s: ``t_cr`` for ``"reaches"``, ``0.0`` for
    /// ``"already_outside"``, ``inf`` for ``"never"`` (the boundary is
    /// never reached), so that times compare and plot without a special
    /// case.
    #[getter]
    fn time(&self) -> f64 {
        self.0.time().unwrap_or(f64::INFINITY)
    }

    /// The end of the BoS that is reached (``"reaches"`` only), else None.
    #[getter]
    fn bound(&self) -> Option<PyBound> {
        match self.0 {
            CriticalTime::Reaches { bound, .. } => Some(bound.into()),
            _ => None,
        }
    }

    fn __repr__(&self) -> String {
        match self.0 {
            CriticalTime::Reaches { t, bound } => format!(
                "CriticalTime(kind='reaches', time={t:?}, bound=Bound.{})",
                if bound == CoreBound::Max {
                    "MAX"
                } else {
                    "MIN"
                }
            ),
            _ => format!("CriticalTime(kind='{}')", self.kind()),
        }
    }
}

impl Out for CriticalTime {
    type Acc = Vec<f64>;
    fn acc(n: usize) -> Vec<f64> {
        Vec::with_capacity(n)
    }
    fn push(&self, acc: &mut Vec<f64>) {
        acc.push(self.time().unwrap_or(f64::INFINITY));
    }
    fn one<'py>(self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        Ok(Bound::new(py, PyCriticalTime(self))?.into_any())
    }
    fn many<'py>(acc: Vec<f64>, py: Python<'py>, shape: &[usize]) -> PyResult<Bound<'py, PyAny>> {
        bc::array_of(py, acc, shape, 0)
    }
}

// --- points (5.3, 5.12, 5.48, 5.55, 5.59-5.72) ---------------------------------

/// ``omega_IP = sqrt(g/l)`` (1/s) of the linearized IP-on-foot model of
/// length ``l > 0`` (m), used in (5.1)-(5.10).
#[pyfunction]
#[pyo3(signature = (l, *, g = GRAVITY))]
fn omega_ip<'py>(py: Python<'py>, l: &Bound<'py, PyAny>, g: f64) -> PyResult<Bound<'py, PyAny>> {
    bc::map(py, [bc::scalar("l", l)?], |e| {
        st::points::omega_ip(e.s(0), g)
    })
}

/// ``omega = sqrt(g/z_g)`` (1/s) of the LIP with CoM height ``z_g > 0``
/// (m), (5.15). Data set (5.17), ``z_g = 0.279`` m: 5.9297 1/s (the text
/// prints 5.94).
#[pyfunction]
#[pyo3(signature = (z_g, *, g = GRAVITY))]
fn omega_lip<'py>(py: Python<'py>, z_g: &Bound<'py, PyAny>, g: f64) -> PyResult<Bound<'py, PyAny>> {
    bc::map(py, [bc::scalar("z_g", z_g)?], |e| {
        st::points::omega_lip(e.s(0), g)
    })
}

/// The time-varying frequency of section 5.7 (cf. (4.14)),
/// ``omega(t) = sqrt((zdd_g + g)/z_g)`` (1/s), with vertical CoM
/// acceleration ``zdd_g`` (m/s^2); ``ValueError`` unless ``zdd_g + g > 0``.
#[pyfunction]
#[pyo3(signature = (z_g, zdd_g, *, g = GRAVITY))]
fn omega_time_varying<'py>(
    py: Python<'py>,
    z_g: &Bound<'py, PyAny>,
    zdd_g: &Bound<'py, PyAny>,
    g: f64,
) -> PyResult<Bound<'py, PyAny>> {
    bc::map(
        py,
        [bc::scalar("z_g", z_g)?, bc::scalar("zdd_g", zdd_g)?],
        |e| st::points::omega_time_varying(e.s(0), e.s(1), g),
    )
}

/// The xCoM (5.3) ``x_ex = x_g + xdot_g/omega`` (m), also the ICP (5.55).
#[pyfunction]
fn xcom<'py>(
    py: Python<'py>,
    x_g: &Bound<'py, PyAny>,
    xdot_g: &Bound<'py, PyAny>,
    omega: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    bc::map(
        py,
        [
            bc::scalar("x_g", x_g)?,
            bc::scalar("xdot_g", xdot_g)?,
            bc::scalar("omega", omega)?,
        ],
        |e| st::points::xcom(e.s(0), e.s(1), e.s(2)),
    )
}

/// The 2D xCoM (5.12) ``r_ex = r_g + rdot_g/omega`` (m), ``(2,)``.
#[pyfunction]
fn xcom_2d<'py>(
    py: Python<'py>,
    r_g: &Bound<'py, PyAny>,
    rdot_g: &Bound<'py, PyAny>,
    omega: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    bc::map(
        py,
        [
            bc::vector("r_g", r_g, 2)?,
            bc::vector("rdot_g", rdot_g, 2)?,
            bc::scalar("omega", omega)?,
        ],
        |e| st::points::xcom_2d(&e.v2(0), &e.v2(1), e.s(2)),
    )
}

/// The capture point (5.48) ``x_g0 + v_g0/omega`` (m): the CoP at which
/// the LIP comes to rest (the xCoM with ``omega`` of the LIP).
#[pyfunction]
fn capture_point<'py>(
    py: Python<'py>,
    x_g0: &Bound<'py, PyAny>,
    v_g0: &Bound<'py, PyAny>,
    omega: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    bc::map(
        py,
        [
            bc::scalar("x_g0", x_g0)?,
            bc::scalar("v_g0", v_g0)?,
            bc::scalar("omega", omega)?,
        ],
        |e| st::points::capture_point(e.s(0), e.s(1), e.s(2)),
    )
}

/// The xCoM rate (5.8) ``xdot_ex = omega (x_ex - x_p)`` (m/s).
#[pyfunction]
fn xcom_rate<'py>(
    py: Python<'py>,
    x_ex: &Bound<'py, PyAny>,
    x_p: &Bound<'py, PyAny>,
    omega: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    bc::map(
        py,
        [
            bc::scalar("x_ex", x_ex)?,
            bc::scalar("x_p", x_p)?,
            bc::scalar("omega", omega)?,
        ],
        |e| st::points::xcom_rate(e.s(0), e.s(1), e.s(2)),
    )
}

/// The DCM (5.63) ``r_x = r_c + rdot_c/omega_x`` (m), ``(3,)``.
#[pyfunction]
fn dcm<'py>(
    py: Python<'py>,
    r_c: &Bound<'py, PyAny>,
    rdot_c: &Bound<'py, PyAny>,
    omega_x: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    bc::map(
        py,
        [
            bc::vector("r_c", r_c, 3)?,
            bc::vector("rdot_c", rdot_c, 3)?,
            bc::scalar("omega_x", omega_x)?,
        ],
        |e| st::points::dcm(&e.v3(0), &e.v3(1), e.s(2)),
    )
}

/// The VRP height above the eCMP, ``z_vrp = g/omega_x^2`` (m), (5.71).
#[pyfunction]
#[pyo3(signature = (omega_x, *, g = GRAVITY))]
fn z_vrp<'py>(py: Python<'py>, omega_x: &Bound<'py, PyAny>, g: f64) -> PyResult<Bound<'py, PyAny>> {
    bc::map(py, [bc::scalar("omega_x", omega_x)?], |e| {
        st::points::z_vrp(e.s(0), g)
    })
}

/// The VRP from the DCM and its rate, solving (5.72) ``rdot_x = omega_x
/// (r_x - r_vrp)``: ``r_vrp = r_x - rdot_x/omega_x`` (m), ``(3,)``.
#[pyfunction]
fn vrp_from_dcm<'py>(
    py: Python<'py>,
    r_x: &Bound<'py, PyAny>,
    rdot_x: &Bound<'py, PyAny>,
    omega_x: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    bc::map(
        py,
        [
            bc::vector("r_x", r_x, 3)?,
            bc::vector("rdot_x", rdot_x, 3)?,
            bc::scalar("omega_x", omega_x)?,
        ],
        |e| st::points::vrp_from_dcm(&e.v3(0), &e.v3(1), e.s(2)),
    )
}

/// The eCMP (5.71): the VRP lowered by ``z_vrp = g/omega_x^2`` (m),
/// ``(3,)``.
#[pyfunction]
#[pyo3(signature = (r_vrp, omega_x, *, g = GRAVITY))]
fn ecmp_from_vrp<'py>(
    py: Python<'py>,
    r_vrp: &Bound<'py, PyAny>,
    omega_x: &Bound<'py, PyAny>,
    g: f64,
) -> PyResult<Bound<'py, PyAny>> {
    bc::map(
        py,
        [
            bc::vector("r_vrp", r_vrp, 3)?,
            bc::scalar("omega_x", omega_x)?,
        ],
        |e| st::points::ecmp_from_vrp(&e.v3(0), e.s(1), g),
    )
}

/// The 1D CMP (5.59), (5.60) ``x_cmp = x_p + m_c/(M g)`` (m) for a
/// centroidal moment ``m_c`` (N m) and mass ``mass`` (kg).
#[pyfunction]
#[pyo3(signature = (x_p, m_c, mass, *, g = GRAVITY))]
fn cmp<'py>(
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
        |e| st::points::cmp(e.s(0), e.s(1), e.s(2), g),
    )
}

/// The 2D CMP (5.59): ``r_cmp = r_p + (m_y, -m_x)/(M g)`` (m), ``(2,)``,
/// for the horizontal centroidal moment ``m_c = (m_x, m_y)`` (N m).
#[pyfunction]
#[pyo3(signature = (r_p, m_c, mass, *, g = GRAVITY))]
fn cmp_2d<'py>(
    py: Python<'py>,
    r_p: &Bound<'py, PyAny>,
    m_c: &Bound<'py, PyAny>,
    mass: &Bound<'py, PyAny>,
    g: f64,
) -> PyResult<Bound<'py, PyAny>> {
    bc::map(
        py,
        [
            bc::vector("r_p", r_p, 2)?,
            bc::vector("m_c", m_c, 2)?,
            bc::scalar("mass", mass)?,
        ],
        |e| st::points::cmp_2d(&e.v2(0), &e.v2(1), e.s(2), g),
    )
}

/// The closed-form LIP solution (5.16) under a constant CoP ``x_p``:
/// ``(x_g(t), xdot_g(t))`` (m, m/s) from ``(x_g0, v_g0)`` after ``t`` s.
#[pyfunction]
fn lip_closed_form<'py>(
    py: Python<'py>,
    x_g0: &Bound<'py, PyAny>,
    v_g0: &Bound<'py, PyAny>,
    x_p: &Bound<'py, PyAny>,
    omega: &Bound<'py, PyAny>,
    t: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    bc::map(
        py,
        [
            bc::scalar("x_g0", x_g0)?,
            bc::scalar("v_g0", v_g0)?,
            bc::scalar("x_p", x_p)?,
            bc::scalar("omega", omega)?,
            bc::scalar("t", t)?,
        ],
        |e| st::points::lip_closed_form(e.s(0), e.s(1), e.s(2), e.s(3), e.s(4)),
    )
}

/// The closed-form xCoM (5.50) ``x_ex(t) = (x_ex0 - x_p) e^{omega t} +
/// x_p`` (m).
#[pyfunction]
fn xcom_closed_form<'py>(
    py: Python<'py>,
    x_ex0: &Bound<'py, PyAny>,
    x_p: &Bound<'py, PyAny>,
    omega: &Bound<'py, PyAny>,
    t: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    bc::map(
        py,
        [
            bc::scalar("x_ex0", x_ex0)?,
            bc::scalar("x_p", x_p)?,
            bc::scalar("omega", omega)?,
            bc::scalar("t", t)?,
        ],
        |e| st::points::xcom_closed_form(e.s(0), e.s(1), e.s(2), e.s(3)),
    )
}

// --- margins (5.4, Fig. 5.4) ---------------------------------------------------

/// The 1D dynamic stability margin (5.4) ``s = min(max - x_ex, x_ex -
/// min)`` (m), signed (negative outside).
#[pyfunction]
fn margin<'py>(
    py: Python<'py>,
    bos: &Bound<'py, PyAny>,
    x_ex: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let bos = interval("bos", bos)?;
    bc::map(py, [bc::scalar("x_ex", x_ex)?], |e| {
        st::margin::margin(&bos, e.s(0))
    })
}

/// The 1D margin toward one side (the ``s`` of (5.10)): ``max - x_ex`` for
/// ``direction > 0``, ``x_ex - min`` for ``direction < 0`` (m).
#[pyfunction]
fn margin_toward<'py>(
    py: Python<'py>,
    bos: &Bound<'py, PyAny>,
    x_ex: &Bound<'py, PyAny>,
    direction: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let bos = interval("bos", bos)?;
    bc::map(
        py,
        [
            bc::scalar("x_ex", x_ex)?,
            bc::scalar("direction", direction)?,
        ],
        |e| st::margin::margin_toward(&bos, e.s(0), e.s(1)),
    )
}

/// The 1D margin with the LRWP enlargement (5.62): ``margin + x_rw_max``
/// (m), ``x_rw_max >= 0``.
#[pyfunction]
fn margin_lrwp<'py>(
    py: Python<'py>,
    bos: &Bound<'py, PyAny>,
    x_ex: &Bound<'py, PyAny>,
    x_rw_max: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let bos = interval("bos", bos)?;
    bc::map(
        py,
        [bc::scalar("x_ex", x_ex)?, bc::scalar("x_rw_max", x_rw_max)?],
        |e| st::margin::margin_lrwp(&bos, e.s(0), e.s(1)),
    )
}

/// The 2D dynamic stability margin (Fig. 5.4): the signed distance (m) of
/// the xCoM ``r_ex`` to the BoS polygon, positive inside.
#[pyfunction]
fn margin_2d<'py>(
    py: Python<'py>,
    bos: &PyConvexPolygon,
    r_ex: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    bc::map(py, [bc::vector("r_ex", r_ex, 2)?], |e| {
        st::margin::margin_2d(&bos.0, &e.v2(0))
    })
}

/// The directional 2D margin of section 5.3.4 (m): the distance from
/// ``r_ex`` along ``dir`` to the boundary (``>= margin_2d``); for an xCoM
/// on or outside the boundary, ``margin_2d``.
#[pyfunction]
fn margin_2d_along<'py>(
    py: Python<'py>,
    bos: &PyConvexPolygon,
    r_ex: &Bound<'py, PyAny>,
    dir: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    bc::map(
        py,
        [bc::vector("r_ex", r_ex, 2)?, bc::vector("dir", dir, 2)?],
        |e| st::margin::margin_2d_along(&bos.0, &e.v2(0), &e.v2(1)),
    )
}

/// The minimum destabilizing impulse ``M omega max(s, 0)`` (N s) for a
/// margin ``s`` (m), Fig. 5.4.
#[pyfunction]
fn min_destabilizing_impulse<'py>(
    py: Python<'py>,
    mass: &Bound<'py, PyAny>,
    omega: &Bound<'py, PyAny>,
    s: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    bc::map(
        py,
        [
            bc::scalar("mass", mass)?,
            bc::scalar("omega", omega)?,
            bc::scalar("s", s)?,
        ],
        |e| st::margin::min_destabilizing_impulse(e.s(0), e.s(1), e.s(2)),
    )
}

// --- critical time (5.10, 5.50) ------------------------------------------------

/// Critical time as printed in (5.10), ``t_cr ~ s/xdot_g``: the margin
/// toward the gCoM velocity divided by the *gCoM* speed. Can be far from
/// the exact time (see ``critical_time_exact``).
#[pyfunction]
fn critical_time_printed<'py>(
    py: Python<'py>,
    bos: &Bound<'py, PyAny>,
    x_ex: &Bound<'py, PyAny>,
    xdot_g: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let bos = interval("bos", bos)?;
    bc::map(
        py,
        [bc::scalar("x_ex", x_ex)?, bc::scalar("xdot_g", xdot_g)?],
        |e| st::critical::critical_time_printed(&bos, e.s(0), e.s(1)),
    )
}

/// Exact critical time under a constant CoP ``x_p`` from (5.50):
/// ``t = ln((max - x_p)/(x_ex - x_p))/omega`` toward the front (mirrored
/// toward the rear).
#[pyfunction]
fn critical_time_exact<'py>(
    py: Python<'py>,
    bos: &Bound<'py, PyAny>,
    x_ex: &Bound<'py, PyAny>,
    x_p: &Bound<'py, PyAny>,
    omega: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let bos = interval("bos", bos)?;
    bc::map(
        py,
        [
            bc::scalar("x_ex", x_ex)?,
            bc::scalar("x_p", x_p)?,
            bc::scalar("omega", omega)?,
        ],
        |e| st::critical::critical_time_exact(&bos, e.s(0), e.s(1), e.s(2)),
    )
}

/// First-order critical time: the margin divided by the *xCoM* speed
/// ``|omega (x_ex - x_p)|`` of (5.8); never below the exact time.
#[pyfunction]
fn critical_time_first_order<'py>(
    py: Python<'py>,
    bos: &Bound<'py, PyAny>,
    x_ex: &Bound<'py, PyAny>,
    x_p: &Bound<'py, PyAny>,
    omega: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let bos = interval("bos", bos)?;
    bc::map(
        py,
        [
            bc::scalar("x_ex", x_ex)?,
            bc::scalar("x_p", x_p)?,
            bc::scalar("omega", omega)?,
        ],
        |e| st::critical::critical_time_first_order(&bos, e.s(0), e.s(1), e.s(2)),
    )
}

/// (5.10) on the BoS enlarged by ``x_rw_max >= 0`` (m) per (5.62).
#[pyfunction]
fn critical_time_printed_lrwp<'py>(
    py: Python<'py>,
    bos: &Bound<'py, PyAny>,
    x_rw_max: &Bound<'py, PyAny>,
    x_ex: &Bound<'py, PyAny>,
    xdot_g: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let bos = interval("bos", bos)?;
    bc::map(
        py,
        [
            bc::scalar("x_rw_max", x_rw_max)?,
            bc::scalar("x_ex", x_ex)?,
            bc::scalar("xdot_g", xdot_g)?,
        ],
        |e| st::critical::critical_time_printed_lrwp(&bos, e.s(0), e.s(1), e.s(2)),
    )
}

/// Exact critical time with the LRWP enlargement (5.62) and the CMP
/// ``x_cmp`` (5.59) in place of the CoP, (5.61), (5.50).
#[pyfunction]
fn critical_time_exact_lrwp<'py>(
    py: Python<'py>,
    bos: &Bound<'py, PyAny>,
    x_rw_max: &Bound<'py, PyAny>,
    x_ex: &Bound<'py, PyAny>,
    x_cmp: &Bound<'py, PyAny>,
    omega: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let bos = interval("bos", bos)?;
    bc::map(
        py,
        [
            bc::scalar("x_rw_max", x_rw_max)?,
            bc::scalar("x_ex", x_ex)?,
            bc::scalar("x_cmp", x_cmp)?,
            bc::scalar("omega", omega)?,
        ],
        |e| st::critical::critical_time_exact_lrwp(&bos, e.s(0), e.s(1), e.s(2), e.s(3)),
    )
}

/// First-order critical time with the LRWP enlargement (5.62) and the CMP
/// ``x_cmp`` in place of the CoP (5.61).
#[pyfunction]
fn critical_time_first_order_lrwp<'py>(
    py: Python<'py>,
    bos: &Bound<'py, PyAny>,
    x_rw_max: &Bound<'py, PyAny>,
    x_ex: &Bound<'py, PyAny>,
    x_cmp: &Bound<'py, PyAny>,
    omega: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let bos = interval("bos", bos)?;
    bc::map(
        py,
        [
            bc::scalar("x_rw_max", x_rw_max)?,
            bc::scalar("x_ex", x_ex)?,
            bc::scalar("x_cmp", x_cmp)?,
            bc::scalar("omega", omega)?,
        ],
        |e| st::critical::critical_time_first_order_lrwp(&bos, e.s(0), e.s(1), e.s(2), e.s(3)),
    )
}

// --- states (5.3.3) --------------------------------------------------------------

/// Classifies ``(x_g, x_ex, x_p)`` (m) w.r.t. the BoS into the states
/// A-D of section 5.3.3, Fig. 5.3 (mirrored for negative motion).
#[pyfunction]
fn classify<'py>(
    py: Python<'py>,
    bos: &Bound<'py, PyAny>,
    x_g: &Bound<'py, PyAny>,
    x_ex: &Bound<'py, PyAny>,
    x_p: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let bos = interval("bos", bos)?;
    bc::map(
        py,
        [
            bc::scalar("x_g", x_g)?,
            bc::scalar("x_ex", x_ex)?,
            bc::scalar("x_p", x_p)?,
        ],
        |e| st::states::classify(&bos, e.s(0), e.s(1), e.s(2)),
    )
}

/// Classifies a 2D state along ``dir`` (nonzero): the points are projected
/// onto the unit direction and the BoS extent along it is taken from the
/// polygon's support function; then as ``classify``.
#[pyfunction]
fn classify_along<'py>(
    py: Python<'py>,
    bos: &PyConvexPolygon,
    r_g: &Bound<'py, PyAny>,
    r_ex: &Bound<'py, PyAny>,
    r_p: &Bound<'py, PyAny>,
    dir: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    bc::map(
        py,
        [
            bc::vector("r_g", r_g, 2)?,
            bc::vector("r_ex", r_ex, 2)?,
            bc::vector("r_p", r_p, 2)?,
            bc::vector("dir", dir, 2)?,
        ],
        |e| st::states::classify_along(&bos.0, &e.v2(0), &e.v2(1), &e.v2(2), &e.v2(3)),
    )
}

// --- regions (5.2, 5.13, 5.30, 5.62) ------------------------------------------

/// Whether ``(x_g, xdot_g)`` is in the dynamic stability region (5.2),
/// ``min <= x_g + xdot_g/omega <= max``.
#[pyfunction]
fn in_stability_region<'py>(
    py: Python<'py>,
    bos: &Bound<'py, PyAny>,
    x_g: &Bound<'py, PyAny>,
    xdot_g: &Bound<'py, PyAny>,
    omega: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let bos = interval("bos", bos)?;
    bc::map(
        py,
        [
            bc::scalar("x_g", x_g)?,
            bc::scalar("xdot_g", xdot_g)?,
            bc::scalar("omega", omega)?,
        ],
        |e| st::region::in_stability_region(&bos, e.s(0), e.s(1), e.s(2)),
    )
}

/// Membership in the strict region (5.30) of the regulator (section
/// 5.4.3) in coordinates shifted by ``x_g_des`` (the BoS interval itself is
/// shifted; boundary excluded).
#[pyfunction]
fn in_stability_region_strict_shifted<'py>(
    py: Python<'py>,
    bos: &Bound<'py, PyAny>,
    x_g_des: &Bound<'py, PyAny>,
    x_g: &Bound<'py, PyAny>,
    xdot_g: &Bound<'py, PyAny>,
    omega: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let bos = interval("bos", bos)?;
    bc::map(
        py,
        [
            bc::scalar("x_g_des", x_g_des)?,
            bc::scalar("x_g", x_g)?,
            bc::scalar("xdot_g", xdot_g)?,
            bc::scalar("omega", omega)?,
        ],
        |e| st::region::in_stability_region_strict_shifted(&bos, e.s(0), e.s(1), e.s(2), e.s(3)),
    )
}

/// Membership of the xCoM ``r_ex`` in the 2D region (5.13),
/// ``B r_ex <= c``.
#[pyfunction]
fn in_stability_region_2d<'py>(
    py: Python<'py>,
    bos: &PyConvexPolygon,
    r_ex: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    bc::map(py, [bc::vector("r_ex", r_ex, 2)?], |e| {
        st::region::in_stability_region_2d(&bos.0, &e.v2(0))
    })
}

/// The phase-plane boundary line of (5.2) through ``bound`` (m):
/// ``xdot_g = omega (bound - x_g)`` (m/s), Figs. 5.2A, 5.5, 5.13.
#[pyfunction]
fn boundary_velocity<'py>(
    py: Python<'py>,
    bound: &Bound<'py, PyAny>,
    omega: &Bound<'py, PyAny>,
    x_g: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    bc::map(
        py,
        [
            bc::scalar("bound", bound)?,
            bc::scalar("omega", omega)?,
            bc::scalar("x_g", x_g)?,
        ],
        |e| st::region::boundary_velocity(e.s(0), e.s(1), e.s(2)),
    )
}

/// Both boundary lines of (5.2) at ``x_g``: ``(omega (min - x_g),
/// omega (max - x_g))`` (m/s).
#[pyfunction]
fn region_boundary_velocities<'py>(
    py: Python<'py>,
    bos: &Bound<'py, PyAny>,
    omega: &Bound<'py, PyAny>,
    x_g: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let bos = interval("bos", bos)?;
    bc::map(
        py,
        [bc::scalar("omega", omega)?, bc::scalar("x_g", x_g)?],
        |e| st::region::region_boundary_velocities(&bos, e.s(0), e.s(1)),
    )
}

/// The largest CMP offset of the LRWP, ``x_RW^max = m_c^max/(M g)`` (m),
/// (5.60), (5.62).
#[pyfunction]
#[pyo3(signature = (m_c_max, mass, *, g = GRAVITY))]
fn x_rw_max<'py>(
    py: Python<'py>,
    m_c_max: &Bound<'py, PyAny>,
    mass: &Bound<'py, PyAny>,
    g: f64,
) -> PyResult<Bound<'py, PyAny>> {
    bc::map(
        py,
        [bc::scalar("m_c_max", m_c_max)?, bc::scalar("mass", mass)?],
        |e| st::region::x_rw_max(e.s(0), e.s(1), g),
    )
}

/// The LRWP-enlarged 1D region (5.62), ``[min - x_RW^max, max + x_RW^max]``.
#[pyfunction]
#[pyo3(signature = (bos, m_c_max, mass, *, g = GRAVITY))]
fn lrwp_region(bos: &Bound<'_, PyAny>, m_c_max: f64, mass: f64, g: f64) -> PyResult<PyInterval> {
    st::region::lrwp_region(&interval("bos", bos)?, m_c_max, mass, g)
        .py_err()
        .map(PyInterval)
}

/// The LRWP-enlarged 2D region (5.62): the BoS plus the square
/// ``[-x_RW^max, x_RW^max]^2`` of CMP offsets (per-axis moment bounds).
/// ``BalanceError`` if the sum exceeds the polygon capacity.
#[pyfunction]
#[pyo3(signature = (bos, m_c_max, mass, *, g = GRAVITY))]
fn lrwp_region_2d(
    bos: &PyConvexPolygon,
    m_c_max: f64,
    mass: f64,
    g: f64,
) -> PyResult<PyConvexPolygon> {
    st::region::lrwp_region_2d(&bos.0, m_c_max, mass, g)
        .py_err()
        .map(PyConvexPolygon)
}

/// The 1D capture region (section 5.6.1) for a CoP held at ``x_p``:
/// ``[x_p - x_RW^max, x_p + x_RW^max]`` (m).
#[pyfunction]
#[pyo3(signature = (x_p, m_c_max, mass, *, g = GRAVITY))]
fn capture_region(x_p: f64, m_c_max: f64, mass: f64, g: f64) -> PyResult<PyInterval> {
    st::region::capture_region(x_p, m_c_max, mass, g)
        .py_err()
        .map(PyInterval)
}

/// The 2D capture region for a CoP held at ``r_p``: the square ``r_p +
/// [-x_RW^max, x_RW^max]^2``. ``ValueError`` if ``m_c_max == 0``.
#[pyfunction]
#[pyo3(signature = (r_p, m_c_max, mass, *, g = GRAVITY))]
fn capture_region_2d(
    r_p: &Bound<'_, PyAny>,
    m_c_max: f64,
    mass: f64,
    g: f64,
) -> PyResult<PyConvexPolygon> {
    let r_p: Vec2 = conv::vec2("r_p", r_p)?;
    st::region::capture_region_2d(&r_p, m_c_max, mass, g)
        .py_err()
        .map(PyConvexPolygon)
}

/// Registers the classes and functions.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyInterval>()?;
    m.add_class::<PyBound>()?;
    m.add_class::<PyDiscreteState>()?;
    m.add_class::<PyMotionDirection>()?;
    m.add_class::<PyClassification>()?;
    m.add_class::<PyCriticalTime>()?;
    m.add_function(wrap_pyfunction!(omega_ip, m)?)?;
    m.add_function(wrap_pyfunction!(omega_lip, m)?)?;
    m.add_function(wrap_pyfunction!(omega_time_varying, m)?)?;
    m.add_function(wrap_pyfunction!(xcom, m)?)?;
    m.add_function(wrap_pyfunction!(xcom_2d, m)?)?;
    m.add_function(wrap_pyfunction!(capture_point, m)?)?;
    m.add_function(wrap_pyfunction!(xcom_rate, m)?)?;
    m.add_function(wrap_pyfunction!(dcm, m)?)?;
    m.add_function(wrap_pyfunction!(z_vrp, m)?)?;
    m.add_function(wrap_pyfunction!(vrp_from_dcm, m)?)?;
    m.add_function(wrap_pyfunction!(ecmp_from_vrp, m)?)?;
    m.add_function(wrap_pyfunction!(cmp, m)?)?;
    m.add_function(wrap_pyfunction!(cmp_2d, m)?)?;
    m.add_function(wrap_pyfunction!(lip_closed_form, m)?)?;
    m.add_function(wrap_pyfunction!(xcom_closed_form, m)?)?;
    m.add_function(wrap_pyfunction!(margin, m)?)?;
    m.add_function(wrap_pyfunction!(margin_toward, m)?)?;
    m.add_function(wrap_pyfunction!(margin_lrwp, m)?)?;
    m.add_function(wrap_pyfunction!(margin_2d, m)?)?;
    m.add_function(wrap_pyfunction!(margin_2d_along, m)?)?;
    m.add_function(wrap_pyfunction!(min_destabilizing_impulse, m)?)?;
    m.add_function(wrap_pyfunction!(critical_time_printed, m)?)?;
    m.add_function(wrap_pyfunction!(critical_time_exact, m)?)?;
    m.add_function(wrap_pyfunction!(critical_time_first_order, m)?)?;
    m.add_function(wrap_pyfunction!(critical_time_printed_lrwp, m)?)?;
    m.add_function(wrap_pyfunction!(critical_time_exact_lrwp, m)?)?;
    m.add_function(wrap_pyfunction!(critical_time_first_order_lrwp, m)?)?;
    m.add_function(wrap_pyfunction!(classify, m)?)?;
    m.add_function(wrap_pyfunction!(classify_along, m)?)?;
    m.add_function(wrap_pyfunction!(in_stability_region, m)?)?;
    m.add_function(wrap_pyfunction!(in_stability_region_strict_shifted, m)?)?;
    m.add_function(wrap_pyfunction!(in_stability_region_2d, m)?)?;
    m.add_function(wrap_pyfunction!(boundary_velocity, m)?)?;
    m.add_function(wrap_pyfunction!(region_boundary_velocities, m)?)?;
    m.add_function(wrap_pyfunction!(x_rw_max, m)?)?;
    m.add_function(wrap_pyfunction!(lrwp_region, m)?)?;
    m.add_function(wrap_pyfunction!(lrwp_region_2d, m)?)?;
    m.add_function(wrap_pyfunction!(capture_region, m)?)?;
    m.add_function(wrap_pyfunction!(capture_region_2d, m)?)?;
    Ok(())
}
