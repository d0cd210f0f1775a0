//! Absurd magnitudes in every numeric field of every bundled case: each of 0, -1,
//! 1e-300, 1e300, NaN and inf, one field at a time, run by `nwt run` with a budget of
//! one estimated second of wall time. Every run is refused (exit 2, one line, nothing
//! written) or is a normal bounded run (exit 0, or 3 if a guard stopped it) that ends
//! within the test's timeout; none panics or hangs.

mod common;

use std::path::Path;
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// A run that the budget let through and that has not ended by then hangs.
const TIMEOUT: Duration = Duration::from_secs(60);

/// Paths to every numeric leaf of `v`, as a list of keys and array indices.
fn leaves(v: &toml::Value, path: &mut Vec<Key>, out: &mut Vec<(Vec<Key>, bool)>) {
    match v {
        toml::Value::Table(t) => {
            for (k, x) in t {
                path.push(Key::Name(k.clone()));
                leaves(x, path, out);
                path.pop();
            }
        }
        toml::Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                path.push(Key::Index(i));
                leaves(x, path, out);
                path.pop();
            }
        }
        toml::Value::Integer(_) => out.push((path.clone(), true)),
        toml::Value::Float(_) => out.push((path.clone(), false)),
        _ => {}
    }
}

#[derive(Clone, Debug)]
enum Key {
    Name(String),
    Index(usize),
}

fn set(v: &mut toml::Value, path: &[Key], x: toml::Value) {
    let slot = path.iter().fold(v, |v, k| match k {
        Key::Name(n) => v.get_mut(n.as_str()).expect("key"),
        Key::Index(i) => v.get_mut(*i).expect("index"),
    });
    *slot = x;
}

fn show(path: &[Key]) -> String {
    let mut s = String::new();
    for k in path {
        match k {
            Key::Name(n) if s.is_empty() => s.push_str(n),
            Key::Name(n) => s.push_str(&format!(".{n}")),
            Key::Index(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}

/// Runs `nwt` to its end or the timeout; (exit code, stderr, wall time), None if it hung.
fn run(args: &[&str], dir: &Path) -> Option<(i32, String, Duration)> {
    let t0 = Instant::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_nwt"))
        .args(args)
        .current_dir(dir)
        .env("NWT_CALIBRATION", dir.join("no-calibration.json"))
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn");
    loop {
        if let Some(st) = child.try_wait().expect("wait") {
            let mut err = String::new();
            std::io::Read::read_to_string(&mut child.stderr.take().expect("stderr"), &mut err)
                .expect("stderr");
            return Some((st.code().unwrap_or(-1), err, t0.elapsed()));
        }
        if t0.elapsed() > TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            return None;
        }
        std::thread::sleep(Duration::from_millis(2));
    }
}

#[test]
fn absurd_values_in_every_numeric_field_are_refused_or_run_bounded() {
    let files = common::bundled_case_files();
    let scratch = std::env::temp_dir().join(format!("nwt-absurd-{}", std::process::id()));
    std::fs::create_dir_all(&scratch).expect("scratch");
    let mut jobs = Vec::new();
    for f in &files {
        let text = std::fs::read_to_string(f).expect("case");
        let value: toml::Value = toml::from_str(&text).expect("bundled case parses");
        let mut paths = Vec::new();
        leaves(&value, &mut Vec::new(), &mut paths);
        let table = value.as_table().expect("table");
        let mut solvers = Vec::new();
        if table.contains_key("sph") {
            solvers.push("sph");
        }
        if table.contains_key("bem") {
            solvers.push("bem");
        }
        if table.contains_key("coupling") {
            solvers.push("coupled");
        }
        for (path, integer) in paths {
            for (i, x) in [0.0, -1.0, 1e-300, 1e300, f64::NAN, f64::INFINITY]
                .into_iter()
                .enumerate()
            {
                let mut v = value.clone();
                let leaf = if integer && i < 2 {
                    toml::Value::Integer(x as i64)
                } else {
                    toml::Value::Float(x)
                };
                set(&mut v, &path, leaf);
                let name = format!("{}={}", show(&path), tank::math::show(x));
                let body = toml::to_string(&v).expect("serialize");
                for s in &solvers {
                    jobs.push((f.clone(), name.clone(), body.clone(), *s));
                }
            }
        }
    }
    let next = AtomicUsize::new(0);
    let failures = Mutex::new(Vec::new());
    let (refused, ran, stopped, slowest) = (
        AtomicUsize::new(0),
        AtomicUsize::new(0),
        AtomicUsize::new(0),
        Mutex::new((Duration::ZERO, String::new())),
    );
    std::thread::scope(|sc| {
        for w in 0..2 {
            let (jobs, next, failures, scratch) = (&jobs, &next, &failures, &scratch);
            let (refused, ran, stopped, slowest) = (&refused, &ran, &stopped, &slowest);
            sc.spawn(move || {
                let dir = scratch.join(format!("w{w}"));
                std::fs::create_dir_all(&dir).expect("dir");
                loop {
                    let k = next.fetch_add(1, Ordering::Relaxed);
                    let Some((file, name, body, solver)) = jobs.get(k) else {
                        break;
                    };
                    let case = dir.join("case.toml");
                    std::fs::write(&case, body).expect("write case");
                    let out = dir.join("out");
                    let _ = std::fs::remove_dir_all(&out);
                    let args = [
                        "run",
                        "case.toml",
                        "--solver",
                        solver,
                        "--threads",
                        "1",
                        "--max-wall-time",
                        "1",
                        "--out",
                        "out",
                    ];
                    let what = format!("{} {name} --solver {solver}", file.display());
                    let Some((code, err, wall)) = run(&args, &dir) else {
                        failures.lock().expect("lock").push(format!("{what}: hung"));
                        continue;
                    };
                    {
                        let mut s = slowest.lock().expect("lock");
                        if wall > s.0 {
                            *s = (wall, what.clone());
                        }
                    }
                    let bad = if err.contains("panicked") {
                        Some("panicked")
                    } else {
                        match code {
                            2 if err.lines().count() != 1 || !err.starts_with("error: ") => {
                                Some("refused, but not in one line")
                            }
                            2 if out.exists() => Some("refused, but wrote its --out"),
                            2 => {
                                refused.fetch_add(1, Ordering::Relaxed);
                                None
                            }
                            0 => {
                                ran.fetch_add(1, Ordering::Relaxed);
                                None
                            }
                            3 => {
                                stopped.fetch_add(1, Ordering::Relaxed);
                                None
                            }
                            _ => Some("exit status neither 0, 2 nor 3"),
                        }
                    };
                    if let Some(b) = bad {
                        failures
                            .lock()
                            .expect("lock")
                            .push(format!("{what}: {b} (exit {code}): {err}"));
                    }
                }
            });
        }
    });
    let _ = std::fs::remove_dir_all(&scratch);
    let slowest = slowest.into_inner().expect("lock");
    eprintln!(
        "{} runs: {} refused, {} ran to the end, {} stopped by a guard; slowest {:.1} s ({})",
        jobs.len(),
        refused.into_inner(),
        ran.into_inner(),
        stopped.into_inner(),
        slowest.0.as_secs_f64(),
        slowest.1
    );
    let failures = failures.into_inner().expect("lock");
    assert!(
        failures.is_empty(),
        "{} of {}:\n{}",
        failures.len(),
        jobs.len(),
        failures[..failures.len().min(40)].join("\n")
    );
}

/// The slips of magnitude a user makes, each refused before anything is written with
/// one line naming the field and the limit; a plausible but year-long run is pointed
/// out by `nwt check`.
#[test]
fn slips_of_magnitude_are_refused_naming_the_field() {
    let dir = std::env::temp_dir().join(format!("nwt-slips-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    for (set, field, why) in [
        (
            "tank.length=1e300",
            "tank.length = 1e300",
            "range of any real tank",
        ),
        (
            "tank.depth=1e300",
            "tank.depth = 1e300",
            "range of any real tank",
        ),
        (
            "tank.gravity=1e300",
            "tank.gravity = 1e300",
            "range of any real tank",
        ),
        (
            "output.t_end=1e300",
            "output.t_end = 1e300",
            "above the limit",
        ),
        (
            "sph.resolution=1e300",
            "sph.resolution = 1e300",
            "at most 1e6",
        ),
        ("sph.cfl=1e-300", "sph.resolution", "SPH steps"),
        ("tank.length=100000", "tank.length = 100000", "memory"),
    ] {
        let (code, err, _) = run(
            &["run", "standing_wave", "--set", set, "--out", "out"],
            &dir,
        )
        .expect("ends");
        assert_eq!(code, 2, "{set}: {err}");
        assert_eq!(err.lines().count(), 1, "{set}: {err}");
        assert!(err.contains(field) && err.contains(why), "{set}: {err}");
        assert!(!dir.join("out").exists(), "{set}: wrote its --out");
    }
    let o = Command::new(env!("CARGO_BIN_EXE_nwt"))
        .args(["check", "standing_wave", "--resolution", "5000"])
        .env("NWT_CALIBRATION", dir.join("none.json"))
        .output()
        .expect("runs");
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("caution: the run is estimated at") && text.contains("days"),
        "{text}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
