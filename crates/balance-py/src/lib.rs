//! Python bindings of `balance-core` and `balance-sim`, compiled as
//! `humanoid_balance._native` (built by maturin, see the root
//! `pyproject.toml`). Thin wrappers only: every capability lives in the Rust
//! crates; this crate converts numpy arrays and maps errors.

use pyo3::prelude::*;

/// The compiled module `humanoid_balance._native`.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
