//! A median-of-repetitions timer and the peer output format (`name size median_seconds`).

use std::time::Instant;

/// Median wall time (s) of `reps` calls of `f`, after one warm-up call.
pub fn median_seconds(reps: usize, mut f: impl FnMut()) -> f64 {
    f();
    let mut samples: Vec<f64> = (0..reps.max(1))
        .map(|_| {
            let t0 = Instant::now();
            f();
            t0.elapsed().as_secs_f64()
        })
        .collect();
    samples.sort_by(f64::total_cmp);
    samples[samples.len() / 2]
}

/// Prints one result line in the peers' format.
pub fn emit(name: &str, size: usize, seconds: f64) {
    println!("{name} {size} {seconds:.6e}");
}

/// Prints a comment line (stderr, `#` prefix), like the peer scripts.
pub fn note(text: &str) {
    eprintln!("# {text}");
}
