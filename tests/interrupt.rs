//! Ctrl-C (SIGINT) stops a coupled run at its next step: exit status 130, status
//! "stopped: interrupted" in summary.json, and every output written until then whole.

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

#[test]
fn sigint_stops_a_coupled_run_with_its_files() {
    let dir = std::env::temp_dir().join(format!("nwt-sigint-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = dir.join("out");
    std::fs::create_dir_all(&dir).expect("dir");
    let mut child = Command::new(env!("CARGO_BIN_EXE_nwt"))
        .args([
            "run",
            "packet",
            "--solver",
            "coupled",
            "--resolution",
            "10",
            "--threads",
            "1",
            "--out",
        ])
        .arg(&out)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn");
    // Wait for the SPH's first rows (the coupled run writes probes.csv from t = 0).
    let t0 = Instant::now();
    let rows = || {
        std::fs::read_to_string(out.join("probes.csv"))
            .map(|t| t.lines().count())
            .unwrap_or(0)
    };
    while rows() < 3 {
        assert!(
            t0.elapsed() < Duration::from_secs(120),
            "no rows after 120 s"
        );
        assert!(
            child.try_wait().expect("wait").is_none(),
            "the run ended before the signal"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    let st = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .expect("kill");
    assert!(st.success());
    let t1 = Instant::now();
    let code = loop {
        if let Some(s) = child.try_wait().expect("wait") {
            break s.code();
        }
        assert!(
            t1.elapsed() < Duration::from_secs(60),
            "still running 60 s after SIGINT"
        );
        std::thread::sleep(Duration::from_millis(20));
    };
    let mut err = String::new();
    std::io::Read::read_to_string(&mut child.stderr.take().expect("stderr"), &mut err)
        .expect("stderr");
    assert_eq!(code, Some(130), "{err}");
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("summary.json")).expect("summary.json"),
    )
    .expect("json");
    assert_eq!(summary["status"], "stopped: interrupted");
    let t = summary["t_end"].as_f64().expect("t_end");
    // The time series are whole lines up to the stop.
    for f in ["probes.csv", "energy.csv"] {
        let text = std::fs::read_to_string(out.join(f)).expect(f);
        assert!(text.ends_with('\n'), "{f}: a half-written line");
        let last: f64 = text
            .lines()
            .last()
            .and_then(|l| l.split(',').next())
            .and_then(|x| x.parse().ok())
            .expect("a last row");
        assert!(
            last <= t + 1e-9,
            "{f}: a row at {last} after the stop at {t}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
