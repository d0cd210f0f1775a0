//! A short coupled run of a small deep-water wave (lambda = 2H, A = 0.05H, kA = 0.16,
//! H/dx = 20): the BEM makes it, the SPH takes it over at x_c = 3H through the
//! moving wall and the overlap [3H, 4H], the end wall at 7H sends it back into the
//! overlap. The run is compared with the coupling's own BEM, whose accuracy for
//! such waves is tested in the bem crate against Biesel's linear theory.

use coupling::Coupled;
use tank::math::{Real, Vec2};
use tank::Case;

const CASE: &str = r#"
name = "coupled_linear"
[tank]
depth = 1.0
length = 7.0
[wavemaker.piston]
stroke = 0.0513        # m: Biesel H/S = 1.95 at kH = pi gives A = 0.05 m
wavelength = 2.0
ramp = 2.27            # s, two periods
[sph]
resolution = 20
[bem]
nodes_per_wavelength = 30
steps_per_period = 30   # the BEM time error is below its mesh error from 30 (bem crate docs)
[coupling]
x_c = 3.0
overlap = 1.0
beach_length = 4.0
sample_dx = 0.1
sample_levels = 12
max_travel = 0.2
[output]
t_end = 12.5
interval = 0.05
"#;

#[test]
fn overlap_follows_the_bem_mass_balances_and_the_reflection_passes() {
    let case = Case::parse(CASE, "coupled_linear.toml", &[]).expect("parses");
    case.validate("coupled_linear.toml").expect("valid");
    let mut c = Coupled::new(&case, None, None).expect("builds");
    let (h, a) = (1.0, 0.05);
    let omega = tank::theory::omega_from_wavelength(2.0, h, 9.81);
    let u_scale = a * omega; // surface orbital speed of linear theory (m/s)
    let (xc, lo) = (3.0, 1.0);
    // The wave front (c_g = 0.88 m/s) passes x_c + L_o near t = 4.5 s + ramp; the
    // reflection from the end wall at 7H is back at x_c + L_o near t = 11.3 s.
    let (t_cmp0, t_cmp1) = (7.0, 10.5);
    let mut max_eta_err: Real = 0.0;
    let mut max_eta_bem: Real = 0.0;
    let mut vel_err2 = 0.0;
    let mut vel_n = 0usize;
    let (mut max_in, mut max_bal): (Real, Real) = (0.0, 0.0);
    let mut max_zone_speed: Real = 0.0;
    let mut max_zone_eta: Real = 0.0;
    let mut next = 0.0;
    let mass0 = c.sph.mass();
    while c.t() < 12.5 {
        c.step().expect("coupled step");
        c.sph.check().expect("SPH stays stable");
        let t = c.t();
        if t < next {
            continue;
        }
        next += 0.05;
        let field = c.sph_field();
        let dm = c.mass_change(&field, mass0);
        max_in = max_in.max(c.mass_in.abs());
        max_bal = max_bal.max((c.mass_in - dm).abs());
        // Elevation in the second half of the overlap (weights 0.95 to 0), SPH's own.
        for &x in &[xc + 0.5 * lo, xc + 0.75 * lo, xc + lo] {
            let es = field.elevation(x - xc).expect("water at the probe");
            max_zone_eta = max_zone_eta.max(es.abs());
            if (t_cmp0..t_cmp1).contains(&t) {
                let eb = c.window.eta_at(x, t);
                max_eta_err = max_eta_err.max((es - eb).abs());
                max_eta_bem = max_eta_bem.max(eb.abs());
            }
        }
        for (r, u) in c.sph.state.r.iter().zip(&c.sph.state.u) {
            let x = xc + r.x;
            if x >= xc && x <= xc + lo {
                max_zone_speed = max_zone_speed.max(u.norm());
                if (t_cmp0..t_cmp1).contains(&t) && x >= xc + 0.5 * lo {
                    let ub = c.window.velocity_at(Vec2::new(x, r.y), t);
                    vel_err2 += (u - ub).norm_squared();
                    vel_n += 1;
                }
            }
        }
    }
    let vel_rms = (vel_err2 / vel_n as Real).sqrt();
    eprintln!(
        "overlap: max |eta_sph - eta_bem| = {max_eta_err:.4e} m (BEM max {max_eta_bem:.4e} m, A = {a}); \
         rms |u_sph - u_bem| = {vel_rms:.4e} m/s (A omega = {u_scale:.4e}); \
         mass: max |in| = {max_in:.4e} kg/m, max |in - change| = {max_bal:.4e} kg/m ({:.3}); \
         zone: max speed {max_zone_speed:.4e} m/s, max |eta| {max_zone_eta:.4e} m; \
         BEM steps {}, SPH steps {}, BEM {:.1} s, SPH {:.1} s",
        max_bal / max_in,
        c.bem.steps,
        c.sph.steps,
        c.bem_time,
        c.sph_time
    );
    // The wave did arrive: the BEM's elevation in the zone is the generated one.
    assert!(max_eta_bem > 0.7 * a, "BEM wave {max_eta_bem}");
    // Tolerances, from the values measured on this test (commit message and report):
    // elevation 0.161 A, velocity rms 0.011 A omega, mass balance 0.015 (0.029 before the
    // strip left of x_c took the SPH's elevation in the strip itself), with a margin of
    // about 1.5 (elevation), 10 (velocity: the second half of the zone is still weighted
    // up to 0.95 toward the BEM) and 1.7 (mass). They can fail: without the relaxation,
    // the depth-averaged wall alone makes, by Biesel's piston function, a wave of
    // T(kH) 2A/(kH) = 0.62 A at kH = pi, an elevation error of about 0.38 A; a wall
    // that does not follow the BEM's flux breaks the mass balance at order 1.
    assert!(max_eta_err < 0.25 * a, "elevation error {max_eta_err}");
    assert!(vel_rms < 0.1 * u_scale, "velocity rms error {vel_rms}");
    assert!(
        max_bal < 0.025 * max_in,
        "mass balance {max_bal} of {max_in}"
    );
    // The reflected wave leaves through the relaxation zone without blowing it up.
    assert!(
        max_zone_speed < 3.0 * u_scale,
        "zone speed {max_zone_speed}"
    );
    assert!(max_zone_eta < 3.0 * a, "zone elevation {max_zone_eta}");
}
