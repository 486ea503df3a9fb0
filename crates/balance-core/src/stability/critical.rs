//! Stability analysis: `critical` (see the module docs of [`crate::stability`]).
