//! Reaction–diffusion tests: steady state and Turing conditions against their closed forms,
//! pattern growth against linear theory, solver equivalences, stability errors, patterns.

use super::patterns::{
    Boxes, HaarKind, HaarPattern, HaarTerm, Pattern, Stripes, coverage, threshold,
};
use super::*;
use crate::math::Point;
use approx::assert_relative_eq;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

const M: Thomas = Thomas::MURRAY;

#[test]
fn steady_state_zeroes_the_kinetics() {
    let (u, v) = M.steady_state().expect("exists");
    let (f, g) = M.kinetics(u, v);
    assert!(f.abs() < 1e-9 && g.abs() < 1e-9, "f {f}, g {g}");
    // Murray's Thomas set has its steady state near (37.7, 25.1).
    assert!(
        (u - 37.7).abs() < 0.2 && (v - 25.1).abs() < 0.2,
        "({u}, {v})"
    );
}

#[test]
fn jacobian_matches_finite_differences() {
    let t = M.turing().expect("ok");
    let (u, v) = t.steady_state;
    let e = 1e-6;
    let fd = |du: f64, dv: f64| {
        let (f1, g1) = M.kinetics(u + du, v + dv);
        let (f0, g0) = M.kinetics(u - du, v - dv);
        ((f1 - f0) / (2.0 * e), (g1 - g0) / (2.0 * e))
    };
    let (fu, gu) = fd(e, 0.0);
    let (fv, gv) = fd(0.0, e);
    let [a, b, c, d] = t.jacobian;
    assert_relative_eq!(a, fu, max_relative = 1e-6);
    assert_relative_eq!(b, fv, max_relative = 1e-6);
    assert_relative_eq!(c, gu, max_relative = 1e-6);
    assert_relative_eq!(d, gv, max_relative = 1e-6);
}

#[test]
fn murray_parameters_lie_in_turing_space() {
    let t = M.turing().expect("ok");
    assert!(t.stable_without_diffusion && t.unstable_with_diffusion && t.in_turing_space());
    let (lo, hi) = t.band.expect("band");
    let (k2, rate) = t.fastest.expect("fastest");
    // The band's ends are neutral, its inside grows, its outside decays.
    assert!(M.dispersion(lo).expect("ok").abs() < 1e-6);
    assert!(M.dispersion(hi).expect("ok").abs() < 1e-6);
    assert!(rate > 0.0 && lo < k2 && k2 < hi);
    assert!(M.dispersion(0.5 * lo).expect("ok") < 0.0);
    assert!(M.dispersion(2.0 * hi).expect("ok") < 0.0);
    assert!(M.dispersion(0.5 * (lo + k2)).expect("ok") < rate);
}

#[test]
fn equal_diffusion_is_outside_turing_space() {
    // With d = 1 diffusion cannot destabilise a stable steady state (Murray §2.3).
    let t = M.with_d(1.0).expect("valid").turing().expect("ok");
    assert!(t.stable_without_diffusion && !t.unstable_with_diffusion);
    assert!(t.band.is_none() && t.fastest.is_none());
}

#[test]
fn bad_parameters_and_steps() {
    assert!(matches!(
        Thomas::new(-1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0),
        Err(RdError::BadParameter { name: "a", .. })
    ));
    assert!(Thomas::new(1.0, 1.0, 1.0, 1.0, f64::NAN, 1.0, 1.0).is_err());
    let mut g = GridSolver::new(M, 8, 8, 1.0).expect("ok");
    let limit = g.stability_limit();
    assert_relative_eq!(limit, 1.0 / 120.0);
    assert!(matches!(
        g.step(limit * 1.01),
        Err(RdError::UnstableStep { .. })
    ));
    assert!(g.step(-1.0).is_err());
    assert!(g.step(limit).is_ok());
    assert!(GridSolver::new(M, 0, 8, 1.0).is_err());
    assert!(GridSolver::new(M, 8, 8, 0.0).is_err());
    assert!(GraphSolver::new(M, &[vec![(1, 1.0)], vec![(5, 1.0)]]).is_err());
    assert!(GraphSolver::new(M, &[vec![(0, 1.0)]]).is_err());
    assert!(GraphSolver::new(M, &[vec![(1, 0.0)], vec![]]).is_err());
    assert!(matches!(
        patterns_or_error(M.with_d(1.0).expect("valid")),
        Err(RdError::NotTuring(_))
    ));
}

#[test]
fn two_step_sweeps_equal_single_steps_bitwise() {
    for (nx, ny) in [(1, 1), (1, 7), (9, 1), (13, 8), (32, 33)] {
        let mut a = GridSolver::new(M, nx, ny, 0.7).expect("ok");
        a.perturb(0.05, &mut ChaCha8Rng::seed_from_u64(3));
        let (u, v) = a.state();
        let mut b = GridSolver::new(M, nx, ny, 0.7).expect("ok");
        b.set_state(u, v).expect("ok");
        let dt = 0.9 * a.stability_limit();
        a.run(6, dt).expect("stable");
        for _ in 0..6 {
            b.step(dt).expect("stable");
        }
        assert_eq!(a.state(), b.state(), "{nx}×{ny}");
    }
}

#[test]
fn homogeneous_state_is_a_fixed_point() {
    let mut g = GridSolver::new(M, 16, 16, 1.0).expect("ok");
    g.run(200, 0.005).expect("stable");
    let (u0, v0) = M.steady_state().expect("ok");
    let (u, v) = g.state();
    assert!(u.iter().all(|x| (x - u0).abs() < 1e-9) && v.iter().all(|x| (x - v0).abs() < 1e-9));
}

/// Power of each zero-flux cosine mode `cos(πm(i + ½)/N)` of `x − mean`, m = 1…N/2.
fn mode_powers(x: &[f64]) -> Vec<f64> {
    let n = x.len();
    let mean = x.iter().sum::<f64>() / n as f64;
    (1..=n / 2)
        .map(|m| {
            let c: f64 = x
                .iter()
                .enumerate()
                .map(|(i, xi)| {
                    (xi - mean)
                        * (std::f64::consts::PI * m as f64 * (i as f64 + 0.5) / n as f64).cos()
                })
                .sum();
            c * c
        })
        .collect()
}

/// Inside Turing space, small noise grows and its dominant wavelength is the fastest-growing
/// one of the linear theory, within 20 %.
#[test]
fn noise_grows_at_the_linear_theory_wavelength() {
    let t = M.turing().expect("ok");
    let lambda = t.fastest_wavelength().expect("turing");
    let (_, rate) = t.fastest.expect("turing");
    // A strip about ten wavelengths long (not a whole number of half-wavelengths, so no mode
    // has exactly the theoretical wavelength), twenty sites per wavelength.
    let dx = lambda / 20.0;
    let n = 213;
    let mut g = GridSolver::new(M, n, 1, dx).expect("ok");
    g.perturb(1e-6, &mut ChaCha8Rng::seed_from_u64(11));
    let dt = 0.9 * g.stability_limit();
    let amp0 = spread(g.state().0);
    // Grow by about e⁹ ≈ 8000: still linear (relative amplitude ~ 1e-2).
    let steps = (9.0 / rate / dt).ceil() as usize;
    g.run(steps, dt).expect("stable");
    let amp = spread(g.state().0);
    assert!(amp > 100.0 * amp0, "grew only {amp0} → {amp}");
    let p = mode_powers(g.state().0);
    let m = 1
        + (0..p.len())
            .max_by(|&a, &b| p[a].total_cmp(&p[b]))
            .unwrap_or(0);
    let measured = 2.0 * n as f64 * dx / m as f64;
    eprintln!("fastest wavelength: theory {lambda:.4} m, measured {measured:.4} m (mode {m})");
    assert!(
        (measured - lambda).abs() / lambda < 0.2,
        "theory {lambda}, measured {measured}"
    );
}

fn spread(x: &[f64]) -> f64 {
    let max = x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let min = x.iter().copied().fold(f64::INFINITY, f64::min);
    max - min
}

#[test]
fn outside_turing_space_noise_decays() {
    let p = M.with_d(1.0).expect("valid");
    let mut g = GridSolver::new(p, 64, 1, 0.5).expect("ok");
    g.perturb(1e-3, &mut ChaCha8Rng::seed_from_u64(2));
    let before = spread(g.state().0);
    g.run(4000, 0.9 * g.stability_limit()).expect("stable");
    let after = spread(g.state().0);
    assert!(after < 1e-3 * before, "{before} → {after}");
}

#[test]
fn a_stable_pattern_thresholds_into_both_bits() {
    let bits = patterns_or_error(M).expect("turing");
    let c = coverage(&bits);
    assert!((0.1..0.9).contains(&c), "coverage {c}");
}

fn grid_graph(nx: usize, ny: usize, h: f64) -> Vec<Vec<(usize, f64)>> {
    let mut g = vec![Vec::new(); nx * ny];
    for j in 0..ny {
        for i in 0..nx {
            let k = j * nx + i;
            // Same order as the 5-point sum: up, down, left, right.
            if j > 0 {
                g[k].push((k - nx, h));
            }
            if j + 1 < ny {
                g[k].push((k + nx, h));
            }
            if i > 0 {
                g[k].push((k - 1, h));
            }
            if i + 1 < nx {
                g[k].push((k + 1, h));
            }
        }
    }
    g
}

#[test]
fn grid_graph_solver_equals_the_grid_solver() {
    let (nx, ny) = (17, 11);
    let mut grid = GridSolver::new(M, nx, ny, 1.0).expect("ok");
    grid.perturb(0.01, &mut ChaCha8Rng::seed_from_u64(5));
    let mut graph = GraphSolver::new(M, &grid_graph(nx, ny, 1.0)).expect("ok");
    assert_relative_eq!(graph.stability_limit(), grid.stability_limit());
    let (u, v) = grid.state();
    let uv: Vec<[f64; 2]> = u.iter().zip(v).map(|(&a, &b)| [a, b]).collect();
    graph.set_state(&uv).expect("ok");
    grid.run(50, 0.005).expect("ok");
    graph.run(50, 0.005).expect("ok");
    let (u, v) = grid.state();
    for (k, s) in graph.state().iter().enumerate() {
        assert!(
            (s[0] - u[k]).abs() < 1e-9 && (s[1] - v[k]).abs() < 1e-9,
            "site {k}"
        );
    }
}

#[test]
fn node_programs_equal_the_graph_solver() {
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    // An irregular layout: 300 s-elements in a 20 m square, radio range 2 m.
    let pts: Vec<Point> = (0..300)
        .map(|_| {
            Point::new(
                20.0 * rand::RngExt::random::<f64>(&mut rng),
                20.0 * rand::RngExt::random::<f64>(&mut rng),
            )
        })
        .collect();
    let nbrs: Vec<Vec<(usize, f64)>> = pts
        .iter()
        .enumerate()
        .map(|(i, p)| {
            pts.iter()
                .enumerate()
                .filter(|&(j, q)| j != i && (p - q).norm() < 2.0)
                .map(|(j, q)| (j, (p - q).norm()))
                .collect()
        })
        .collect();
    let mut graph = GraphSolver::new(M, &nbrs).expect("ok");
    graph.perturb(0.01, &mut rng);
    let mut nodes = graph.nodes();
    let dt = 0.5 * graph.stability_limit();
    // 40 steps, in two calls.
    graph.run(39, dt).expect("stable");
    graph.run(1, dt).expect("stable");
    let delivered = run_rounds(&mut nodes, &M, dt, 40).expect("stable");
    let edges: usize = nbrs.iter().map(Vec::len).sum();
    assert_eq!(delivered, 40 * edges);
    for (n, s) in nodes.iter().zip(graph.state()) {
        assert_eq!((n.u, n.v), (s[0], s[1]));
    }
    assert!(run_rounds(&mut nodes, &M, 2.0 * graph.stability_limit(), 1).is_err());
}

#[test]
fn a_forced_node_adds_its_source_term_and_settles_where_kinetics_balance_it() {
    // Two s-elements 1 m apart; the first forced by (F, 0).
    let graph = GraphSolver::new(M, &[vec![(1, 1.0)], vec![(0, 1.0)]]).expect("ok");
    let (u0, v0) = M.steady_state().expect("exists");
    let mut nodes = graph.nodes();
    let force = 2.0;
    nodes[0].set_forcing(force, 0.0);
    let dt = 1e-3;
    run_rounds(&mut nodes, &M, dt, 1).expect("stable");
    // From the steady state the kinetics and the Laplacian vanish: one step adds dt·F.
    assert_relative_eq!(nodes[0].u, u0 + dt * force, epsilon = 1e-9);
    assert_relative_eq!(nodes[1].u, u0, epsilon = 1e-9);
    assert_relative_eq!(nodes[0].v, v0, epsilon = 1e-9);
    // At the forced steady state γ·f + ∇²u + F = 0 and γ·g + ∇²v = 0 at each node, and the
    // two nodes' Laplacians are opposite: γ(f₀ + f₁) + F = 0, g₀ + g₁ = 0.
    run_rounds(&mut nodes, &M, dt, 200_000).expect("stable");
    let (f0, g0) = M.kinetics(nodes[0].u, nodes[0].v);
    let (f1, g1) = M.kinetics(nodes[1].u, nodes[1].v);
    let gamma = M.gamma();
    assert!(
        (gamma * (f0 + f1) + force).abs() < 1e-6,
        "{}",
        gamma * (f0 + f1)
    );
    assert!((g0 + g1).abs() < 1e-6, "{}", g0 + g1);
    assert!(nodes[0].u > u0, "forcing raised u: {} vs {u0}", nodes[0].u);
}

#[test]
fn stencil_chunks_equal_the_node_programs_bitwise() {
    // A 64 × 9 grid graph numbered row by row: the interior chunks run as stencils (one
    // offset per column), the chunks at the left and right edges (lists of 3) as general
    // ones; both must give the node programs' values to the bit.
    let (nx, ny) = (64, 9);
    let mut graph = GraphSolver::new(M, &grid_graph(nx, ny, 1.0)).expect("ok");
    // Chunks of 8 per row: 6 of 8 are interior in every row.
    assert_relative_eq!(graph.stencil_share(), 6.0 / 8.0);
    graph.perturb(0.01, &mut ChaCha8Rng::seed_from_u64(21));
    let mut nodes = graph.nodes();
    let dt = 0.9 * graph.stability_limit();
    // 31 steps: fifteen two-step sweeps and a single step.
    graph.run(31, dt).expect("stable");
    run_rounds(&mut nodes, &M, dt, 31).expect("stable");
    for (k, (n, s)) in nodes.iter().zip(graph.state()).enumerate() {
        assert_eq!(
            (n.u.to_bits(), n.v.to_bits()),
            (s[0].to_bits(), s[1].to_bits()),
            "site {k}"
        );
    }
    // The SSE2 kernel gives the same bits as the one this CPU ran (AVX on most x86-64).
    let mut sse2 = GraphSolver::new(M, &grid_graph(nx, ny, 1.0)).expect("ok");
    sse2.perturb(0.01, &mut ChaCha8Rng::seed_from_u64(21));
    sse2.run_sse2(31, dt);
    assert_eq!(sse2.state(), graph.state());
    // One unequal weight makes its chunk general.
    let mut uneven = grid_graph(nx, ny, 1.0);
    uneven[100][0].1 = 1.25;
    let g2 = GraphSolver::new(M, &uneven).expect("ok");
    assert!(g2.stencil_share() < graph.stencil_share());
}

#[test]
fn lost_messages_mean_zero_flux() {
    let mut graph = GraphSolver::new(M, &grid_graph(3, 1, 1.0)).expect("ok");
    graph
        .set_state(&[[40.0, 25.0], [30.0, 25.0], [50.0, 25.0]])
        .expect("ok");
    let mut nodes = graph.nodes();
    let mut alone = nodes[1].clone();
    // Node 1 hears only node 0: its Laplacian is (40 − 30), not (40 + 50 − 60).
    nodes[1].on_message(0, (40.0, 25.0));
    nodes[1].on_tick(&M, 0.001);
    let (u, _) = M.euler(30.0, 25.0, 10.0, 0.0, 0.001);
    assert_relative_eq!(nodes[1].u, u);
    alone.on_tick(&M, 0.001);
    let (u2, _) = M.euler(30.0, 25.0, 0.0, 0.0, 0.001);
    assert_relative_eq!(alone.u, u2);
}

#[test]
fn five_metre_stripes() {
    let s = Stripes {
        direction: 0.0,
        width: 5.0,
        phase: 0.0,
    };
    let bits: Vec<bool> = (0..20)
        .map(|i| s.bit(&Point::new(f64::from(i) + 0.5, 3.0)))
        .collect();
    let expect: Vec<bool> = (0..20).map(|i| (i / 5) % 2 == 0).collect();
    assert_eq!(bits, expect);
    // Rotating the normal by π/2 turns x-stripes into y-stripes.
    let t = Stripes {
        direction: std::f64::consts::FRAC_PI_2,
        width: 5.0,
        phase: 2.5,
    };
    assert!(t.bit(&Point::new(100.0, 3.0)) && !t.bit(&Point::new(100.0, 8.0)));
}

#[test]
fn boxes_are_the_xor_of_two_stripe_patterns() {
    let b = Boxes {
        origin: Point::origin(),
        width: 2.0,
        height: 3.0,
    };
    let sx = Stripes {
        direction: 0.0,
        width: 2.0,
        phase: 0.0,
    };
    let sy = Stripes {
        direction: std::f64::consts::FRAC_PI_2,
        width: 3.0,
        phase: 0.0,
    };
    for i in 0..40 {
        for j in 0..40 {
            let p = Point::new(0.31 * f64::from(i), 0.27 * f64::from(j));
            assert_eq!(b.bit(&p), sx.bit(&p) == sy.bit(&p), "{p}");
        }
    }
}

#[test]
fn haar_terms_are_orthogonal_and_combine_into_patterns() {
    let side = 8.0;
    let terms: Vec<HaarTerm> = [
        (HaarKind::Scaling, 0, 0, 0),
        (HaarKind::Vertical, 0, 0, 0),
        (HaarKind::Horizontal, 1, 1, 0),
        (HaarKind::Diagonal, 2, 3, 2),
    ]
    .into_iter()
    .map(|(kind, level, kx, ky)| HaarTerm {
        kind,
        level,
        kx,
        ky,
        coefficient: 1.0,
    })
    .collect();
    // Inner products on a fine midpoint grid: zero between distinct terms.
    let n = 64;
    let pts: Vec<Point> = (0..n * n)
        .map(|k| {
            Point::new(
                (f64::from(k % n) + 0.5) * side / f64::from(n),
                (f64::from(k / n) + 0.5) * side / f64::from(n),
            )
        })
        .collect();
    for (a, ta) in terms.iter().enumerate() {
        for tb in &terms[a + 1..] {
            let dot: f64 = pts
                .iter()
                .map(|p| ta.basis(side, p) * tb.basis(side, p))
                .sum();
            assert!(dot.abs() < 1e-9, "{ta:?} · {tb:?} = {dot}");
        }
    }
    // The vertical level-0 wavelet alone is one 4 m stripe pair across x.
    let left_half = HaarPattern {
        side,
        terms: vec![terms[1]],
    };
    let s = Stripes {
        direction: 0.0,
        width: 4.0,
        phase: 0.0,
    };
    assert_eq!(left_half.bits(&pts), s.bits(&pts));
    // Thresholding is at the mean.
    assert_eq!(
        threshold(&[1.0, 3.0, 2.0, 10.0]),
        vec![false, false, false, true]
    );
}
