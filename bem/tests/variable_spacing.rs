//! Variable node spacing along the free surface (`bem.coarse_spacing`): a
//! long tank with fine nodes only where the waves are gives the free surface
//! of a uniform run in a shorter tank, and keeps volume and energy.

mod common;

use bem::Simulation;
use common::{case, record};
use tank::metrics::{relative_error, Signal};

fn piston(length: f64, coarse: f64) -> Simulation {
    let c = case(&format!(
        r#"
[tank]
depth = 1.0
length = {length}
[wavemaker.piston]
stroke = 0.02
wavelength = 3.14159
ramp = 2.0
[bem]
nodes_per_wavelength = 20
bottom_coarsening = 2
coarse_spacing = {coarse}
front_margin = 1.5
[output]
t_end = 100.0
interval = 100.0
"#
    ));
    Simulation::new(&c, None).expect("set-up")
}

fn surface(sim: &Simulation) -> Signal {
    Signal::new(
        sim.state.nodes.iter().map(|p| p.x).collect(),
        sim.state.nodes.iter().map(|p| p.y).collect(),
    )
}

/// Piston, kH = 2, S/H = 0.02, 20 nodes per wavelength, to t = 8 s (the front,
/// at c_g = 1.25 m/s, at 10 m): a 40 m tank with variable spacing (coarse
/// elements of 0.5 m beyond c_g t + 1.5 lambda) against a 20 m tank with uniform
/// spacing, over 0 to 16 m. eps_R (eq. B.3) below 1% (measured 3.9e-3); volume
/// drift below 1e-5 (measured 4.1e-6); max |E - E0 - W| within 10% of the uniform
/// run's (measured 2.43e-2 and 2.44e-2 of the wave energy: at 20 nodes per
/// wavelength and kH = 2 the five-point smoothing's loss, not the grading).
#[test]
fn variable_spacing_matches_uniform() {
    let t_end = 8.0;
    let mut uni = piston(20.0, 0.0);
    let ru = record(&mut uni, t_end, &[]);
    let mut var = piston(40.0, 0.5);
    let rv = record(&mut var, t_end, &[]);
    let eps = relative_error(&surface(&var), &surface(&uni), Some((0.0, 16.0)));
    let drift = rv
        .volume
        .iter()
        .map(|v| ((v - rv.volume[0]) / rv.volume[0]).abs())
        .fold(0.0, f64::max);
    let balance = |r: &common::Record| {
        let wave = 2.0 * r.kinetic.iter().cloned().fold(0.0, f64::max);
        r.kinetic
            .iter()
            .zip(&r.potential)
            .zip(&r.work)
            .map(|((k, p), w)| (k + p - r.kinetic[0] - r.potential[0] - w).abs())
            .fold(0.0, f64::max)
            / wave
    };
    let (bal, bal_u) = (balance(&rv), balance(&ru));
    eprintln!(
        "variable spacing: eps_R = {eps:.3e} over 0-16 m; nodes {} (uniform 20 m: {}); volume drift {drift:.2e}; energy-work {bal:.2e} of the wave energy (uniform {bal_u:.2e}); steps {} {}",
        var.model_nodes(),
        uni.model_nodes(),
        ru.t.len(),
        rv.t.len()
    );
    assert!(eps < 0.01, "eps_R = {eps:.3e}");
    assert!(drift < 1e-5, "{drift:.2e}");
    assert!(bal < 1.1 * bal_u, "{bal:.2e} against {bal_u:.2e}");
}
