//! Runs a paper case with the BEM through `run_case` and prints the summary.
//!
//! `cargo run --release -p bem --example paper_case -- CASE NPW OUT [LENGTH_H [STEPS_PER_PERIOD [COARSE_H]]]`
//! with CASE one of DW_03, DW_07; LENGTH_H overrides the tank length (in H);
//! COARSE_H > 0 turns on the variable spacing (`bem.coarse_spacing`, in H; the
//! other keys at their defaults: fine nodes up to c_g t + 3 lambda, growth 1.05).
//! DW_03: flap at the bottom, S/H = 0.1, lambda/H = 2, tau sqrt(g/H) = 5, run to
//! t sqrt(g/H) = 20. DW_07: flap hinged at 0.5 H, S/H = 0.01, lambda/H = 1,
//! tau sqrt(g/H) = 3, run to t sqrt(g/H) = 30.08.

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let name = args.get(1).map_or("DW_03", String::as_str).to_owned();
    let npw: f64 = args.get(2).and_then(|v| v.parse().ok()).unwrap_or(30.0);
    let out = std::path::PathBuf::from(args.get(3).map_or("/tmp/bem-case", String::as_str));
    let ts = (1.0_f64 / 9.81).sqrt();
    let (stroke, hinge, lambda, tau, t_end, length, bottom) = match name.as_str() {
        "DW_07" => (0.01, 0.5, 1.0, 3.0 * ts, 30.08 * ts, 23.9, 4.0),
        _ => (0.1, 0.0, 2.0, 5.0 * ts, 20.0 * ts, 12.0, 2.0),
    };
    let length: f64 = args.get(4).and_then(|v| v.parse().ok()).unwrap_or(length);
    let spp: f64 = args.get(5).and_then(|v| v.parse().ok()).unwrap_or(60.0);
    let coarse: f64 = args.get(6).and_then(|v| v.parse().ok()).unwrap_or(0.0);
    let text = format!(
        "name = \"{name}\"\n[tank]\ndepth = 1.0\nlength = {length}\n[wavemaker.flap]\nstroke = {stroke}\nhinge_height = {hinge}\nwavelength = {lambda}\nramp = {tau}\n[bem]\nnodes_per_wavelength = {npw}\nbottom_coarsening = {bottom}\nsteps_per_period = {spp}\ncoarse_spacing = {coarse}\n[output]\nt_end = {t_end}\ninterval = 0.1\nsnapshots = [{t_end}]\n[[output.probes]]\nname = \"x3\"\nx = 3.0\n"
    );
    let case = tank::Case::parse(&text, &name, &[]).expect("case");
    case.validate(&name).expect("valid");
    std::fs::create_dir_all(&out).expect("out");
    let s = bem::run_case(&case, &bem::RunOptions::default(), &out).expect("run");
    println!(
        "{name} npw {npw}: {} nodes {:?} steps {} dt {:.5} wall {:.1} s threads {} -> {}",
        s.status,
        s.nodes,
        s.steps,
        s.dt,
        s.wall_time,
        s.threads,
        out.display()
    );
}
