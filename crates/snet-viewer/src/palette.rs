//! Colours: the s-element layers a user chooses between, and the fixed colours of everything
//! else. Scalar layers use [`snet_core::levels::ramp`], the ramp of the CLI's figures, so a
//! screenshot and a `snet reproduce` figure read the same way.

use crate::scene::Rgba;
use snet_sim::snapshot::{SElementSnap, Snapshot};

/// The layer that colours the s-elements.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Layer {
    /// Temperature reading (eq. 2.2), dark (cold) to light (hot).
    Reading,
    /// The reaction–diffusion / stripe pattern bit (§3.2): white or black.
    Pattern,
    /// Arrival time T of the distributed Eikonal (§3.3), dark (early) to light (late).
    Arrival,
    /// S-clique membership (§3.1): one colour per origin.
    #[default]
    Clique,
    /// The channel-busy share of each s-clique on the shared medium (its members' airtime
    /// over the run's time), dark idle to light busy.
    Air,
}

impl Layer {
    /// Every layer, in menu order.
    pub const ALL: [Layer; 5] = [
        Layer::Clique,
        Layer::Reading,
        Layer::Pattern,
        Layer::Arrival,
        Layer::Air,
    ];

    /// Its name in menus, legends and `snet render --layer`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Layer::Reading => "reading",
            Layer::Pattern => "pattern",
            Layer::Arrival => "arrival",
            Layer::Clique => "clique",
            Layer::Air => "air",
        }
    }

    /// The layer called `name`.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Layer> {
        Layer::ALL.into_iter().find(|l| l.name() == name)
    }

    /// What the colours mean, for the legend.
    #[must_use]
    pub fn legend(self) -> &'static str {
        match self {
            Layer::Reading => "temperature reading: dark cold to light hot (grey: none yet)",
            Layer::Pattern => "pattern bit: white stripe gold, black stripe dark (grey: none)",
            Layer::Arrival => "arrival time T: dark early to light late (grey: not reached)",
            Layer::Clique => "s-clique: one colour per origin (grey: no clique yet)",
            Layer::Air => {
                "channel-busy share of the s-clique (its members' airtime over the time): dark idle to light busy (grey: the ideal medium, or no clique)"
            }
        }
    }
}

/// Clear colour.
pub const BACKGROUND: Rgba = [250, 250, 247, 255];
/// Obstacles.
pub const OBSTACLE: Rgba = [120, 120, 128, 255];
/// An s-element with nothing to show in the chosen layer.
pub const NONE: Rgba = [170, 170, 170, 255];
/// A white pattern bit (gold, as in the §5.3 figures).
pub const WHITE_BIT: Rgba = [222, 170, 20, 255];
/// A black pattern bit.
pub const BLACK_BIT: Rgba = [45, 45, 60, 255];
/// S-clique origins' range circles.
pub const RANGE: Rgba = [40, 90, 200, 150];
/// Sources.
pub const SOURCE: Rgba = [215, 40, 30, 230];
/// Isotherms of eq. 2.1.
pub const ISOTHERM: Rgba = [215, 40, 30, 110];
/// Contours of the arrival time T.
pub const CONTOUR: Rgba = [20, 120, 110, 160];
/// A robot's outline and heading.
pub const OUTLINE: Rgba = [20, 20, 20, 255];
/// Planned paths.
pub const PLANNED: Rgba = [60, 60, 60, 200];
/// Messages in flight.
pub const MESSAGE: Rgba = [30, 140, 255, 120];
/// A reception lost to a collision (shared medium): a ring at the receiver.
pub const COLLISION: Rgba = [220, 30, 200, 230];

/// Categorical colours (s-cliques, robots): twelve hues that stay apart on white.
const CATEGORIES: [[u8; 3]; 12] = [
    [31, 119, 180],
    [255, 127, 14],
    [44, 160, 44],
    [214, 39, 40],
    [148, 103, 189],
    [140, 86, 75],
    [227, 119, 194],
    [23, 190, 207],
    [188, 189, 34],
    [92, 92, 214],
    [0, 128, 96],
    [204, 102, 0],
];

/// The colour of category `k` (s-clique origin ID or robot ID): IDs that differ by less than
/// twelve get different colours (the twelve are visited in steps of 7, coprime to 12).
#[must_use]
pub fn category(k: u32) -> Rgba {
    let [r, g, b] = CATEGORIES[((k % 12) * 7 % 12) as usize];
    [r, g, b, 255]
}

/// The colour of robot `id`.
#[must_use]
pub fn robot(id: u32) -> Rgba {
    let [r, g, b] = CATEGORIES[id as usize % CATEGORIES.len()];
    [r, g, b, 255]
}

/// The value range of a scalar layer over a snapshot's s-elements (finite values only).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    /// Least value.
    pub min: f64,
    /// Greatest value.
    pub max: f64,
}

impl Range {
    /// The range of `value` over `snap`'s s-elements, `None` when none has a finite one.
    #[must_use]
    pub fn of(snap: &Snapshot, value: impl Fn(&SElementSnap) -> Option<f64>) -> Option<Range> {
        let mut r: Option<Range> = None;
        for v in snap.selements.iter().filter_map(&value) {
            if !v.is_finite() {
                continue;
            }
            let x = r.get_or_insert(Range { min: v, max: v });
            x.min = x.min.min(v);
            x.max = x.max.max(v);
        }
        r
    }

    /// `v`'s place in the range, in [0, 1] (the middle for an empty range).
    #[must_use]
    pub fn unit(&self, v: f64) -> f64 {
        let w = self.max - self.min;
        if w > 0.0 {
            ((v - self.min) / w).clamp(0.0, 1.0)
        } else {
            0.5
        }
    }
}

/// Colours s-elements by one layer over one snapshot.
#[derive(Clone, Copy, Debug)]
pub struct Colouring {
    layer: Layer,
    range: Option<Range>,
}

impl Colouring {
    /// The colouring of `layer` over `snap` (scalar layers scale to the snapshot's range).
    #[must_use]
    pub fn new(layer: Layer, snap: &Snapshot) -> Self {
        let range = match layer {
            Layer::Reading => Range::of(snap, |e| e.reading),
            Layer::Arrival => Range::of(snap, |e| e.arrival),
            Layer::Air => Range::of(snap, |e| e.air),
            Layer::Pattern | Layer::Clique => None,
        };
        Self { layer, range }
    }

    /// The range the scalar layer spans, for the legend.
    #[must_use]
    pub fn range(&self) -> Option<Range> {
        self.range
    }

    /// The colour of s-element `e`.
    #[must_use]
    pub fn of(&self, e: &SElementSnap) -> Rgba {
        let scalar = |v: Option<f64>| match (v, self.range) {
            (Some(v), Some(r)) if v.is_finite() => {
                let [r, g, b] = snet_core::levels::ramp(r.unit(v));
                [r, g, b, 255]
            }
            _ => NONE,
        };
        match self.layer {
            Layer::Reading => scalar(e.reading),
            Layer::Arrival => scalar(e.arrival),
            Layer::Air => scalar(e.air),
            Layer::Pattern => match e.pattern {
                Some(true) => WHITE_BIT,
                Some(false) => BLACK_BIT,
                None => NONE,
            },
            Layer::Clique => e.clique.map_or(NONE, category),
        }
    }
}

/// The legend rows of `layer` (colour, text) under its sentence [`Layer::legend`]: the
/// ramp's ends and middle with their values for a scalar layer of `snap`, the two bits for the
/// pattern, then the fixed colours. The desktop panel and the web page both show these.
#[must_use]
pub fn legend(layer: Layer, snap: Option<&Snapshot>) -> Vec<(Rgba, String)> {
    let mut rows = Vec::new();
    if let Some(r) = snap.and_then(|s| Colouring::new(layer, s).range()) {
        for k in [0.0, 0.5, 1.0] {
            let [red, g, b] = snet_core::levels::ramp(k);
            let v = r.min + k * (r.max - r.min);
            rows.push(([red, g, b, 255], format!("{v:.3}")));
        }
    }
    if layer == Layer::Pattern {
        rows.push((WHITE_BIT, "white".to_string()));
        rows.push((BLACK_BIT, "black".to_string()));
    }
    for (c, text) in [
        (RANGE, "s-clique origin's range"),
        (SOURCE, "source (area grows with intensity C)"),
        (OBSTACLE, "obstacle"),
        (MESSAGE, "message: sender to receiver"),
    ] {
        rows.push((c, text.to_string()));
    }
    rows
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layer_names_round_trip() {
        for l in Layer::ALL {
            assert_eq!(Layer::from_name(l.name()), Some(l));
        }
        assert_eq!(Layer::from_name("nope"), None);
    }

    #[test]
    fn neighbouring_cliques_get_different_colours() {
        for k in 0..200u32 {
            for d in 1..12 {
                assert_ne!(category(k), category(k + d), "origins {k} and {}", k + d);
            }
        }
    }

    #[test]
    fn scalar_layers_span_the_ramp_and_missing_values_are_grey() {
        let mut snap = Snapshot::default();
        for (i, r) in [Some(1.0), Some(3.0), None, Some(f64::NAN)]
            .into_iter()
            .enumerate()
        {
            snap.selements.push(SElementSnap {
                id: i as u32,
                reading: r,
                ..SElementSnap::default()
            });
        }
        let c = Colouring::new(Layer::Reading, &snap);
        assert_eq!(c.range(), Some(Range { min: 1.0, max: 3.0 }));
        let [r0, g0, b0] = snet_core::levels::ramp(0.0);
        let [r1, g1, b1] = snet_core::levels::ramp(1.0);
        assert_eq!(c.of(&snap.selements[0]), [r0, g0, b0, 255]);
        assert_eq!(c.of(&snap.selements[1]), [r1, g1, b1, 255]);
        assert_eq!(c.of(&snap.selements[2]), NONE);
        assert_eq!(c.of(&snap.selements[3]), NONE);
    }

    /// The layer `air` colours s-elements by their clique's channel-busy share on the ramp
    /// (the busiest lightest), grey where there is none (the ideal medium).
    #[test]
    fn the_air_layer_ramps_the_busy_share() {
        let mut snap = Snapshot::default();
        for (k, air) in [(0u32, Some(0.01)), (1, Some(0.2)), (2, None)] {
            snap.selements.push(SElementSnap {
                id: k,
                clique: Some(k),
                air,
                ..SElementSnap::default()
            });
        }
        let c = Colouring::new(Layer::Air, &snap);
        let [idle, busy, none] = [0, 1, 2].map(|k| c.of(&snap.selements[k]));
        assert_ne!(idle, busy);
        assert_eq!(none, NONE);
        let lum = |c: Rgba| u32::from(c[0]) + u32::from(c[1]) + u32::from(c[2]);
        assert!(lum(busy) > lum(idle), "{idle:?} {busy:?}");
    }
}
