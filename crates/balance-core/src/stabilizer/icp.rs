//! Stabilizer `icp` (see [`crate::stabilizer`]).
