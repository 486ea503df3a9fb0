//! Stability analysis of the reduced models (sections 5.3, 5.5, 5.6.1,
//! 5.6.2, 5.7): characteristic points (xCoM/ICP/DCM), dynamic stability
//! margins, critical time, the discrete states A-D, stability regions and
//! their LRWP enlargement, capture point and region, and maximal output
//! admissible (MOA) sets; phase-plane trajectories of the LIP under a law
//! (feature `alloc`).

pub mod critical;
pub mod margin;
pub mod moa;
#[cfg(feature = "alloc")]
pub mod phase;
pub mod points;
pub mod region;
pub mod states;

pub use critical::{Bound, CriticalTime};
pub use region::Interval;
pub use states::{Classification, DiscreteState, MotionDirection};
