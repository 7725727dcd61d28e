//! Scratch: accuracy table.
use snet_benches::fmm::{AccuracySource, accuracy};
use snet_core::eikonal::Order;
fn main() {
    for s in [AccuracySource::Circle, AccuracySource::Point] {
        for o in [Order::First, Order::Second] {
            let mut prev: Option<f64> = None;
            for n in [128, 256, 512, 1024] {
                let (l1, li) = accuracy(s, o, n).expect("ok");
                let rate = prev.map(|p| (p / l1).log2()).unwrap_or(f64::NAN);
                println!("{s:?} {o:?} {n} {l1:.3e} {li:.3e} {rate:.2}");
                prev = Some(l1);
            }
        }
    }
}
