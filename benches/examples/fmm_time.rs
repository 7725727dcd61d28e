//! Scratch: FMM timing.
use snet_benches::fmm::FmmCase;
use snet_benches::timing::median_seconds;
use snet_core::eikonal::{FastMarcher, Order};
fn main() {
    for n in [256, 1024, 2048, 4096] {
        for (name, case) in [
            ("speed1_o1", FmmCase::speed1(n, Order::First)),
            ("obst_o2", FmmCase::obstacles(n, Order::Second)),
        ] {
            let case = case.expect("case");
            let mut fm = FastMarcher::new(case.grid);
            let t = median_seconds(3, || {
                case.run(&mut fm).ok();
            });
            let tt = case.run(&mut fm).expect("ok");
            println!(
                "{name} {n} {t:.4} s {:.0} ns/cell far={:.4}",
                t / (n * n) as f64 * 1e9,
                tt[n * n - 1]
            );
        }
    }
}
