//! Figures with plotters, without system fonts: the bundled DejaVu Sans is
//! registered once, then every figure is written as PNG and SVG.

use std::path::Path;
use std::sync::Once;

use anyhow::{anyhow, Result};
use plotters::prelude::*;

static FONT: Once = Once::new();

fn register_font() {
    FONT.call_once(|| {
        let bytes: &'static [u8] = include_bytes!("../assets/DejaVuSans.ttf");
        // A failure here would make every text draw fail; it is reported then.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, bytes);
    });
}

/// One curve of a figure.
pub struct Series {
    /// Legend label.
    pub label: String,
    /// Points (x, y).
    pub points: Vec<(f64, f64)>,
    /// Colour index into the palette.
    pub colour: usize,
    /// Dashed (theory) or solid (computed).
    pub dashed: bool,
}

const PALETTE: [RGBColor; 11] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(0, 0, 0),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// A series with this few points is drawn with a marker at each point.
const MARKED_POINTS: usize = 12;

/// Tick values for a logarithmic axis over [lo, hi] (lo > 0): 1, 2, 5 times the
/// powers of ten inside it (only the powers over more than three decades), so that
/// every axis, also one below 1 or within a decade, has labelled ticks.
pub fn log_ticks(lo: f64, hi: f64) -> Vec<f64> {
    if !(lo > 0.0 && hi > lo && hi.is_finite()) {
        return vec![];
    }
    let (d0, d1) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    let mantissas: &[f64] = if d1 - d0 > 3 {
        &[1.0]
    } else {
        &[1.0, 2.0, 5.0]
    };
    let mut v: Vec<f64> = (d0..=d1)
        .flat_map(|d| mantissas.iter().map(move |m| m * 10f64.powi(d)))
        .filter(|&t| t >= lo * (1.0 - 1e-9) && t <= hi * (1.0 + 1e-9))
        .collect();
    if v.len() < 2 {
        // Within less than a factor 2 to 5: the ends, to two significant digits.
        let round = |x: f64| {
            let p = 10f64.powi(x.log10().floor() as i32 - 1);
            (x / p).round() * p
        };
        v = vec![round(lo), round(hi)];
        v.dedup();
    }
    v
}

/// The corner of the plot (x and y as fractions of the axes) with the fewest points
/// under a legend box of `rows` lines, for the legend.
fn legend_corner(points: &[(f64, f64)], rows: usize) -> SeriesLabelPosition {
    let w = 0.45;
    let h = (0.07 * rows as f64 + 0.05).min(0.9);
    let corners = [
        (SeriesLabelPosition::UpperRight, 1.0 - w, 1.0 - h),
        (SeriesLabelPosition::UpperLeft, 0.0, 1.0 - h),
        (SeriesLabelPosition::LowerRight, 1.0 - w, 0.0),
        (SeriesLabelPosition::LowerLeft, 0.0, 0.0),
    ];
    let mut best = (usize::MAX, SeriesLabelPosition::UpperRight);
    for (pos, x0, y0) in corners {
        let n = points
            .iter()
            .filter(|&&(x, y)| x >= x0 && x <= x0 + w && y >= y0 && y <= y0 + h)
            .count();
        if n < best.0 {
            best = (n, pos);
        }
    }
    best.1
}

/// A line figure written to `<base>.png` and `<base>.svg`.
pub fn line_figure(
    base: &Path,
    title: &str,
    xlabel: &str,
    ylabel: &str,
    series: &[Series],
    log_y: bool,
) -> Result<()> {
    let axes = Axes {
        log_y,
        ..Axes::default()
    };
    line_figure_axes(base, title, xlabel, ylabel, series, axes)
}

/// How a figure's axes are laid.
#[derive(Debug, Clone, Copy, Default)]
pub struct Axes {
    /// Logarithmic x axis.
    pub log_x: bool,
    /// Logarithmic y axis.
    pub log_y: bool,
    /// The y range, instead of the data's.
    pub y_range: Option<(f64, f64)>,
}

/// [`line_figure`] with the axes laid as `axes` says.
pub fn line_figure_axes(
    base: &Path,
    title: &str,
    xlabel: &str,
    ylabel: &str,
    series: &[Series],
    axes: Axes,
) -> Result<()> {
    register_font();
    let png = base.with_extension("png");
    let svg = base.with_extension("svg");
    {
        let root = BitMapBackend::new(&png, (800, 500)).into_drawing_area();
        draw(root, title, xlabel, ylabel, series, axes)?;
    }
    {
        let root = SVGBackend::new(&svg, (800, 500)).into_drawing_area();
        draw(root, title, xlabel, ylabel, series, axes)?;
    }
    Ok(())
}

/// A tick label with three significant digits (log axes otherwise print
/// 0.30000000000000004).
fn significant(v: f64) -> String {
    // A tick at zero computed as 1e-9 would print as 0.00000000139.
    if v.abs() < 1e-8 || !v.is_finite() {
        return if v.is_finite() {
            "0".into()
        } else {
            format!("{v}")
        };
    }
    let d = (2 - v.abs().log10().floor() as i32).max(0) as usize;
    let s = format!("{v:.d$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        s
    }
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    xlabel: &str,
    ylabel: &str,
    series: &[Series],
    axes: Axes,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let (log_x, log_y) = (axes.log_x, axes.log_y);
    let err = |e: &dyn std::fmt::Display| anyhow!("drawing {title}: {e}");
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let pts = series.iter().flat_map(|s| s.points.iter());
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(x, y) in pts {
        if !(x.is_finite() && y.is_finite()) || (log_y && y <= 0.0) || (log_x && x <= 0.0) {
            continue;
        }
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if x0.partial_cmp(&x1) != Some(std::cmp::Ordering::Less) {
        x1 = x0 + 1.0;
    }
    if y0.partial_cmp(&y1) != Some(std::cmp::Ordering::Less) {
        y1 = y0 + 1.0;
    }
    if let Some((a, b)) = axes.y_range.filter(|r| r.0 < r.1) {
        (y0, y1) = (a, b);
    }
    // The legend goes to the corner where it hides the fewest points (as fractions
    // of the axes, in log space on a log axis).
    let frac = |v: f64, lo: f64, hi: f64, log: bool| {
        if log {
            (v.ln() - lo.ln()) / (hi.ln() - lo.ln())
        } else {
            (v - lo) / (hi - lo)
        }
    };
    let placed: Vec<(f64, f64)> = series
        .iter()
        .flat_map(|s| s.points.iter())
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .map(|&(x, y)| (frac(x, x0, x1, log_x), frac(y, y0, y1, log_y)))
        .collect();
    let corner = legend_corner(&placed, series.len());
    let mut builder = ChartBuilder::on(&root);
    builder
        .caption(title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(70);
    macro_rules! body {
        ($chart:expr) => {{
            let mut chart = $chart;
            chart
                .configure_mesh()
                .x_desc(xlabel)
                .y_desc(ylabel)
                .x_label_formatter(&|v: &f64| significant(*v))
                .y_label_formatter(&|v: &f64| significant(*v))
                .label_style(("sans-serif", 15))
                .draw()
                .map_err(|e| err(&e))?;
            for s in series {
                let c = PALETTE[s.colour % PALETTE.len()];
                let style = ShapeStyle {
                    color: c.to_rgba(),
                    filled: false,
                    stroke_width: 2,
                };
                let data: Vec<(f64, f64)> = s
                    .points
                    .iter()
                    .copied()
                    .filter(|&(x, y)| {
                        x.is_finite() && y.is_finite() && (!log_y || y > 0.0) && (!log_x || x > 0.0)
                    })
                    .collect();
                if data.len() <= MARKED_POINTS {
                    chart
                        .draw_series(data.iter().map(|&p| Circle::new(p, 4, c.filled())))
                        .map_err(|e| err(&e))?;
                }
                // Past the palette, the same colours come back dashed.
                let dashed = s.dashed || s.colour >= PALETTE.len();
                if dashed {
                    chart
                        .draw_series(DashedLineSeries::new(data, 8, 5, style))
                        .map_err(|e| err(&e))?
                        .label(s.label.clone())
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
                } else {
                    chart
                        .draw_series(LineSeries::new(data, style))
                        .map_err(|e| err(&e))?
                        .label(s.label.clone())
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
                }
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .label_font(("sans-serif", 15))
                .position(corner.clone())
                .draw()
                .map_err(|e| err(&e))?;
        }};
    }
    let (ly0, ly1) = (y0 / 1.25, y1 * 1.25);
    let (lx0, lx1) = (x0 / 1.25, x1 * 1.25);
    let pad = 0.05 * (y1 - y0);
    match (log_x, log_y) {
        (false, false) => body!(builder
            .build_cartesian_2d(x0..x1, (y0 - pad)..(y1 + pad))
            .map_err(|e| err(&e))?),
        (false, true) => body!(builder
            .build_cartesian_2d(
                x0..x1,
                (ly0..ly1).log_scale().with_key_points(log_ticks(ly0, ly1))
            )
            .map_err(|e| err(&e))?),
        (true, false) => body!(builder
            .build_cartesian_2d(
                (lx0..lx1).log_scale().with_key_points(log_ticks(lx0, lx1)),
                (y0 - pad)..(y1 + pad)
            )
            .map_err(|e| err(&e))?),
        (true, true) => body!(builder
            .build_cartesian_2d(
                (lx0..lx1).log_scale().with_key_points(log_ticks(lx0, lx1)),
                (ly0..ly1).log_scale().with_key_points(log_ticks(ly0, ly1))
            )
            .map_err(|e| err(&e))?),
    }
    root.present().map_err(|e| err(&e))?;
    Ok(())
}

/// A diverging colour for v in [-1, 1]: blue (-1), white (0), red (+1), clamped.
fn diverging(v: f64) -> RGBColor {
    let v = if v.is_finite() {
        v.clamp(-1.0, 1.0)
    } else {
        0.0
    };
    let mix =
        |a: u8, b: u8, w: f64| (f64::from(a) + (f64::from(b) - f64::from(a)) * w).round() as u8;
    let (lo, hi) = ((33u8, 102u8, 172u8), (178u8, 24u8, 43u8));
    if v < 0.0 {
        let w = -v;
        RGBColor(mix(255, lo.0, w), mix(255, lo.1, w), mix(255, lo.2, w))
    } else {
        RGBColor(mix(255, hi.0, v), mix(255, hi.1, v), mix(255, hi.2, v))
    }
}

/// Particles as dots coloured by a scalar on a diverging scale symmetric about 0
/// (`scale` maps to full red, -`scale` to full blue), written to `<base>.png`
/// only (an SVG of every particle would be several megabytes). Axes to equal
/// scale over `xr` x `yr`; a bar at the bottom gives the colour scale.
pub fn scatter_figure(
    base: &Path,
    title: &str,
    xr: (f64, f64),
    yr: (f64, f64),
    points: &[(f64, f64, f64)],
    scale: f64,
    unit: &str,
) -> Result<()> {
    register_font();
    let png = base.with_extension("png");
    let err = |e: &dyn std::fmt::Display| anyhow!("drawing {title}: {e}");
    let width = 1000u32;
    let aspect = (yr.1 - yr.0) / (xr.1 - xr.0);
    let height = ((f64::from(width) - 90.0) * aspect + 150.0)
        .round()
        .clamp(250.0, 1000.0) as u32;
    let root = BitMapBackend::new(&png, (width, height)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let (main, bar) = root.split_vertically(height - 60);
    let mut chart = ChartBuilder::on(&main)
        .caption(title, ("sans-serif", 20))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc("x/H")
        .y_desc("y/H")
        .label_style(("sans-serif", 14))
        .draw()
        .map_err(|e| err(&e))?;
    chart
        .draw_series(
            points
                .iter()
                .filter(|p| p.0 >= xr.0 && p.0 <= xr.1 && p.1 >= yr.0 && p.1 <= yr.1)
                .map(|&(x, y, v)| Circle::new((x, y), 1, diverging(v / scale).filled())),
        )
        .map_err(|e| err(&e))?;
    // The colour bar.
    let n = 200;
    let (bw, _) = bar.dim_in_pixel();
    let (x0, x1) = (f64::from(bw) * 0.25, f64::from(bw) * 0.75);
    for i in 0..n {
        let v = -1.0 + 2.0 * (f64::from(i) + 0.5) / f64::from(n);
        let a = (x0 + (x1 - x0) * f64::from(i) / f64::from(n)) as i32;
        let b = (x0 + (x1 - x0) * f64::from(i + 1) / f64::from(n)).ceil() as i32;
        bar.draw(&Rectangle::new([(a, 8), (b, 26)], diverging(v).filled()))
            .map_err(|e| err(&e))?;
    }
    let style = ("sans-serif", 14).into_font();
    bar.draw(&Text::new(
        format!("-{} {unit}", significant(scale)),
        ((x0 - 110.0) as i32, 10),
        style.clone(),
    ))
    .map_err(|e| err(&e))?;
    bar.draw(&Text::new(
        format!("+{} {unit}", significant(scale)),
        ((x1 + 10.0) as i32, 10),
        style.clone(),
    ))
    .map_err(|e| err(&e))?;
    bar.draw(&Text::new(
        "0".to_string(),
        (((x0 + x1) / 2.0) as i32 - 4, 30),
        style,
    ))
    .map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A log axis has labelled ticks below 1, within a decade, and not crowded over
    /// many decades.
    #[test]
    fn log_ticks_label_every_axis() {
        assert_eq!(log_ticks(0.01, 0.5), vec![0.01, 0.02, 0.05, 0.1, 0.2, 0.5]);
        assert_eq!(log_ticks(3.0, 30.0), vec![5.0, 10.0, 20.0]);
        assert_eq!(
            log_ticks(1e-3, 1e3),
            vec![1e-3, 1e-2, 0.1, 1.0, 10.0, 100.0, 1000.0]
        );
        // Within a factor 1.4: the ends.
        let ends = log_ticks(6.0, 8.4);
        assert!(ends.len() == 2 && (ends[0] - 6.0).abs() < 1e-12 && (ends[1] - 8.4).abs() < 1e-12);
        assert!(log_ticks(-1.0, 2.0).is_empty());
    }

    /// Nine probes get nine colours; past the palette the colours come back dashed.
    #[test]
    fn nine_series_have_distinct_colours() {
        let c: Vec<RGBColor> = (0..9).map(|i| PALETTE[i % PALETTE.len()]).collect();
        for i in 0..9 {
            for j in 0..i {
                assert_ne!(c[i], c[j], "series {i} and {j}");
            }
        }
    }

    /// The legend goes where the data are not.
    #[test]
    fn legend_avoids_the_data() {
        // Data along the top: the legend goes below.
        let top: Vec<(f64, f64)> = (0..50).map(|i| (i as f64 / 49.0, 0.95)).collect();
        assert!(matches!(
            legend_corner(&top, 3),
            SeriesLabelPosition::LowerRight
        ));
        // Data falling from upper left to lower right: upper right is empty.
        let fall: Vec<(f64, f64)> = (0..50)
            .map(|i| (i as f64 / 49.0, 1.0 - i as f64 / 49.0))
            .collect();
        assert!(matches!(
            legend_corner(&fall, 2),
            SeriesLabelPosition::UpperRight
        ));
    }
}
