//! Stability analysis: `points` (see the module docs of [`crate::stability`]).
