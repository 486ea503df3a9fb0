//! The stub `python/humanoid_balance/_native.pyi`, generated from the
//! bindings (feature `stub-gen`): the classes, methods and functions carry
//! `pyo3-stub-gen` attributes (through `cfg_attr`, so the extension module
//! that maturin builds has none of this), their doc comments become the
//! stub's docstrings, and the types of their Rust signatures its
//! annotations. Where a Rust type does not say what Python sees (an
//! array-like argument, a broadcast result, a converted core value), the
//! binding uses a type that does: `conv::ArrayLike`,
//! `broadcast::Broadcast`, `conv::Typed`; their stub
//! types are defined here.
//!
//! Regenerate the stub after changing a binding:
//!
//! ```text
//! cargo run -p balance-py --features stub-gen --bin stub_gen
//! ```
//!
//! With `--check` the generator only compares and exits with status 1 if
//! the committed stub is not what it would write (the pytest suite runs
//! that check).

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use pyo3_stub_gen::{PyStubType, TypeInfo};

use crate::broadcast::{Broadcast, Out};
use crate::conv::stub_types::{
    BoolArray, Callable, ComplexTuple, ControllerArg, ConvergedTest, Frame, Frames, IntervalLike,
    MoaBos, PhaseLaw,
};
use crate::conv::{ArrayLike, Converted, Obj, PyPole, ToPy, Typed};

/// The compiled module, whose stub this is.
const MODULE: &str = "humanoid_balance._native";

/// The type `name`, which needs the modules `imports`.
fn named(name: &str, imports: &[&str]) -> TypeInfo {
    TypeInfo {
        name: name.to_owned(),
        source_module: None,
        import: imports.iter().map(|&m| m.into()).collect(),
        type_refs: HashMap::new(),
    }
}

/// `a | b`, or `a` if they are the same type.
fn union(a: TypeInfo, b: TypeInfo) -> TypeInfo {
    if a.name == b.name { a } else { a | b }
}

impl PyStubType for ArrayLike<'_> {
    fn type_output() -> TypeInfo {
        named("numpy.typing.ArrayLike", &["numpy.typing"])
    }
}

impl<T: ToPy> PyStubType for Typed<'_, T>
where
    T::Stub: PyStubType,
{
    fn type_output() -> TypeInfo {
        T::Stub::type_output()
    }
}

impl<O: Out> PyStubType for Broadcast<'_, O>
where
    O::One: PyStubType,
    O::Many: PyStubType,
{
    fn type_output() -> TypeInfo {
        union(O::One::type_output(), O::Many::type_output())
    }
}

impl<T> PyStubType for Converted<T> {
    fn type_output() -> TypeInfo {
        ArrayLike::type_output()
    }
}

impl<S: PyStubType> PyStubType for Obj<'_, S> {
    fn type_output() -> TypeInfo {
        S::type_output()
    }
}

impl PyStubType for MoaBos {
    fn type_output() -> TypeInfo {
        IntervalLike::type_output() | crate::polygon::PyConvexPolygon::type_output()
    }
}

impl PyStubType for PhaseLaw {
    fn type_output() -> TypeInfo {
        Callable::type_output() | crate::zmp::PyBestComZmp::type_output()
    }
}

impl PyStubType for ConvergedTest {
    fn type_output() -> TypeInfo {
        Callable::type_output() | f64::type_output()
    }
}

impl PyStubType for ControllerArg {
    fn type_output() -> TypeInfo {
        String::type_output() | Callable::type_output()
    }
}

impl PyStubType for Frame {
    fn type_output() -> TypeInfo {
        String::type_output() | usize::type_output()
    }
}

impl PyStubType for Frames {
    fn type_output() -> TypeInfo {
        let f = Frame::type_output();
        TypeInfo {
            name: format!("typing.Sequence[{}]", f.name),
            import: f.import.into_iter().chain(["typing".into()]).collect(),
            ..TypeInfo::any()
        }
    }
}

impl PyStubType for BoolArray {
    fn type_output() -> TypeInfo {
        named(
            "numpy.typing.NDArray[numpy.bool_]",
            &["numpy", "numpy.typing"],
        )
    }
}

impl PyStubType for ComplexTuple {
    fn type_output() -> TypeInfo {
        TypeInfo::builtin("tuple[builtins.complex, ...]")
    }
}

impl PyStubType for IntervalLike {
    fn type_output() -> TypeInfo {
        crate::stability::PyInterval::type_output() | <(f64, f64)>::type_output()
    }
}

impl PyStubType for crate::stability::IntervalArg<'_> {
    fn type_output() -> TypeInfo {
        IntervalLike::type_output()
    }
}

impl PyStubType for PyPole {
    fn type_output() -> TypeInfo {
        TypeInfo::builtin("complex")
    }
}

impl PyStubType for Callable {
    fn type_output() -> TypeInfo {
        named(
            "collections.abc.Callable[..., typing.Any]",
            &["collections.abc", "typing"],
        )
    }
}

/// The stub entries of a function defined by [`crate::broadcast::functions`]:
/// an overload for one element (floats, tuples for vectors) returning one
/// result, and one for array-likes returning `One | Many` of the output.
macro_rules! broadcast_overloads {
    (
        $name:ident, $doc:expr, $o:ty,
        [$($fx:ident: $fk:ty)?], [$($a:ident: $k:ty),+], [$($kw:ident: $kwt:ty = $kwd:expr)?]
    ) => {
        $crate::stub::broadcast_overloads!(@one $name, $doc, 0, $o,
            <<$o as $crate::broadcast::Out>::One as pyo3_stub_gen::PyStubType>::type_output,
            [$($fx: $fk)?], [$($a: <$k as $crate::broadcast::Elem>::One),+], [$($kw: $kwt = $kwd)?]);
        $crate::stub::broadcast_overloads!(@one $name, "", 1, $o,
            <$crate::broadcast::Broadcast<'static, $o> as pyo3_stub_gen::PyStubType>::type_output,
            [$($fx: $fk)?], [$($a: $crate::conv::ArrayLike<'static>),+], [$($kw: $kwt = $kwd)?]);
    };
    (
        @one $name:ident, $doc:expr, $index:expr, $o:ty, $ret:expr,
        [$($fx:ident: $fk:ty)?], [$($a:ident: $t:ty),+], [$($kw:ident: $kwt:ty = $kwd:expr)?]
    ) => {
        pyo3_stub_gen::inventory::submit! {
            pyo3_stub_gen::type_info::PyFunctionInfo {
                name: stringify!($name),
                parameters: &[
                    $(pyo3_stub_gen::type_info::ParameterInfo {
                        name: stringify!($fx),
                        kind: pyo3_stub_gen::type_info::ParameterKind::PositionalOrKeyword,
                        type_info: || <<$fk as $crate::broadcast::Fixed>::Stub as pyo3_stub_gen::PyStubType>::type_input(),
                        default: pyo3_stub_gen::type_info::ParameterDefault::None,
                    },)?
                    $(pyo3_stub_gen::type_info::ParameterInfo {
                        name: stringify!($a),
                        kind: pyo3_stub_gen::type_info::ParameterKind::PositionalOrKeyword,
                        type_info: <$t as pyo3_stub_gen::PyStubType>::type_input,
                        default: pyo3_stub_gen::type_info::ParameterDefault::None,
                    },)+
                    $(pyo3_stub_gen::type_info::ParameterInfo {
                        name: stringify!($kw),
                        kind: pyo3_stub_gen::type_info::ParameterKind::KeywordOnly,
                        type_info: <$kwt as pyo3_stub_gen::PyStubType>::type_input,
                        default: pyo3_stub_gen::type_info::ParameterDefault::Expr {
                            // As the runtime signature shows it.
                            value: || "...".to_owned(),
                            source_module: None,
                        },
                    },)?
                ],
                r#return: $ret,
                doc: $doc,
                module: None,
                is_async: false,
                deprecated: None,
                type_ignored: None,
                is_overload: true,
                file: file!(),
                line: line!(),
                column: column!(),
                index: $index,
            }
        }
    };
}
pub(crate) use broadcast_overloads;

/// The stub class of an exception class `$name($base)` of the crate root
/// (see `exceptions!` there).
macro_rules! exception {
    ($name:ident, $base:ty, $doc:expr) => {
        impl pyo3_stub_gen::PyStubType for $name {
            fn type_output() -> pyo3_stub_gen::TypeInfo {
                pyo3_stub_gen::TypeInfo::unqualified(stringify!($name))
            }
        }

        pyo3_stub_gen::inventory::submit! {
            pyo3_stub_gen::type_info::PyClassInfo {
                struct_id: std::any::TypeId::of::<$name>,
                pyclass_name: stringify!($name),
                module: Some("humanoid_balance._native"),
                doc: $doc,
                getters: &[],
                setters: &[],
                bases: &[<$base as pyo3_stub_gen::PyStubType>::type_output],
                has_eq: false,
                has_ord: false,
                has_hash: false,
                has_str: false,
                subclass: true,
            }
        }
    };
}
pub(crate) use exception;

pyo3_stub_gen::inventory::submit! {
    pyo3_stub_gen::type_info::PyMethodsInfo {
        struct_id: std::any::TypeId::of::<crate::BalanceError>,
        attrs: &[pyo3_stub_gen::type_info::MemberInfo {
            name: "kind",
            r#type: <String as PyStubType>::type_output,
            doc: "The kind of failure: \"infeasible\", \"not_converged\", \"singular\", \
                  \"capacity_exceeded\" (the subclasses), \"other\".",
            default: None,
            deprecated: None,
        }],
        getters: &[],
        setters: &[],
        methods: &[],
        file: file!(),
        line: line!(),
        column: column!(),
    }
}

// `__version__` is in the module's `__all__` (pyo3 adds every name it
// registers), so it is in the stub's too.
pyo3_stub_gen::inventory::submit! {
    pyo3_stub_gen::type_info::ExportVerbatim {
        target_module: MODULE,
        name: "__version__",
    }
}

pyo3_stub_gen::module_doc!(
    "humanoid_balance._native",
    "Type stubs of the compiled module ``humanoid_balance._native``, generated from the Rust \
     bindings (``crates/balance-py``) by\n``cargo run -p balance-py --features stub-gen --bin \
     stub_gen``: do not edit. The public names are re-exported\nby ``humanoid_balance`` and \
     its submodules."
);

/// The generated stub text: the `_native` module of `info`, with two
/// normalizations. An overload pair whose results have the same type says
/// nothing the array-like signature does not: it becomes that one
/// signature (with the docstring). Lines carry no trailing white space.
fn render(info: &mut pyo3_stub_gen::StubInfo) -> Result<String, String> {
    let module = info
        .modules
        .get_mut(MODULE)
        .ok_or_else(|| format!("no module {MODULE} among the stub's modules"))?;
    for defs in module.function.values_mut() {
        if let [one, many] = defs.as_mut_slice() {
            if one.is_overload && many.is_overload && one.r#return.name == many.r#return.name {
                many.doc = one.doc;
                many.is_overload = false;
                defs.remove(0);
            }
        }
    }
    let text = module.format_with_config(false);
    let mut out = String::with_capacity(text.len());
    for line in text.lines() {
        out.push_str(line.trim_end());
        out.push('\n');
    }
    Ok(out)
}

/// The repository root (where `pyproject.toml` is).
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The generator: writes the stub, or with `--check` compares it.
pub fn main() -> ExitCode {
    let check = std::env::args().any(|a| a == "--check");
    let root = root();
    let stub_path = root.join("python/humanoid_balance/_native.pyi");
    let text = pyo3_stub_gen::StubInfo::from_pyproject_toml(root.join("pyproject.toml"))
        .map_err(|e| format!("{e:#}"))
        .and_then(|mut info| render(&mut info));
    let text = match text {
        Ok(t) => t,
        Err(e) => {
            eprintln!("stub_gen: {e}");
            return ExitCode::FAILURE;
        }
    };
    if check {
        let current = std::fs::read_to_string(&stub_path).unwrap_or_default();
        if current == text {
            return ExitCode::SUCCESS;
        }
        eprintln!(
            "stub_gen: {} is not what the bindings generate; regenerate it with\n    \
             cargo run -p balance-py --features stub-gen --bin stub_gen",
            stub_path.display()
        );
        return ExitCode::FAILURE;
    }
    match std::fs::write(&stub_path, text) {
        Ok(()) => {
            eprintln!("stub_gen: wrote {}", stub_path.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("stub_gen: {}: {e}", stub_path.display());
            ExitCode::FAILURE
        }
    }
}
