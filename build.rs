//! Embeds the bundled cases (every file under cases/) in the binary, so that an
//! installed or copied `nwt` lists and runs them without the source tree.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            println!("cargo:rerun-if-changed={}", p.display());
            files(&p, out);
        } else {
            out.push(p);
        }
    }
}

fn main() {
    let root = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("set by cargo"));
    let cases = root.join("cases");
    println!("cargo:rerun-if-changed=cases");
    let mut found = vec![];
    files(&cases, &mut found);
    found.sort();
    let mut src = String::from("/// (path relative to cases/, contents) of every bundled file.\npub static FILES: &[(&str, &str)] = &[\n");
    for p in &found {
        println!("cargo:rerun-if-changed={}", p.display());
        let rel = p
            .strip_prefix(&cases)
            .expect("under cases/")
            .to_string_lossy()
            .replace('\\', "/");
        let _ = writeln!(
            src,
            "    ({rel:?}, include_str!({:?})),",
            p.display().to_string()
        );
    }
    src.push_str("];\n");
    let out =
        PathBuf::from(std::env::var("OUT_DIR").expect("set by cargo")).join("bundled_cases.rs");
    std::fs::write(out, src).expect("writing the bundled cases");
}
