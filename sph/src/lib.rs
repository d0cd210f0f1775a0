//! The delta-SPH solver.
