//! Stabilizer `tpcc` (see [`crate::stabilizer`]).
