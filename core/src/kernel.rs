//! Integer Gaussian kernels (SPEC §6).
//!
//! The Gaussian of eq. (7) in cell units, `G(u) = exp(-u² / (2σ²))`, quantised to
//! `w = floor(2^bits · G + ½)`. The x kernel is applied at bake time (profiles, SPEC §3),
//! the z kernel at run time; both use this one function so they cannot drift.
//! `libm` is software, so the weights are bit-identical on x86-64 and Cortex-M4.

pub use crate::limits::MAX_WEIGHT_BITS;

/// `floor(2^bits · exp(-distance² / (2σ²)) + ½)` with `distance` and `sigma` in cells.
///
/// `bits <= 14` and `sigma > 0` (callers validate); the result is at most `2^bits`.
/// Construction- and bake-time only: it calls `libm::exp`.
#[inline]
pub fn gaussian_weight(distance_cells: f64, sigma_cells: f64, bits: u32) -> u32 {
    let g = libm::exp(-(distance_cells * distance_cells) / (2.0 * sigma_cells * sigma_cells));
    crate::fixed_point::to_unsigned_fixed(g, bits.min(MAX_WEIGHT_BITS))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// SPEC §9, integer weights: with `w = floor(2^q G + ½)` the quantised weighted mean
    /// differs from the exact one by at most `½ Σ|y_l − h| / Σ w_l`.
    ///
    /// Derivation: `h_q − h = Σ (w_l − 2^q G_l)(y_l − h) / Σ w_l` (because
    /// `Σ 2^q G_l (y_l − h) = 0`), and `|w_l − 2^q G_l| <= ½`.
    #[test]
    fn integer_weights_obey_the_spec_error_bound_per_window() {
        let mut state = 0x1234_5678_9abc_def0u64;
        let mut next = || {
            // xorshift64*: deterministic test data only
            state ^= state >> 12;
            state ^= state << 25;
            state ^= state >> 27;
            (state.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
        };
        for q in [4u32, 8, 10, 12, 14] {
            for _window in 0..200 {
                let count = 1 + (next() * 30.0) as usize;
                let mut particles = [(0.0f64, 0.0f64, 0.0f64); 32];
                for p in particles.iter_mut().take(count) {
                    *p = (next() * 3.0 - 1.5, next() * 2.0 - 1.0, next() * 10.0 - 5.0);
                }
                let (mut sg, mut sgy, mut sw, mut swy) = (0.0, 0.0, 0.0, 0.0);
                for &(u, v, y) in &particles[..count] {
                    let g = libm::exp(-(u * u + v * v) / (2.0 * 2.0 * 2.0));
                    let w = crate::fixed_point::to_unsigned_fixed(g, q) as f64;
                    sg += g;
                    sgy += g * y;
                    sw += w;
                    swy += w * y;
                }
                let h = sgy / sg;
                let hq = swy / sw;
                let bound: f64 = 0.5 * particles[..count].iter().map(|p| (p.2 - h).abs()).sum::<f64>() / sw;
                assert!((hq - h).abs() <= bound * (1.0 + 1e-12) + 1e-12, "q={q}: {hq} vs {h}, bound {bound}");
            }
        }
    }

    #[test]
    fn weights_are_monotone_in_distance_and_peak_at_two_to_the_bits() {
        for bits in 1..=MAX_WEIGHT_BITS {
            assert_eq!(gaussian_weight(0.0, 2.0, bits), 1 << bits);
            let mut last = u32::MAX;
            for i in 0..=300 {
                let w = gaussian_weight(i as f64 * 0.01, 2.0, bits);
                assert!(w <= last);
                last = w;
            }
        }
        // Over the default window (|u| <= 1.5, |v| <= 1) the weights lie in [0.666, 1] (SPEC §6).
        let corner = libm::exp(-(1.5f64 * 1.5 + 1.0) / 8.0);
        assert!((corner - 0.666).abs() < 1e-3);
    }
}
