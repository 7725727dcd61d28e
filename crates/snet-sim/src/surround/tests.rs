//! Tests of the surround's geometry and roles.

use super::*;
use snet_core::math::Point;

/// The vertex assignment for a square and a pentagon: the holders' side plus the movers'
/// vertices form a regular polygon (all sides equal to the holders' distance).
#[test]
fn assigned_vertices_form_a_regular_polygon() {
    for team in [3usize, 4, 5, 7] {
        let side = 0.8;
        let movers: Vec<(RobotId, f64, f64)> = (0..team - 2)
            .map(|k| {
                // Movers scattered above the holders' line.
                let p = Point::new(0.2 * k as f64 - 0.3, 0.5 + 0.1 * k as f64);
                let da = p.coords.norm();
                let db = (p - Point::new(side, 0.0)).norm();
                (RobotId(k as u16 + 2), da, db)
            })
            .collect();
        let v = SurroundSNet::assignment(team, side, &movers);
        assert_eq!(v.len(), team - 2);
        let mut ring = vec![Point::new(side, 0.0)];
        ring.extend(v.iter().map(|x| x.1));
        ring.push(Point::origin());
        for w in ring.windows(2) {
            approx::assert_relative_eq!((w[1] - w[0]).norm(), side, epsilon = 1e-9);
        }
        let ids: std::collections::BTreeSet<_> = v.iter().map(|x| x.0).collect();
        assert_eq!(ids.len(), team - 2);
    }
}

#[test]
fn the_holder_is_closest_to_the_others() {
    let r = RobotId;
    let table = BTreeMap::from([
        ((r(0), r(1)), 1.0),
        ((r(0), r(2)), 1.0),
        ((r(1), r(2)), 1.9),
    ]);
    assert_eq!(closest_to_others(&table), Some(r(0)));
}
