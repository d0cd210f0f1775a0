//! Checks phi_t from the second solve against a time difference of interior phi.
use tank::math::Vec2;
fn main() {
    let hinge: f64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(0.5);
    let kind = if hinge < 0.0 {
        "piston".to_owned()
    } else {
        format!("flap]\nhinge_height = {hinge}\n[dummy")
    };
    let text = format!("[tank]\ndepth = 1.0\nlength = 8.0\n[wavemaker.{kind}]\nstroke = 0.04\nwavelength = 3.0\nramp = 1.0\n[bem]\nnodes_per_wavelength = 30\n[output]\nt_end = 10.0\ninterval = 10.0\n").replace("[dummy]\n", "");
    let case = tank::Case::parse(&text, "x", &[]).expect("case");
    let mut sim = bem::Simulation::new(&case, None).expect("sim");
    while sim.t < 1.3 {
        let f = sim.flow().expect("f");
        let e = sim.model.energy(&f);
        sim.step_from(&f, &e).expect("s");
    }
    let pts = [
        Vec2::new(0.3, -0.3),
        Vec2::new(0.1, -0.2),
        Vec2::new(1.0, -0.5),
        Vec2::new(0.05, -0.7),
    ];
    let f0 = sim.flow().expect("f");
    let v0 = bem::interior::evaluate(&f0, 9.81, &pts);
    let dt = sim.dt;
    let e = sim.model.energy(&f0);
    sim.step_from(&f0, &e).expect("s");
    let f1 = sim.flow().expect("f");
    let v1 = bem::interior::evaluate(&f1, 9.81, &pts);
    for i in 0..pts.len() {
        let fd = (v1[i].phi - v0[i].phi) / dt;
        // phi_t = -(p + |u|^2/2 + g y)
        let pt0 = -(v0[i].pressure + 0.5 * v0[i].velocity.norm_squared() + 9.81 * pts[i].y);
        let pt1 = -(v1[i].pressure + 0.5 * v1[i].velocity.norm_squared() + 9.81 * pts[i].y);
        println!(
            "{:?}: fd {fd:.6e}, solved avg {:.6e}",
            pts[i],
            0.5 * (pt0 + pt1)
        );
    }
}
