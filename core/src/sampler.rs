//! Slice sampling, eq. (5) and (6), in exact integers (SPEC §5).
//!
//! Frame of slice κ at clock τ: `s = floor((τ + F · N(τ, κ)) · A + ½)`, then clamped to
//! `[0, S − 1]` or wrapped mod S. With τ in Q16, F in Q14 and the doubled noise sample in
//! Q31, the sum `τ + F·N` is exact in Q45 (`i64`), and the product with A (Q16) exact in Q61
//! (`i128`); the only rounding is the one eq. (5) asks for. So `|s − τA| <= F·A·max|N| + ½`
//! holds exactly, and the same table, clock and settings give the same frame on every target.

use crate::blob::FramePolicy;
use crate::fixed_point::Q14_ONE;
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
        self.policy_frame(self.raw_frame(noise, tau_q16, kappa2))
    }

    /// An unclamped frame `s` after the policy: clamped to or wrapped into `0..S`.
    #[inline(always)]
    fn policy_frame(&self, s: i64) -> u32 {
        let frames = self.frames.max(1);
        match self.policy {
            FramePolicy::Clamp => s.clamp(0, frames as i64 - 1) as u32,
            // A 32-bit remainder where `s` fits one (every frame at clocks below 2^16 / A noise
            // rows); the same value as the 64-bit one.
            FramePolicy::Wrap => match u32::try_from(s) {
                Ok(s) => s % frames,
                Err(_) => s.rem_euclid(frames as i64) as u32,
            },
        }
    }

    /// Every line's frame at clock `tau_q16` (the per-frame path of
    /// [`Surge::set_clock`](crate::Surge::set_clock)): `lines[k] = [frame(2k), frame(2k + 1)]`
    /// for the K slices of `noise`, except that the inserted line after the last real slice,
    /// which no window holds, takes the real slice's frame. The same frames as
    /// [`frame`](Self::frame) for every input (tested), in fewer instructions:
    ///
    /// - the clock's two noise rows are found once, and with `F <= 1` the offset `F · N(τ, κ)`
    ///   (Q45) of a real slice is `2 o_k` with `o_k = F · (N(i, k) · (1 − f) + N(i + 1, k) · f)`
    ///   (one 32 × 32-bit product on the Cortex-M4), and that of the inserted slice after it
    ///   `o_k + o_{k+1}`, the exact mean;
    /// - the Q61 product `t · A` of [`raw_frame`](Self::raw_frame) is formed from two
    ///   32 × 32-bit products, `t = t_hi · 2^32 + t_lo`: `floor((t · A + 2^60) / 2^61) =
    ///   floor((t_hi · A + 2^28 + floor(t_lo · A / 2^32)) / 2^29)` (nested floors), with no
    ///   128-bit multiply.
    ///
    /// An `F` above 1 (which no animator accepts) takes the general [`frame`](Self::frame).
    pub fn frames_into<const K: usize>(
        &self,
        noise: &NoiseLookup<'_>,
        tau_q16: u32,
        lines: &mut [[u16; 2]; K],
    ) {
        let f = self.fluctuation_q14 as i64;
        let rows = noise.rows_at::<K>(tau_q16 >> 16);
        let (Some((n0, n1)), true) = (rows, f <= Q14_ONE as i64) else {
            for (k, pair) in lines.iter_mut().enumerate() {
                let kappa2 = 2 * k as u32;
                pair[0] = self.frame(noise, tau_q16, kappa2) as u16;
                pair[1] = if k + 1 < K { self.frame(noise, tau_q16, kappa2 + 1) as u16 } else { pair[0] };
            }
            return;
        };
        let frac = (tau_q16 & 0xFFFF) as i32;
        // `o_k = F · g_k` with `g_k = N(i, k) · 2^16 + (N(i + 1, k) − N(i, k)) · f`, the Q30
        // noise between the two rows (|g_k| <= 2^30; the wrapping steps give it exactly).
        let offset = |k: usize| -> i64 {
            let (a, b) = (n0.get(k).map_or(0, |v| v.get()) as i32, n1.get(k).map_or(0, |v| v.get()) as i32);
            let g = (a << 16).wrapping_add((b - a).wrapping_mul(frac));
            f * g as i64
        };
        let base = (tau_q16 as i64) << 29;
        let speed = self.speed_q16 as u64;
        // floor((t · A + 2^60) / 2^61) for t in Q45 (see above), then the policy.
        let frame = |t: i64| -> u16 {
            let (hi, lo) = ((t >> 32) as i32 as i64, t as u32 as u64);
            let s = (hi * speed as i64 + (1 << 28) + ((lo * speed) >> 32) as i64) >> 29;
            self.policy_frame(s) as u16
        };
        let mut o = offset(0);
        for (k, pair) in lines.iter_mut().enumerate() {
            pair[0] = frame(base + 2 * o);
            if k + 1 < K {
                let next = offset(k + 1);
                pair[1] = frame(base + o + next);
                o = next;
            } else {
                pair[1] = pair[0];
            }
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
    fn every_line_frame_of_the_per_frame_path_equals_the_general_frame() {
        // `frames_into` (the per-frame path) against `frame` (the Q61 definition) for every
        // line, at clocks over the whole Q16.16 range (the Q45 sum's high word of every sign),
        // speeds up to 2^32 − 1 and fluctuations up to and past 1, noise at its extremes.
        const K: usize = 8;
        let mut bytes = [0u8; 2 * 3 * K];
        let pattern = [16384i16, -16384, 9000, -3, 0, 12345, -16000, 7, 16383, -16384, 1, -1];
        for i in 0..3 * K {
            bytes[2 * i..2 * i + 2].copy_from_slice(&pattern[(5 * i) % pattern.len()].to_le_bytes());
        }
        let values = <[I16]>::ref_from_bytes(&bytes).unwrap();
        let noise = NoiseLookup::new(values, 3, K as u16).unwrap();
        let mut x = 0x9E37_79B9_7F4A_7C15u64;
        let mut next = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        let speeds = [1u32, 1 << 16, 400 << 16, 256 << 16, u32::MAX, (1 << 31) + 12_345];
        let fluctuations = [0u16, 1, 4915, 16_383, 16_384, 16_385, u16::MAX];
        for i in 0..40_000 {
            let tau = match i % 4 {
                0 => next() as u32,
                1 => (next() % (8 << 16)) as u32,
                2 => u32::MAX - (next() % 65_536) as u32,
                _ => (next() % 4) as u32,
            };
            let sampler = SliceSampler {
                fluctuation_q14: fluctuations[i % fluctuations.len()],
                speed_q16: if i % 3 == 0 { next() as u32 } else { speeds[(i / 3) % speeds.len()] },
                policy: if i % 2 == 0 { FramePolicy::Clamp } else { FramePolicy::Wrap },
                frames: [1u32, 2, 100, 65_535][(i / 7) % 4],
            };
            let mut lines = [[0u16; 2]; K];
            sampler.frames_into(&noise, tau, &mut lines);
            for (k, pair) in lines.iter().enumerate() {
                let kappa2 = 2 * k as u32;
                assert_eq!(
                    pair[0] as u32,
                    sampler.frame(&noise, tau, kappa2),
                    "{sampler:?}, tau {tau}, line {kappa2}"
                );
                let inserted =
                    if k + 1 < K { sampler.frame(&noise, tau, kappa2 + 1) } else { pair[0] as u32 };
                assert_eq!(pair[1] as u32, inserted, "{sampler:?}, tau {tau}, line {}", kappa2 + 1);
            }
        }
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
