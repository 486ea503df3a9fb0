//! Stabilizer `best_com_zmp` (see [`crate::stabilizer`]).
