//! Mathematical building blocks: convex polygons as `B r <= c` (4.32),
//! fixed-size linear-system helpers (pole placement, discretization) and a
//! small dense LP used by the MOA-set construction of section 5.7.
//!
//! Everything here is fixed-size, allocation-free and `no_std`.

#[cfg(feature = "alloc")]
pub(crate) mod dense;
pub mod discrete;
pub mod float;
pub mod linear;
pub mod lp;
mod polygon;
pub mod spatial;

pub use polygon::{ConvexPolygon, MAX_VERTICES};
