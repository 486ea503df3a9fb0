//! Python bindings of `balance-core` and `balance-sim`, compiled as
//! `humanoid_balance._native` (built by maturin, see the root
//! `pyproject.toml`). Thin wrappers only: every capability lives in the Rust
//! crates; this crate converts numpy arrays and maps errors (see [`conv`]).

use pyo3::prelude::*;

mod contact;
mod conv;
mod crb;
mod jointtorque;
mod linear;
mod moa;
mod multibody;
mod optimize;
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
     would be exceeded; the attribute `kind` says which (\"infeasible\", \
     \"not_converged\", \"singular\", \"capacity_exceeded\", \"other\"). Bad \
     arguments raise ValueError/TypeError instead."
);

/// The compiled module `humanoid_balance._native`.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("BalanceError", py.get_type::<BalanceError>())?;
    m.add("GRAVITY", balance_core::GRAVITY)?;
    m.add("MAX_VERTICES", balance_core::math::MAX_VERTICES)?;
    m.add_class::<polygon::PyConvexPolygon>()?;
    stability::register(m)?;
    stabilizers::register(m)?;
    zmp::register(m)?;
    moa::register(m)?;
    linear::register(m)?;
    sim::register(m)?;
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
