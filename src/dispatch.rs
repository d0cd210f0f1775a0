//! The one place that runs a case with a chosen solver: `nwt run`, `nwt resume` and
//! every report go through [`run_case`], the three solvers on the run driver
//! ([`tank::driver`]) with one options type.

use std::path::Path;

use anyhow::{Context, Result};
use tank::case::Case;
use tank::driver::RunOptions;
use tank::output::Summary;

use crate::cli::SolverChoice;

/// Runs `case` with `solver` into `out` (which exists) in `pool`. A run that a
/// guard stops is `Ok` with its status; a failure is an error that names the case
/// and the solver, after summary.json has been written when it could be.
pub fn run_case(
    case: &Case,
    solver: SolverChoice,
    opts: &RunOptions,
    pool: &rayon::ThreadPool,
    out: &Path,
) -> Result<Summary> {
    let r = pool.install(|| -> Result<Summary> {
        Ok(match solver {
            SolverChoice::Sph => sph::run::run_case(case, opts, out)?,
            SolverChoice::Bem => bem::run_case(case, opts, out)?,
            SolverChoice::Coupled => coupling::run_case(case, opts, out)?,
        })
    });
    r.with_context(|| {
        format!(
            "running {} with the {} (outputs up to the failure are in {})",
            case.name,
            solver.label(),
            out.display()
        )
    })
}

/// [`run_case`] into a folder made for it, where a failure is an outcome too: the
/// summary.json the failed run wrote (status "stopped: <error>"), or the error
/// when it wrote none.
pub fn run_to_outcome(
    case: &Case,
    solver: SolverChoice,
    opts: &RunOptions,
    pool: &rayon::ThreadPool,
    out: &Path,
) -> Result<Summary> {
    match run_case(case, solver, opts, pool, out) {
        Ok(s) => Ok(s),
        Err(e) => match Summary::read(out) {
            Ok(s) => Ok(s),
            Err(_) => Err(e),
        },
    }
}
