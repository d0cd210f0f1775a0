//! Prints the energy balance of a wave-maker run: E - E0 against the work.
fn main() {
    let hinge: f64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(0.5);
    let kind = if hinge < 0.0 {
        "piston]\n[dummy".to_owned()
    } else {
        format!("flap]\nhinge_height = {hinge}\n[dummy")
    };
    let npw: f64 = std::env::args()
        .nth(2)
        .and_then(|a| a.parse().ok())
        .unwrap_or(25.0);
    let spp: f64 = std::env::args()
        .nth(3)
        .and_then(|a| a.parse().ok())
        .unwrap_or(60.0);
    let text = format!("[tank]\ndepth = 1.0\nlength = 12.0\n[wavemaker.{kind}]\nstroke = 0.04\nwavelength = 6.28\nramp = 4.0\n[bem]\nnodes_per_wavelength = {npw}\nsteps_per_period = {spp}\n[output]\nt_end = 10.0\ninterval = 10.0\n").replace("[dummy]\n", "");
    let case = tank::Case::parse(&text, "x", &[]).expect("case");
    let mut sim = bem::Simulation::new(&case, None).expect("sim");
    let mut e0 = None;
    while sim.t < 8.0 {
        let f = sim.flow().expect("f");
        let e = sim.model.energy(&f);
        sim.account_power(e.power);
        let tot = e.kinetic + e.potential;
        let e0v = *e0.get_or_insert(tot);
        if sim.steps % 20 == 0 {
            println!(
                "t {:.3} KE {:.4e} PE {:.4e} E-E0 {:.5e} W {:.5e} P {:.4e} V {:.8}",
                sim.t,
                e.kinetic,
                e.potential,
                tot - e0v,
                sim.work,
                e.power,
                e.volume
            );
        }
        sim.step_from(&f, &e).expect("s");
    }
}
