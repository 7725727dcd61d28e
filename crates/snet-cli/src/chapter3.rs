//! Chapter 3 figures in `snet reproduce`: the §3.2 patterns (box, stripe and the irregular
//! pattern that reaction–diffusion grows) on a grid and on random s-elements (figs 3.4–3.8),
//! and the §3.3 level-set path planning (figs 3.9–3.12): the speed map `F`, the arrival time
//! `T`, contours of `T` and the shortest path, on the shipped path scenarios.
//!
//! The patterns: a 50 m square. Box and stripe patterns are the analytic §3.2 patterns
//! ([`snet_core::rd::patterns`]) at the centres of a 200 × 200 grid (the thesis's grid) and
//! at 600 s-elements drawn from those centres (the thesis draws its random s-elements from the
//! grid). The irregular pattern grows from Murray's Thomas parameters
//! ([`snet_core::rd::Thomas::MURRAY`]) out of 1 % noise, thresholded at the mean: on a grid
//! with 12 cells per fastest-growing wavelength ([`GridSolver`]) and on 1 200 s-elements drawn
//! from that grid's centres, linked to the s-elements within 2.2 m ([`GraphSolver`], the
//! graph the s-elements' node programs use), each for [`RD_TIME`] of model time.
//!
//! Output: `chapter3-patterns.{png,svg}`, `chapter3-paths.{png,svg}` and
//! `chapter3-summary.json` (each pattern's share of set bits; the wavelength, steps and the
//! spread of `u` of the grown patterns; each path's length and time beside the straight line).

use anyhow::{Context, Result};
use plotters::style::RGBColor;
use serde::Serialize;
use snet_core::math::Point;
use snet_core::rd::patterns::{Boxes, Pattern, Stripes, coverage, threshold};
use snet_core::rd::{GraphSolver, GridSolver, Thomas};
use snet_sim::rng::{Purpose, stream};
use snet_sim::scenario::Scenario;
use std::path::Path;

use crate::plots::maps::{Cells, MapPanel, contour, heat, maps};

/// Model time the reaction–diffusion patterns grow for: about 5.5 e-foldings of the fastest
/// mode of Murray's parameters (growth rate 0.036 per unit time), enough for 1 % noise to
/// reach the kinetics' own scale.
pub const RD_TIME: f64 = 150.0;

const SIDE: f64 = 50.0;
const BLACK: RGBColor = RGBColor(20, 20, 20);
const WHITE: RGBColor = RGBColor(235, 235, 235);
const RED: RGBColor = RGBColor(214, 39, 40);

/// One panel's pattern.
#[derive(Serialize)]
pub(crate) struct PatternStat {
    pub(crate) name: String,
    /// Cells or s-elements.
    pub(crate) sites: usize,
    /// Share of set bits.
    pub(crate) ones: f64,
}

/// A grown pattern.
#[derive(Serialize)]
pub(crate) struct GrowthStat {
    pub(crate) layout: &'static str,
    pub(crate) steps: usize,
    pub(crate) dt: f64,
    /// Standard deviation of `u` over the sites after growth (0 for no pattern; the 1 %
    /// start is 0.377).
    pub(crate) u_spread: f64,
}

/// One path figure's numbers.
#[derive(Serialize)]
pub(crate) struct PathStat {
    pub(crate) scenario: String,
    pub(crate) length_m: f64,
    pub(crate) time_s: f64,
    pub(crate) straight_m: f64,
}

#[derive(Serialize)]
pub(crate) struct Chapter3 {
    pub(crate) wavelength: f64,
    pub(crate) patterns: Vec<PatternStat>,
    pub(crate) growth: Vec<GrowthStat>,
    pub(crate) paths: Vec<PathStat>,
}

/// Cell centres of an `n × n` grid over the square, row-major.
fn centres(n: usize) -> Vec<Point> {
    let h = SIDE / n as f64;
    (0..n * n)
        .map(|k| Point::new(((k % n) as f64 + 0.5) * h, ((k / n) as f64 + 0.5) * h))
        .collect()
}

/// `count` distinct indices of `0..n`, drawn with `rng` (partial Fisher–Yates), sorted.
fn sample(n: usize, count: usize, rng: &mut impl rand::Rng) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..n).collect();
    let count = count.min(n);
    for k in 0..count {
        let j = k + (rand::RngExt::random::<u64>(rng) % (n - k) as u64) as usize;
        idx.swap(k, j);
    }
    let mut out = idx[..count].to_vec();
    out.sort_unstable();
    out
}

fn spread(xs: &[f64]) -> f64 {
    let n = xs.len().max(1) as f64;
    let m = xs.iter().sum::<f64>() / n;
    (xs.iter().map(|x| (x - m).powi(2)).sum::<f64>() / n).sqrt()
}

fn bit_colour(b: bool) -> RGBColor {
    if b { BLACK } else { WHITE }
}

fn grid_panel(title: String, n: usize, bits: &[bool]) -> MapPanel {
    MapPanel {
        title,
        min: [0.0, 0.0],
        max: [SIDE, SIDE],
        cells: Some(Cells {
            nx: n,
            ny: n,
            colours: bits.iter().map(|&b| bit_colour(b)).collect(),
        }),
        dots: Vec::new(),
        dot_size: 2,
        lines: Vec::new(),
    }
}

fn dots_panel(title: String, points: &[Point], bits: &[bool]) -> MapPanel {
    MapPanel {
        title,
        min: [0.0, 0.0],
        max: [SIDE, SIDE],
        cells: None,
        // Set bits black, clear bits a light red, so both stay visible on white.
        dots: points
            .iter()
            .zip(bits)
            .map(|(p, &b)| ([p.x, p.y], if b { BLACK } else { RGBColor(240, 160, 160) }))
            .collect(),
        dot_size: 3,
        lines: Vec::new(),
    }
}

/// The patterns figure and its numbers.
fn patterns(out: &Path, seed: u64) -> Result<(f64, Vec<PatternStat>, Vec<GrowthStat>)> {
    let mut rng = stream(seed, None, Purpose::SElementLayout);
    let mut noise = stream(seed, None, Purpose::Pattern);
    let fine = centres(200);
    let boxes = Boxes {
        origin: Point::new(0.0, 0.0),
        width: SIDE / 4.0,
        height: SIDE / 4.0,
    };
    let stripes = Stripes {
        direction: std::f64::consts::FRAC_PI_4,
        width: 5.0,
        phase: 0.0,
    };
    let picked: Vec<Point> = sample(fine.len(), 600, &mut rng)
        .iter()
        .map(|&k| fine[k])
        .collect();
    // Irregular: Thomas on a grid with 12 cells per wavelength, then on s-elements.
    let params = Thomas::MURRAY;
    let wavelength = params
        .turing()?
        .fastest_wavelength()
        .context("Murray's parameters lie outside Turing space")?;
    let n = (12.0 * SIDE / wavelength).round() as usize;
    let dx = SIDE / n as f64;
    let mut grid = GridSolver::new(params, n, n, dx)?;
    grid.perturb(0.01, &mut noise);
    let dt = 0.9 * grid.stability_limit();
    let steps = (RD_TIME / dt).ceil() as usize;
    grid.run(steps, dt)?;
    let u = grid.state().0;
    let grid_bits = threshold(u);
    let mut growth = vec![GrowthStat {
        layout: "grid",
        steps,
        dt,
        u_spread: spread(u),
    }];
    let coarse = centres(n);
    let sites: Vec<Point> = sample(coarse.len(), 1200, &mut rng)
        .iter()
        .map(|&k| coarse[k])
        .collect();
    let reach = 2.2;
    let neighbours: Vec<Vec<(usize, f64)>> = sites
        .iter()
        .enumerate()
        .map(|(i, p)| {
            sites
                .iter()
                .enumerate()
                .filter(|&(j, q)| j != i && (p - q).norm() <= reach)
                .map(|(j, q)| (j, (p - q).norm()))
                .collect()
        })
        .collect();
    let mut graph = GraphSolver::new(params, &neighbours)?;
    graph.perturb(0.01, &mut noise);
    let gdt = 0.9 * graph.stability_limit();
    let gsteps = (RD_TIME / gdt).ceil() as usize;
    graph.run(gsteps, gdt)?;
    let gu: Vec<f64> = graph.state()[..sites.len()].iter().map(|s| s[0]).collect();
    let graph_bits = threshold(&gu);
    growth.push(GrowthStat {
        layout: "s-elements",
        steps: gsteps,
        dt: gdt,
        u_spread: spread(&gu),
    });
    let box_grid = boxes.bits(&fine);
    let stripe_grid = stripes.bits(&fine);
    let box_dots = boxes.bits(&picked);
    let stripe_dots = stripes.bits(&picked);
    let stats = vec![
        ("box, 200 × 200 grid", fine.len(), &box_grid),
        ("stripe, 200 × 200 grid", fine.len(), &stripe_grid),
        ("irregular (RD), grid", n * n, &grid_bits),
        ("box, 600 s-elements", picked.len(), &box_dots),
        ("stripe, 600 s-elements", picked.len(), &stripe_dots),
        ("irregular (RD), 1200 s-elements", sites.len(), &graph_bits),
    ]
    .into_iter()
    .map(|(name, sites, bits)| PatternStat {
        name: name.to_string(),
        sites,
        ones: coverage(bits),
    })
    .collect();
    let panels = vec![
        grid_panel(
            "box pattern, 200 × 200 grid (fig. 3.4)".into(),
            200,
            &box_grid,
        ),
        grid_panel(
            "stripes 5 m, 200 × 200 grid (fig. 3.7)".into(),
            200,
            &stripe_grid,
        ),
        grid_panel(
            format!("irregular: Thomas RD, {n} × {n} grid (fig. 3.8)"),
            n,
            &grid_bits,
        ),
        dots_panel(
            "box bits, 600 s-elements (figs 3.5–3.6)".into(),
            &picked,
            &box_dots,
        ),
        dots_panel("stripe bits, 600 s-elements".into(), &picked, &stripe_dots),
        dots_panel(
            "RD over the radio graph, 1200 s-elements".into(),
            &sites,
            &graph_bits,
        ),
    ];
    maps(
        &out.join("chapter3-patterns"),
        "§3.2 patterns: bit 1 black (on s-elements: bit 0 light red)",
        3,
        &panels,
    )?;
    Ok((wavelength, stats, growth))
}

/// The shipped path scenarios of the figure.
const PATHS: [(&str, &str); 2] = [
    ("scenarios/path-road.toml", crate::shipped::PATH_ROAD),
    ("scenarios/path-wall.toml", crate::shipped::PATH_WALL),
];

/// Grid cell of the path figures, m (the path tests' reference grid).
const H: f64 = 0.05;

/// The path figure: per scenario `F`, `T` with contours, and the shortest path.
fn paths(out: &Path) -> Result<Vec<PathStat>> {
    let mut panels = Vec::new();
    let mut stats = Vec::new();
    for (file, text) in PATHS {
        let s = Scenario::from_toml(file, text)?;
        let (Some(path), Some(robot)) = (&s.path, s.robots.first()) else {
            anyhow::bail!("{file}: a path scenario needs [path] and a robot");
        };
        let (start, target) = (
            Point::new(robot.start[0], robot.start[1]),
            Point::new(path.target[0], path.target[1]),
        );
        let f = snet_sim::terrain::arrival_field(&s, target, robot.max_speed, robot.radius, H)
            .with_context(|| format!("{file}: arrival time"))?;
        let reference =
            snet_sim::terrain::grid_reference(&s, start, target, robot.max_speed, robot.radius, H)
                .with_context(|| format!("{file}: shortest path"))?;
        let (nx, ny) = (f.grid.nx(), f.grid.ny());
        let min = [f.min.x, f.min.y];
        let max = [min[0] + nx as f64 * H, min[1] + ny as f64 * H];
        let top = f.speed.iter().copied().fold(0.0, f64::max);
        // T's colour scale: the largest T on free floor (inside obstacles T is huge).
        let floor = robot.max_speed * path.obstacle_speed * 1.5;
        let t_max = f
            .arrival
            .iter()
            .zip(&f.speed)
            .filter(|&(t, &v)| v > floor && t.is_finite())
            .map(|(t, _)| *t)
            .fold(0.0, f64::max);
        let levels: Vec<f64> = (1..12).map(|k| t_max * f64::from(k) / 12.0).collect();
        let contours: Vec<(Vec<[f64; 2]>, RGBColor, u32)> = levels
            .iter()
            .flat_map(|&l| contour(nx, ny, min, H, &f.arrival, l))
            .map(|seg| (seg.to_vec(), RGBColor(250, 250, 250), 1))
            .collect();
        let path_line: Vec<[f64; 2]> = reference.points.iter().map(|p| [p.x, p.y]).collect();
        let ends = vec![([start.x, start.y], RED), ([target.x, target.y], RED)];
        let name = &s.name;
        panels.push(MapPanel {
            title: format!("{name}: speed F (fig. 3.9), max {top:.1} m/s"),
            min,
            max,
            cells: Some(Cells {
                nx,
                ny,
                colours: f.speed.iter().map(|v| heat(v / top)).collect(),
            }),
            dots: ends.clone(),
            dot_size: 4,
            lines: Vec::new(),
        });
        panels.push(MapPanel {
            title: format!("{name}: T (fig. 3.10) and contours (fig. 3.11), 0–{t_max:.1} s"),
            min,
            max,
            cells: Some(Cells {
                nx,
                ny,
                colours: f.arrival.iter().map(|t| heat(t / t_max)).collect(),
            }),
            dots: ends.clone(),
            dot_size: 4,
            lines: contours.clone(),
        });
        let mut lines = contours;
        lines.push((path_line, RED, 3));
        panels.push(MapPanel {
            title: format!(
                "{name}: shortest path (fig. 3.12), {:.2} m, {:.2} s",
                reference.length, reference.time
            ),
            min,
            max,
            cells: Some(Cells {
                nx,
                ny,
                colours: f.speed.iter().map(|v| heat(v / top)).collect(),
            }),
            dots: ends,
            dot_size: 4,
            lines,
        });
        stats.push(PathStat {
            scenario: s.name.clone(),
            length_m: (reference.length * 1e4).round() / 1e4,
            time_s: (reference.time * 1e4).round() / 1e4,
            straight_m: ((target - start).norm() * 1e4).round() / 1e4,
        });
    }
    maps(
        &out.join("chapter3-paths"),
        "§3.3 level-set path planning on the speed map (start and target red)",
        3,
        &panels,
    )?;
    Ok(stats)
}

/// Writes the chapter-3 figures and `chapter3-summary.json` into `out`.
pub fn reproduce(out: &Path) -> Result<Chapter3> {
    let (wavelength, patterns, growth) = patterns(out, 1)?;
    let paths = paths(out)?;
    let summary = Chapter3 {
        wavelength,
        patterns,
        growth,
        paths,
    };
    let json = out.join("chapter3-summary.json");
    crate::io::write_json(&json, &summary)?;
    for p in &summary.patterns {
        crate::io::say(&format!(
            "{:<34} {:>6} sites, {:.3} set\n",
            p.name, p.sites, p.ones
        ))?;
    }
    for g in &summary.growth {
        crate::io::say(&format!(
            "RD on {:<10} {} steps of {:.5}: u spread {:.2} (start 0.377)\n",
            g.layout, g.steps, g.dt, g.u_spread
        ))?;
    }
    for p in &summary.paths {
        crate::io::say(&format!(
            "{:<12} shortest path {:.2} m in {:.2} s (straight line {:.2} m)\n",
            p.scenario, p.length_m, p.time_s, p.straight_m
        ))?;
    }
    eprintln!("wrote {} and 2 chapter-3 figures", json.display());
    Ok(summary)
}
