//! Advice a user can follow: every `key = value` that a fix of `nwt check` suggests,
//! on every bundled case and solver, applied with `--set key=value`, passes the case
//! validation (`nwt check` prints no `error:`).

mod common;

use std::process::Command;

/// The `case.path = number` settings named in a fix's text.
fn settings(fix: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let mut rest = fix;
    while let Some(i) = rest.find(" = ") {
        let key = rest[..i]
            .rsplit(|c: char| c.is_whitespace() || c == '(' || c == ',')
            .next()
            .unwrap_or("");
        let value: String = rest[i + 3..]
            .chars()
            .take_while(|c| c.is_ascii_digit() || matches!(c, '.' | 'e' | '-' | '+'))
            .collect();
        let value = value.trim_end_matches('.').to_owned();
        let dotted = key.contains('.')
            && key
                .chars()
                .all(|c| c.is_ascii_lowercase() || c == '_' || c == '.');
        if dotted && value.parse::<f64>().is_ok() {
            out.push((key.to_owned(), value));
        }
        rest = &rest[i + 3..];
    }
    out
}

#[test]
fn the_fix_text_names_its_settings() {
    assert_eq!(
        settings("sph.alpha = 0.012 (the paper's range), or sph.resolution = 34 (x2 cost)"),
        vec![
            ("sph.alpha".to_owned(), "0.012".to_owned()),
            ("sph.resolution".to_owned(), "34".to_owned())
        ]
    );
    assert!(settings("A/dx = 2 or lambda/dx >= 100").is_empty());
}

#[test]
fn every_suggested_setting_passes_validation() {
    let files = common::bundled_case_files();
    let nwt = || Command::new(env!("CARGO_BIN_EXE_nwt"));
    let (mut applied, mut failures) = (0, Vec::new());
    for f in &files {
        let text = std::fs::read_to_string(f).expect("case");
        let table: toml::Table = toml::from_str(&text).expect("parses");
        let mut solvers = vec!["bem"];
        if table.contains_key("sph") {
            solvers.push("sph");
        }
        if table.contains_key("coupling") {
            solvers.push("coupled");
        }
        for solver in solvers {
            let file = f.to_str().expect("utf-8");
            let o = nwt()
                .args(["check", file, "--solver", solver, "--json"])
                .output()
                .expect("runs");
            let v: serde_json::Value = match serde_json::from_slice(&o.stdout) {
                Ok(v) => v,
                Err(_) => continue, // a case this solver cannot take is refused, tested elsewhere
            };
            for w in v["warnings"].as_array().expect("warnings") {
                let fix = w["fix"].as_str().expect("fix");
                for (k, val) in settings(fix) {
                    applied += 1;
                    let o = nwt()
                        .args(["check", file, "--solver", solver, "--set"])
                        .arg(format!("{k}={val}"))
                        .output()
                        .expect("runs");
                    let err = String::from_utf8_lossy(&o.stderr);
                    if err.contains("error:") || err.contains("panicked") {
                        failures.push(format!(
                            "{} --solver {solver}: [{}] --set {k}={val}: {}",
                            f.display(),
                            w["code"],
                            err.trim()
                        ));
                    }
                }
            }
        }
    }
    eprintln!("{applied} suggested settings applied");
    assert!(applied > 20, "only {applied} settings found in the fixes");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
