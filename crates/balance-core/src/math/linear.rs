//! Small fixed-size linear-system helpers: pole placement for the 2- and
//! 3-state systems of (5.28) and (5.34).
