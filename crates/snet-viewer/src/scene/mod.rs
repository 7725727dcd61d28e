//! The scene: what one frame draws, as two kinds of instances (discs and segments) in world
//! coordinates, built from a [`snet_sim::snapshot::Snapshot`] by [`build`] and drawn by
//! [`renderer::SceneRenderer`] into any wgpu texture view with a constant number of draw calls.

pub mod build;
pub mod renderer;

use bytemuck::{Pod, Zeroable};

/// An RGBA colour, sRGB-encoded, 8 bits a channel.
pub type Rgba = [u8; 4];

/// A filled disc or a ring (instance of the disc pipeline).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Disc {
    /// Centre, m (world frame).
    pub center: [f32; 2],
    /// Outer radius, m.
    pub radius: f32,
    /// Ring width, m; 0 fills the disc.
    pub ring: f32,
    /// The least radius on screen, px (points stay visible when zoomed far out).
    pub min_px: f32,
    /// Colour.
    pub colour: Rgba,
}

/// A straight stroke of a width (instance of the segment pipeline); a square obstacle of edge
/// `e` is the stroke of width `e` across its middle.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Segment {
    /// Start, m.
    pub a: [f32; 2],
    /// End, m.
    pub b: [f32; 2],
    /// Width, m (at least one pixel on screen).
    pub width: f32,
    /// Colour.
    pub colour: Rgba,
}

/// One frame's instances in drawing order: `under` (obstacles, contours, trails, messages),
/// then `discs` (s-elements, s-clique ranges, sources, robots), then `over` (headings,
/// planned paths).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Scene {
    /// Clear colour.
    pub background: Rgba,
    /// Strokes under the discs.
    pub under: Vec<Segment>,
    /// Discs and rings.
    pub discs: Vec<Disc>,
    /// Strokes over the discs.
    pub over: Vec<Segment>,
}

impl Scene {
    /// Instances in all.
    #[must_use]
    pub fn instances(&self) -> usize {
        self.under.len() + self.discs.len() + self.over.len()
    }
}

/// The point `p` (m, f64) as the renderer's f32.
#[must_use]
pub(crate) fn f32x2(p: [f64; 2]) -> [f32; 2] {
    [p[0] as f32, p[1] as f32]
}
