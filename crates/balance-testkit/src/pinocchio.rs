//! The Pinocchio reference values of the dynamics cross-check
//! (`tests/model_pinocchio.rs`): written by `benches/pinocchio_compare.py`
//! to `$BALANCE_PINOCCHIO_REFERENCE` (default `pinocchio_reference.json`
//! under `CARGO_TARGET_DIR`, else `target/`); `scripts/test` installs `pin`
//! into its virtual environment and writes the file before the Rust tests.

use std::path::PathBuf;

use serde_json::Value;

/// Where the reference is read from.
pub fn reference_path() -> PathBuf {
    if let Ok(p) = std::env::var("BALANCE_PINOCCHIO_REFERENCE") {
        return p.into();
    }
    let target = std::env::var("CARGO_TARGET_DIR").unwrap_or_else(|_| "target".into());
    PathBuf::from(target).join("pinocchio_reference.json")
}

/// The reference document, or `None` (and a loud message that nothing is
/// compared) when it is missing and `BALANCE_SKIP_PINOCCHIO=1`.
///
/// # Panics
/// When the file is missing and the skip is not asked for (with the
/// instructions), or is not JSON.
pub fn reference() -> Option<Value> {
    let path = reference_path();
    let Ok(text) = std::fs::read_to_string(&path) else {
        return crate::skip_or_fail(
            "BALANCE_SKIP_PINOCCHIO",
            &format!(
                "the Pinocchio cross-check: no reference at {}",
                path.display()
            ),
            &format!(
                "no Pinocchio reference at {}: run benches/pinocchio_compare.py (scripts/test does)",
                path.display()
            ),
        );
    };
    Some(serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display())))
}

/// A JSON array of numbers.
pub fn vector(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("an array")
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect()
}

/// A JSON array of rows of numbers.
pub fn matrix(v: &Value) -> Vec<Vec<f64>> {
    v.as_array().expect("an array").iter().map(vector).collect()
}
