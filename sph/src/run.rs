//! A whole SPH run of a case, writing the outputs of DESIGN section 8:
//! summary.json, probes.csv, energy.csv and surface/<time>.csv.

use std::path::Path;
use std::time::Instant;

use tank::case::Case;
use tank::math::Real;
use tank::output::{write_surface, SeriesWriter, Summary};

use crate::probes::{ProbeField, PROBE_METHOD};
use crate::solver::{Solver, SphError};

/// Options of a run besides the case.
#[derive(Default)]
pub struct RunOptions {
    /// H/dx, overriding the case's `sph.resolution`.
    pub resolution: Option<Real>,
    /// End time (s), overriding the case's `output.t_end`.
    pub t_end: Option<Real>,
    /// Threads of the rayon pool the run is in (reported in the summary).
    pub threads: usize,
    /// Called with the simulated time after each step.
    pub progress: Option<Box<dyn Fn(Real) + Send + Sync>>,
    /// Interval (s) of the ParaView particle snapshots vtk/particles_NNNNNN.vtu and particles.pvd.
    pub vtk_every: Option<Real>,
    /// With `vtk_every`, also the ghost particles: vtk/ghosts_NNNNNN.vtu and ghosts.pvd.
    pub vtk_ghosts: bool,
}

/// Why a run could not be done (an instability is not an error: it ends the
/// run with status "stopped: ..." in the summary).
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The scene cannot be built.
    #[error(transparent)]
    Sph(#[from] SphError),
    /// An output could not be written.
    #[error("writing outputs: {0}")]
    Io(#[from] std::io::Error),
}

/// Runs the SPH on `case` and writes into `out_dir` (which must exist).
pub fn run_case(case: &Case, opts: &RunOptions, out_dir: &Path) -> Result<Summary, RunError> {
    let mut case = case.clone();
    if let (Some(r), Some(s)) = (opts.resolution, case.sph.as_mut()) {
        s.resolution = r;
    }
    if let Some(t) = opts.t_end {
        case.output.t_end = t;
    }
    let start = Instant::now();
    let mut solver = Solver::from_case(&case)?;
    let names: Vec<&str> = std::iter::once("t")
        .chain(case.output.probes.iter().map(|p| p.name.as_str()))
        .collect();
    let mut probes = SeriesWriter::create(&out_dir.join("probes.csv"), &names)?;
    let mut energy = SeriesWriter::create(
        &out_dir.join("energy.csv"),
        &["t", "kinetic", "potential", "total", "mass"],
    )?;
    let t_end = case.output.t_end;
    let interval = case.output.interval;
    let mut snapshots: Vec<Real> = case.output.snapshots.clone();
    snapshots.sort_by(Real::total_cmp);
    let mut next_snapshot = 0;
    let mut next_output = 0.0;
    let e0 = solver.kinetic_energy() + solver.potential_energy();
    let mass0 = solver.mass();
    let mut max_rho_dev: Real = 0.0;
    let mut max_speed: Real = 0.0;
    let eps_t = 1e-9 * solver.dt;
    let mut status = "completed".to_owned();
    let mut step_time = 0.0;
    let mut next_vtk = 0.0;
    let mut vtk_entries: Vec<(Real, String)> = Vec::new();
    loop {
        let t = solver.t;
        if let Some(every) = opts.vtk_every.filter(|&e| e > 0.0) {
            if t >= next_vtk - eps_t {
                write_vtk(&mut solver, out_dir, &mut vtk_entries, opts.vtk_ghosts)?;
                next_vtk += every;
            }
        }
        if t >= next_output - eps_t {
            write_outputs(&solver, &case, &mut probes, &mut energy)?;
            next_output += interval;
        }
        while next_snapshot < snapshots.len() && t >= snapshots[next_snapshot] - 0.5 * solver.dt {
            write_snapshot(&solver, out_dir, snapshots[next_snapshot], t)?;
            next_snapshot += 1;
        }
        if t >= t_end - eps_t {
            break;
        }
        let s0 = Instant::now();
        solver.step();
        step_time += s0.elapsed().as_secs_f64();
        let (d, v) = solver.extremes();
        max_rho_dev = max_rho_dev.max(d);
        max_speed = max_speed.max(v);
        if let Err(e) = solver.check() {
            status = format!("stopped: {e}");
            break;
        }
        if let Some(p) = &opts.progress {
            p(solver.t);
        }
    }
    let e1 = solver.kinetic_energy() + solver.potential_energy();
    let wall = start.elapsed().as_secs_f64();
    // Solver::from_case has refused a case without [sph].
    let sp = case.sph.clone().ok_or_else(|| SphError::Unsupported {
        field: "sph".into(),
        reason: "the case has no [sph] section".into(),
    })?;
    let mut extra = serde_json::Map::new();
    let n = solver.particles();
    let us = if solver.steps > 0 {
        1e6 * step_time / (solver.steps as Real * n as Real)
    } else {
        0.0
    };
    let put =
        |m: &mut serde_json::Map<String, serde_json::Value>, k: &str, v: serde_json::Value| {
            m.insert(k.to_owned(), v);
        };
    put(&mut extra, "dx", solver.dx.into());
    put(&mut extra, "h_over_dx", sp.h_over_dx.into());
    put(&mut extra, "alpha", sp.alpha.into());
    put(&mut extra, "delta", sp.delta.into());
    put(&mut extra, "xsph", sp.xsph.into());
    put(&mut extra, "c0", solver.eval.params.c0.into());
    put(&mut extra, "kernel", format!("{:?}", sp.kernel).into());
    put(&mut extra, "ghosts", solver.eval.ghosts.len().into());
    put(&mut extra, "us_per_particle_step", us.into());
    put(&mut extra, "step_time", step_time.into());
    put(
        &mut extra,
        "mass_drift",
        ((solver.mass() - mass0) / mass0).into(),
    );
    put(
        &mut extra,
        "energy_change",
        (if e0 != 0.0 { (e1 - e0) / e0.abs() } else { e1 }).into(),
    );
    put(&mut extra, "max_density_deviation", max_rho_dev.into());
    put(&mut extra, "max_speed_over_c0", max_speed.into());
    put(
        &mut extra,
        "neighbour_list_builds",
        solver.eval.list_builds.into(),
    );
    put(&mut extra, "probe_method", PROBE_METHOD.into());
    if solver.paddle.is_some() {
        // The paddle's contact correction (sph::solver::ContactCorrection).
        put(
            &mut extra,
            "paddle_contact_corrections",
            solver.contact.count.into(),
        );
        put(
            &mut extra,
            "paddle_contact_deepest_dx",
            (solver.contact.deepest / solver.dx).into(),
        );
        put(
            &mut extra,
            "paddle_contact_limit_dx",
            (solver.contact.limit / solver.dx).into(),
        );
    }
    put(&mut extra, "t_nd", (solver.t / case.time_scale()).into());
    let summary = Summary {
        case: case.name.clone(),
        solver: "sph".into(),
        status,
        resolution: sp.resolution,
        particles: Some(n),
        nodes: None,
        steps: solver.steps,
        dt: solver.dt,
        t_end: solver.t,
        wall_time: wall,
        threads: opts.threads.max(1),
        extra,
    };
    summary.write(out_dir)?;
    Ok(summary)
}

fn write_outputs(
    s: &Solver,
    case: &Case,
    probes: &mut SeriesWriter,
    energy: &mut SeriesWriter,
) -> std::io::Result<()> {
    if !case.output.probes.is_empty() {
        let field = ProbeField::new(&s.state.r, &s.state.rho, &s.eval.mass, s.eval.kernel, s.dx)
            .with_walls(s.probe_walls());
        let mut row = vec![s.t];
        row.extend(
            case.output
                .probes
                .iter()
                .map(|p| field.elevation(p.x).unwrap_or(Real::NAN)),
        );
        probes.row(&row)?;
    } else {
        probes.row(&[s.t])?;
    }
    let (k, p) = (s.kinetic_energy(), s.potential_energy());
    energy.row(&[s.t, k, p, k + p, s.mass()])
}

/// Writes the particles (position, velocity, pressure, density, vorticity, the
/// free-surface flag and the particle id) as `vtk/particles_NNNNNN.vtu` and
/// rewrites `particles.pvd`; with `ghosts`, the ghost particles as they were
/// mirrored for the last force evaluation (position, velocity, pressure, density,
/// body) as `vtk/ghosts_NNNNNN.vtu` and `ghosts.pvd`.
fn write_vtk(
    s: &mut Solver,
    dir: &Path,
    entries: &mut Vec<(Real, String)>,
    ghosts: bool,
) -> std::io::Result<()> {
    use tank::vtk::{write_collection, write_points, PointArray};
    let vdir = dir.join("vtk");
    std::fs::create_dir_all(&vdir)?;
    let (fs, vort) = s.surface_and_vorticity();
    let xy: Vec<[Real; 2]> = s.state.r.iter().map(|r| [r.x, r.y]).collect();
    let u: Vec<[Real; 2]> = s.state.u.iter().map(|u| [u.x, u.y]).collect();
    let p: Vec<Real> = s
        .state
        .rho
        .iter()
        .map(|&r| s.eval.params.pressure(r))
        .collect();
    let flags: Vec<u8> = fs.iter().map(|&b| u8::from(b)).collect();
    let ids: Vec<Real> = s.id.iter().map(|&i| Real::from(i)).collect();
    let name = format!("particles_{:06}.vtu", entries.len());
    write_points(
        &vdir.join(&name),
        &xy,
        &[
            PointArray::Vector("velocity", &u),
            PointArray::Scalar("pressure", &p),
            PointArray::Scalar("density", &s.state.rho),
            PointArray::Scalar("vorticity", &vort),
            PointArray::Flag("free_surface", &flags),
            PointArray::Scalar("id", &ids),
        ],
    )?;
    if ghosts {
        let g = &s.eval.ghosts;
        let xy: Vec<[Real; 2]> = g.pos.iter().map(|r| [r.x, r.y]).collect();
        let u: Vec<[Real; 2]> = g.u.iter().map(|u| [u.x, u.y]).collect();
        let body: Vec<Real> = g.body.iter().map(|&b| Real::from(b)).collect();
        let gname = format!("ghosts_{:06}.vtu", entries.len());
        write_points(
            &vdir.join(&gname),
            &xy,
            &[
                PointArray::Vector("velocity", &u),
                PointArray::Scalar("pressure", &g.p),
                PointArray::Scalar("density", &g.rho),
                PointArray::Scalar("body", &body),
            ],
        )?;
        let ghost_entries: Vec<(Real, String)> = entries
            .iter()
            .enumerate()
            .map(|(i, (t, _))| (*t, format!("vtk/ghosts_{i:06}.vtu")))
            .chain(std::iter::once((s.t, format!("vtk/{gname}"))))
            .collect();
        write_collection(&dir.join("ghosts.pvd"), &ghost_entries)?;
    }
    entries.push((s.t, format!("vtk/{name}")));
    write_collection(&dir.join("particles.pvd"), entries)
}

/// Writes the snapshot requested at `requested` (the file's name, as the BEM's)
/// taken at the nearest step `t` (within half a step; said in the header).
fn write_snapshot(s: &Solver, dir: &Path, requested: Real, t: Real) -> std::io::Result<()> {
    let field = ProbeField::new(&s.state.r, &s.state.rho, &s.eval.mass, s.eval.kernel, s.dx)
        .with_walls(s.probe_walls());
    let n = (s.length / s.dx).round() as usize;
    let xs: Vec<Real> = (0..n).map(|i| (i as Real + 0.5) * s.dx).collect();
    let eta: Vec<Real> = xs
        .iter()
        .map(|&x| field.elevation(x).unwrap_or(Real::NAN))
        .collect();
    let note =
        format!("delta-SPH free surface (kernel probes) at t = {t:.6} s (requested {requested} s)");
    write_surface(dir, requested, &xs, &eta, &note)?;
    Ok(())
}
