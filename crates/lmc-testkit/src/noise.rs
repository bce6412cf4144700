//! Seeded measurement noise for tests: standard normal samples from a 64-bit LCG by
//! Box–Muller, the same sequence on every machine (no dependency on a crate's algorithm).

/// Standard normal samples, seeded.
pub fn gauss(seed: u64) -> impl FnMut() -> f64 {
    let mut state = seed;
    move || {
        let mut uniform = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        let (a, b) = (uniform(), uniform());
        (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()
    }
}
