use tank::math::Vec2;
fn main() {
    let text = "[tank]\ndepth = 1.0\nlength = 10.0\n[wavemaker.piston]\nstroke = 0.05\nwavelength = 2.0\n[bem]\nnodes_per_wavelength = 22\n[output]\nt_end = 10.0\ninterval = 1.0\n";
    let case = tank::Case::parse(text, "bench", &[]).expect("case");
    let mut sim = bem::Simulation::new(&case, None).expect("sim"); for _ in 0..2 { let f = sim.flow().expect("f"); let e = sim.model.energy(&f); sim.step_from(&f, &e).expect("s"); }
    let mut nodes = sim.state.nodes.clone();
    sim.model.pin_ends(sim.t, &mut nodes);
    let b = bem::mesh::build(&nodes, 1.0, 10.0, sim.model.paddle, sim.model.motion(sim.t), sim.model.spacing);
    let m = b.len();
    let mut worst = (0.0, 0, 0);
    for i in 0..m {
        for e in 0..m {
            let (pa, pb) = b.element(e);
            let (i0, i1) = b.element_points(e);
            if i0 == i || i1 == i { continue; }
            let d = bem::green::distance_to_segment(b.points[i], pa, pb);
            let r = d / (pb - pa).norm();
            if worst.1 == 0 && worst.2 == 0 || r < worst.0 { worst = (r, i, e); }
        }
    }
    println!("M {m} worst d/len {:?} point {:?} element {:?}", worst, b.points[worst.1], b.element(worst.2));
    let t = std::time::Instant::now(); let _s = bem::solve::System::new(&b); println!("new {:?}", t.elapsed()); let t = std::time::Instant::now(); for i in 0..m { for e in 0..m { let (pa, pb) = b.element(e); let _ = std::hint::black_box(bem::green::element_integrals(b.points[i], pa, pb)); } } println!("serial all pairs {:?}", t.elapsed()); let _ = Vec2::zeros();
}
#[allow(dead_code)]
fn unused() {}
