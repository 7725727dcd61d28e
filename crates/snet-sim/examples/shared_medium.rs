//! The S-Net on the shared radio medium (`[radio] medium = "shared"`, issue 23) against the
//! ideal one: s-clique formation against the ideal radio's partition, and the S-Net
//! behaviours' outcomes over loss × bit-error rate with acknowledgements on and off.
//!
//! Run: `cargo run --release -p snet-sim --example shared_medium [formation|behaviours] [SEEDS]
//! [BANDWIDTH | N]` (behaviours: the scenarios' bandwidth unless given, bit/s; formation: the
//! three default cases, or N s-elements at 250 kbit/s when given).

use snet_core::ids::SElementId;
use snet_core::math::Point;
use snet_sim::programs::form_cliques_over_radio;
use snet_sim::radio::RadioCounters;
use snet_sim::scenario::{MediumKind, RadioSpec, Scenario};
use snet_sim::sim::Simulation;
use std::collections::BTreeMap;

/// Origins and their members, sorted.
type Partition = BTreeMap<SElementId, Vec<SElementId>>;

fn layout(n: u32, side: f64, seed: u64) -> Vec<(SElementId, Point)> {
    // A SplitMix64 sequence: the example needs a layout, not snet's agent streams.
    let mut z = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15).wrapping_add(1);
    let mut next = move || {
        z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut x = z;
        x = (x ^ (x >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        x = (x ^ (x >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((x ^ (x >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|i| (SElementId(i), Point::new(side * next(), side * next())))
        .collect()
}

fn partition(
    pos: &[(SElementId, Point)],
    spec: RadioSpec,
    seed: u64,
) -> (Partition, u64, RadioCounters) {
    let run = form_cliques_over_radio(pos, spec, 0.0, seed, 3000);
    (run.partition(), run.periods, run.radio)
}

fn formation(seeds: u64, n: Option<u32>) {
    println!("formation: n s-elements on a square at density 1.5 per m², range 2 m");
    println!(
        "n | bandwidth | medium | layouts equal to ideal | periods (mean) | messages (mean) | collided share | access failed"
    );
    let cases = match n {
        Some(n) => vec![(n, 250_000.0)],
        None => vec![(150u32, 250_000.0), (150, 9_600.0), (1_000, 250_000.0)],
    };
    for (n, bandwidth) in cases {
        let side = (f64::from(n) / 1.5).sqrt();
        let ideal = RadioSpec {
            range: 2.0,
            bandwidth,
            ..RadioSpec::default()
        };
        let shared = RadioSpec {
            medium: MediumKind::Shared,
            ..ideal
        };
        let (mut equal, mut periods, mut sent, mut coll, mut rec, mut failed) = (0, 0, 0, 0, 0, 0);
        let (mut ip, mut isent) = (0, 0);
        for seed in 0..seeds {
            let pos = layout(n, side, seed);
            let (a, pa, ra) = partition(&pos, ideal, seed);
            let (b, pb, rb) = partition(&pos, shared, seed);
            equal += usize::from(a == b);
            if a != b {
                let differ = a.iter().filter(|(o, m)| b.get(*o) != Some(*m)).count()
                    + b.keys().filter(|o| !a.contains_key(*o)).count();
                println!("  layout {seed}: {differ} of {} cliques differ", a.len());
            }
            periods += pb;
            sent += rb.sent;
            coll += rb.collided;
            rec += rb.receptions;
            failed += rb.access_failed;
            ip += pa;
            isent += ra.sent;
        }
        println!(
            "{n} | {bandwidth} | ideal | – | {} | {} | – | –",
            ip / seeds,
            isent / seeds
        );
        println!(
            "{n} | {bandwidth} | shared | {equal}/{seeds} | {} | {} | {:.3} | {}",
            periods / seeds,
            sent / seeds,
            coll as f64 / rec.max(1) as f64,
            failed / seeds
        );
    }
}

fn behaviours(seeds: u64, bandwidth: Option<f64>) -> Result<(), Box<dyn std::error::Error>> {
    println!(
        "behaviours: runs whose robots all finished (done) and all succeeded (within {} m of the goal) of {seeds} seeds",
        snet_sim::metrics::SUCCESS_RADIUS
    );
    println!(
        "scenario | bandwidth | medium | acks | loss | BER | done | succeeded | time/limit (mean of done) | sent | collided | retries"
    );
    for file in [
        "scenarios/thesis-5.1-snet.toml",
        "scenarios/thesis-5.2-snet.toml",
        "scenarios/path-wall.toml",
    ] {
        let mut base = Scenario::from_toml(file, &std::fs::read_to_string(file)?)?;
        if let Some(b) = bandwidth {
            base.radio.bandwidth = b;
        }
        for (medium, acks) in [
            (MediumKind::Ideal, true),
            (MediumKind::Shared, true),
            (MediumKind::Shared, false),
        ] {
            for loss in [0.0, 0.3] {
                for ber in [0.0, 1e-3] {
                    let (mut done, mut ok, mut ratio) = (0, 0, 0.0);
                    let (mut sent, mut coll, mut retries) = (0, 0, 0);
                    for seed in 1..=seeds {
                        let mut s = base.clone();
                        s.seed = seed;
                        s.radio.medium = medium;
                        s.radio.acks = acks;
                        s.radio.loss = loss;
                        s.radio.bit_error_rate = ber;
                        let mut sim = Simulation::new(&s)?;
                        let robots = sim.run()?;
                        let m = sim.run_metrics();
                        if robots.iter().all(|r| r.finished) {
                            done += 1;
                            ratio += m.limit.map_or(f64::NAN, |l| m.time / l);
                        }
                        ok += usize::from(m.successes == m.robots);
                        sent += m.radio.sent;
                        coll += m.radio.collided;
                        retries += m.radio.retries;
                    }
                    println!(
                        "{} | {} | {:?} | {acks} | {loss} | {ber} | {done}/{seeds} | {ok}/{seeds} | {:.2} | {} | {} | {}",
                        base.name,
                        base.radio.bandwidth,
                        medium,
                        ratio / f64::from(done.max(1)),
                        sent / seeds,
                        coll / seeds,
                        retries / seeds
                    );
                    if medium == MediumKind::Ideal && !acks {
                        break;
                    }
                }
            }
        }
    }
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let what = args.first().map_or("formation", String::as_str);
    let seeds: u64 = args.get(1).and_then(|x| x.parse().ok()).unwrap_or(5);
    match what {
        "formation" => formation(seeds, args.get(2).and_then(|x| x.parse().ok())),
        "behaviours" => behaviours(seeds, args.get(2).and_then(|x| x.parse().ok()))?,
        other => return Err(format!("unknown part {other}: formation | behaviours").into()),
    }
    Ok(())
}
