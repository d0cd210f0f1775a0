//! Accuracy per second of the RK4 MEL stepping: linear sloshing (kH = pi/2,
//! A/H = 0.001, 40 nodes per wavelength) over 10 periods at several steps per
//! period; the frequency error against omega^2 = g k tanh kH and the wall time.
//!
//! `cargo run --release -p bem --example time_accuracy -- 15 30 60 120`

use std::time::Instant;

fn main() {
    let spps: Vec<f64> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    for spp in spps {
        let text = format!("[tank]\ndepth = 1.0\nlength = 2.0\n[initial.standing_wave]\namplitude = 0.001\nwavelength = 4.0\n[bem]\nnodes_per_wavelength = 40\nsteps_per_period = {spp}\n[output]\nt_end = 100.0\ninterval = 100.0\n");
        let case = tank::Case::parse(&text, "x", &[]).expect("case");
        let mut sim = bem::Simulation::new(&case, None).expect("sim");
        let t_end = 10.0 * sim.period;
        let start = Instant::now();
        let (mut ts, mut ys) = (Vec::new(), Vec::new());
        loop {
            let f = sim.flow().expect("flow");
            ts.push(sim.t);
            ys.push(-sim.state.nodes[0].y);
            if sim.t >= t_end - 1e-9 {
                break;
            }
            sim.step_from(&f).expect("step");
        }
        let wall = start.elapsed().as_secs_f64();
        let mut up = Vec::new();
        for i in 1..ys.len() {
            if ys[i - 1] < 0.0 && ys[i] >= 0.0 {
                let w = ys[i - 1] / (ys[i - 1] - ys[i]);
                up.push(ts[i - 1] + w * (ts[i] - ts[i - 1]));
            }
        }
        let n = up.len() - 1;
        let omega = 2.0 * std::f64::consts::PI * n as f64 / (up[n] - up[0]);
        let omega0 = tank::theory::omega_from_wavelength(4.0, 1.0, 9.81);
        println!(
            "steps/period {spp:4}: omega error {:+.3e}, {} steps, wall {wall:.2} s",
            omega / omega0 - 1.0,
            sim.steps
        );
    }
}
