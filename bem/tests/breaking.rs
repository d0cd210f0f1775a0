//! Overturning crests stop a run cleanly, with the place and time in the
//! status and every file intact.

use bem::{run_case, RunOptions};
use std::path::Path;

fn check_files(dir: &Path, s: &tank::output::Summary, probes: usize, snapshot: f64) {
    let sum: tank::output::Summary =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).expect("summary"))
            .expect("json");
    assert_eq!(sum.status, s.status);
    for (f, cols) in [("probes.csv", 1 + probes), ("energy.csv", 6)] {
        let (h, c) = tank::output::read_csv(&dir.join(f)).expect(f);
        assert_eq!(h.len(), cols, "{f}");
        assert!(
            c.iter().all(|col| col.len() == c[0].len()) && c[0].len() > 10,
            "{f}"
        );
        let t_last = c[0][c[0].len() - 1];
        assert!(
            t_last <= s.t_end + 1e-9 && t_last > s.t_end - 0.1 - 1e-9,
            "{f}: last row at {t_last}, stop at {}",
            s.t_end
        );
    }
    assert!(dir
        .join("surface")
        .join(tank::output::snapshot_name(snapshot))
        .exists());
    assert!(
        dir.join("surface")
            .join(tank::output::snapshot_name(s.t_end))
            .exists(),
        "the surface at the stop"
    );
}

/// A standing wave far beyond the limiting steepness (ka = 0.94 at kH = pi;
/// Penney & Price 1952 give ka about 0.68 for the highest deep-water standing
/// wave) throws a crest at the antinode x = L/2 = H that the run must detect.
#[test]
fn steep_standing_wave_stops_at_its_crest_with_intact_files() {
    let text = r#"
name = "steep standing wave"
[tank]
depth = 1.0
length = 2.0
[initial.standing_wave]
amplitude = 0.3
wavelength = 2.0
[bem]
nodes_per_wavelength = 40
[output]
t_end = 3.0
interval = 0.01
snapshots = [0.2]
[[output.probes]]
name = "centre"
x = 1.0
"#;
    let case = tank::Case::parse(text, "steep.toml", &[]).expect("parses");
    case.validate("steep.toml").expect("valid");
    let dir = std::env::temp_dir().join(format!("bem-steep-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let s = run_case(&case, &RunOptions::default(), &dir)
        .expect("a breaking is a result, not an error");
    eprintln!("steep standing wave: {} after {} steps", s.status, s.steps);
    assert!(
        s.status.starts_with("stopped: overturning at x/H = "),
        "{}",
        s.status
    );
    assert!(s.status.contains(", t sqrt(g/H) = "), "{}", s.status);
    let x: f64 = s.status["stopped: overturning at x/H = ".len()..]
        .split(',')
        .next()
        .expect("x")
        .parse()
        .expect("number");
    assert!(
        (x - 1.0).abs() < 0.05,
        "crest at x/H = {x}, expected the antinode 1"
    );
    check_files(&dir, &s, 1, 0.2);
    std::fs::remove_dir_all(&dir).ok();
}

/// Case DW_04 of Antuono et al. (2011): flap hinged at the bottom, S/H = 0.2,
/// lambda/H = 2, ramp tau sqrt(g/H) = 5, H = 1 m. Its leading crest breaks (the
/// paper: about 13 H from the paddle). The run must stop cleanly at an
/// overturning crest with its files intact; where it breaks is reported, not asserted.
///
/// Measured at 40 nodes per wavelength: "overturning at x/H = 1.872,
/// t sqrt(g/H) = 10.127" (194 steps): a crest near the paddle, not the paper's
/// 13 H. At 20 nodes per wavelength no crest overturns (the steepest chord stays
/// under 35 degrees) and the run fails at the end wall at t = 22.4 s. At 60 nodes
/// per wavelength (`cargo run --release -p bem --example dw04 -- 60`): overturning
/// at x/H = 1.79, t = 3.17 s (40: 1.87, 3.23 s), so the near-paddle crest does not
/// go away with resolution. Biesel gives H/S = 1.378 for this flap (kH = pi): the
/// steady wave H/lambda = 0.138 is 98% of the Stokes limit 0.141, so a leading
/// crest of the ramp transient overturning near the paddle is plausible for
/// potential flow; why the paper's first crest reaches 13 H is open.
/// `BEM_DW04_NPW` sets the resolution.
#[test]
fn dw04_stops_at_an_overturning_crest_with_intact_files() {
    let npw: f64 = std::env::var("BEM_DW04_NPW")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(40.0);
    let tau = 5.0 * (1.0_f64 / 9.81).sqrt();
    let text = format!(
        r#"
name = "DW_04"
[tank]
depth = 1.0
length = 20.8
[wavemaker.flap]
stroke = 0.2
hinge_height = 0.0
wavelength = 2.0
ramp = {tau}
[bem]
nodes_per_wavelength = {npw}
bottom_coarsening = 2.0
[output]
t_end = 30.0
interval = 0.1
snapshots = [1.0, 2.0]
[[output.probes]]
name = "p5"
x = 5.0
"#
    );
    let case = tank::Case::parse(&text, "DW_04.toml", &[]).expect("parses");
    case.validate("DW_04.toml").expect("valid");
    let dir = std::env::temp_dir().join(format!("bem-dw04-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let s = run_case(&case, &RunOptions::default(), &dir)
        .expect("a breaking is a result, not an error");
    eprintln!(
        "DW_04 at {npw} nodes/wavelength: {} after {} steps ({:.1} s wall)",
        s.status, s.steps, s.wall_time
    );
    assert!(
        s.status.starts_with("stopped: overturning at x/H = "),
        "{}",
        s.status
    );
    assert!(s.status.contains(", t sqrt(g/H) = "), "{}", s.status);
    check_files(&dir, &s, 1, 1.0);
    if std::env::var_os("BEM_KEEP").is_none() {
        std::fs::remove_dir_all(&dir).ok();
    } else {
        eprintln!("kept {}", dir.display());
    }
}
