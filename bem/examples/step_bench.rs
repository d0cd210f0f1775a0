//! Wall time of one BEM-MEL time step (four assemblies + LU + the phi_t solve)
//! for a piston tank with about N boundary nodes.
//!
//! `cargo run --release -p bem --example step_bench -- 500 1000 2000`

use std::time::Instant;

fn main() {
    let sizes: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let sizes = if sizes.is_empty() {
        vec![250, 500, 1000, 2000]
    } else {
        sizes
    };
    for n in sizes {
        // A tank of 10 H with a wave of 2 H; free-surface nodes ~ n/2.6 of the total.
        let nfs = n as f64 / 2.25;
        let npw = nfs / 5.0;
        let text = format!(
            "[tank]\ndepth = 1.0\nlength = 10.0\n[wavemaker.piston]\nstroke = 0.05\nwavelength = 2.0\nramp = 2.0\n[bem]\nnodes_per_wavelength = {npw}\n[output]\nt_end = 10.0\ninterval = 1.0\n"
        );
        let case = tank::Case::parse(&text, "bench", &[]).expect("case");
        let mut sim = bem::Simulation::new(&case, None).expect("sim");
        let nodes = sim.model_nodes();
        // Warm up with a step into the motion.
        let steps = if nodes > 1500 { 2 } else { 5 };
        let flow = sim.flow().expect("flow");
        let _monitors = sim.model.energy(&flow);
        sim.step_from(&flow).expect("step");
        let t0 = Instant::now();
        let mut t_solve = 0.0;
        for _ in 0..steps {
            let ts = Instant::now();
            let flow = sim.flow().expect("flow");
            t_solve += ts.elapsed().as_secs_f64();
            let _monitors = sim.model.energy(&flow);
            sim.step_from(&flow).expect("step");
        }
        let per = t0.elapsed().as_secs_f64() / steps as f64;
        // The coupling's sampling: 22 columns 0.1 H apart, 12 levels from the
        // bottom to the surface (the top one H/24 below it), at x = 4-6 H.
        let flow = sim.flow().expect("flow");
        let pts: Vec<tank::math::Vec2> = (0..22)
            .flat_map(|i| {
                let x = 4.0 + 0.1 * i as f64;
                let eta = sim.eta_at(x);
                (0..12).map(move |j| {
                    let s = (j as f64 + 0.5) / 12.0;
                    tank::math::Vec2::new(x, -1.0 + s * (1.0 + eta))
                })
            })
            .collect();
        let ti = Instant::now();
        let reps = 5;
        for _ in 0..reps {
            std::hint::black_box(bem::interior::evaluate(&flow, 9.81, &pts));
        }
        let per_point = ti.elapsed().as_secs_f64() / (reps * pts.len()) as f64;
        println!(
            "nodes {nodes:5}: {per:.4} s per step (first stage incl. phi_t: {:.4} s), interior evaluation {:.1} us per point ({} points), threads {}",
            t_solve / steps as f64,
            per_point * 1e6,
            pts.len(),
            rayon::current_num_threads()
        );
    }
}
