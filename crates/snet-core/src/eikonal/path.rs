//! Interpolation of a travel-time field and path extraction by gradient descent.

use super::error::EikonalError;
use super::grid::Grid;

/// The four cells around `(x, y)` for bilinear interpolation between cell centres, with the
/// fractional offsets: `(i00, i10, i01, i11, fx, fy)`.
fn stencil(g: &Grid, x: f64, y: f64) -> (usize, usize, usize, usize, f64, f64) {
    let h = g.h();
    let gx = (x / h - 0.5).clamp(0.0, (g.nx() - 1) as f64);
    let gy = (y / h - 0.5).clamp(0.0, (g.ny() - 1) as f64);
    let ix = (gx.floor() as usize).min(g.nx().saturating_sub(2));
    let iy = (gy.floor() as usize).min(g.ny().saturating_sub(2));
    let ix1 = (ix + 1).min(g.nx() - 1);
    let iy1 = (iy + 1).min(g.ny() - 1);
    (
        g.index(ix, iy),
        g.index(ix1, iy),
        g.index(ix, iy1),
        g.index(ix1, iy1),
        gx - ix as f64,
        gy - iy as f64,
    )
}

/// Corner values with unreachable (`∞`) corners replaced by the largest finite corner plus
/// one cell: the interpolant then rises towards masked cells instead of becoming `∞`.
fn corners(t: &[f64], idx: [usize; 4], h: f64) -> Option<[f64; 4]> {
    let v = idx.map(|i| t[i]);
    let max = v
        .iter()
        .copied()
        .filter(|x| x.is_finite())
        .fold(f64::NEG_INFINITY, f64::max);
    if !max.is_finite() {
        return None;
    }
    Some(v.map(|x| if x.is_finite() { x } else { max + h }))
}

/// Bilinear interpolation of the arrival times `t` (on `grid`) at `(x, y)` (m). `None` when
/// no corner is reachable.
#[must_use]
pub fn value_at(grid: &Grid, t: &[f64], x: f64, y: f64) -> Option<f64> {
    let (a, b, c, d, fx, fy) = stencil(grid, x, y);
    let v = corners(t, [a, b, c, d], grid.h())?;
    Some((v[0] * (1.0 - fx) + v[1] * fx) * (1.0 - fy) + (v[2] * (1.0 - fx) + v[3] * fx) * fy)
}

/// Gradient of the bilinear interpolant at `(x, y)` (s/m).
#[must_use]
pub fn gradient_at(grid: &Grid, t: &[f64], x: f64, y: f64) -> Option<(f64, f64)> {
    let (a, b, c, d, fx, fy) = stencil(grid, x, y);
    let v = corners(t, [a, b, c, d], grid.h())?;
    let h = grid.h();
    let gx = ((v[1] - v[0]) * (1.0 - fy) + (v[3] - v[2]) * fy) / h;
    let gy = ((v[2] - v[0]) * (1.0 - fx) + (v[3] - v[1]) * fx) / h;
    Some((gx, gy))
}

/// The path from `target` (m, grid frame) down the arrival times `t` to the source, by
/// midpoint (RK2) steps of length `step` (m) along `−∇T/|∇T|` (thesis §3.3.1). The path
/// starts at the target and ends where `T` stops decreasing, within about a cell of the
/// source. It never enters a masked (unreachable) cell: `T` rises towards them.
pub fn extract_path(
    grid: &Grid,
    t: &[f64],
    target: (f64, f64),
    step: f64,
) -> Result<Vec<(f64, f64)>, EikonalError> {
    if t.len() != grid.len() {
        return Err(EikonalError::LengthMismatch {
            what: "arrival times",
            got: t.len(),
            expected: grid.len(),
        });
    }
    if !(step.is_finite() && step > 0.0) {
        return Err(EikonalError::BadStep(step));
    }
    let (x, y) = target;
    if !(x.is_finite() && y.is_finite() && grid.contains(x, y)) {
        return Err(EikonalError::TargetOutside { x, y });
    }
    let (cx, cy) = grid.cell_of(x, y);
    if !t[grid.index(cx, cy)].is_finite() {
        return Err(EikonalError::Unreachable { x, y });
    }
    let w = grid.nx() as f64 * grid.h();
    let hgt = grid.ny() as f64 * grid.h();
    let clamp = |p: (f64, f64)| (p.0.clamp(0.0, w), p.1.clamp(0.0, hgt));
    let dir = |p: (f64, f64)| {
        let (gx, gy) = gradient_at(grid, t, p.0, p.1)?;
        let n = gx.hypot(gy);
        (n > 0.0).then(|| (-gx / n, -gy / n))
    };
    let mut path = vec![(x, y)];
    let mut p = (x, y);
    let mut tp = value_at(grid, t, x, y).unwrap_or(f64::INFINITY);
    // A path is at most a few times the grid's perimeter long.
    let max_steps = (4.0 * (w + hgt) / step).ceil() as usize + 16;
    for _ in 0..max_steps {
        let Some(d1) = dir(p) else { break };
        let mid = clamp((p.0 + 0.5 * step * d1.0, p.1 + 0.5 * step * d1.1));
        let d2 = dir(mid).unwrap_or(d1);
        let q = clamp((p.0 + step * d2.0, p.1 + step * d2.1));
        let tq = value_at(grid, t, q.0, q.1).unwrap_or(f64::INFINITY);
        if tq.is_nan() || tq >= tp {
            break;
        }
        path.push(q);
        p = q;
        tp = tq;
    }
    Ok(path)
}
