//! The random obstacles of a scenario ([`random_obstacles`]): part of the scenario model, since
//! validation, the world and the terrain all read the same squares from the run's seed.

/// The work [`random_obstacles`] may do: draws × robot specs checked against each draw. At
/// a few nanoseconds a check this is well under a second, so every scenario is placed or
/// refused (validation names the shortfall) within one (issue 21); valid scenarios place
/// each square in a few draws and never reach it.
pub const PLACEMENT_BUDGET: u64 = 20_000_000;

/// The scenario's random obstacles: `count` squares with centres uniform in the world, drawn
/// from the run's layout stream; a square that would touch a robot's start disc (any copy's) is drawn
/// again (at most 1000 tries each, then skipped), so a valid scenario stays feasible. The
/// placement stops when it has spent [`PLACEMENT_BUDGET`].
#[must_use]
pub fn random_obstacles(s: &super::Scenario) -> Vec<super::Obstacle> {
    use rand::RngExt;
    let Some(spec) = s.world.random_obstacles else {
        return Vec::new();
    };
    let mut rng = crate::rng::stream(s.seed, None, crate::rng::Purpose::Layout);
    let (min, max) = (s.world.min, s.world.max);
    // Every copy's start disc (`RobotSpec::copy_offset`), not only the spec's first.
    let clear = |c: [f64; 2]| {
        s.robots.iter().all(|r| {
            (0..r.count).all(|k| {
                let [ox, oy] = r.copy_offset(k);
                let dx = ((r.start[0] + ox - c[0]).abs() - 0.5 * spec.edge).max(0.0);
                let dy = ((r.start[1] + oy - c[1]).abs() - 0.5 * spec.edge).max(0.0);
                dx * dx + dy * dy >= r.radius * r.radius
            })
        })
    };
    let mut out = Vec::with_capacity(spec.count as usize);
    let per_draw = s
        .robots
        .iter()
        .map(|r| u64::from(r.count))
        .sum::<u64>()
        .max(1);
    let mut spent = 0u64;
    for _ in 0..spec.count {
        for _ in 0..1000 {
            spent += per_draw;
            if spent > PLACEMENT_BUDGET {
                return out;
            }
            let c = [
                min[0] + (max[0] - min[0]) * rng.random::<f64>(),
                min[1] + (max[1] - min[1]) * rng.random::<f64>(),
            ];
            if clear(c) {
                out.push(super::Obstacle {
                    center: c,
                    edge: spec.edge,
                });
                break;
            }
        }
    }
    out
}
