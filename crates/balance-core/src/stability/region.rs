//! Stability analysis: `region` (see the module docs of [`crate::stability`]).
