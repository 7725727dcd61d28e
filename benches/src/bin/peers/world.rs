//! The world-step sections of `peers`: robots alone, robots over s-elements forming their
//! s-cliques in the loop, and robots doing S-Net work (`world-snet`), each with the split of a
//! step into its phases ([`Simulation::step_marked`]).
//!
//! [`Simulation::step_marked`]: snet_sim::sim::Simulation::step_marked

use snet_benches::timing::{emit, note};

/// Median seconds per step over chunks of 20 steps after 3 warm-up chunks, as rapier_bench.
pub(crate) fn chunked_step_time(
    sim: &mut snet_sim::sim::Simulation,
    chunks: usize,
) -> Result<f64, String> {
    let mut samples = Vec::new();
    for c in 0..chunks + 3 {
        let t0 = std::time::Instant::now();
        for _ in 0..20 {
            sim.step().map_err(|e| e.to_string())?;
        }
        if c >= 3 {
            samples.push(t0.elapsed().as_secs_f64() / 20.0);
        }
    }
    samples.sort_by(f64::total_cmp);
    Ok(samples[samples.len() / 2])
}

pub(crate) fn world() -> Result<(), String> {
    world_robots()?;
    world_selements()
}

pub(crate) fn world_robots() -> Result<(), String> {
    for n in [1000usize, 10_000] {
        let chunks = if n >= 10_000 { 8 } else { 15 };
        let s = snet_benches::world::scenario(n);
        let mut sim = snet_sim::sim::Simulation::new(&s).map_err(|e| e.to_string())?;
        let t = chunked_step_time(&mut sim, chunks)?;
        emit("snet_world_robots", n, t);
        note(&format!(
            "snet_world_robots N={n}: {:.3} ms/step (physics + 4 noisy sensors + behaviour per robot; no s-elements)",
            t * 1e3
        ));
    }
    Ok(())
}

/// The world step with the most robots 16-bit robot IDs allow (65 535; issue 25 asks for
/// 100 000, which the scenario check refuses) and ten s-elements each, 655 350 (same
/// densities as [`world_selements`]).
pub(crate) fn world_large() -> Result<(), String> {
    world_selements_at(&[(65_535usize, 655_350u32)])
}

fn world_selements() -> Result<(), String> {
    // With 10 s-elements per robot at a constant density forming s-cliques over the radio in
    // the loop: the formation phase, then the formed (silent) network. 100 000 s-elements
    // need four-byte IDs on the wire.
    world_selements_at(&[
        (1000usize, 10_000u32),
        (3000, 30_000),
        (6553, 65_530),
        (10_000, 100_000),
    ])
}

fn world_selements_at(sizes: &[(usize, u32)]) -> Result<(), String> {
    let threads = super::env_threads()?;
    for &(n, count) in sizes {
        let chunks = if n >= 10_000 { 8 } else { 15 };
        let s = snet_benches::world::scenario_with_selements(n, count);
        let mut sim = snet_sim::sim::Simulation::new(&s).map_err(|e| e.to_string())?;
        sim.set_threads(&threads);
        let t0 = std::time::Instant::now();
        let mut steps = 0u32;
        let mut split = Split::default();
        while !sim.formation().is_some_and(|f| f.quiescent()) && steps < 20_000 {
            split.step(&mut sim)?;
            steps += 1;
        }
        let formation = t0.elapsed().as_secs_f64();
        let forming = split.text(steps);
        let net = sim.formation().ok_or("no formation")?;
        let origins = net.programs().iter().filter(|p| p.is_origin()).count();
        let radio = net.radio().totals();
        let periods = net.periods();
        let t = chunked_step_time(&mut sim, chunks)?;
        let mut formed = Split::default();
        for _ in 0..40 {
            formed.step(&mut sim)?;
        }
        println!("snet_world_step {n} {count} {t:.6e}");
        note(&format!(
            "snet_world_step N={n} s={count} phases, {} threads: forming {forming}; formed {}",
            threads.count(),
            formed.text(40)
        ));
        note(&format!(
            "snet_world_step N={n} s={count}: formed network {:.3} ms/step; formation took {steps} steps \
             ({} periods, {origins} cliques, {} messages, {} receptions) at {:.2} ms/step",
            t * 1e3,
            periods,
            radio.sent,
            radio.delivered,
            formation / f64::from(steps.max(1)) * 1e3
        ));
    }
    Ok(())
}

/// Seconds spent in each phase of the steps run through it ([`Simulation::step_marked`]).
///
/// [`Simulation::step_marked`]: snet_sim::sim::Simulation::step_marked
#[derive(Default)]
pub(crate) struct Split(std::collections::BTreeMap<snet_sim::sim::Phase, f64>);

impl Split {
    pub(crate) fn step(&mut self, sim: &mut snet_sim::sim::Simulation) -> Result<(), String> {
        let mut last = std::time::Instant::now();
        let split = &mut self.0;
        sim.step_marked(|phase| {
            let now = std::time::Instant::now();
            *split.entry(phase).or_insert(0.0) += (now - last).as_secs_f64();
            last = now;
        })
        .map_err(|e| e.to_string())
    }

    /// "phase ms/step (share %)", each phase.
    pub(crate) fn text(&self, steps: u32) -> String {
        let total: f64 = self.0.values().sum();
        self.0
            .iter()
            .map(|(p, t)| {
                format!(
                    "{p:?} {:.2} ms ({:.0} %)",
                    t / f64::from(steps.max(1)) * 1e3,
                    100.0 * t / total.max(1e-12)
                )
            })
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// The world with its robots doing S-Net work (issue 25, `peers world-snet`): `n` robots of
/// `to-source-snet` over `10 n` s-elements ([`snet_benches::world::scenario_snet`]; at
/// 100 000 the shipped `scenarios/scale-100k.toml`), the
/// s-cliques forming over the radio in the loop while the robots already ask; then
/// [`SNET_STEPS`] steps of the formed network (a fifth of them at 100 000 robots) with the robots still surveying, localising and
/// gliding. Prints both phases' ms per step and their split, the service channel's traffic,
/// the robots done, and the process's peak RSS per s-element. Sizes by `PEERS_SIZES` (robot
/// counts); threads by `SNET_THREADS`.
pub(crate) fn world_snet() -> Result<(), String> {
    let threads = super::env_threads()?;
    for n in super::sizes(&[1000, 10_000, 100_000]) {
        let s = snet_benches::world::scenario_snet(n);
        let count = s.selements.as_ref().and_then(|e| e.count).unwrap_or(0);
        let t0 = std::time::Instant::now();
        let mut sim = snet_sim::sim::Simulation::new(&s).map_err(|e| e.to_string())?;
        sim.set_threads(&threads);
        let built = t0.elapsed().as_secs_f64();
        let t0 = std::time::Instant::now();
        let mut forming = Split::default();
        let mut steps = 0u32;
        while !sim.formation().is_some_and(|f| f.quiescent()) && steps < 20_000 {
            forming.step(&mut sim)?;
            steps += 1;
        }
        let formation = t0.elapsed().as_secs_f64();
        let mut formed = Split::default();
        let formed_steps = if n >= 100_000 {
            SNET_STEPS / 5
        } else {
            SNET_STEPS
        };
        let t0 = std::time::Instant::now();
        for _ in 0..formed_steps {
            formed.step(&mut sim)?;
        }
        let t = t0.elapsed().as_secs_f64() / f64::from(formed_steps);
        let done = sim.robot_metrics().iter().filter(|m| m.finished).count();
        let service = sim.service().ok_or("no service channel")?.radio().totals();
        let cliques = sim
            .formation()
            .map_or(0, |f| f.programs().iter().filter(|p| p.is_origin()).count());
        let rss = peak_rss_bytes();
        emit("snet_world_snet", n, t);
        note(&format!(
            "snet_world_snet N={n} s={count}, {} threads: formed network {:.3} ms/step = {:.2}x real time at dt 1/60 \
             ({}); forming {steps} steps in {formation:.1} s ({:.2} ms/step: {}); built in {built:.1} s; \
             {cliques} cliques; service channel {} messages, {} receptions; {done} of {n} robots done after {:.1} s; \
             peak RSS {:.2} GB = {:.2} KB per s-element",
            threads.count(),
            t * 1e3,
            (1.0 / 60.0) / t,
            formed.text(formed_steps),
            formation / f64::from(steps.max(1)) * 1e3,
            forming.text(steps),
            service.sent,
            service.delivered,
            sim.time(),
            rss / 1e9,
            rss / f64::from(count) / 1e3,
        ));
    }
    Ok(())
}

/// Steps of the formed network timed by [`world_snet`] (5 s at dt 1/60).
const SNET_STEPS: u32 = 300;

/// The process's peak resident set (`VmHWM` of `/proc/self/status`), bytes; 0 where there is
/// none (not Linux).
fn peak_rss_bytes() -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find_map(|l| l.strip_prefix("VmHWM:"))
                .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<f64>().ok())
        })
        .map_or(0.0, |kb| kb * 1024.0)
}
