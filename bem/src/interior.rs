//! Evaluation of phi, velocity and pressure at points inside the fluid, from
//! phi(x) = int (G dphi/dn - phi dG/dn) ds (c = 1), accurate close to the
//! boundary by (a) adaptive subdivision of the elements near the point and (b)
//! subtraction of a known field: the linear field phi_L = phi_0 + u_0.(y - x_0)
//! of the nearest boundary node, which the polygon's integral identity
//! reproduces exactly, so that only the small remainder phi - phi_L is integrated.

use rayon::prelude::*;
use tank::math::{Real, Vec2};

use crate::green::gradient_integrals;
use crate::stepping::Flow;

/// The flow at an interior point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointValue {
    /// Velocity potential (m^2/s).
    pub phi: Real,
    /// Velocity (m/s).
    pub velocity: Vec2,
    /// Pressure over density, -(phi_t + |u|^2/2 + g y) (m^2/s^2); NaN if phi_t was not solved.
    pub pressure: Real,
}

/// Evaluates the flow at interior points (in parallel over the points).
pub fn evaluate(flow: &Flow, g: Real, points: &[Vec2]) -> Vec<PointValue> {
    points
        .par_iter()
        .map(|&x| evaluate_one(flow, g, x))
        .collect()
}

/// Evaluates the flow at one interior point.
pub fn evaluate_one(flow: &Flow, g: Real, x: Vec2) -> PointValue {
    let b = &flow.boundary;
    let f = &flow.field;
    let m = b.len();
    // Nearest boundary node: its linear field is subtracted.
    let (k, _) = b
        .points
        .iter()
        .enumerate()
        .map(|(i, p)| (i, (p - x).norm_squared()))
        .fold((0, Real::INFINITY), |a, c| if c.1 < a.1 { c } else { a });
    let x0 = b.points[k];
    let u0 = flow.velocity[k];
    let phi0 = f.phi[k];
    let lin = |y: Vec2| phi0 + u0.dot(&(y - x0));
    let (pt0, have_t) = match &flow.dfield {
        Some(d) => (d.phi[k], true),
        None => (0.0, false),
    };
    let mut phi = lin(x);
    let mut vel = u0;
    let mut phit = pt0;
    for e in 0..m {
        let (i0, i1) = b.element_points(e);
        let (pa, pb) = b.element(e);
        let n = b.normal(e);
        let r = gradient_integrals(x, pa, pb);
        let ql = u0.dot(&n);
        let (dq0, dq1) = (f.q[e][0] - ql, f.q[e][1] - ql);
        let (dp0, dp1) = (f.phi[i0] - lin(pa), f.phi[i1] - lin(pb));
        let v = &r.values;
        phi += v.g0 * dq0 + v.g1 * dq1 - v.h0 * dp0 - v.h1 * dp1;
        vel += r.gg0 * dq0 + r.gg1 * dq1 - r.hg0 * dp0 - r.hg1 * dp1;
        if let Some(d) = &flow.dfield {
            phit += v.g0 * d.q[e][0] + v.g1 * d.q[e][1]
                - v.h0 * (d.phi[i0] - pt0)
                - v.h1 * (d.phi[i1] - pt0);
        }
    }
    let pressure = if have_t {
        -(phit + 0.5 * vel.norm_squared() + g * x.y)
    } else {
        Real::NAN
    };
    PointValue {
        phi,
        velocity: vel,
        pressure,
    }
}
