//! The fBm noise table of SPEC §4, in float64.
//!
//! The table `N(i, k)` has `T` rows (time, in noise rows) and `K` columns (slices), is periodic
//! in both axes, and is made by Fourier filtering of pinned white noise:
//!
//! ```text
//! N = P(Re IFFT2(a(f) · mask(f) · FFT2(w)))      a(f) = f^(−γ/2), a(0) = 0
//! f = sqrt(fp² + fq²)  (cycles per sample; fp = fftfreq(T), fq = fftfreq(K))
//! P(x) = x / max|x|   (peak normalisation: mean stays 0, max|N| = 1 exactly)
//! ```
//!
//! The 2D power spectrum of `N` is then `∝ f^−γ`; the default `γ = β` follows the paper's
//! "power spectrum inversely proportional to f^β" (SPEC §4). The optional mask is a sharp
//! radial low- or high-pass at `fc = c / K` cycles per sample.
//!
//! Determinism: the white noise is SplitMix64 plus Box–Muller exactly as SPEC §4 pins it,
//! evaluated with the pure-Rust `libm` (not the platform's maths library), and the FFT uses
//! rustfft's scalar planner (the default planner picks AVX/SSE code at run time, whose last
//! bits may differ from machine to machine). The same seed therefore gives the same table,
//! bit for bit, on every host.
//!
//! ```
//! use waveslice_bake::fbm::{synthesize, NoiseParams, NoiseFilter};
//! let params = NoiseParams { rows: 16, slices: 256, beta: 2.0, gamma: None, cutoff: 128.0,
//!                            filter: NoiseFilter::LowPass, seed: 7 };
//! let table = synthesize(&params).unwrap();
//! let peak = table.values.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
//! assert_eq!(peak, 1.0);
//! assert!(table.monotonicity(0.3).monotone);
//! ```

use std::fmt;
use std::io::{self, BufWriter, Write};
use std::path::Path;

use rustfft::num_complex::Complex;
use rustfft::{FftDirection, FftPlannerScalar};
pub use waveslice_core::rng::SplitMix64;

/// Smallest accepted table side: a periodic axis of one sample has no frequencies but DC,
/// which `a(0) = 0` removes, so nothing would be left.
pub const MIN_SIDE: usize = 2;

/// Largest accepted number of table entries `T · K` (2^26, 1 GiB of complex f64 work space);
/// the paper uses 16 × 256 = 4096.
pub const MAX_ENTRIES: usize = 1 << 26;

/// Accepted range of the spectral exponents β and γ (closed). 0 is white noise; beyond 6 the
/// table is a smooth bump dominated by the lowest frequency and nothing is gained.
pub const EXPONENT_RANGE: (f64, f64) = (0.0, 6.0);

/// The radial pass filter of SPEC §4 (sharp mask at `fc = c / K` cycles per sample): the
/// core's [`NoiseFilter`], which the blob header records, so the table and its metadata agree.
pub use waveslice_core::blob::NoiseFilter;

/// Parameters of the fBm table (SPEC §4). Defaults: the paper's surging wave (Table 4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NoiseParams {
    /// Rows `T` (the time axis, in noise rows). Default 16; range `2 ..`, `T · K ≤ 2^26`.
    pub rows: usize,
    /// Columns `K` (one per real slice). Default 256; range `2 ..`, `T · K ≤ 2^26`.
    pub slices: usize,
    /// The paper's β (noise correlation; 0 is white noise). Default 2.0; range `[0, 6]`.
    pub beta: f64,
    /// Exponent γ of the 2D power spectrum `∝ f^−γ`. `None` (default) means `γ = β`;
    /// Peitgen & Saupe's 1D convention would be `Some(β + 1)`. Range `[0, 6]`.
    pub gamma: Option<f64>,
    /// Cut-off `c`, so that `fc = c / K` cycles per sample. Default 128; range `(0, ∞)`.
    /// Ignored by [`NoiseFilter::None`] but still validated.
    pub cutoff: f64,
    /// The pass filter. Default [`NoiseFilter::LowPass`].
    pub filter: NoiseFilter,
    /// Seed of the pinned white noise (SPEC §4). Default 0.
    pub seed: u64,
}

impl Default for NoiseParams {
    fn default() -> Self {
        NoiseParams {
            rows: 16,
            slices: 256,
            beta: 2.0,
            gamma: None,
            cutoff: 128.0,
            filter: NoiseFilter::LowPass,
            seed: 0,
        }
    }
}

impl NoiseParams {
    /// The spectral exponent actually used: γ if given, else β.
    pub fn effective_gamma(&self) -> f64 {
        self.gamma.unwrap_or(self.beta)
    }

    /// Checks every field against its documented range; the error names the field.
    pub fn validate(&self) -> Result<(), NoiseError> {
        if self.rows < MIN_SIDE {
            return Err(NoiseError::Rows { got: self.rows });
        }
        if self.slices < MIN_SIDE {
            return Err(NoiseError::Slices { got: self.slices });
        }
        match self.rows.checked_mul(self.slices) {
            Some(entries) if entries <= MAX_ENTRIES => {}
            _ => {
                return Err(NoiseError::TooLarge { rows: self.rows, slices: self.slices });
            }
        }
        let in_range = |v: f64| v >= EXPONENT_RANGE.0 && v <= EXPONENT_RANGE.1; // false for NaN
        if !in_range(self.beta) {
            return Err(NoiseError::Beta { got: self.beta });
        }
        if let Some(gamma) = self.gamma
            && !in_range(gamma)
        {
            return Err(NoiseError::Gamma { got: gamma });
        }
        if self.cutoff.is_nan() || self.cutoff <= 0.0 {
            return Err(NoiseError::Cutoff { got: self.cutoff });
        }
        Ok(())
    }
}

/// Why a table could not be made. Each variant names the field and its allowed range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NoiseError {
    /// `rows` (T) below 2.
    Rows {
        /// The rejected value.
        got: usize,
    },
    /// `slices` (K) below 2.
    Slices {
        /// The rejected value.
        got: usize,
    },
    /// `T · K` above [`MAX_ENTRIES`] (or overflowing `usize`).
    TooLarge {
        /// The requested rows.
        rows: usize,
        /// The requested slices.
        slices: usize,
    },
    /// β NaN or outside `[0, 6]`.
    Beta {
        /// The rejected value.
        got: f64,
    },
    /// γ NaN or outside `[0, 6]`.
    Gamma {
        /// The rejected value.
        got: f64,
    },
    /// Cut-off `c` not a number > 0.
    Cutoff {
        /// The rejected value.
        got: f64,
    },
    /// The mask keeps no frequency other than DC (which `a(0) = 0` removes anyway), so the
    /// table would be all zeros and could not be peak-normalised.
    FilterRemovesEverything {
        /// The filter.
        filter: NoiseFilter,
        /// The cut-off `c`.
        cutoff: f64,
        /// `fc = c / K` in cycles per sample.
        cutoff_frequency: f64,
        /// The highest radial frequency of the grid, `sqrt(fp_max² + fq_max²)`.
        max_frequency: f64,
    },
}

impl fmt::Display for NoiseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            NoiseError::Rows { got } => {
                write!(f, "noise rows T = {got} is out of range: need T ≥ {MIN_SIDE}")
            }
            NoiseError::Slices { got } => {
                write!(f, "noise slices K = {got} is out of range: need K ≥ {MIN_SIDE}")
            }
            NoiseError::TooLarge { rows, slices } => {
                write!(f, "noise table {rows} × {slices} is too large: need rows · slices ≤ {MAX_ENTRIES}")
            }
            NoiseError::Beta { got } => write!(
                f,
                "noise beta = {got} is out of range: need {} ≤ beta ≤ {}",
                EXPONENT_RANGE.0, EXPONENT_RANGE.1
            ),
            NoiseError::Gamma { got } => write!(
                f,
                "noise gamma = {got} is out of range: need {} ≤ gamma ≤ {}",
                EXPONENT_RANGE.0, EXPONENT_RANGE.1
            ),
            NoiseError::Cutoff { got } => {
                write!(f, "noise cutoff c = {got} is out of range: need c > 0")
            }
            NoiseError::FilterRemovesEverything { filter, cutoff, cutoff_frequency, max_frequency } => {
                write!(
                    f,
                    "noise filter {filter} with cutoff c = {cutoff} (fc = {cutoff_frequency} cycles/sample) \
                 removes every frequency of the table (nonzero frequencies lie in \
                 (0, {max_frequency}]): choose another cutoff"
                )
            }
        }
    }
}

impl std::error::Error for NoiseError {}

/// `rows · slices` independent standard normals, row-major, exactly as SPEC §4 pins them:
/// SplitMix64 from `seed`; per pair two uniforms `u_a, u_b`; `u1 = 1 − u_a ∈ (0, 1]`,
/// `u2 = u_b`, `r = sqrt(−2 ln u1)`; the pair is `(r cos 2πu2, r sin 2πu2)` in that order.
/// If `rows · slices` is odd, the sine of the last pair is dropped.
///
/// # Panics
/// If `rows · slices` overflows `usize` ([`synthesize`] rejects such sizes first).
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

/// numpy's `fftfreq(n)[index]`: the signed frequency of DFT bin `index` of an `n`-point
/// transform, in cycles per sample, in `[−½, ½)`.
pub fn fft_frequency(n: usize, index: usize) -> f64 {
    let signed = if index < n.div_ceil(2) { index as f64 } else { index as f64 - n as f64 };
    signed / n as f64
}

/// Radial frequency `f = sqrt(fp² + fq²)` of 2D bin `(p, q)` of a `rows × slices` grid.
pub fn radial_frequency(rows: usize, slices: usize, p: usize, q: usize) -> f64 {
    libm::hypot(fft_frequency(rows, p), fft_frequency(slices, q))
}

/// Whether the mask keeps bin `(p, q)`. Compared as `(P·K)² + (Q·T)² ≤ (c·T)²` with
/// `P, Q` the signed integer bin indices (multiply `f² ≤ (c/K)²` by `T²K²`): the left side is
/// an exact integer, so a bin exactly on the cut-off (e.g. `f = 0.5` for `c = 128, K = 256`)
/// is classified exactly, not by the rounding of a square root.
fn mask_keeps(filter: NoiseFilter, cutoff: f64, rows: usize, slices: usize, p: usize, q: usize) -> bool {
    let signed =
        |n: usize, i: usize| -> f64 { if i < n.div_ceil(2) { i as f64 } else { i as f64 - n as f64 } };
    let lhs = (signed(rows, p) * slices as f64).powi(2) + (signed(slices, q) * rows as f64).powi(2);
    let rhs = (cutoff * rows as f64).powi(2);
    match filter {
        NoiseFilter::None => true,
        NoiseFilter::LowPass => lhs <= rhs,
        NoiseFilter::HighPass => lhs > rhs,
    }
}

/// The spectral weight `a(f) · mask(f)` of SPEC §4 for every bin of the grid, row-major.
fn spectral_weights(params: &NoiseParams, gamma: f64) -> Vec<f64> {
    let (rows, slices) = (params.rows, params.slices);
    let mut weights = Vec::with_capacity(rows * slices);
    for p in 0..rows {
        for q in 0..slices {
            let weight = if p == 0 && q == 0 {
                0.0 // a(0) = 0: the table has zero mean
            } else if mask_keeps(params.filter, params.cutoff, rows, slices, p, q) {
                libm::pow(radial_frequency(rows, slices, p, q), -gamma / 2.0)
            } else {
                0.0
            };
            weights.push(weight);
        }
    }
    weights
}

/// In-place 2D DFT of a row-major `rows × slices` grid: every row (length `slices`), then
/// every column (length `rows`). Unnormalised in both directions, like rustfft.
fn fft2_in_place(data: &mut [Complex<f64>], rows: usize, slices: usize, direction: FftDirection) {
    let mut planner = FftPlannerScalar::<f64>::new();
    let row_fft = planner.plan_fft(slices, direction);
    // The buffer length is a multiple of `slices`, so rustfft transforms each row in turn.
    row_fft.process(data);
    let column_fft = planner.plan_fft(rows, direction);
    let mut column = vec![Complex::new(0.0, 0.0); rows];
    for q in 0..slices {
        for (p, value) in column.iter_mut().enumerate() {
            *value = data[p * slices + q];
        }
        column_fft.process(&mut column);
        for (p, value) in column.iter().enumerate() {
            data[p * slices + q] = *value;
        }
    }
}

/// Forward 2D DFT (unnormalised) of a real row-major `rows × slices` grid.
///
/// # Panics
/// If `values.len() != rows · slices`.
pub fn fft2(values: &[f64], rows: usize, slices: usize) -> Vec<Complex<f64>> {
    assert_eq!(values.len(), rows * slices, "fft2: grid size mismatch");
    let mut data: Vec<Complex<f64>> = values.iter().map(|&v| Complex::new(v, 0.0)).collect();
    fft2_in_place(&mut data, rows, slices, FftDirection::Forward);
    data
}

/// The fBm table of SPEC §4 (see the module docs for the formula).
///
/// Errors: any field out of range ([`NoiseParams::validate`]), or a mask that keeps nothing
/// ([`NoiseError::FilterRemovesEverything`]).
pub fn synthesize(params: &NoiseParams) -> Result<NoiseTable, NoiseError> {
    params.validate()?;
    let (rows, slices) = (params.rows, params.slices);
    let weights = spectral_weights(params, params.effective_gamma());
    let removes_everything = || {
        let max_frequency =
            libm::hypot(fft_frequency(rows, rows / 2).abs(), fft_frequency(slices, slices / 2).abs());
        NoiseError::FilterRemovesEverything {
            filter: params.filter,
            cutoff: params.cutoff,
            cutoff_frequency: params.cutoff / slices as f64,
            max_frequency,
        }
    };
    if weights.iter().all(|&w| w == 0.0) {
        return Err(removes_everything());
    }

    let noise = white_noise(params.seed, rows, slices);
    let mut spectrum = fft2(&noise, rows, slices);
    for (value, &weight) in spectrum.iter_mut().zip(&weights) {
        *value *= weight;
    }
    fft2_in_place(&mut spectrum, rows, slices, FftDirection::Inverse);
    // The weights are even in (p, q) → (−p, −q), so the inverse is real up to rounding: take Re.
    let scale = 1.0 / (rows * slices) as f64;
    let mut values: Vec<f64> = spectrum.iter().map(|c| c.re * scale).collect();

    let peak = values.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    if peak == 0.0 || !peak.is_finite() {
        return Err(removes_everything());
    }
    // P(x) = x / max|x|: the peak entry becomes ±1 exactly (x/x = 1 in IEEE arithmetic).
    for value in &mut values {
        *value /= peak;
    }
    Ok(NoiseTable { rows, slices, values })
}

/// A periodic `T × K` noise table, row-major (`values[i * slices + k] = N(i, k)`).
/// Made by [`synthesize`] it has `max|N| = 1` exactly and zero mean up to rounding.
#[derive(Debug, Clone, PartialEq)]
pub struct NoiseTable {
    /// Rows `T` (time axis, noise rows).
    pub rows: usize,
    /// Columns `K` (slices).
    pub slices: usize,
    /// `N(i, k)` row-major, `rows · slices` entries, dimensionless.
    pub values: Vec<f64>,
}

/// How the fluctuation `F` relates to one table (SPEC §5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Monotonicity {
    /// [`NoiseTable::max_drop`] of the table.
    pub max_drop: f64,
    /// `F · max_drop ≤ 1`: no slice line's frame ever decreases as τ grows.
    pub monotone: bool,
    /// Constraint (6), `F · max|N| ≤ 1`: the offset stays within one noise row.
    pub within_constraint6: bool,
}

impl NoiseTable {
    /// `N(row mod T, slice mod K)`: the table is periodic in both axes.
    pub fn at(&self, row: usize, slice: usize) -> f64 {
        self.values[(row % self.rows) * self.slices + slice % self.slices]
    }

    /// `N(i, k0 + fraction)` for integer row `i`: linear between slices `k0` and `k0 + 1`
    /// (mod K). [`Self::bilinear`] and [`Self::max_drop`] share this, so the slope that
    /// `max_drop` predicts is the slope the lookup has.
    fn along_slices(&self, row: usize, k0: usize, fraction: f64) -> f64 {
        let left = self.at(row, k0);
        let right = self.at(row, k0 + 1);
        left + fraction * (right - left)
    }

    /// Splits a periodic coordinate into `(integer cell in 0..period, fraction in [0, 1))`.
    fn split_periodic(coordinate: f64, period: usize) -> (usize, f64) {
        let wrapped = coordinate.rem_euclid(period as f64);
        let cell = wrapped.floor();
        let fraction = wrapped - cell;
        // rem_euclid of a tiny negative number can round up to `period` itself.
        let cell = (cell as usize) % period;
        (cell, fraction)
    }

    /// Bilinear lookup `N(τ, κ)`, periodic in τ (mod T) and κ (mod K) (SPEC §5).
    /// `tau` in noise rows, `kappa` in slices; both must be finite.
    pub fn bilinear(&self, tau: f64, kappa: f64) -> f64 {
        let (i0, ft) = Self::split_periodic(tau, self.rows);
        let (k0, fk) = Self::split_periodic(kappa, self.slices);
        let upper = self.along_slices(i0, k0, fk);
        let lower = self.along_slices(i0 + 1, k0, fk);
        upper + ft * (lower - upper)
    }

    /// Largest drop `N(i, κ) − N(i + 1, κ)` over every row `i` (including the wrap `T−1 → 0`)
    /// and every slice position a slice line samples: the real slices `κ = k` (`0 ≤ k < K`) and
    /// the inserted ones `κ = k + ½` (`0 ≤ k < K − 1`; no line lies at `K − ½`, Fig. 7).
    /// Along τ the bilinear lookup is linear within a row, so `τ + F·N(τ, κ)` has slope
    /// `1 − F·drop` there: the frames of all lines are monotone iff `F · max_drop ≤ 1`
    /// (SPEC §5). Without inserted slices the real-slice drops alone would do; this value is
    /// then a safe upper bound.
    pub fn max_drop(&self) -> f64 {
        let mut worst = f64::NEG_INFINITY;
        for i in 0..self.rows {
            for k in 0..self.slices {
                worst = worst.max(self.at(i, k) - self.at(i + 1, k));
                if k + 1 < self.slices {
                    let inserted_drop = self.along_slices(i, k, 0.5) - self.along_slices(i + 1, k, 0.5);
                    worst = worst.max(inserted_drop);
                }
            }
        }
        worst
    }

    /// `max|N|` (1 for a table from [`synthesize`]).
    pub fn peak(&self) -> f64 {
        self.values.iter().fold(0.0_f64, |m, v| m.max(v.abs()))
    }

    /// Checks the fluctuation `F` (≥ 0) against this table (SPEC §5: say which holds).
    pub fn monotonicity(&self, fluctuation: f64) -> Monotonicity {
        let max_drop = self.max_drop();
        Monotonicity {
            max_drop,
            monotone: fluctuation * max_drop <= 1.0,
            within_constraint6: fluctuation * self.peak() <= 1.0,
        }
    }
}

/// Writes the table as CSV: `T` lines of `K` comma-separated values, each printed with
/// Rust's shortest round-trip form (`{:?}`), so parsing gives back the same bits.
pub fn write_csv(table: &NoiseTable, path: impl AsRef<Path>) -> io::Result<()> {
    let mut out = BufWriter::new(std::fs::File::create(path)?);
    for row in table.values.chunks(table.slices) {
        for (k, value) in row.iter().enumerate() {
            if k > 0 {
                out.write_all(b",")?;
            }
            write!(out, "{value:?}")?;
        }
        out.write_all(b"\n")?;
    }
    out.flush()
}

/// Least-squares slope of `ln |FFT2 N|²` against `ln f` over every bin with
/// `2 / min(T, K) ≤ f ≤ 0.45` (SPEC §9). For a table from [`synthesize`] with no bin of that
/// band masked out, the expectation is `−γ`. Returns NaN if fewer than two bins qualify.
pub fn spectrum_slope(table: &NoiseTable) -> f64 {
    let low = 2.0 / table.rows.min(table.slices) as f64;
    spectrum_slope_between(table, low, 0.45)
}

/// [`spectrum_slope`] over the closed band `low ≤ f ≤ high` (cycles per sample).
pub fn spectrum_slope_between(table: &NoiseTable, low: f64, high: f64) -> f64 {
    let spectrum = fft2(&table.values, table.rows, table.slices);
    let (mut n, mut sx, mut sy, mut sxx, mut sxy) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for p in 0..table.rows {
        for q in 0..table.slices {
            let f = radial_frequency(table.rows, table.slices, p, q);
            if f < low || f > high || f == 0.0 {
                continue;
            }
            let x = libm::log(f);
            let y = libm::log(spectrum[p * table.slices + q].norm_sqr());
            n += 1.0;
            sx += x;
            sy += y;
            sxx += x * x;
            sxy += x * y;
        }
    }
    if n < 2.0 {
        return f64::NAN;
    }
    (n * sxy - sx * sy) / (n * sxx - sx * sx)
}
