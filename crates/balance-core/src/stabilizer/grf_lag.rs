//! Stabilizer `grf_lag` (see [`crate::stabilizer`]).
