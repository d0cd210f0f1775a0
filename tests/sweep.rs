//! `nwt sweep`: the cross product runs once over its shards, each run in its own
//! folder with the parameters it was given, and sweep.csv collects them.

use std::path::PathBuf;
use std::process::Command;

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("nwt-sweep-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn sweep(out: &PathBuf, extra: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_nwt"))
        .args([
            "sweep",
            "standing_wave",
            "--set",
            "sph.alpha=0.01,0.05",
            "--resolution",
            "8,10",
        ])
        .args(["--t-end", "0.05", "--threads", "1", "--out"])
        .arg(out)
        .args(extra)
        .output()
        .expect("nwt runs")
}

#[test]
fn shards_cover_the_cross_product_once_and_collect() {
    let out = scratch("shards");
    let mut ran = Vec::new();
    for s in ["0/3", "1/3", "2/3"] {
        let o = sweep(&out, &["--shard", s]);
        let err = String::from_utf8_lossy(&o.stderr).to_string();
        assert!(o.status.success(), "{s}: {err}");
        ran.extend(
            err.lines()
                .filter(|l| l.trim_end().ends_with("..."))
                .map(|l| l.trim().to_owned()),
        );
    }
    ran.sort();
    assert_eq!(ran.len(), 4, "{ran:?}");
    ran.dedup();
    assert_eq!(ran.len(), 4, "a run ran twice: {ran:?}");
    let o = sweep(&out, &["--collect"]);
    assert!(o.status.success());
    let csv = std::fs::read_to_string(out.join("sweep.csv")).expect("sweep.csv");
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(rows.len(), 4, "{csv}");
    // Each folder's summary is the run its parameters say: H/dx and alpha.
    for (alpha, res) in [("0.01", "8"), ("0.01", "10"), ("0.05", "8"), ("0.05", "10")] {
        let row = rows
            .iter()
            .find(|r| r.contains(&format!(",{alpha},{res},sph,completed,{res},")))
            .unwrap_or_else(|| panic!("no completed row for alpha {alpha}, H/dx {res}:\n{csv}"));
        let particles: usize = row
            .split(',')
            .nth(6)
            .and_then(|p| p.parse().ok())
            .expect("particles");
        let r: usize = res.parse().expect("int");
        assert_eq!(particles, r * r, "a 1 x 1 tank at H/dx = {r}");
    }
    // A second pass over the whole sweep finds every run done and skips it.
    let o = sweep(&out, &[]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.matches("done before, skipped").count(), 4, "{err}");
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn bad_shard_and_bad_value_are_refused_before_any_run() {
    let out = scratch("bad");
    for extra in [
        &["--shard", "3/3"][..],
        &["--shard", "a/b"],
        &["--set", "sph.alpha=0.01,-1"],
    ] {
        let o = sweep(&out, extra);
        assert_eq!(
            o.status.code(),
            Some(2),
            "{extra:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert!(!out.exists(), "{extra:?} wrote {}", out.display());
    }
}
