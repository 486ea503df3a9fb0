//! Stabilizer `dcm` (see [`crate::stabilizer`]).
