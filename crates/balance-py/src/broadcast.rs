//! numpy broadcasting for the closed forms and per-sample laws: one
//! mechanism for every vectorized binding.
//!
//! A vectorized binding declares its array arguments as [`Arg`]s: a scalar
//! per element ([`scalar`]) or a vector of length `d` per element along the
//! last axis ([`vector`], like the core dimension of a numpy gufunc). The
//! element shapes (the arguments' shapes without that last axis) are
//! broadcast by numpy's rules; [`map`] then calls the core function once per
//! element of the broadcast shape, in C order, in one call from Python,
//! and collects the results ([`Out`]): floats and bools into arrays of the
//! broadcast shape, vectors into arrays of that shape plus their length,
//! pairs into pairs of arrays, output structs into an output object whose
//! attributes are arrays. When every argument is a scalar (a Python
//! number or a 0-d array; for vectors, a single `(d,)` array) the result
//! is the scalar form (a float, a bool, a `(d,)` array, an output object
//! with scalar attributes), exactly as one call of the core function.
//!
//! Errors: shapes that do not broadcast raise `ValueError("a, b: shapes
//! (3,) and (4,) do not broadcast")`; an error of the core at one element is
//! raised as for a scalar call (see [`crate::conv::err`]), with the element's
//! index appended for arrays.

use balance_core::{Error, Vec2, Vec3};
use numpy::ndarray::{ArrayD, ArrayViewD, Axis, IxDyn};
use numpy::{IntoPyArray, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyTuple};

use crate::conv::{self, Array};

/// The value of one element of a broadcast argument: a scalar (`f64`) or a
/// vector of length `DIM` along the last axis (`Vec2`, `Vec3`, `Vec4`).
pub(crate) trait Elem: Sized {
    /// Length of the vector per element (0: a scalar).
    const DIM: usize;
    /// The Python type of one element, for the stub's one-element overload
    /// (`float`, `tuple[float, float]`, ...).
    type One;
    /// The element's value from its (zero-padded) components.
    fn from_lane(lane: &[f64; 4]) -> Self;
    /// The value of the next argument of an element ([`Elems::iter`]).
    fn take<'a>(it: &mut impl Iterator<Item = &'a [f64; 4]>) -> Self {
        Self::from_lane(it.next().unwrap_or(&[f64::NAN; 4]))
    }
}

impl Elem for f64 {
    const DIM: usize = 0;
    type One = f64;
    fn from_lane(lane: &[f64; 4]) -> Self {
        lane[0]
    }
}

impl Elem for Vec2 {
    const DIM: usize = 2;
    type One = (f64, f64);
    fn from_lane(lane: &[f64; 4]) -> Self {
        Vec2::new(lane[0], lane[1])
    }
}

impl Elem for Vec3 {
    const DIM: usize = 3;
    type One = (f64, f64, f64);
    fn from_lane(lane: &[f64; 4]) -> Self {
        Vec3::new(lane[0], lane[1], lane[2])
    }
}

impl Elem for nalgebra::Vector4<f64> {
    const DIM: usize = 4;
    type One = (f64, f64, f64, f64);
    fn from_lane(lane: &[f64; 4]) -> Self {
        nalgebra::Vector4::from(*lane)
    }
}

/// An argument that is not broadcast (one value per call, e.g. the BoS of
/// the stability functions), converted with its parameter's name.
pub(crate) trait Fixed {
    /// The core value.
    type Value;
    /// The type Python passes, for the stub.
    type Stub;
    /// The core value of the argument `name`.
    fn value(&self, name: &str) -> PyResult<Self::Value>;
}

impl Fixed for PyRef<'_, crate::polygon::PyConvexPolygon> {
    type Value = balance_core::math::ConvexPolygon;
    type Stub = crate::polygon::PyConvexPolygon;
    fn value(&self, _name: &str) -> PyResult<Self::Value> {
        Ok(self.0)
    }
}

/// The Python value of a broadcast of the core function's results `O`
/// ([`map`]): its stub type is `O::One | O::Many`.
pub(crate) struct Broadcast<'py, O>(Bound<'py, PyAny>, std::marker::PhantomData<fn() -> O>);

impl<'py, O> Broadcast<'py, O> {
    /// A value that [`map`] (or a broadcast output's attribute) built.
    pub(crate) fn new(value: Bound<'py, PyAny>) -> Self {
        Broadcast(value, std::marker::PhantomData)
    }
}

crate::conv::holds_object!(Broadcast);

/// One broadcast argument of a vectorized binding.
pub(crate) struct Arg<'py> {
    name: &'static str,
    value: Value<'py>,
    /// Length of the vector per element (0: a scalar per element).
    core: usize,
}

enum Value<'py> {
    /// A Python int or float (no numpy conversion).
    Scalar(f64),
    /// Anything `numpy.asarray` accepts.
    Array(Array<'py>),
}

/// A scalar per element: a Python number or an array of any shape.
pub(crate) fn scalar<'py>(name: &'static str, obj: &Bound<'py, PyAny>) -> PyResult<Arg<'py>> {
    let value = if obj.is_instance_of::<PyFloat>()
        || (obj.is_instance_of::<PyInt>() && !obj.is_instance_of::<PyBool>())
    {
        Value::Scalar(obj.extract()?)
    } else {
        Value::Array(conv::array(name, obj)?)
    };
    Ok(Arg {
        name,
        value,
        core: 0,
    })
}

/// A vector of length `d` per element: an array of shape `(d,)` or
/// `(..., d)`.
pub(crate) fn vector<'py>(
    name: &'static str,
    obj: &Bound<'py, PyAny>,
    d: usize,
) -> PyResult<Arg<'py>> {
    let a = conv::array(name, obj)?;
    if d > 4 || a.shape().last() != Some(&d) {
        return Err(conv::bad_shape(
            name,
            &format!("({d},) or (..., {d})"),
            a.shape(),
        ));
    }
    Ok(Arg {
        name,
        value: Value::Array(a),
        core: d,
    })
}

impl<'py> Arg<'py> {
    /// The argument `name` with elements of kind `E` ([`scalar`] or
    /// [`vector`]).
    pub(crate) fn of<E: Elem>(name: &'static str, obj: &Bound<'py, PyAny>) -> PyResult<Self> {
        if E::DIM == 0 {
            scalar(name, obj)
        } else {
            vector(name, obj, E::DIM)
        }
    }

    /// The element shape (without the vector axis).
    fn shape(&self) -> &[usize] {
        match &self.value {
            Value::Scalar(_) => &[],
            Value::Array(a) => {
                let s = a.shape();
                s.get(..s.len() - usize::from(self.core > 0)).unwrap_or(&[])
            }
        }
    }
}

/// numpy's broadcast of the element shapes of `args`.
fn broadcast_shape(args: &[Arg<'_>]) -> PyResult<Vec<usize>> {
    let ndim = args.iter().map(|a| a.shape().len()).max().unwrap_or(0);
    let mut out = vec![1usize; ndim];
    let mut from: Vec<Option<usize>> = vec![None; ndim];
    for (k, a) in args.iter().enumerate() {
        let s = a.shape();
        for (j, &n) in s.iter().enumerate() {
            let o = ndim - s.len() + j;
            if n == 1 {
                continue;
            }
            match (out[o], from[o]) {
                (1, _) => {
                    out[o] = n;
                    from[o] = Some(k);
                }
                (m, Some(i)) if m != n => {
                    let other = &args[i];
                    return Err(PyValueError::new_err(format!(
                        "{}, {}: shapes {} and {} do not broadcast",
                        other.name,
                        a.name,
                        conv::shape_str(other.shape()),
                        conv::shape_str(s)
                    )));
                }
                _ => {}
            }
        }
    }
    Ok(out)
}

/// The values of one element: scalar `k` is `s(k)`, vector `k` is
/// `vn::<D>(k)` (at most 4 components); in order, [`Elems::iter`].
pub(crate) struct Elems<const K: usize>([[f64; 4]; K]);

impl<const K: usize> Elems<K> {
    /// The arguments in order, for [`Elem::take`].
    pub(crate) fn iter(&self) -> std::slice::Iter<'_, [f64; 4]> {
        self.0.iter()
    }

    /// Scalar argument `k`.
    #[inline]
    pub(crate) fn s(&self, k: usize) -> f64 {
        self.0.get(k).map_or(f64::NAN, |e| e[0])
    }

    /// `D`-vector argument `k` (`D <= 4`).
    #[inline]
    pub(crate) fn vn<const D: usize>(&self, k: usize) -> nalgebra::SVector<f64, D> {
        self.0
            .get(k)
            .map_or(nalgebra::SVector::repeat(f64::NAN), |e| {
                nalgebra::SVector::from_fn(|i, _| e.get(i).copied().unwrap_or(f64::NAN))
            })
    }
}

/// A result type of a vectorized core function: how one value becomes a
/// Python object, and how the values of all elements become arrays.
pub(crate) trait Out: Sized {
    /// The Python type of a single result, for the stub.
    type One;
    /// The Python type of the results of a broadcast, for the stub.
    type Many;
    /// Collects the values of the elements.
    type Acc;
    /// An empty accumulator for `n` elements.
    fn acc(n: usize) -> Self::Acc;
    /// Appends one element's value.
    fn push(&self, acc: &mut Self::Acc);
    /// The Python value of a single (unbroadcast) result.
    fn one<'py>(self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>>;
    /// The Python value of all elements, for the broadcast `shape`.
    fn many<'py>(acc: Self::Acc, py: Python<'py>, shape: &[usize]) -> PyResult<Bound<'py, PyAny>>;
}

/// An array of `shape` (plus `extra` as a last axis if nonzero) from `data`.
pub(crate) fn array_of<'py, T: numpy::Element>(
    py: Python<'py>,
    data: Vec<T>,
    shape: &[usize],
    extra: usize,
) -> PyResult<Bound<'py, PyAny>> {
    let mut s = shape.to_vec();
    if extra > 0 {
        s.push(extra);
    }
    let a = ArrayD::from_shape_vec(IxDyn(&s), data)
        .map_err(|e| PyValueError::new_err(format!("output shape: {e}")))?;
    Ok(a.into_pyarray(py).into_any())
}

impl Out for f64 {
    type One = f64;
    type Many = numpy::PyArrayDyn<f64>;
    type Acc = Vec<f64>;
    fn acc(n: usize) -> Vec<f64> {
        Vec::with_capacity(n)
    }
    fn push(&self, acc: &mut Vec<f64>) {
        acc.push(*self);
    }
    fn one<'py>(self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        Ok(PyFloat::new(py, self).into_any())
    }
    fn many<'py>(acc: Vec<f64>, py: Python<'py>, shape: &[usize]) -> PyResult<Bound<'py, PyAny>> {
        array_of(py, acc, shape, 0)
    }
}

impl Out for bool {
    type One = bool;
    type Many = conv::stub_types::BoolArray;
    type Acc = Vec<bool>;
    fn acc(n: usize) -> Vec<bool> {
        Vec::with_capacity(n)
    }
    fn push(&self, acc: &mut Vec<bool>) {
        acc.push(*self);
    }
    fn one<'py>(self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        Ok(PyBool::new(py, self).to_owned().into_any())
    }
    fn many<'py>(acc: Vec<bool>, py: Python<'py>, shape: &[usize]) -> PyResult<Bound<'py, PyAny>> {
        array_of(py, acc, shape, 0)
    }
}

impl<const D: usize> Out for nalgebra::SVector<f64, D> {
    type One = numpy::PyArrayDyn<f64>;
    type Many = numpy::PyArrayDyn<f64>;
    type Acc = Vec<f64>;
    fn acc(n: usize) -> Vec<f64> {
        Vec::with_capacity(n * D)
    }
    fn push(&self, acc: &mut Vec<f64>) {
        acc.extend_from_slice(self.as_slice());
    }
    fn one<'py>(self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        Ok(numpy::PyArray1::from_slice(py, self.as_slice()).into_any())
    }
    fn many<'py>(acc: Vec<f64>, py: Python<'py>, shape: &[usize]) -> PyResult<Bound<'py, PyAny>> {
        array_of(py, acc, shape, D)
    }
}

impl<A: Out, B: Out> Out for (A, B) {
    type One = (A::One, B::One);
    type Many = (A::Many, B::Many);
    type Acc = (A::Acc, B::Acc);
    fn acc(n: usize) -> Self::Acc {
        (A::acc(n), B::acc(n))
    }
    fn push(&self, acc: &mut Self::Acc) {
        self.0.push(&mut acc.0);
        self.1.push(&mut acc.1);
    }
    fn one<'py>(self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let items = [self.0.one(py)?, self.1.one(py)?];
        Ok(PyTuple::new(py, items)?.into_any())
    }
    fn many<'py>(acc: Self::Acc, py: Python<'py>, shape: &[usize]) -> PyResult<Bound<'py, PyAny>> {
        let items = [A::many(acc.0, py, shape)?, B::many(acc.1, py, shape)?];
        Ok(PyTuple::new(py, items)?.into_any())
    }
}

/// One column of a batched output struct: `get` of every item, as the
/// array [`Out::many`] builds for its type.
pub(crate) fn column<'py, S, T: Out>(
    py: Python<'py>,
    items: &[S],
    shape: &[usize],
    get: impl Fn(&S) -> T,
) -> PyResult<Bound<'py, PyAny>> {
    let mut acc = T::acc(items.len());
    for s in items {
        get(s).push(&mut acc);
    }
    T::many(acc, py, shape)
}

/// The attributes of a batched output object: a dict of its columns.
pub(crate) fn columns<'py>(
    py: Python<'py>,
    cols: impl IntoIterator<Item = (&'static str, PyResult<Bound<'py, PyAny>>)>,
) -> PyResult<Py<PyDict>> {
    let d = PyDict::new(py);
    for (k, v) in cols {
        pyo3::types::PyDictMethods::set_item(&d, k, v?)?;
    }
    Ok(d.unbind())
}

/// The index of element `i` of `shape` (C order), e.g. `(1, 2)`.
fn index_str(shape: &[usize], mut i: usize) -> String {
    let mut idx = vec![0usize; shape.len()];
    for (slot, &n) in idx.iter_mut().zip(shape).rev() {
        if n > 0 {
            *slot = i % n;
            i /= n;
        }
    }
    conv::shape_str(&idx)
}

/// Calls `f` once per element of the broadcast of `args` and returns the
/// results as described in the module docs.
pub(crate) fn map<'py, const K: usize, O: Out>(
    py: Python<'py>,
    args: [Arg<'py>; K],
    f: impl FnMut(&Elems<K>) -> balance_core::Result<O>,
) -> PyResult<Broadcast<'py, O>> {
    map_any(py, args, f).map(Broadcast::new)
}

fn map_any<'py, const K: usize, O: Out>(
    py: Python<'py>,
    args: [Arg<'py>; K],
    mut f: impl FnMut(&Elems<K>) -> balance_core::Result<O>,
) -> PyResult<Bound<'py, PyAny>> {
    let shape = broadcast_shape(&args)?;
    let views: Vec<Option<ArrayViewD<'_, f64>>> = args
        .iter()
        .map(|a| match &a.value {
            Value::Scalar(_) => None,
            Value::Array(arr) => Some(arr.as_array()),
        })
        .collect();
    let single = shape.is_empty();
    let n: usize = shape.iter().product();
    // The arguments broadcast to the full shape (plus their vector axis).
    let mut full = Vec::with_capacity(K);
    for (a, v) in args.iter().zip(&views) {
        let b = match v {
            None => None,
            Some(v) => {
                let mut s = shape.clone();
                if a.core > 0 {
                    s.push(a.core);
                }
                Some(v.broadcast(IxDyn(&s)).ok_or_else(|| {
                    PyValueError::new_err(format!("{}: cannot broadcast", a.name))
                })?)
            }
        };
        full.push(b);
    }
    let mut iters: Vec<Box<dyn Iterator<Item = [f64; 4]> + '_>> = Vec::with_capacity(K);
    for (a, b) in args.iter().zip(&full) {
        let it: Box<dyn Iterator<Item = [f64; 4]> + '_> = match (&a.value, b) {
            (Value::Scalar(x), _) => Box::new(std::iter::repeat([*x, 0.0, 0.0, 0.0])),
            (_, Some(b)) if a.core == 0 => Box::new(b.iter().map(|&x| [x, 0.0, 0.0, 0.0])),
            (_, Some(b)) => Box::new(b.lanes(Axis(b.ndim() - 1)).into_iter().map(|l| {
                let mut e = [0.0; 4];
                for (o, x) in e.iter_mut().zip(l.iter()) {
                    *o = *x;
                }
                e
            })),
            (_, None) => Box::new(std::iter::repeat([f64::NAN; 4])),
        };
        iters.push(it);
    }
    let mut next = || {
        Elems(std::array::from_fn(|k| {
            iters
                .get_mut(k)
                .and_then(|it| it.next())
                .unwrap_or([f64::NAN; 4])
        }))
    };
    if single {
        return f(&next()).map_err(conv::err)?.one(py);
    }
    let mut acc = O::acc(n);
    for i in 0..n {
        let o = f(&next()).map_err(|e: Error| {
            conv::err_with(e, &format!(" (at index {})", index_str(&shape, i)))
        })?;
        o.push(&mut acc);
    }
    O::many(acc, py, &shape)
}

/// Defines broadcasting Python functions, each from the core call on one
/// element: `fn name[fixed: Kind](a: f64, r: Vec2; g: f64 = GRAVITY) -> Out
/// = body;`. The arguments in parentheses are broadcast ([`Elem`]: `f64`,
/// `Vec2`, `Vec3`) and bound to one element's values in `body` (an
/// expression of type `balance_core::Result<Out>`); the optional argument
/// in brackets is one value per call ([`Fixed`]), the optional one after
/// `;` a keyword-only float with a default. The stub gets two overloads:
/// one element (floats and tuples) to one result, array-likes to
/// `Out::One | Out::Many`.
macro_rules! functions {
    ($(
        $(#[doc = $d:literal])*
        fn $name:ident $([$fx:ident: $fk:ty])? ($($a:ident: $k:ty),+ $(; $kw:ident: $kwt:ty = $kwd:expr)?) -> $o:ty = $body:expr;
    )*) => {$(
        $(#[doc = $d])*
        #[pyo3::pyfunction]
        #[pyo3(signature = ($($fx,)? $($a),+ $(, *, $kw = $kwd)?))]
        #[allow(clippy::too_many_arguments)]
        fn $name<'py>(
            py: pyo3::Python<'py>,
            $($fx: $fk,)?
            $($a: $crate::conv::ArrayLike<'py>,)+
            $($kw: $kwt,)?
        ) -> pyo3::PyResult<$crate::broadcast::Broadcast<'py, $o>> {
            $(let $fx = $crate::broadcast::Fixed::value(&$fx, stringify!($fx))?;)?
            let args = [$($crate::broadcast::Arg::of::<$k>(stringify!($a), &$a)?),+];
            $crate::broadcast::map(py, args, |e| {
                let mut it = e.iter();
                $(let $a: $k = $crate::broadcast::Elem::take(&mut it);)+
                $body
            })
        }

        #[cfg(feature = "stub-gen")]
        $crate::stub::broadcast_overloads! {
            $name, concat!($($d, "\n"),*), $o,
            [$($fx: $fk)?], [$($a: $k),+], [$($kw: $kwt = $kwd)?]
        }
    )*};
}
pub(crate) use functions;

/// A `#[pymethods]` block with two optional sections before the other
/// methods: `getters { name: Type = |s| expr; ... }`, read-only attributes
/// computed from `s` (the object) with their doc comments, and
/// `broadcast { ... }`, broadcasting methods defined like [`functions`]
/// defines functions: `fn name(&self, a: f64, r: Vec2) -> Out = body;` (any
/// receiver; `body` may use `self`). The other methods follow as written.
macro_rules! py_methods {
    (
        impl $ty:ty {
            getters {$(
                $(#[doc = $gd:literal])*
                $g:ident: $gt:ty = |$s:ident| $ge:expr;
            )*}
            broadcast {$(
                $(#[doc = $d:literal])*
                fn $m:ident(& $($recv:ident)+ $(, $a:ident: $k:ty)+ $(,)?) -> $o:ty = $body:expr;
            )*}
            $($methods:tt)*
        }
    ) => {
        #[cfg_attr(feature = "stub-gen", $crate::gen_stub_pymethods)]
        #[pyo3::pymethods]
        impl $ty {
            $(
                $(#[doc = $gd])*
                #[getter]
                fn $g(&self) -> $gt {
                    let $s = self;
                    $ge
                }
            )*
            $(
                $(#[doc = $d])*
                #[allow(clippy::too_many_arguments)]
                fn $m<'py>(
                    & $($recv)+,
                    py: pyo3::Python<'py>,
                    $($a: $crate::conv::ArrayLike<'py>),+
                ) -> pyo3::PyResult<$crate::broadcast::Broadcast<'py, $o>> {
                    let args = [$($crate::broadcast::Arg::of::<$k>(stringify!($a), &$a)?),+];
                    $crate::broadcast::map(py, args, |e| {
                        let mut it = e.iter();
                        $(let $a: $k = $crate::broadcast::Elem::take(&mut it);)+
                        $body
                    })
                }
            )*
            $($methods)*
        }
    };
    (impl $ty:ty { getters { $($g:tt)* } $($methods:tt)* }) => {
        $crate::broadcast::py_methods! { impl $ty { getters { $($g)* } broadcast {} $($methods)* } }
    };
    (impl $ty:ty { broadcast { $($b:tt)* } $($methods:tt)* }) => {
        $crate::broadcast::py_methods! { impl $ty { getters {} broadcast { $($b)* } $($methods)* } }
    };
    (impl $ty:ty { $($methods:tt)* }) => {
        $crate::broadcast::py_methods! { impl $ty { getters {} broadcast {} $($methods)* } }
    };
}
pub(crate) use py_methods;
