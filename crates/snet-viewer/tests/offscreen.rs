//! The renderer on the software adapter: a fixed snapshot (≈ 400 s-elements in s-cliques,
//! 3 robots with trails and a planned path, an obstacle, a source) drawn at 400 × 300 and
//! compared with the committed golden image; and the layer choice changes the s-elements'
//! colours and nothing else.
//!
//! Needs a wgpu adapter: Mesa's lavapipe (`apt-get install mesa-vulkan-drivers libvulkan1`,
//! `WGPU_BACKEND=vulkan`) or llvmpipe through EGL (`WGPU_BACKEND=gl`); `.ci/run` installs it.
//! `SNET_BLESS=1 cargo test -p snet-viewer --test offscreen` rewrites the golden image (only
//! for an intended change of the drawing; say why in the commit).

use image::RgbaImage;
use snet_sim::snapshot::{
    CliqueSnap, ObstacleSnap, PoseSnap, RobotSnap, SElementSnap, Snapshot, SourceSnap,
};
use snet_viewer::camera::Camera;
use snet_viewer::offscreen::Offscreen;
use snet_viewer::palette::{self, Layer};
use snet_viewer::scene::build::{Options, build};
use snet_viewer::trails::Trails;
use std::path::Path;

const SIZE: [u32; 2] = [400, 300];

/// A deterministic layout: 20 × 20 s-elements on a jittered grid over [0, 20]², origins at
/// (2.5 + 5i, 2.5 + 5j) joining the s-elements within 3.6 m (the first by origin order).
fn fixture() -> (Snapshot, Trails) {
    let mut s = Snapshot {
        world: ([0.0, 0.0], [20.0, 20.0]),
        ..Snapshot::default()
    };
    let mut lcg = 12345u64;
    let mut jitter = || {
        lcg = lcg.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
        ((lcg >> 33) as f64 / f64::from(1u32 << 31) - 0.5) * 0.6
    };
    let origins: Vec<[f64; 2]> = (0..16)
        .map(|k| [2.5 + 5.0 * f64::from(k % 4), 2.5 + 5.0 * f64::from(k / 4)])
        .collect();
    for k in 0..400u32 {
        let mut p = [
            0.5 + f64::from(k % 20) + jitter(),
            0.5 + f64::from(k / 20) + jitter(),
        ];
        let origin = origins
            .iter()
            .position(|o| (o[0] - p[0]).hypot(o[1] - p[1]) < 0.45);
        if let Some(i) = origin {
            p = origins[i];
        }
        // S-elements lie in free space: none inside the obstacle (edge 2 at (9, 12)).
        if (p[0] - 9.0).abs() < 1.1 && (p[1] - 12.0).abs() < 1.1 {
            continue;
        }
        let clique = origins
            .iter()
            .position(|o| (o[0] - p[0]).hypot(o[1] - p[1]) <= 3.6)
            .map(|i| 1000 + i as u32);
        s.selements.push(SElementSnap {
            id: k,
            position: p,
            reading: Some(100.0 / ((p[0] - 15.0).hypot(p[1] - 14.0).powi(2) + 1.0).sqrt()),
            pattern: Some(((p[0] + p[1]) / 5.0).floor() as i64 % 2 == 0),
            arrival: Some(p[0].hypot(p[1])),
            clique,
            origin: origin.is_some(),
            air: None,
        });
    }
    s.cliques = origins
        .iter()
        .enumerate()
        .map(|(i, o)| CliqueSnap {
            origin: 1000 + i as u32,
            position: *o,
            range: 3.6,
            members: 25,
        })
        .collect();
    s.obstacles = vec![ObstacleSnap {
        center: [9.0, 12.0],
        edge: 2.0,
    }];
    s.sources = vec![SourceSnap {
        position: [15.0, 14.0],
        intensity: 100.0,
    }];
    let mut trails = Trails::new(400);
    for t in 0..=60 {
        let f = f64::from(t) / 60.0;
        s.robots = (0..3u32)
            .map(|i| {
                let y0 = 3.0 + 4.0 * f64::from(i);
                let (x, y) = (2.0 + 10.0 * f, y0 + 2.0 * f * f);
                RobotSnap {
                    id: i,
                    radius: 0.3,
                    pose: PoseSnap {
                        x,
                        y,
                        heading: (4.0 * f).atan2(10.0),
                    },
                    trail_point: [x, y],
                    planned: if i == 1 {
                        vec![[14.0, 12.0], [15.0, 14.0]]
                    } else {
                        vec![]
                    },
                    ..RobotSnap::default()
                }
            })
            .collect();
        trails.push(&s);
    }
    (s, trails)
}

fn draw(layer: Layer) -> RgbaImage {
    let (snap, trails) = fixture();
    let opts = Options {
        layer,
        ..Options::default()
    };
    let scene = build(&snap, &trails, &[], &opts);
    let mut target = Offscreen::new(SIZE).unwrap_or_else(|e| panic!("{e}"));
    let camera = Camera::fit(snap.world.0, snap.world.1, SIZE);
    target
        .render(&scene, &camera)
        .unwrap_or_else(|e| panic!("{e}"))
}

/// Two renderers (lavapipe, llvmpipe, other Mesa versions) may round an antialiased edge
/// differently: a channel may differ by up to 2/255 anywhere, and by more on at most 0.5 % of
/// the pixels (edges cover ≈ 6 % of this frame).
#[test]
fn the_fixed_snapshot_matches_the_golden_image() {
    let img = draw(Layer::Clique);
    let golden = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/scene.png");
    if std::env::var_os("SNET_BLESS").is_some() {
        img.save(&golden).unwrap_or_else(|e| panic!("{e}"));
    }
    let want = image::open(&golden)
        .unwrap_or_else(|e| panic!("{}: {e}", golden.display()))
        .to_rgba8();
    assert_eq!(img.dimensions(), want.dimensions());
    let mut far = 0usize;
    for (a, b) in img.pixels().zip(want.pixels()) {
        let d =
            a.0.iter()
                .zip(b.0)
                .map(|(x, y)| x.abs_diff(y))
                .max()
                .unwrap_or(0);
        if d > 2 {
            far += 1;
        }
    }
    let share = far as f64 / f64::from(SIZE[0] * SIZE[1]);
    if share > 0.005 {
        let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("scene-actual.png");
        let _ = img.save(&out);
        panic!(
            "{far} pixels ({:.2} %) differ; actual frame in {}",
            100.0 * share,
            out.display()
        );
    }
}

/// The pixel at the centre of s-element `k` (not an origin) of the fixture.
fn centre_px(k: usize) -> (u32, u32) {
    let (snap, _) = fixture();
    let camera = Camera::fit(snap.world.0, snap.world.1, SIZE);
    let p = camera.to_px(snap.selements[k].position, SIZE);
    (p[0].floor() as u32, p[1].floor() as u32)
}

fn close(a: [u8; 4], b: [u8; 4]) -> bool {
    a.iter().zip(b).all(|(x, y)| x.abs_diff(y) <= 2)
}

/// Changing the layer recolours the s-elements (to the palette's colour of that layer) and
/// leaves the background and the obstacle as they were.
#[test]
fn the_layer_changes_the_s_elements_colours_and_nothing_else() {
    let (snap, _) = fixture();
    let by_clique = draw(Layer::Clique);
    let by_pattern = draw(Layer::Pattern);
    // S-element 21 is at (1.5, 1.5) ± jitter, a member of origin 1000, pattern bit white.
    let e = &snap.selements[21];
    assert!(!e.origin && e.clique == Some(1000) && e.pattern == Some(true));
    let (x, y) = centre_px(21);
    let a = by_clique.get_pixel(x, y).0;
    let b = by_pattern.get_pixel(x, y).0;
    assert!(close(a, palette::category(1000)), "{a:?}");
    assert!(close(b, palette::WHITE_BIT), "{b:?}");
    // A point of the obstacle off the trail that crosses it, and an empty corner of the world do not change.
    let camera = Camera::fit(snap.world.0, snap.world.1, SIZE);
    let o = camera.to_px([9.6, 12.7], SIZE);
    let (ox, oy) = (o[0] as u32, o[1] as u32);
    assert!(close(by_clique.get_pixel(ox, oy).0, palette::OBSTACLE));
    assert_eq!(by_clique.get_pixel(ox, oy), by_pattern.get_pixel(ox, oy));
    assert!(close(by_clique.get_pixel(2, 2).0, palette::BACKGROUND));
    assert_eq!(by_clique.get_pixel(2, 2), by_pattern.get_pixel(2, 2));
    // Many pixels change (every s-element's), but not most of the frame.
    let changed = by_clique
        .pixels()
        .zip(by_pattern.pixels())
        .filter(|(p, q)| p != q)
        .count();
    assert!(
        changed > 400 && changed < (SIZE[0] * SIZE[1] / 4) as usize,
        "{changed}"
    );
}
