//! The camera: which rectangle of the world (m) a viewport shows. Pan, zoom about a point and
//! fit are plain arithmetic here; the renderer only reads [`Camera::uniform`].

use bytemuck::{Pod, Zeroable};

/// A view of the world: its centre and the metres per pixel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// World point at the viewport's centre, m.
    pub center: [f64; 2],
    /// Metres per pixel.
    pub m_per_px: f64,
}

/// What the shaders read (see `scene.wgsl`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct CameraUniform {
    /// World point at the centre of clip space.
    pub center: [f32; 2],
    /// Clip units per metre, per axis.
    pub scale: [f32; 2],
    /// Pixels per metre.
    pub px_per_m: f32,
    /// 1 when the target format is sRGB.
    pub srgb_target: u32,
    /// Padding to 16 bytes.
    pub pad: [f32; 2],
}

/// The least and most metres per pixel zoom allows (1 mm to 10 km a pixel).
const ZOOM_LIMITS: (f64, f64) = (1e-3, 1e4);

impl Camera {
    /// The camera that shows the rectangle `(min, max)` whole in a viewport of `size` pixels,
    /// centred, with a 4 % margin.
    #[must_use]
    pub fn fit(min: [f64; 2], max: [f64; 2], size: [u32; 2]) -> Self {
        let w = (max[0] - min[0]).abs().max(1e-6);
        let h = (max[1] - min[1]).abs().max(1e-6);
        let (px_w, px_h) = (f64::from(size[0].max(1)), f64::from(size[1].max(1)));
        Self {
            center: [0.5 * (min[0] + max[0]), 0.5 * (min[1] + max[1])],
            m_per_px: (w / px_w).max(h / px_h) * 1.04,
        }
    }

    /// The world point under pixel `px` (origin top left, y down) of a viewport of `size`.
    #[must_use]
    pub fn to_world(&self, px: [f64; 2], size: [u32; 2]) -> [f64; 2] {
        [
            self.center[0] + (px[0] - 0.5 * f64::from(size[0])) * self.m_per_px,
            self.center[1] - (px[1] - 0.5 * f64::from(size[1])) * self.m_per_px,
        ]
    }

    /// The pixel of world point `p`.
    #[must_use]
    pub fn to_px(&self, p: [f64; 2], size: [u32; 2]) -> [f64; 2] {
        [
            0.5 * f64::from(size[0]) + (p[0] - self.center[0]) / self.m_per_px,
            0.5 * f64::from(size[1]) - (p[1] - self.center[1]) / self.m_per_px,
        ]
    }

    /// Moves the view by a drag of `delta` pixels (the world follows the pointer).
    pub fn pan(&mut self, delta: [f64; 2]) {
        self.center[0] -= delta[0] * self.m_per_px;
        self.center[1] += delta[1] * self.m_per_px;
    }

    /// Zooms by `factor` (> 1 in) keeping the world point under pixel `px` where it is.
    pub fn zoom_at(&mut self, factor: f64, px: [f64; 2], size: [u32; 2]) {
        if !(factor.is_finite() && factor > 0.0) {
            return;
        }
        let before = self.to_world(px, size);
        self.m_per_px = (self.m_per_px / factor).clamp(ZOOM_LIMITS.0, ZOOM_LIMITS.1);
        let after = self.to_world(px, size);
        self.center[0] += before[0] - after[0];
        self.center[1] += before[1] - after[1];
    }

    /// The uniform for a viewport of `size` pixels.
    #[must_use]
    pub fn uniform(&self, size: [u32; 2], srgb_target: bool) -> CameraUniform {
        let px_per_m = 1.0 / self.m_per_px;
        CameraUniform {
            center: [self.center[0] as f32, self.center[1] as f32],
            scale: [
                (2.0 * px_per_m / f64::from(size[0].max(1))) as f32,
                (2.0 * px_per_m / f64::from(size[1].max(1))) as f32,
            ],
            px_per_m: px_per_m as f32,
            srgb_target: u32::from(srgb_target),
            pad: [0.0; 2],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    const SIZE: [u32; 2] = [800, 600];

    #[test]
    fn fit_shows_the_whole_rectangle() {
        let c = Camera::fit([-2.0, -1.0], [18.0, 9.0], SIZE);
        for corner in [[-2.0, -1.0], [18.0, 9.0], [-2.0, 9.0], [18.0, -1.0]] {
            let p = c.to_px(corner, SIZE);
            assert!(
                p[0] >= 0.0 && p[0] <= 800.0 && p[1] >= 0.0 && p[1] <= 600.0,
                "{p:?}"
            );
        }
        // The limiting axis (20 m over 800 px) fills all but the 4 % margin.
        assert_abs_diff_eq!(c.m_per_px, 20.0 / 800.0 * 1.04, epsilon = 1e-12);
    }

    #[test]
    fn pixels_and_world_round_trip_and_y_points_up() {
        let c = Camera::fit([0.0, 0.0], [10.0, 10.0], SIZE);
        let w = c.to_world([100.0, 50.0], SIZE);
        let back = c.to_px(w, SIZE);
        assert_abs_diff_eq!(back[0], 100.0, epsilon = 1e-9);
        assert_abs_diff_eq!(back[1], 50.0, epsilon = 1e-9);
        assert!(c.to_world([0.0, 0.0], SIZE)[1] > c.to_world([0.0, 600.0], SIZE)[1]);
    }

    #[test]
    fn zoom_keeps_the_point_under_the_pointer() {
        let mut c = Camera::fit([0.0, 0.0], [10.0, 10.0], SIZE);
        let px = [123.0, 456.0];
        let before = c.to_world(px, SIZE);
        c.zoom_at(2.5, px, SIZE);
        let after = c.to_world(px, SIZE);
        assert_abs_diff_eq!(before[0], after[0], epsilon = 1e-9);
        assert_abs_diff_eq!(before[1], after[1], epsilon = 1e-9);
        let m = c.m_per_px;
        c.zoom_at(f64::NAN, px, SIZE);
        assert_eq!(c.m_per_px, m);
    }

    #[test]
    fn a_drag_moves_the_world_with_the_pointer() {
        let mut c = Camera::fit([0.0, 0.0], [10.0, 10.0], SIZE);
        let grabbed = c.to_world([400.0, 300.0], SIZE);
        c.pan([30.0, -20.0]);
        let now = c.to_px(grabbed, SIZE);
        assert_abs_diff_eq!(now[0], 430.0, epsilon = 1e-9);
        assert_abs_diff_eq!(now[1], 280.0, epsilon = 1e-9);
    }

    /// The uniform maps the viewport's edges to clip ±1.
    #[test]
    fn the_uniform_maps_the_viewport_to_clip_space() {
        let c = Camera::fit([0.0, 0.0], [10.0, 10.0], SIZE);
        let u = c.uniform(SIZE, false);
        let right = c.to_world([800.0, 300.0], SIZE);
        let top = c.to_world([400.0, 0.0], SIZE);
        assert_abs_diff_eq!(
            f64::from(u.scale[0]) * (right[0] - c.center[0]),
            1.0,
            epsilon = 1e-5
        );
        assert_abs_diff_eq!(
            f64::from(u.scale[1]) * (top[1] - c.center[1]),
            1.0,
            epsilon = 1e-5
        );
    }
}
