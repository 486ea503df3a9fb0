//! Stabilizer `cmp` (see [`crate::stabilizer`]).
