//! Stabilizer `zmp_manipulation` (see [`crate::stabilizer`]).
