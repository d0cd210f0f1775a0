//! A solitary wave made by the BEM (Goring's piston, H/d = 0.2) entering the SPH
//! through the coupling's buffer at x_c = 8 d, on a flat bottom and over a 1:20
//! slope from x = 11 d, against the pure BEM over the whole tank: the crest's height
//! at three of the SPH's probes and its speed between the first and the last. The
//! BEM's Goring wave is itself tested against the theory in the bem crate (its height
//! within 1%, its speed sqrt(g (d + H)) within 1%).
//!
//! A wave of translation carries a net mass flux (here 1030 kg/m through x_c), which
//! a regular wave does not: the buffer makes a particle each time a band of its left
//! edge has taken in dx^2 of the BEM's water, and the SPH domain's mass change follows
//! the BEM's flux through x_c to 0.2% of it. A buffer that only moved its particles
//! without making new ones would let in none of it: the mass balance below would fail
//! at order one. The SPH sleeps until the BEM's surface near x_c departs from still
//! water by 1% of H (`coupling.wake_elevation`), which halves its steps.

use coupling::Coupled;
use tank::math::Real;
use tank::Case;

const CASE: &str = r#"
name = "coupled_solitary"
[tank]
depth = 1.0
length = 18.0
[wavemaker.solitary]
height = 0.2
[sph]
resolution = 20
[bem]
nodes_per_wavelength = 40
[coupling]
x_c = 8.0
overlap = 2.0
beach_length = 8.0
bem_length = 30.0
boundary = "buffer"
wake_elevation = 0.002
[output]
t_end = 7.5
interval = 0.05
"#;

/// Crest time and height from a sampled record: the least-squares parabola through
/// the samples around the highest one that stand above 0.9 of it (a solitary wave of
/// H/d = 0.2 is above 0.9 H for 0.25 s either side of its crest: 50 SPH samples, 11
/// BEM levels), so that the SPH's particle noise on its surface averages out.
fn crest(t: &[Real], e: &[Real]) -> (Real, Real) {
    let i = (0..e.len())
        .max_by(|&a, &b| e[a].total_cmp(&e[b]))
        .expect("record");
    let top = 0.9 * e[i];
    let lo = (0..=i)
        .rev()
        .take_while(|&k| e[k] >= top)
        .last()
        .expect("i");
    let hi = (i..e.len()).take_while(|&k| e[k] >= top).last().expect("i");
    assert!(
        hi - lo >= 4 && lo > 0 && hi + 1 < e.len(),
        "crest not inside the record"
    );
    // Normal equations of e = a + b s + c s^2, s = t - t_i.
    let mut m = [[0.0; 3]; 3];
    let mut r = [0.0; 3];
    for k in lo..=hi {
        let s = t[k] - t[i];
        let p = [1.0, s, s * s];
        for a in 0..3 {
            r[a] += p[a] * e[k];
            for b in 0..3 {
                m[a][b] += p[a] * p[b];
            }
        }
    }
    let det = |m: &[[Real; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(&m);
    let coef = |col: usize| {
        let mut q = m;
        for (row, v) in q.iter_mut().zip(r) {
            row[col] = v;
        }
        det(&q) / d
    };
    let (a, b, c) = (coef(0), coef(1), coef(2));
    let s = -0.5 * b / c;
    (t[i] + s, a + b * s + c * s * s)
}

/// On the flat bottom (H/dx = 20, A/dx = 4): the crest at x = 10.5, 12 and 13.5 m
/// within 1% of the pure BEM's (measured 0.86-0.88% high) and its speed from 10.5 to
/// 13.5 m within 1% (measured 0.83% slow), the mass balance within 1% of the inflow
/// (measured 0.20%). The SPH's crest is the SPH's own at this resolution: the BEM's
/// flow is handed over whole, and the difference does not grow from the first probe
/// to the last.
#[test]
fn solitary_wave_enters_the_sph_through_the_buffer() {
    run(&[], 0.01);
}

/// Over a 1:20 slope from x = 11 m (the coupling zone, to 10.05 m, over the flat
/// part; the probes at 12 and 13.5 m over 0.95 and 0.875 d): the crest within 1.5% of
/// the pure BEM's, its speed within 1%, the mass balance within 1%. Measured: 1.30%,
/// 0.73%, 0.83% high, the speed 0.52% slow, the balance 0.21%. The bound on the
/// height is the flat test's 1% plus the 0.44% by which the SPH's crest at the first
/// probe, before the toe, differs between the flat and the sloping runs (where the
/// wave reflected by the slope reaches it; the cause is not isolated).
#[test]
fn solitary_wave_enters_the_sph_over_a_slope() {
    run(
        &["tank.bottom=[[0.0, -1.0], [11.0, -1.0], [18.0, -0.65]]".to_string()],
        0.015,
    );
}

/// The coupled run of `CASE` with `extra` overrides against the pure BEM; the crest
/// heights must agree within `height_tol` (relative).
fn run(extra: &[String], height_tol: Real) {
    let set = extra.to_vec();
    let case = Case::parse(CASE, "coupled_solitary.toml", &set).expect("parses");
    case.validate("coupled_solitary.toml").expect("valid");
    let probes = [10.5, 12.0, 13.5];
    let t_end: Real = 7.5;
    let sample = 0.01;
    // The pure BEM over the whole tank.
    let mut pure = case.clone();
    pure.coupling = None;
    let mut bem = bem::Simulation::new(&pure, None).expect("BEM set-up");
    let (mut tb, mut eb) = (vec![], vec![vec![]; probes.len()]);
    while bem.t < t_end {
        let flow = bem.flow().expect("BEM flow");
        assert!(bem.step_from(&flow).expect("BEM step").is_none());
        tb.push(bem.t);
        for (k, &x) in probes.iter().enumerate() {
            eb[k].push(bem.eta_at(x));
        }
    }
    let start = std::time::Instant::now();
    let mut c = Coupled::new(&case, None, None).expect("builds");
    let (mut tc, mut ec) = (vec![], vec![vec![]; probes.len()]);
    let mass0 = c.sph.mass();
    let mut max_in: Real = 0.0;
    let mut max_bal: Real = 0.0;
    let mut next = sample;
    while c.t() < t_end {
        let t1 = (c.t() + c.sph.dt).min(next);
        c.step_to(t1).expect("coupled step");
        c.sph.check().expect("SPH stays stable");
        if c.t() < next - 1e-9 {
            continue;
        }
        next += sample;
        let field = c.sph_field();
        tc.push(c.t());
        for (k, &x) in probes.iter().enumerate() {
            ec[k].push(c.eta(&field, x));
        }
        let dm = c.mass_change(&field, mass0);
        max_in = max_in.max(c.mass_in.abs());
        max_bal = max_bal.max((c.mass_in - dm).abs());
    }
    let wall = start.elapsed().as_secs_f64();
    eprintln!(
        "{set:?} coupled: {wall:.1} s wall, SPH steps {}, BEM steps {}, buffer {:?}; mass in {max_in:.3} kg/m, max |in - change| {max_bal:.3} ({:.4})",
        c.sph.steps,
        c.bem.steps,
        c.buffer_log,
        max_bal / max_in
    );
    let mut res = vec![];
    for k in 0..probes.len() {
        let (t_b, h_b) = crest(&tb, &eb[k]);
        let (t_c, h_c) = crest(&tc, &ec[k]);
        eprintln!(
            "x = {}: BEM crest {h_b:.5} m at {t_b:.4} s; coupled {h_c:.5} m at {t_c:.4} s; height ratio {:.4}",
            probes[k],
            h_c / h_b
        );
        res.push((t_b, h_b, t_c, h_c));
    }
    for k in 1..probes.len() {
        let d = probes[k] - probes[k - 1];
        let vb = d / (res[k].0 - res[k - 1].0);
        let vc = d / (res[k].2 - res[k - 1].2);
        eprintln!(
            "speed {}..{}: BEM {vb:.4} m/s, coupled {vc:.4} m/s, ratio {:.4}",
            probes[k - 1],
            probes[k],
            vc / vb
        );
    }
    let (first, last) = (res[0], res[probes.len() - 1]);
    let d = probes[probes.len() - 1] - probes[0];
    let (vb, vc) = (d / (last.0 - first.0), d / (last.2 - first.2));
    eprintln!(
        "speed {}..{}: BEM {vb:.4} m/s, coupled {vc:.4} m/s, ratio {:.4}",
        probes[0],
        probes[probes.len() - 1],
        vc / vb
    );
    for (k, &(_, h_b, _, h_c)) in res.iter().enumerate() {
        assert!(h_b > 0.19, "x = {}: the BEM's wave {h_b}", probes[k]);
        assert!(
            (h_c / h_b - 1.0).abs() < height_tol,
            "x = {}: crest {h_c} against {h_b}",
            probes[k]
        );
    }
    assert!(
        (vc / vb - 1.0).abs() < 0.01,
        "crest speed {vc} against {vb}"
    );
    assert!(
        max_bal < 0.01 * max_in,
        "mass balance {max_bal} of {max_in}"
    );
}
