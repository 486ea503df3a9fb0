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
use balance_core::{GRAVITY, Vec2, Vec3};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;

use crate::broadcast::{self as bc, Fixed, Out};
use crate::conv::{self, ArrayLike, CoreResult};
use crate::polygon::PyConvexPolygon;

/// A BoS polygon argument.
type Polygon<'py> = PyRef<'py, PyConvexPolygon>;

// --- Interval ----------------------------------------------------------------

/// A 1D base of support ``[min, max]`` (m) in the sagittal (or frontal)
/// plane: the BoS of (5.2), ``[-l_f, l_f]`` for ``Interval.symmetric(l_f)``
/// (data set (5.17): ``l_f = 0.096`` m). Functions taking ``bos`` also accept
/// a pair ``(min, max)``. Raises ``ValueError`` unless ``min < max``, both
/// finite.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyclass(module = "humanoid_balance._native"))]
#[pyclass(name = "Interval", module = "humanoid_balance", frozen, eq)]
#[derive(Clone, Copy, PartialEq)]
pub struct PyInterval(pub Interval);

bc::py_methods! {
    impl PyInterval {
        broadcast {
            /// Whether ``min <= x <= max`` (the closed region (5.2)).
            fn contains(&self, x: f64) -> bool = Ok(self.0.contains(x));

            /// Whether ``min < x < max`` (the open region (5.30)).
            fn contains_strict(&self, x: f64) -> bool = Ok(self.0.contains_strict(x));

            /// Signed distance (m) to the nearer end: the 1D margin (5.4),
            /// positive inside.
            fn signed_distance(&self, x: f64) -> f64 = Ok(self.0.signed_distance(x));
        }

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
}

/// A BoS argument ``bos``: an ``Interval`` or a pair ``(min, max)``.
pub(crate) struct IntervalArg<'py>(Bound<'py, PyAny>);

impl<'a, 'py> FromPyObject<'a, 'py> for IntervalArg<'py> {
    type Error = PyErr;
    fn extract(ob: pyo3::Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        Ok(IntervalArg(ob.to_owned()))
    }
}

impl Fixed for IntervalArg<'_> {
    type Value = Interval;
    type Stub = conv::stub_types::IntervalLike;
    fn value(&self, name: &str) -> PyResult<Interval> {
        interval(name, &self.0)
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
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyclass_enum(module = "humanoid_balance._native"))]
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
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyclass_enum(module = "humanoid_balance._native"))]
#[pyclass(name = "DiscreteState", module = "humanoid_balance", frozen, eq, eq_int)]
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
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyclass_enum(module = "humanoid_balance._native"))]
#[pyclass(name = "MotionDirection", module = "humanoid_balance", frozen, eq, eq_int)]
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
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyclass(module = "humanoid_balance._native"))]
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

#[cfg_attr(feature = "stub-gen", crate::gen_stub_pymethods)]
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
    type One = PyClassification;
    type Many = numpy::PyArrayDyn<u8>;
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
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyclass(module = "humanoid_balance._native"))]
#[pyclass(name = "CriticalTime", module = "humanoid_balance", frozen, eq)]
#[derive(Clone, Copy, PartialEq)]
pub struct PyCriticalTime(pub CriticalTime);

crate::broadcast::py_methods! {
    impl PyCriticalTime {
        getters {
            /// ``"reaches"``, ``"never"`` or ``"already_outside"``.
            kind: &'static str = |s| match s.0 {
                CriticalTime::Reaches { .. } => "reaches",
                CriticalTime::Never => "never",
                CriticalTime::AlreadyOutside => "already_outside",
            };
            /// The time in s: ``t_cr`` for ``"reaches"``, ``0.0`` for
            /// ``"already_outside"``, ``inf`` for ``"never"`` (the boundary is
            /// never reached), so that times compare and plot without a special
            /// case.
            time: f64 = |s| s.0.time().unwrap_or(f64::INFINITY);
            /// The end of the BoS that is reached (``"reaches"`` only), else None.
            bound: Option<PyBound> = |s| match s.0 {
                CriticalTime::Reaches { bound, .. } => Some(bound.into()),
                _ => None,
            };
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
}

impl Out for CriticalTime {
    type One = PyCriticalTime;
    type Many = numpy::PyArrayDyn<f64>;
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

bc::functions! {
    /// ``omega_IP = sqrt(g/l)`` (1/s) of the linearized IP-on-foot model of
    /// length ``l > 0`` (m), used in (5.1)-(5.10).
    fn omega_ip(l: f64; g: f64 = GRAVITY) -> f64 = st::points::omega_ip(l, g);

    /// ``omega = sqrt(g/z_g)`` (1/s) of the LIP with CoM height ``z_g > 0``
    /// (m), (5.15). Data set (5.17), ``z_g = 0.279`` m: 5.9297 1/s (the text
    /// prints 5.94).
    fn omega_lip(z_g: f64; g: f64 = GRAVITY) -> f64 = st::points::omega_lip(z_g, g);

    /// The time-varying frequency of section 5.7 (cf. (4.14)),
    /// ``omega(t) = sqrt((zdd_g + g)/z_g)`` (1/s), with vertical CoM
    /// acceleration ``zdd_g`` (m/s^2); ``ValueError`` unless ``zdd_g + g > 0``.
    fn omega_time_varying(z_g: f64, zdd_g: f64; g: f64 = GRAVITY) -> f64 =
        st::points::omega_time_varying(z_g, zdd_g, g);

    /// The xCoM (5.3) ``x_ex = x_g + xdot_g/omega`` (m), also the ICP (5.55).
    fn xcom(x_g: f64, xdot_g: f64, omega: f64) -> f64 = st::points::xcom(x_g, xdot_g, omega);

    /// The 2D xCoM (5.12) ``r_ex = r_g + rdot_g/omega`` (m), ``(2,)``.
    fn xcom_2d(r_g: Vec2, rdot_g: Vec2, omega: f64) -> Vec2 =
        st::points::xcom_2d(&r_g, &rdot_g, omega);

    /// The capture point (5.48) ``x_g0 + v_g0/omega`` (m): the CoP at which
    /// the LIP comes to rest (the xCoM with ``omega`` of the LIP).
    fn capture_point(x_g0: f64, v_g0: f64, omega: f64) -> f64 =
        st::points::capture_point(x_g0, v_g0, omega);

    /// The xCoM rate (5.8) ``xdot_ex = omega (x_ex - x_p)`` (m/s).
    fn xcom_rate(x_ex: f64, x_p: f64, omega: f64) -> f64 = st::points::xcom_rate(x_ex, x_p, omega);

    /// The DCM (5.63) ``r_x = r_c + rdot_c/omega_x`` (m), ``(3,)``.
    fn dcm(r_c: Vec3, rdot_c: Vec3, omega_x: f64) -> Vec3 = st::points::dcm(&r_c, &rdot_c, omega_x);

    /// The VRP height above the eCMP, ``z_vrp = g/omega_x^2`` (m), (5.71).
    fn z_vrp(omega_x: f64; g: f64 = GRAVITY) -> f64 = st::points::z_vrp(omega_x, g);

    /// The VRP from the DCM and its rate, solving (5.72) ``rdot_x = omega_x
    /// (r_x - r_vrp)``: ``r_vrp = r_x - rdot_x/omega_x`` (m), ``(3,)``.
    fn vrp_from_dcm(r_x: Vec3, rdot_x: Vec3, omega_x: f64) -> Vec3 =
        st::points::vrp_from_dcm(&r_x, &rdot_x, omega_x);

    /// The eCMP (5.71): the VRP lowered by ``z_vrp = g/omega_x^2`` (m),
    /// ``(3,)``.
    fn ecmp_from_vrp(r_vrp: Vec3, omega_x: f64; g: f64 = GRAVITY) -> Vec3 =
        st::points::ecmp_from_vrp(&r_vrp, omega_x, g);

    /// The 1D CMP (5.59), (5.60) ``x_cmp = x_p + m_c/(M g)`` (m) for a
    /// centroidal moment ``m_c`` (N m) and mass ``mass`` (kg).
    fn cmp(x_p: f64, m_c: f64, mass: f64; g: f64 = GRAVITY) -> f64 = st::points::cmp(x_p, m_c, mass, g);

    /// The 2D CMP (5.59): ``r_cmp = r_p + (m_y, -m_x)/(M g)`` (m), ``(2,)``,
    /// for the horizontal centroidal moment ``m_c = (m_x, m_y)`` (N m).
    fn cmp_2d(r_p: Vec2, m_c: Vec2, mass: f64; g: f64 = GRAVITY) -> Vec2 =
        st::points::cmp_2d(&r_p, &m_c, mass, g);

    /// The closed-form LIP solution (5.16) under a constant CoP ``x_p``:
    /// ``(x_g(t), xdot_g(t))`` (m, m/s) from ``(x_g0, v_g0)`` after ``t`` s.
    fn lip_closed_form(x_g0: f64, v_g0: f64, x_p: f64, omega: f64, t: f64) -> (f64, f64) =
        st::points::lip_closed_form(x_g0, v_g0, x_p, omega, t);

    /// The closed-form xCoM (5.50) ``x_ex(t) = (x_ex0 - x_p) e^{omega t} +
    /// x_p`` (m).
    fn xcom_closed_form(x_ex0: f64, x_p: f64, omega: f64, t: f64) -> f64 =
        st::points::xcom_closed_form(x_ex0, x_p, omega, t);
}

// --- margins (5.4, Fig. 5.4) ---------------------------------------------------

bc::functions! {
    /// The 1D dynamic stability margin (5.4) ``s = min(max - x_ex, x_ex -
    /// min)`` (m), signed (negative outside).
    fn margin[bos: IntervalArg<'_>](x_ex: f64) -> f64 = st::margin::margin(&bos, x_ex);

    /// The 1D margin toward one side (the ``s`` of (5.10)): ``max - x_ex`` for
    /// ``direction > 0``, ``x_ex - min`` for ``direction < 0`` (m).
    fn margin_toward[bos: IntervalArg<'_>](x_ex: f64, direction: f64) -> f64 =
        st::margin::margin_toward(&bos, x_ex, direction);

    /// The 1D margin with the LRWP enlargement (5.62): ``margin + x_rw_max``
    /// (m), ``x_rw_max >= 0``.
    fn margin_lrwp[bos: IntervalArg<'_>](x_ex: f64, x_rw_max: f64) -> f64 =
        st::margin::margin_lrwp(&bos, x_ex, x_rw_max);

    /// The 2D dynamic stability margin (Fig. 5.4): the signed distance (m) of
    /// the xCoM ``r_ex`` to the BoS polygon, positive inside.
    fn margin_2d[bos: Polygon<'_>](r_ex: Vec2) -> f64 = st::margin::margin_2d(&bos, &r_ex);

    /// The directional 2D margin of section 5.3.4 (m): the distance from
    /// ``r_ex`` along ``dir`` to the boundary (``>= margin_2d``); for an xCoM
    /// on or outside the boundary, ``margin_2d``.
    fn margin_2d_along[bos: Polygon<'_>](r_ex: Vec2, dir: Vec2) -> f64 =
        st::margin::margin_2d_along(&bos, &r_ex, &dir);

    /// The minimum destabilizing impulse ``M omega max(s, 0)`` (N s) for a
    /// margin ``s`` (m), Fig. 5.4.
    fn min_destabilizing_impulse(mass: f64, omega: f64, s: f64) -> f64 =
        st::margin::min_destabilizing_impulse(mass, omega, s);
}

// --- critical time (5.10, 5.50) ------------------------------------------------

bc::functions! {
    /// Critical time as printed in (5.10), ``t_cr ~ s/xdot_g``: the margin
    /// toward the gCoM velocity divided by the *gCoM* speed. Can be far from
    /// the exact time (see ``critical_time_exact``).
    fn critical_time_printed[bos: IntervalArg<'_>](x_ex: f64, xdot_g: f64) -> CriticalTime =
        st::critical::critical_time_printed(&bos, x_ex, xdot_g);

    /// Exact critical time under a constant CoP ``x_p`` from (5.50):
    /// ``t = ln((max - x_p)/(x_ex - x_p))/omega`` toward the front (mirrored
    /// toward the rear).
    fn critical_time_exact[bos: IntervalArg<'_>](x_ex: f64, x_p: f64, omega: f64) -> CriticalTime =
        st::critical::critical_time_exact(&bos, x_ex, x_p, omega);

    /// First-order critical time: the margin divided by the *xCoM* speed
    /// ``|omega (x_ex - x_p)|`` of (5.8); never below the exact time.
    fn critical_time_first_order[bos: IntervalArg<'_>](x_ex: f64, x_p: f64, omega: f64) -> CriticalTime =
        st::critical::critical_time_first_order(&bos, x_ex, x_p, omega);

    /// (5.10) on the BoS enlarged by ``x_rw_max >= 0`` (m) per (5.62).
    fn critical_time_printed_lrwp[bos: IntervalArg<'_>](x_rw_max: f64, x_ex: f64, xdot_g: f64) -> CriticalTime =
        st::critical::critical_time_printed_lrwp(&bos, x_rw_max, x_ex, xdot_g);

    /// Exact critical time with the LRWP enlargement (5.62) and the CMP
    /// ``x_cmp`` (5.59) in place of the CoP, (5.61), (5.50).
    fn critical_time_exact_lrwp[bos: IntervalArg<'_>](x_rw_max: f64, x_ex: f64, x_cmp: f64, omega: f64) -> CriticalTime =
        st::critical::critical_time_exact_lrwp(&bos, x_rw_max, x_ex, x_cmp, omega);

    /// First-order critical time with the LRWP enlargement (5.62) and the CMP
    /// ``x_cmp`` in place of the CoP (5.61).
    fn critical_time_first_order_lrwp[bos: IntervalArg<'_>](x_rw_max: f64, x_ex: f64, x_cmp: f64, omega: f64) -> CriticalTime =
        st::critical::critical_time_first_order_lrwp(&bos, x_rw_max, x_ex, x_cmp, omega);
}

// --- states (5.3.3) --------------------------------------------------------------

bc::functions! {
    /// Classifies ``(x_g, x_ex, x_p)`` (m) w.r.t. the BoS into the states
    /// A-D of section 5.3.3, Fig. 5.3 (mirrored for negative motion).
    fn classify[bos: IntervalArg<'_>](x_g: f64, x_ex: f64, x_p: f64) -> Classification =
        st::states::classify(&bos, x_g, x_ex, x_p);

    /// Classifies a 2D state along ``dir`` (nonzero): the points are projected
    /// onto the unit direction and the BoS extent along it is taken from the
    /// polygon's support function; then as ``classify``.
    fn classify_along[bos: Polygon<'_>](r_g: Vec2, r_ex: Vec2, r_p: Vec2, dir: Vec2) -> Classification =
        st::states::classify_along(&bos, &r_g, &r_ex, &r_p, &dir);
}

// --- regions (5.2, 5.13, 5.30, 5.62) ------------------------------------------

bc::functions! {
    /// Whether ``(x_g, xdot_g)`` is in the dynamic stability region (5.2),
    /// ``min <= x_g + xdot_g/omega <= max``.
    fn in_stability_region[bos: IntervalArg<'_>](x_g: f64, xdot_g: f64, omega: f64) -> bool =
        st::region::in_stability_region(&bos, x_g, xdot_g, omega);

    /// Membership in the strict region (5.30) of the regulator (section
    /// 5.4.3) in coordinates shifted by ``x_g_des`` (the BoS interval itself is
    /// shifted; boundary excluded).
    fn in_stability_region_strict_shifted[bos: IntervalArg<'_>](x_g_des: f64, x_g: f64, xdot_g: f64, omega: f64) -> bool =
        st::region::in_stability_region_strict_shifted(&bos, x_g_des, x_g, xdot_g, omega);

    /// Membership of the xCoM ``r_ex`` in the 2D region (5.13),
    /// ``B r_ex <= c``.
    fn in_stability_region_2d[bos: Polygon<'_>](r_ex: Vec2) -> bool =
        st::region::in_stability_region_2d(&bos, &r_ex);

    /// The phase-plane boundary line of (5.2) through ``bound`` (m):
    /// ``xdot_g = omega (bound - x_g)`` (m/s), Figs. 5.2A, 5.5, 5.13.
    fn boundary_velocity(bound: f64, omega: f64, x_g: f64) -> f64 =
        st::region::boundary_velocity(bound, omega, x_g);

    /// Both boundary lines of (5.2) at ``x_g``: ``(omega (min - x_g),
    /// omega (max - x_g))`` (m/s).
    fn region_boundary_velocities[bos: IntervalArg<'_>](omega: f64, x_g: f64) -> (f64, f64) =
        st::region::region_boundary_velocities(&bos, omega, x_g);

    /// The largest CMP offset of the LRWP, ``x_RW^max = m_c^max/(M g)`` (m),
    /// (5.60), (5.62).
    fn x_rw_max(m_c_max: f64, mass: f64; g: f64 = GRAVITY) -> f64 = st::region::x_rw_max(m_c_max, mass, g);
}

/// The LRWP-enlarged 1D region (5.62), ``[min - x_RW^max, max + x_RW^max]``.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
#[pyo3(signature = (bos, m_c_max, mass, *, g = GRAVITY))]
fn lrwp_region(bos: IntervalArg<'_>, m_c_max: f64, mass: f64, g: f64) -> PyResult<PyInterval> {
    st::region::lrwp_region(&bos.value("bos")?, m_c_max, mass, g)
        .py_err()
        .map(PyInterval)
}

/// The LRWP-enlarged 2D region (5.62): the BoS plus the square
/// ``[-x_RW^max, x_RW^max]^2`` of CMP offsets (per-axis moment bounds).
/// ``BalanceError`` if the sum exceeds the polygon capacity.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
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
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
#[pyo3(signature = (x_p, m_c_max, mass, *, g = GRAVITY))]
fn capture_region(x_p: f64, m_c_max: f64, mass: f64, g: f64) -> PyResult<PyInterval> {
    st::region::capture_region(x_p, m_c_max, mass, g)
        .py_err()
        .map(PyInterval)
}

/// The 2D capture region for a CoP held at ``r_p``: the square ``r_p +
/// [-x_RW^max, x_RW^max]^2``. ``ValueError`` if ``m_c_max == 0``.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
#[pyo3(signature = (r_p, m_c_max, mass, *, g = GRAVITY))]
fn capture_region_2d(
    r_p: ArrayLike<'_>,
    m_c_max: f64,
    mass: f64,
    g: f64,
) -> PyResult<PyConvexPolygon> {
    let r_p: Vec2 = conv::vec2("r_p", &r_p)?;
    st::region::capture_region_2d(&r_p, m_c_max, mass, g)
        .py_err()
        .map(PyConvexPolygon)
}

/// Registers the classes and functions.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    crate::add!(m;
        classes: PyInterval, PyBound, PyDiscreteState, PyMotionDirection, PyClassification, PyCriticalTime;
        functions: omega_ip, omega_lip, omega_time_varying, xcom, xcom_2d, capture_point, xcom_rate, dcm,
            z_vrp, vrp_from_dcm, ecmp_from_vrp, cmp, cmp_2d, lip_closed_form, xcom_closed_form, margin,
            margin_toward, margin_lrwp, margin_2d, margin_2d_along, min_destabilizing_impulse,
            critical_time_printed, critical_time_exact, critical_time_first_order,
            critical_time_printed_lrwp, critical_time_exact_lrwp, critical_time_first_order_lrwp,
            classify, classify_along, in_stability_region, in_stability_region_strict_shifted,
            in_stability_region_2d, boundary_velocity, region_boundary_velocities, x_rw_max,
            lrwp_region, lrwp_region_2d, capture_region, capture_region_2d;
    );
    Ok(())
}
