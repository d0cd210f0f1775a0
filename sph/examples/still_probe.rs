//! Diagnostic: bottom pressure of still water over time (not a test).
use sph::ghosts::interpolate;
use sph::neighbours::CellGrid;
use sph::Solver;
use tank::case::Case;
use tank::math::{Real, Vec2};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let res: Real = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(20.0);
    let variant = args.get(2).cloned().unwrap_or_default();
    let delta: Real = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(0.1);
    let text = format!("[tank]\ndepth = 1.0\nlength = 2.0\n[sph]\nresolution = {res}\nalpha = 0.02\ndelta = {delta}\n[output]\nt_end = 1.6\ninterval = 0.1\n");
    let c = Case::parse(&text, "x", &[]).unwrap();
    let mut s = Solver::from_case(&c).unwrap();
    if variant == "rho0" {
        for r in s.state.rho.iter_mut() {
            *r = 1000.0;
        }
    }
    let g = 9.81;
    let ts = (1.0 / g as Real).sqrt();
    let mut next = 0.0;
    while s.t < 8.0 * ts {
        if s.t >= next {
            let vol: Vec<Real> = s
                .state
                .rho
                .iter()
                .zip(&s.eval.mass)
                .map(|(r, m)| m / r)
                .collect();
            let grid = CellGrid::build(&s.state.r, s.eval.kernel.support);
            let mut sum = 0.0;
            for i in 1..10 {
                let at = Vec2::new(0.2 * i as Real, -1.0);
                let mut near = vec![];
                grid.for_each_near(at, |j| near.push(j));
                let f = interpolate(
                    near.into_iter(),
                    &s.state.r,
                    &s.state.u,
                    &s.state.rho,
                    &vol,
                    &s.eval.kernel,
                    at,
                )
                .unwrap();
                sum += s.eval.params.pressure(f.rho);
            }
            let ytop = s.state.r.iter().map(|r| r.y).fold(-10.0, Real::max);
            let ymean: Real = s.state.r.iter().map(|r| r.y).sum::<Real>() / s.particles() as Real;
            let vmax = s.state.u.iter().map(|u| u.norm()).fold(0.0, Real::max);
            println!(
                "t*={:.2} p_bottom/rhogH={:.5} ytop/dx={:.3} ymean={:.6} vmax={:.2e}",
                s.t / ts,
                sum / 9.0 / 9810.0,
                ytop / s.dx,
                ymean,
                vmax
            );
            next += 0.5 * ts;
        }
        s.step();
    }
}
