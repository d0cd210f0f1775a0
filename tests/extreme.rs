//! The extreme and stiff cases of `cases/extreme/`, through
//! `nwt report stability`, which runs each at a coarse resolution for a short
//! time: each must complete with every output finite, the mass conserved, the
//! density and speed within the weak-compressibility guards and the energy
//! bounded by the work put in, or stop with the diagnosis asked for.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("nwt-extreme-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Parses stability.csv (the last column, the quoted status, may hold commas).
fn table(path: &Path) -> Vec<HashMap<String, String>> {
    let text = std::fs::read_to_string(path).expect("stability.csv");
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .expect("header")
        .split(',')
        .map(str::to_owned)
        .collect();
    lines
        .map(|l| {
            let (head, status) = l.split_once(",\"").expect("quoted status");
            let mut f: Vec<String> = head.split(',').map(str::to_owned).collect();
            f.push(status.trim_end_matches('"').to_owned());
            assert_eq!(f.len(), header.len(), "{l}");
            header.iter().cloned().zip(f).collect()
        })
        .collect()
}

/// Every number in every CSV of a run is finite; returns (files, numbers) checked.
fn all_finite(dir: &Path) -> (usize, usize) {
    let mut files = vec![dir.join("probes.csv"), dir.join("energy.csv")];
    if let Ok(rd) = std::fs::read_dir(dir.join("surface")) {
        files.extend(rd.flatten().map(|e| e.path()));
    }
    let mut n = 0;
    for f in &files {
        let (_, cols) =
            tank::output::read_csv(f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        for (c, col) in cols.iter().enumerate() {
            for (r, v) in col.iter().enumerate() {
                assert!(v.is_finite(), "{}: row {r} column {c} is {v}", f.display());
                n += 1;
            }
        }
    }
    (files.len(), n)
}

/// The positions (x, y) of a `.vtu` written by tank::vtk (binary, UInt64 headers).
fn vtu_positions(path: &Path) -> Vec<(f64, f64)> {
    use base64::Engine as _;
    let text = std::fs::read_to_string(path).expect("vtu");
    let doc = roxmltree::Document::parse(&text).expect("xml");
    let node = doc
        .descendants()
        .find(|n| n.attribute("Name") == Some("position"))
        .expect("position array");
    let bytes = base64::engine::general_purpose::STANDARD
        .decode(node.text().expect("data").trim())
        .expect("base64");
    let v: Vec<f64> = bytes[8..]
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes")))
        .collect();
    v.chunks_exact(3).map(|p| (p[0], p[1])).collect()
}

/// Every particle of every snapshot of an SPH run lies inside the tank: above
/// the bottom, below the top of the walls, before the end wall, and in front of
/// the paddle's face at the snapshot's time (sph::solver::depth_behind_paddle,
/// in the paddle's frame). Returns (snapshots, particle places) checked.
fn particles_inside(dir: &Path, particles: usize) -> (usize, usize) {
    let case = tank::Case::parse(
        &std::fs::read_to_string(dir.join("case.toml")).expect("case.toml"),
        "case.toml",
        &[],
    )
    .expect("case");
    let (h, g, l) = (case.depth(), case.gravity(), case.tank.length);
    let top = case.tank.freeboard();
    let spec = case.wavemaker.as_ref().expect("a wave maker");
    let wm = tank::wavemaker::Wavemaker::new(spec, h, g);
    let paddle = sph::solver::Paddle {
        body: 0,
        hinge_y: -h + wm.hinge_height().unwrap_or(0.0),
    };
    let pvd = std::fs::read_to_string(dir.join("particles.pvd")).expect("pvd");
    let doc = roxmltree::Document::parse(&pvd).expect("pvd xml");
    let (mut snaps, mut places) = (0, 0);
    for ds in doc.descendants().filter(|n| n.has_tag_name("DataSet")) {
        let t: f64 = ds.attribute("timestep").expect("t").parse().expect("t");
        let file = dir.join(ds.attribute("file").expect("file"));
        let m = wm.motion(t);
        let pts = vtu_positions(&file);
        assert_eq!(pts.len(), particles, "{}", file.display());
        for &(x, y) in &pts {
            let r = tank::Vec2::new(x, y);
            let behind = sph::solver::depth_behind_paddle(&paddle, &m, r);
            assert!(
                x.is_finite() && y.is_finite() && y > -h && y < top && x < l && behind <= 0.0,
                "{}: particle at ({x}, {y}) at t = {t}: outside the tank or {behind} m behind the paddle",
                file.display()
            );
            places += 1;
        }
        snaps += 1;
    }
    (snaps, places)
}

fn num(row: &HashMap<String, String>, k: &str) -> f64 {
    row[k]
        .parse()
        .unwrap_or_else(|e| panic!("{} {k} = {:?}: {e}", row["case"], row[k]))
}

#[test]
fn extreme_cases_complete_or_stop_with_a_diagnosis() {
    let out = scratch("stability");
    let t0 = std::time::Instant::now();
    let st = Command::new(env!("CARGO_BIN_EXE_nwt"))
        .args(["report", "stability", "--threads", "2", "--out"])
        .arg(&out)
        .output()
        .expect("runs");
    assert!(
        st.status.success(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    eprintln!("nwt report stability: {:.1} s", t0.elapsed().as_secs_f64());
    assert!(out.join("README.md").is_file());
    let rows = table(&out.join("stability.csv"));
    let slugs: Vec<String> = rows
        .iter()
        .map(|r| {
            let f = r["file"]
                .trim_start_matches("extreme/")
                .trim_end_matches(".toml");
            if r["solver"] == "bem" && f == "dw_04_breaking" {
                "dw_04_breaking_bem".to_owned()
            } else {
                f.to_owned()
            }
        })
        .collect();
    assert_eq!(rows.len(), 9, "{slugs:?}");
    for (row, slug) in rows.iter().zip(&slugs) {
        let status = &row["status"];
        let dir = out.join("runs").join(slug);
        // No NaN anywhere (a guard stops before a NaN is written).
        let (files, numbers) = all_finite(&dir);
        let summary: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(dir.join("summary.json")).expect("summary"),
        )
        .expect("json");
        assert_eq!(&summary["status"], status.as_str());
        let t = num(row, "time_reached");
        eprintln!("{slug}: {status} ({files} files, {numbers} numbers finite)");
        // The last energy row is at or before the time reached, within one output interval.
        let (_, e) = tank::output::read_csv(&dir.join("energy.csv")).expect("energy");
        let t_last = *e[0].last().expect("rows");
        assert!(
            t_last <= t + 1e-9,
            "{slug}: energy row at {t_last} after the stop {t}"
        );
        if row["solver"] == "sph" {
            let (snaps, places) = particles_inside(&dir, num(row, "particles_or_nodes") as usize);
            eprintln!("{slug}: {places} particle places in {snaps} snapshots inside the tank");
            assert!(snaps >= 2, "{slug}: {snaps} particle snapshots");
            // Fixed particle masses: the mass can only change if particles are lost.
            assert!(num(row, "mass_or_volume_drift").abs() < 1e-12, "{slug}");
            // Unless a guard stopped it, the density and speed stayed within the
            // weak-compressibility guards (0.05 + gH/c0^2, c0/3). A guard-stopped
            // run has, at its last step, the failure that stopped it, and possibly
            // others: the guard reports the first failure of the lowest particle id.
            let c0_factor = if slug == "c0_40" { 40.0 } else { 10.0 };
            if !status.starts_with("stopped: unstable") {
                assert!(
                    num(row, "max_density_deviation") <= 0.05 + 1.0 / (c0_factor * c0_factor),
                    "{slug}"
                );
                assert!(num(row, "max_speed_over_c0") <= 1.0 / 3.0, "{slug}");
            }
            // Energy bounded by the work put in: E(t) - E(0) - W(t) may exceed zero
            // by the still tank's own relaxation (measured by the control run with
            // the paddle at rest) plus 5% of the largest |W| (the ghost forces'
            // work at H/dx 4-14 is resolved to a few % of the hydrostatic part).
            // Not for the flap at +-26.6 degrees: its expected end is a blow-up of the
            // jet at its face, which the density guard stops; whether the last output
            // before the stop falls before or after the jet's energy jump is decided
            // by round-off (the same code with delta changed by 2e-7 gives an excess
            // of 0 or 0.78 m^4/s^2, W = 0.5), so no bound holds there.
            let bounded = slug != "flap_hinge_half_large_angle";
            let excess = num(row, "energy_above_work");
            // "-": no control was run, E - E0 - W never went above zero.
            let still = if row["still_energy_rise"] == "-" {
                assert!(
                    excess <= 0.0,
                    "{slug}: no control run for an excess {excess}"
                );
                0.0
            } else {
                num(row, "still_energy_rise")
            };
            let scale = num(row, "work_scale");
            assert!(scale > 0.0, "{slug}: no work measured");
            assert!(
                !bounded || excess <= still + 0.05 * scale,
                "{slug}: E - E0 - W reached {excess:.3e}, more than the still-tank rise {still:.3e} + 5% of |W| {scale:.3e}"
            );
        } else {
            assert!(
                num(row, "mass_or_volume_drift") < 1e-3,
                "{slug}: volume drift"
            );
        }
        let overturn_x = || -> f64 {
            status["stopped: overturning at x/H = ".len()..]
                .split(',')
                .next()
                .expect("x")
                .parse()
                .expect("number")
        };
        match slug.as_str() {
            // The flap at +-26.6 degrees throws a jet up its face whose thin tip
            // leaves the weakly compressible regime: a guarded stop that names the
            // particle and the quantity (density; before the paddle's contact
            // correction, a contact-line particle behind the face stopped it earlier).
            "flap_hinge_half_large_angle" => {
                assert!(
                    status.starts_with("stopped: unstable at t = ")
                        && status.contains("particle ")
                        && (status.contains("density deviation")
                            || status.contains("inside the paddle or behind it")),
                    "{slug}: {status}"
                );
                assert!(t > 0.5, "{slug}: stopped at {t} s");
            }
            // The BEM overturns DW_04's near-paddle crest (BENCHMARKS.md: x/H = 1.87,
            // t sqrt(g/H) = 10.13 at 40 nodes per wavelength in the 20.8 H tank).
            "dw_04_breaking_bem" => {
                assert!(
                    status.starts_with("stopped: overturning at x/H = "),
                    "{status}"
                );
                let x = overturn_x();
                assert!((1.5..2.2).contains(&x), "overturning at x/H = {x}");
                let tnd = num(row, "t_nd_reached");
                assert!((9.5..10.7).contains(&tnd), "t sqrt(g/H) = {tnd}");
            }
            // 147% of the Stokes limit: overturns, nearer the paddle and earlier
            // than DW_04 (98%).
            "bem_steep_breaking" => {
                assert!(
                    status.starts_with("stopped: overturning at x/H = "),
                    "{status}"
                );
                let x = overturn_x();
                assert!((0.8..1.8).contains(&x), "overturning at x/H = {x}");
                let tnd = num(row, "t_nd_reached");
                assert!(tnd < 10.0, "t sqrt(g/H) = {tnd}");
            }
            _ => {
                assert_eq!(status, "completed", "{slug}");
                assert_eq!(row["outcome"], "completed");
                let asked = num(row, "t_end_requested");
                assert!(
                    (t - asked).abs() < num(row, "t_end_requested") * 0.02,
                    "{slug}: {t} of {asked} s"
                );
            }
        }
    }
    let _ = std::fs::remove_dir_all(&out);
}
