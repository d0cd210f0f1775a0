//! The delta-SPH solver of the numerical wave tank: weakly compressible SPH
//! with a diffusive term in the continuity equation (Antuono, Colagrossi,
//! Marrone & Lugni 2011, eq. 5), fixed ghost particles with MLS interpolation
//! (Section 2), RK4, free-surface detection (Marrone et al. 2010) and
//! kernel-based wave probes.

#![warn(missing_docs)]

pub mod equations;
pub mod ghosts;
pub mod kernel;
pub mod neighbours;
pub mod probes;
pub mod run;
pub mod solver;

pub use solver::{Solver, SphError, State};
