//! Stabilizer `moa_regulator` (see [`crate::stabilizer`]).
