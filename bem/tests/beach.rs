//! The absorbing beach: reflection coefficient of a regular wave of kH = 1 by
//! the two-probe method of Goda & Suzuki (1976): at steady state the first
//! harmonic at x_1, x_2 is A_m = a_i e^{-i k x_m} + a_r e^{i k x_m}; solving the
//! 2x2 system gives K_r = |a_r|/|a_i|.

mod common;

use bem::Simulation;
use common::{case, record};
use tank::theory;

#[test]
fn beach_reflects_under_five_percent_at_kh_1() {
    let (h, g) = (1.0_f64, 9.81_f64);
    let k = 1.0 / h;
    let lambda = 2.0 * std::f64::consts::PI / k;
    let omega = theory::omega_from_wavelength(lambda, h, g);
    let period = 2.0 * std::f64::consts::PI / omega;
    let cg = theory::group_velocity(k, h, g);
    let beach = 2.0 * lambda;
    let length = 8.0 + beach;
    let ramp = 2.0 * period;
    // BEM_BEACH_STRENGTH=0 checks the method: the left-going amplitude is then the whole
    // generated one (measured 0.0093 m against 0.0098 m; K_r is then meaningless, > 1,
    // as the wave re-reflected by the piston is in the window).
    let strength: f64 = std::env::var("BEM_BEACH_STRENGTH")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1.0);
    // BEM_TIME_SCHEME=taylor2 runs the same case with Grilli's Taylor scheme.
    let scheme = std::env::var("BEM_TIME_SCHEME").unwrap_or_else(|_| "rk4".to_owned());
    let c = case(&format!(
        r#"
[tank]
depth = {h}
length = {length}
[wavemaker.piston]
stroke = 0.02
wavelength = {lambda}
ramp = {ramp}
[bem]
nodes_per_wavelength = 25
beach_length = {beach}
beach_strength = {strength}
time_scheme = "{scheme}"
[output]
t_end = 1000.0
interval = 1000.0
"#
    ));
    let (x1, x2) = (4.0, 5.5);
    let mut sim = Simulation::new(&c, None).expect("set-up");
    // Steady state once the wave has gone to the end wall and back, plus the ramp.
    let t0 = 2.0 * length / cg + ramp + period;
    let t1 = t0 + 4.0 * period;
    let r = record(&mut sim, t1, &[x1, x2]);
    // First-harmonic complex amplitudes over four whole periods (trapezoid).
    let amp = |p: &[f64]| {
        let (mut re, mut im) = (0.0, 0.0);
        for i in 1..r.t.len() {
            if r.t[i - 1] < t0 - 1e-9 || r.t[i] > t1 + 1e-9 {
                continue;
            }
            let dt = r.t[i] - r.t[i - 1];
            for (t, v, w) in [(r.t[i - 1], p[i - 1], 0.5), (r.t[i], p[i], 0.5)] {
                re += w * dt * v * (omega * t).cos();
                im -= w * dt * v * (omega * t).sin();
            }
        }
        let s = 2.0 / (t1 - t0);
        (re * s, im * s)
    };
    let a1 = amp(&r.probes[0]);
    let a2 = amp(&r.probes[1]);
    // Complex arithmetic by hand: A_m = a_i e^{-ik x_m} + a_r e^{ik x_m}.
    type C = (f64, f64);
    let mul = |a: C, b: C| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
    let sub = |a: C, b: C| (a.0 - b.0, a.1 - b.1);
    let div = |a: C, b: C| {
        let d = b.0 * b.0 + b.1 * b.1;
        ((a.0 * b.0 + a.1 * b.1) / d, (a.1 * b.0 - a.0 * b.1) / d)
    };
    let e = |x: f64| ((k * x).cos(), (k * x).sin());
    let em = |x: f64| ((k * x).cos(), -(k * x).sin());
    let det = sub(mul(em(x1), e(x2)), mul(e(x1), em(x2)));
    let ai = div(sub(mul(a1, e(x2)), mul(a2, e(x1))), det);
    let ar = div(sub(mul(em(x1), a2), mul(em(x2), a1)), det);
    let kr = (ar.0.hypot(ar.1)) / (ai.0.hypot(ai.1));

    let biesel = sim
        .model
        .wavemaker
        .as_ref()
        .expect("wm")
        .biesel_wave_height(g);
    eprintln!(
        "beach kH = 1 ({scheme}): K_r = {kr:.4} (incident height {:.4}, Biesel {biesel:.4}), window {t0:.1}..{t1:.1} s",
        2.0 * ai.0.hypot(ai.1)
    );
    if strength > 0.0 {
        assert!(kr < 0.05, "K_r = {kr:.4}");
    }
}
