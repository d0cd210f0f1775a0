//! A short coupled run of a small deep-water wave (lambda = 2H, A = 0.05H, kA = 0.16,
//! H/dx = 20): the BEM makes it, the SPH takes it over at x_c = 3H through the
//! moving wall and the overlap [3H, 4H], the end wall at 7H sends it back into the
//! overlap. The run is compared with the coupling's own BEM, whose accuracy for
//! such waves is tested in the bem crate against Biesel's linear theory.

use coupling::Coupled;
use sph::probes::ProbeField;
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

/// The mass balance of a coupled run, sampled: the largest |mass in| and the largest
/// |mass in - the SPH domain's mass change| (kg/m).
struct Balance {
    mass0: Real,
    max_in: Real,
    max_bal: Real,
}

impl Balance {
    fn new(c: &Coupled) -> Self {
        Self {
            mass0: c.sph.mass(),
            max_in: 0.0,
            max_bal: 0.0,
        }
    }

    fn sample(&mut self, c: &Coupled, field: &ProbeField<'_>) {
        let dm = c.mass_change(field, self.mass0);
        self.max_in = self.max_in.max(c.mass_in.abs());
        self.max_bal = self.max_bal.max((c.mass_in - dm).abs());
    }
}

#[test]
fn overlap_follows_the_bem_mass_balances_and_the_reflection_passes() {
    follows_balances_and_passes(&[]);
}

#[test]
fn buffer_follows_the_bem_balances_and_the_reflection_passes() {
    follows_balances_and_passes(&["coupling.boundary=\"buffer\""]);
}

fn follows_balances_and_passes(set: &[&str]) {
    let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    let case = Case::parse(CASE, "coupled_linear.toml", &set).expect("parses");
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
    let mut bal = Balance::new(&c);
    let mut max_zone_speed: Real = 0.0;
    let mut max_zone_eta: Real = 0.0;
    let mut next = 0.0;
    while c.t() < 12.5 {
        c.step().expect("coupled step");
        c.sph.check().expect("SPH stays stable");
        let t = c.t();
        if t < next {
            continue;
        }
        next += 0.05;
        let field = c.sph_field();
        bal.sample(&c, &field);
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
    let (max_in, max_bal) = (bal.max_in, bal.max_bal);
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
    // elevation 0.157 A, velocity rms 0.011 A omega, mass balance 0.019 (0.029 before the
    // strip left of x_c took the SPH's elevation in the strip itself; 0.015 with linear
    // instead of cubic interpolation between the sampling columns, which on the packet
    // at H/dx = 50 gave 0.022 against the cubic's 0.003), with a margin of about 1.6
    // (elevation), 10 (velocity: the second half of the zone is still weighted up to
    // 0.95 toward the BEM) and 1.3 (mass). They can fail: without the relaxation,
    // the depth-averaged wall alone makes, by Biesel's piston function, a wave of
    // T(kH) 2A/(kH) = 0.62 A at kH = pi, an elevation error of about 0.38 A; a wall
    // that does not follow the BEM's flux breaks the mass balance at order 1.
    // The buffer (`coupling.boundary = "buffer"`) is held to the same bounds; measured:
    // elevation 0.138 A, velocity rms 0.010 A omega, mass balance 0.020 (0.144 A, 0.010,
    // 0.021 before the BEM's velocity was extrapolated below its first level; the SPH domain's
    // mass taken with each particle spread over a kernel support: spread over its own
    // cell, 0.062, the error of a fraction of a particle's mass per row across x_c; a
    // buffer sliding its particles along their rows instead of moving them with the
    // BEM's flow, 0.24).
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

/// The same tank with `coupling.wake_elevation`: the SPH sleeps until the BEM's wave
/// reaches the coupling boundary. Against the run that is awake from t = 0 (the
/// reference, itself tested above against the BEM), the sleeping run must skip
/// exactly the SPH steps before it woke, wake when the BEM's surface first departs
/// from still water by the threshold, and then carry the same wave: the only water
/// motion it leaves out is the BEM's before the wake, under the threshold.
#[test]
fn sleeping_sph_wakes_with_the_wave_and_then_carries_the_same_wave() {
    let t_end = 8.0;
    let thr = 0.002; // m, 0.04 A
    let awake_case = Case::parse(CASE, "coupled_linear.toml", &[]).expect("parses");
    let sleep_case = Case::parse(
        CASE,
        "coupled_linear.toml",
        &[format!("coupling.wake_elevation={thr}")],
    )
    .expect("parses");
    sleep_case.validate("coupled_linear.toml").expect("valid");
    let mut awake = Coupled::new(&awake_case, None, None).expect("builds");
    let mut sleep = Coupled::new(&sleep_case, None, None).expect("builds");
    assert_eq!(awake.woke_at, Some(0.0));
    assert_eq!(sleep.woke_at, None);
    let (xc, a) = (3.0, 0.05);
    let probes = [xc + 0.5, xc + 1.0, xc + 2.0, xc + 3.0];
    let (mut max_diff, mut max_eta): (Real, Real) = (0.0, 0.0);
    let mut bal = Balance::new(&sleep);
    let mut next = 0.0;
    while awake.t() < t_end {
        awake.step().expect("awake step");
        sleep.step().expect("sleeping step");
        sleep.sph.check().expect("SPH stays stable");
        assert!((awake.t() - sleep.t()).abs() < 1e-9, "clocks agree");
        if sleep.woke_at.is_none() {
            // Asleep: still water, wall at rest, no step taken.
            assert_eq!(sleep.sph.steps, 0);
            assert_eq!(sleep.wall_x(), xc);
        }
        if awake.t() < next {
            continue;
        }
        next += 0.05;
        let (fa, fs) = (awake.sph_field(), sleep.sph_field());
        for &x in &probes {
            let ea = fa.elevation(x - xc).expect("water");
            let es = fs.elevation(x - xc).expect("water");
            max_diff = max_diff.max((ea - es).abs());
            max_eta = max_eta.max(ea.abs());
        }
        bal.sample(&sleep, &fs);
    }
    let (max_in, max_bal) = (bal.max_in, bal.max_bal);
    let woke = sleep.woke_at.expect("the wave woke the SPH");
    let skipped = (woke / sleep.sph.dt).round() as i64;
    eprintln!(
        "woke at {woke:.3} s (BEM max |eta| asleep {:.3e} m, mass asleep {:.3e} kg/m); \
         SPH steps {} vs {} awake; max |eta_sleep - eta_awake| = {max_diff:.3e} m \
         (max |eta| {max_eta:.3e} m, threshold {thr}); mass balance {max_bal:.3e} of {max_in:.3e}",
        sleep.eta_while_asleep, sleep.mass_while_asleep, sleep.sph.steps, awake.sph.steps,
    );
    // It slept while the BEM's surface at the boundary stayed under the threshold,
    // and it skipped exactly the steps before then.
    assert!(sleep.eta_while_asleep <= thr);
    assert!(woke > 1.0, "woke at {woke} s");
    assert!(
        (awake.sph.steps as i64 - sleep.sph.steps as i64 - skipped).abs() <= 1,
        "steps {} + {skipped} vs {}",
        sleep.sph.steps,
        awake.sph.steps
    );
    // The wave did arrive, and the sleeping run carries it. The motion it leaves out
    // is the BEM's before the wake, under the threshold in elevation; in a linear wave
    // that makes a difference of the same order downstream. Measured: 1.19e-3 m, 0.6
    // of the threshold (0.024 A); the bound is the threshold itself. A run that woke
    // late, or whose wall jolted at the wake, would be off by a fraction of A.
    assert!(max_eta > 0.7 * a, "wave {max_eta}");
    assert!(max_diff < thr, "difference {max_diff}");
    // The mass balance from the wake on, with the awake run's tolerance (measured
    // 0.94%; awake, 1.5%).
    assert!(
        max_bal < 0.025 * max_in,
        "mass balance {max_bal} of {max_in}"
    );
}

/// The buffer when the BEM stops (as it does when the wave overturns in the BEM's
/// sponge, beyond the overlap): its flow is brought to rest over a quarter period, a
/// wall at rest at x_c then closes the SPH domain, and the SPH goes on alone. Here
/// the stop is called while the wave fills the overlap (t = 7.5 s: the front passed
/// x_c + L_o near 6.8 s), at the full speed of its flow. What must hold: the SPH
/// stays stable through the ramp and the closing, and the waves it still holds stay
/// waves (no speed above the running test's bound, 3 A omega); after the closing no
/// particle is left of the wall and the domain's mass is constant (a closed tank); the
/// mass balance holds up to the stop with the running buffer's bound.
#[test]
fn buffer_brought_to_rest_and_closed_when_the_bem_stops() {
    let set = vec!["coupling.boundary=\"buffer\"".to_string()];
    let case = Case::parse(CASE, "coupled_linear.toml", &set).expect("parses");
    let mut c = Coupled::new(&case, None, None).expect("builds");
    let omega = tank::theory::omega_from_wavelength(2.0, 1.0, 9.81);
    let u_scale = 0.05 * omega;
    let (t_stop, t_end) = (7.5, 9.0);
    let mut bal = Balance::new(&c);
    let mut bal_at_stop: Real = 0.0;
    let mut closed: Option<(Real, Real)> = None; // (t, SPH mass) at the closing
    let mut max_speed_after: Real = 0.0;
    let mut next = 0.0;
    while c.t() < t_end {
        if c.bem_stopped.is_none() && c.t() >= t_stop {
            bal_at_stop = bal.max_bal;
            let x = c.spec.x_c + c.spec.overlap + 0.5;
            c.stop_bem(x, c.bem.t).expect("the stop is accepted");
        }
        c.step().expect("coupled step");
        c.sph
            .check()
            .expect("SPH stays stable through the ramp and the closing");
        if let (None, Some(tc)) = (closed, c.buffer_log.closed_at) {
            closed = Some((tc, c.sph.mass()));
        }
        if let Some((_, m_closed)) = closed {
            assert!(c.buffer.is_none(), "the buffer is gone once closed");
            // (to rounding: the particles are reordered, and with them the sum)
            let dm = (c.sph.mass() - m_closed).abs();
            assert!(dm < 1e-12 * m_closed, "a closed tank keeps its mass: {dm}");
            let top = c
                .sph
                .state
                .u
                .iter()
                .fold(0.0 as Real, |m, u| m.max(u.norm()));
            max_speed_after = max_speed_after.max(top);
        }
        if c.t() < next {
            continue;
        }
        next += 0.05;
        bal.sample(&c, &c.sph_field());
    }
    let (max_in, max_bal) = (bal.max_in, bal.max_bal);
    let (tc, _) = closed.expect("the buffer was closed");
    let left = c.sph.state.r.iter().filter(|r| r.x < 0.0).count();
    eprintln!(
        "stop at {t_stop} s, closed at {tc:.4} s (stop time {:.4} s); mass: max |in| = {max_in:.4e} kg/m, \
         max |in - change| up to the stop {bal_at_stop:.4e} kg/m ({:.3}), over the whole run {max_bal:.4e} ({:.3}); \
         largest speed after the closing {max_speed_after:.4e} m/s (A omega = {u_scale:.4e}); \
         particles left of the wall {left}; log {:?}",
        c.stop_time,
        bal_at_stop / max_in,
        max_bal / max_in,
        c.buffer_log
    );
    // Closed one ramp after the stop (within an SPH step of it).
    assert!(
        (tc - (t_stop + c.stop_time)).abs() < 2.0 * c.sph.dt,
        "closed at {tc}"
    );
    assert_eq!(left, 0, "particles left of the wall at x_c");
    assert!(
        max_speed_after < 3.0 * u_scale,
        "speed after the closing {max_speed_after}"
    );
    // Up to the stop, the running buffer's bound. Over the ramp the flux is the BEM's
    // last level scaled down, with the BEM's surface held where it was: not the BEM's
    // flux any more but a made-up one, whose balance with the SPH is measured (0.025
    // over the whole run, 0.020 up to the stop) and reported by the runs, not held to the coupling's bound.
    assert!(
        bal_at_stop < 0.025 * max_in,
        "mass balance up to the stop {bal_at_stop} of {max_in}"
    );
}

/// The mass correction's law (`coupling.mass_correction_time` = tau): the imbalance
/// D = (the SPH domain's mass change) - `mass_in` is fed back as the velocity
/// -D / (rho0 (H + eta) tau) through x_c, so an imbalance decays as exp(-t/tau). Here,
/// with the wave in the overlap, 10 kg/m (four particles at H/dx = 20, half the
/// largest inflow of the running test) is added to `mass_in` at t_k, as if the BEM's
/// flux had brought that much more: the SPH domain must take it in through x_c at that
/// rate, and stay stable. The decay is measured against the background
/// D(t_k) (the imbalance the buffer itself makes, up to 0.3 kg/m on this wave).
#[test]
fn mass_correction_takes_an_imbalance_in_at_its_rate() {
    let tau = 0.1;
    let set = vec![
        "coupling.boundary=\"buffer\"".to_string(),
        format!("coupling.mass_correction_time={tau}"),
    ];
    let case = Case::parse(CASE, "coupled_linear.toml", &set).expect("parses");
    case.validate("coupled_linear.toml").expect("valid");
    let mut c = Coupled::new(&case, None, None).expect("builds");
    let rho0 = 1000.0;
    let (t_k, kick) = (5.0, 10.0);
    let mass0 = c.sph.mass();
    let imbalance = |c: &Coupled| c.mass_change(&c.sph_field(), mass0) - c.mass_in;
    while c.t() < t_k {
        c.step().expect("coupled step");
    }
    let before = imbalance(&c);
    let moved0 = c.mass_corrected;
    c.mass_in += kick;
    let t0 = c.t();
    // The elevation the first step's correction is made with (the BEM's window moves on).
    let eta = c.window.eta_at(c.spec.x_c, t0);
    let mut du_first = None;
    let mut at = [(1.0, 0.0), (2.0, 0.0), (4.0, 0.0)];
    for (k, d) in at.iter_mut() {
        while c.t() < t0 + *k * tau {
            c.step().expect("coupled step");
            c.sph.check().expect("SPH stays stable");
            du_first.get_or_insert(c.mass_correction);
        }
        // What is left of the kick, as a fraction of it.
        *d = -(imbalance(&c) - before) / kick;
    }
    let du = du_first.expect("stepped");
    let moved = c.mass_corrected - moved0;
    let du_law = kick / (rho0 * (1.0 + eta) * tau);
    eprintln!(
        "background imbalance {before:.3} kg/m; left of the kick after 1, 2, 4 tau: {:.3} {:.3} {:.3} \
         (exp: {:.3} {:.3} {:.3}); first correction velocity {du:.4} m/s (law {du_law:.4}); \
         moved by the correction {moved:.3} kg/m",
        at[0].1,
        at[1].1,
        at[2].1,
        (-1.0 as Real).exp(),
        (-2.0 as Real).exp(),
        (-4.0 as Real).exp()
    );
    // The first step's velocity is the law's, D there being the background less the
    // kick (to rounding).
    let du_expect = du_law - before / (rho0 * (1.0 + eta) * tau);
    assert!(
        (du - du_expect).abs() < 1e-9 * du_law,
        "first correction velocity {du} against {du_expect}"
    );
    // Measured: 0.399, 0.126, 0.016 of the kick left after 1, 2 and 4 tau against
    // exp(-k) = 0.368, 0.135, 0.018, and 10.19 kg/m moved by the correction. The bound,
    // 0.1 of the kick, is three times the largest of those differences and about three
    // times the buffer's own imbalance on this wave (0.3 kg/m); without the correction
    // all of the kick stays (1.0), and a law off by a factor of 2 in tau leaves 0.61 or
    // 0.14 after one tau.
    for (k, left) in at {
        let expect = (-k as Real).exp();
        assert!(
            (left - expect).abs() < 0.1,
            "after {k} tau, {left} of the kick left (exp(-{k}) = {expect})"
        );
    }
}
