//! `nwt analyse` end to end on a synthetic run: probe records built from known
//! incident and reflected linear waves (dispersion relation, not the solvers), so
//! Hm0 and K_r are known.

use std::path::PathBuf;
use std::process::Command;

const G: f64 = 9.81;

fn wavenumber(omega: f64, h: f64) -> f64 {
    let mut k = omega * omega / G;
    for _ in 0..100 {
        let t = (k * h).tanh();
        k -= (G * k * t - omega * omega) / (G * t + G * k * h * (1.0 - t * t));
    }
    k
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("nwt-analyse-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("scratch");
    d
}

#[test]
fn analyse_recovers_hm0_and_a_known_reflection() {
    let dir = scratch("kr");
    let case = dir.join("case.toml");
    std::fs::write(
        &case,
        "[tank]\ndepth = 1.0\nlength = 20.0\n[output]\nt_end = 409.6\ninterval = 0.05\n\
         [[output.probes]]\nname = \"a\"\nx = 2.0\n[[output.probes]]\nname = \"b\"\nx = 2.4\n\
         [[output.probes]]\nname = \"c\"\nx = 3.1\n",
    )
    .expect("case");
    // 8192 samples at 0.05 s; the rectangular window with 7 segments of 2048 samples
    // (df = 1/102.4 Hz) keeps each line in its bin, where the split is exact.
    let (dt, n, h, kr) = (0.05, 8192usize, 1.0, 0.2);
    let df = 1.0 / (2048.0 * dt);
    let comps = [
        (0.02, 40.0, 0.3, 1.2),
        (0.03, 52.0, -1.0, 0.4),
        (0.01, 70.0, 2.2, -2.0),
    ];
    let xs = [2.0, 2.4, 3.1];
    let mut csv = String::from("t,a,b,c\n");
    for i in 0..n {
        let t = i as f64 * dt;
        csv.push_str(&format!("{t}"));
        for &x in &xs {
            let eta: f64 = comps
                .iter()
                .map(|&(a, m, p, q)| {
                    let w = 2.0 * std::f64::consts::PI * m * df;
                    let k = wavenumber(w, h);
                    a * (w * t - k * x + p).cos() + kr * a * (w * t + k * x + q).cos()
                })
                .sum();
            csv.push_str(&format!(",{eta:.12e}"));
        }
        csv.push('\n');
    }
    std::fs::write(dir.join("probes.csv"), csv).expect("probes");
    let st = Command::new(env!("CARGO_BIN_EXE_nwt"))
        .args(["analyse"])
        .arg(&dir)
        .args([
            "--segments",
            "7",
            "--window",
            "rectangular",
            "--reflection",
            "a,b,c",
            "--case",
        ])
        .arg(&case)
        .args(["--band", "0.3,0.8"])
        .output()
        .expect("runs");
    assert!(
        st.status.success(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    let out = dir.join("analysis");
    for f in [
        "spectra.csv",
        "parameters.csv",
        "reflection.csv",
        "analysis.md",
        "spectra.png",
        "reflection.png",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let md = std::fs::read_to_string(out.join("analysis.md")).expect("md");
    assert!(
        md.contains("7 segments of 2048 samples") && md.contains("rectangular window"),
        "{md}"
    );
    let refl = std::fs::read_to_string(out.join("reflection.csv")).expect("csv");
    let first = refl.lines().next().expect("header");
    let k: f64 = first
        .rsplit("= ")
        .next()
        .and_then(|v| v.trim().parse().ok())
        .expect("K_r");
    assert!((k - kr).abs() < 1e-6, "K_r = {k}: {first}");
    // Hm0 at probe a: the variance of incident plus reflected waves at x = 2, by the
    // lines' amplitudes |a e^{-ikx+ip} + K a e^{ikx+iq}|.
    let var: f64 = comps
        .iter()
        .map(|&(a, m, p, q)| {
            let w = 2.0 * std::f64::consts::PI * m * df;
            let kx = wavenumber(w, h) * 2.0;
            let (re, im) = (
                a * (p - kx).cos() + kr * a * (q + kx).cos(),
                a * (p - kx).sin() + kr * a * (q + kx).sin(),
            );
            0.5 * (re * re + im * im)
        })
        .sum();
    let par = std::fs::read_to_string(out.join("parameters.csv")).expect("csv");
    let row = par.lines().find(|l| l.starts_with("a,")).expect("row a");
    let hm0: f64 = row
        .split(',')
        .nth(1)
        .and_then(|v| v.parse().ok())
        .expect("hm0");
    assert!((hm0 / (4.0 * var.sqrt()) - 1.0).abs() < 1e-6, "Hm0 {hm0}");
    // Bad input: one probe is no split.
    let st = Command::new(env!("CARGO_BIN_EXE_nwt"))
        .arg("analyse")
        .arg(&dir)
        .args(["--reflection", "a"])
        .output()
        .expect("runs");
    assert_eq!(st.status.code(), Some(2));
    let _ = std::fs::remove_dir_all(&dir);
}
