//! Map figures (chapter 3): panels of a rectangle of the world with a raster of cells (a
//! pattern's bits, the speed map `F`, the arrival time `T`), coloured dots (s-elements and
//! their bits) and lines (contours of `T`, a path), several panels side by side in one
//! figure. Rasters are drawn as one rectangle per run of equal colour in a row, so an SVG
//! stays small; contours come from marching squares over the cell centres.

use super::{err, fonts, with_ext};
use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// A raster of `nx × ny` cells over a panel's rectangle, row-major with x fastest, cell
/// `(0, 0)` at its `min` corner.
pub struct Cells {
    /// Cells along x.
    pub nx: usize,
    /// Cells along y.
    pub ny: usize,
    /// Colour per cell.
    pub colours: Vec<RGBColor>,
}

/// One panel of a map figure (world frame, m).
pub struct MapPanel {
    /// Caption.
    pub title: String,
    /// Lower-left corner.
    pub min: [f64; 2],
    /// Upper-right corner.
    pub max: [f64; 2],
    /// The raster under everything else.
    pub cells: Option<Cells>,
    /// Dots: position, colour.
    pub dots: Vec<([f64; 2], RGBColor)>,
    /// Dot radius, pixels.
    pub dot_size: u32,
    /// Polylines: points, colour, width in pixels.
    pub lines: Vec<(Vec<[f64; 2]>, RGBColor, u32)>,
}

/// A colour for `t ∈ [0, 1]` from dark blue through teal and green to yellow (a
/// perceptually ordered map in the manner of viridis), quantised to 32 steps.
#[must_use]
pub fn heat(t: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        1.0
    };
    let t = (t * 31.0).round() / 31.0;
    let x = t * (STOPS.len() - 1) as f64;
    let k = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - k as f64;
    let (a, b) = (STOPS[k], STOPS[k + 1]);
    let mix = |p: f64, q: f64| (p + f * (q - p)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// The segments of the level-`level` contour of `values` (row-major `nx × ny`, sampled at cell
/// centres `min + (i + ½)·h`), by marching squares; cells with a non-finite corner are skipped.
#[must_use]
pub fn contour(
    nx: usize,
    ny: usize,
    min: [f64; 2],
    h: f64,
    values: &[f64],
    level: f64,
) -> Vec<[[f64; 2]; 2]> {
    let mut out = Vec::new();
    if values.len() != nx * ny {
        return out;
    }
    let at = |ix: usize, iy: usize| values[iy * nx + ix];
    let pos = |ix: f64, iy: f64| [min[0] + (ix + 0.5) * h, min[1] + (iy + 0.5) * h];
    for iy in 0..ny.saturating_sub(1) {
        for ix in 0..nx.saturating_sub(1) {
            // Corners counter-clockwise from the lower left.
            let c = [(ix, iy), (ix + 1, iy), (ix + 1, iy + 1), (ix, iy + 1)];
            let v = c.map(|(x, y)| at(x, y));
            if v.iter().any(|x| !x.is_finite()) {
                continue;
            }
            // Crossing points on the four edges where the level lies between the corners.
            let mut cross = Vec::with_capacity(4);
            for e in 0..4 {
                let (a, b) = (e, (e + 1) % 4);
                if (v[a] < level) != (v[b] < level) {
                    let f = (level - v[a]) / (v[b] - v[a]);
                    let (xa, ya) = (c[a].0 as f64, c[a].1 as f64);
                    let (xb, yb) = (c[b].0 as f64, c[b].1 as f64);
                    cross.push(pos(xa + f * (xb - xa), ya + f * (yb - ya)));
                }
            }
            // Two crossings: one segment; four (a saddle): pair them around the cell.
            for pair in cross.chunks_exact(2) {
                out.push([pair[0], pair[1]]);
            }
        }
    }
    out
}

fn panel_on<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, p: &MapPanel) -> Result<()> {
    let mut chart = ChartBuilder::on(area)
        .caption(&p.title, ("sans-serif", 16))
        .margin(8)
        .x_label_area_size(30)
        .y_label_area_size(40)
        .build_cartesian_2d(p.min[0]..p.max[0], p.min[1]..p.max[1])
        .map_err(err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("x (m)")
        .y_desc("y (m)")
        .label_style(("sans-serif", 11))
        .axis_desc_style(("sans-serif", 12))
        .draw()
        .map_err(err)?;
    if let Some(c) = &p.cells {
        let (w, h) = (
            (p.max[0] - p.min[0]) / c.nx as f64,
            (p.max[1] - p.min[1]) / c.ny as f64,
        );
        let mut rects = Vec::new();
        for iy in 0..c.ny {
            let mut ix = 0;
            while ix < c.nx {
                let colour = c.colours[iy * c.nx + ix];
                let mut end = ix + 1;
                while end < c.nx && c.colours[iy * c.nx + end] == colour {
                    end += 1;
                }
                let (x0, y0) = (p.min[0] + ix as f64 * w, p.min[1] + iy as f64 * h);
                rects.push(Rectangle::new(
                    [(x0, y0), (p.min[0] + end as f64 * w, y0 + h)],
                    colour.filled(),
                ));
                ix = end;
            }
        }
        chart.draw_series(rects).map_err(err)?;
    }
    for (points, colour, width) in &p.lines {
        chart
            .draw_series(std::iter::once(PathElement::new(
                points.iter().map(|q| (q[0], q[1])).collect::<Vec<_>>(),
                colour.stroke_width(*width),
            )))
            .map_err(err)?;
    }
    chart
        .draw_series(
            p.dots
                .iter()
                .map(|(q, c)| Circle::new((q[0], q[1]), p.dot_size, c.filled())),
        )
        .map_err(err)?;
    Ok(())
}

fn figure_on<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    rows: usize,
    cols: usize,
    panels: &[MapPanel],
) -> Result<()> {
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(title, ("sans-serif", 20)).map_err(err)?;
    for (area, p) in root.split_evenly((rows, cols)).iter().zip(panels) {
        panel_on(area, p)?;
    }
    root.present().map_err(err)?;
    Ok(())
}

/// A figure of `panels` in rows of `cols`, under `title`: `stem.png` and `stem.svg`.
pub fn maps(stem: &Path, title: &str, cols: usize, panels: &[MapPanel]) -> Result<()> {
    fonts()?;
    let cols = cols.max(1);
    let rows = panels.len().div_ceil(cols).max(1);
    let size = (440 * cols as u32, 420 * rows as u32 + 40);
    png_and_svg!(stem, size, |root| figure_on(
        root, title, rows, cols, panels
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The contour of the distance from a point lies on the circle of that radius (within the
    /// linear interpolation's error, a small share of a cell), and closes around it.
    #[test]
    fn contours_of_a_distance_field_are_circles() {
        let (n, h) = (80usize, 0.1);
        let c = [4.0, 4.0];
        let values: Vec<f64> = (0..n * n)
            .map(|k| {
                let (ix, iy) = ((k % n) as f64, (k / n) as f64);
                ((ix + 0.5) * h - c[0]).hypot((iy + 0.5) * h - c[1])
            })
            .collect();
        let segs = contour(n, n, [0.0, 0.0], h, &values, 2.5);
        // The circle's length over the longest a segment can be (a cell's diagonal).
        assert!(segs.len() as f64 >= 2.0 * std::f64::consts::PI * 2.5 / (h * 2f64.sqrt()));
        for s in &segs {
            for q in s {
                let r = (q[0] - c[0]).hypot(q[1] - c[1]);
                // Linear interpolation of r along a cell edge errs by at most h²/(8r)
                // (|r''| ≤ 1/r) = 5e-4 m here; 1 cm is that with a 20× margin.
                assert!((r - 2.5).abs() < 0.01, "{q:?} at {r}");
            }
        }
        assert!(contour(n, n, [0.0, 0.0], h, &values, 100.0).is_empty());
    }

    #[test]
    fn the_heat_map_runs_dark_to_light() {
        let lum =
            |c: RGBColor| 0.3 * f64::from(c.0) + 0.59 * f64::from(c.1) + 0.11 * f64::from(c.2);
        let mut last = -1.0;
        for k in 0..=31 {
            let l = lum(heat(f64::from(k) / 31.0));
            assert!(l > last, "step {k}");
            last = l;
        }
    }
}
