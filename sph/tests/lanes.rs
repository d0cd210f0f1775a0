//! The pair loops as the solver runs them (on SIMD lanes, over the points sorted by
//! cell, in bands) against the plain one-neighbour-at-a-time reference of eq. (5),
//! and their results the same bits on every kind of lanes and banding.

use sph::equations::{first_pass, second_pass, Fields, Rates};
use sph::lanes::{Best, Scalar};
use sph::{Solver, State};
use tank::case::Case;
use tank::math::{Real, Vec2};

fn standing(resolution: u32) -> Solver {
    let text = format!(
        "[tank]\ndepth = 1.0\nlength = 1.0\n[initial.standing_wave]\namplitude = 0.05\n[sph]\nresolution = {resolution}\n[output]\nt_end = 1.0\ninterval = 0.01\n"
    );
    let c = Case::parse(&text, "test.toml", &[]).expect("parses");
    c.validate("test.toml").expect("valid");
    Solver::from_case(&c).expect("scene")
}

/// The rates of the solver's evaluator against `first_pass` and `second_pass` over
/// neighbour lists found by brute force, on a standing wave 40 steps in (particles
/// off the lattice, ghosts on three walls): every component within 1e-11 of the
/// largest magnitude of that component (the two differ only in the order of the sums).
#[test]
fn lane_passes_match_the_plain_reference() {
    let mut s = standing(24);
    for _ in 0..40 {
        s.step();
    }
    let y = s.state.clone();
    let fast: Vec<Rates> = s.eval.rates(s.t, &y).to_vec();
    let (eval, n) = (&s.eval, y.r.len());
    let g = &eval.ghosts;
    let p = &eval.params;
    let r: Vec<Vec2> = y.r.iter().chain(&g.pos).copied().collect();
    let u: Vec<Vec2> = y.u.iter().chain(&g.u).copied().collect();
    let rho: Vec<Real> = y.rho.iter().chain(&g.rho).copied().collect();
    let pr: Vec<Real> = y
        .rho
        .iter()
        .map(|&d| p.pressure(d))
        .chain(g.p.iter().copied())
        .collect();
    let vol: Vec<Real> = y
        .rho
        .iter()
        .zip(&eval.mass)
        .map(|(d, m)| m / d)
        .chain(std::iter::repeat_n(p.mass / p.rho0, g.len()))
        .collect();
    let f = Fields {
        r: &r,
        u: &u,
        rho: &rho,
        p: &pr,
        vol: &vol,
    };
    let support2 = eval.kernel.support2();
    let lists: Vec<Vec<u32>> = (0..n)
        .map(|i| {
            (0..r.len())
                .filter(|&j| j != i && (r[i] - r[j]).norm_squared() < support2)
                .map(|j| j as u32)
                .collect()
        })
        .collect();
    let mut grad: Vec<Vec2> = (0..n)
        .map(|i| first_pass(i, &lists[i], &f, &eval.kernel).grad_rho)
        .collect();
    grad.extend_from_slice(&g.grad_rho);
    let slow: Vec<Rates> = (0..n)
        .map(|i| second_pass(i, &lists[i], &f, &grad, &eval.kernel, p))
        .collect();
    let scale = |c: &dyn Fn(&Rates) -> Real| slow.iter().map(|x| c(x).abs()).fold(0.0, Real::max);
    type Component<'a> = (&'a str, &'a dyn Fn(&Rates) -> Real);
    let comps: [Component; 5] = [
        ("dr.x", &|x: &Rates| x.dr.x),
        ("dr.y", &|x: &Rates| x.dr.y),
        ("du.x", &|x: &Rates| x.du.x),
        ("du.y", &|x: &Rates| x.du.y),
        ("drho", &|x: &Rates| x.drho),
    ];
    for (name, c) in comps {
        let sc = scale(c);
        let worst = fast
            .iter()
            .zip(&slow)
            .map(|(a, b)| (c(a) - c(b)).abs())
            .fold(0.0, Real::max);
        assert!(
            sc > 0.0 && worst <= 1e-11 * sc,
            "{name}: {worst:e} of {sc:e}"
        );
    }
}

/// Twenty steps give the same state bit for bit on the machine's SIMD lanes, on AVX2 and
/// lane by lane, and with bands of 64 points instead of the default.
#[test]
fn same_bits_on_any_lanes_and_any_banding() {
    let run = |lanes: Best, band: Option<usize>| -> State {
        let mut s = standing(30);
        s.eval.lanes = lanes;
        if let Some(b) = band {
            s.eval.band_points = b;
        }
        for _ in 0..20 {
            s.step();
        }
        s.state
    };
    let best = run(Best::detect(), None);
    assert!(
        best == run(Best::Scalar(Scalar), None),
        "{:?} against lane by lane",
        Best::detect()
    );
    // On an AVX-512 machine, the AVX2 lanes too.
    #[cfg(target_arch = "x86_64")]
    if let Some(a) = sph::lanes::Avx2::new() {
        assert!(
            best == run(Best::Avx2(a), None),
            "AVX2 against {:?}",
            Best::detect()
        );
    }
    assert!(best == run(Best::detect(), Some(64)), "bands of 64 points");
}
