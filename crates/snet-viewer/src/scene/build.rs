//! [`build`]: a [`Snapshot`] (plus the trails and recent messages a viewer keeps) as the
//! frame's instances. Sizes are in metres with pixel floors, so one scene suits any zoom.

use super::{Disc, Scene, Segment, f32x2};
use crate::palette::{self, Colouring, Layer};
use crate::trails::Trails;
use snet_core::levels::contour;
use snet_sim::snapshot::{MessageSnap, SElementSnap, Snapshot};

/// What to draw.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// The layer colouring the s-elements.
    pub layer: Layer,
    /// S-clique origins' range circles.
    pub ranges: bool,
    /// Robots' trails.
    pub trails: bool,
    /// Robots' planned paths.
    pub planned: bool,
    /// Isotherms of the source field (eq. 2.1) at 20–90 % of the strongest source's C.
    pub isotherms: bool,
    /// Contours of the arrival time T (§3.3) from the s-elements' values.
    pub arrival_contours: bool,
    /// Messages received in the last radio period, as lines sender → receiver.
    pub messages: bool,
    /// Receptions lost to collisions in the last radio period (the shared medium), as rings
    /// at the receivers.
    pub collisions: bool,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            layer: Layer::Clique,
            ranges: true,
            trails: true,
            planned: true,
            isotherms: true,
            arrival_contours: false,
            messages: false,
            collisions: true,
        }
    }
}

impl Options {
    /// The on/off options as (key, label, flag), in menu order: the desktop panel's
    /// checkboxes and the web page's (`#opt-KEY`) both come from this list.
    pub fn toggles(&mut self) -> [(&'static str, &'static str, &mut bool); 7] {
        [
            ("ranges", "s-clique ranges", &mut self.ranges),
            ("trails", "trails", &mut self.trails),
            ("planned", "planned paths", &mut self.planned),
            ("isotherms", "isotherms (eq. 2.1)", &mut self.isotherms),
            ("contours", "contours of T", &mut self.arrival_contours),
            ("messages", "messages in flight", &mut self.messages),
            (
                "collisions",
                "collisions (shared medium)",
                &mut self.collisions,
            ),
        ]
    }
}

/// Drawn radius of an s-element, m, and its floor, px.
const SELEMENT: (f32, f32) = (0.06, 1.5);
/// Drawn radius of an s-clique origin, m, and its floor, px.
const ORIGIN: (f32, f32) = (0.12, 3.0);
/// Drawn radius of a collision's ring at its receiver, m, and its floor, px.
const COLLISION: (f32, f32) = (0.15, 4.0);
/// Width of thin strokes (ranges, contours, paths), m.
const THIN: f32 = 0.025;
/// Samples of the longer world side for isotherms and T contours.
const CONTOUR_SAMPLES: usize = 160;

/// The instances of one frame.
#[must_use]
pub fn build(snap: &Snapshot, trails: &Trails, recent: &[MessageSnap], opts: &Options) -> Scene {
    SceneBuilder::default().build(snap, trails, recent, opts)
}

/// Builds the scenes of one run frame after frame, keeping what did not change since the last:
/// the isotherms (their 8 marching-squares passes over the field's samples), which depend on
/// the world box and the sources only. Its scenes equal [`build`]'s.
#[derive(Clone, Debug, Default)]
pub struct SceneBuilder {
    /// The world box and the sources (position, intensity) the isotherms were drawn for.
    isotherms: Option<(IsothermKey, Vec<Segment>)>,
}

type IsothermKey = (([f64; 2], [f64; 2]), Vec<([f64; 2], f64)>);

impl SceneBuilder {
    /// The scene of `snap` (see [`build`]).
    pub fn build(
        &mut self,
        snap: &Snapshot,
        trails: &Trails,
        recent: &[MessageSnap],
        opts: &Options,
    ) -> Scene {
        let mut scene = Scene {
            background: palette::BACKGROUND,
            ..Scene::default()
        };
        obstacles(snap, &mut scene);
        if opts.isotherms {
            let key: IsothermKey = (
                snap.world,
                snap.sources
                    .iter()
                    .map(|s| (s.position, s.intensity))
                    .collect(),
            );
            let fresh = self.isotherms.as_ref().is_none_or(|(k, _)| *k != key);
            if fresh {
                let mut lines = Scene::default();
                isotherms(snap, &mut lines);
                self.isotherms = Some((key, lines.under));
            }
            if let Some((_, lines)) = &self.isotherms {
                scene.under.extend_from_slice(lines);
            }
        }
        finish(snap, trails, recent, opts, scene)
    }
}

/// Everything after the isotherms, in drawing order.
fn finish(
    snap: &Snapshot,
    trails: &Trails,
    recent: &[MessageSnap],
    opts: &Options,
    mut scene: Scene,
) -> Scene {
    if opts.arrival_contours {
        arrival_contours(snap, &mut scene);
    }
    if opts.trails {
        robot_trails(snap, trails, &mut scene);
    }
    if opts.messages {
        scene.under.extend(recent.iter().map(|m| Segment {
            a: f32x2(m.from),
            b: f32x2(m.to),
            width: 0.0,
            colour: palette::MESSAGE,
        }));
    }
    selements(snap, opts, &mut scene);
    if opts.collisions {
        scene.discs.extend(snap.collisions.iter().map(|c| Disc {
            center: f32x2(c.at),
            radius: COLLISION.0,
            ring: THIN,
            min_px: COLLISION.1,
            colour: palette::COLLISION,
        }));
    }
    sources(snap, &mut scene);
    robots(snap, opts, &mut scene);
    scene
}

fn obstacles(snap: &Snapshot, scene: &mut Scene) {
    scene.under.extend(snap.obstacles.iter().map(|o| {
        let h = 0.5 * o.edge;
        Segment {
            a: f32x2([o.center[0] - h, o.center[1]]),
            b: f32x2([o.center[0] + h, o.center[1]]),
            width: o.edge as f32,
            colour: palette::OBSTACLE,
        }
    }));
}

fn selements(snap: &Snapshot, opts: &Options, scene: &mut Scene) {
    let colouring = Colouring::new(opts.layer, snap);
    scene
        .discs
        .reserve(snap.selements.len() + 2 * snap.cliques.len());
    scene
        .discs
        .extend(snap.selements.iter().filter(|e| !e.origin).map(|e| Disc {
            center: f32x2(e.position),
            radius: SELEMENT.0,
            ring: 0.0,
            min_px: SELEMENT.1,
            colour: colouring.of(e),
        }));
    // Origins over the others: their colour, a dark outline and (optionally) their range.
    for e in snap.selements.iter().filter(|e| e.origin) {
        origin(e, &colouring, scene);
    }
    if opts.ranges {
        scene.discs.extend(snap.cliques.iter().map(|c| Disc {
            center: f32x2(c.position),
            radius: c.range as f32,
            ring: THIN,
            min_px: 0.0,
            colour: palette::RANGE,
        }));
    }
}

fn origin(e: &SElementSnap, colouring: &Colouring, scene: &mut Scene) {
    let at = f32x2(e.position);
    scene.discs.push(Disc {
        center: at,
        radius: ORIGIN.0,
        ring: 0.0,
        min_px: ORIGIN.1,
        colour: colouring.of(e),
    });
    scene.discs.push(Disc {
        center: at,
        radius: ORIGIN.0,
        ring: 0.03,
        min_px: ORIGIN.1,
        colour: palette::OUTLINE,
    });
}

/// A source's drawn radius grows with the square root of its current intensity C (area ∝ C):
/// 0.05 m + 0.02 m·√C (0.25 m at the thesis's C = 100).
fn source_radius(intensity: f64) -> f32 {
    (0.05 + 0.02 * intensity.max(0.0).sqrt()) as f32
}

fn sources(snap: &Snapshot, scene: &mut Scene) {
    for s in &snap.sources {
        let r = source_radius(s.intensity);
        scene.discs.push(Disc {
            center: f32x2(s.position),
            radius: r,
            ring: 0.0,
            min_px: 4.0,
            colour: palette::SOURCE,
        });
        scene.discs.push(Disc {
            center: f32x2(s.position),
            radius: r,
            ring: 0.03,
            min_px: 4.0,
            colour: palette::OUTLINE,
        });
    }
}

fn robots(snap: &Snapshot, opts: &Options, scene: &mut Scene) {
    for r in &snap.robots {
        let at = [r.pose.x, r.pose.y];
        let radius = r.radius as f32;
        scene.discs.push(Disc {
            center: f32x2(at),
            radius,
            ring: 0.0,
            min_px: 4.0,
            colour: palette::robot(r.id),
        });
        scene.discs.push(Disc {
            center: f32x2(at),
            radius,
            ring: 0.02,
            min_px: 4.0,
            colour: palette::OUTLINE,
        });
        let (s, c) = r.pose.heading.sin_cos();
        let tip = [at[0] + 1.4 * r.radius * c, at[1] + 1.4 * r.radius * s];
        scene.over.push(Segment {
            a: f32x2(at),
            b: f32x2(tip),
            width: 0.03,
            colour: palette::OUTLINE,
        });
        if opts.planned && !r.planned.is_empty() {
            let mut last = at;
            for p in &r.planned {
                scene.over.push(Segment {
                    a: f32x2(last),
                    b: f32x2(*p),
                    width: THIN,
                    colour: palette::PLANNED,
                });
                last = *p;
            }
        }
    }
}

fn robot_trails(snap: &Snapshot, trails: &Trails, scene: &mut Scene) {
    for (i, r) in snap.robots.iter().enumerate() {
        let [red, green, blue, _] = palette::robot(r.id);
        let pts: Vec<&[f64; 2]> = trails.of(i).collect();
        let n = pts.len().max(2);
        for (k, w) in pts.windows(2).enumerate() {
            // Older points fade: alpha from 40 to 220 along the trail.
            let alpha = 40 + (180 * (k + 1) / (n - 1)).min(180);
            scene.under.push(Segment {
                a: f32x2(*w[0]),
                b: f32x2(*w[1]),
                width: 0.04,
                colour: [red, green, blue, alpha as u8],
            });
        }
    }
}

/// A regular sampling of the world box: `(nx, ny, min, h)`, cell centres at `min + (i + ½)h`.
fn sampling(snap: &Snapshot) -> (usize, usize, [f64; 2], f64) {
    let (min, max) = snap.world;
    let (w, hgt) = ((max[0] - min[0]).max(1e-6), (max[1] - min[1]).max(1e-6));
    let h = w.max(hgt) / CONTOUR_SAMPLES as f64;
    let nx = ((w / h).ceil() as usize).clamp(2, 4 * CONTOUR_SAMPLES);
    let ny = ((hgt / h).ceil() as usize).clamp(2, 4 * CONTOUR_SAMPLES);
    (nx, ny, min, h)
}

/// The isotherms of eq. 2.1, `T = max_s C_s/√(r_s² + 1)`, at 20, 30, …, 90 % of the strongest
/// source's C (as in the CLI's trace figures).
fn isotherms(snap: &Snapshot, scene: &mut Scene) {
    let top = snap
        .sources
        .iter()
        .map(|s| s.intensity)
        .fold(0.0f64, f64::max);
    if top.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
        return;
    }
    let (nx, ny, min, h) = sampling(snap);
    let values: Vec<f64> = (0..nx * ny)
        .map(|k| {
            let p = [
                min[0] + ((k % nx) as f64 + 0.5) * h,
                min[1] + ((k / nx) as f64 + 0.5) * h,
            ];
            snap.sources
                .iter()
                .map(|s| {
                    let r2 = (p[0] - s.position[0]).powi(2) + (p[1] - s.position[1]).powi(2);
                    s.intensity / (r2 + 1.0).sqrt()
                })
                .fold(f64::NEG_INFINITY, f64::max)
        })
        .collect();
    for k in 2..=9 {
        let level = top * f64::from(k) / 10.0;
        strokes(
            contour(nx, ny, min, h, &values, level),
            palette::ISOTHERM,
            scene,
        );
    }
}

/// Contours of T at eight levels between its least and greatest value, from the mean T of the
/// s-elements in each sample cell (cells without one are left out of the contour).
fn arrival_contours(snap: &Snapshot, scene: &mut Scene) {
    let Some(range) = palette::Range::of(snap, |e| e.arrival) else {
        return;
    };
    let (nx, ny, min, h) = sampling(snap);
    let (nx, ny, h) = (nx / 4 + 1, ny / 4 + 1, 4.0 * h);
    let mut sum = vec![0.0; nx * ny];
    let mut count = vec![0u32; nx * ny];
    for e in &snap.selements {
        let Some(t) = e.arrival.filter(|t| t.is_finite()) else {
            continue;
        };
        let ix = ((e.position[0] - min[0]) / h).floor();
        let iy = ((e.position[1] - min[1]) / h).floor();
        if ix >= 0.0 && iy >= 0.0 && (ix as usize) < nx && (iy as usize) < ny {
            let k = iy as usize * nx + ix as usize;
            sum[k] += t;
            count[k] += 1;
        }
    }
    let values: Vec<f64> = sum
        .iter()
        .zip(&count)
        .map(|(s, &c)| if c > 0 { s / f64::from(c) } else { f64::NAN })
        .collect();
    for k in 1..=8 {
        let level = range.min + (range.max - range.min) * f64::from(k) / 9.0;
        strokes(
            contour(nx, ny, min, h, &values, level),
            palette::CONTOUR,
            scene,
        );
    }
}

/// Contour segments (of [`snet_core::levels::contour`]) as thin strokes under the discs.
fn strokes(lines: Vec<[[f64; 2]; 2]>, colour: crate::scene::Rgba, scene: &mut Scene) {
    scene.under.extend(lines.into_iter().map(|[a, b]| Segment {
        a: f32x2(a),
        b: f32x2(b),
        width: THIN,
        colour,
    }));
}

#[cfg(test)]
mod tests {
    use super::*;
    use snet_sim::snapshot::{CliqueSnap, ObstacleSnap, RobotSnap, SourceSnap};

    /// Every toggle has its own key (the web page's `#opt-KEY` ids) and sets its own flag.
    #[test]
    fn each_toggle_sets_its_own_option() {
        let mut keys: Vec<&str> = Options::default()
            .toggles()
            .iter()
            .map(|(k, _, _)| *k)
            .collect();
        keys.sort_unstable();
        keys.dedup();
        assert_eq!(keys.len(), 7);
        for i in 0..7 {
            let mut o = Options::default();
            let before = o;
            for (k, (_, _, on)) in o.toggles().into_iter().enumerate() {
                if k == i {
                    *on = !*on;
                }
            }
            let changed = [
                o.ranges != before.ranges,
                o.trails != before.trails,
                o.planned != before.planned,
                o.isotherms != before.isotherms,
                o.arrival_contours != before.arrival_contours,
                o.messages != before.messages,
                o.collisions != before.collisions,
            ];
            assert_eq!(changed.iter().filter(|c| **c).count(), 1, "toggle {i}");
            assert!(changed[i], "toggle {i}");
        }
    }

    fn snap() -> Snapshot {
        let mut s = Snapshot {
            world: ([0.0, 0.0], [10.0, 10.0]),
            ..Snapshot::default()
        };
        for k in 0..100u32 {
            s.selements.push(SElementSnap {
                id: k,
                position: [f64::from(k % 10) + 0.5, f64::from(k / 10) + 0.5],
                clique: Some(if k < 50 { 0 } else { 55 }),
                origin: k == 0 || k == 55,
                reading: Some(f64::from(k)),
                ..SElementSnap::default()
            });
        }
        s.cliques = vec![
            CliqueSnap {
                origin: 0,
                position: [0.5, 0.5],
                range: 2.0,
                members: 50,
            },
            CliqueSnap {
                origin: 55,
                position: [5.5, 5.5],
                range: 2.0,
                members: 50,
            },
        ];
        s.robots = vec![RobotSnap {
            radius: 0.2,
            planned: vec![[9.0, 9.0]],
            ..RobotSnap::default()
        }];
        s.obstacles = vec![ObstacleSnap {
            center: [3.0, 7.0],
            edge: 1.0,
        }];
        s.sources = vec![SourceSnap {
            position: [8.0, 8.0],
            intensity: 10.0,
        }];
        s
    }

    /// The instance counts follow the snapshot: one disc per s-element, an outline per origin,
    /// a ring per s-clique, two per source and per robot.
    #[test]
    fn instance_counts_follow_the_snapshot() {
        let s = snap();
        let opts = Options {
            isotherms: false,
            ..Options::default()
        };
        let scene = build(&s, &Trails::new(10), &[], &opts);
        assert_eq!(scene.discs.len(), 100 + 2 + 2 + 2 + 2);
        assert_eq!(scene.under.len(), 1);
        assert_eq!(scene.over.len(), 2);
        let plain = build(
            &s,
            &Trails::new(10),
            &[],
            &Options {
                ranges: false,
                planned: false,
                isotherms: false,
                ..Options::default()
            },
        );
        assert_eq!(plain.discs.len(), 100 + 2 + 2 + 2);
        // Collisions (the shared medium): one ring each, drawn when asked.
        let mut s = s;
        s.collisions = vec![snet_sim::snapshot::CollisionSnap::default(); 3];
        let with = build(&s, &Trails::new(10), &[], &opts);
        assert_eq!(with.discs.len(), scene.discs.len() + 3);
        let without = Options {
            collisions: false,
            ..opts
        };
        assert_eq!(
            build(&s, &Trails::new(10), &[], &without).discs.len(),
            scene.discs.len()
        );
        assert_eq!(plain.over.len(), 1);
    }

    /// A builder's scenes equal fresh ones while the sources stay and after they change
    /// (a decayed intensity, a moved source): the cached isotherms are redrawn.
    #[test]
    fn a_builder_redraws_the_isotherms_when_the_sources_change() {
        let mut s = snap();
        s.world = ([-10.0, -10.0], [26.0, 26.0]);
        let trails = Trails::new(10);
        let opts = Options::default();
        let mut builder = SceneBuilder::default();
        let first = builder.build(&s, &trails, &[], &opts);
        assert_eq!(first, build(&s, &trails, &[], &opts));
        assert_eq!(builder.build(&s, &trails, &[], &opts), first);
        s.sources[0].intensity = 7.0;
        let decayed = builder.build(&s, &trails, &[], &opts);
        assert_ne!(decayed, first);
        assert_eq!(decayed, build(&s, &trails, &[], &opts));
        s.sources[0].position = [2.0, 3.0];
        assert_eq!(
            builder.build(&s, &trails, &[], &opts),
            build(&s, &trails, &[], &opts)
        );
    }

    /// Isotherm points lie where eq. 2.1 has the level's value: r = √((C/T)² − 1).
    #[test]
    fn isotherms_lie_on_the_closed_form_circles() {
        let mut s = snap();
        s.world = ([-10.0, -10.0], [26.0, 26.0]);
        let scene = build(&s, &Trails::new(10), &[], &Options::default());
        let segs: Vec<_> = scene
            .under
            .iter()
            .filter(|g| g.colour == palette::ISOTHERM)
            .collect();
        assert!(segs.len() > 100);
        let radii: Vec<f64> = (2..=9)
            .map(|k| ((10.0 / f64::from(k)).powi(2) - 1.0).sqrt())
            .collect();
        for g in segs {
            let r = (f64::from(g.a[0]) - 8.0).hypot(f64::from(g.a[1]) - 8.0);
            // Within 2 % of the nearest level's radius or a sample cell (0.225 m), whichever is
            // larger: linear interpolation of T across a cell.
            let best = radii
                .iter()
                .map(|q| (r - q).abs())
                .fold(f64::INFINITY, f64::min);
            assert!(best < 0.225, "a point at r = {r}");
        }
    }
}
