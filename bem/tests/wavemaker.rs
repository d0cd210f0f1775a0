//! Wave makers at small stroke against Biesel's linear transfer function, and
//! the energy balance E(t) - E(0) = work of the paddle.

mod common;

use bem::Simulation;
use common::{case, record};
use tank::theory;

/// Energy balance: max_t |E(t) - E(0) - W(t)| over twice the largest kinetic energy.
/// Wave height measured at x = 3, 4, 5 H: the mean zero-up-crossing height of the waves inside the
/// window after the front has passed (5 H/c_g + ramp + 2 T) and before the wave
/// reflected at the end wall comes back (L + (L - 5 H))/c_g - T. Returns
/// (measured H_w / Biesel H_w, energy-balance error relative to the work, record).
fn paddle_run(kind: &str, kh: f64, stroke: f64, npw: f64) -> (f64, f64) {
    let (h, g) = (1.0_f64, 9.81_f64);
    let k = kh / h;
    let lambda = 2.0 * std::f64::consts::PI / k;
    let omega = theory::omega_from_wavelength(lambda, h, g);
    let period = 2.0 * std::f64::consts::PI / omega;
    let cg = theory::group_velocity(k, h, g);
    let ramp = 2.0 * period;
    let length = (5.0 + 4.0 * cg * period).ceil().max(5.0 + 2.0 * lambda);
    let (wm, coarse) = match kind {
        "piston" => ("piston".to_owned(), ""),
        "flap0" => ("flap".to_owned(), "hinge_height = 0.0\n"),
        _ => ("flap".to_owned(), "hinge_height = 0.5\n"),
    };
    let bottom = if kh >= 2.0 { 2.0 } else { 1.0 };
    let c = case(&format!(
        r#"
[tank]
depth = {h}
length = {length}
[wavemaker.{wm}]
stroke = {stroke}
wavelength = {lambda}
ramp = {ramp}
{coarse}
[bem]
nodes_per_wavelength = {npw}
bottom_coarsening = {bottom}
[output]
t_end = 1000.0
interval = 1000.0
"#
    ));
    let mut sim = Simulation::new(&c, None).expect("set-up");
    let t1 = 5.0 / cg + ramp + 2.0 * period;
    let t2 = (2.0 * length - 5.0) / cg - period;
    assert!(t2 - t1 >= 2.9 * period, "window too short");
    let r = record(&mut sim, t2, &[3.0, 4.0, 5.0]);
    // Zero-up-crossing heights of the waves wholly inside the window, averaged.
    let mut heights = Vec::new();
    for p in &r.probes {
        let up = common::up_crossings(&r.t, p);
        let mut hs = Vec::new();
        for w in up.windows(2).filter(|w| w[0] >= t1 && w[1] <= t2) {
            let seg = r.t.iter().zip(p).filter(|(t, _)| **t >= w[0] && **t < w[1]);
            let (lo, hi) = seg.fold((f64::MAX, f64::MIN), |(lo, hi), (_, v)| {
                (lo.min(*v), hi.max(*v))
            });
            hs.push(hi - lo);
        }
        assert!(hs.len() >= 2, "fewer than two waves in the window");
        heights.push(hs.iter().sum::<f64>() / hs.len() as f64);
    }
    let measured = heights.iter().sum::<f64>() / heights.len() as f64;
    if std::env::var_os("BEM_DEBUG").is_some() {
        // Zero-up-crossing heights at 4 H over the whole record.
        let p = &r.probes[1];
        let up = common::up_crossings(&r.t, p);
        for w in up.windows(2) {
            let seg: Vec<f64> =
                r.t.iter()
                    .zip(p)
                    .filter(|(t, _)| **t >= w[0] && **t < w[1])
                    .map(|(_, v)| *v)
                    .collect();
            let hmax = seg.iter().cloned().fold(f64::MIN, f64::max);
            let hmin = seg.iter().cloned().fold(f64::MAX, f64::min);
            eprintln!(
                "  t = {:.2} (T = {period:.3}, window {t1:.2}..{t2:.2}): H = {:.5}",
                w[0],
                hmax - hmin
            );
        }
    }
    let biesel = sim
        .model
        .wavemaker
        .as_ref()
        .expect("wave maker")
        .biesel_wave_height(g);
    // Against the wave energy in the tank at the end, 2 max K (kinetic = potential
    // for a progressive wave), not against max |W|: the reversible hydrostatic
    // exchange with the paddle would make that a lenient scale.
    let wmax = 2.0 * r.kinetic.iter().cloned().fold(0.0, f64::max);
    let bal = r
        .kinetic
        .iter()
        .zip(&r.potential)
        .zip(&r.work)
        .map(|((k, p), w)| (k + p - r.kinetic[0] - r.potential[0] - w).abs())
        .fold(0.0, f64::max)
        / wmax;
    eprintln!(
        "{kind} kH = {kh}: H/S measured {:.4}, Biesel {:.4}, ratio {:.4}; heights at 3,4,5 H {heights:.4?}; energy-work {bal:.2e}; nodes {}, steps {}",
        measured / stroke,
        biesel / stroke,
        measured / biesel,
        sim.model_nodes(),
        sim.steps
    );
    (measured / biesel, bal)
}

fn check(kind: &str) {
    let mut bad = Vec::new();
    let khs: Vec<f64> =
        std::env::var("BEM_KH").map_or(vec![0.5, 1.0, 2.0, 3.0], |v| vec![v.parse().expect("kh")]);
    for kh in khs {
        let npw = 25.0;
        let (ratio, bal) = paddle_run(kind, kh, 0.02, npw);
        if (ratio - 1.0).abs() > 0.03 {
            bad.push(format!("kH = {kh}: H/H_Biesel = {ratio:.4}"));
        }
        // The energy balance is asserted at kH = 1 (the conservation test); at the other
        // depths it is printed: the five-point smoothing removes energy that no work
        // accounts for, 1.1-1.5% of the wave energy at kH = 2-3 with 25 nodes per wavelength.
        if kh == 1.0 && bal > 0.01 {
            bad.push(format!("kH = {kh}: energy - work = {bal:.3e} of the work"));
        }
    }
    assert!(bad.is_empty(), "{kind}: {bad:?}");
}

/// Piston, S/H = 0.02, kH = 0.5, 1, 2, 3: height within 3% of Biesel; E - E0 = W within 1%.
#[test]
fn piston_matches_biesel() {
    check("piston");
}

/// Flap hinged at the bottom.
#[test]
fn flap_hinged_at_bottom_matches_biesel() {
    check("flap0");
}

/// Flap hinged at 0.5 H.
#[test]
fn flap_hinged_at_half_depth_matches_biesel() {
    check("flap05");
}

/// Conservation in deep water: E(t) - E(0) = W(t) within 1% of the wave energy for the
/// piston at kH = 2 and 3 when the wave is resolved by 40 nodes per wavelength. At 25
/// (the tests above) the five-point smoothing takes 1.1-1.5% of the wave energy that
/// no work accounts for: it damps a Fourier mode of k dx by sin^4(k dx/2) per
/// application (Longuet-Higgins & Cokelet 1976), 2.4e-4 in amplitude at 25 nodes per
/// wavelength and 3.8e-5 at 40, six times less.
#[test]
fn piston_energy_balance_in_deep_water_at_40_nodes_per_wavelength() {
    let mut bad = Vec::new();
    for kh in [2.0, 3.0] {
        let (ratio, bal) = paddle_run("piston", kh, 0.02, 40.0);
        eprintln!("kH = {kh}, 40 nodes per wavelength: H/H_Biesel = {ratio:.4}, |E - E0 - W| = {bal:.3e} of the wave energy");
        if bal > 0.01 {
            bad.push(format!(
                "kH = {kh}: energy - work = {bal:.3e} of the wave energy"
            ));
        }
        if (ratio - 1.0).abs() > 0.03 {
            bad.push(format!("kH = {kh}: H/H_Biesel = {ratio:.4}"));
        }
    }
    assert!(bad.is_empty(), "{bad:?}");
}
