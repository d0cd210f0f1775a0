//! What the program's end-to-end tests share (each test file uses part of it).
#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// Every bundled case file (cases/**/*.toml), sorted.
pub fn bundled_case_files() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(dir).expect("cases") {
            let p = e.expect("entry").path();
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|x| x == "toml") {
                out.push(p);
            }
        }
    }
    let mut out = Vec::new();
    walk(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("cases"),
        &mut out,
    );
    out.sort();
    out
}

/// Runs `nwt ARGS --out OUT` and fails the test, with the program's stderr, unless it
/// exits 0.
pub fn run_ok(args: &[&str], out: &Path) {
    let st = std::process::Command::new(env!("CARGO_BIN_EXE_nwt"))
        .args(args)
        .arg("--out")
        .arg(out)
        .output()
        .expect("runs");
    assert!(
        st.status.success(),
        "nwt {args:?}: {}",
        String::from_utf8_lossy(&st.stderr)
    );
}
