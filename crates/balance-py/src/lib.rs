//! Python bindings of `balance-core` and `balance-sim`, compiled as
//! `humanoid_balance._native` (built by maturin, see the root
//! `pyproject.toml`). Thin wrappers only: every capability lives in the Rust
//! crates; this crate converts numpy arrays and maps errors (see the `conv` module).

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
mod wholebody;
mod zmp;

pyo3::create_exception!(
    humanoid_balance,
    BalanceError,
    pyo3::exceptions::PyException,
    "A domain error of the balance core: a problem is infeasible, an \
     iteration did not converge, a matrix is singular or a fixed capacity \
     would be exceeded. Each has its subclass (InfeasibleError, \
     NotConvergedError, SingularError, CapacityError), so `except \
     InfeasibleError` catches one kind and `except BalanceError` all; the \
     attribute `kind` names it (\"infeasible\", \"not_converged\", \
     \"singular\", \"capacity_exceeded\"; \"other\" for a BalanceError \
     of none of these). Bad arguments raise ValueError/TypeError instead."
);

pyo3::create_exception!(
    humanoid_balance,
    InfeasibleError,
    BalanceError,
    "A problem has no solution (kind \"infeasible\"): e.g. a QP or LP whose \
     constraints cannot all hold, a distribution without an active contact, a \
     stabilizer asked for a pulling contact force."
);

pyo3::create_exception!(
    humanoid_balance,
    NotConvergedError,
    BalanceError,
    "An iteration stopped at its bound without converging (kind \
     \"not_converged\"): e.g. an MOA-set construction (section 5.7) that \
     did not reach O_l = O_{l+1} within max_iterations blocks, or a QP that \
     hit its iteration limit."
);

pyo3::create_exception!(
    humanoid_balance,
    SingularError,
    BalanceError,
    "A matrix that must be inverted is singular or numerically so (kind \
     \"singular\"): e.g. an uncontrollable pair in pole placement, a \
     rank-deficient contact map or mass matrix."
);

pyo3::create_exception!(
    humanoid_balance,
    CapacityError,
    BalanceError,
    "A fixed capacity of the core would be exceeded (kind \
     \"capacity_exceeded\"): e.g. more MOA-set rows than MAX_MOA_ROWS, a \
     derived polygon with more than MAX_VERTICES vertices, too many contacts."
);

/// The exception classes with their `kind`, registered on the module and
/// given the class attribute `kind` (so every instance has it).
fn add_exceptions(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    let classes = [
        ("BalanceError", py.get_type::<BalanceError>(), "other"),
        (
            "InfeasibleError",
            py.get_type::<InfeasibleError>(),
            "infeasible",
        ),
        (
            "NotConvergedError",
            py.get_type::<NotConvergedError>(),
            "not_converged",
        ),
        ("SingularError", py.get_type::<SingularError>(), "singular"),
        (
            "CapacityError",
            py.get_type::<CapacityError>(),
            "capacity_exceeded",
        ),
    ];
    for (name, ty, kind) in classes {
        ty.setattr("kind", kind)?;
        m.add(name, ty)?;
    }
    Ok(())
}

/// The compiled module `humanoid_balance._native`.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    add_exceptions(m)?;
    m.add("GRAVITY", balance_core::GRAVITY)?;
    m.add("MAX_VERTICES", balance_core::math::MAX_VERTICES)?;
    m.add_class::<polygon::PyConvexPolygon>()?;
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
    push_recovery::register(m)?;
    Ok(())
}
