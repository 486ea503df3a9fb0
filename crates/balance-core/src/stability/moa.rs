//! Maximal output admissible sets (section 5.7).
