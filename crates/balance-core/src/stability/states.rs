//! Stability analysis: `states` (see the module docs of [`crate::stability`]).
