//! Fast-marching tests against closed-form distance fields, and path extraction.

use super::*;
use approx::assert_relative_eq;

fn unit_grid(n: usize) -> Grid {
    Grid::new(n, n, 1.0 / n as f64).expect("valid grid")
}

/// Mean and max abs error of `t` against `exact(x, y)` over cells where `exact > 2h`.
fn errors(g: &Grid, t: &[f64], exact: impl Fn(f64, f64) -> f64) -> (f64, f64) {
    let (mut sum, mut max, mut n) = (0.0, 0.0f64, 0);
    for iy in 0..g.ny() {
        for ix in 0..g.nx() {
            let (x, y) = g.centre(ix, iy);
            let e = exact(x, y);
            if e > 2.0 * g.h() {
                let err = (t[g.index(ix, iy)] - e).abs();
                sum += err;
                max = max.max(err);
                n += 1;
            }
        }
    }
    (sum / n as f64, max)
}

#[test]
fn plane_wave_is_exact_at_both_orders() {
    let g = unit_grid(64);
    let speed = vec![2.0; g.len()];
    let seeds: Vec<Seed> = (0..64)
        .map(|iy| Seed::Cell {
            ix: 0,
            iy,
            time: 0.0,
        })
        .collect();
    for order in [Order::First, Order::Second] {
        let mut fm = FastMarcher::new(g);
        let t = fm.solve(&speed, None, &seeds, order).expect("ok");
        for ix in 0..64 {
            // Speed 2: T = (x − h/2)/2.
            assert_relative_eq!(t[g.index(ix, 17)], ix as f64 * g.h() / 2.0, epsilon = 1e-12);
        }
    }
}

/// Second order on the circle: observed order ≥ 1.5 (scikit-fmm observes 0.97).
#[test]
fn circle_second_order_converges_at_order_two() {
    let mut l1 = Vec::new();
    for n in [64, 128, 256] {
        let g = unit_grid(n);
        let phi: Vec<f64> = (0..g.len())
            .map(|i| {
                let (x, y) = g.centre(i % n, i / n);
                (x - 0.5).hypot(y - 0.5) - 0.1
            })
            .collect();
        let mut fm = FastMarcher::new(g);
        let t = fm
            .solve_level_set(&vec![1.0; g.len()], None, &phi, Order::Second)
            .expect("ok");
        l1.push(errors(&g, t, |x, y| (x - 0.5).hypot(y - 0.5) - 0.1).0);
    }
    for w in l1.windows(2) {
        let order = (w[0] / w[1]).log2();
        assert!(order >= 1.5, "observed order {order} ({l1:?})");
    }
    // scikit-fmm's second-order L1 at n = 128 and 256 (shared/peers/results): 4.40e-4, 1.54e-4.
    assert!(l1[1] < 4.40e-4 && l1[2] < 1.54e-4, "{l1:?}");
}

/// A point seed has no half-cell offset: the mean signed error at second order is a small
/// fraction of h (scikit-fmm's cell-source idiom gives ≈ −0.34 h).
#[test]
fn point_seed_has_no_half_cell_offset() {
    let n = 256;
    let g = unit_grid(n);
    let c = (0.5 + 0.5 / n as f64, 0.5 + 0.5 / n as f64);
    let mut fm = FastMarcher::new(g);
    let t = fm
        .solve(
            &vec![1.0; g.len()],
            None,
            &[Seed::Point { x: c.0, y: c.1 }],
            Order::Second,
        )
        .expect("ok");
    let (mut signed, mut count) = (0.0, 0);
    for iy in 0..n {
        for ix in 0..n {
            let (x, y) = g.centre(ix, iy);
            let e = (x - c.0).hypot(y - c.1);
            if e > 2.0 * g.h() {
                signed += t[g.index(ix, iy)] - e;
                count += 1;
            }
        }
    }
    let offset = signed / count as f64 / g.h();
    assert!(offset.abs() < 0.2, "mean offset {offset} h");
    let (l1, _) = errors(&g, t, |x, y| (x - c.0).hypot(y - c.1));
    // scikit-fmm second order, point source, n = 256: L1 = 1.31e-3.
    assert!(l1 < 1.31e-3, "L1 {l1}");
}

#[test]
fn factored_first_order_is_exact_for_constant_speed() {
    let n = 128;
    let g = unit_grid(n);
    let p = (0.3, 0.6);
    let mut fm = FastMarcher::new(g);
    let t = fm
        .solve(
            &vec![2.0; g.len()],
            None,
            &[Seed::Point { x: p.0, y: p.1 }],
            Order::FirstFactored,
        )
        .expect("ok");
    let (l1, linf) = errors(&g, t, |x, y| (x - p.0).hypot(y - p.1) / 2.0);
    // Exact along most characteristics; cells straight above or beside the seed have no
    // known neighbour across and carry an O(h) error. Measured: L1 1.6e-5, Linf 9.4e-5;
    // plain first order here has L1 ≈ 3e-3.
    assert!(l1 < 1e-4 && linf < 1e-3, "L1 {l1}, Linf {linf}");
}

/// Linear speed `F = 1 + x` (the classic factored-Eikonal test): the travel time from `s` is
/// `arccosh(1 + |x − s|²/(2·F(s)·F(x)))` (gradient 1). Factored first order converges and is
/// far more accurate than plain first order at every size (measured L1 at n = 64, 128, 256:
/// 1.53e-4, 1.10e-4, 6.30e-5 against 5.78e-3, 3.69e-3, 2.26e-3).
#[test]
fn factored_first_order_converges_on_a_linear_speed() {
    let s = (0.25, 0.5);
    let exact = |x: f64, y: f64| {
        let r2 = (x - s.0).powi(2) + (y - s.1).powi(2);
        (1.0 + r2 / (2.0 * (1.0 + s.0) * (1.0 + x))).acosh()
    };
    let mut factored = Vec::new();
    for n in [64, 128, 256] {
        let g = unit_grid(n);
        let speed: Vec<f64> = (0..g.len())
            .map(|i| 1.0 + g.centre(i % n, i / n).0)
            .collect();
        let mut fm = FastMarcher::new(g);
        let seed = [Seed::Point { x: s.0, y: s.1 }];
        let tf = fm
            .solve(&speed, None, &seed, Order::FirstFactored)
            .expect("ok")
            .to_vec();
        let tp = fm.solve(&speed, None, &seed, Order::First).expect("ok");
        let (ef, ep) = (errors(&g, &tf, exact).0, errors(&g, tp, exact).0);
        eprintln!("linear speed n = {n}: factored L1 {ef:.3e}, plain L1 {ep:.3e}");
        assert!(ef < 0.2 * ep, "n = {n}: factored {ef} vs plain {ep}");
        factored.push(ef);
    }
    for w in factored.windows(2) {
        let order = (w[0] / w[1]).log2();
        assert!(order > 0.4, "observed order {order} ({factored:?})");
    }
}

#[test]
fn masked_cells_stay_unreachable_and_speed_epsilon_detours() {
    // A wall across x = 0.5 with a gap near the top.
    let n = 64;
    let g = unit_grid(n);
    let wall = |ix: usize, iy: usize| ix == 32 && iy < 56;
    let mask: Vec<bool> = (0..g.len()).map(|i| wall(i % n, i / n)).collect();
    let seeds = [Seed::Point { x: 0.25, y: 0.25 }];
    let mut fm = FastMarcher::new(g);
    let t = fm
        .solve(&vec![1.0; g.len()], Some(&mask), &seeds, Order::Second)
        .expect("ok")
        .to_vec();
    assert!(t[g.index(32, 10)].is_infinite());
    let behind = t[g.index(40, 10)];
    // Straight line 0.59; the detour through the gap (y ≥ 56/64) is much longer.
    assert!(behind > 1.2, "{behind}");
    let speed: Vec<f64> = mask.iter().map(|&b| if b { 1e-3 } else { 1.0 }).collect();
    let t2 = fm.solve(&speed, None, &seeds, Order::Second).expect("ok");
    assert_relative_eq!(t2[g.index(40, 10)], behind, max_relative = 0.02);
}

#[test]
fn bad_input_is_a_typed_error() {
    let g = unit_grid(8);
    let mut fm = FastMarcher::new(g);
    let ok = vec![1.0; 64];
    let seed = [Seed::Cell {
        ix: 1,
        iy: 1,
        time: 0.0,
    }];
    assert_eq!(
        fm.solve(&ok, None, &[], Order::First).err(),
        Some(EikonalError::NoSource)
    );
    let mut bad = ok.clone();
    bad[5] = 0.0;
    assert!(matches!(
        fm.solve(&bad, None, &seed, Order::First),
        Err(EikonalError::BadSpeed { index: 5, .. })
    ));
    bad[5] = f64::NAN;
    assert!(matches!(
        fm.solve(&bad, None, &seed, Order::First),
        Err(EikonalError::BadSpeed { .. })
    ));
    bad[5] = -1.0;
    assert!(fm.solve(&bad, None, &seed, Order::First).is_err());
    bad[5] = f64::INFINITY;
    bad[9] = 0.0;
    // The first bad cell is named, with or without a mask.
    assert!(matches!(
        fm.solve(&bad, Some(&[false; 64]), &seed, Order::First),
        Err(EikonalError::BadSpeed { index: 5, .. })
    ));
    bad[9] = 1.0;
    let mut mask = vec![false; 64];
    mask[g.index(1, 1)] = true;
    assert_eq!(
        fm.solve(&ok, Some(&mask), &seed, Order::First).err(),
        Some(EikonalError::SeedInObstacle(0))
    );
    // A masked cell may carry any speed.
    mask[5] = true;
    bad[5] = f64::NAN;
    assert!(
        fm.solve(
            &bad,
            Some(&mask),
            &[Seed::Cell {
                ix: 3,
                iy: 3,
                time: 0.0
            }],
            Order::First
        )
        .is_ok()
    );
    assert_eq!(
        fm.solve(
            &ok,
            None,
            &[Seed::Cell {
                ix: 8,
                iy: 0,
                time: 0.0
            }],
            Order::First
        )
        .err(),
        Some(EikonalError::SeedOutside(0))
    );
    assert!(matches!(
        fm.solve(
            &ok,
            None,
            &[Seed::Cell {
                ix: 0,
                iy: 0,
                time: -1.0
            }],
            Order::First
        ),
        Err(EikonalError::BadSeedTime { .. })
    ));
    assert_eq!(
        fm.solve(&ok, None, &[Seed::Point { x: 2.0, y: 0.5 }], Order::First)
            .err(),
        Some(EikonalError::SeedOutside(0))
    );
    assert!(matches!(
        fm.solve(&ok[..10], None, &seed, Order::First),
        Err(EikonalError::LengthMismatch { .. })
    ));
    assert_eq!(
        fm.solve_level_set(&ok, None, &ok, Order::First).err(),
        Some(EikonalError::NoSource)
    );
    assert_eq!(
        fm.solve(&ok, None, &seed, Order::FirstFactored).err(),
        Some(EikonalError::FactoredNeedsPoints(0))
    );
    assert_eq!(
        fm.solve_level_set(&ok, None, &ok, Order::FirstFactored)
            .err(),
        Some(EikonalError::FactoredNeedsPoints(0))
    );
    assert!(Grid::new(0, 3, 1.0).is_err());
    assert!(Grid::new(3, 3, 0.0).is_err());
    assert!(Grid::new(3, 3, f64::NAN).is_err());
    // The padded march numbers cells with u32: (nx + 4)(ny + 4) < 2³².
    assert!(Grid::new(65_532, 65_531, 1.0).is_ok());
    assert!(Grid::new(65_532, 65_532, 1.0).is_err());
}

/// Wall with a gap (the peers' map without the block): the extracted path from behind the
/// wall has the analytic shortest length within 1 % and never enters the wall.
#[test]
fn path_around_a_wall_has_the_analytic_length() {
    let n = 256;
    let g = unit_grid(n);
    let wall = |x: f64, y: f64| (0.45..0.55).contains(&y) && x < 0.8;
    let corner = |ix: usize, iy: usize| wall(ix as f64 / n as f64, iy as f64 / n as f64);
    let mask: Vec<bool> = (0..g.len()).map(|i| corner(i % n, i / n)).collect();
    let source = (0.1, 0.1);
    let target = (0.1, 0.9);
    let mut fm = FastMarcher::new(g);
    let t = fm
        .solve(
            &vec![1.0; g.len()],
            Some(&mask),
            &[Seed::Point {
                x: source.0,
                y: source.1,
            }],
            Order::Second,
        )
        .expect("ok");
    let path = extract_path(&g, t, target, 0.5 * g.h()).expect("reachable");
    let mut len = 0.0;
    for w in path.windows(2) {
        len += (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1);
        let (ix, iy) = g.cell_of(w[1].0, w[1].1);
        assert!(!mask[g.index(ix, iy)], "path enters the wall at {:?}", w[1]);
    }
    let last = path.last().copied().unwrap_or(target);
    len += (last.0 - source.0).hypot(last.1 - source.1);
    // Around the wall's end: source → (0.8, 0.45) → (0.8, 0.55) → target.
    let exact = 0.7f64.hypot(0.35) + 0.1 + 0.7f64.hypot(0.35);
    assert!((len - exact).abs() / exact < 0.01, "path {len} vs {exact}");
    // T at the target is the same length (F = 1).
    let tt = value_at(&g, t, target.0, target.1).expect("finite");
    assert!((tt - exact).abs() / exact < 0.01, "T {tt} vs {exact}");
}

#[test]
fn path_errors() {
    let g = unit_grid(16);
    let mut mask = vec![false; g.len()];
    for iy in 0..16 {
        mask[g.index(8, iy)] = true;
    }
    let mut fm = FastMarcher::new(g);
    let t = fm
        .solve(
            &vec![1.0; g.len()],
            Some(&mask),
            &[Seed::Point { x: 0.2, y: 0.5 }],
            Order::First,
        )
        .expect("ok")
        .to_vec();
    assert!(matches!(
        extract_path(&g, &t, (0.9, 0.5), 0.01),
        Err(EikonalError::Unreachable { .. })
    ));
    assert!(matches!(
        extract_path(&g, &t, (1.5, 0.5), 0.01),
        Err(EikonalError::TargetOutside { .. })
    ));
    assert!(matches!(
        extract_path(&g, &t, (0.3, 0.5), 0.0),
        Err(EikonalError::BadStep(_))
    ));
    assert!(matches!(
        extract_path(&g, &t[..3], (0.3, 0.5), 0.01),
        Err(EikonalError::LengthMismatch { .. })
    ));
}

mod distributed_eikonal {
    use super::super::distributed::{EikonalNetwork, triangle_update};
    use super::super::*;
    use approx::assert_relative_eq;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Positions and neighbour lists `(index, distance)`.
    type Layout = (Vec<(f64, f64)>, Vec<Vec<(usize, f64)>>);

    /// `n` s-elements uniform in `[0, w] × [0, hgt]` and their neighbours within `range`,
    /// found through a cell grid.
    fn layout(n: usize, w: f64, hgt: f64, range: f64, seed: u64) -> Layout {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let pts: Vec<(f64, f64)> = (0..n)
            .map(|_| (w * rng.random::<f64>(), hgt * rng.random::<f64>()))
            .collect();
        let cols = (w / range).ceil() as usize + 1;
        let rows = (hgt / range).ceil() as usize + 1;
        let mut cells = vec![Vec::new(); cols * rows];
        for (i, p) in pts.iter().enumerate() {
            cells[(p.1 / range) as usize * cols + (p.0 / range) as usize].push(i);
        }
        let nbrs = pts
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let (cx, cy) = ((p.0 / range) as usize, (p.1 / range) as usize);
                let mut l = Vec::new();
                for y in cy.saturating_sub(1)..(cy + 2).min(rows) {
                    for x in cx.saturating_sub(1)..(cx + 2).min(cols) {
                        for &j in &cells[y * cols + x] {
                            let d = (pts[j].0 - p.0).hypot(pts[j].1 - p.1);
                            if j != i && d < range {
                                l.push((j, d));
                            }
                        }
                    }
                }
                l
            })
            .collect();
        (pts, nbrs)
    }

    fn hop_eccentricity(nbrs: &[Vec<(usize, f64)>], from: usize) -> usize {
        let mut depth = vec![usize::MAX; nbrs.len()];
        depth[from] = 0;
        let mut q = std::collections::VecDeque::from([from]);
        let mut max = 0;
        while let Some(i) = q.pop_front() {
            max = max.max(depth[i]);
            for &(j, _) in &nbrs[i] {
                if depth[j] == usize::MAX {
                    depth[j] = depth[i] + 1;
                    q.push_back(j);
                }
            }
        }
        max
    }

    #[test]
    fn triangle_update_closed_forms() {
        // Equilateral triangle, front arriving parallel to jk: T_i = T + height·s.
        let h = 3f64.sqrt() / 2.0;
        let t = triangle_update(1.0, 1.0, 1.0, 1.0, 1.0, 1.0).expect("valid");
        assert_relative_eq!(t, 1.0 + h, epsilon = 1e-12);
        // A front along jk (T_k = T_j + d_jk·s) has its characteristic along the edge: the
        // foot lies outside the segment, no triangle update.
        assert!(triangle_update(0.0, 1.0, 1.0, 1.0, 1.0, 1.0).is_none());
        // Flat triangle: no update.
        assert!(triangle_update(0.0, 0.0, 1.0, 1.0, 2.0, 1.0).is_none());
    }

    #[test]
    fn a_line_of_nodes_gets_exact_distances() {
        let n = 20;
        let nbrs: Vec<Vec<(usize, f64)>> = (0..n)
            .map(|i| {
                let mut l = Vec::new();
                if i > 0 {
                    l.push((i - 1, 0.5));
                }
                if i + 1 < n {
                    l.push((i + 1, 0.5));
                }
                l
            })
            .collect();
        let mut net = EikonalNetwork::new(&nbrs, &vec![2.0; n]).expect("valid");
        let stats = net.run(&[(0, 0.0)], 1000).expect("ok");
        for (i, t) in net.values().iter().enumerate() {
            assert_relative_eq!(*t, 0.25 * i as f64, epsilon = 1e-12);
        }
        // The front needs n − 1 hops; the last node's broadcast is the n-th round.
        assert_eq!(stats.rounds, n);
        assert_eq!(stats.broadcasts, n);
    }

    /// Rounds grow in proportion to the hop diameter on strips of growing length.
    #[test]
    fn rounds_grow_with_the_diameter() {
        let mut ratios = Vec::new();
        for (k, len) in [4.0, 8.0, 16.0, 32.0].into_iter().enumerate() {
            let n = (len * 2.0 * 40.0) as usize;
            let (pts, nbrs) = layout(n, len, 2.0, 0.5, 100 + k as u64);
            let src = (0..n)
                .min_by(|&a, &b| pts[a].0.total_cmp(&pts[b].0))
                .unwrap_or(0);
            let mut net = EikonalNetwork::new(&nbrs, &vec![1.0; n]).expect("valid");
            let stats = net.run(&[(src, 0.0)], 100_000).expect("ok");
            let ecc = hop_eccentricity(&nbrs, src);
            let r = stats.rounds as f64 / ecc as f64;
            eprintln!(
                "strip {len} m: {n} nodes, eccentricity {ecc} hops, {} rounds ({r:.2}×), {} broadcasts",
                stats.rounds, stats.broadcasts
            );
            ratios.push(r);
        }
        for r in &ratios {
            assert!((1.0..=2.5).contains(r), "rounds/diameter {ratios:?}");
        }
        let spread = ratios.iter().copied().fold(0.0, f64::max)
            / ratios.iter().copied().fold(f64::INFINITY, f64::min);
        assert!(spread < 1.5, "rounds/diameter not proportional: {ratios:?}");
    }

    /// On dense uniform layouts the node values agree with the grid fast-marching solution
    /// evaluated at the nodes, and the disagreement shrinks with density.
    #[test]
    fn agrees_with_grid_fmm_and_improves_with_density() {
        let n_grid = 256;
        let g = Grid::new(n_grid, n_grid, 1.0 / n_grid as f64).expect("grid");
        let mut errs = Vec::new();
        // A fixed radio range of 0.08 (unit square): mean degree 10, 20, 40 as density grows.
        let range = 0.08;
        for (k, n) in [500usize, 1000, 2000].into_iter().enumerate() {
            let (pts, nbrs) = layout(n, 1.0, 1.0, range, 7 + k as u64);
            let src = (0..n)
                .min_by(|&a, &b| {
                    let d = |p: (f64, f64)| (p.0 - 0.5).hypot(p.1 - 0.5);
                    d(pts[a]).total_cmp(&d(pts[b]))
                })
                .unwrap_or(0);
            let mut net = EikonalNetwork::new(&nbrs, &vec![1.0; n]).expect("valid");
            net.run(&[(src, 0.0)], 100_000).expect("ok");
            let mut fm = FastMarcher::new(g);
            let t = fm
                .solve(
                    &vec![1.0; g.len()],
                    None,
                    &[Seed::Point {
                        x: pts[src].0,
                        y: pts[src].1,
                    }],
                    Order::Second,
                )
                .expect("ok");
            let (mut sum, mut count) = (0.0, 0);
            for (i, p) in pts.iter().enumerate() {
                let v = net.values()[i];
                let r = value_at(&g, t, p.0, p.1).expect("finite");
                if r > 3.0 * range && v.is_finite() {
                    sum += (v - r).abs() / r;
                    count += 1;
                }
            }
            let mean = sum / count as f64;
            eprintln!(
                "{n} s-elements, range {range:.4}: mean relative difference to grid FMM {mean:.4}"
            );
            errs.push(mean);
        }
        assert!(errs[0] > errs[1] && errs[1] > errs[2], "{errs:?}");
        // Measured here: 8.2 %, 1.1 %, 0.43 %.
        assert!(errs[2] < 0.01, "{errs:?}");
    }

    #[test]
    fn network_errors() {
        let nbrs = vec![vec![(1, 1.0)], vec![(0, 1.0)]];
        assert!(matches!(
            EikonalNetwork::new(&nbrs, &[1.0]),
            Err(EikonalError::LengthMismatch { .. })
        ));
        assert!(matches!(
            EikonalNetwork::new(&nbrs, &[1.0, 0.0]),
            Err(EikonalError::BadSpeed { index: 1, .. })
        ));
        assert!(matches!(
            EikonalNetwork::new(&[vec![(5, 1.0)], vec![]], &[1.0, 1.0]),
            Err(EikonalError::BadNeighbour {
                node: 0,
                neighbour: 5,
                ..
            })
        ));
        let mut net = EikonalNetwork::new(&nbrs, &[1.0, 1.0]).expect("valid");
        assert_eq!(net.run(&[], 10), Err(EikonalError::NoSource));
        assert_eq!(net.run(&[(7, 0.0)], 10), Err(EikonalError::SeedOutside(0)));
        assert!(matches!(
            net.run(&[(0, f64::NAN)], 10),
            Err(EikonalError::BadSeedTime { .. })
        ));
        // A disconnected node stays at ∞.
        let mut net = EikonalNetwork::new(&[vec![], vec![]], &[1.0, 1.0]).expect("valid");
        net.run(&[(0, 0.0)], 10).expect("ok");
        assert!(net.values()[1].is_infinite());
    }
}
