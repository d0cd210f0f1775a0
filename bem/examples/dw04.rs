//! DW_04 diagnostics: steepest chord over time.
fn main() {
    let npw: f64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(20.0);
    let rg: u32 = std::env::args()
        .nth(2)
        .and_then(|a| a.parse().ok())
        .unwrap_or(5);
    let sm: u32 = std::env::args()
        .nth(3)
        .and_then(|a| a.parse().ok())
        .unwrap_or(10);
    let tau = 5.0 * (1.0_f64 / 9.81).sqrt();
    let text = format!("[tank]\ndepth = 1.0\nlength = 20.8\n[wavemaker.flap]\nstroke = 0.2\nwavelength = 2.0\nramp = {tau}\n[bem]\nnodes_per_wavelength = {npw}\nbottom_coarsening = 2.0\nregrid_every = {rg}\nsmooth_every = {sm}\n[output]\nt_end = 30.0\ninterval = 0.1\n");
    let case = tank::Case::parse(&text, "x", &[]).expect("case");
    let mut sim = bem::Simulation::new(&case, None).expect("sim");
    let mut next = 0.0;
    loop {
        let f = match sim.flow() {
            Ok(f) => f,
            Err(e) => {
                println!("{e}");
                break;
            }
        };
        let _monitors = sim.model.energy(&f);
        if sim.t >= next {
            next += 0.5;
            let n = &sim.state.nodes;
            let (mut best, mut j) = (0.0, 0);
            for k in 1..n.len() - 2 {
                let d = n[k + 1] - n[k];
                let s = d.y.atan2(d.x).abs();
                if s > best {
                    best = s;
                    j = k;
                }
            }
            let ymax = n.iter().map(|p| p.y).fold(f64::MIN, f64::max);
            println!(
                "t {:.2} steepest chord {:.1} deg at x {:.2}, ymax {:.3}, corner y {:.3}",
                sim.t,
                best.to_degrees(),
                n[j].x,
                ymax,
                n[0].y
            );
        }
        match sim.step_from(&f) {
            Ok(None) => {}
            Ok(Some(j)) => {
                println!("overturn at {:?} t {}", sim.state.nodes[j], sim.t);
                break;
            }
            Err(e) => {
                println!("{e}");
                break;
            }
        }
    }
}
