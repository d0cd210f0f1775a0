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

#[test]
fn analyse_measures_each_generated_component_by_least_squares() {
    // A record made of the case's own components, with the band [1.2, 1.3) fp at 0.9
    // of its amplitude: the fit returns 0.81 of the target variance there and 1
    // elsewhere (the record holds nothing else, so to the solve's rounding), and the
    // same fit of the linear series 1 everywhere. The header is renamed (the time
    // and the probes under other names): columns are read by position.
    let dir = scratch("components");
    let case_path = dir.join("case.toml");
    std::fs::write(
        &case_path,
        "[tank]\ndepth = 1.0\nlength = 30.0\n\
         [wavemaker.spectrum]\nkind = \"jonswap\"\nhs = 0.05\ntp = 3.1928\ncomponents = 40\nseed = 3\n\
         [output]\nt_end = 400.0\ninterval = 0.1\n\
         [[output.probes]]\nname = \"a\"\nx = 2.0\n[[output.probes]]\nname = \"b\"\nx = 5.0\n",
    )
    .expect("case");
    let case = tank::Case::load(&case_path, &[]).expect("case loads");
    let Some(tank::case::WavemakerSpec::Spectrum(spec)) = &case.wavemaker else {
        panic!("a spectrum case");
    };
    let sea = tank::sea::Sea::new(spec, 1.0, G);
    let fp = sea.peak_frequency();
    let (dt, n) = (0.1, 4000usize);
    let mut csv = String::from("time_s,eta_a,eta_b\n");
    for i in 0..n {
        let t = i as f64 * dt;
        csv.push_str(&format!("{t}"));
        for x in [2.0, 5.0] {
            let eta: f64 = sea
                .components
                .iter()
                .map(|c| {
                    let s = if c.f >= 1.2 * fp && c.f < 1.3 * fp {
                        0.9
                    } else {
                        1.0
                    };
                    s * c.amplitude * (c.omega * t - c.k * x + c.phase).cos()
                })
                .sum();
            csv.push_str(&format!(",{eta:.15e}"));
        }
        csv.push('\n');
    }
    std::fs::write(dir.join("probes.csv"), csv).expect("probes");
    let st = Command::new(env!("CARGO_BIN_EXE_nwt"))
        .arg("analyse")
        .arg(&dir)
        .arg("--case")
        .arg(&case_path)
        .output()
        .expect("runs");
    assert!(
        st.status.success(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    let bands = std::fs::read_to_string(dir.join("analysis/bands.csv")).expect("bands.csv");
    let mut lines = bands.lines().filter(|l| !l.starts_with('#'));
    let head: Vec<&str> = lines.next().expect("header").split(',').collect();
    let col = |name: &str| head.iter().position(|h| *h == name).expect(name);
    let (fit_a, fit_b, lin_a) = (col("fit_eta_a"), col("fit_eta_b"), col("fit_linear_eta_a"));
    let mut seen = 0;
    for l in lines {
        let v: Vec<f64> = l.split(',').map(|x| x.parse().expect("number")).collect();
        let mid = 0.5 * (v[0] + v[1]) / fp;
        let want = if (1.2..1.3).contains(&mid) { 0.81 } else { 1.0 };
        for c in [fit_a, fit_b] {
            assert!(
                (v[c] - want).abs() < 1e-6,
                "band {mid:.2} fp: {} against {want}",
                v[c]
            );
        }
        assert!(
            (v[lin_a] - 1.0).abs() < 1e-6,
            "linear series, band {mid:.2} fp: {}",
            v[lin_a]
        );
        seen += 1;
    }
    assert_eq!(seen, 13, "13 bands of 0.1 fp over [0.7, 2] fp");
    let comps = std::fs::read_to_string(dir.join("analysis/components.csv")).expect("csv");
    assert_eq!(comps.lines().filter(|l| !l.starts_with('#')).count(), 41);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A regular wave of a piston (3 periods at steady state, as reports/sph-damping
/// measures it) with a known reflection and second harmonic: `--reflection` fits the
/// paddle's harmonics and splits the first into incident and reflected waves, so K_r
/// and the amplitudes come back to the fit's round-off; the window ends at --t-end.
#[test]
fn analyse_splits_a_regular_wave_at_the_paddles_frequency() {
    let dir = scratch("regular");
    let case = dir.join("case.toml");
    let (h, period) = (1.0, 2.0);
    std::fs::write(
        &case,
        format!(
            "[tank]\ndepth = {h}\nlength = 20.0\n[wavemaker.piston]\nstroke = 0.1\nperiod = {period}\n\
             [output]\nt_end = 20.0\ninterval = 0.04\n\
             [[output.probes]]\nname = \"x1\"\nx = 2.0\n[[output.probes]]\nname = \"x2\"\nx = 3.3\n"
        ),
    )
    .expect("case");
    let w = 2.0 * std::f64::consts::PI / period;
    let (k, k2) = (wavenumber(w, h), wavenumber(2.0 * w, h));
    let (ai, kr, a2) = (0.05, 0.13, 0.004);
    // From t = 8 s; after 14 s a different wave (the window must end there).
    let mut csv = String::from("t,x1,x2\n");
    for i in 0..=500 {
        let t = i as f64 * 0.04;
        csv.push_str(&format!("{t}"));
        for x in [2.0, 3.3] {
            let eta = if t <= 14.0 + 1e-9 {
                ai * (w * t - k * x + 0.7).cos()
                    + kr * ai * (w * t + k * x - 1.9).cos()
                    + a2 * (2.0 * w * t - k2 * x + 0.2).cos()
            } else {
                0.3 * (3.7 * t).sin()
            };
            csv.push_str(&format!(",{eta:.12e}"));
        }
        csv.push('\n');
    }
    std::fs::write(dir.join("probes.csv"), csv).expect("probes");
    let analyse = |args: &[&str], with_case: bool| {
        let mut c = Command::new(env!("CARGO_BIN_EXE_nwt"));
        c.arg("analyse").arg(&dir).args(args);
        if with_case {
            c.arg("--case").arg(&case);
        }
        c.output().expect("runs")
    };
    let st = analyse(
        &["--t-start", "8", "--t-end", "14", "--reflection", "x1,x2"],
        true,
    );
    assert!(
        st.status.success(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    let text = std::fs::read_to_string(dir.join("analysis/reflection_regular.csv")).expect("csv");
    let row: Vec<&str> = text.lines().nth(1).expect("a row").split(',').collect();
    let v = |i: usize| -> f64 { row[i].parse().expect("number") };
    assert!((v(0) - 1.0 / period).abs() < 1e-12, "f {}", row[0]);
    assert!((v(2) - ai).abs() < 1e-9, "incident {}", row[2]);
    assert!((v(3) - kr * ai).abs() < 1e-9, "reflected {}", row[3]);
    assert!((v(4) - kr).abs() < 1e-8, "K_r {}", row[4]);
    assert!(
        (v(5) - 8.0).abs() < 1e-9 && (v(6) - 14.0).abs() < 1e-9,
        "window {} {}",
        row[5],
        row[6]
    );
    let md = std::fs::read_to_string(dir.join("analysis/analysis.md")).expect("md");
    assert!(md.contains("**K_r = 0.1300**"), "{md}");
    // A window shorter than a period is refused, naming the window and the period.
    let st = analyse(
        &[
            "--t-start",
            "8",
            "--t-end",
            "9.5",
            "--segments",
            "1",
            "--reflection",
            "x1,x2",
        ],
        true,
    );
    let err = String::from_utf8_lossy(&st.stderr);
    assert!(
        !st.status.success() && err.contains("shorter than one period"),
        "{err}"
    );
    // --t-end before --t-start: exit 2, naming the flag.
    let st = analyse(&["--t-start", "8", "--t-end", "5"], false);
    let err = String::from_utf8_lossy(&st.stderr);
    assert!(
        st.status.code() == Some(2) && err.contains("--t-end 5"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
