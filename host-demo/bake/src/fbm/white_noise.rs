//! The pinned white noise of SPEC §4: SplitMix64 uniforms through Box–Muller, with `libm`.

use waveslice_core::rng::SplitMix64;

/// `rows · slices` independent standard normals, row-major, exactly as SPEC §4 pins them:
/// SplitMix64 from `seed`; per pair two uniforms `u_a, u_b`; `u1 = 1 − u_a ∈ (0, 1]`,
/// `u2 = u_b`, `r = sqrt(−2 ln u1)`; the pair is `(r cos 2πu2, r sin 2πu2)` in that order.
/// If `rows · slices` is odd, the sine of the last pair is dropped.
///
/// # Panics
/// If `rows · slices` overflows `usize` ([`synthesize`](super::synthesize) rejects such sizes first).
pub fn white_noise(seed: u64, rows: usize, slices: usize) -> Vec<f64> {
    let count = rows.checked_mul(slices).expect("white_noise: rows · slices overflows usize");
    let mut generator = SplitMix64::new(seed);
    let mut values = Vec::with_capacity(count + 1);
    while values.len() < count {
        let u1 = 1.0 - generator.next_uniform(); // in (0, 1]: ln never sees 0
        let u2 = generator.next_uniform();
        let radius = libm::sqrt(-2.0 * libm::log(u1));
        let angle = 2.0 * std::f64::consts::PI * u2;
        values.push(radius * libm::cos(angle));
        values.push(radius * libm::sin(angle));
    }
    values.truncate(count);
    values
}
