//! Conversions between Python/numpy values and `balance-core` types, and the
//! mapping of [`balance_core::Error`] onto Python exceptions.
//!
//! Conventions (the same for every binding):
//! - Array inputs accept anything `numpy.asarray(x, dtype=float64)` accepts
//!   (lists, tuples, arrays of any float/int dtype). A wrong shape raises
//!   `ValueError("<param>: expected shape (2,), got (3,)")`; an input that is
//!   not numeric raises `TypeError("<param>: ...")`.
//! - Non-finite (NaN, inf) inputs raise `ValueError("<param>: value is not
//!   finite")` before any Rust code runs.
//! - Outputs are new float64 numpy arrays.
//! - Input errors of the core (`NonFinite`, `InvalidSetting`,
//!   `DimensionMismatch`, `Polygon`) raise `ValueError` with the name of the
//!   parameter or setting; domain errors (`Infeasible`, `NotConverged`,
//!   `Singular`, `CapacityExceeded`) raise the subclasses
//!   `InfeasibleError`, `NotConvergedError`, `SingularError`,
//!   `CapacityError` of `humanoid_balance.BalanceError` (attribute `kind`:
//!   `"infeasible"`, ...); a variant added to the core later raises
//!   `BalanceError` itself (`kind == "other"`).

use balance_core::{Error, PolygonError, Vec2, Vec3};
use numpy::ndarray::Array2;
use numpy::{
    AllowTypeChange, IntoPyArray, PyArray1, PyArray2, PyArrayLikeDyn, PyArrayMethods,
    PyUntypedArrayMethods,
};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

use crate::BalanceError;
pub(crate) use crate::broadcast::Broadcast;

/// A float64 array view of a Python object, converted like `numpy.asarray`.
pub(crate) type Array<'py> = PyArrayLikeDyn<'py, f64, AllowTypeChange>;

/// An array-like argument (the stub says `numpy.typing.ArrayLike`): any
/// Python object, converted where it is used, by the function that knows
/// the parameter's name and shape ([`array`], [`fixed`], [`matrix`], the
/// broadcast arguments of [`crate::broadcast`]).
pub(crate) struct ArrayLike<'py>(pub Bound<'py, PyAny>);

impl<'a, 'py> FromPyObject<'a, 'py> for ArrayLike<'py> {
    type Error = PyErr;
    fn extract(ob: pyo3::Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        Ok(ArrayLike(ob.to_owned()))
    }
}

impl<'py> std::ops::Deref for ArrayLike<'py> {
    type Target = Bound<'py, PyAny>;
    fn deref(&self) -> &Bound<'py, PyAny> {
        &self.0
    }
}

/// An array argument converted by numpy's own extraction (`T`, e.g. a
/// `PyArrayLike2`); the stub says `numpy.typing.ArrayLike`.
pub(crate) struct Converted<T>(pub T);

impl<'a, 'py, T: FromPyObject<'a, 'py>> FromPyObject<'a, 'py> for Converted<T> {
    type Error = T::Error;
    fn extract(ob: pyo3::Borrowed<'a, 'py, PyAny>) -> Result<Self, Self::Error> {
        T::extract(ob).map(Converted)
    }
}

impl<T> std::ops::Deref for Converted<T> {
    type Target = T;
    fn deref(&self) -> &T {
        &self.0
    }
}

/// A Python object argument taken as it is (a callable, a dict, one of
/// several types dispatched on at run time), whose stub type is `S`'s (one
/// of [`stub_types`]).
pub(crate) struct Obj<'py, S>(pub Bound<'py, PyAny>, std::marker::PhantomData<fn() -> S>);

impl<'a, 'py, S> FromPyObject<'a, 'py> for Obj<'py, S> {
    type Error = PyErr;
    fn extract(ob: pyo3::Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        Ok(Obj(ob.to_owned(), std::marker::PhantomData))
    }
}

impl<'py, S> std::ops::Deref for Obj<'py, S> {
    type Target = Bound<'py, PyAny>;
    fn deref(&self) -> &Bound<'py, PyAny> {
        &self.0
    }
}

/// The Python value of a core output of type `T`, converted by [`ToPy`]; its
/// stub type is that of `T::Stub`.
pub(crate) struct Typed<'py, T>(Bound<'py, PyAny>, std::marker::PhantomData<fn() -> T>);

/// A settings struct of the core from the optional Python arguments named
/// like its fields: `or_default!(d = S { a, b }, c, e: expr)` is `S` with
/// `a`, `b` the arguments or else the fields of `d = S::default()`, `c` and
/// `e` as given (they may read `d`), every other field `d`'s.
macro_rules! or_default {
    ($d:ident = $ty:ident { $($f:ident),* $(,)? } $(, $($g:ident $(: $e:expr)?),* )?) => {{
        let $d = $ty::default();
        #[allow(clippy::needless_update)]
        let s = $ty { $($f: $f.unwrap_or($d.$f),)* $($($g $(: $e)?,)*)? ..$d };
        s
    }};
}
pub(crate) use or_default;

/// `IntoPyObject` of a typed wrapper `$name<'py, P>` around the object it
/// holds (the type parameter only names the stub type).
macro_rules! holds_object {
    ($name:ident) => {
        impl<'py, P> pyo3::IntoPyObject<'py> for $name<'py, P> {
            type Target = pyo3::PyAny;
            type Output = pyo3::Bound<'py, pyo3::PyAny>;
            type Error = std::convert::Infallible;
            fn into_pyobject(self, _py: pyo3::Python<'py>) -> Result<Self::Output, Self::Error> {
                Ok(self.0)
            }
        }
    };
}
pub(crate) use holds_object;

holds_object!(Typed);

/// Stub-only types: what Python sees where no Rust type says it (see
/// `crate::stub` for their stub types).
pub(crate) mod stub_types {
    /// `numpy.typing.NDArray[numpy.bool_]`.
    pub(crate) enum BoolArray {}
    /// A tuple of complex numbers (poles, eigenvalues).
    pub(crate) enum ComplexTuple {}
    /// An `Interval` or a pair `(min, max)`.
    pub(crate) enum IntervalLike {}
    /// A Python callable (a controller, a law).
    pub(crate) enum Callable {}
    /// A law of `lip_phase_trajectory`: a callable or a `BestComZmp`.
    pub(crate) enum PhaseLaw {}
    /// The convergence test of `lip_phase_trajectory`: a callable or a
    /// tolerance (m).
    pub(crate) enum ConvergedTest {}
    /// A multibody controller: a name or a callable.
    pub(crate) enum ControllerArg {}
    /// A model frame: a name or an index.
    pub(crate) enum Frame {}
    /// A sequence of model frames.
    pub(crate) enum Frames {}
    /// The BoS of an MOA set: an `Interval` (or a pair) for one axis, a
    /// `ConvexPolygon` for the planar LIP.
    pub(crate) enum MoaBos {}
}

/// Formats a shape like numpy does: `(2,)`, `(3, 2)`, `()`.
pub(crate) fn shape_str(shape: &[usize]) -> String {
    match shape {
        [] => "()".to_owned(),
        [n] => format!("({n},)"),
        _ => {
            let parts: Vec<String> = shape.iter().map(ToString::to_string).collect();
            format!("({})", parts.join(", "))
        }
    }
}

/// `obj` as a float64 array; `TypeError` naming `name` if numpy cannot
/// convert it.
pub(crate) fn array<'py>(name: &str, obj: &Bound<'py, PyAny>) -> PyResult<Array<'py>> {
    obj.extract::<Array<'py>>().map_err(|e| {
        let ty = obj
            .get_type()
            .name()
            .map(|n| n.to_string())
            .unwrap_or_else(|_| "?".to_owned());
        PyTypeError::new_err(format!(
            "{name}: expected an array of floats, got {ty} ({e})"
        ))
    })
}

/// `ValueError("<name>: value is not finite")`.
pub(crate) fn not_finite(name: &str) -> PyErr {
    PyValueError::new_err(format!("{name}: value is not finite"))
}

/// `ValueError("<name>: expected shape <expected>, got <shape>")`.
pub(crate) fn bad_shape(name: &str, expected: &str, shape: &[usize]) -> PyErr {
    PyValueError::new_err(format!(
        "{name}: expected shape {expected}, got {}",
        shape_str(shape)
    ))
}

/// Checks that every element of `data` is finite.
pub(crate) fn check_finite(name: &str, data: impl IntoIterator<Item = f64>) -> PyResult<()> {
    if data.into_iter().all(f64::is_finite) {
        Ok(())
    } else {
        Err(not_finite(name))
    }
}

/// A finite scalar argument, else `ValueError` naming `name`.
pub(crate) fn finite(name: &str, x: f64) -> PyResult<f64> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(not_finite(name))
    }
}

/// The values of a 1-D array of exactly `N` finite entries.
pub(crate) fn fixed<const N: usize>(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<[f64; N]> {
    let a = array(name, obj)?;
    let shape = a.shape();
    if shape != [N] {
        return Err(bad_shape(name, &shape_str(&[N]), shape));
    }
    let view = a.as_array();
    let mut out = [0.0; N];
    for (o, x) in out.iter_mut().zip(view.iter()) {
        *o = *x;
    }
    check_finite(name, out)?;
    Ok(out)
}

/// A finite ground-plane point/vector of shape `(2,)`.
pub(crate) fn vec2(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Vec2> {
    let [x, y] = fixed::<2>(name, obj)?;
    Ok(Vec2::new(x, y))
}

/// A finite 3-vector of shape `(3,)`.
#[allow(dead_code)] // used by the bindings of the 3D methods
pub(crate) fn vec3(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Vec3> {
    let [x, y, z] = fixed::<3>(name, obj)?;
    Ok(Vec3::new(x, y, z))
}

/// The values of a 1-D array of exactly `n` finite entries (`n` known at
/// run time, e.g. a robot's `nq`).
pub(crate) fn dvec(name: &str, obj: &Bound<'_, PyAny>, n: usize) -> PyResult<Vec<f64>> {
    let a = array(name, obj)?;
    if a.shape() != [n] {
        return Err(bad_shape(name, &shape_str(&[n]), a.shape()));
    }
    let v: Vec<f64> = a.as_array().iter().copied().collect();
    check_finite(name, v.iter().copied())?;
    Ok(v)
}

/// A finite 2-D array of shape `(rows, cols)` as a run-time sized matrix.
pub(crate) fn dmatrix(
    name: &str,
    obj: &Bound<'_, PyAny>,
    rows: usize,
    cols: usize,
) -> PyResult<nalgebra::DMatrix<f64>> {
    let a = array(name, obj)?;
    if a.shape() != [rows, cols] {
        return Err(bad_shape(name, &shape_str(&[rows, cols]), a.shape()));
    }
    let v = a.as_array();
    let m = nalgebra::DMatrix::from_row_iterator(rows, cols, v.iter().copied());
    check_finite(name, m.iter().copied())?;
    Ok(m)
}

/// An optional finite 3-vector of shape `(3,)` (None: not given).
pub(crate) fn opt_vec3(name: &str, obj: Option<ArrayLike<'_>>) -> PyResult<Option<Vec3>> {
    obj.map(|o| vec3(name, &o)).transpose()
}

/// A finite `(n, 2)` array of points (`n >= 0`).
pub(crate) fn points2(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Vec<Vec2>> {
    let a = array(name, obj)?;
    let shape = a.shape();
    if !matches!(shape, [_, 2]) {
        return Err(bad_shape(name, "(n, 2)", shape));
    }
    let view = a.as_array();
    check_finite(name, view.iter().copied())?;
    Ok(view
        .rows()
        .into_iter()
        .map(|r| Vec2::new(r[0], r[1]))
        .collect())
}

/// One point `(2,)` or a batch of points `(n, 2)`: the input of the
/// vectorized methods, which return a scalar/`(2,)` for one point and an
/// array for a batch.
pub(crate) enum Points {
    /// A single point, shape `(2,)`.
    One(Vec2),
    /// A batch, shape `(n, 2)`.
    Many(Vec<Vec2>),
}

/// Parses `(2,)` or `(n, 2)`, all finite.
pub(crate) fn points(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Points> {
    let a = array(name, obj)?;
    let shape = a.shape().to_vec();
    let view = a.as_array();
    match shape.as_slice() {
        [2] => {
            check_finite(name, view.iter().copied())?;
            let mut it = view.iter().copied();
            let x = it.next().unwrap_or(f64::NAN);
            let y = it.next().unwrap_or(f64::NAN);
            Ok(Points::One(Vec2::new(x, y)))
        }
        [_, 2] => {
            check_finite(name, view.iter().copied())?;
            Ok(Points::Many(
                view.rows()
                    .into_iter()
                    .map(|r| Vec2::new(r[0], r[1]))
                    .collect(),
            ))
        }
        s => Err(bad_shape(name, "(2,) or (n, 2)", s)),
    }
}

/// A `(2,)` float64 array.
pub(crate) fn out_vec2<'py>(py: Python<'py>, v: &Vec2) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v.as_slice())
}

/// A `(3,)` float64 array.
#[allow(dead_code)] // used by the bindings of the 3D methods
pub(crate) fn out_vec3<'py>(py: Python<'py>, v: &Vec3) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v.as_slice())
}

/// An `(n, 2)` float64 array, one row per point.
pub(crate) fn out_points<'py>(py: Python<'py>, pts: &[Vec2]) -> Bound<'py, PyArray2<f64>> {
    let flat: Vec<f64> = pts.iter().flat_map(|p| [p.x, p.y]).collect();
    match Array2::from_shape_vec((pts.len(), 2), flat) {
        Ok(a) => a.into_pyarray(py),
        // Unreachable: the length is 2 n by construction.
        Err(_) => PyArray2::zeros(py, [0, 2], false),
    }
}

/// Maps an error of `balance-core` onto a Python exception (see the module
/// docs): input errors are `ValueError`, each domain error the subclass of
/// `BalanceError` for its variant ([`balance_error`]). The message is the
/// core's `Display`, which starts with the parameter's name.
pub(crate) fn err(e: Error) -> PyErr {
    err_with(e, "")
}

/// [`err`] with `suffix` appended to the message (e.g. the index of the
/// array element that failed, see `broadcast`).
pub(crate) fn err_with(e: Error, suffix: &str) -> PyErr {
    let message = format!("{e}{suffix}");
    match e {
        // A derived polygon (e.g. a Minkowski sum) over the fixed capacity is
        // a capacity error like `CapacityExceeded`.
        Error::Polygon(PolygonError::TooManyVertices) => {
            balance_error("capacity_exceeded", message)
        }
        Error::NonFinite { .. }
        | Error::InvalidSetting { .. }
        | Error::DimensionMismatch { .. }
        | Error::Polygon(_) => PyValueError::new_err(message),
        Error::CapacityExceeded { .. } => balance_error("capacity_exceeded", message),
        Error::NotConverged { .. } => balance_error("not_converged", message),
        Error::Infeasible { .. } => balance_error("infeasible", message),
        Error::Singular { .. } => balance_error("singular", message),
        _ => balance_error("other", message),
    }
}

/// The domain exception for `kind` (`"infeasible"`, `"not_converged"`,
/// `"singular"`, `"capacity_exceeded"`: the subclasses of `BalanceError`
/// registered in the crate root, whose class attribute `kind` is that
/// string; anything else: `BalanceError` itself, `kind == "other"`).
pub(crate) fn balance_error(kind: &str, message: String) -> PyErr {
    use crate::{CapacityError, InfeasibleError, NotConvergedError, SingularError};
    match kind {
        "infeasible" => InfeasibleError::new_err(message),
        "not_converged" => NotConvergedError::new_err(message),
        "singular" => SingularError::new_err(message),
        "capacity_exceeded" => CapacityError::new_err(message),
        _ => BalanceError::new_err(message),
    }
}

/// A polygon construction error caused by the argument `name`:
/// `ValueError("<name>: <reason>")`.
pub(crate) fn polygon_err(name: &str, e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(format!("{name}: {e}"))
}

/// Extension: `.py_err()` on core results.
pub(crate) trait CoreResult<T> {
    /// Maps the error with [`err`].
    fn py_err(self) -> PyResult<T>;
}

impl<T> CoreResult<T> for balance_core::Result<T> {
    fn py_err(self) -> PyResult<T> {
        self.map_err(err)
    }
}

/// Already a Python result (e.g. a constructor that also runs Python-side
/// plumbing): unchanged.
impl<T> CoreResult<T> for PyResult<T> {
    fn py_err(self) -> PyResult<T> {
        self
    }
}

/// Conversion of core output values into Python objects: floats and bools
/// as Python scalars, vectors and matrices as new float64 arrays.
pub(crate) trait ToPy {
    /// The type Python sees, for the stub (a Rust type whose stub type is
    /// that Python type).
    type Stub;
    /// The Python value.
    fn to_py<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>>;
    /// The Python value, typed for the stub.
    fn typed<'py>(&self, py: Python<'py>) -> PyResult<Typed<'py, Self>>
    where
        Self: Sized,
    {
        Ok(Typed(self.to_py(py)?, std::marker::PhantomData))
    }
}

impl ToPy for f64 {
    type Stub = f64;
    fn to_py<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        Ok(pyo3::types::PyFloat::new(py, *self).into_any())
    }
}

impl ToPy for bool {
    type Stub = bool;
    fn to_py<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        Ok(pyo3::types::PyBool::new(py, *self).to_owned().into_any())
    }
}

impl ToPy for usize {
    type Stub = usize;
    fn to_py<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        Ok(self.into_pyobject(py)?.into_any())
    }
}

impl<const R: usize, const C: usize> ToPy for nalgebra::SMatrix<f64, R, C> {
    type Stub = numpy::PyArrayDyn<f64>;
    fn to_py<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        Ok(self.array(py).into_any())
    }
}

impl<T: ToPy> ToPy for Option<T> {
    type Stub = Option<T::Stub>;
    fn to_py<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        match self {
            Some(x) => x.to_py(py),
            None => Ok(py.None().into_bound(py)),
        }
    }
}

impl<A: ToPy, B: ToPy> ToPy for (A, B) {
    type Stub = (A::Stub, B::Stub);
    fn to_py<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let items = [self.0.to_py(py)?, self.1.to_py(py)?];
        Ok(pyo3::types::PyTuple::new(py, items)?.into_any())
    }
}

/// Defines a frozen Python result class wrapping a `Copy` output struct of
/// the core, with one documented read-only attribute per field (converted
/// by [`ToPy`]; the field's type is stated, `x: f64`), a `__repr__` listing
/// them and `_asdict()`.
///
/// With `broadcast` in front it is the output of a per-sample law that
/// broadcasts (`crate::broadcast`): the object holds one output (scalar
/// attributes) or the outputs of every element of a broadcast, as arrays
/// built once (the attributes' types say both, `float | NDArray`).
macro_rules! py_output {
    (
        $(#[doc = $doc:literal])*
        $py:ident($rust:ty) as $pyname:literal {
            $( $(#[doc = $fdoc:literal])* $field:ident: $fty:ty ),* $(,)?
        }
    ) => {
        $(#[doc = $doc])*
        #[cfg_attr(feature = "stub-gen", $crate::gen_stub_pyclass(module = "humanoid_balance._native"))]
        #[pyo3::pyclass(name = $pyname, module = "humanoid_balance", frozen)]
        #[derive(Clone, Copy)]
        pub struct $py(pub $rust);

        $crate::conv::py_output!(@methods $py, $pyname, $(
            $(#[doc = $fdoc])*
            fn $field(&self, py) -> Typed<$fty> {
                $crate::conv::ToPy::typed(&self.0.$field, py)
            }
        )*);
    };
    (
        $(#[doc = $doc:literal])*
        broadcast $py:ident($rust:ty) as $pyname:literal {
            $( $(#[doc = $fdoc:literal])* $field:ident: $fty:ty ),* $(,)?
        }
    ) => {
        $(#[doc = $doc])*
        #[cfg_attr(feature = "stub-gen", $crate::gen_stub_pyclass(module = "humanoid_balance._native"))]
        #[pyo3::pyclass(name = $pyname, module = "humanoid_balance", frozen)]
        pub struct $py($crate::conv::Sample<$rust>);

        impl $crate::broadcast::Out for $rust {
            type One = $py;
            type Many = $py;
            type Acc = Vec<$rust>;
            fn acc(n: usize) -> Self::Acc {
                Vec::with_capacity(n)
            }
            fn push(&self, acc: &mut Self::Acc) {
                acc.push(*self);
            }
            fn one<'py>(self, py: pyo3::Python<'py>) -> pyo3::PyResult<pyo3::Bound<'py, pyo3::PyAny>> {
                Ok(pyo3::Bound::new(py, $py($crate::conv::Sample::One(self)))?.into_any())
            }
            fn many<'py>(
                acc: Self::Acc,
                py: pyo3::Python<'py>,
                shape: &[usize],
            ) -> pyo3::PyResult<pyo3::Bound<'py, pyo3::PyAny>> {
                let d = $crate::broadcast::columns(py, [
                    $( (stringify!($field), $crate::broadcast::column(py, &acc, shape, |o: &$rust| o.$field)), )*
                ])?;
                Ok(pyo3::Bound::new(py, $py($crate::conv::Sample::Many(d)))?.into_any())
            }
        }

        $crate::conv::py_output!(@methods $py, $pyname, $(
            $(#[doc = $fdoc])*
            fn $field(&self, py) -> Broadcast<$fty> {
                self.0.get(py, stringify!($field), |o| $crate::broadcast::Out::one(o.$field, py))
                    .map($crate::broadcast::Broadcast::new)
            }
        )*);
    };
    (@methods $py:ident, $pyname:literal, $(
        $(#[doc = $fdoc:literal])*
        fn $field:ident(&$slf:ident, $pyv:ident) -> $w:ident<$fty:ty> $body:block
    )*) => {
        #[cfg_attr(feature = "stub-gen", $crate::gen_stub_pymethods)]
        #[pyo3::pymethods]
        impl $py {
            $(
                $(#[doc = $fdoc])*
                #[getter]
                fn $field<'py>(&$slf, $pyv: pyo3::Python<'py>) -> pyo3::PyResult<$crate::conv::$w<'py, $fty>> $body
            )*

            /// The attributes as a dict (like ``namedtuple._asdict``).
            fn _asdict<'py>(&self, py: pyo3::Python<'py>) -> pyo3::PyResult<pyo3::Bound<'py, pyo3::types::PyDict>> {
                $crate::conv::fields_dict(py, [
                    $( (stringify!($field), pyo3::IntoPyObjectExt::into_bound_py_any(self.$field(py)?, py)?) ),*
                ])
            }

            fn __repr__(&self, py: pyo3::Python<'_>) -> pyo3::PyResult<String> {
                $crate::conv::fields_repr($pyname, &self._asdict(py)?)
            }
        }
    };
}
pub(crate) use py_output;

/// A dict of the named fields of a value, in order:
/// `fields_of!(py, s; a, b)` is `{"a": s.a, "b": s.b}` (each converted by
/// pyo3; `?` on the conversion errors).
macro_rules! fields_of {
    ($py:expr, $v:expr; $($f:ident),+ $(,)?) => {{
        let d = pyo3::types::PyDict::new($py);
        $( pyo3::types::PyDictMethods::set_item(&d, stringify!($f), $v.$f.clone())?; )+
        d
    }};
}
pub(crate) use fields_of;

/// A dict of `(name, value)` items in order.
pub(crate) fn fields_dict<'py>(
    py: Python<'py>,
    items: impl IntoIterator<Item = (&'static str, Bound<'py, PyAny>)>,
) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
    use pyo3::types::PyDictMethods;
    let d = pyo3::types::PyDict::new(py);
    for (k, v) in items {
        d.set_item(k, v)?;
    }
    Ok(d)
}

/// `Name(a=..., b=...)` from the items of `fields` (values by `repr`).
pub(crate) fn fields_repr(name: &str, fields: &Bound<'_, pyo3::types::PyDict>) -> PyResult<String> {
    use pyo3::types::{PyAnyMethods, PyDictMethods};
    let mut parts: Vec<String> = Vec::with_capacity(fields.len());
    for (k, v) in fields.iter() {
        parts.push(format!("{k}={}", v.repr()?));
    }
    Ok(format!("{name}({})", parts.join(", ")))
}

/// The value of a broadcasting output object: one output, or the columns
/// (attribute name -> array) of the outputs of every element.
pub(crate) enum Sample<T> {
    /// One output (a call with scalars).
    One(T),
    /// One array per attribute.
    Many(Py<pyo3::types::PyDict>),
}

impl<T> Sample<T> {
    /// Attribute `name`: `one(value)` for one output, else the column.
    pub(crate) fn get<'py>(
        &self,
        py: Python<'py>,
        name: &str,
        one: impl FnOnce(&T) -> PyResult<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        match self {
            Sample::One(o) => one(o),
            Sample::Many(d) => {
                use pyo3::types::PyDictMethods;
                d.bind(py)
                    .get_item(name)?
                    .ok_or_else(|| pyo3::exceptions::PyAttributeError::new_err(name.to_owned()))
            }
        }
    }
}

impl ToPy for [f64; 2] {
    type Stub = numpy::PyArrayDyn<f64>;
    fn to_py<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        Ok(self.array(py).into_any())
    }
}

/// A keyword argument of a stabilizer constructor converted into the type
/// of its settings field (`ValueError` for values no settings can hold).
pub(crate) trait Field<T> {
    /// The settings value.
    fn core(self) -> PyResult<T>;
}

impl Field<f64> for f64 {
    fn core(self) -> PyResult<f64> {
        Ok(self)
    }
}

impl Field<bool> for bool {
    fn core(self) -> PyResult<bool> {
        Ok(self)
    }
}

impl Field<usize> for usize {
    fn core(self) -> PyResult<usize> {
        Ok(self)
    }
}

impl Field<Vec2> for [f64; 2] {
    fn core(self) -> PyResult<Vec2> {
        Ok(Vec2::new(self[0], self[1]))
    }
}

impl Field<Option<(f64, f64)>> for (f64, f64) {
    fn core(self) -> PyResult<Option<(f64, f64)>> {
        Ok(Some(self))
    }
}

/// A pole `re + i im` (1/s or dimensionless), from a Python complex or float.
pub(crate) type Pole = nalgebra::Complex<f64>;

impl<const N: usize> Field<[Pole; N]> for Vec<PyPole> {
    fn core(self) -> PyResult<[Pole; N]> {
        let n = self.len();
        let v: Vec<Pole> = self.into_iter().map(|p| p.0).collect();
        v.try_into()
            .map_err(|_| PyValueError::new_err(format!("poles: expected {N} poles, got {n}")))
    }
}

/// A pole extracted from a Python complex (or real) number.
pub(crate) struct PyPole(pub Pole);

impl<'a, 'py> FromPyObject<'a, 'py> for PyPole {
    type Error = PyErr;
    fn extract(ob: pyo3::Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        if let Ok(c) = ob.cast::<pyo3::types::PyComplex>() {
            return Ok(PyPole(Pole::new(c.real(), c.imag())));
        }
        let x: f64 = ob.extract()?;
        Ok(PyPole(Pole::new(x, 0.0)))
    }
}

impl ToPy for Pole {
    type Stub = Pole;
    fn to_py<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        Ok(pyo3::types::PyComplex::from_doubles(py, self.re, self.im).into_any())
    }
}

impl<const N: usize> ToPy for [Pole; N] {
    type Stub = stub_types::ComplexTuple;
    fn to_py<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let items = self
            .iter()
            .map(|p| p.to_py(py))
            .collect::<PyResult<Vec<_>>>()?;
        Ok(pyo3::types::PyTuple::new(py, items)?.into_any())
    }
}

/// Defines a Python stabilizer class around a core stabilizer `$core` built
/// from `$settings` by `new($s) => <expr>`: a keyword-only constructor with
/// one optional argument per listed settings field (omitted = the core's
/// `Default`, i.e. the chapter's values; unlisted fields keep their
/// default), a `settings` property (dict of the listed fields), `__repr__`,
/// the attributes of `getters { ... }` and the broadcasting methods of
/// `broadcast { ... }` (see `crate::broadcast::py_methods`) and the methods
/// given in `methods { ... }`. The wrapper stores the core (`.0`) and the settings it
/// was built from (`.1`).
macro_rules! py_stabilizer {
    (
        $(#[doc = $doc:literal])*
        $py:ident($core:ty, $settings:ident) as $pyname:literal {
            new($s:ident) => $ctor:expr,
            settings { $( $field:ident : $fty:ty ),* $(,)? }
            $(getters { $($g:tt)* })?
            $(broadcast { $($bc:tt)* })?
            methods { $($methods:tt)* }
        }
    ) => {
        $(#[doc = $doc])*
        #[cfg_attr(feature = "stub-gen", $crate::gen_stub_pyclass(module = "humanoid_balance._native"))]
        #[pyo3::pyclass(name = $pyname, module = "humanoid_balance")]
        pub struct $py(pub $core, pub $settings);

        $crate::broadcast::py_methods! {
            impl $py {
                getters { $($($g)*)? }
                broadcast { $($($bc)*)? }

                #[new]
                #[pyo3(signature = (*, $($field = None),*))]
                #[allow(clippy::needless_update, clippy::too_many_arguments)]
                fn __new__($($field: Option<$fty>),*) -> pyo3::PyResult<Self> {
                    let d = <$settings as Default>::default();
                    let $s = $settings {
                        $( $field: match $field {
                            Some(v) => $crate::conv::Field::core(v)?,
                            None => d.$field,
                        }, )*
                        ..d
                    };
                    let core = $crate::conv::CoreResult::py_err($ctor)?;
                    Ok(Self(core, $s))
                }

                #[doc = concat!(
                    "The validated settings as a dict of keyword arguments (",
                    $("``", stringify!($field), "``, ",)* "as the constructor takes them): ``",
                    $pyname, "(**s.settings)`` rebuilds it."
                )]
                #[getter]
                fn settings<'py>(&self, py: pyo3::Python<'py>) -> pyo3::PyResult<pyo3::Bound<'py, pyo3::types::PyDict>> {
                    let s = &self.1;
                    $crate::conv::fields_dict(py, [
                        $( (stringify!($field), $crate::conv::ToPy::to_py(&s.$field, py)?) ),*
                    ])
                }

                fn __repr__(&self, py: pyo3::Python<'_>) -> pyo3::PyResult<String> {
                    $crate::conv::fields_repr($pyname, &self.settings(py)?)
                }

                $($methods)*
            }
        }
    };
}
pub(crate) use py_stabilizer;

/// A finite `R x C` matrix from a 2-D array of exactly that shape (a 1-D
/// array of length `R` is accepted for `C == 1`, and of length `C` for
/// `R == 1`).
pub(crate) fn matrix<const R: usize, const C: usize>(
    name: &str,
    obj: &Bound<'_, PyAny>,
) -> PyResult<nalgebra::SMatrix<f64, R, C>> {
    let a = array(name, obj)?;
    let shape = a.shape().to_vec();
    let ok = shape == [R, C] || (C == 1 && shape == [R]) || (R == 1 && shape == [C]);
    if !ok {
        let expected = if C == 1 {
            format!("({R},) or ({R}, 1)")
        } else if R == 1 {
            format!("({C},) or (1, {C})")
        } else {
            shape_str(&[R, C])
        };
        return Err(bad_shape(name, &expected, &shape));
    }
    let view = a.as_array();
    check_finite(name, view.iter().copied())?;
    // Row-major iteration of the numpy array; nalgebra is column-major.
    let data: Vec<f64> = view.iter().copied().collect();
    Ok(nalgebra::SMatrix::<f64, R, C>::from_row_slice(&data))
}

/// The shape of an array argument (for dispatching on sizes).
pub(crate) fn shape_of(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Vec<usize>> {
    Ok(array(name, obj)?.shape().to_vec())
}

/// A new float64 array (the stub says `numpy.typing.NDArray[numpy.float64]`).
pub(crate) type F64Array<'py> = Bound<'py, numpy::PyArrayDyn<f64>>;

/// A float64 array of any dimension as [`F64Array`].
pub(crate) fn dyn_array<D: numpy::ndarray::Dimension>(
    a: Bound<'_, numpy::PyArray<f64, D>>,
) -> F64Array<'_> {
    a.to_dyn().clone()
}

/// Matrices and vectors of the core as float64 arrays.
pub(crate) trait ToArray {
    /// The array as [`ToPy`] makes it: 1-D for row and column vectors,
    /// else 2-D.
    fn array<'py>(&self, py: Python<'py>) -> F64Array<'py>;
    /// The matrix as a 2-D array, whatever its shape (also `(n, 1)`).
    fn array_2d<'py>(&self, py: Python<'py>) -> F64Array<'py>;
}

impl<const R: usize, const C: usize> ToArray for nalgebra::SMatrix<f64, R, C> {
    fn array<'py>(&self, py: Python<'py>) -> F64Array<'py> {
        if C == 1 || R == 1 {
            PyArray1::from_slice(py, self.as_slice()).to_dyn().clone()
        } else {
            self.array_2d(py)
        }
    }

    fn array_2d<'py>(&self, py: Python<'py>) -> F64Array<'py> {
        // nalgebra is column-major; numpy rows are rows.
        let a = Array2::from_shape_fn((R, C), |(i, j)| self[(i, j)]);
        a.into_pyarray(py).to_dyn().clone()
    }
}

impl<const N: usize> ToArray for [f64; N] {
    fn array<'py>(&self, py: Python<'py>) -> F64Array<'py> {
        PyArray1::from_slice(py, self).to_dyn().clone()
    }

    fn array_2d<'py>(&self, py: Python<'py>) -> F64Array<'py> {
        let a = Array2::from_shape_fn((1, N), |(_, j)| self[j]);
        a.into_pyarray(py).to_dyn().clone()
    }
}
