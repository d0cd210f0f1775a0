//! `nwt analyse DIR`: the gauge analysis of a run's probes.csv (the spectra, the
//! sea-state parameters, the zero-crossing statistics and the incident/reflected
//! split of [`tank::spectral`]) written as CSV, Markdown and figures into DIR/analysis.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use tank::math::Real;
use tank::output::{format_real, read_csv, write_atomic};
use tank::spectral::{self, ReflectionAnalysis, VarianceSpectrum, WelchOptions, ZeroCrossing};

use crate::plot::{line_figure, Series};

/// What the user asked for.
pub struct AnalyseOptions {
    /// The run's output directory (holds probes.csv).
    pub dir: PathBuf,
    /// Welch's segments and window.
    pub welch: WelchOptions,
    /// Samples before this time (s) are left out (the ramp, the first wave front).
    pub t_start: Real,
    /// Probes whose records are split into incident and reflected waves (two or more).
    pub reflection: Vec<String>,
    /// Where the probes are and how deep the water is: the case as run.
    pub case: Option<tank::Case>,
    /// Frequency band (Hz) of the bulk parameters; `None`: every bin above zero.
    pub band: Option<(Real, Real)>,
}

/// One probe's results.
struct ProbeResult {
    name: String,
    spectrum: VarianceSpectrum,
    params: spectral::SpectralParameters,
    crossing: ZeroCrossing,
}

/// The probe records resampled on a uniform grid from `t_start`: (dt, names, records).
fn records(dir: &Path, t_start: Real) -> Result<(Real, Vec<String>, Vec<Vec<Real>>)> {
    let path = dir.join("probes.csv");
    let (names, cols) = read_csv(&path).with_context(|| format!("reading {}", path.display()))?;
    if names.first().map(String::as_str) != Some("t") || names.len() < 2 {
        bail!(
            "{}: the first column must be t, then one column per probe",
            path.display()
        );
    }
    let t = &cols[0];
    let first = t.iter().position(|&v| v >= t_start).unwrap_or(t.len());
    let t = &t[first..];
    if t.len() < 32 {
        bail!(
            "{}: {} samples from t = {t_start} s, too few to analyse (at least 32)",
            path.display(),
            t.len()
        );
    }
    // The solvers write rows at their steps nearest the probe interval: resample
    // linearly on the mean interval.
    let n = t.len();
    let dt = (t[n - 1] - t[0]) / (n - 1) as Real;
    let grid: Vec<Real> = (0..n).map(|i| t[0] + i as Real * dt).collect();
    let recs = cols[1..]
        .iter()
        .map(|c| interpolate(t, &c[first..], &grid))
        .collect();
    Ok((dt, names[1..].to_vec(), recs))
}

/// Linear interpolation of (t, y) at the increasing times `at`.
fn interpolate(t: &[Real], y: &[Real], at: &[Real]) -> Vec<Real> {
    let mut j = 0;
    at.iter()
        .map(|&s| {
            while j + 2 < t.len() && t[j + 1] < s {
                j += 1;
            }
            let w = if t[j + 1] > t[j] {
                ((s - t[j]) / (t[j + 1] - t[j])).clamp(0.0, 1.0)
            } else {
                0.0
            };
            y[j] + w * (y[j + 1] - y[j])
        })
        .collect()
}

/// Runs the analysis and writes DIR/analysis; returns the files written.
pub fn analyse(o: &AnalyseOptions) -> Result<Vec<PathBuf>> {
    let (dt, names, recs) = records(&o.dir, o.t_start)?;
    let (f_lo, f_hi) = o.band.unwrap_or((0.0, Real::INFINITY));
    let mut results = Vec::new();
    for (name, r) in names.iter().zip(&recs) {
        let spectrum = spectral::welch(r, dt, o.welch).with_context(|| format!("probe {name}"))?;
        let params = spectrum.parameters(f_lo, f_hi);
        let crossing = spectral::zero_crossing(r, dt).with_context(|| format!("probe {name}"))?;
        results.push(ProbeResult {
            name: name.clone(),
            spectrum,
            params,
            crossing,
        });
    }
    let refl = if o.reflection.is_empty() {
        None
    } else {
        let Some(case) = &o.case else {
            bail!("--reflection needs the probes' positions and the depth: pass --case (the case as run), or analyse a run that wrote run.json");
        };
        let mut x = Vec::new();
        let mut pos = Vec::new();
        for p in &o.reflection {
            let Some(i) = names.iter().position(|n| n == p) else {
                bail!(
                    "--reflection {p}: no such probe in probes.csv (it has {})",
                    names.join(", ")
                );
            };
            let Some(spec) = case.output.probes.iter().find(|q| &q.name == p) else {
                bail!("--reflection {p}: the case has no probe of this name");
            };
            x.push(recs[i].as_slice());
            pos.push(spec.x);
        }
        let r = spectral::reflection(&x, &pos, dt, case.depth(), case.gravity(), o.welch)
            .context("the reflection analysis")?;
        Some(r)
    };
    let sea = match o
        .case
        .as_ref()
        .and_then(|c| c.wavemaker.as_ref().map(|w| (c, w)))
    {
        Some((c, tank::case::WavemakerSpec::Spectrum(s))) => {
            Some(tank::sea::Sea::new(s, c.depth(), c.gravity()))
        }
        _ => None,
    };
    write_outputs(o, dt, &results, refl.as_ref(), sea.as_ref())
}

/// Bins of the running mean that smooths the spectra before the comparison with the target.
const SMOOTHING_BINS: usize = 5;

/// The target against each probe's spectrum over [0.7, 2] fp, both smoothed by a
/// running mean over [`SMOOTHING_BINS`] bins: per probe (largest |S/S_target - 1|, at f).
fn target_comparison(
    results: &[ProbeResult],
    sea: &tank::sea::Sea,
) -> (Vec<Real>, Vec<Real>, Vec<(Real, Real)>) {
    let sp = &results[0].spectrum;
    let target = VarianceSpectrum {
        s: sp.f.iter().map(|&f| sea.target_density(f)).collect(),
        ..sp.clone()
    };
    let ts = target.smoothed(SMOOTHING_BINS);
    let fp = sea.peak_frequency();
    let worst = results
        .iter()
        .map(|r| {
            let ms = r.spectrum.smoothed(SMOOTHING_BINS);
            sp.f.iter()
                .enumerate()
                .filter(|(_, &f)| f >= 0.7 * fp && f <= 2.0 * fp)
                .map(|(k, &f)| ((ms[k] / ts[k] - 1.0).abs(), f))
                .fold((0.0, Real::NAN), |a, b| if b.0 > a.0 { b } else { a })
        })
        .collect();
    (target.s, ts, worst)
}

fn write_outputs(
    o: &AnalyseOptions,
    dt: Real,
    results: &[ProbeResult],
    refl: Option<&ReflectionAnalysis>,
    sea: Option<&tank::sea::Sea>,
) -> Result<Vec<PathBuf>> {
    let target = sea.map(|s| target_comparison(results, s));
    let out = o.dir.join("analysis");
    std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
    let mut written = Vec::new();
    let sp0 = &results[0].spectrum;
    let method = format!(
        "Welch: {} segments of {} samples ({:.4} s) overlapping by half, {} window, mean removed per segment; df = {} Hz; dt = {} s; from t = {} s",
        sp0.options.segments,
        sp0.segment_length,
        sp0.segment_length as Real * dt,
        sp0.options.window.name(),
        format_real(sp0.df),
        format_real(dt),
        o.t_start
    );

    let mut csv = format!("# {method}\nf");
    for r in results {
        write!(csv, ",{}", r.name)?;
    }
    if target.is_some() {
        write!(csv, ",target")?;
    }
    csv.push('\n');
    for k in 0..sp0.f.len() {
        csv.push_str(&format_real(sp0.f[k]));
        for r in results {
            write!(csv, ",{}", format_real(r.spectrum.s[k]))?;
        }
        if let Some((t, _, _)) = &target {
            write!(csv, ",{}", format_real(t[k]))?;
        }
        csv.push('\n');
    }
    written.push(write(&out.join("spectra.csv"), &csv)?);

    let mut par = format!(
        "# {method}\nprobe,hm0,tp,tp_weighted,tm01,tm02,h_third,h_max,h_mean,t_mean,waves\n"
    );
    for r in results {
        let (p, z) = (&r.params, &r.crossing);
        writeln!(
            par,
            "{},{},{},{},{},{},{},{},{},{},{}",
            r.name,
            format_real(p.hm0),
            format_real(p.tp),
            format_real(p.tp_weighted),
            format_real(p.tm01),
            format_real(p.tm02),
            format_real(z.h_third),
            format_real(z.h_max),
            format_real(z.h_mean),
            format_real(z.t_mean),
            z.count
        )?;
    }
    written.push(write(&out.join("parameters.csv"), &par)?);

    let mut md = format!("# Gauge analysis of {}\n\n{method}.\n\n", o.dir.display());
    md.push_str("| probe | Hm0 | Tp | Tp (S^4-weighted) | Tm01 | Tm02 | H1/3 | Hmax | waves |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for r in results {
        let (p, z) = (&r.params, &r.crossing);
        writeln!(
            md,
            "| {} | {:.4e} | {:.4} | {:.4} | {:.4} | {:.4} | {:.4e} | {:.4e} | {} |",
            r.name, p.hm0, p.tp, p.tp_weighted, p.tm01, p.tm02, z.h_third, z.h_max, z.count
        )?;
    }
    if let (Some(sea), Some((_, _, worst))) = (sea, &target) {
        let fp = sea.peak_frequency();
        write!(
            md,
            "\nTarget (the case's spectrum, Hm0 = {:.4e} m, Tp = {:.4} s): against it over [0.7, 2] fp, both smoothed by a running mean over {SMOOTHING_BINS} bins, the largest |S/S_target - 1| is\n\n",
            sea.hm0(),
            1.0 / fp
        )?;
        for (r, (e, f)) in results.iter().zip(worst) {
            writeln!(md, "* {}: {:.4} at f/fp = {:.3}; Hm0/Hs - 1 = {:+.4}, Tp fp - 1 = {:+.4} (S^4-weighted {:+.4})", r.name, e, f / fp, r.params.hm0 / sea.hm0() - 1.0, r.params.tp * fp - 1.0, r.params.tp_weighted * fp - 1.0)?;
        }
    }
    // The figures stop at three times the first probe's peak frequency.
    let f_plot = 3.0 / results[0].params.tp;
    let f_plot = if f_plot.is_finite() {
        f_plot
    } else {
        Real::INFINITY
    };
    let mut series: Vec<Series> = results
        .iter()
        .enumerate()
        .map(|(i, r)| Series {
            label: r.name.clone(),
            points: r
                .spectrum
                .f
                .iter()
                .zip(&r.spectrum.s)
                .skip(1)
                .filter(|(&f, _)| f <= f_plot)
                .map(|(&f, &s)| (f, s))
                .collect(),
            colour: i % 6,
            dashed: false,
        })
        .collect();
    if let Some((t, _, _)) = &target {
        series.push(Series {
            label: "target".into(),
            points: sp0
                .f
                .iter()
                .zip(t)
                .skip(1)
                .filter(|(&f, _)| f <= f_plot)
                .map(|(&f, &s)| (f, s))
                .collect(),
            colour: 5,
            dashed: true,
        });
    }
    let fig = out.join("spectra");
    line_figure(
        &fig,
        "Variance density spectra",
        "f (Hz)",
        "S (m^2/Hz)",
        &series,
        false,
    )?;
    written.push(fig.with_extension("png"));

    if let Some(r) = refl {
        let fp = 1.0 / results[0].params.tp;
        let (lo, hi) = o.band.unwrap_or((0.5 * fp, 2.0 * fp));
        let (kr, mi, mr) = r.coefficient(lo, hi);
        let mut csv = format!(
            "# {method}; probes {}; K_r over [{}, {}] Hz = {}\nf,incident,reflected,k_r,resolved\n",
            o.reflection.join(" "),
            format_real(lo),
            format_real(hi),
            format_real(kr)
        );
        for k in 0..r.f.len() {
            writeln!(
                csv,
                "{},{},{},{},{}",
                format_real(r.f[k]),
                format_real(r.incident[k]),
                format_real(r.reflected[k]),
                format_real((r.reflected[k] / r.incident[k]).sqrt()),
                u8::from(r.resolved[k])
            )?;
        }
        written.push(write(&out.join("reflection.csv"), &csv)?);
        let method = if o.reflection.len() == 2 {
            "two probes, Goda & Suzuki (1976)"
        } else {
            "least squares over the probes, Mansard & Funke (1980)"
        };
        write!(
            md,
            "\nReflection ({method}; probes {}): over the resolved bins in [{:.4}, {:.4}] Hz, incident Hm0 = {:.4e} m, reflected Hm0 = {:.4e} m, **K_r = {:.4}**.\n",
            o.reflection.join(", "),
            lo,
            hi,
            4.0 * mi.sqrt(),
            4.0 * mr.sqrt(),
            kr
        )?;
        let pts = |v: &[Real]| -> Vec<(f64, f64)> {
            r.f.iter()
                .zip(v)
                .zip(&r.resolved)
                .filter(|((&f, _), &ok)| ok && f <= f_plot)
                .map(|((&f, &s), _)| (f, s))
                .collect()
        };
        let fig = out.join("reflection");
        line_figure(
            &fig,
            "Incident and reflected spectra",
            "f (Hz)",
            "S (m^2/Hz)",
            &[
                Series {
                    label: "incident".into(),
                    points: pts(&r.incident),
                    colour: 0,
                    dashed: false,
                },
                Series {
                    label: "reflected".into(),
                    points: pts(&r.reflected),
                    colour: 1,
                    dashed: false,
                },
            ],
            false,
        )?;
        written.push(fig.with_extension("png"));
    }
    written.push(write(&out.join("analysis.md"), &md)?);
    Ok(written)
}

fn write(path: &Path, text: &str) -> Result<PathBuf> {
    write_atomic(path, text.as_bytes()).with_context(|| format!("writing {}", path.display()))?;
    Ok(path.to_path_buf())
}
