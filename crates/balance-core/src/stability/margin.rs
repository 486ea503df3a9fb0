//! Stability analysis: `margin` (see the module docs of [`crate::stability`]).
