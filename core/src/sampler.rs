//! Slice sampling, eq. (5) and (6), in exact integers (SPEC §5).
//!
//! Frame of slice κ at clock τ: `s = floor((τ + F · N(τ, κ)) · A + ½)`, then clamped to
//! `[0, S − 1]` or wrapped mod S. With τ in Q16, F in Q14 and the doubled noise sample in
//! Q31, the sum `τ + F·N` is exact in Q45 (`i64`), and the product with A (Q16) exact in Q61
//! (`i128`); the only rounding is the one eq. (5) asks for. So `|s − τA| <= F·A·max|N| + ½`
//! holds exactly, and the same table, clock and settings give the same frame on every target.

use crate::blob::FramePolicy;
use crate::noise::NoiseLookup;

/// The per-animation sampling parameters in fixed point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SliceSampler {
    /// F in Q2.14 (0..=16384).
    pub fluctuation_q14: u16,
    /// A in frames per noise row, Q16.16.
    pub speed_q16: u32,
    /// Clamp or wrap at the ends of the frame range.
    pub policy: FramePolicy,
    /// Stored frames S (>= 1).
    pub frames: u32,
}

impl SliceSampler {
    /// The unclamped frame `floor((τ + F·N(τ, κ)) · A + ½)` for doubled slice index `kappa2`.
    #[inline]
    pub fn raw_frame(&self, noise: &NoiseLookup<'_>, tau_q16: u32, kappa2: u32) -> i64 {
        // The doubled sample is 2·(N·2^14)·2^16 = N·2^31, so F_q14 times it is F·N·2^45,
        // and τ_q16 << 29 is τ·2^45: the sum is exact (|.| < 2^62).
        let offset_q45 = self.fluctuation_q14 as i64 * noise.sample_doubled_q31(tau_q16, kappa2);
        let t_q45 = ((tau_q16 as i64) << 29) + offset_q45;
        let s_q61 = t_q45 as i128 * self.speed_q16 as i128;
        ((s_q61 + (1i128 << 60)) >> 61) as i64
    }

    /// The frame shown by doubled slice index `kappa2` at clock `tau_q16` after the policy.
    #[inline]
    pub fn frame(&self, noise: &NoiseLookup<'_>, tau_q16: u32, kappa2: u32) -> u32 {
        let s = self.raw_frame(noise, tau_q16, kappa2);
        let last = self.frames.max(1) as i64 - 1;
        match self.policy {
            FramePolicy::Clamp => s.clamp(0, last) as u32,
            FramePolicy::Wrap => s.rem_euclid(last + 1) as u32,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use zerocopy::FromBytes;
    use zerocopy::little_endian::I16;

    #[test]
    fn offset_bound_holds_exactly_and_rounding_ties_go_up() {
        let mut bytes = [0u8; 2 * 4 * 8];
        let pattern = [16384i16, -16384, 9000, -3, 0, 12345, -16000, 7];
        for i in 0..32 {
            let v = pattern[i % 8].wrapping_mul(if i % 3 == 0 { -1 } else { 1 });
            bytes[2 * i..2 * i + 2].copy_from_slice(&v.to_le_bytes());
        }
        let values = <[I16]>::ref_from_bytes(&bytes).unwrap();
        let noise = NoiseLookup::new(values, 4, 8).unwrap();
        let max_abs = noise.max_abs_q14() as f64 / 16384.0;
        for (f, a) in [(0u16, 65536u32), (4915, 400 << 16), (16384, 3 << 15), (8192, 12345)] {
            let sampler = SliceSampler {
                fluctuation_q14: f,
                speed_q16: a,
                policy: FramePolicy::Clamp,
                frames: u32::MAX,
            };
            for tau in (0..(9u32 << 16)).step_by(977) {
                for kappa2 in 0..16 {
                    let s = sampler.raw_frame(&noise, tau, kappa2) as f64;
                    let ta = tau as f64 / 65536.0 * a as f64 / 65536.0;
                    let bound = f as f64 / 16384.0 * a as f64 / 65536.0 * max_abs + 0.5;
                    assert!((s - ta).abs() <= bound, "s={s} tau*A={ta} bound={bound}");
                }
            }
        }
        // F = 0, A = 1: τ = 2.5 rounds up to 3 (ties go up), τ = 2.4999… rounds to 2.
        let sampler =
            SliceSampler { fluctuation_q14: 0, speed_q16: 1 << 16, policy: FramePolicy::Clamp, frames: 100 };
        assert_eq!(sampler.frame(&noise, (2 << 16) + (1 << 15), 0), 3);
        assert_eq!(sampler.frame(&noise, (2 << 16) + (1 << 15) - 1, 0), 2);
    }

    #[test]
    fn policies_clamp_and_wrap_at_the_frame_range() {
        let bytes = [0u8; 2];
        let values = <[I16]>::ref_from_bytes(&bytes).unwrap();
        let noise = NoiseLookup::new(values, 1, 1).unwrap();
        let clamp =
            SliceSampler { fluctuation_q14: 0, speed_q16: 1 << 16, policy: FramePolicy::Clamp, frames: 10 };
        let wrap = SliceSampler { policy: FramePolicy::Wrap, ..clamp };
        assert_eq!(clamp.frame(&noise, 13 << 16, 0), 9);
        assert_eq!(wrap.frame(&noise, 13 << 16, 0), 3);
        assert_eq!(wrap.frame(&noise, 10 << 16, 0), 0);
    }
}
