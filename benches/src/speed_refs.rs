//! Speed-only reference lines of the chart: two well-known ways to animate a water height field
//! that solve another problem than eq. (7) (no simulation frames, no accuracy against it), timed
//! at the same mesh size so that a reader can place the core's cost.
//!
//! - [`IntegerRipple`]: the classic integer ripple effect (two height buffers,
//!   `h' = (sum of the 4 neighbours) / 2 − h_prev`, damped by `h' −= h' / 32`), `i16`.
//! - [`FftOcean`]: a height-only FFT ocean after Tessendorf ("Simulating Ocean Water", 2001):
//!   a Phillips spectrum `h̃0(k)`, `h̃(k, t) = h̃0(k) e^{iωt} + conj(h̃0(−k)) e^{−iωt}` with
//!   `ω² = g|k|`, and one complex inverse 2D FFT (rustfft, `f32`) per frame.

use std::sync::Arc;

use rustfft::Fft;
// The chart times the SIMD planner. The unit tests check the spectrum, not the speed: with
// the scalar planner their build took 4 s instead of 100 s of a fresh clone's test build
// (the SIMD planner instantiates every butterfly for AVX, SSE and scalar in this crate).
#[cfg(not(test))]
use rustfft::FftPlanner as Planner;
#[cfg(test)]
use rustfft::FftPlannerScalar as Planner;
use rustfft::num_complex::Complex32;

/// The classic two-buffer integer ripple effect on an `n × n` grid of `i16` heights (edges held
/// at 0).
#[derive(Debug, Clone)]
pub struct IntegerRipple {
    n: usize,
    current: Vec<i16>,
    previous: Vec<i16>,
}

impl IntegerRipple {
    /// A still `n × n` tank (n >= 3).
    pub fn new(n: usize) -> Self {
        assert!(n >= 3, "the ripple needs an interior");
        IntegerRipple { n, current: vec![0; n * n], previous: vec![0; n * n] }
    }

    /// Raises cell `(x, z)` by `height` (a drop).
    pub fn drop_at(&mut self, x: usize, z: usize, height: i16) {
        let i = z * self.n + x;
        self.current[i] = self.current[i].saturating_add(height);
    }

    /// The current heights, row-major.
    pub fn heights(&self) -> &[i16] {
        &self.current
    }

    /// One frame: `h' = (N + S + E + W) / 2 − h_prev`, then `h' −= h' >> 5` (damping), for every
    /// interior cell; the result becomes the current buffer. Sums are formed in `i32` and
    /// saturated back to `i16`.
    pub fn step(&mut self) {
        let n = self.n;
        let (cur, prev) = (&self.current, &mut self.previous);
        for z in 1..n - 1 {
            let row = z * n;
            for x in 1..n - 1 {
                let i = row + x;
                let sum = cur[i - 1] as i32 + cur[i + 1] as i32 + cur[i - n] as i32 + cur[i + n] as i32;
                let mut h = (sum >> 1) - prev[i] as i32;
                h -= h >> 5;
                prev[i] = h.clamp(i16::MIN as i32, i16::MAX as i32) as i16;
            }
        }
        std::mem::swap(&mut self.current, &mut self.previous);
    }

    /// `Σ h²` over the grid (the test's energy measure).
    pub fn energy(&self) -> i64 {
        self.current.iter().map(|&h| h as i64 * h as i64).sum()
    }
}

/// A height-only FFT ocean on an `n × n` grid of a square patch (Tessendorf 2001, §3.4).
pub struct FftOcean {
    n: usize,
    /// `h̃0(k)` per wave vector, row-major in FFT order (`k = 2π · fftfreq · n / L`).
    h0: Vec<Complex32>,
    /// `conj(h̃0(−k))`.
    h0_minus_conj: Vec<Complex32>,
    /// `ω(k) = sqrt(g |k|)`, rad/s.
    omega: Vec<f32>,
    fft: Arc<dyn Fft<f32>>,
    /// The spectrum, then (in place) the heights.
    work: Vec<Complex32>,
    column: Vec<Complex32>,
    scratch: Vec<Complex32>,
}

impl std::fmt::Debug for FftOcean {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FftOcean").field("n", &self.n).finish_non_exhaustive()
    }
}

impl FftOcean {
    /// An `n × n` ocean over a `length` m patch with wind `wind_speed` m/s along x and the
    /// Phillips amplitude `amplitude`, its Gaussian draws from a SplitMix64 stream of `seed`.
    pub fn new(n: usize, length: f32, wind_speed: f32, amplitude: f32, seed: u64) -> Self {
        let g = 9.81f32;
        let big_l = wind_speed * wind_speed / g;
        let mut state = seed;
        let mut uniform = || {
            state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = state;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        };
        let wave = |i: usize| {
            let f = if i < n / 2 { i as f32 } else { i as f32 - n as f32 };
            2.0 * std::f32::consts::PI * f / length
        };
        let phillips = |kx: f32, kz: f32| {
            let k2 = kx * kx + kz * kz;
            if k2 == 0.0 {
                return 0.0;
            }
            let cos = kx / k2.sqrt();
            amplitude * (-1.0 / (k2 * big_l * big_l)).exp() / (k2 * k2) * cos * cos
        };
        let mut h0 = vec![Complex32::new(0.0, 0.0); n * n];
        let mut omega = vec![0.0f32; n * n];
        for z in 0..n {
            for x in 0..n {
                let (kx, kz) = (wave(x), wave(z));
                // Box–Muller: two independent standard normals.
                let (u1, u2) = (1.0 - uniform(), uniform());
                let r = (-2.0 * u1.ln()).sqrt();
                let (a, b) = (
                    (r * (std::f64::consts::TAU * u2).cos()) as f32,
                    (r * (std::f64::consts::TAU * u2).sin()) as f32,
                );
                let scale = (phillips(kx, kz) / 2.0).sqrt();
                h0[z * n + x] = Complex32::new(a * scale, b * scale);
                omega[z * n + x] = (g * (kx * kx + kz * kz).sqrt()).sqrt();
            }
        }
        let minus = |i: usize| (n - i) % n;
        let h0_minus_conj = (0..n * n).map(|i| h0[minus(i / n) * n + minus(i % n)].conj()).collect();
        let fft = Planner::new().plan_fft_inverse(n);
        let scratch = vec![Complex32::new(0.0, 0.0); fft.get_inplace_scratch_len()];
        FftOcean {
            n,
            h0,
            h0_minus_conj,
            omega,
            fft,
            work: vec![Complex32::new(0.0, 0.0); n * n],
            column: vec![Complex32::new(0.0, 0.0); n],
            scratch,
        }
    }

    /// One frame at time `t` s: the spectrum `h̃(k, t)` (one `sin_cos` per wave vector), then the
    /// inverse 2D FFT (n row transforms, n column transforms). The heights are the real parts of
    /// [`heights`](Self::heights); the spectrum is Hermitian, so the imaginary parts are
    /// rounding noise.
    pub fn frame(&mut self, t: f32) {
        for (((w, &a), &b), &om) in
            self.work.iter_mut().zip(&self.h0).zip(&self.h0_minus_conj).zip(&self.omega)
        {
            let (s, c) = (om * t).sin_cos();
            let e = Complex32::new(c, s);
            *w = a * e + b * e.conj();
        }
        let n = self.n;
        self.fft.process_with_scratch(&mut self.work, &mut self.scratch);
        for x in 0..n {
            for (z, v) in self.column.iter_mut().enumerate() {
                *v = self.work[z * n + x];
            }
            self.fft.process_with_scratch(&mut self.column, &mut self.scratch);
            for (z, v) in self.column.iter().enumerate() {
                self.work[z * n + x] = *v;
            }
        }
    }

    /// The field of the last [`frame`](Self::frame), row-major, complex (real part: height).
    pub fn heights(&self) -> &[Complex32] {
        &self.work
    }

    /// Bytes of the ocean's buffers (spectrum, ω, work, column, scratch), for the RAM column.
    pub fn buffer_bytes(&self) -> usize {
        let c = size_of::<Complex32>();
        (self.h0.len() + self.h0_minus_conj.len() + self.work.len() + self.column.len() + self.scratch.len())
            * c
            + self.omega.len() * size_of::<f32>()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_drop_spreads_symmetrically_and_the_damping_drains_it() {
        let mut r = IntegerRipple::new(65);
        r.drop_at(32, 32, 4000);
        let start = r.energy();
        for _ in 0..40 {
            r.step();
        }
        let h = r.heights();
        for d in 1..30 {
            let (e, w, n, s) =
                (h[32 * 65 + 32 + d], h[32 * 65 + 32 - d], h[(32 - d) * 65 + 32], h[(32 + d) * 65 + 32]);
            assert!(e == w && w == n && n == s, "not symmetric at distance {d}: {e} {w} {n} {s}");
        }
        assert!(h[32 * 65 + 52] != 0, "the wave has travelled 20 cells in 40 frames");
        for _ in 0..400 {
            r.step();
        }
        assert!(r.energy() < start / 100, "damping: {} of {start}", r.energy());
    }

    #[test]
    fn the_ocean_spectrum_is_hermitian_so_the_heights_are_real() {
        let mut ocean = FftOcean::new(64, 100.0, 20.0, 1e-3, 7);
        for t in [0.0f32, 1.3, 7.9] {
            ocean.frame(t);
            let (mut re, mut im) = (0.0f32, 0.0f32);
            for v in ocean.heights() {
                re = re.max(v.re.abs());
                im = im.max(v.im.abs());
            }
            assert!(re > 0.0, "a flat ocean at t = {t}");
            assert!(im <= 1e-4 * re, "t = {t}: imaginary {im} against real {re}");
        }
    }
}
