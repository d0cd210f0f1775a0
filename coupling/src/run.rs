//! A whole coupled run, writing the outputs of docs/design.md section 11.

use std::path::Path;
use std::time::Instant;

use tank::case::Case;
use tank::math::Real;
use tank::output::{write_surface, SeriesWriter, Status, Summary};
use tank::schedule::Schedule;

use crate::solver::Coupled;
use crate::CouplingError;

/// Options of a run besides the case.
#[derive(Default)]
pub struct RunOptions {
    /// H/dx of the SPH, overriding the case's `sph.resolution`.
    pub resolution: Option<Real>,
    /// Nodes per wavelength of the BEM, overriding the case's `bem.nodes_per_wavelength`.
    pub bem_resolution: Option<Real>,
    /// End time (s), overriding the case's `output.t_end`.
    pub t_end: Option<Real>,
    /// Threads of the rayon pool the run is in (reported in the summary).
    pub threads: usize,
    /// Called with the simulated time after each SPH step.
    pub progress: Option<Box<dyn Fn(Real) + Send + Sync>>,
    /// Polled before each step; when it returns true the run stops with status
    /// "stopped: interrupted", every output written up to then kept.
    pub interrupted: Option<Box<dyn Fn() -> bool + Send + Sync>>,
}

/// Runs a case with a `[coupling]` table into `out_dir` (which exists):
/// `probes.csv` (eta in m: the SPH's right of the wall, the BEM's left of it),
/// `energy.csv` (t, kinetic, potential, total of the SPH domain per unit width and
/// density in m^4/s^2, mass of the SPH particles in kg/m (with the buffer: of those
/// right of x_c, [`Coupled::domain_mass`]), then `mass_in` (kg/m),
/// the mass that crossed x_c by the BEM's flux, `mass_change` (kg/m), the SPH
/// domain's mass change in [x_c, L] (see [`Coupled::mass_change`]), `area_change`
/// (kg/m), the same from the SPH's measured free surface (a diagnostic), and
/// `wall_x` (m), the moving wall; x_c with the buffer until a wall closes it),
/// `surface/<time>.csv` (BEM left of the wall, SPH right of it) and `summary.json`
/// (solver "coupled"). An SPH instability or a BEM failure ends the run with
/// status "stopped: ..." and returns Ok; a case that cannot be coupled is an error.
pub fn run_case(case: &Case, opts: &RunOptions, out_dir: &Path) -> Result<Summary, CouplingError> {
    let start = Instant::now();
    let mut c = Coupled::new(case, opts.resolution, opts.bem_resolution)?;
    let t_end = opts.t_end.unwrap_or(case.output.t_end);
    let names: Vec<&str> = std::iter::once("t")
        .chain(case.output.probes.iter().map(|p| p.name.as_str()))
        .collect();
    let mut probes = SeriesWriter::create(&out_dir.join("probes.csv"), &names)?;
    let mut energy = SeriesWriter::create(
        &out_dir.join("energy.csv"),
        &[
            "t",
            "kinetic",
            "potential",
            "total",
            "mass",
            "mass_in",
            "mass_change",
            "area_change",
            "wall_x",
        ],
    )?;
    let interval = case.output.interval;
    let mut snapshots: Vec<Real> = case.output.snapshots.clone();
    snapshots.sort_by(Real::total_cmp);
    let mut next_snapshot = 0;
    let mut particle_snapshots = case.output.particle_snapshots.clone();
    particle_snapshots.sort_by(Real::total_cmp);
    let mut next_particles = 0;
    let mut next_output = 0.0;
    let schedule = Schedule::new(
        interval,
        &case.output.snapshots,
        &case.output.particle_snapshots,
        None,
        t_end,
    );
    let eps_t = 1e-9 * c.sph.dt;
    let mut status = Status::Completed(None);
    let (mut max_in, mut max_err): (Real, Real) = (0.0, 0.0);
    let mass0 = c.sph.mass();
    loop {
        let t = c.t();
        if t >= next_output - eps_t {
            let field = c.sph_field();
            let mut row = vec![t];
            row.extend(case.output.probes.iter().map(|p| c.eta(&field, p.x)));
            probes.row(&row)?;
            let (k, p) = c.energies();
            let dm = c.mass_change(&field, mass0);
            max_in = max_in.max(c.mass_in.abs());
            max_err = max_err.max((c.mass_in - dm).abs());
            energy.row(&[
                t,
                k,
                p,
                k + p,
                if c.buffer.is_some() {
                    c.domain_mass()
                } else {
                    c.sph.mass()
                },
                c.mass_in,
                dm,
                c.area_change(&field),
                c.wall_x(),
            ])?;
            next_output = schedule.next_output(next_output);
        }
        while next_snapshot < snapshots.len() && t >= snapshots[next_snapshot] - eps_t {
            write_snapshot(&c, out_dir, snapshots[next_snapshot])?;
            next_snapshot += 1;
        }
        // The SPH's particles, in the tank's x.
        while next_particles < particle_snapshots.len()
            && t >= particle_snapshots[next_particles] - eps_t
        {
            let x_c = c.spec.x_c;
            sph::run::write_particle_snapshot(
                &mut c.sph,
                out_dir,
                particle_snapshots[next_particles],
                x_c,
            )?;
            next_particles += 1;
        }
        if t >= t_end - eps_t {
            break;
        }
        if opts.interrupted.as_ref().is_some_and(|f| f()) {
            status = Status::Interrupted;
            break;
        }
        if let Err(e) = c.step_to(schedule.step_end(t, c.sph.dt)) {
            match e {
                CouplingError::Io(e) => return Err(CouplingError::Io(e)),
                e => {
                    status = Status::Stopped(e.to_string());
                    break;
                }
            }
        }
        if let Err(e) = c.sph.check() {
            status = Status::Stopped(format!("SPH {e}"));
            break;
        }
        if let Some(p) = &opts.progress {
            p(c.t());
        }
    }
    if let Some((x, tb)) = c.bem_stopped {
        if status.is_completed() {
            let then = if c.buffer_log.closed_at.is_some() {
                "the buffer's flow was brought to rest and a wall at rest closed the SPH domain"
            } else if c.buffer.is_some() {
                "the SPH, still asleep, stayed at rest"
            } else {
                "the SPH went on alone behind a wall brought to rest"
            };
            status = Status::Completed(Some(format!(
                "the BEM overturned beyond the overlap at x/H = {:.3}, t sqrt(g/H) = {:.3}; {then}",
                x / case.depth(),
                tb / case.time_scale()
            )));
        }
    }
    let wall = start.elapsed().as_secs_f64();
    let h = case.depth();
    let mut extra = serde_json::Map::new();
    let mut put = |k: &str, v: serde_json::Value| {
        extra.insert(k.to_owned(), v);
    };
    match case.coupling.as_ref().map(|c| c.boundary) {
        Some(tank::case::CouplingBoundary::Buffer) => {
            put(
                "coupling_boundary",
                "inflow/outflow buffer: particles left of x_c moving with the BEM's velocity, their density from the BEM's pressure, made at the buffer's left edge from the BEM's inflow and removed when they leave it; velocities relaxed toward the BEM's in [x_c, x_c + L_o] (Jacobsen et al. 2012 weight)".into(),
            );
            let log = c.buffer_log;
            put("buffer_particles_created", log.created.into());
            put("buffer_particles_removed", log.removed.into());
            put("buffer_particles_removed_above_the_bem_surface", log.removed_above.into());
            put("buffer_closed_by_a_wall_at_s", log.closed_at.into());
            if let Some(tau) = c.spec.mass_correction_time {
                put("mass_correction_time_s", tau.into());
                put("mass_correction_max_abs_m_s", c.mass_correction_max.into());
                put("mass_corrected_kg_m", c.mass_corrected.into());
            }
        }
        _ => put(
            "coupling_boundary",
            "moving wall: a piston ghost wall at x_c + X(t), dX/dt = the BEM's depth-averaged velocity at the wall; velocities relaxed toward the BEM's in [x_c, x_c + L_o] (Jacobsen et al. 2012 weight)".into(),
        ),
    }
    put("x_c", c.spec.x_c.into());
    put(
        "particles_pushed_back_in_front_of_the_wall",
        c.pushed_back.into(),
    );
    if let Some((x, tb)) = c.bem_stopped {
        put("bem_stopped_x", x.into());
        put("bem_stopped_t", tb.into());
    }
    if c.bem.model.breaker.is_some() {
        // The BEM's breaker in its beach (bem.breaker_slope): how much it worked.
        put("bem_breaker_active_steps", c.bem.breaker_steps.into());
        put("bem_breaker_work_m4_s2", c.bem.breaker_work.into());
        if let Some((x, tb)) = c.bem.breaker_first {
            put("bem_breaker_first_x_m", x.into());
            put("bem_breaker_first_t_s", tb.into());
        }
    }
    if let Some(w) = c.spec.wake_elevation {
        put("wake_elevation_m", w.into());
        put("sph_woke_at_s", c.woke_at.into());
        put("mass_while_asleep_kg_m", c.mass_while_asleep.into());
        put("bem_max_abs_eta_while_asleep_m", c.eta_while_asleep.into());
    }
    put("overlap", c.spec.overlap.into());
    put("wall_taper_m", c.taper_len.into());
    put("bem_beach_length", c.spec.beach_length.into());
    put("bem_domain_length", c.spec.bem_domain_length().into());
    put("sph_domain_length", c.sph.length.into());
    put("dx", c.sph.dx.into());
    put("bem_resolution", c.bem.resolution.into());
    put("bem_steps", c.bem.steps.into());
    put("bem_dt", c.bem.dt.into());
    put("bem_dt_rule", c.bem.dt_rule.clone().into());
    put("bem_wall_time", c.bem_time.into());
    put("sph_wall_time", c.sph_time.into());
    put("mass_in_max_abs_kg_m", max_in.into());
    put("mass_balance_max_abs_kg_m", max_err.into());
    put(
        "mass_balance_relative",
        (if max_in > 0.0 { max_err / max_in } else { 0.0 }).into(),
    );
    if c.buffer_log.created == 0 && c.buffer_log.removed == 0 {
        put("sph_mass_drift", ((c.sph.mass() - mass0) / mass0).into());
    }
    put("t_nd", (c.t() / case.time_scale()).into());
    put("wall_travel_max_m", c.spec.max_travel(h).into());
    let summary = Summary {
        case: case.name.clone(),
        solver: "coupled".into(),
        status: status.to_string(),
        resolution: case.depth() / c.sph.dx,
        particles: Some(c.sph.particles()),
        nodes: Some(c.bem.model_nodes()),
        steps: c.sph.steps,
        dt: c.sph.dt,
        t_end: c.t(),
        wall_time: wall,
        threads: opts.threads.max(1),
        extra,
    };
    summary.write(out_dir)?;
    Ok(summary)
}

/// The coupled free surface: the BEM's nodes left of where the SPH is trusted, the SPH's profile (spacing dx) right of it.
/// Writes the coupled free surface, named by the time requested (as the SPH's and
/// the BEM's snapshots, so that the three can be compared), taken at `c.t()`, the
/// step that lands on it (said in the header).
fn write_snapshot(c: &Coupled, dir: &Path, requested: Real) -> std::io::Result<()> {
    let field = c.sph_field();
    let from = c.sph_from();
    let mut xs: Vec<Real> = Vec::new();
    let mut eta: Vec<Real> = Vec::new();
    for p in &c.bem.state.nodes {
        if p.x < from {
            xs.push(p.x);
            eta.push(c.bem_eta(p.x));
        }
    }
    let xc = c.spec.x_c;
    let n = (c.sph.length / c.sph.dx).round() as usize;
    for i in 0..n {
        let x = xc + (i as Real + 0.5) * c.sph.dx;
        if x >= from {
            xs.push(x);
            eta.push(field.elevation(x - xc).unwrap_or(Real::NAN));
        }
    }
    write_surface(
        dir,
        requested,
        &xs,
        &eta,
        &format!(
            "coupled free surface at t = {:.6} s (requested {requested} s): BEM-MEL nodes left of the moving wall + 3h, SPH fill-fraction profile right of it",
            c.t()
        ),
    )?;
    Ok(())
}
