//! Criterion bench of s-clique formation over the radio (§2.2, §3.1): a whole formation of
//! 10 000 s-elements on the world-step layout (2.5 per m², range 1 m) from a fresh network
//! to quiescence, real encoded bytes on the air. About 13 million receptions per run.

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use snet_sim::programs::FormationNet;

/// The allocator of snet's binaries, as in `peers`.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn formation(c: &mut Criterion) {
    let s = snet_benches::world::scenario_with_selements(1000, 10_000);
    let Some(positions) = snet_sim::assembly::selement_positions(&s) else {
        return;
    };
    let mut group = c.benchmark_group("formation");
    group.sample_size(10);
    group.bench_function("to_quiescence/10000", |b| {
        b.iter_batched(
            || FormationNet::new(&positions, s.radio, 0.0, s.seed),
            |mut net| {
                while !net.quiescent() && net.periods() < 2000 {
                    net.run_period();
                }
                net.periods()
            },
            BatchSize::LargeInput,
        )
    });
    group.finish();
}

criterion_group!(benches, formation);
criterion_main!(benches);
