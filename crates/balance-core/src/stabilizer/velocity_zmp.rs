//! Stabilizer `velocity_zmp` (see [`crate::stabilizer`]).
