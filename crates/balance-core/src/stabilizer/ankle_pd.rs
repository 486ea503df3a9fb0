//! Stabilizer `ankle_pd` (see [`crate::stabilizer`]).
