//! Accuracy per second of the two MEL time schemes (`bem.time_scheme` "rk4" and
//! "taylor2") at several steps per period, on two standing waves in a closed tank
//! at 40 nodes per wavelength:
//!
//! * linear sloshing, kH = pi/2, A/H = 0.001, 10 periods: the frequency error
//!   against omega^2 = g k tanh kH (mesh and time error together), and the time error;
//! * a nonlinear standing wave, kH = pi, ka = 0.2, 6 periods: the time error.
//!
//! The time error is max_t |eta(t) - eta_ref(t)| / A at the left wall node (on the
//! wall: no interpolation), sampled every T/12, against RK4 at 768 steps per period
//! on the same mesh, so that the mesh's own error cancels. Regridding (every T/12)
//! and smoothing (every T/6) happen at the same times in every run (every spp/12
//! and spp/6 steps), so that they cancel too: the steps per period must be
//! multiples of 12. The wall time is that of the run loop of `nwt run` (one
//! boundary solve with phi_t per step for the monitors, plus RK4's three other
//! stages), on rayon's pool (run with RAYON_NUM_THREADS=1 to compare on one thread);
//! the CPU time (Linux) is that of all the process's threads over the same loop.
//!
//! `RAYON_NUM_THREADS=1 cargo run --release -p bem --example time_accuracy -- 12 24 48 96 192 384 768`

use std::time::Instant;

use tank::case::TimeScheme;

const REFERENCE_SPP: u32 = 768;

struct Wave {
    name: &'static str,
    /// Wavelength (m) in water 1 m deep; the tank is half a wavelength long.
    wavelength: f64,
    amplitude: f64,
    periods: f64,
}

struct Run {
    /// eta at the left wall every T/12 (m).
    samples: Vec<f64>,
    /// Frequency from the up-crossings of -eta at the wall over the whole run (rad/s).
    omega: f64,
    wall: f64,
    cpu: Option<f64>,
    steps: u64,
}

/// On-CPU time of the whole process (s), the sum over its threads of the first
/// field of /proc/self/task/*/schedstat (ns; Linux): on a shared machine the
/// wall time counts the time the run waited for a core, this does not.
fn cpu_seconds() -> Option<f64> {
    let mut total = 0.0;
    for task in std::fs::read_dir("/proc/self/task").ok()? {
        let text = std::fs::read_to_string(task.ok()?.path().join("schedstat")).ok()?;
        total += text.split_whitespace().next()?.parse::<f64>().ok()? * 1e-9;
    }
    Some(total)
}

fn run(w: &Wave, scheme: TimeScheme, spp: u32) -> Result<Run, String> {
    let scheme_name = match scheme {
        TimeScheme::Rk4 => "rk4",
        TimeScheme::Taylor2 => "taylor2",
    };
    let omega0 = tank::theory::omega_from_wavelength(w.wavelength, 1.0, 9.81);
    let period = 2.0 * std::f64::consts::PI / omega0;
    let text = format!(
        "[tank]\ndepth = 1.0\nlength = {half}\n[initial.standing_wave]\namplitude = {a}\nwavelength = {l}\n\
         [bem]\nnodes_per_wavelength = 40\nsteps_per_period = {spp}\ntime_scheme = \"{scheme_name}\"\n\
         regrid_every = {r}\nsmooth_every = {s}\n[output]\nt_end = 100.0\ninterval = {iv}\n",
        half = 0.5 * w.wavelength,
        a = w.amplitude,
        l = w.wavelength,
        r = spp / 12,
        s = spp / 6,
        iv = period / 12.0,
    );
    let case = tank::Case::parse(&text, "time_accuracy", &[]).map_err(|e| e.to_string())?;
    let mut sim = bem::Simulation::new(&case, None).map_err(|e| e.to_string())?;
    assert!(
        (sim.dt * spp as f64 / period - 1.0).abs() < 1e-9,
        "dt {} is not T/{spp}",
        sim.dt
    );
    let n_end = (w.periods * spp as f64).round() as u64;
    let every = u64::from(spp / 12);
    let (mut ts, mut ys, mut samples) = (Vec::new(), Vec::new(), Vec::new());
    let start = Instant::now();
    let cpu0 = cpu_seconds();
    loop {
        let f = sim.flow().map_err(|e| format!("t = {:.3}: {e}", sim.t))?;
        ts.push(sim.t);
        ys.push(-sim.state.nodes[0].y);
        if sim.steps % every == 0 {
            samples.push(sim.state.nodes[0].y);
        }
        if sim.steps >= n_end {
            break;
        }
        if let Some(j) = sim
            .step_from(&f)
            .map_err(|e| format!("t = {:.3}: {e}", sim.t))?
        {
            return Err(format!("t = {:.3}: overturning at node {j}", sim.t));
        }
    }
    let wall = start.elapsed().as_secs_f64();
    let cpu = cpu_seconds().zip(cpu0).map(|(b, a)| b - a);
    let mut up = Vec::new();
    for i in 1..ys.len() {
        if ys[i - 1] < 0.0 && ys[i] >= 0.0 {
            let a = ys[i - 1] / (ys[i - 1] - ys[i]);
            up.push(ts[i - 1] + a * (ts[i] - ts[i - 1]));
        }
    }
    let n = up.len().saturating_sub(1).max(1);
    let omega = 2.0 * std::f64::consts::PI * n as f64 / (up[n] - up[0]);
    Ok(Run {
        samples,
        omega,
        wall,
        cpu,
        steps: sim.steps,
    })
}

fn main() {
    let spps: Vec<u32> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .filter(|&s: &u32| s > 0 && s % 12 == 0)
        .collect();
    let waves = [
        Wave {
            name: "linear sloshing kH = pi/2, A/H = 0.001, 10 T",
            wavelength: 4.0,
            amplitude: 0.001,
            periods: 10.0,
        },
        Wave {
            name: "nonlinear standing wave kH = pi, ka = 0.2, 6 T",
            wavelength: 2.0,
            amplitude: 0.2 / std::f64::consts::PI,
            periods: 6.0,
        },
    ];
    println!(
        "threads: {}; reference RK4 at {REFERENCE_SPP} steps per period",
        rayon::current_num_threads()
    );
    println!("| wave | scheme | steps per period | frequency error | time error max abs(eta - eta_ref)/A | steps | wall time (s) | CPU time (s) |");
    println!("|---|---|---:|---:|---:|---:|---:|---:|");
    let cpu = |r: &Run| r.cpu.map_or("?".to_owned(), |c| format!("{c:.2}"));
    for w in &waves {
        let omega0 = tank::theory::omega_from_wavelength(w.wavelength, 1.0, 9.81);
        let reference = run(w, TimeScheme::Rk4, REFERENCE_SPP).expect("reference run");
        println!(
            "| {} | rk4 (reference) | {REFERENCE_SPP} | {:+.3e} | 0 | {} | {:.2} | {} |",
            w.name,
            reference.omega / omega0 - 1.0,
            reference.steps,
            reference.wall,
            cpu(&reference)
        );
        for scheme in [TimeScheme::Rk4, TimeScheme::Taylor2] {
            for &spp in &spps {
                if scheme == TimeScheme::Rk4 && spp == REFERENCE_SPP {
                    continue;
                }
                let name = format!("{scheme:?}").to_lowercase();
                match run(w, scheme, spp) {
                    Ok(r) => {
                        let err = r
                            .samples
                            .iter()
                            .zip(&reference.samples)
                            .map(|(a, b)| (a - b).abs())
                            .fold(0.0, f64::max)
                            / w.amplitude;
                        println!(
                            "| {} | {name} | {spp} | {:+.3e} | {err:.3e} | {} | {:.2} | {} |",
                            w.name,
                            r.omega / omega0 - 1.0,
                            r.steps,
                            r.wall,
                            cpu(&r)
                        );
                    }
                    Err(e) => println!("| {} | {name} | {spp} | failed: {e} | | | | |", w.name),
                }
            }
        }
    }
}
