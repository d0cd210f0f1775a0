//! The SPH's scene over a trimmed domain (`sph.domain_end`): the fluid lattice, the
//! end wall's ghosts and the damping zone where the key puts them, and the tank's
//! bottom and paddle as in the whole tank.

use sph::Solver;
use tank::case::Case;
use tank::math::Real;

/// A flap in a 12 m tank at H/dx = 10 with a probe at 2 m.
fn case(extra: &str) -> Case {
    let text = format!(
        r#"name = "trimmed"
[tank]
depth = 1.0
length = 12.0
[wavemaker.flap]
stroke = 0.05
hinge_height = 0.0
wavelength = 2.0
ramp = 1.0
[sph]
resolution = 10
{extra}
[output]
t_end = 20.0
interval = 0.1
[[output.probes]]
name = "p"
x = 2.0
"#
    );
    let c = Case::parse(&text, "t.toml", &[]).unwrap_or_else(|e| panic!("{e}"));
    c.validate("t.toml").unwrap_or_else(|e| panic!("{e}"));
    c
}

#[test]
fn end_wall_and_damping_zone_stand_where_the_key_puts_them() {
    let dx = 0.1;
    let whole = Solver::from_case(&case("domain_end = \"off\"")).expect("whole");
    let s = Solver::from_case(&case("domain_end = 6.0")).expect("trimmed");
    // The fluid: the same lattice, its columns up to x = 6 m only.
    assert_eq!(s.particles(), 60 * 10);
    assert_eq!(whole.particles(), 120 * 10);
    assert!(s.state.r.iter().all(|r| r.x > 0.0 && r.x < 6.0));
    assert!((s.length - 6.0).abs() < 1e-12);
    // The end wall's ghosts lie beyond x = 6 m, in its layers' depth, and those of the
    // whole tank's end wall at 12 m are gone.
    let support = s.eval.kernel.support;
    let beyond: Vec<Real> = s
        .eval
        .ghosts
        .rest_pos
        .iter()
        .map(|p| p.x)
        .filter(|&x| x > 6.0)
        .collect();
    assert!(!beyond.is_empty());
    assert!(beyond.iter().all(|&x| x < 6.0 + support + dx), "{beyond:?}");
    assert!(whole.eval.ghosts.rest_pos.iter().any(|p| p.x > 12.0));
    // The default zone: one wavelength at strength 2, ending at the end wall.
    let d = s.damping.expect("a damping zone");
    let omega = tank::theory::omega_from_wavelength(2.0, 1.0, 9.81);
    assert!((d.start - 4.0).abs() < 1e-12 && (d.length - 2.0).abs() < 1e-12);
    assert!((d.nu_max - 2.0 * omega).abs() < 1e-12 * omega);
    assert!(whole.damping.is_none());
    // The case's own zone, and the key rounded up to a whole dx (6.04 m -> 6.1 m).
    let s = Solver::from_case(&case(
        "domain_end = 6.04\ndamping_length = 1.0\ndamping_strength = 1.5",
    ))
    .expect("trimmed");
    assert_eq!(s.particles(), 61 * 10);
    let d = s.damping.expect("a damping zone");
    assert!((d.start - 5.1).abs() < 1e-9 && (d.nu_max - 1.5 * omega).abs() < 1e-12 * omega);
    // The bottom and the paddle are those of the whole tank over [0, 6] m: the
    // ghosts left of the end wall's are the whole tank's, one for one.
    let left = |g: &Solver, x: Real| -> Vec<(i64, i64)> {
        let mut v: Vec<(i64, i64)> = g
            .eval
            .ghosts
            .rest_pos
            .iter()
            .filter(|p| p.x < x)
            .map(|p| ((p.x * 1e6).round() as i64, (p.y * 1e6).round() as i64))
            .collect();
        v.sort_unstable();
        v
    };
    let trimmed = Solver::from_case(&case("domain_end = 6.0")).expect("trimmed");
    let inner = 6.0 - support - dx;
    assert_eq!(left(&trimmed, inner), left(&whole, inner));
}
