//! Small numeric helpers shared by the stages, with no I/O.
//!
//! * [`bootstrap`]: seeded case-resampling bootstrap and its percentile
//!   interval (the uncertainty of a fitted slope over the swept n).

pub mod bootstrap;
