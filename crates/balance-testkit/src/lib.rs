//! Test support of the humanoid-balance workspace, shared by the integration
//! tests (`tests/`), the criterion benches (`benches/`) and the examples
//! (`examples/`) of the root package. Not published; nothing here is part of
//! the library's interface.
//!
//! - [`counting`]: a counting global allocator, for the tests that prove a
//!   per-tick call allocates nothing (`tests/alloc`);
//! - [`random`]: the one seeded random stream (xoshiro256++);
//! - [`urdf`]: small hand-written URDFs with known dynamics;
//! - [`robots`]: the bundled HOAP-2-like robot in its two-foot stance, the
//!   external humanoids of example-robot-data (`BALANCE_TEST_ROBOTS`) and
//!   the model lists the dynamics identities run over;
//! - [`dynamics`]: `q (+) v dt` and the largest difference, for finite
//!   differences;
//! - [`pinocchio`]: the Pinocchio reference values of the dynamics
//!   cross-check;
//! - [`contacts`]: HOAP-2 foot contacts and contact sets;
//! - [`wrench_qp`]: the two-foot contact-wrench problem (5.180), its 1 kHz
//!   sequences, random feasible problems and the checks between the dense
//!   and the clarabel backends;
//! - [`timing`]: quantiles and one-line timing summaries of the benches and
//!   examples.
//!
//! Everything here panics on failure: it builds fixtures for tests.

pub mod contacts;
pub mod counting;
pub mod dynamics;
pub mod pinocchio;
pub mod random;
pub mod robots;
pub mod timing;
pub mod urdf;
pub mod wrench_qp;

pub use counting::{CountingAlloc, allocations_in};
pub use random::Rng;

/// What a test does when an external input (robot URDFs, reference values)
/// is missing: `None`, after a loud message that `skipping` is skipped, if
/// the environment variable `skip_var` is `1`.
///
/// # Panics
/// Otherwise, with `missing` (which says how to get the input).
fn skip_or_fail<T>(skip_var: &str, skipping: &str, missing: &str) -> Option<T> {
    if std::env::var(skip_var).as_deref() == Ok("1") {
        eprintln!("!!!!! SKIPPING {skipping} ({skip_var}=1) !!!!!");
        return None;
    }
    panic!("{missing} (or set {skip_var}=1 to skip)");
}
