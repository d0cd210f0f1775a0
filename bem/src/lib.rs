//! The BEM-MEL solver (docs/design.md section 8): fully nonlinear 2D potential flow in a
//! wave tank, boundary elements (straight elements, linear phi and dphi/dn,
//! double nodes at corners) and a mixed Eulerian-Lagrangian free surface
//! stepped with RK4 (or Grilli's second-order Taylor series).
//!
//! Units: SI. Energies are per unit width and unit density (m^4/s^2), the same
//! convention as the SPH; mass is rho times the volume per unit width (kg/m).
//!
//! * [`green`]: G = -ln r/(2 pi); analytic integrals on the element touching the
//!   collocation point, Gauss-Legendre (2/4/8 points) with adaptive subdivision elsewhere.
//! * [`mesh`]: the counter-clockwise boundary (bottom, end wall, free surface,
//!   paddle, wall below a raised hinge); phi one value per point, dphi/dn per element
//!   end (every corner a double node); the free-surface end nodes pinned to the walls.
//! * [`solve`]: collocation, c from the rigid mode (row sums of H zero), dense
//!   assembly (rayon over rows from 400 nodes, a serial twin below), faer LU with
//!   partial pivoting, residual check naming the worst node, any number of
//!   right-hand sides on one factorization (phi, then phi_t).
//! * [`stepping`]: MEL free-surface conditions, RK4 (four assemblies per step) and
//!   the second-order Taylor series (one),
//!   the phi_t problem (paddle acceleration and rotation terms), Bernoulli
//!   pressure, power of the paddle, energy and volume monitors, the damping beach.
//! * [`surface`]: five-point derivatives, clamped-spline regridding (uniform, or
//!   graded for the variable spacing of `bem.coarse_spacing`), the
//!   Longuet-Higgins & Cokelet smoothing, overturning detection.
//! * [`interior`]: phi, velocity and pressure inside, with adaptive subdivision and
//!   subtraction of the nearest node's second-order Taylor field.
//! * [`solver`]: [`Simulation`] (set-up from a case, stepping, checkpoint).
//! * [`run`]: [`run::BemRun`], the simulation on the run driver ([`tank::driver`])
//!   behind [`run_case`].
//!
//! Time scheme (`bem.time_scheme`): RK4 by default, or Grilli's second-order
//! Taylor series ("taylor2": one assembly and LU per step, the phi_t problem
//! solved on the same factorization gives D^2x/Dt^2 and D^2phi/Dt^2). Measured
//! (`--example time_accuracy`, one thread, BENCHMARKS.md "Time scheme: accuracy
//! per second"): a taylor2 step costs 0.26-0.27 of an RK4 step, but its time
//! error falls as dt^2 (frequency error about (omega dt)^2/6) against RK4's dt^4,
//! so RK4 reaches every accuracy measured (time errors 4e-2 to 5e-4 of the
//! amplitude, linear sloshing and a standing wave of ka = 0.2) in 2.1 to 6.2
//! times less time (7-9 extrapolated at 1e-4): RK4 stays the default.

#![warn(missing_docs)]

pub mod green;
pub mod interior;
pub mod mesh;
pub mod run;
pub mod solve;
pub mod solver;
pub mod stepping;
pub mod surface;

use tank::math::Real;

pub use solver::Simulation;

/// What can go wrong in a BEM run.
#[derive(Debug, thiserror::Error)]
pub enum BemError {
    /// The collocation system is singular or ill-conditioned (faer's LU gave NaN or a large residual).
    #[error("singular or ill-conditioned boundary system: relative residual {residual:.2e} at node {node} (x = {x:.4} m, y = {y:.4} m)")]
    Singular {
        /// Row (boundary point) with the largest residual.
        node: usize,
        /// Its x (m).
        x: Real,
        /// Its y (m).
        y: Real,
        /// Relative residual |Ax - b| / (|A||x| + |b|).
        residual: Real,
    },
    /// The free surface became non-finite.
    #[error("the free surface became non-finite at t = {t:.4} s")]
    Diverged {
        /// Time (s).
        t: Real,
    },
    /// The free-surface node next to a wall crossed the wall's node (a corner instability).
    #[error("the free-surface node next to the wall at x = {x:.4} m, y = {y:.4} m crossed it at t = {t:.4} s (wall-corner instability)")]
    Corner {
        /// Time (s).
        t: Real,
        /// Wall node x (m).
        x: Real,
        /// Wall node y (m).
        y: Real,
    },
    /// The case cannot be run by the BEM.
    #[error("case: {0}")]
    Case(String),
    /// An output file could not be written.
    #[error("output: {0}")]
    Io(#[from] std::io::Error),
    /// The checkpoint to resume from cannot be used.
    #[error(transparent)]
    Checkpoint(#[from] tank::checkpoint::CheckpointError),
}

pub use run::RunOptions;

/// Runs a case with the BEM-MEL solver, writing into `out_dir` (which exists):
/// `probes.csv` (t, eta in m per probe, one row per `output.interval`),
/// `energy.csv` (t, kinetic, potential, total per unit width and density in
/// m^4/s^2, mass in kg/m, work in m^4/s^2), `surface/<time>.csv` at the requested
/// snapshots and `summary.json`. A detected overturning crest stops the run
/// cleanly and is returned as `Ok` with status "stopped: overturning at x/H = ..,
/// t sqrt(g/H) = .." (x/d and t sqrt(g/d) on a sloping bottom, H being the wave's
/// height there). A failure writes summary.json with status "stopped: <error>"
/// and returns the error.
pub fn run_case(
    case: &tank::Case,
    opts: &RunOptions,
    out_dir: &std::path::Path,
) -> Result<tank::output::Summary, BemError> {
    run::run_case(case, opts, out_dir)
}
