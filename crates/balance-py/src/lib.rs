//! Python bindings of `balance-core` and `balance-sim`, compiled as
//! `humanoid_balance._native` (built by maturin, see the root
//! `pyproject.toml`). Thin wrappers only: every capability lives in the Rust
//! crates; this crate converts numpy arrays and maps errors (see the `conv` module).
//!
//! The stub `python/humanoid_balance/_native.pyi` is generated from these
//! bindings (their types and doc comments) with
//! `cargo run -p balance-py --features stub-gen --bin stub_gen`; see the
//! `stub` module (built only with the feature `stub-gen`).

// inventory 0.3 (behind pyo3-stub-gen's registrations) tests
// `target_os = "qnx"`, which this rustc does not list.
#![cfg_attr(feature = "stub-gen", allow(unexpected_cfgs))]

use pyo3::prelude::*;

mod broadcast;
mod contact;
mod conv;
mod crb;
mod jointtorque;
mod linear;
mod moa;
mod multibody;
mod optimize;
mod phase;
mod polygon;
mod push_recovery;
mod robot;
mod sim;
mod stability;
mod stabilizers;
mod velocity;
mod wholebody;
mod zmp;

#[cfg(feature = "stub-gen")]
pub mod stub;
#[cfg(feature = "stub-gen")]
use pyo3_stub_gen::derive::{
    gen_stub_pyclass, gen_stub_pyclass_enum, gen_stub_pyfunction, gen_stub_pymethods,
};

/// Defines the exception classes `$name($base)` with the class attribute
/// `kind`, their registration on the module ([`add_exceptions`]) and their
/// stub classes.
macro_rules! exceptions {
    ($($name:ident($base:ty) kind $kind:literal: $doc:literal;)*) => {
        $(
            pyo3::create_exception!(humanoid_balance, $name, $base, $doc);
            #[cfg(feature = "stub-gen")]
            stub::exception!($name, $base, $doc);
        )*

        /// The exception classes, registered on the module with the class
        /// attribute `kind` (so every instance has it).
        fn add_exceptions(m: &Bound<'_, PyModule>) -> PyResult<()> {
            let py = m.py();
            $(
                let ty = py.get_type::<$name>();
                ty.setattr("kind", $kind)?;
                m.add(stringify!($name), ty)?;
            )*
            Ok(())
        }
    };
}

exceptions! {
    BalanceError(pyo3::exceptions::PyException) kind "other":
        "A domain error of the balance core: a problem is infeasible, an \
         iteration did not converge, a matrix is singular or a fixed capacity \
         would be exceeded. Each has its subclass (InfeasibleError, \
         NotConvergedError, SingularError, CapacityError), so `except \
         InfeasibleError` catches one kind and `except BalanceError` all; the \
         attribute `kind` names it (\"infeasible\", \"not_converged\", \
         \"singular\", \"capacity_exceeded\"; \"other\" for a BalanceError \
         of none of these). Bad arguments raise ValueError/TypeError instead.";
    InfeasibleError(BalanceError) kind "infeasible":
        "A problem has no solution (kind \"infeasible\"): e.g. a QP or LP whose \
         constraints cannot all hold, a distribution without an active contact, a \
         stabilizer asked for a pulling contact force.";
    NotConvergedError(BalanceError) kind "not_converged":
        "An iteration stopped at its bound without converging (kind \
         \"not_converged\"): e.g. an MOA-set construction (section 5.7) that \
         did not reach O_l = O_{l+1} within max_iterations blocks, or a QP that \
         hit its iteration limit.";
    SingularError(BalanceError) kind "singular":
        "A matrix that must be inverted is singular or numerically so (kind \
         \"singular\"): e.g. an uncontrollable pair in pole placement, a \
         rank-deficient contact map or mass matrix.";
    CapacityError(BalanceError) kind "capacity_exceeded":
        "A fixed capacity of the core would be exceeded (kind \
         \"capacity_exceeded\"): e.g. more MOA-set rows than MAX_MOA_ROWS, a \
         derived polygon with more than MAX_VERTICES vertices, too many contacts.";
}

/// Registers `constants: NAME: Type = value, ...; classes: A, B; functions:
/// f, g;` on the module `m` (each group optional); the constants also get
/// their stub declaration `NAME: <Type>`.
macro_rules! add {
    (
        $m:ident;
        $(constants: $($k:ident: $kt:ty = $kv:expr),+;)?
        $(classes: $($c:ty),+;)?
        $(functions: $($f:ident),+;)?
    ) => {{
        $($(
            $m.add(stringify!($k), $kv)?;
            #[cfg(feature = "stub-gen")]
            pyo3_stub_gen::module_variable!("humanoid_balance._native", stringify!($k), $kt);
        )+)?
        $($($m.add_class::<$c>()?;)+)?
        $($($m.add_function(pyo3::wrap_pyfunction!($f, $m)?)?;)+)?
    }};
}
pub(crate) use add;

/// The compiled module `humanoid_balance._native`.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    add_exceptions(m)?;
    add!(m;
        constants: __version__: String = env!("CARGO_PKG_VERSION"), GRAVITY: f64 = balance_core::GRAVITY,
            MAX_VERTICES: usize = balance_core::math::MAX_VERTICES;
        classes: polygon::PyConvexPolygon;
    );
    stability::register(m)?;
    stabilizers::register(m)?;
    zmp::register(m)?;
    moa::register(m)?;
    linear::register(m)?;
    sim::register(m)?;
    phase::register(m)?;
    robot::register(m)?;
    contact::register(m)?;
    optimize::register(m)?;
    jointtorque::register(m)?;
    multibody::register(m)?;
    crb::register(m)?;
    wholebody::register(m)?;
    velocity::register(m)?;
    push_recovery::register(m)?;
    Ok(())
}
