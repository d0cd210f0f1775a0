//! dE/dt (finite difference) against the paddle power.
fn main() {
    let hinge: f64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(0.5);
    let text = format!("[tank]\ndepth = 1.0\nlength = 12.0\n[wavemaker.flap]\nhinge_height = {hinge}\nstroke = 0.04\nwavelength = 6.28\nramp = 4.0\n[bem]\nnodes_per_wavelength = 25\nsteps_per_period = 120\nsmooth_every = 0\nregrid_every = 0\n[output]\nt_end = 10.0\ninterval = 10.0\n");
    let case = tank::Case::parse(&text, "x", &[]).expect("case");
    let mut sim = bem::Simulation::new(&case, None).expect("sim");
    let mut hist = Vec::new();
    while sim.t < 7.0 {
        let f = sim.flow().expect("f");
        let e = sim.model.energy(&f);
        let m = sim.model.motion(sim.t);
        hist.push((
            sim.t,
            e.kinetic + e.potential,
            e.power,
            m.omega,
            m.alpha,
            e.kinetic,
            e.potential,
        ));
        sim.step_from(&f, &e).expect("s");
    }
    for i in (1..hist.len() - 1).step_by(6) {
        let (t, _, p, om, al, _, _) = hist[i];
        if t < 4.5 {
            continue;
        }
        let dedt = (hist[i + 1].1 - hist[i - 1].1) / (hist[i + 1].0 - hist[i - 1].0);
        let dk = (hist[i + 1].5 - hist[i - 1].5) / (hist[i + 1].0 - hist[i - 1].0);
        println!("t {t:.3} dE/dt {dedt:+.5e} P {p:+.5e} diff {:+.4e} dK/dt {dk:+.4e} omega {om:+.4e} alpha {al:+.4e}", dedt - p);
    }
}
