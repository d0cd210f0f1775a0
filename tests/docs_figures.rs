//! Every figure quoted in README.md and docs/*.md comes from a committed record: each
//! number written with two or more decimals (0.27, 1.294, 3.65e-4) appears in a
//! committed report under reports/ (README, notes, CSVs) or in BENCHMARKS.md. A report
//! regenerated with other figures, or a document edited by hand, fails here.

use std::path::Path;

fn texts(dir: &Path, out: &mut String) {
    for e in std::fs::read_dir(dir).expect("reports") {
        let p = e.expect("entry").path();
        if p.is_dir() {
            texts(&p, out);
        } else if p
            .extension()
            .is_some_and(|x| x == "md" || x == "csv" || x == "txt")
        {
            out.push_str(&std::fs::read_to_string(&p).unwrap_or_default());
            out.push('\n');
        }
    }
}

/// The numbers of `text` with at least two decimals, as written (sign dropped).
fn figures(text: &str) -> Vec<String> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let starts = b[i].is_ascii_digit()
            && (i == 0
                || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'.' || b[i - 1] == b'_'));
        if !starts {
            i += 1;
            continue;
        }
        let mut j = i;
        while j < b.len() && b[j].is_ascii_digit() {
            j += 1;
        }
        if j + 2 < b.len() && b[j] == b'.' && b[j + 1].is_ascii_digit() && b[j + 2].is_ascii_digit()
        {
            j += 1;
            while j < b.len() && b[j].is_ascii_digit() {
                j += 1;
            }
            // An exponent: e-4, e3.
            if j + 1 < b.len() && b[j] == b'e' {
                let mut k = j + 1;
                if k < b.len() && b[k] == b'-' {
                    k += 1;
                }
                if k < b.len() && b[k].is_ascii_digit() {
                    while k < b.len() && b[k].is_ascii_digit() {
                        k += 1;
                    }
                    j = k;
                }
            }
            out.push(text[i..j].to_owned());
        }
        i = j.max(i + 1);
    }
    out
}

#[test]
fn figures_are_read_with_their_decimals_and_exponents() {
    assert_eq!(
        figures("eps_R 0.27, C = 1.3, x5H 1.2935 and 3.65e-4; v0.1.0 DW_01 12.5"),
        vec!["0.27", "1.2935", "3.65e-4"]
    );
}

#[test]
fn every_figure_of_the_docs_is_in_a_committed_report() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut records = std::fs::read_to_string(root.join("BENCHMARKS.md")).expect("BENCHMARKS.md");
    texts(&root.join("reports"), &mut records);
    let mut docs = vec![root.join("README.md")];
    for e in std::fs::read_dir(root.join("docs")).expect("docs") {
        let p = e.expect("entry").path();
        if p.extension().is_some_and(|x| x == "md") {
            docs.push(p);
        }
    }
    let mut missing = Vec::new();
    let mut checked = 0;
    for d in &docs {
        let text = std::fs::read_to_string(d).expect("doc");
        for f in figures(&text) {
            checked += 1;
            if !records.contains(&f) {
                missing.push(format!("{}: {f}", d.display()));
            }
        }
    }
    assert!(checked > 50, "only {checked} figures found");
    assert!(
        missing.is_empty(),
        "figures in the docs that no committed report or BENCHMARKS.md holds:\n{}",
        missing.join("\n")
    );
}
