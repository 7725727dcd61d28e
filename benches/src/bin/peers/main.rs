//! Prints snet's kernels in the peer format `name size median_seconds` (stdout) with derived
//! rates and accuracies as `#` comments (stderr), to compare with `shared/peers/run_all.sh`
//! output via `compare.py`. Single-threaded. Run: `cargo run --release -p snet-benches --bin peers
//! [trilat] [multilat] [fmm] [fmm-accuracy] [rd] [world] [snapshot] [viewer]` (no argument:
//! all sections but the large ones and `viewer`, which needs a wgpu adapter).

/// The allocator of snet's binaries (ARCHITECTURE.md, "Allocator"), so that these figures are the CLI's.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

use nalgebra::Point2;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use snet_benches::fmm::{AccuracySource, FmmCase, accuracy};
use snet_benches::timing::{emit, median_seconds, note};
use snet_benches::trilat::{NOISE, Problem};
use snet_core::eikonal::{FastMarcher, Order};
use snet_core::frames::{cramer_rao_rms, multilaterate};
use snet_sim::scenario::MediumKind;
use std::hint::black_box;
use std::process::ExitCode;

mod world;
use world::chunked_step_time;

fn trilat() -> Result<(), String> {
    let mut out = Vec::new();
    for n in [1_000, 10_000, 100_000, 1_000_000] {
        let exact = Problem::generate(200, 0.0, 1);
        exact
            .solve_closed_form(&mut out)
            .map_err(|(i, e)| format!("point {i}: {e}"))?;
        let e0 = exact.rms_error(&out);
        if e0 > 1e-8 {
            return Err(format!("noise-free RMS error {e0:e}"));
        }
        let prob = Problem::generate(n, NOISE, 42);
        let t = median_seconds(7, || {
            black_box(prob.solve_batch(black_box(&mut out))).ok();
        });
        emit("snet_trilat", n, t);
        prob.solve_batch(&mut out)
            .map_err(|(i, e)| format!("point {i}: {e}"))?;
        let t1 = median_seconds(7, || {
            black_box(prob.solve_closed_form(black_box(&mut out))).ok();
        });
        emit("snet_trilat_checked", n, t1);
        note(&format!(
            "snet_trilat N={n} {:.3e} points/s  RMS err (1% range noise) {:.2e}",
            n as f64 / t,
            prob.rms_error(&out)
        ));
    }
    Ok(())
}

fn multilat_crb() -> Result<(), String> {
    // n anchors on a ring of radius 2 m around the origin, point at (0.4, 0.9), σ = 1 cm.
    let sigma = 0.01;
    let p = Point2::new(0.4, 0.9);
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let noise = Normal::new(0.0, sigma).map_err(|e| e.to_string())?;
    for n in [3usize, 4, 6, 10] {
        let anchors: Vec<Point2<f64>> = (0..n)
            .map(|k| {
                let a = 0.3 + std::f64::consts::TAU * k as f64 / n as f64;
                Point2::new(2.0 * a.cos(), 2.0 * a.sin())
            })
            .collect();
        let draws = 20_000;
        let mut sq = 0.0;
        let mut batch: Vec<Vec<f64>> = Vec::with_capacity(draws);
        for _ in 0..draws {
            let d: Vec<f64> = anchors
                .iter()
                .map(|a| ((a - p).norm() + noise.sample(&mut rng)).max(0.0))
                .collect();
            let fix = multilaterate(&anchors, &d).map_err(|e| e.to_string())?;
            sq += (fix.position - p).norm_squared();
            batch.push(d);
        }
        // Time per fix: all 20 000 noisy fixes per sample.
        let t = median_seconds(5, || {
            for d in &batch {
                black_box(multilaterate(&anchors, black_box(d))).ok();
            }
        }) / draws as f64;
        let rms = (sq / draws as f64).sqrt();
        let crb = cramer_rao_rms(&anchors, &p, sigma).map_err(|e| e.to_string())?;
        emit("snet_multilat_lsq", n, t);
        note(&format!(
            "snet_multilat_lsq n={n}: RMS {rms:.3e} m, Cramér–Rao {crb:.3e} m, ratio {:.3} ({draws} draws, σ = 1 cm)",
            rms / crb
        ));
    }
    Ok(())
}

/// The sizes of a section: `PEERS_SIZES=2048,4096` (comma-separated) narrows `defaults`.
fn sizes(defaults: &[usize]) -> Vec<usize> {
    match std::env::var("PEERS_SIZES") {
        Ok(v) => defaults
            .iter()
            .copied()
            .filter(|n| v.split(',').any(|s| s.trim().parse() == Ok(*n)))
            .collect(),
        Err(_) => defaults.to_vec(),
    }
}

fn fmm() -> Result<(), String> {
    for n in sizes(&[256, 1024, 2048, 4096]) {
        let reps = match n {
            256 => 9,
            1024 => 5,
            _ => 3,
        };
        for (name, case) in [
            ("snet_fmm_speed1_o1", FmmCase::speed1(n, Order::First)),
            ("snet_fmm_speed1_o2", FmmCase::speed1(n, Order::Second)),
            ("snet_fmm_obst_o2", FmmCase::obstacles(n, Order::Second)),
            ("snet_fmm_mask_o2", FmmCase::masked(n, Order::Second)),
        ] {
            let case = case.map_err(|e| e.to_string())?;
            let mut marcher = FastMarcher::new(case.grid);
            let t = median_seconds(reps, || {
                black_box(case.run(&mut marcher)).ok();
            });
            emit(name, n, t);
            let far = case.run(&mut marcher).map_err(|e| e.to_string())?[n * n - 1];
            note(&format!(
                "{name} n={n} ns/cell={:.0} T(far corner)={far:.4}",
                t / (n * n) as f64 * 1e9
            ));
        }
    }
    Ok(())
}

fn fmm_accuracy() -> Result<(), String> {
    let cases = [
        (AccuracySource::Circle, "circle_o1", Order::First),
        (AccuracySource::Circle, "circle_o2", Order::Second),
        (AccuracySource::Point, "point_o1", Order::First),
        (AccuracySource::Point, "point_o1f", Order::FirstFactored),
        (AccuracySource::Point, "point_o2", Order::Second),
    ];
    for (src, label, order) in cases {
        let mut prev: Option<f64> = None;
        for n in [128usize, 256, 512, 1024, 2048] {
            let (l1, linf) = accuracy(src, order, n).map_err(|e| e.to_string())?;
            let rate = prev.map_or(String::new(), |p| format!("{:.2}", (p / l1).log2()));
            println!("snet_acc_{label} {n} {l1:.3e} {linf:.3e} {rate}");
            prev = Some(l1);
        }
    }
    note(
        "columns: name n L1(mean abs err) Linf(max abs err) observed_order(L1); o1f = factored first order",
    );
    Ok(())
}

fn rd() -> Result<(), String> {
    for n in sizes(&[512, 1024, 2048]) {
        // About 4M site updates per sample, as the peer does, but at least two steps so that
        // the two-step sweeps are what is timed (seconds per step = sample / steps).
        let inner = ((1usize << 22) / (n * n)).max(2);
        let mut g = snet_benches::rd::grid(n).map_err(|e| e.to_string())?;
        let t = median_seconds(7, || {
            g.run(inner, snet_benches::rd::DT).ok();
        }) / inner as f64;
        if !g.state().0.iter().all(|x| x.is_finite()) {
            return Err(format!("rd grid {n}: non-finite state"));
        }
        emit("snet_rd_f64", n, t);
        note(&format!(
            "snet_rd_f64 n={n} {:.1} Mcells/s",
            (n * n) as f64 / t / 1e6
        ));
        let mut gg = snet_benches::rd::grid_graph(n).map_err(|e| e.to_string())?;
        let t = median_seconds(7, || {
            gg.run(inner, snet_benches::rd::DT).ok();
        }) / inner as f64;
        emit("snet_rd_graph", n, t);
        note(&format!(
            "snet_rd_graph n={n} {:.1} Mcells/s (4-neighbour grid graph, SELL-8)",
            (n * n) as f64 / t / 1e6
        ));
    }
    Ok(())
}

/// S-clique formation over the radio alone, on the world-step layouts (10 s-elements per
/// robot's 4 m², range 1 m): seconds per radio period until quiescent.
fn formation() -> Result<(), String> {
    let sizes = [
        (1000usize, 10_000u32),
        (3000, 30_000),
        (6553, 65_530),
        (10_000, 100_000),
    ];
    // `SNET_FORMATION_ONLY=S`: the one size of S s-elements (an A/B of two builds).
    match std::env::var("SNET_FORMATION_ONLY") {
        Ok(v) => {
            let only = v
                .parse::<u32>()
                .map_err(|e| format!("SNET_FORMATION_ONLY={v:?}: {e}"))?;
            let size: Vec<_> = sizes.into_iter().filter(|s| s.1 == only).collect();
            if size.is_empty() {
                let known: Vec<String> = sizes.iter().map(|s| s.1.to_string()).collect();
                return Err(format!(
                    "SNET_FORMATION_ONLY={v:?}: one of {}",
                    known.join(", ")
                ));
            }
            formation_at(&size)
        }
        Err(_) => formation_at(&sizes),
    }
}

/// Formation at 1 000 000 s-elements (four-byte IDs on the wire).
fn formation_large() -> Result<(), String> {
    formation_at(&[(100_000usize, 1_000_000u32)])
}

/// Formation on the shared medium (`[radio] medium = "shared"`, issue 23) beside the ideal
/// radio, each to quiescence (the same program periods: on the shared medium a program
/// period is `k` radio periods, the dilation), at 10 000 s-elements and at
/// `SNET_SHARED_MAX` (default 100 000; 10 000 alone when set to it): seconds per reception
/// on each medium, and their ratio (issue 23's bound: ≤ 2); and the ideal radio with its
/// programs in random memory order, the cost of a reception without memory locality.
/// `SNET_SHARED_ONLY=1`: the shared medium alone (for its peak memory under `time -v`).
fn formation_shared() -> Result<(), String> {
    let shared_only = std::env::var_os("SNET_SHARED_ONLY").is_some();
    let max = match std::env::var("SNET_SHARED_MAX") {
        Ok(v) => v
            .parse::<u32>()
            .map_err(|e| format!("SNET_SHARED_MAX={v:?}: {e}"))?,
        Err(_) => 100_000,
    };
    let sizes = [(1000usize, 10_000u32), (10_000, 100_000)];
    for &(n, count) in sizes.iter().filter(|s| s.1 <= max) {
        let s = snet_benches::world::scenario_with_selements(n, count);
        let positions = snet_sim::assembly::selement_positions(&s).ok_or("layout")?;
        let mut per_reception = [0.0; 3];
        for (m, run) in ["ideal", "shared", "ideal-shuffled"]
            .into_iter()
            .enumerate()
        {
            if shared_only && run != "shared" {
                continue;
            }
            let medium = if run == "shared" {
                MediumKind::Shared
            } else {
                MediumKind::Ideal
            };
            let spec = snet_sim::scenario::RadioSpec { medium, ..s.radio };
            let mut net = if run == "ideal-shuffled" {
                // The ideal radio with its programs in random memory order: what a reception
                // costs when each touches a program far from the last one's, as on the
                // dilated shared medium, where each radio period's few speakers are spread
                // over the whole layout.
                use rand::seq::SliceRandom;
                let mut p = positions.clone();
                p.shuffle(&mut ChaCha8Rng::seed_from_u64(s.seed));
                let nodes = p
                    .into_iter()
                    .map(|(id, q)| (id, q, snet_core::clique::program::CliqueProgram::new(id)))
                    .collect();
                snet_sim::node_net::NodeNet::from_nodes(
                    nodes,
                    spec,
                    s.seed,
                    snet_sim::rng::Purpose::Radio,
                )
            } else {
                snet_sim::programs::FormationNet::new(&positions, spec, 0.0, s.seed)
            };
            let k = net.dilation().map_or(1, |d| d.k);
            let t0 = std::time::Instant::now();
            while !net.quiescent() && net.program_periods() < SHARED_PROGRAM_PERIODS {
                net.run_period();
            }
            let total = t0.elapsed().as_secs_f64();
            let r = net.radio().totals();
            let name = format!("snet_formation_{}_reception", run.replace('-', "_"));
            per_reception[m] = total / r.receptions.max(1) as f64;
            emit(&name, count as usize, per_reception[m]);
            note(&format!(
                "{name} s={count}: {} radio periods (k = {k}, {} program periods, quiescent: {}) {:.2} s, \
                 {} messages, {} receptions ({} collided), {:.1} ns per reception",
                net.periods(),
                net.program_periods(),
                net.quiescent(),
                total,
                r.sent,
                r.receptions,
                r.collided,
                per_reception[m] * 1e9
            ));
        }
        if !shared_only {
            note(&format!(
                "snet_formation_shared_reception s={count}: {:.2}x the ideal radio per reception, \
                 {:.2}x the ideal radio in random memory order",
                per_reception[1] / per_reception[0],
                per_reception[1] / per_reception[2]
            ));
        }
    }
    Ok(())
}

/// The most program periods [`formation_shared`] runs (formation at these layouts is
/// quiescent after about 270).
const SHARED_PROGRAM_PERIODS: u64 = 1_000;

fn formation_at(sizes: &[(usize, u32)]) -> Result<(), String> {
    let threads = env_threads()?;
    for &(n, count) in sizes {
        let s = snet_benches::world::scenario_with_selements(n, count);
        let positions = snet_sim::assembly::selement_positions(&s).ok_or("layout")?;
        let mut net = snet_sim::programs::FormationNet::new(&positions, s.radio, 0.0, s.seed);
        net.set_threads(&threads);
        let t0 = std::time::Instant::now();
        while !net.quiescent() && net.periods() < 2000 {
            net.run_period();
        }
        let total = t0.elapsed().as_secs_f64();
        let t = total / net.periods() as f64;
        let radio = net.radio().totals();
        let origins = net.programs().iter().filter(|p| p.is_origin()).count();
        emit("snet_formation_period", count as usize, t);
        emit(
            "snet_formation_reception",
            count as usize,
            total / radio.receptions.max(1) as f64,
        );
        note(&format!(
            "snet_formation_period s={count}: {:.2} ms per period over {} periods, {:.0} ns per s-element-period; \
             {} messages, {} receptions, {:.1} ns per reception, {origins} cliques",
            t * 1e3,
            net.periods(),
            t / f64::from(count) * 1e9,
            radio.sent,
            radio.receptions,
            total / radio.receptions.max(1) as f64 * 1e9
        ));
    }
    Ok(())
}

/// `SNET_THREADS` (default 1): the threads of the `formation-large` and `world-large` runs.
fn env_threads() -> Result<snet_sim::threads::Threads, String> {
    let n = match std::env::var("SNET_THREADS") {
        Ok(v) => v
            .parse::<usize>()
            .map_err(|e| format!("SNET_THREADS={v:?}: {e}"))?,
        Err(_) => 1,
    };
    snet_sim::threads::Threads::new(n).map_err(|e| e.to_string())
}

/// Issue 25: the S-Net layers on 1 and 2 threads, back to back in one process (alternated,
/// medians): s-clique formation alone (seconds per radio period, same counters checked),
/// and the world step with formation in the loop (ms per step while forming, then the
/// formed network, which the threads do not touch: physics, sensing and behaviours).
fn threads() -> Result<(), String> {
    let pools = [1usize, 2].map(|n| snet_sim::threads::Threads::new(n).map_err(|e| e.to_string()));
    let [one, two] = pools;
    let pools = [one?, two?];
    for &(n, count, reps) in &[(1000usize, 10_000u32, 3usize), (10_000, 100_000, 2)] {
        let s = snet_benches::world::scenario_with_selements(n, count);
        let positions = snet_sim::assembly::selement_positions(&s).ok_or("layout")?;
        let mut per: [Vec<f64>; 2] = [Vec::new(), Vec::new()];
        let mut totals = [None, None];
        for _ in 0..reps {
            for (k, pool) in pools.iter().enumerate() {
                let mut net =
                    snet_sim::programs::FormationNet::new(&positions, s.radio, 0.0, s.seed);
                net.set_threads(pool);
                let t0 = std::time::Instant::now();
                while !net.quiescent() && net.periods() < 2000 {
                    net.run_period();
                }
                per[k].push(t0.elapsed().as_secs_f64() / net.periods() as f64);
                totals[k] = Some((net.periods(), net.radio().totals()));
            }
        }
        if totals[0] != totals[1] {
            return Err(format!(
                "formation s={count}: 2 threads counted otherwise than 1"
            ));
        }
        let [t1, t2] = per.map(|mut v| {
            v.sort_by(f64::total_cmp);
            v[v.len() / 2]
        });
        emit("snet_formation_period_threads1", count as usize, t1);
        emit("snet_formation_period_threads2", count as usize, t2);
        note(&format!(
            "formation s={count}: {:.2} ms per period on 1 thread, {:.2} on 2: {:.2}x (medians of {reps}, same periods and counters)",
            t1 * 1e3,
            t2 * 1e3,
            t1 / t2
        ));
        let mut forming = [0.0; 2];
        let mut formed = [0.0; 2];
        for (k, pool) in pools.iter().enumerate() {
            let mut sim = snet_sim::sim::Simulation::new(&s).map_err(|e| e.to_string())?;
            sim.set_threads(pool);
            let t0 = std::time::Instant::now();
            let mut steps = 0u32;
            while !sim.formation().is_some_and(|f| f.quiescent()) && steps < 20_000 {
                sim.step().map_err(|e| e.to_string())?;
                steps += 1;
            }
            forming[k] = t0.elapsed().as_secs_f64() / f64::from(steps.max(1));
            formed[k] = chunked_step_time(&mut sim, 8)?;
        }
        note(&format!(
            "world N={n} s={count}: forming {:.2} ms/step on 1 thread, {:.2} on 2 ({:.2}x); formed {:.2} / {:.2} ms/step; \
             the S-Net layer's share of a forming step on 1 thread {:.0} %",
            forming[0] * 1e3,
            forming[1] * 1e3,
            forming[0] / forming[1],
            formed[0] * 1e3,
            formed[1] * 1e3,
            100.0 * (forming[0] - formed[0]) / forming[0]
        ));
    }
    Ok(())
}

/// One [`snet_sim::snapshot::Snapshot`] of a run with `n` s-elements (2.5 per m², range 1 m,
/// reference cliques) and one S-Net robot: its cost, and per s-element.
fn snapshot() -> Result<(), String> {
    for n in [1_000u32, 10_000] {
        let side = (f64::from(n) / 2.5).sqrt();
        let mut s = snet_sim::scenario::Scenario::new("snapshot", [0.0, 0.0], [side, side], 10.0);
        s.seed = 1;
        s.sources.push(snet_sim::scenario::SourceSpec::new(
            [0.5 * side, 0.5 * side],
            100.0,
        ));
        s.selements = Some(snet_sim::scenario::SelementSpec::random(n, 1.0));
        s.radio.range = 1.0;
        s.robots.push(snet_sim::scenario::RobotSpec::new(
            [1.0, 1.0],
            "to-source-snet",
        ));
        let mut sim = snet_sim::sim::Simulation::new(&s).map_err(|e| e.to_string())?;
        for _ in 0..10 {
            sim.step().map_err(|e| e.to_string())?;
        }
        let t = median_seconds(21, || {
            black_box(sim.snapshot());
        });
        let snap = sim.snapshot();
        emit("snet_snapshot", n as usize, t);
        note(&format!(
            "snet_snapshot s={n}: {:.3} ms, {:.0} ns per s-element ({} s-elements, {} cliques)",
            t * 1e3,
            t * 1e9 / f64::from(n),
            snap.selements.len(),
            snap.cliques.len()
        ));
    }
    Ok(())
}

fn main() -> ExitCode {
    note(
        "snet peers: single thread (but the `threads` section, and SNET_THREADS for formation-large, world-large)",
    );
    let args: Vec<String> = std::env::args().skip(1).collect();
    // No arguments: every section except the `world-robots` subset of `world`.
    let want = |s: &str| {
        (args.is_empty()
            && !matches!(
                s,
                "world-robots"
                    | "formation"
                    | "formation-large"
                    | "formation-shared"
                    | "world-large"
                    | "world-snet"
                    | "threads"
                    | "viewer"
            ))
            || args.iter().any(|a| a == s)
    };
    let mut result = Ok(());
    for (name, f) in [
        ("trilat", trilat as fn() -> Result<(), String>),
        ("multilat", multilat_crb),
        ("fmm", fmm),
        ("fmm-accuracy", fmm_accuracy),
        ("rd", rd),
        ("world", world::world),
        ("world-robots", world::world_robots),
        ("formation", formation),
        ("formation-large", formation_large),
        ("formation-shared", formation_shared),
        ("world-large", world::world_large),
        ("world-snet", world::world_snet),
        ("snapshot", snapshot),
        ("threads", threads),
        ("viewer", || {
            snet_benches::viewer::frame(100_000, 1_000, [1280, 800])
        }),
    ] {
        if want(name) && result.is_ok() {
            result = f();
        }
    }
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("peers: {e}");
            ExitCode::FAILURE
        }
    }
}
