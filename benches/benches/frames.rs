//! Criterion benches of the §3.1 kernels: trilateration (single and batch), local frames,
//! least-squares multilateration and s-clique formation.

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Point2;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use snet_benches::trilat::{NOISE, Problem};
use snet_core::clique::{RangeTable, form_cliques};
use snet_core::frames::{LocalFrame, multilaterate, trilaterate_three};
use snet_core::ids::SElementId;
use std::hint::black_box;

fn trilateration(c: &mut Criterion) {
    let prob = Problem::generate(10_000, NOISE, 42);
    let mut out = Vec::new();
    c.bench_function("trilaterate_batch/10k", |b| {
        b.iter(|| black_box(prob.solve_batch(black_box(&mut out))).ok())
    });
    c.bench_function("trilaterate_three/1", |b| {
        b.iter(|| trilaterate_three(black_box(&prob.anchors[7]), black_box(prob.distances[7])))
    });
    c.bench_function("local_frame/from_distances", |b| {
        b.iter(|| LocalFrame::from_distances(black_box(2.0), black_box(1.5), black_box(1.8)))
    });
}

fn multilateration(c: &mut Criterion) {
    let p = Point2::new(0.4, 0.9);
    for n in [4usize, 8] {
        let anchors: Vec<Point2<f64>> = (0..n)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / n as f64;
                Point2::new(2.0 * a.cos(), 2.0 * a.sin())
            })
            .collect();
        let d: Vec<f64> = anchors.iter().map(|a| (a - p).norm() * 1.01).collect();
        c.bench_function(&format!("multilaterate/{n}"), |b| {
            b.iter(|| multilaterate(black_box(&anchors), black_box(&d)))
        });
    }
}

fn cliques(c: &mut Criterion) {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let pos: Vec<(SElementId, Point2<f64>)> = (0..300u32)
        .map(|i| {
            let p = Point2::new(rng.random::<f64>() * 10.0, rng.random::<f64>() * 10.0);
            (SElementId(i), p)
        })
        .collect();
    let table = RangeTable::measure(&pos, 2.0, 0.01, &mut rng).ok();
    if let Some(table) = table {
        c.bench_function("form_cliques/300_range2", |b| {
            b.iter(|| form_cliques(black_box(&table)))
        });
    }
}

criterion_group!(benches, trilateration, multilateration, cliques);
criterion_main!(benches);
