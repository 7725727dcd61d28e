//! Criterion benches of the §3.2–3.3 kernels: fast marching (the peers' obstacle map, order 2,
//! and F = 1, order 1), the reaction–diffusion grid step and graph step, and the distributed
//! Eikonal driver.

use criterion::{Criterion, criterion_group, criterion_main};
use snet_benches::fmm::FmmCase;
use snet_benches::rd::{DT, grid, grid_graph};
use snet_core::eikonal::distributed::EikonalNetwork;
use snet_core::eikonal::{FastMarcher, Order};
use std::hint::black_box;

fn fast_marching(c: &mut Criterion) {
    let mut group = c.benchmark_group("fast_marching");
    group.sample_size(10);
    for (name, case) in [
        ("obst_o2/512", FmmCase::obstacles(512, Order::Second)),
        ("speed1_o1/512", FmmCase::speed1(512, Order::First)),
    ] {
        let Ok(case) = case else { continue };
        let mut m = FastMarcher::new(case.grid);
        group.bench_function(name, |b| b.iter(|| black_box(case.run(&mut m)).is_ok()));
    }
    group.finish();
}

fn reaction_diffusion(c: &mut Criterion) {
    let mut group = c.benchmark_group("reaction_diffusion");
    group.sample_size(20);
    if let Ok(mut g) = grid(512) {
        group.bench_function("grid_2steps/512", |b| {
            b.iter(|| g.run(2, black_box(DT)).is_ok())
        });
    }
    if let Ok(mut g) = grid_graph(512) {
        group.bench_function("graph_2steps/512", |b| {
            b.iter(|| g.run(2, black_box(DT)).is_ok())
        });
    }
    group.finish();
}

fn distributed_eikonal(c: &mut Criterion) {
    // A 64 × 64 lattice of s-elements, spacing 1 m, radio range 1.5 m (8 neighbours).
    let n = 64usize;
    let nbrs: Vec<Vec<(usize, f64)>> = (0..n * n)
        .map(|k| {
            let (x, y) = ((k % n) as i64, (k / n) as i64);
            let mut l = Vec::new();
            for dy in -1..=1i64 {
                for dx in -1..=1i64 {
                    let (xx, yy) = (x + dx, y + dy);
                    if (dx, dy) != (0, 0)
                        && (0..n as i64).contains(&xx)
                        && (0..n as i64).contains(&yy)
                    {
                        l.push((
                            (yy * n as i64 + xx) as usize,
                            ((dx * dx + dy * dy) as f64).sqrt(),
                        ));
                    }
                }
            }
            l
        })
        .collect();
    let Ok(net) = EikonalNetwork::new(&nbrs, &vec![1.0; n * n]) else {
        return;
    };
    c.bench_function("distributed_eikonal/64x64", |b| {
        b.iter(|| {
            let mut m = net.clone();
            black_box(m.run(&[(0, 0.0)], 10_000)).is_ok()
        })
    });
}

criterion_group!(
    benches,
    fast_marching,
    reaction_diffusion,
    distributed_eikonal
);
criterion_main!(benches);
