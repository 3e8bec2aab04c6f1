//! SplitMix64 (Steele, Lea & Flood 2014; Vigna's `splitmix64.c`), the one generator of the
//! project, exactly as SPEC §4 pins it: the baker's white noise and the simulator's random
//! piston stroke both draw from it, so a seed means the same stream everywhere.

/// The SplitMix64 generator. Integer-only and `const`-constructible; [`SplitMix64::next_uniform`]
/// is the one float step, for bake-time use on the host.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// The golden-ratio increment `0x9E3779B97F4A7C15`.
    pub const INCREMENT: u64 = 0x9E37_79B9_7F4A_7C15;

    /// A generator whose state is the seed (the first output already adds the increment).
    #[must_use]
    pub const fn new(seed: u64) -> Self {
        SplitMix64 { state: seed }
    }

    /// The next 64-bit output.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(Self::INCREMENT);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// The next uniform in `[0, 1)`: the top 53 bits times `2^−53` (exact in f64).
    pub fn next_uniform(&mut self) -> f64 {
        // 2^-53 as a literal: the product of a 53-bit integer and a power of two is exact.
        (self.next_u64() >> 11) as f64 * (1.0 / 9_007_199_254_740_992.0)
    }
}

/// `rand_core`'s generator interface, so code written against [`rand_core::Rng`] (such as the
/// [artificial splashes](crate::splashes)) draws the same SplitMix64 stream. SplitMix64 cannot
/// fail, hence `Infallible`; `next_u32` keeps the high half of a 64-bit output (its better bits).
impl rand_core::TryRng for SplitMix64 {
    type Error = core::convert::Infallible;

    fn try_next_u32(&mut self) -> Result<u32, Self::Error> {
        Ok((SplitMix64::next_u64(self) >> 32) as u32)
    }

    fn try_next_u64(&mut self) -> Result<u64, Self::Error> {
        Ok(SplitMix64::next_u64(self))
    }

    fn try_fill_bytes(&mut self, dst: &mut [u8]) -> Result<(), Self::Error> {
        rand_core::utils::fill_bytes_via_next_word(dst, || Ok(SplitMix64::next_u64(self)))
    }
}

#[cfg(test)]
mod tests {
    use super::SplitMix64;

    /// The first outputs for seed 0 of Vigna's reference `splitmix64.c`.
    #[test]
    fn matches_the_reference_stream() {
        let mut g = SplitMix64::new(0);
        assert_eq!(g.next_u64(), 0xE220_A839_7B1D_CDAF);
        assert_eq!(g.next_u64(), 0x6E78_9E6A_A1B9_65F4);
        assert_eq!(g.next_u64(), 0x06C4_5D18_8009_454F);
    }

    /// Through `rand_core::Rng` the stream is the same: `next_u64` is the inherent step,
    /// `next_u32` its high half, `fill_bytes` its little-endian bytes.
    #[test]
    fn rand_core_interface_draws_the_same_stream() {
        use rand_core::Rng;
        let mut g = SplitMix64::new(0);
        assert_eq!(Rng::next_u64(&mut g), 0xE220_A839_7B1D_CDAF);
        assert_eq!(Rng::next_u32(&mut g), 0x6E78_9E6A);
        let mut bytes = [0u8; 10];
        g.fill_bytes(&mut bytes);
        assert_eq!(bytes[..8], 0x06C4_5D18_8009_454Fu64.to_le_bytes());
    }
}
