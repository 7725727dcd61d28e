//! Figures with plotters, each as PNG and SVG: line charts of means with 90 % error bars
//! (axes with ticks, labels and units, a legend per series), and traces in the thesis's style
//! (figs 5.1–5.2, 5.20–5.21): isotherms of eq. (2.1), s-elements, s-clique origins and ranges,
//! obstacles, sources and the robots' paths; map figures of chapter 3 in [`maps`]. Text is drawn with the bundled DejaVu Sans
//! (`crates/snet-cli/assets/`, its licence beside it) through ab_glyph, so figures need no
//! system fonts and the same data give the same bytes.

use anyhow::{Result, anyhow};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

static FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

/// Registers the bundled font once per process.
fn fonts() -> Result<()> {
    static ONCE: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    let ok = *ONCE.get_or_init(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, FONT).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(anyhow!("the bundled font does not load"))
    }
}

/// One point of a line chart: x, the mean and its 90 % interval.
#[derive(Clone, Copy, Debug)]
pub struct Point {
    /// Abscissa.
    pub x: f64,
    /// Mean.
    pub mean: f64,
    /// Interval, low end.
    pub low: f64,
    /// Interval, high end.
    pub high: f64,
}

/// A named series.
pub struct Series<'a> {
    /// Legend text.
    pub name: &'a str,
    /// Its points, by x.
    pub points: Vec<Point>,
}

const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

/// Draws `$draw(&root)` into `$stem.png` and then `$stem.svg`, `$size` pixels.
macro_rules! png_and_svg {
    ($stem:expr, $size:expr, $draw:expr) => {{
        {
            let png = with_ext($stem, "png");
            $draw(&BitMapBackend::new(&png, $size).into_drawing_area())?;
        }
        let svg = with_ext($stem, "svg");
        $draw(&SVGBackend::new(&svg, $size).into_drawing_area())
    }};
}

pub mod maps;

/// `stem` + `.ext` (stems may hold dots, e.g. `selements.count`).
fn with_ext(stem: &Path, ext: &str) -> std::path::PathBuf {
    let mut s = stem.as_os_str().to_owned();
    s.push(".");
    s.push(ext);
    s.into()
}

fn err<E: std::fmt::Debug>(e: E) -> anyhow::Error {
    anyhow!("plotting: {e:?}")
}

/// How a line chart draws its x axis.
#[derive(Clone, Copy, Debug, Default)]
pub struct Axis {
    /// Logarithmic (a factor that spans decades: bandwidth).
    pub log: bool,
    /// The values are integers: label integer ticks only.
    pub integer: bool,
}

impl Axis {
    /// The axis for abscissae `xs`: logarithmic where they are positive and span a decade or
    /// more (bandwidth), integer ticks where they are all integers (counts, variances).
    #[must_use]
    pub fn auto(xs: &[f64]) -> Self {
        let lo = xs.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Self {
            log: lo > 0.0 && hi / lo >= 10.0,
            integer: !xs.is_empty() && xs.iter().all(|x| x.fract() == 0.0),
        }
    }
}

/// The ticks of a log axis over `lo..hi`: 1, 2 and 5 × 10^k (the x values themselves where
/// fewer than two of those fall inside).
fn log_ticks(lo: f64, hi: f64, xs: &[f64]) -> Vec<f64> {
    let mut ticks = Vec::new();
    let (k0, k1) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    for k in k0..=k1 {
        for m in [1.0, 2.0, 5.0] {
            // Rounded through text so 0.1 is 0.1, not 0.1000…01.
            let v: f64 = format!("{:.12e}", m * 10f64.powi(k)).parse().unwrap_or(0.0);
            if (lo..=hi).contains(&v) {
                ticks.push(v);
            }
        }
    }
    if ticks.len() < 2 {
        ticks = xs.to_vec();
    }
    ticks
}

/// A tick label of `v`: on an integer axis only integers, else the shortest decimal.
fn tick(v: f64, axis: Axis) -> String {
    if axis.integer {
        if (v - v.round()).abs() < 1e-9 {
            format!("{}", v.round())
        } else {
            String::new()
        }
    } else {
        let t = format!("{v:.6}");
        let t = t.trim_end_matches('0').trim_end_matches('.');
        if t == "-0" { "0".into() } else { t.to_string() }
    }
}

/// The caption's font size: 18 px, smaller where a long title would be cut at the edges
/// (DejaVu Sans averages about 0.52 em per character).
fn caption_size(title: &str, width: u32) -> f64 {
    let n = title.chars().count().max(1) as f64;
    (f64::from(width.saturating_sub(30)) / (0.52 * n)).clamp(9.0, 18.0)
}

fn line_on<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series<'_>],
    axis: Axis,
) -> Result<()> {
    root.fill(&WHITE).map_err(err)?;
    let pts = series.iter().flat_map(|s| s.points.iter());
    let (mut x0, mut x1, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, 0.0f64);
    for p in pts {
        x0 = x0.min(p.x);
        x1 = x1.max(p.x);
        y1 = y1.max(p.high).max(p.mean);
    }
    if !(x0.is_finite() && x1.is_finite()) {
        return Err(anyhow!("{title}: no points"));
    }
    let y1 = if y1 > 0.0 { 1.1 * y1 } else { 1.0 };
    let mut builder = ChartBuilder::on(root);
    builder
        .caption(
            title,
            ("sans-serif", caption_size(title, root.dim_in_pixel().0)),
        )
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(64);
    if axis.log && x0 > 0.0 {
        // Padding and error-bar caps as ratios on a log axis.
        let ratio = if x1 > x0 { x1 / x0 } else { 10.0 };
        let pad = ratio.powf(0.05);
        let cap = ratio.powf(0.012);
        let xs: Vec<f64> = series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.x))
            .collect();
        let (lo, hi) = (x0 / pad, x1 * pad);
        let chart = builder
            .build_cartesian_2d(
                (lo..hi).log_scale().with_key_points(log_ticks(lo, hi, &xs)),
                0.0..y1,
            )
            .map_err(err)?;
        lines_in(chart, x_label, y_label, series, axis, |x| {
            (x / cap, x * cap)
        })
    } else {
        let pad = if x1 > x0 { 0.05 * (x1 - x0) } else { 0.5 };
        let cap = 0.012 * (x1 - x0 + 2.0 * pad);
        let chart = builder
            .build_cartesian_2d((x0 - pad)..(x1 + pad), 0.0..y1)
            .map_err(err)?;
        lines_in(chart, x_label, y_label, series, axis, |x| {
            (x - cap, x + cap)
        })
    }?;
    root.present().map_err(err)?;
    Ok(())
}

/// The mesh, the series (lines, error bars with caps from `cap`, dots) and the legend on a
/// chart of either x axis.
fn lines_in<
    'a,
    DB: DrawingBackend + 'a,
    X: Ranged<ValueType = f64> + plotters::coord::ranged1d::ValueFormatter<f64>,
>(
    mut chart: ChartContext<'a, DB, Cartesian2d<X, plotters::coord::types::RangedCoordf64>>,
    x_label: &str,
    y_label: &str,
    series: &[Series<'_>],
    axis: Axis,
    cap: impl Fn(f64) -> (f64, f64),
) -> Result<()> {
    let label = |v: &f64| tick(*v, axis);
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(x_label)
        .y_desc(y_label)
        .label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 14))
        .light_line_style(WHITE.mix(0.0));
    if axis.integer || axis.log {
        mesh.x_label_formatter(&label);
    }
    mesh.draw().map_err(err)?;
    for (k, s) in series.iter().enumerate() {
        let c = PALETTE[k % PALETTE.len()];
        chart
            .draw_series(LineSeries::new(
                s.points.iter().map(|p| (p.x, p.mean)),
                c.stroke_width(2),
            ))
            .map_err(err)?
            .label(s.name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)));
        chart
            .draw_series(s.points.iter().flat_map(|p| {
                let (a, b) = cap(p.x);
                [
                    PathElement::new(vec![(p.x, p.low), (p.x, p.high)], c.stroke_width(1)),
                    PathElement::new(vec![(a, p.low), (b, p.low)], c.stroke_width(1)),
                    PathElement::new(vec![(a, p.high), (b, p.high)], c.stroke_width(1)),
                ]
            }))
            .map_err(err)?;
        chart
            .draw_series(
                s.points
                    .iter()
                    .map(|p| Circle::new((p.x, p.mean), 3, c.filled())),
            )
            .map_err(err)?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .label_font(("sans-serif", 13))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(err)?;
    Ok(())
}

/// A line chart of means with 90 % error bars, one line per series: `stem.png`, `stem.svg`;
/// the x axis as [`Axis::auto`] chooses for the points' abscissae.
pub fn line(
    stem: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series<'_>],
) -> Result<()> {
    let xs: Vec<f64> = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.x))
        .collect();
    line_axes(stem, title, x_label, y_label, series, Axis::auto(&xs))
}

/// [`line()`] with the x axis drawn as `axis` says.
pub fn line_axes(
    stem: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series<'_>],
    axis: Axis,
) -> Result<()> {
    fonts()?;
    png_and_svg!(stem, (820, 520), |root| line_on(
        root, title, x_label, y_label, series, axis
    ))
}

/// What a trace figure draws (world frame, m).
pub struct Trace<'a> {
    /// Title.
    pub title: &'a str,
    /// World corners.
    pub world: ([f64; 2], [f64; 2]),
    /// Sources (isotherms of eq. 2.1 at 20–90 % of their C are drawn around them).
    pub sources: &'a [[f64; 2]],
    /// Square obstacles: centre and edge.
    pub obstacles: &'a [([f64; 2], f64)],
    /// S-elements.
    pub selements: &'a [[f64; 2]],
    /// Their pattern bits, when the run has a pattern (white stripe drawn gold, black dark).
    pub bits: Option<&'a [bool]>,
    /// S-clique origins and their range.
    pub origins: &'a [([f64; 2], f64)],
    /// Each robot's path.
    pub paths: &'a [Vec<[f64; 2]>],
}

fn trace_on<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, t: &Trace<'_>) -> Result<()> {
    root.fill(&WHITE).map_err(err)?;
    let ([x0, y0], [x1, y1]) = t.world;
    let mut chart = ChartBuilder::on(root)
        .caption(t.title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(48)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("x (m)")
        .y_desc("y (m)")
        .label_style(("sans-serif", 12))
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(err)?;
    // Metres → pixels along x, for circles given in metres.
    let scale = {
        let a = chart.backend_coord(&(x0, y0));
        let b = chart.backend_coord(&(x1, y0));
        f64::from((b.0 - a.0).unsigned_abs()) / (x1 - x0)
    };
    let px = |m: f64| (m * scale).round().max(1.0) as u32;
    let iso = RGBColor(200, 120, 60);
    for &c in t.sources {
        // eq. (2.1): T = C/√(r² + 1) = level at r = √((C/level)² − 1).
        for frac in [0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9] {
            let r = ((1.0 / frac) * (1.0 / frac) - 1.0f64).sqrt();
            chart
                .draw_series(std::iter::once(Circle::new(
                    (c[0], c[1]),
                    px(r),
                    iso.mix(0.45),
                )))
                .map_err(err)?;
        }
    }
    let grey = RGBColor(150, 150, 150);
    chart
        .draw_series(t.obstacles.iter().map(|&(c, e)| {
            Rectangle::new(
                [
                    (c[0] - 0.5 * e, c[1] - 0.5 * e),
                    (c[0] + 0.5 * e, c[1] + 0.5 * e),
                ],
                grey.mix(0.8).filled(),
            )
        }))
        .map_err(err)?;
    let blue = RGBColor(31, 119, 180);
    chart
        .draw_series(
            t.origins
                .iter()
                .map(|&(p, r)| Circle::new((p[0], p[1]), px(r), blue.mix(0.15))),
        )
        .map_err(err)?;
    match t.bits {
        Some(bits) => {
            let (white, black) = (RGBColor(230, 170, 20), RGBColor(40, 40, 40));
            for (bit, label, c) in [
                (true, "s-element, white stripe (1)", white),
                (false, "s-element, black stripe (0)", black),
            ] {
                chart
                    .draw_series(
                        t.selements
                            .iter()
                            .zip(bits)
                            .filter(|(_, b)| **b == bit)
                            .map(move |(p, _)| Circle::new((p[0], p[1]), 2, c.filled())),
                    )
                    .map_err(err)?
                    .label(label)
                    .legend(move |(x, y)| Circle::new((x + 9, y), 2, c.filled()));
            }
        }
        None => {
            chart
                .draw_series(
                    t.selements
                        .iter()
                        .map(|p| Circle::new((p[0], p[1]), 2, grey.filled())),
                )
                .map_err(err)?;
        }
    }
    chart
        .draw_series(
            t.origins
                .iter()
                .map(|&(p, _)| Circle::new((p[0], p[1]), 3, blue.filled())),
        )
        .map_err(err)?
        .label("s-clique origin (and range)")
        .legend(move |(x, y)| Circle::new((x + 9, y), 3, blue.filled()));
    for (k, path) in t.paths.iter().enumerate() {
        let c = PALETTE[(k + 1) % PALETTE.len()];
        chart
            .draw_series(LineSeries::new(
                path.iter().map(|p| (p[0], p[1])),
                c.stroke_width(2),
            ))
            .map_err(err)?
            .label(format!("robot {k}"))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)));
        if let Some(s) = path.first() {
            chart
                .draw_series(std::iter::once(Circle::new((s[0], s[1]), 4, c)))
                .map_err(err)?;
        }
    }
    chart
        .draw_series(
            t.sources
                .iter()
                .map(|&c| TriangleMarker::new((c[0], c[1]), 7, RGBColor(200, 0, 0).filled())),
        )
        .map_err(err)?
        .label("source (isotherms at 20–90 % of C)")
        .legend(|(x, y)| TriangleMarker::new((x + 9, y), 5, RGBColor(200, 0, 0).filled()));
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerRight)
        .label_font(("sans-serif", 12))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(err)?;
    root.present().map_err(err)?;
    Ok(())
}

/// A trace figure: `stem.png`, `stem.svg`, sized to the world's aspect.
pub fn trace(stem: &Path, t: &Trace<'_>) -> Result<()> {
    fonts()?;
    let ([x0, y0], [x1, y1]) = t.world;
    let w = 760u32;
    let h = ((f64::from(w) - 60.0) * (y1 - y0) / (x1 - x0) + 90.0).clamp(240.0, 1400.0) as u32;
    png_and_svg!(stem, (w, h), |root| trace_on(root, t))
}
