//! The vorticity written with the particles (VTK and particles/<t>.csv): the
//! renormalized SPH curl of a velocity field whose curl is known exactly.

use sph::Solver;
use tank::case::Case;
use tank::math::{Real, Vec2};

/// A tank of still water given the velocity of a solid-body rotation about
/// (x0, y0), u = Omega (-(y - y0), x - x0), whose vorticity is 2 Omega everywhere,
/// and a shear u = (S y, 0), whose vorticity is -S. The renormalized gradient is
/// exact for linear fields wherever the kernel support is full of fluid, so away
/// from the walls and the surface (beyond one support, 3h) the curl is to round-off
/// (asserted to 1e-9 of the exact value); within a support of the free-slip walls,
/// where the mirrored ghosts carry a different field, it is only bounded.
#[test]
fn curl_of_rotation_and_shear_is_exact_in_the_interior() {
    let c = Case::parse(
        "[tank]\ndepth = 1.0\nlength = 2.0\n[sph]\nresolution = 30\n[output]\nt_end = 1.0\ninterval = 0.1\n",
        "vorticity.toml",
        &[],
    )
    .expect("parses");
    c.validate("vorticity.toml").expect("valid");
    let (x0, y0, omega, shear) = (1.0, -0.5, 0.7, 1.3);
    for (name, field, exact) in [
        (
            "rotation",
            Box::new(move |r: Vec2| Vec2::new(-omega * (r.y - y0), omega * (r.x - x0)))
                as Box<dyn Fn(Vec2) -> Vec2>,
            2.0 * omega,
        ),
        (
            "shear",
            Box::new(move |r: Vec2| Vec2::new(shear * r.y, 0.0)),
            -shear,
        ),
    ] {
        let mut s = Solver::from_case(&c).expect("scene");
        let r = s.state.r.clone();
        for (u, p) in s.state.u.iter_mut().zip(&r) {
            *u = field(*p);
        }
        let (_, w) = s.surface_and_vorticity();
        let support = s.eval.kernel.support;
        let (mut interior, mut worst) = (0, 0.0 as Real);
        for (p, wi) in r.iter().zip(&w) {
            let inside =
                p.x > support && p.x < 2.0 - support && p.y > -1.0 + support && p.y < -support;
            if inside {
                interior += 1;
                worst = worst.max((wi - exact).abs());
            } else {
                assert!(
                    wi.is_finite() && wi.abs() < 10.0 * exact.abs(),
                    "{name}: {wi} at {p:?}"
                );
            }
        }
        eprintln!("{name}: {interior} interior particles, largest |curl - exact| = {worst:.3e}");
        assert!(interior > 500, "{name}: too few interior particles");
        assert!(worst < 1e-9 * exact.abs(), "{name}: curl off by {worst}");
    }
}
