//! eps_R (eq. B.3 of Antuono et al. 2011) of one run's records against a reference
//! run's: every probe of `probes.csv` over [T0, T1] (s), and, with `--surface T`,
//! the free-surface snapshot `surface/<T>.csv` of both. One line per probe,
//! `name eps_R`, for convergence studies of the BEM against itself.
//!
//! `cargo run --release -p bem --example eps_r -- REF_DIR DIR [T0 T1] [--surface T]`

use std::path::Path;
use tank::metrics::{relative_error, Signal};

fn read(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    tank::output::read_csv(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn surface(dir: &str, t: f64) -> Signal {
    let (_, c) = read(
        &Path::new(dir)
            .join("surface")
            .join(tank::output::snapshot_name(t)),
    );
    Signal::new(c[0].clone(), c[1].clone())
}

fn main() {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let mut snap = None;
    if let Some(i) = args.iter().position(|a| a == "--surface") {
        snap = Some(args[i + 1].parse::<f64>().expect("surface time"));
        args.drain(i..i + 2);
    }
    assert!(
        args.len() == 2 || args.len() == 4,
        "usage: eps_r REF_DIR DIR [T0 T1] [--surface T]"
    );
    let range = (args.len() == 4).then(|| {
        (
            args[2].parse::<f64>().expect("T0"),
            args[3].parse::<f64>().expect("T1"),
        )
    });
    let (hr, cr) = read(&Path::new(&args[0]).join("probes.csv"));
    let (h, c) = read(&Path::new(&args[1]).join("probes.csv"));
    for (k, name) in hr.iter().enumerate().skip(1) {
        let Some(j) = h.iter().position(|n| n == name) else {
            continue;
        };
        let reference = Signal::new(cr[0].clone(), cr[k].clone());
        let f = Signal::new(c[0].clone(), c[j].clone());
        println!("{name} {:.4e}", relative_error(&f, &reference, range));
    }
    if let Some(t) = snap {
        let e = relative_error(&surface(&args[1], t), &surface(&args[0], t), None);
        println!("surface {e:.4e}");
    }
}
