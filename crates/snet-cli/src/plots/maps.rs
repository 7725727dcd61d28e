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

/// A colour for `t ∈ [0, 1]`: [`snet_core::levels::ramp`] as a plotters colour.
#[must_use]
pub fn heat(t: f64) -> RGBColor {
    let [r, g, b] = snet_core::levels::ramp(t);
    RGBColor(r, g, b)
}

pub use snet_core::levels::contour;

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
