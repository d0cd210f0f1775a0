//! The adviser's BEM node count (`nwt check`, tank::advice) against the mesh the
//! BEM actually builds, uniform and graded, so that the wall-time and memory
//! estimates rest on the right n.

fn case(bem: &str) -> tank::Case {
    // DW_07's flap (lambda/H = 1, hinge at 0.5 H) in the paper's 23.9 H tank; a
    // t_end of 1 ms so that the adviser's count (at t_end) is the initial mesh.
    let text = format!(
        "[tank]\ndepth = 1.0\nlength = 23.9\n[wavemaker.flap]\nstroke = 0.01\nhinge_height = 0.5\nwavelength = 1.0\nramp = 0.958\n[bem]\n{bem}\n[output]\nt_end = 0.001\ninterval = 0.001\n"
    );
    tank::Case::parse(&text, "advice-nodes", &[]).expect("case")
}

fn compare(bem: &str, tolerance: f64) {
    let c = case(bem);
    let advice = tank::advice::advise(&c, tank::advice::Solver::Bem, None);
    let estimated = advice.bem.as_ref().expect("bem quantities").nodes as f64;
    let built = bem::Simulation::new(&c, None).expect("mesh").model_nodes() as f64;
    eprintln!("[bem] {bem:?}: adviser {estimated}, mesh {built}");
    assert!(
        (estimated - built).abs() <= tolerance * built,
        "{bem}: the adviser counts {estimated} nodes, the BEM builds {built}"
    );
}

#[test]
fn adviser_counts_the_uniform_mesh() {
    compare("nodes_per_wavelength = 30", 0.03);
}

#[test]
fn adviser_counts_the_graded_mesh_with_a_coarse_bottom() {
    compare(
        "nodes_per_wavelength = 30\nbottom_coarsening = 4.0\ncoarse_spacing = 0.25",
        0.05,
    );
}

/// A fixed end of the fine spacing (`bem.fine_end`, as the coupled run's BEM takes
/// it from `coupling.bem_fine_end`): fine to 6 H, graded beyond, in both counts.
#[test]
fn adviser_counts_the_mesh_with_a_fixed_fine_end() {
    compare(
        "nodes_per_wavelength = 30\nbottom_coarsening = 4.0\ncoarse_spacing = 0.25\nfine_end = 6.0",
        0.05,
    );
    // And the fine end does move the mesh: the front's fine region ends at 3 H at
    // t = 0 (front_margin = 3 wavelengths of 1 H), the fixed one at 6 H.
    let front = bem::Simulation::new(
        &case("nodes_per_wavelength = 30\nbottom_coarsening = 4.0\ncoarse_spacing = 0.25"),
        None,
    )
    .expect("mesh")
    .model_nodes();
    let fixed = bem::Simulation::new(
        &case("nodes_per_wavelength = 30\nbottom_coarsening = 4.0\ncoarse_spacing = 0.25\nfine_end = 6.0"),
        None,
    )
    .expect("mesh")
    .model_nodes();
    // 3 H more of fine spacing (90 elements of H/30) in place of about 35 graded
    // ones on the surface, and a few more on the bottom: at least 40 more nodes.
    assert!(
        fixed >= front + 40,
        "fixed fine end {fixed} nodes, front {front}"
    );
}

/// The adviser's BEM step (its step count and wall-time estimate) is the BEM's own:
/// T/steps_per_period or the Courant limit, rounded to land on the output times.
#[test]
fn adviser_takes_the_bems_time_step() {
    for (spp, interval) in [(60.0, 0.05), (30.0, 0.013), (1e-3, 0.2)] {
        let text = format!(
            "[tank]\ndepth = 1.0\nlength = 23.9\n[wavemaker.flap]\nstroke = 0.01\nhinge_height = 0.5\nwavelength = 1.0\nramp = 0.958\n[bem]\nnodes_per_wavelength = 30\nsteps_per_period = {spp}\n[output]\nt_end = 1.0\ninterval = {interval}\n"
        );
        let c = tank::Case::parse(&text, "advice-dt", &[]).expect("case");
        let advice = tank::advice::advise(&c, tank::advice::Solver::Bem, None);
        let estimated = advice.bem.as_ref().and_then(|b| b.dt).expect("dt");
        let sim = bem::Simulation::new(&c, None).expect("mesh");
        assert_eq!(
            estimated, sim.dt,
            "steps_per_period {spp}, interval {interval}: {}",
            sim.dt_rule
        );
    }
}
