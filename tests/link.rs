//! Robots talking to s-elements over the service channel (`snet_sim::link`): the §3.1.3 fix
//! and the `X1000100` gradient, as radio messages, against closed forms.

use approx::assert_relative_eq;
use rand::SeedableRng;
use snet_core::clique::{RangeTable, form_cliques};
use snet_core::ids::{AgentId, RobotId, SElementId};
use snet_core::math::{Point, Vector};
use snet_sim::link::{FrameInfo, Poll, SElementService, ServiceNet, StripeState};
use snet_sim::scenario::RadioSpec;

/// 60 s-elements on a jittered grid over 4 m × 4 m, reading the linear field
/// `T = 50 + 3x − 2y`, with their cliques (range 1.5 m, exact ranges).
fn network(loss: f64) -> (ServiceNet, Vec<(SElementId, Point)>, Point) {
    let mut positions = Vec::new();
    for k in 0..60u16 {
        let (i, j) = (f64::from(k % 8), f64::from(k / 8));
        let jitter = 0.05 * f64::from((k * 37) % 7) - 0.15;
        positions.push((
            SElementId(u32::from(k)),
            Point::new(0.5 * i + jitter, 0.5 * j - 0.5 * jitter),
        ));
    }
    let range = 1.5;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let table = RangeTable::measure(&positions, range, 0.0, &mut rng).expect("table");
    let cliques = form_cliques(&table);
    let frames: std::collections::BTreeMap<_, _> = cliques
        .cliques()
        .iter()
        .filter_map(|c| Some((c.origin, c.frame.clone()?)))
        .collect();
    let field = |p: &Point| 50.0 + 3.0 * p.x - 2.0 * p.y;
    let services = positions
        .iter()
        .map(|(id, p)| {
            let s = SElementService::new(*id, field(p), frames.get(id).cloned(), range);
            (s, *p)
        })
        .collect();
    let spec = RadioSpec {
        range,
        bandwidth: 9600.0,
        loss,
        bit_error_rate: 0.0,
        period: 0.01,
        ..RadioSpec::default()
    };
    let robot = Point::new(1.6, 1.4);
    let mut net = ServiceNet::new(&[robot], services, spec, 0.0, 7);
    net.start(&[robot]);
    (net, positions, robot)
}

/// Polls `f` once per period until it is ready (at most 100 periods).
fn await_ready<T>(
    net: &mut ServiceNet,
    at: Point,
    mut f: impl FnMut(&mut ServiceNet) -> Poll<T>,
) -> T {
    for _ in 0..100 {
        if let Poll::Ready(v) = f(net) {
            return v;
        }
        net.run_period(&[at]);
    }
    panic!("no answer in 100 periods");
}

#[test]
fn the_robot_fixes_itself_and_gets_the_gradient_over_the_radio() {
    let (mut net, positions, robot) = network(0.0);
    let heard: Vec<FrameInfo> =
        await_ready(&mut net, robot, |n| n.link(0).expect("robot 0").survey());
    assert!(heard.len() >= 2, "origins in range: {}", heard.len());
    let truth: std::collections::BTreeMap<SElementId, Point> = positions.into_iter().collect();
    for f in &heard {
        // The answer's range is the true distance to the origin (no ranging noise).
        assert_relative_eq!(f.range, (truth[&f.origin] - robot).norm(), epsilon = 1e-9);
        assert!(f.anchor_count >= 3, "{f:?}");
        let fix =
            await_ready(&mut net, robot, |n| n.link(0).expect("robot 0").fix(f)).expect("a fix");
        // Distances are frame-invariant: the fix is as far from the origin and from each
        // anchor as the robot truly is (anchor coordinates are sent to 1 mm).
        assert!(
            (fix.coords.norm() - f.range).abs() < 5e-3,
            "{fix} vs {}",
            f.range
        );
        for (id, p) in &f.anchors[..f.anchor_count] {
            let d = (truth[id] - robot).norm();
            assert!(((fix - p).norm() - d).abs() < 5e-3, "anchor {id}");
        }
        // The gradient at the fix, in the clique frame: the linear field's gradient has
        // length √13 in any frame (readings are sent in steps of 0.02, gradients too).
        let g: Vector = await_ready(&mut net, robot, |n| {
            n.link(0).expect("robot 0").gradient(f.origin, fix)
        })
        .expect("a gradient");
        assert!((g.norm() - 13f64.sqrt()).abs() < 0.05, "{g}");
    }
    let c = net.radio().counters(AgentId::Robot(RobotId(0)));
    // One survey, then a fix and a gradient request per clique, each sent once.
    assert_eq!(c.sent, 1 + 2 * heard.len() as u64, "{c:?}");
    assert!(c.bits > 8 * 5 * c.sent && c.energy > 0.0);
}

#[test]
fn the_gradient_points_uphill_towards_the_hottest_member() {
    let (mut net, _, robot) = network(0.0);
    let heard = await_ready(&mut net, robot, |n| n.link(0).expect("robot 0").survey());
    // In each frame the angle between the gradient and the direction from the robot to the
    // hottest member is the same as in the world: frames are rigid (or mirrored) copies.
    for f in &heard {
        let fix =
            await_ready(&mut net, robot, |n| n.link(0).expect("robot 0").fix(f)).expect("a fix");
        let g = await_ready(&mut net, robot, |n| {
            n.link(0).expect("robot 0").gradient(f.origin, fix)
        })
        .expect("a gradient");
        let to_hot = f.hottest.1 - fix;
        // The hottest member of a linear field lies uphill from most points: the gradient
        // has a positive component towards it when it is not the robot's own spot.
        if to_hot.norm() > 0.3 {
            assert!(g.dot(&to_hot) > 0.0, "{g} vs {to_hot}");
        }
    }
}

#[test]
fn answers_arrive_despite_losses() {
    let (mut net, _, robot) = network(0.3);
    // A survey reaches an origin and comes back with probability 0.7² here: ask until one
    // answers (the S-Net hop asks up to three times before it moves on).
    let mut heard = Vec::new();
    for _ in 0..5 {
        heard = await_ready(&mut net, robot, |n| n.link(0).expect("robot 0").survey());
        if !heard.is_empty() {
            break;
        }
    }
    assert!(!heard.is_empty());
    let fixes = heard
        .iter()
        .filter(|f| await_ready(&mut net, robot, |n| n.link(0).expect("robot 0").fix(f)).is_some())
        .count();
    assert!(fixes >= 1, "{fixes} of {}", heard.len());
    let totals = net.radio().totals();
    assert!(
        totals.lost > 0 && totals.delivered > totals.lost,
        "{totals:?}"
    );
}

/// "Is Home around" (§4.2): every s-element in range that holds a stripe pattern answers
/// with the snet message "stripe" — its bit, its Home membership and whether it is the
/// flood's hottest s-element, its position in Home's frame and the far end's — and the robot sees the
/// answers nearest first with its measured ranges.
#[test]
fn s_elements_answer_is_home_around_with_their_stripe_bits() {
    let positions: Vec<(SElementId, Point)> = (0..6u32)
        .map(|k| (SElementId(k), Point::new(0.3 * f64::from(k), 0.0)))
        .collect();
    let services = positions
        .iter()
        .map(|(id, p)| {
            // Home's frame: Home at (−10, 0), the line along +x, so `at` is (x + 10, y).
            let s = SElementService::new(*id, 10.0, None, 1.0).with_stripe(StripeState {
                white: id.0 % 2 == 0,
                home: id.0 == 4,
                hottest: id.0 == 5,
                at: Point::new(p.x + 10.0, p.y),
                far: 11.5,
            });
            (s, *p)
        })
        .collect();
    let spec = RadioSpec {
        range: 1.0,
        bandwidth: 9600.0,
        loss: 0.0,
        bit_error_rate: 0.0,
        period: 0.01,
        ..RadioSpec::default()
    };
    let robot = Point::new(1.2, 0.1);
    let mut net = ServiceNet::new(&[robot], services, spec, 0.0, 3);
    net.start(&[robot]);
    let answers = await_ready(&mut net, robot, |n| {
        n.link(0).map_or(Poll::Pending, |l| l.stripes_around())
    });
    // In range (1 m) of (1.2, 0.1): s-elements 1–5 (0.10–0.91 m away; s-element 0 is 1.20 m).
    let ids: Vec<u32> = answers.iter().map(|a| a.id.0).collect();
    assert_eq!(ids, vec![4, 3, 5, 2, 1], "{answers:?}");
    for a in &answers {
        assert_eq!(a.white, a.id.0 % 2 == 0);
        assert_eq!(a.home, a.id.0 == 4);
        assert_eq!(a.hottest, a.id.0 == 5);
        let p = positions[a.id.0 as usize].1;
        assert!((a.range - (p - robot).norm()).abs() < 1e-9, "{a:?}");
        // The Home frame travels in centimetres.
        assert!((a.at - Point::new(p.x + 10.0, p.y)).norm() <= 0.005 * 2f64.sqrt());
        assert_relative_eq!(a.far, 11.5);
    }
}
