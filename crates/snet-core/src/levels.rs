//! Level sets and their colours: the contours of a sampled scalar field by marching squares
//! (the isotherms of eq. 2.1, the contours of the arrival time `T` of §3.3, figs 3.10–3.12), and
//! the ordered colour ramp every figure and the viewer use for a scalar layer.

/// A colour for `t ∈ [0, 1]` from dark blue through teal and green to yellow (a
/// perceptually ordered map in the manner of viridis), quantised to 32 steps.
#[must_use]
pub fn ramp(t: f64) -> [u8; 3] {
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
    [mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2)]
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

    /// The ramp runs from dark to light in luminance, so a greyscale print keeps the order.
    #[test]
    fn the_ramp_runs_dark_to_light() {
        let lum =
            |c: [u8; 3]| 0.3 * f64::from(c[0]) + 0.59 * f64::from(c[1]) + 0.11 * f64::from(c[2]);
        let mut last = -1.0;
        for k in 0..=31 {
            let l = lum(ramp(f64::from(k) / 31.0));
            assert!(l > last, "step {k}");
            last = l;
        }
        assert_eq!(ramp(f64::NAN), ramp(1.0));
    }
}
