//! Interior evaluation against a known harmonic field, phi = e^{ky} cos kx, at
//! points half an element length from the boundary.

use bem::interior;
use bem::mesh::{build, Paddle, WallSpacing};
use bem::solve::{BoundaryField, System};
use bem::stepping::Flow;
use tank::math::Vec2;
use tank::wavemaker::RigidMotion;

const K: f64 = 1.3;

fn phi(p: Vec2) -> f64 {
    (K * p.y).exp() * (K * p.x).cos()
}
fn grad(p: Vec2) -> Vec2 {
    Vec2::new(
        -K * (K * p.y).exp() * (K * p.x).sin(),
        K * (K * p.y).exp() * (K * p.x).cos(),
    )
}

/// A tank 3 x 1 with a wavy free surface (y = 0.05 sin x) and n/3 elements per unit length.
fn flow(solved: bool, n: usize) -> (Flow, f64) {
    let fs: Vec<Vec2> = (0..=n)
        .map(|j| {
            let x = 3.0 * j as f64 / n as f64;
            Vec2::new(x, 0.05 * x.sin())
        })
        .collect();
    let ds = 3.0 / n as f64;
    let sp = WallSpacing {
        vertical: ds,
        bottom: ds,
        bottom_grading: None,
    };
    let b = build(&fs, 1.0, 3.0, Paddle::None, RigidMotion::fixed(), sp);
    let exact = BoundaryField {
        phi: b.points.iter().map(|&p| phi(p)).collect(),
        q: (0..b.len())
            .map(|e| {
                let (pa, pb) = b.element(e);
                let nn = b.normal(e);
                [grad(pa).dot(&nn), grad(pb).dot(&nn)]
            })
            .collect(),
    };
    let field = if solved {
        System::new(&b).solve(&exact).expect("solve")
    } else {
        exact
    };
    let velocity = b.points.iter().map(|&p| grad(p)).collect();
    (
        Flow {
            t: 0.0,
            boundary: b,
            field,
            dfield: None,
            velocity,
            node_rate: vec![],
            phi_rate: vec![],
        },
        ds,
    )
}

fn max_error(f: &Flow, h: f64) -> (f64, f64) {
    // Points half an element below the free surface, above the bottom, beside the walls.
    let mut pts = Vec::new();
    for i in 1..30 {
        let x = 0.1 * i as f64;
        pts.push(Vec2::new(x + 0.26 * h, 0.05 * x.sin() - 0.5 * h));
        pts.push(Vec2::new(x + 0.5 * h, -1.0 + 0.5 * h));
    }
    for i in 1..9 {
        let y = -0.1 * i as f64;
        pts.push(Vec2::new(0.5 * h, y));
        pts.push(Vec2::new(3.0 - 0.5 * h, y - 0.025));
    }
    let vals = interior::evaluate(f, 9.81, &pts);
    let umax = pts.iter().map(|&p| grad(p).norm()).fold(0.0, f64::max);
    let mut eu: f64 = 0.0;
    let mut ep: f64 = 0.0;
    for (p, v) in pts.iter().zip(&vals) {
        eu = eu.max((v.velocity - grad(*p)).norm());
        ep = ep.max((v.phi - phi(*p)).abs());
    }
    (eu / umax, ep)
}

/// With the exact boundary data, the interior velocity half an element from the
/// boundary is within 1e-3 of the field's maximum velocity.
///
/// Measured 3.65e-4 (at (1.613, 0.025), under the free surface). With only the
/// nearest node's linear field subtracted it was 1.11e-3 (at (0.113, -0.020)):
/// the O(h^2 phi'') error of the linear interpolation of the data on the
/// elements next to the point; the second-order Taylor field removes it.
#[test]
fn interior_velocity_near_the_boundary_exact_data() {
    let (f, h) = flow(false, 60);
    let (eu, ep) = max_error(&f, h);
    eprintln!("interior (exact boundary data): velocity error {eu:.2e} of max, phi error {ep:.2e}");
    assert!(eu < 1e-3, "{eu:.3e}");
}

/// The same error, points always half an element from the boundary, falls at
/// second order with the element length (measured 3.65e-4, 9.12e-5, 2.28e-5 at
/// 60, 120, 240 free-surface elements: ratios 4.0): ratio above 3 per halving.
#[test]
fn interior_velocity_error_is_second_order() {
    let e: Vec<f64> = [60, 120]
        .iter()
        .map(|&n| {
            let (f, h) = flow(false, n);
            max_error(&f, h).0
        })
        .collect();
    eprintln!(
        "interior error at 60, 120 elements: {:.3e} {:.3e}",
        e[0], e[1]
    );
    assert!(e[0] / e[1] > 3.0, "{e:?}");
}

/// With the boundary data solved by the BEM (phi given on the free surface,
/// dphi/dn on the walls), the same points within 1e-3 too.
#[test]
fn interior_velocity_near_the_boundary_solved_data() {
    let (f, h) = flow(true, 60);
    let (eu, ep) = max_error(&f, h);
    eprintln!(
        "interior (solved boundary data): velocity error {eu:.2e} of max, phi error {ep:.2e}"
    );
    assert!(eu < 1e-3, "{eu:.3e}");
}
