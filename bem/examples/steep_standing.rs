//! A steep standing wave in a closed tank, to see whether its crest overturns.
fn main() {
    let a: f64 = std::env::args()
        .nth(1)
        .and_then(|v| v.parse().ok())
        .unwrap_or(0.2);
    let text = format!("[tank]\ndepth = 1.0\nlength = 2.0\n[initial.standing_wave]\namplitude = {a}\nwavelength = 2.0\n[bem]\nnodes_per_wavelength = 40\n[output]\nt_end = 10.0\ninterval = 0.05\n");
    let case = tank::Case::parse(&text, "x", &[]).expect("case");
    let dir = std::env::temp_dir().join("bem-steep");
    std::fs::create_dir_all(&dir).expect("dir");
    match bem::run_case(&case, &bem::RunOptions::default(), &dir) {
        Ok(s) => println!("{} steps {}", s.status, s.steps),
        Err(e) => println!("error {e}"),
    }
}
