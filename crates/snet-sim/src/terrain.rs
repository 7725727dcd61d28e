//! The terrain of a run (§3.3, fig. 3.9): square obstacles and regions of other speeds, as a
//! speed map `F(x)` (a factor of a robot's maximum speed: 1 on the open floor, the region's
//! factor inside a region, the thesis's `F = ε` inside obstacles), line of sight between two
//! points, and the grid fast-marching reference path of snet-core on that map.
//!
//! Decision: s-elements range to each other by line of sight (the ranging of §3.1 measures a
//! straight distance, which a wall blocks): two s-elements with an obstacle between them have
//! no measured distance, hence no common s-clique frame and no Eikonal edge. The radio itself
//! passes walls.

use crate::scenario::{Obstacle, Scenario, SpeedRegion};
use snet_core::eikonal::{FastMarcher, Grid, Order, Seed, extract_path};
use snet_core::math::Point;

/// Obstacles and speed regions of one run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Terrain {
    obstacles: Vec<Obstacle>,
    regions: Vec<SpeedRegion>,
    obstacle_speed: f64,
}

impl Terrain {
    /// The terrain of `s`: explicit and random obstacles, its speed regions, and
    /// `path.obstacle_speed` (default 10⁻³) inside obstacles.
    #[must_use]
    pub fn of(s: &Scenario) -> Self {
        Self {
            obstacles: s
                .world
                .obstacles
                .iter()
                .copied()
                .chain(crate::scenario::random_obstacles(s))
                .collect(),
            regions: s.world.regions.clone(),
            obstacle_speed: s.path.map_or(1e-3, |p| p.obstacle_speed),
        }
    }

    /// The obstacles.
    #[must_use]
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// `p` lies inside an obstacle.
    #[must_use]
    pub fn blocked(&self, p: Point) -> bool {
        self.obstacles.iter().any(|o| {
            (p.x - o.center[0]).abs() <= 0.5 * o.edge && (p.y - o.center[1]).abs() <= 0.5 * o.edge
        })
    }

    /// The speed factor of the floor at `p` (obstacles excluded): the last region that
    /// contains it, else 1.
    #[must_use]
    pub fn floor_speed(&self, p: Point) -> f64 {
        self.regions
            .iter()
            .rev()
            .find(|r| p.x >= r.min[0] && p.x <= r.max[0] && p.y >= r.min[1] && p.y <= r.max[1])
            .map_or(1.0, |r| r.speed)
    }

    /// The speed factor at `p`: ε inside an obstacle, else the floor's.
    #[must_use]
    pub fn speed(&self, p: Point) -> f64 {
        if self.blocked(p) {
            self.obstacle_speed
        } else {
            self.floor_speed(p)
        }
    }

    /// The time a robot of `max_speed` takes along the polyline `points` at the terrain's
    /// speed (each segment sampled every 1 cm), s.
    #[must_use]
    pub fn travel_time(&self, points: &[Point], max_speed: f64) -> f64 {
        points
            .windows(2)
            .map(|w| {
                let d = (w[1] - w[0]).norm();
                let n = (d / 0.01).ceil().max(1.0);
                let ds = d / n;
                (0..n as usize)
                    .map(|k| {
                        let p = w[0] + (w[1] - w[0]) * ((k as f64 + 0.5) / n);
                        ds / (max_speed * self.speed(p))
                    })
                    .sum::<f64>()
            })
            .sum()
    }

    /// No obstacle meets the segment `a`–`b` (slab test against each square).
    #[must_use]
    pub fn line_of_sight(&self, a: Point, b: Point) -> bool {
        self.obstacles.iter().all(|o| !segment_hits_square(a, b, o))
    }
}

fn segment_hits_square(a: Point, b: Point, o: &Obstacle) -> bool {
    let h = 0.5 * o.edge;
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, d, c) in [(a.x, b.x - a.x, o.center[0]), (a.y, b.y - a.y, o.center[1])] {
        let (lo, hi) = (c - h, c + h);
        if d == 0.0 {
            if p < lo || p > hi {
                return false;
            }
        } else {
            let (mut u, mut v) = ((lo - p) / d, (hi - p) / d);
            if u > v {
                std::mem::swap(&mut u, &mut v);
            }
            t0 = t0.max(u);
            t1 = t1.min(v);
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

/// The grid fast-marching path of snet-core on the run's speed map: from `start` down the
/// arrival time from `target`, at `max_speed` × the speed factor.
#[derive(Clone, Debug, PartialEq)]
pub struct PathReference {
    /// The path, start first, m (world frame).
    pub points: Vec<Point>,
    /// Its length, m.
    pub length: f64,
    /// The arrival time at `start`: the time the path takes at speed `F`, s.
    pub time: f64,
}

/// Errors of the reference path.
pub type ReferenceError = snet_core::eikonal::EikonalError;

/// The arrival time `T` from a target on a grid over the world (§3.3, figs 3.9–3.11): the
/// speed map `F` of every cell centre (m/s) and `T` (s), both row-major over
/// [`Grid`] (x fastest), cell `(0, 0)` at the world's `min` corner.
#[derive(Clone, Debug, PartialEq)]
pub struct ArrivalField {
    /// The grid (its coordinates start at the world's `min` corner).
    pub grid: Grid,
    /// The world's `min` corner, m.
    pub min: Point,
    /// `F` per cell, m/s.
    pub speed: Vec<f64>,
    /// `T` per cell, s.
    pub arrival: Vec<f64>,
}

/// `T` from `target` over `s`'s world on a grid of cell `h` m, at `max_speed` × the speed
/// factor, for a disc robot of radius `clearance` m: its centre's map, every obstacle grown by
/// the radius (the configuration space of the disc; 0 gives the point robot's map).
pub fn arrival_field(
    s: &Scenario,
    target: Point,
    max_speed: f64,
    clearance: f64,
    h: f64,
) -> Result<ArrivalField, ReferenceError> {
    let mut terrain = Terrain::of(s);
    for o in &mut terrain.obstacles {
        o.edge += 2.0 * clearance;
    }
    let (min, max) = (s.world.min, s.world.max);
    let nx = ((max[0] - min[0]) / h).ceil() as usize;
    let ny = ((max[1] - min[1]) / h).ceil() as usize;
    let grid = Grid::new(nx, ny, h)?;
    let mut speed = Vec::with_capacity(grid.len());
    for iy in 0..ny {
        for ix in 0..nx {
            let (x, y) = grid.centre(ix, iy);
            speed.push(max_speed * terrain.speed(Point::new(min[0] + x, min[1] + y)));
        }
    }
    let mut fm = FastMarcher::new(grid);
    let seed = Seed::Point {
        x: target.x - min[0],
        y: target.y - min[1],
    };
    let arrival = fm.solve(&speed, None, &[seed], Order::Second)?.to_vec();
    Ok(ArrivalField {
        grid,
        min: Point::new(min[0], min[1]),
        speed,
        arrival,
    })
}

/// The reference path of `s` from `start` to `target` on a grid of cell `h` m over the world,
/// for a disc robot of radius `clearance` m: down the [`arrival_field`] from `start`.
pub fn grid_reference(
    s: &Scenario,
    start: Point,
    target: Point,
    max_speed: f64,
    clearance: f64,
    h: f64,
) -> Result<PathReference, ReferenceError> {
    let f = arrival_field(s, target, max_speed, clearance, h)?;
    let (grid, min) = (&f.grid, f.min);
    let local = extract_path(
        grid,
        &f.arrival,
        (start.x - min.x, start.y - min.y),
        0.5 * h,
    )?;
    let mut points: Vec<Point> = local
        .iter()
        .map(|&(x, y)| Point::new(x + min.x, y + min.y))
        .collect();
    points.push(target);
    let length = points.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
    let time = snet_core::eikonal::value_at(grid, &f.arrival, start.x - min.x, start.y - min.y)
        .unwrap_or(f64::INFINITY);
    Ok(PathReference {
        points,
        length,
        time,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wall() -> Terrain {
        Terrain {
            obstacles: vec![Obstacle {
                center: [3.0, 0.0],
                edge: 1.0,
            }],
            regions: vec![SpeedRegion {
                min: [0.0, 2.0],
                max: [6.0, 3.0],
                speed: 3.0,
            }],
            obstacle_speed: 1e-3,
        }
    }

    #[test]
    fn speeds_and_sight() {
        let t = wall();
        assert_eq!(t.speed(Point::new(3.0, 0.2)), 1e-3);
        assert_eq!(t.speed(Point::new(3.0, 2.5)), 3.0);
        assert_eq!(t.speed(Point::new(1.0, 0.0)), 1.0);
        assert!(!t.line_of_sight(Point::new(0.0, 0.0), Point::new(6.0, 0.0)));
        assert!(t.line_of_sight(Point::new(0.0, 1.0), Point::new(6.0, 1.0)));
        assert!(!t.line_of_sight(Point::new(2.0, -1.0), Point::new(4.0, 1.0)));
        assert!(t.line_of_sight(Point::new(2.0, -1.0), Point::new(2.4, 1.0)));
    }
}
