//! Crest kinematics of a BEM run, for the breaking-onset parameter
//! B = u_x / c of Barthelemy et al. (2018, J. Fluid Mech. 841): at every output
//! time from T0 (s), every crest (a local maximum of the free surface above
//! Y_MIN, m) with its x (the vertex of the parabola through the crest node and its
//! neighbours), y and the fluid velocity u_x at the crest node, one line each:
//! `t x y u_x`. The crest speed c follows from tracking x over successive times;
//! B above about 0.85 marks a crest that goes on to break, below it one that recedes.
//!
//! With the environment variable PROBES=FILE, also the case's probe records
//! (`t,P1,...`, every output interval from t = 0), as a run's probes.csv.
//!
//! `RAYON_NUM_THREADS=1 cargo run --release -p bem --example crest_kinematics -- CASE NPW T0 Y_MIN [KEY=VALUE...]`

use bem::Simulation;

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    assert!(
        a.len() >= 4,
        "usage: crest_kinematics CASE NPW T0 Y_MIN [KEY=VALUE...]"
    );
    let case = tank::Case::load(std::path::Path::new(&a[0]), &a[4..]).expect("case");
    let npw: f64 = a[1].parse().expect("nodes per wavelength");
    let t0: f64 = a[2].parse().expect("T0");
    let y_min: f64 = a[3].parse().expect("Y_MIN");
    let mut sim = Simulation::new(&case, Some(npw)).expect("set-up");
    let every = (case.output.interval / sim.dt).round().max(1.0) as u64;
    let mut probes = std::env::var("PROBES").ok().map(|f| {
        let names: Vec<&str> = std::iter::once("t")
            .chain(case.output.probes.iter().map(|p| p.name.as_str()))
            .collect();
        tank::output::SeriesWriter::create(std::path::Path::new(&f), &names).expect("probes")
    });
    loop {
        let flow = sim.flow().expect("flow");
        let _ = sim.model.energy(&flow);
        if let Some(w) = probes.as_mut().filter(|_| sim.steps.is_multiple_of(every)) {
            let mut row = vec![sim.t];
            row.extend(case.output.probes.iter().map(|p| sim.eta_at(p.x)));
            w.row(&row).expect("probe row");
        }
        if sim.steps.is_multiple_of(every) && sim.t >= t0 - 1e-9 {
            let n = &sim.state.nodes;
            for j in 1..n.len() - 1 {
                if n[j].y > y_min && n[j].y >= n[j - 1].y && n[j].y > n[j + 1].y {
                    let u = flow.velocity[flow.boundary.fs_point[j]];
                    // The crest's x: the vertex of the parabola y(x) through the three nodes.
                    let (p0, p1, p2) = (n[j - 1], n[j], n[j + 1]);
                    let d01 = (p1.y - p0.y) / (p1.x - p0.x);
                    let d12 = (p2.y - p1.y) / (p2.x - p1.x);
                    let curv = (d12 - d01) / (p2.x - p0.x);
                    let xv = if curv < 0.0 {
                        0.5 * (p0.x + p1.x) - d01 / (2.0 * curv)
                    } else {
                        p1.x
                    };
                    println!("{:.6} {:.5} {:.5} {:.5}", sim.t, xv, n[j].y, u.x);
                }
            }
        }
        if sim.t >= case.output.t_end - 1e-9 {
            break;
        }
        match sim.step_from(&flow) {
            Ok(None) => {}
            Ok(Some(j)) => {
                let p = sim.state.nodes[j];
                println!("# overturning at x = {:.4} m, t = {:.6} s", p.x, sim.t);
                break;
            }
            Err(e) => {
                println!("# {e}");
                break;
            }
        }
    }
}
